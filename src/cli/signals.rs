//! SIGINT and SIGTERM for the learning commands: the first asks every run to stop after its
//! current update (and checkpoint); a second ends the process at once with 128 + the signal.
//! Slurm sends SIGTERM at a job's time limit, on preemption and on requeue (with `--signal`, a
//! while before the limit).

use std::sync::Arc;
use std::sync::atomic::AtomicBool;

use nac_sim::train::StopRequest;
use nac_sim::{Error, Result};

/// Installs the handlers and returns the stop request they set.
pub fn watch() -> Result<StopRequest> {
    let request = StopRequest::new();
    let seen = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let fail = |e: std::io::Error| Error::environment("signal handlers", e);
        // Registered before the flags, so that it sees whether an earlier signal set them.
        signal_hook::flag::register_conditional_shutdown(signal, 128 + signal, seen.clone())
            .map_err(fail)?;
        signal_hook::flag::register(signal, seen.clone()).map_err(fail)?;
        signal_hook::flag::register_usize(signal, request.counter(), signal as usize)
            .map_err(fail)?;
    }
    Ok(request)
}
