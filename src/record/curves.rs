//! A learning-loop observer that logs the curve to Rerun: mean-policy return, batch return,
//! gradient and step norms, the convergence angle, σ and (for up to 20 parameters) θ, on the
//! `update` and `episodes` timelines.

use rerun::{RecordingStream, Scalars, SeriesLines};

use crate::error::Result;
use crate::policy::Policy;
use crate::record::paths;
use crate::record::recorder::recording_error;
use crate::rollout::Task;
use crate::train::{CurvePoint, FinishContext, Observer, UpdateContext};

/// Logs learning curves under `learning/<label>/`.
pub struct CurveLogger {
    stream: RecordingStream,
    prefix: String,
}

impl CurveLogger {
    /// A logger writing to `stream` under `learning/<label>/`.
    pub fn new(stream: RecordingStream, label: &str) -> Result<Self> {
        let prefix = paths::learning(label);
        for (name, title) in [
            ("return", "mean-policy return"),
            ("batch_return", "exploring batch return"),
            ("gradient_norm", "‖w‖ or ‖g‖"),
            ("step_norm", "‖Δθ‖"),
            ("angle_deg", "convergence angle (deg)"),
            ("sigma", "exploration σ"),
        ] {
            let entity = format!("{prefix}/{name}");
            stream
                .log_static(entity.as_str(), &SeriesLines::new().with_names([title]))
                .map_err(|e| recording_error(&entity, e))?;
        }
        Ok(Self { stream, prefix })
    }

    fn scalar(&self, name: &str, value: f64) -> Result<()> {
        if !value.is_finite() {
            return Ok(());
        }
        let entity = format!("{}/{name}", self.prefix);
        self.stream
            .log(entity.as_str(), &Scalars::single(value))
            .map_err(|e| recording_error(&entity, e))
    }

    /// Logs one curve point at (update, episodes), for the policy `evaluated`; `updated` says
    /// whether a learner update followed it (not for the final point).
    pub fn log_point<S>(&self, p: &CurvePoint<S>, evaluated: &Policy, updated: bool) -> Result<()> {
        self.stream.set_time_sequence("update", p.update as i64);
        self.stream.set_time_sequence("episodes", p.episodes as i64);
        self.scalar("return", p.evaluation_return)?;
        self.scalar("batch_return", p.batch_return)?;
        if updated {
            self.scalar("gradient_norm", p.diagnostics.gradient_norm)?;
            self.scalar("step_norm", p.diagnostics.step_norm)?;
            if let Some(a) = p.diagnostics.angle_deg {
                self.scalar("angle_deg", a)?;
            }
        }
        if let Some((s, _)) = evaluated.sigma() {
            self.scalar("sigma", s)?;
        }
        if evaluated.dim() <= 20 {
            for (i, v) in evaluated.theta.iter().enumerate() {
                self.scalar(&format!("theta/{i}"), *v)?;
            }
        }
        Ok(())
    }
}

impl<T: Task> Observer<T> for CurveLogger {
    fn on_update(&mut self, c: &UpdateContext<'_, T>) -> Result<()> {
        self.log_point(c.point(), c.evaluated, true)
    }
    fn on_finish(&mut self, c: &FinishContext<'_, T>) -> Result<()> {
        match c.final_point {
            Some(p) => self.log_point(p, &c.run.policy, false),
            None => Ok(()),
        }
    }
}
