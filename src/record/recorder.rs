//! Opening and closing a Rerun recording without ever clobbering an existing file: a file
//! recording is written as `<path>.partial` and renamed onto `<path>` only by
//! [`Recorder::finish`]; dropped unfinished (an error), its partial file is removed.

use std::path::{Path, PathBuf};

use rerun::{RecordingStream, RecordingStreamBuilder};

use crate::error::{Error, Result};

/// Where a recording goes.
#[derive(Clone, Debug, PartialEq)]
pub enum RecordingTarget {
    /// An `.rrd` file.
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
    finished: bool,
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
    /// Opens a recording of `application`.
    pub fn open(application: &'static str, target: RecordingTarget) -> Result<Self> {
        Self::open_with_id(application, target, None)
    }

    /// Opens a recording of `application` with a given recording id (parts of one run that share
    /// it merge when opened together in the viewer).
    pub fn open_with_id(
        application: &'static str,
        target: RecordingTarget,
        recording_id: Option<String>,
    ) -> Result<Self> {
        let mut builder = RecordingStreamBuilder::new(application);
        if let Some(id) = recording_id {
            builder = builder.recording_id(id);
        }
        let fail = |what: &str, e: &dyn std::fmt::Display| Error::Recording {
            path: what.to_string(),
            message: e.to_string(),
        };
        let (stream, memory) = match &target {
            RecordingTarget::File(path) => {
                crate::files::check_output_dir(path)?;
                // A recording is renamed onto its path when it is finished: a device or other
                // non-regular file there would be replaced, so it is refused up front.
                if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
                    return Err(Error::Recording {
                        path: path.display().to_string(),
                        message: "not a regular file (a recording is written beside it and renamed onto it)".into(),
                    });
                }
                // The partial file is this recording's own: whatever has its name (a link left
                // in a shared folder) is removed, never written through.
                let partial = partial_path(path);
                if std::fs::symlink_metadata(&partial).is_ok() {
                    std::fs::remove_file(&partial).map_err(|e| Error::io(&partial, e))?;
                }
                let stream = builder.save(partial_path(path)).map_err(|e| {
                    // The sink may have created the file before failing (a full disk).
                    let _ = std::fs::remove_file(partial_path(path));
                    fail(&path.display().to_string(), &e)
                })?;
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
            finished: false,
        })
    }

    /// The memory storage of a [`RecordingTarget::Memory`] recording.
    pub fn memory(&self) -> Option<&rerun::sink::MemorySinkStorage> {
        self.memory.as_ref()
    }

    /// Flushes everything and, for a file, moves `<path>.partial` onto `<path>`.
    pub fn finish(mut self) -> Result<()> {
        self.stream.flush_blocking().map_err(|e| Error::Recording {
            path: format!("{:?}", self.target),
            message: e.to_string(),
        })?;
        self.finished = true;
        if let RecordingTarget::File(path) = &self.target {
            // The file sink is swapped out (which writes its footer and closes it, whatever
            // clones of the stream observers still hold), so the file is whole once renamed.
            self.stream.disconnect();
            self.stream = RecordingStream::disabled();
            std::fs::rename(partial_path(path), path).map_err(|e| Error::io(path, e))?;
        }
        Ok(())
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if let (false, RecordingTarget::File(path)) = (self.finished, &self.target) {
            self.stream = RecordingStream::disabled();
            let _ = std::fs::remove_file(partial_path(path));
        }
    }
}

/// Maps a Rerun SDK error to [`Error::Recording`].
pub fn recording_error(entity: &str, e: impl std::fmt::Display) -> Error {
    Error::Recording {
        path: entity.to_string(),
        message: e.to_string(),
    }
}
