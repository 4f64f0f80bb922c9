//! One process per run directory: an advisory lock on `DIR/lock` (the operating system's
//! `flock`, released when the process ends however it ends), whose contents name the holder
//! (pid, host, start time) for the error a second process gets. A lock file that names a holder
//! but is not locked was left by a process that died without cleaning up: it is taken over, and
//! the caller is told whose it was.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// The held lock of one run directory; released (and its holder record cleared) on drop.
#[derive(Debug)]
pub struct RunLock {
    file: File,
    path: PathBuf,
}

impl RunLock {
    /// Takes the lock of `run_dir` (created if missing). Returns the lock and, when a holder that
    /// is gone left its record, a note naming it. A directory that another live process holds
    /// is [`Error::RunLocked`], naming that process.
    pub fn acquire(run_dir: &Path) -> Result<(Self, Option<String>)> {
        std::fs::create_dir_all(run_dir).map_err(|e| Error::io(run_dir, e))?;
        let path = run_dir.join("lock");
        // The lock file is the run directory's own: a link of that name (a shared folder's) is
        // refused rather than followed, so that taking the lock never writes another file.
        let mut options = OpenOptions::new();
        options.read(true).write(true).create(true).truncate(false);
        #[cfg(unix)]
        std::os::unix::fs::OpenOptionsExt::custom_flags(&mut options, libc::O_NOFOLLOW);
        let not_its_own = || {
            Error::invalid(
                "run directory",
                format!(
                    "{} is a link or a special file, not the run's own lock file (remove it)",
                    path.display()
                ),
            )
        };
        let mut file = options.open(&path).map_err(|e| {
            if std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_symlink()) {
                not_its_own()
            } else {
                Error::io(&path, e)
            }
        })?;
        if !file.metadata().map_err(|e| Error::io(&path, e))?.is_file() {
            return Err(not_its_own());
        }
        let previous = read_record(&mut file, &path)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(Error::RunLocked {
                    dir: run_dir.to_path_buf(),
                    holder: if previous.is_empty() {
                        "another process (starting up)".into()
                    } else {
                        previous
                    },
                });
            }
            Err(TryLockError::Error(e)) => return Err(Error::io(&path, e)),
        }
        // Locked: what the file says now is a dead holder's, unless a holder that has just
        // ended cleared it.
        let stale = read_record(&mut file, &path)?;
        let note = (!stale.is_empty()).then(|| {
            format!(
                "took over the run directory {} from {stale}, which is no longer running",
                run_dir.display()
            )
        });
        let record = format!(
            "pid {} on host {} since {}",
            std::process::id(),
            host_name(),
            utc_now()
        );
        let write = |file: &mut File| -> std::io::Result<()> {
            file.set_len(0)?;
            file.seek(SeekFrom::Start(0))?;
            file.write_all(record.as_bytes())?;
            file.sync_data()
        };
        write(&mut file).map_err(|e| Error::io(&path, e))?;
        Ok((Self { file, path }, note))
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for RunLock {
    fn drop(&mut self) {
        // A clean end leaves no holder record behind; the lock itself goes with the file.
        let _ = self.file.set_len(0);
        let _ = self.file.unlock();
    }
}

/// The holder record in `file` (empty if none).
fn read_record(file: &mut File, path: &Path) -> Result<String> {
    let mut text = String::new();
    file.seek(SeekFrom::Start(0))
        .and_then(|_| file.take(4096).read_to_string(&mut text))
        .map_err(|e| Error::io(path, e))?;
    Ok(text.trim().to_string())
}

/// This machine's host name, or `unknown`.
fn host_name() -> String {
    let mut buf = [0u8; 256];
    // SAFETY: gethostname writes at most `buf.len()` bytes into the buffer it is given.
    #[allow(unsafe_code)]
    let rc = unsafe { libc::gethostname(buf.as_mut_ptr().cast(), buf.len()) };
    if rc != 0 {
        return "unknown".into();
    }
    let end = buf.iter().position(|&b| b == 0).unwrap_or(buf.len());
    String::from_utf8_lossy(&buf[..end]).into_owned()
}

/// The current time as `YYYY-MM-DD HH:MM:SS UTC`.
fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_holder_is_refused_by_name_and_a_dead_ones_record_is_taken_over() {
        let dir = tempfile::tempdir().unwrap();
        let (lock, note) = RunLock::acquire(dir.path()).unwrap();
        assert!(note.is_none());
        let record = std::fs::read_to_string(lock.path()).unwrap();
        assert!(record.starts_with(&format!("pid {} on host ", std::process::id())));
        // flock is per open file: a second acquisition in this process is refused as another
        // process's would be, naming the holder.
        let err = RunLock::acquire(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("is in use by pid") && err.contains("--run-dir"),
            "{err}"
        );
        drop(lock);
        // A clean release leaves no record; a dead holder's record is taken over with a note.
        assert!(RunLock::acquire(dir.path()).unwrap().1.is_none());
        std::fs::write(dir.path().join("lock"), "pid 1 on host gone since then").unwrap();
        let (_lock, note) = RunLock::acquire(dir.path()).unwrap();
        assert!(note.unwrap().contains("pid 1 on host gone"));
    }

    #[test]
    fn the_date_is_civil() {
        let now = utc_now();
        assert_eq!(now.len(), "2026-12-16 07:54:27 UTC".len());
        assert!(now.starts_with("20"));
    }
}
