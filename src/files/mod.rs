//! Files nac-sim writes and reads back: every output is written atomically (to a temporary file
//! beside the target, then renamed), so a failed or interrupted run never leaves a half-written or
//! clobbered file; every JSON document that is read back (policies, checkpoints, summaries) is a
//! [`VersionedFile`] that starts with `"format"` and `"version"` and goes through one loader,
//! [`load`], which names the file in every error. The bottom layer: it knows no task, learner or
//! run; the formats that do (policy files, checkpoints) are [`crate::saved`]'s.

pub mod outputs;
mod run_lock;
mod summary;

use std::io::Write;
use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

pub use outputs::{RunOutputs, checkpoint_path};
pub use run_lock::RunLock;
pub use summary::Summary;

/// A JSON document with a fixed `format` name and `version`, checked on loading.
pub trait VersionedFile: Serialize + DeserializeOwned {
    /// The `format` field, e.g. `nac-sim policy`.
    const FORMAT: &'static str;
    /// The `version` field this build writes and reads.
    const VERSION: u32;
    /// Checks what serde cannot (sizes, finiteness); the message says what is wrong.
    fn check(&self) -> std::result::Result<(), String> {
        Ok(())
    }
}

/// The largest text input nac-sim reads (URDF, SRDF, JSON: configurations, policies,
/// checkpoints, demonstrations, comparison runs), 256 MiB: far above any real one (a long
/// run's checkpoint is a few MB), and a bound on the memory a bad file can take.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Opens `path` for reading without waiting on it: a named pipe that no process writes to (one
/// left where a file was expected, or named inside a file nac-sim reads) reads as empty instead
/// of blocking forever, while a pipe that is being written (a shell's `<(…)`) reads as usual.
fn open_input(path: &Path) -> std::io::Result<std::fs::File> {
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NONBLOCK);
        let file = options.open(path)?;
        let flags = rustix::fs::fcntl_getfl(&file)?;
        rustix::fs::fcntl_setfl(&file, flags - rustix::fs::OFlags::NONBLOCK)?;
        Ok(file)
    }
    #[cfg(not(unix))]
    options.open(path)
}

/// Reads the text file at `path`, refusing one over `limit` bytes before reading it.
pub fn read_text_limited(path: &Path, limit: u64) -> Result<String> {
    let file = open_input(path).map_err(|e| Error::io(path, e))?;
    let bytes = file.metadata().map_err(|e| Error::io(path, e))?.len();
    if bytes > limit {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            bytes,
            limit,
        });
    }
    let mut text = String::new();
    // A file that grows while read (or a device without a size) stops at the limit too.
    std::io::Read::read_to_string(&mut std::io::Read::take(file, limit + 1), &mut text)
        .map_err(|e| Error::io(path, e))?;
    if text.len() as u64 > limit {
        return Err(Error::TooLarge {
            path: path.to_path_buf(),
            bytes: text.len() as u64,
            limit,
        });
    }
    Ok(text)
}

/// Reads the text input at `path` (at most [`MAX_INPUT_BYTES`]).
pub fn read_text(path: &Path) -> Result<String> {
    read_text_limited(path, MAX_INPUT_BYTES)
}

#[derive(Serialize)]
struct Header<'a, T> {
    format: &'static str,
    version: u32,
    #[serde(flatten)]
    body: &'a T,
}

/// Writes `value` to `path` atomically, headed by its format and version: an output the user
/// named ([`write_atomically`]).
pub fn save<T: VersionedFile>(path: &Path, value: &T) -> Result<()> {
    write_atomically(path, &versioned_json(path, value)?)
}

/// Writes `value` to `path`, a file nac-sim names inside a folder it writes (a checkpoint, a
/// comparison's files), atomically and headed by its format and version ([`write_owned`]).
pub fn save_owned<T: VersionedFile>(path: &Path, value: &T) -> Result<()> {
    write_owned(path, &versioned_json(path, value)?)
}

/// `value` as pretty JSON headed by its format and version.
fn versioned_json<T: VersionedFile>(path: &Path, value: &T) -> Result<Vec<u8>> {
    pretty_json(
        path,
        &Header {
            format: T::FORMAT,
            version: T::VERSION,
            body: value,
        },
    )
}

/// Reads a [`VersionedFile`] from `path`: the format and version must match, unknown fields are
/// rejected, and [`VersionedFile::check`] must pass. Errors name the file.
pub fn load<T: VersionedFile>(path: &Path) -> Result<T> {
    let text = read_text(path)?;
    let bad = |message: String| Error::Json {
        path: path.to_path_buf(),
        message,
    };
    let mut value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let object = value
        .as_object_mut()
        .ok_or_else(|| bad(format!("is not a {} file (not a JSON object)", T::FORMAT)))?;
    let format = object.remove("format");
    let version = object.remove("version");
    if format.as_ref().and_then(|f| f.as_str()) != Some(T::FORMAT)
        || version.as_ref().and_then(|v| v.as_u64()) != Some(u64::from(T::VERSION))
    {
        let show = |v: &Option<serde_json::Value>| {
            v.as_ref()
                .map_or_else(|| "none".to_string(), |v| v.to_string())
        };
        return Err(bad(format!(
            "is not a {} file of version {} (format {}, version {})",
            T::FORMAT,
            T::VERSION,
            show(&format),
            show(&version)
        )));
    }
    let file: T = serde_json::from_value(value).map_err(|e| bad(e.to_string()))?;
    file.check().map_err(bad)?;
    Ok(file)
}

/// The string at JSON `pointer` (e.g. `/experiment`) of the JSON file at `path`, if there is one.
pub fn peek_str(path: &Path, pointer: &str) -> Result<Option<String>> {
    let text = read_text(path)?;
    let value: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(value
        .pointer(pointer)
        .and_then(|v| v.as_str())
        .map(str::to_string))
}

/// Checks that an output file can be created at `path`: its directory exists and is a directory.
/// A run writes its outputs at its end, so a mistyped directory is refused before the run
/// instead of after it (a `NotFound` error, exit code 2).
pub fn check_output_dir(path: &Path) -> Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => Ok(()),
        Ok(_) => Err(Error::io(
            path,
            std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("{} is not a directory", dir.display()),
            ),
        )),
        Err(e) => Err(Error::io(
            path,
            std::io::Error::new(e.kind(), format!("no directory {}", dir.display())),
        )),
    }
}

/// Writes `contents` to `path`, an output the user named, atomically ([`write_owned`]). A `path`
/// that exists and is not a regular file (a device such as `/dev/null` or `/dev/full`, a pipe,
/// or a link to one such as `/dev/stdout`) is written in place instead, never replaced.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<()> {
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        let write = || -> std::io::Result<()> {
            let mut file = std::fs::OpenOptions::new().write(true).open(path)?;
            file.write_all(contents)?;
            file.flush()
        };
        return write().map_err(|e| Error::io(path, e));
    }
    write_owned(path, contents)
}

/// Writes `contents` to `path` atomically: to a new `<path>.tmp` (whatever had that name is
/// removed first, so that a link there is never written through), synced, then renamed onto
/// `path`. Whatever is at `path` (a file, a link, a special file) is replaced, never written
/// through: the writer for files nac-sim names inside a folder it writes.
pub fn write_owned(path: &Path, contents: &[u8]) -> Result<()> {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".tmp");
    let tmp = path.with_file_name(name);
    let write = || -> std::io::Result<()> {
        if std::fs::symlink_metadata(&tmp).is_ok() {
            std::fs::remove_file(&tmp)?;
        }
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        file.write_all(contents)?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    };
    write().map_err(|e| {
        if std::fs::symlink_metadata(&tmp).is_ok_and(|m| m.is_file()) {
            let _ = std::fs::remove_file(&tmp);
        }
        Error::io(path, e)
    })
}

/// `value` as pretty JSON with a final newline; `path` names it in the error.
fn pretty_json(path: &Path, value: &impl Serialize) -> Result<Vec<u8>> {
    let mut text = serde_json::to_string_pretty(value).map_err(|e| Error::Json {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    text.push('\n');
    Ok(text.into_bytes())
}

/// Writes `value` as pretty JSON to `path`, an output the user named, atomically.
pub fn write_json_atomically(path: &Path, value: &impl Serialize) -> Result<()> {
    write_atomically(path, &pretty_json(path, value)?)
}
