//! Recording a baseball learning run: its layout; the learning curve (distance, best so far, the
//! exploring swings' quartiles, return, step length, ‖w‖, angle) on the `update` and `episodes`
//! timelines and as a chart that reads on any timeline; every update's exploring landing points
//! on the field map; the mean policy's full swing after selected updates under
//! `world/update_NNNN`; and the run's settings and results as text under `run/summary`.

use std::sync::Arc;

use rerun::{RecordingStream, Scalars, SeriesLines, TextDocument};

use crate::error::Result;
use crate::policy::Policy;
use crate::record::chart::{Series, log_chart};
use crate::record::curves::CurveLogger;
use crate::record::field_map::log_landings;
use crate::record::layouts::send_baseball_layout;
use crate::record::paths;
use crate::record::recorder::recording_error;
use crate::record::swing_log::{log_field, log_swing};
use crate::tasks::baseball::{Baseball, BaseballStats, SwingSetup, ThetaLayout, mean_swing};
use crate::train::{CurvePoint, FinishContext, Observer, StartContext, UpdateContext};

/// How far the field map of a baseball run reaches (m).
const BASEBALL_MAP_REACH_M: f64 = 25.0;

/// The observer.
pub struct BaseballRecorder {
    stream: RecordingStream,
    curve: CurveLogger,
    /// The run's swing and its θ's layout, from its start.
    setup: Option<(Arc<SwingSetup>, ThetaLayout)>,
    record_every: usize,
    settings: String,
    /// (episodes, mean-swing distance, exploring mean) per curve point, for the chart.
    history: Vec<(f64, f64, f64)>,
    /// Updates whose mean swing was recorded.
    pub recorded: Vec<usize>,
}

/// The quartiles (25 %, 50 %, 75 %) of `values` (linear interpolation); NaN when empty.
fn quartiles(values: &mut [f64]) -> [f64; 3] {
    values.sort_by(f64::total_cmp);
    let at = |q: f64| {
        if values.is_empty() {
            return f64::NAN;
        }
        let x = q * (values.len() - 1) as f64;
        let (i, f) = (x.floor() as usize, x.fract());
        let next = values[(i + 1).min(values.len() - 1)];
        values[i] + (next - values[i]) * f
    };
    [at(0.25), at(0.5), at(0.75)]
}

impl BaseballRecorder {
    /// Prepares the plots; the layout and the field are logged when the run starts. `settings`
    /// (Markdown) heads the run's text panel.
    pub fn new(stream: RecordingStream, record_every: usize, settings: String) -> Result<Self> {
        for (name, title) in [
            ("distance_m", "mean-policy flight distance (m)"),
            ("best_m", "best so far (m)"),
            ("batch_distance_m", "exploring swings' mean distance (m)"),
            ("batch_p25_m", "exploring swings: 25 % (m)"),
            ("batch_median_m", "exploring swings: median (m)"),
            ("batch_p75_m", "exploring swings: 75 % (m)"),
        ] {
            let entity = format!("{}/{name}", paths::learning("baseball"));
            stream
                .log_static(entity.as_str(), &SeriesLines::new().with_names([title]))
                .map_err(|e| recording_error(&entity, e))?;
        }
        Ok(Self {
            curve: CurveLogger::new(stream.clone(), "baseball")?,
            stream,
            setup: None,
            record_every: record_every.max(1),
            settings,
            history: Vec::new(),
            recorded: Vec::new(),
        })
    }

    /// The updates whose mean swing a run of `updates` updates records: the first, every
    /// `record_every`-th and the last.
    pub fn recorded_updates(updates: usize, record_every: usize) -> Vec<usize> {
        let every = record_every.max(1);
        let mut u: Vec<usize> = (0..=updates).filter(|u| u % every == 0).collect();
        if u.last() != Some(&updates) {
            u.push(updates);
        }
        u
    }

    fn scalar(&self, name: &str, value: f64) -> Result<()> {
        if !value.is_finite() {
            return Ok(());
        }
        let entity = format!("{}/{name}", paths::learning("baseball"));
        self.stream
            .log(entity.as_str(), &Scalars::single(value))
            .map_err(|e| recording_error(&entity, e))
    }

    fn best(&self) -> f64 {
        self.history
            .iter()
            .map(|h| h.1)
            .filter(|d| d.is_finite())
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// Re-draws the learning chart from the history.
    fn chart(&self) -> Result<()> {
        let mut best = f64::NEG_INFINITY;
        let best_line: Vec<(f64, f64)> = self
            .history
            .iter()
            .map(|h| {
                best = best.max(h.1);
                (h.0, best)
            })
            .collect();
        log_chart(
            &self.stream,
            "flight distance against episodes",
            "episodes",
            "distance (m)",
            &[
                Series {
                    name: "exploring swings, mean",
                    rgba: [255, 170, 0, 200],
                    width: 0.3,
                    points: self
                        .history
                        .iter()
                        .filter(|h| h.2.is_finite())
                        .map(|h| (h.0, h.2.max(0.0)))
                        .collect(),
                    legend: true,
                },
                Series {
                    name: "best so far",
                    rgba: [120, 120, 220, 255],
                    width: 0.3,
                    points: best_line,
                    legend: true,
                },
                Series {
                    name: "mean swing",
                    rgba: [230, 40, 40, 255],
                    width: 0.6,
                    points: self.history.iter().map(|h| (h.0, h.1.max(0.0))).collect(),
                    legend: true,
                },
            ],
        )
    }

    /// Logs a curve point, and the mean swing of `evaluated` when the update is due.
    fn point(
        &mut self,
        p: &CurvePoint<BaseballStats>,
        evaluated: &Policy,
        last: bool,
    ) -> Result<()> {
        self.curve.log_point(p, evaluated, !last)?;
        self.history.push((
            p.episodes as f64,
            p.stats.distance_m,
            p.stats.batch_distance_m,
        ));
        self.scalar("distance_m", p.stats.distance_m)?;
        self.scalar("best_m", self.best())?;
        self.scalar("batch_distance_m", p.stats.batch_distance_m)?;
        self.chart()?;
        let update = p.update;
        if let Some((setup, layout)) = self.setup.clone()
            && (update == 0 || last || update.is_multiple_of(self.record_every))
        {
            let result = mean_swing(&setup, &layout, evaluated, true)?;
            // Only the first and the last landing are labelled: the others crowd them.
            let label = (update == 0 || last)
                .then(|| format!("update {update}: {:.1} m", result.outcome.flight_distance_m));
            log_swing(
                &self.stream,
                &paths::update_swing(update),
                &setup,
                &result,
                label,
            )?;
            self.recorded.push(update);
        }
        Ok(())
    }

    fn text(&self, results: Option<String>) -> Result<()> {
        let mut text = format!("**nac-sim baseball**\n\n{}", self.settings);
        if let Some(r) = results {
            text.push_str("\n\n");
            text.push_str(&r);
        }
        self.stream
            .log_static(paths::RUN_SUMMARY, &TextDocument::from_markdown(text))
            .map_err(|e| recording_error(paths::RUN_SUMMARY, e))
    }
}

impl Observer<Baseball> for BaseballRecorder {
    fn on_start(&mut self, c: &StartContext<'_, Baseball>) -> Result<()> {
        let setup = c.task.setup().clone();
        let recorded = Self::recorded_updates(c.config.updates(), self.record_every);
        send_baseball_layout(&self.stream, &recorded, &setup.joint_names)?;
        log_field(&self.stream, &setup.config.scene, BASEBALL_MAP_REACH_M)?;
        for p in &c.run.curve {
            self.history.push((
                p.episodes as f64,
                p.stats.distance_m,
                p.stats.batch_distance_m,
            ));
        }
        self.text(None)?;
        self.setup = Some((setup, c.task.layout()));
        Ok(())
    }

    fn on_update(&mut self, c: &UpdateContext<'_, Baseball>) -> Result<()> {
        let p = c.point();
        self.stream.set_time_sequence("update", p.update as i64);
        self.stream.set_time_sequence("episodes", p.episodes as i64);
        let points: Vec<[f64; 2]> = c
            .batch
            .iter()
            .filter(|r| r.outcome.outcome.contact)
            .map(|r| r.outcome.outcome.landing_point_m)
            .collect();
        log_landings(
            &self.stream,
            &paths::map_exploring(p.update),
            &points,
            None,
            false,
        )?;
        let mut distances: Vec<f64> = c
            .batch
            .iter()
            .map(|r| r.outcome.outcome.flight_distance_m)
            .collect();
        let [q1, q2, q3] = quartiles(&mut distances);
        self.scalar("batch_p25_m", q1)?;
        self.scalar("batch_median_m", q2)?;
        self.scalar("batch_p75_m", q3)?;
        self.point(p, c.evaluated, false)
    }

    fn on_finish(&mut self, c: &FinishContext<'_, Baseball>) -> Result<()> {
        let Some(p) = c.final_point else {
            return self.text(Some(format!(
                "**Interrupted** after update {} ({} episodes).",
                c.run.update, c.run.episodes
            )));
        };
        self.point(p, &c.run.policy, true)?;
        // A line search spends the budget sooner than the planned updates: the layout sent at
        // the start then names a last update the run never reached; name the one it ended at.
        let planned = Self::recorded_updates(c.config.updates(), self.record_every);
        if planned.last() != Some(&p.update)
            && let Some((setup, _)) = &self.setup
        {
            let mut recorded: Vec<usize> = planned.into_iter().filter(|&u| u < p.update).collect();
            recorded.push(p.update);
            send_baseball_layout(&self.stream, &recorded, &setup.joint_names)?;
        }
        let first = self.history.first().map_or(f64::NAN, |h| h.1);
        let results = format!(
            "**Results** after {} updates, {} episodes\n\n- imitation swing: {first:.2} m\n- final mean swing: {:.2} m ({:.2}×)\n- best: {:.2} m\n- final swing: exit {:.1} m/s, launch {:.1}°, bat {:.1} m/s",
            c.run.update,
            c.run.episodes,
            p.stats.distance_m,
            p.stats.distance_m / first,
            self.best(),
            p.stats.exit_speed_mps,
            p.stats.launch_angle_deg,
            c.evaluation
                .first()
                .map_or(f64::NAN, |r| r.outcome.outcome.bat_speed_mps),
        );
        self.text(Some(results))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate() {
        assert_eq!(quartiles(&mut [4.0, 1.0, 3.0, 2.0, 5.0]), [2.0, 3.0, 4.0]);
        assert!(quartiles(&mut []).iter().all(|q| q.is_nan()));
    }

    #[test]
    fn recorded_updates_include_the_first_and_the_last() {
        assert_eq!(
            BaseballRecorder::recorded_updates(30, 5),
            vec![0, 5, 10, 15, 20, 25, 30]
        );
        assert_eq!(BaseballRecorder::recorded_updates(4, 5), vec![0, 4]);
    }
}
