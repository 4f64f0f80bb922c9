//! `nac_sim.Swing`: one arm's swing as a function of the primitive's parameters.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use nac_sim::record::{Recorder, RecordingTarget, log_single_swing};
use nac_sim::tasks::baseball::{SwingConfig, SwingResult, SwingSetup, ThetaLayout, scored_theta};

use crate::convert::{config_file, to_python};
use crate::{InputError, to_py};

/// A T-ball swing of one arm: its setup (robot, mount, bat, demonstration, primitive) built
/// once; each evaluation runs the primitive with the given parameters θ (the learners' θ of
/// `nac-sim baseball`: the weights, then the log-duration when it is learned, then the goal
/// offsets when they are) in Rapier and flies the ball.
#[pyclass(module = "nac_sim", frozen)]
pub struct Swing {
    setup: Arc<SwingSetup>,
    layout: ThetaLayout,
}

/// The swing's setup, loaded with the GIL released from its configuration: the defaults,
/// `config` merged over them (the keys and errors of `--config`), then the shipped `batter`
/// (`arm` or `human`, as `--batter`), then `urdf` and `end_link`.
pub fn load_setup(
    py: Python<'_>,
    urdf: Option<PathBuf>,
    end_link: Option<String>,
    config: Option<&Bound<'_, PyAny>>,
    batter: Option<&str>,
) -> PyResult<Arc<SwingSetup>> {
    let file = config_file(config)?;
    let mut swing =
        nac_sim::config::layered(&SwingConfig::default(), file.as_ref()).map_err(to_py)?;
    if let Some(name) = batter {
        swing.scene = swing.scene.with_batter(name).map_err(to_py)?;
    }
    if let Some(urdf) = urdf {
        swing.scene.urdf = urdf;
    }
    if let Some(end_link) = end_link {
        swing.scene.end_link = end_link;
    }
    swing.validate().map_err(to_py)?;
    py.detach(|| SwingSetup::load(swing)).map_err(to_py)
}

/// `v` as JSON: a number, or null when not finite (as the summary files write it).
pub fn number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

impl Swing {
    /// `theta` checked against the swing's layout.
    fn check(&self, theta: &[f64]) -> PyResult<()> {
        if theta.len() != self.layout.dim() {
            return Err(InputError::new_err(format!(
                "theta has {} values; this swing has dim {} ({})",
                theta.len(),
                self.layout.dim(),
                self.layout_words()
            )));
        }
        if let Some(i) = theta.iter().position(|v| !v.is_finite()) {
            return Err(InputError::new_err(format!("theta[{i}] is not finite")));
        }
        Ok(())
    }

    /// The layout in words, e.g. `7 joints × 8 basis functions, then the log-duration`.
    fn layout_words(&self) -> String {
        let mut words = format!(
            "{} joints × {} basis functions",
            self.layout.dof, self.layout.basis
        );
        if self.layout.duration {
            words.push_str(", then the log-duration");
        }
        if self.layout.goal {
            words.push_str(", then a goal offset per joint");
        }
        words
    }

    /// The summary of a swing: the fields of `nac-sim swing --summary` (urdf, effort, the
    /// outcome's), with its return.
    fn summary<'py>(
        &self,
        py: Python<'py>,
        result: &SwingResult,
        ret: f64,
    ) -> PyResult<Bound<'py, PyAny>> {
        let mut value = serde_json::to_value(&result.outcome)
            .map_err(|e| InputError::new_err(e.to_string()))?;
        if let Some(map) = value.as_object_mut() {
            map.insert(
                "urdf".into(),
                self.setup.urdf_path().display().to_string().into(),
            );
            map.insert("effort".into(), number(result.effort));
            map.insert("return".into(), number(ret));
        }
        to_python(py, &value)
    }
}

#[pymethods]
impl Swing {
    #[new]
    #[pyo3(signature = (urdf=None, end_link=None, config=None, learn_duration=true, learn_goal=false, batter=None))]
    fn new(
        py: Python<'_>,
        urdf: Option<PathBuf>,
        end_link: Option<String>,
        config: Option<&Bound<'_, PyAny>>,
        learn_duration: bool,
        learn_goal: bool,
        batter: Option<&str>,
    ) -> PyResult<Self> {
        let setup = load_setup(py, urdf, end_link, config, batter)?;
        let layout = ThetaLayout::new(&setup, learn_duration, learn_goal);
        Ok(Self { setup, layout })
    }

    /// The number of parameters θ: joints × basis functions, plus one for the log-duration
    /// (default), plus one goal offset per joint (with `learn_goal`).
    #[getter]
    fn dim(&self) -> usize {
        self.layout.dim()
    }

    /// The number of primitive weights at θ's start (joints × basis functions).
    #[getter]
    fn weight_dim(&self) -> usize {
        self.layout.weights().len()
    }

    /// One name per entry of θ: `weight[JOINT][k]`, `log_duration`, `goal_offset[JOINT]`.
    #[getter]
    fn parameter_names(&self) -> Vec<String> {
        self.layout.names(&self.setup.joint_names)
    }

    /// The primitive's duration for the log-duration 0 (s): the demonstration's.
    #[getter]
    fn duration(&self) -> f64 {
        self.setup.dmp.tau
    }

    /// The driven joints' names, in the parameters' (joint-major) order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.setup.joint_names.clone()
    }

    /// Where the ball rests on the tee, its centre in the world frame (m; the tee at the origin,
    /// the field along +X, Z up).
    #[getter]
    fn ball_position(&self) -> [f64; 3] {
        self.setup.config.scene.ball_rest().into()
    }

    /// The ball's radius (m).
    #[getter]
    fn ball_radius(&self) -> f64 {
        self.setup.config.scene.ball_radius
    }

    /// Where the robot's root link stands, in the world frame (m).
    #[getter]
    fn root_position(&self) -> [f64; 3] {
        self.setup.config.scene.mount().translation.vector.into()
    }

    /// The URDF the swing's arm was loaded from.
    #[getter]
    fn urdf(&self) -> PathBuf {
        self.setup.urdf_path().to_path_buf()
    }

    /// Where learning starts (`dim` values): the imitation-learned weights (joint-major), the
    /// log-duration 0 and goal offsets 0.
    fn imitation_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.layout.imitation(&self.setup))
    }

    /// Runs the swing with parameters `theta`; returns its summary (dict).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        theta: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let theta = theta.as_slice()?.to_vec();
        self.check(&theta)?;
        let (result, ret) = py
            .detach(|| scored_theta(&self.setup, &self.layout, &theta, false))
            .map_err(to_py)?;
        self.summary(py, &result, ret)
    }

    /// Runs one swing per row of `thetas` (shape (n, dim)) on `threads` workers (default: one
    /// per core), the GIL released; returns their summaries in row order, each exactly what
    /// `evaluate` gives for that row.
    #[pyo3(signature = (thetas, threads=None))]
    fn evaluate_batch<'py>(
        &self,
        py: Python<'py>,
        thetas: PyReadonlyArray2<'py, f64>,
        threads: Option<usize>,
    ) -> PyResult<Vec<Bound<'py, PyAny>>> {
        let view = thetas.as_array();
        let rows: Vec<Vec<f64>> = view.rows().into_iter().map(|r| r.to_vec()).collect();
        for row in &rows {
            self.check(row)?;
        }
        let (setup, layout) = (&self.setup, &self.layout);
        let swing = |theta: &Vec<f64>| scored_theta(setup, layout, theta, false);
        let results = if threads == Some(1) {
            // On the calling thread, as `evaluate` runs: a pool's worker is a few per cent
            // slower here (its allocator arena), and one worker gains nothing.
            py.detach(|| rows.iter().map(swing).collect::<nac_sim::Result<Vec<_>>>())
        } else {
            let pool = nac_sim::train::thread_pool(threads.unwrap_or(0)).map_err(to_py)?;
            py.detach(|| pool.install(|| rows.par_iter().map(swing).collect()))
        }
        .map_err(to_py)?;
        results
            .iter()
            .map(|(result, ret)| self.summary(py, result, *ret))
            .collect()
    }

    /// Runs the swing with parameters `theta` and writes its Rerun recording to `path` (the
    /// recording `nac-sim swing --rrd` writes); returns its summary.
    fn record<'py>(
        &self,
        py: Python<'py>,
        theta: PyReadonlyArray1<'py, f64>,
        path: PathBuf,
    ) -> PyResult<Bound<'py, PyAny>> {
        let theta = theta.as_slice()?.to_vec();
        self.check(&theta)?;
        let setup = &self.setup;
        let (result, ret) = py
            .detach(|| -> nac_sim::Result<(SwingResult, f64)> {
                let recorder =
                    Recorder::open("nac-sim swing", RecordingTarget::File(path.clone()))?;
                let (result, ret) = scored_theta(setup, &self.layout, &theta, true)?;
                log_single_swing(&recorder.stream, setup, &result)?;
                recorder.finish()?;
                Ok((result, ret))
            })
            .map_err(to_py)?;
        self.summary(py, &result, ret)
    }

    fn __repr__(&self) -> String {
        format!(
            "Swing(urdf={:?}, joints={}, dim={})",
            self.setup.urdf_path().display().to_string(),
            self.setup.dof(),
            self.dim()
        )
    }
}
