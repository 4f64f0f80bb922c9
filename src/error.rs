//! The library's one error type. Every fallible function in nac-sim returns [`Result`].
//!
//! Each variant names its culprit (a file, a field, a joint, an option), so that the binary can print
//! a single line and exit non-zero. Usage and input errors map to exit code 2 (see [`Error::exit_code`]).

use std::path::PathBuf;

/// Everything that can go wrong in nac-sim.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A file could not be read or written.
    #[error("{path}: {error}")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the operating system said (in the message, not a separate source, so that the
        /// one-line report does not say it twice).
        error: std::io::Error,
    },
    /// A URDF file is malformed or describes a robot nac-sim cannot simulate.
    #[error("URDF {path}: {message}")]
    Urdf {
        /// The URDF file (or `<string>` for in-memory text).
        path: PathBuf,
        /// What is wrong, naming the link or joint.
        message: String,
    },
    /// An SRDF file cannot be read, is malformed, or names links the robot does not have.
    #[error("SRDF {path}: {message}")]
    Srdf {
        /// The SRDF file.
        path: PathBuf,
        /// What is wrong, naming the element or link.
        message: String,
    },
    /// A JSON file (configuration, demonstration, policy) does not parse or does not fit.
    #[error("{path}: {message}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and column, or what does not fit.
        message: String,
    },
    /// An option or configuration field is out of range, NaN, or inconsistent with another.
    #[error("invalid {field}: {message}")]
    Invalid {
        /// The option or configuration field, e.g. `dmp.basis_count` or `--rollouts`.
        field: String,
        /// What is allowed.
        message: String,
    },
    /// A learner cannot produce an update from the rollouts it was given.
    #[error("learner {learner}: {message}")]
    Learner {
        /// The learner, e.g. `enac`.
        learner: &'static str,
        /// Why, e.g. too few rollouts or a rank-deficient regression.
        message: String,
    },
    /// A simulation went non-finite or exploded.
    #[error("simulation diverged: {0}")]
    Divergence(String),
    /// The Rerun recording could not be written.
    #[error("recording {path}: {message}")]
    Recording {
        /// The `.rrd` file or viewer address.
        path: String,
        /// What the Rerun SDK said.
        message: String,
    },
    /// An input file larger than nac-sim reads (see [`crate::files::MAX_INPUT_BYTES`]).
    #[error("{path}: {bytes} bytes, more than the {limit} bytes nac-sim reads from one input file")]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// The run was interrupted by a signal; its checkpoint and outputs were written.
    #[error("interrupted by {}; {resume}", signal_name(*.signal))]
    Interrupted {
        /// The signal's number (2: SIGINT, 15: SIGTERM); the exit code is 128 + it.
        signal: i32,
        /// How to continue, e.g. `resume with nac-sim baseball --resume baseball_run`.
        resume: String,
    },
    /// Another process holds the run directory (see [`crate::files::RunLock`]).
    #[error(
        "run directory {dir} is in use by {holder}; wait for it to end or choose another --run-dir"
    )]
    RunLocked {
        /// The run directory.
        dir: PathBuf,
        /// Who holds it: pid, host and start time, as it wrote them.
        holder: String,
    },
    /// The machine refused something nac-sim needs (threads, signal handlers), not bad input.
    #[error("{what}: {message}")]
    Environment {
        /// What was asked for, e.g. `signal handlers`.
        what: String,
        /// What the operating system or library said.
        message: String,
    },
    /// A fault inside nac-sim (e.g. state that cannot be serialised); a bug to report.
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// Builds an [`Error::Invalid`] for `field`.
    pub fn invalid(field: impl Into<String>, message: impl Into<String>) -> Self {
        Error::Invalid {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Builds an [`Error::Io`] for `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            error: source,
        }
    }

    /// Builds an [`Error::Environment`].
    pub fn environment(what: impl Into<String>, message: impl std::fmt::Display) -> Self {
        Error::Environment {
            what: what.into(),
            message: message.to_string(),
        }
    }

    /// The process exit code for this error: 2 for usage and input errors (bad files, bad options),
    /// 1 for failures at run time (divergence, learner, I/O while writing, the environment,
    /// internal faults), 128 + the signal for an interrupt (130 for SIGINT, 143 for SIGTERM).
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Urdf { .. }
            | Error::Srdf { .. }
            | Error::Json { .. }
            | Error::TooLarge { .. }
            | Error::Invalid { .. } => 2,
            Error::Io { error, .. } if error.kind() == std::io::ErrorKind::NotFound => 2,
            Error::Interrupted { signal, .. } => 128 + signal,
            _ => 1,
        }
    }
}

/// `SIGINT`, `SIGTERM`, or `signal N` for another.
pub fn signal_name(signal: i32) -> String {
    match signal {
        1 => "SIGHUP".into(),
        2 => "SIGINT".into(),
        15 => "SIGTERM".into(),
        n => format!("signal {n}"),
    }
}

/// nac-sim's result type.
pub type Result<T> = std::result::Result<T, Error>;

/// Configuration errors named where the user wrote them: a struct's `validate` names its own
/// fields (`tee_height`), and each struct that holds it prefixes them with its field's name
/// (`scene.tee_height`, then `swing.scene.tee_height`).
pub trait Within<T> {
    /// The result with the field of an [`Error::Invalid`] prefixed by `prefix.`.
    fn within(self, prefix: &str) -> Result<T>;
}

impl<T> Within<T> for Result<T> {
    fn within(self, prefix: &str) -> Result<T> {
        self.map_err(|e| match e {
            Error::Invalid { field, message } => Error::Invalid {
                field: if field.starts_with('[') {
                    format!("{prefix}{field}")
                } else {
                    format!("{prefix}.{field}")
                },
                message,
            },
            other => other,
        })
    }
}

/// Checks that `value` is finite and within `[min, max]`, naming `field` otherwise.
pub fn check_range(field: &str, value: f64, min: f64, max: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::invalid(
            field,
            format!("must be a finite number, got {value}"),
        ));
    }
    if value < min || value > max {
        return Err(Error::invalid(
            field,
            format!("must be in [{min}, {max}], got {value}"),
        ));
    }
    Ok(())
}

/// Checks that `value` is finite and strictly positive, naming `field` otherwise.
pub fn check_positive(field: &str, value: f64) -> Result<()> {
    if !value.is_finite() || value <= 0.0 {
        return Err(Error::invalid(
            field,
            format!("must be a finite number > 0, got {value}"),
        ));
    }
    Ok(())
}
