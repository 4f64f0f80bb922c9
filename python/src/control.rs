//! `nac_sim.SwingControl`: the swing one control period at a time, for a per-step Gymnasium
//! environment. The action of a period is the primitive's forcing term per joint (rad, as the
//! learners' actions); the observation is the measured joint angles (rad) and velocities (rad/s)
//! and the primitive's phase (1 → 0); the rewards are the baseball task's (the effort cost per
//! period, and the distance, or the strike or miss cost, at the last), so that their sum over a
//! swing is `Swing.evaluate`'s return for the same forcing terms.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;

use nac_sim::record::{Recorder, RecordingTarget, log_single_swing};
use nac_sim::rollout::Task;
use nac_sim::tasks::baseball::{Baseball, BaseballState, SwingResult, SwingSetup};

use crate::convert::to_python;
use crate::swing::{load_setup, number};
use crate::{InputError, to_py};

/// What a step returns: (observation, reward, terminated, info).
type StepResult<'py> = (Bound<'py, PyArray1<f64>>, f64, bool, Bound<'py, PyAny>);

/// One arm's swing, stepped per control period.
#[pyclass(module = "nac_sim", unsendable)]
pub struct SwingControl {
    setup: Arc<SwingSetup>,
    task: Baseball,
    state: Option<BaseballState>,
    features: Vec<f64>,
    /// Whether swings keep their trace, for [`SwingControl::record_last`].
    record: bool,
    /// The last finished swing, when `record` is on.
    last: Option<SwingResult>,
}

impl SwingControl {
    /// The observation of the running swing: q, q̇, phase.
    fn observation(&self) -> Vec<f64> {
        let dof = self.setup.dof();
        match self.state.as_ref().and_then(BaseballState::episode) {
            Some(e) => {
                let sim = e.sim();
                let mut obs = Vec::with_capacity(2 * dof + 1);
                obs.extend_from_slice(sim.q());
                obs.extend_from_slice(sim.qd());
                obs.push(e.phase());
                obs
            }
            None => vec![0.0; 2 * dof + 1],
        }
    }
}

#[pymethods]
impl SwingControl {
    #[new]
    #[pyo3(signature = (urdf=None, end_link=None, config=None, record=false, batter=None))]
    fn new(
        py: Python<'_>,
        urdf: Option<PathBuf>,
        end_link: Option<String>,
        config: Option<&Bound<'_, PyAny>>,
        record: bool,
        batter: Option<&str>,
    ) -> PyResult<Self> {
        let setup = load_setup(py, urdf, end_link, config, batter)?;
        let features = vec![0.0; setup.basis_count()];
        Ok(Self {
            task: Baseball::new(setup.clone(), record),
            setup,
            state: None,
            features,
            record,
            last: None,
        })
    }

    /// Writes the last finished swing's Rerun recording to `path` (what `nac-sim swing --rrd`
    /// writes); needs `record=True` at construction, so that swings keep their trace.
    fn record_last(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        if !self.record {
            return Err(InputError::new_err(
                "record_last needs SwingControl(record=True): swings keep no trace otherwise",
            ));
        }
        let Some(result) = &self.last else {
            return Err(InputError::new_err("record_last before any swing ended"));
        };
        let setup = &self.setup;
        py.detach(|| -> nac_sim::Result<()> {
            let recorder = Recorder::open("nac-sim swing", RecordingTarget::File(path.clone()))?;
            log_single_swing(&recorder.stream, setup, result)?;
            recorder.finish()
        })
        .map_err(to_py)
    }

    /// Joints driven (the action's length).
    #[getter]
    fn dof(&self) -> usize {
        self.setup.dof()
    }

    /// Control periods of a swing.
    #[getter]
    fn horizon(&self) -> usize {
        self.task.horizon()
    }

    /// The control period (s).
    #[getter]
    fn period(&self) -> f64 {
        self.setup.control_period
    }

    /// The imitation's forcing terms for the current phase: the primitive's weights times its
    /// basis functions, per joint (rad); what `Swing.imitation_parameters` plays.
    fn imitation_forcing<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        if let Some(state) = &self.state {
            self.task.features(state, &mut self.features);
        }
        let theta = self.setup.dmp.param_vector();
        let k = self.features.len();
        let forcing: Vec<f64> = theta
            .chunks(k)
            .map(|w| w.iter().zip(&self.features).map(|(a, b)| a * b).sum())
            .collect();
        PyArray1::from_vec(py, forcing)
    }

    /// Starts a swing (the arm at rest at the primitive's start); returns the observation.
    fn reset<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        // The swing draws nothing at random: the stream is for the task's interface.
        let mut rng = nac_sim::rng::stream(0, nac_sim::rng::Purpose::Evaluation, &[0]);
        self.state = Some(self.task.reset(&mut rng).map_err(to_py)?);
        Ok(PyArray1::from_vec(py, self.observation()))
    }

    /// Advances one control period with `forcing` (one value per joint); returns
    /// (observation, reward, terminated, info). `info` holds the swing's summary at its end.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        forcing: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<StepResult<'py>> {
        let forcing = forcing.as_slice()?;
        if forcing.len() != self.setup.dof() || !forcing.iter().all(|v| v.is_finite()) {
            return Err(InputError::new_err(format!(
                "the action must be {} finite forcing terms, got {} values",
                self.setup.dof(),
                forcing.len()
            )));
        }
        let Some(state) = self.state.as_mut() else {
            return Err(InputError::new_err(
                "step before reset, or after the swing ended",
            ));
        };
        let mut rng = nac_sim::rng::stream(0, nac_sim::rng::Purpose::Evaluation, &[0]);
        let step = self.task.step(state, forcing, &mut rng).map_err(to_py)?;
        let mut info = serde_json::Value::Object(Default::default());
        if step.terminal
            && let Some(result) = state.result()
        {
            info = serde_json::to_value(&result.outcome)
                .map_err(|e| InputError::new_err(e.to_string()))?;
            if let Some(map) = info.as_object_mut() {
                map.insert("effort".into(), number(result.effort));
            }
        }
        let finished = if step.terminal && self.record {
            state.result().cloned()
        } else {
            None
        };
        let observation = self.observation();
        if step.terminal {
            self.last = finished;
            self.state = None;
        }
        Ok((
            PyArray1::from_vec(py, observation),
            step.reward,
            step.terminal,
            to_python(py, &info)?,
        ))
    }
}
