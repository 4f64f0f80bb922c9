//! Recording a baseball learning run: the learning curve (distance, return, step size, ‖w‖,
//! angle) on the `update` timeline, every update's exploring landing points, and the mean
//! policy's full swing after selected updates under `world/update_NNNN`.

use std::sync::Arc;

use rerun::{Color, Points3D, RecordingStream, Scalars, SeriesLines};

use crate::baseball::replay;
use crate::error::Result;
use crate::record::learning::CurveLogger;
use crate::record::recorder::recording_error;
use crate::record::swing_log::{log_field, log_swing};
use crate::swing::SwingSetup;
use crate::tasks::baseball::Baseball;
use crate::train::{Observer, UpdateContext};

/// The observer.
pub struct BaseballRecorder {
    stream: RecordingStream,
    curve: CurveLogger,
    setup: Arc<SwingSetup>,
    record_every: usize,
    /// Updates whose mean swing was recorded.
    pub recorded: Vec<usize>,
}

impl BaseballRecorder {
    /// Logs the static field and prepares the plots.
    pub fn new(
        stream: RecordingStream,
        setup: Arc<SwingSetup>,
        record_every: usize,
    ) -> Result<Self> {
        log_field(&stream, &setup.config.scene)?;
        for (name, title) in [
            (
                "learning/baseball/distance_m",
                "mean-policy flight distance (m)",
            ),
            (
                "learning/baseball/batch_distance_m",
                "exploring swings' mean distance (m)",
            ),
        ] {
            stream
                .log_static(name, &SeriesLines::new().with_names([title]))
                .map_err(|e| recording_error(name, e))?;
        }
        Ok(Self {
            curve: CurveLogger::new(stream.clone(), "baseball")?,
            stream,
            setup,
            record_every: record_every.max(1),
            recorded: Vec::new(),
        })
    }
}

impl Observer<Baseball> for BaseballRecorder {
    fn on_update(&mut self, c: &UpdateContext<'_, Baseball>) -> Result<()> {
        self.curve.log_point(c)?;
        if let Some(eval) = c.evaluation.first() {
            self.stream
                .log(
                    "learning/baseball/distance_m",
                    &Scalars::single(eval.outcome.outcome.flight_distance_m),
                )
                .map_err(|e| recording_error("learning/baseball/distance_m", e))?;
        }
        if !c.batch.is_empty() {
            let n = c.batch.len() as f64;
            let mean = c
                .batch
                .iter()
                .map(|r| r.outcome.outcome.flight_distance_m)
                .sum::<f64>()
                / n;
            self.stream
                .log("learning/baseball/batch_distance_m", &Scalars::single(mean))
                .map_err(|e| recording_error("learning/baseball/batch_distance_m", e))?;
            let points: Vec<[f32; 3]> = c
                .batch
                .iter()
                .filter(|r| r.outcome.outcome.contact)
                .map(|r| {
                    let [x, y] = r.outcome.outcome.landing_point_m;
                    [x as f32, y as f32, 0.03]
                })
                .collect();
            self.stream
                .log(
                    "world/exploring_landings",
                    &Points3D::new(points)
                        .with_radii([0.15])
                        .with_colors([Color::from_rgb(255, 160, 0)]),
                )
                .map_err(|e| recording_error("world/exploring_landings", e))?;
        }
        let final_point = c.batch.is_empty();
        let update = c.point.update;
        if update == 0 || final_point || update.is_multiple_of(self.record_every) {
            let result = replay(&self.setup, c.evaluated)?;
            log_swing(
                &self.stream,
                &format!("update_{update:04}"),
                &self.setup,
                &result,
            )?;
            self.recorded.push(update);
        }
        Ok(())
    }
}
