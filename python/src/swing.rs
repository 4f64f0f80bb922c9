//! `nac_sim.Swing`: one arm's swing as a function of the primitive's parameters.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rayon::prelude::*;

use nac_sim::record::{Recorder, RecordingTarget, log_single_swing, paths, send_swing_layout};
use nac_sim::tasks::baseball::{SwingConfig, SwingResult, SwingSetup, scored_swing};

use crate::convert::{config_file, to_python};
use crate::{InputError, to_py};

/// A T-ball swing of one arm: its setup (robot, mount, bat, demonstration, primitive) built
/// once; each evaluation runs the primitive with the given weights in Rapier and flies the ball.
#[pyclass(module = "nac_sim", frozen)]
pub struct Swing {
    setup: Arc<SwingSetup>,
}

/// The swing's setup, loaded with the GIL released from its configuration: the defaults,
/// `config` merged over them (the keys and errors of `--config`), then `urdf` and `end_link`.
pub fn load_setup(
    py: Python<'_>,
    urdf: Option<PathBuf>,
    end_link: Option<String>,
    config: Option<&Bound<'_, PyAny>>,
) -> PyResult<Arc<SwingSetup>> {
    let file = config_file(config)?;
    let mut swing =
        nac_sim::config::layered(&SwingConfig::default(), file.as_ref()).map_err(to_py)?;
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
    /// `theta` checked against the swing's dimension.
    fn check(&self, theta: &[f64]) -> PyResult<()> {
        let dim = self.setup.dmp.param_vector().len();
        if theta.len() != dim {
            return Err(InputError::new_err(format!(
                "theta has {} values; this swing has dim {dim} ({} joints × {} basis functions)",
                theta.len(),
                self.setup.dof(),
                self.setup.basis_count()
            )));
        }
        if let Some(i) = theta.iter().position(|v| !v.is_finite()) {
            return Err(InputError::new_err(format!("theta[{i}] is not finite")));
        }
        Ok(())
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
    #[pyo3(signature = (urdf=None, end_link=None, config=None))]
    fn new(
        py: Python<'_>,
        urdf: Option<PathBuf>,
        end_link: Option<String>,
        config: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        Ok(Self {
            setup: load_setup(py, urdf, end_link, config)?,
        })
    }

    /// The number of parameters: joints × basis functions.
    #[getter]
    fn dim(&self) -> usize {
        self.setup.dmp.param_vector().len()
    }

    /// The driven joints' names, in the parameters' (joint-major) order.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.setup.joint_names.clone()
    }

    /// The URDF the swing's arm was loaded from.
    #[getter]
    fn urdf(&self) -> PathBuf {
        self.setup.urdf_path().to_path_buf()
    }

    /// The imitation-learned weights, where learning starts (joint-major, `dim` values).
    fn imitation_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.setup.dmp.param_vector())
    }

    /// Runs the swing with weights `theta`; returns its summary (dict).
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        theta: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let theta = theta.as_slice()?.to_vec();
        self.check(&theta)?;
        let (result, ret) = py
            .detach(|| scored_swing(&self.setup, &theta, false))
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
        let setup = &self.setup;
        let swing = |theta: &Vec<f64>| scored_swing(setup, theta, false);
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

    /// Runs the swing with weights `theta` and writes its Rerun recording to `path` (the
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
                let (result, ret) = scored_swing(setup, &theta, true)?;
                send_swing_layout(&recorder.stream, paths::SINGLE_SWING, &setup.joint_names)?;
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
