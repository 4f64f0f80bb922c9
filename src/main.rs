//! The `nac-sim` command line. Errors end the process with one line naming the culprit and a
//! non-zero exit code: 2 for usage and input errors, 1 for run-time failures, 130 on interrupt.

mod cli;

use std::process::ExitCode;

fn main() -> ExitCode {
    // Like other Unix tools, end quietly when the reader of our output goes away (`| head`),
    // instead of failing on the next write.
    // SAFETY: restoring a signal's default disposition before any thread starts.
    #[allow(unsafe_code)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    match cli::run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            let code = error
                .downcast_ref::<nac_sim::Error>()
                .map_or(1, nac_sim::Error::exit_code);
            ExitCode::from(code as u8)
        }
    }
}
