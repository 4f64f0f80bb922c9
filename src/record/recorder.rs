//! Opening and closing a Rerun recording without ever clobbering an existing file on failure.

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::error::{Error, Result};

/// Where a recording goes.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordingTarget {
    /// An `.rrd` file, written as `<path>.partial` and renamed into place by [`Recorder::finish`].
    File(PathBuf),
    /// A running Rerun viewer at this gRPC proxy address, e.g. `rerun+http://127.0.0.1:9876/proxy`.
    Viewer(String),
    /// Memory (tests): the storage can be inspected.
    Memory,
}

/// The default viewer address of `rerun` (gRPC proxy on port 9876).
pub const DEFAULT_VIEWER: &str = "rerun+http://127.0.0.1:9876/proxy";

/// An open recording.
pub struct Recorder {
    /// The stream to log to.
    pub stream: RecordingStream,
    target: RecordingTarget,
    memory: Option<rerun::sink::MemorySinkStorage>,
}

fn partial_path(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

impl Recorder {
    /// Opens a recording named `application`.
    pub fn open(application: &'static str, target: RecordingTarget) -> Result<Self> {
        let builder = RecordingStreamBuilder::new(application);
        let fail = |what: &str, e: &dyn std::fmt::Display| Error::Recording {
            path: what.to_string(),
            message: e.to_string(),
        };
        let (stream, memory) = match &target {
            RecordingTarget::File(path) => {
                if let Some(dir) = path
                    .parent()
                    .filter(|d| !d.as_os_str().is_empty() && !d.is_dir())
                {
                    return Err(Error::Recording {
                        path: path.display().to_string(),
                        message: format!("folder {} does not exist", dir.display()),
                    });
                }
                let partial = partial_path(path);
                let stream = builder
                    .save(&partial)
                    .map_err(|e| fail(&path.display().to_string(), &e))?;
                (stream, None)
            }
            RecordingTarget::Viewer(address) => {
                let stream = builder
                    .connect_grpc_opts(address.clone())
                    .map_err(|e| fail(address, &e))?;
                (stream, None)
            }
            RecordingTarget::Memory => {
                let (stream, storage) = builder.memory().map_err(|e| fail("memory", &e))?;
                (stream, Some(storage))
            }
        };
        Ok(Self {
            stream,
            target,
            memory,
        })
    }

    /// The memory storage of a [`RecordingTarget::Memory`] recording.
    pub fn memory(&self) -> Option<&rerun::sink::MemorySinkStorage> {
        self.memory.as_ref()
    }

    /// Flushes everything and, for a file, moves `<path>.partial` onto `<path>`.
    pub fn finish(self) -> Result<()> {
        self.stream.flush_blocking().map_err(|e| Error::Recording {
            path: format!("{:?}", self.target),
            message: e.to_string(),
        })?;
        if let RecordingTarget::File(path) = &self.target {
            // Dropping the stream closes the file sink before the rename.
            drop(self.stream);
            let partial = partial_path(path);
            std::fs::rename(&partial, path).map_err(|e| Error::io(path, e))?;
        }
        Ok(())
    }
}

/// Maps a Rerun SDK error to [`Error::Recording`].
pub fn recording_error(entity: &str, e: impl std::fmt::Display) -> Error {
    Error::Recording {
        path: entity.to_string(),
        message: e.to_string(),
    }
}
