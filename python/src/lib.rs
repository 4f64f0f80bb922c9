//! nac-sim's Python extension (`nac_sim._nac_sim`): the swing as a NumPy function ([`Swing`]),
//! the learning loop ([`learn::learn`]) and a per-control-period swing for Gymnasium
//! ([`control::SwingControl`]). Errors are Python exceptions carrying nac-sim's one-line
//! messages: [`InputError`] (a `ValueError`) where the command line exits with 2,
//! [`SimulationError`] (a `RuntimeError`) where it exits with 1, `KeyboardInterrupt` for an
//! interrupted run.

mod control;
mod convert;
mod learn;
mod swing;

use pyo3::prelude::*;

pyo3::create_exception!(
    _nac_sim,
    InputError,
    pyo3::exceptions::PyValueError,
    "Bad input: a malformed file, an unknown configuration key, an out-of-range value."
);
pyo3::create_exception!(
    _nac_sim,
    SimulationError,
    pyo3::exceptions::PyRuntimeError,
    "A failure at run time: a diverged simulation, an output that cannot be written."
);

/// nac-sim's error as the Python exception of its kind, with the same message.
pub fn to_py(error: nac_sim::Error) -> PyErr {
    let message = error.to_string();
    match error {
        nac_sim::Error::Interrupted { .. } => {
            pyo3::exceptions::PyKeyboardInterrupt::new_err(message)
        }
        e if e.exit_code() == 2 => InputError::new_err(message),
        _ => SimulationError::new_err(message),
    }
}

#[pymodule]
fn _nac_sim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("InputError", m.py().get_type::<InputError>())?;
    m.add("SimulationError", m.py().get_type::<SimulationError>())?;
    m.add_class::<swing::Swing>()?;
    m.add_class::<control::SwingControl>()?;
    m.add_function(wrap_pyfunction!(learn::learn, m)?)?;
    Ok(())
}
