//! Where a resumed run may write. A checkpoint travels (copied from a cluster, shared, attached
//! to a report), so the outputs it names are data, not instructions: a resumed run writes an
//! output taken from its checkpoint only inside the run directory, or over the very file this run
//! wrote there before (its SHA-256 kept in the checkpoint, [`RunOutputs::written`]); anything
//! else is refused before the run starts, naming the field and the path. Outputs named on the
//! command line (or by the Python call) go where they say.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::error::{Error, Result};

/// The outputs of a run, kept in its checkpoints so that a resumed run writes where the original
/// would have (absolute paths), within the rule of this module.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunOutputs {
    /// The `.rrd` recording (none: not recorded to a file).
    pub recording: Option<PathBuf>,
    /// The Rerun viewer the run streamed to, if any.
    pub viewer: Option<String>,
    /// The JSON summary.
    pub summary: Option<PathBuf>,
    /// The learned policy file (baseball).
    pub policy: Option<PathBuf>,
    /// The SHA-256 (hex) of each output file as this run last wrote it, by path: what a resumed
    /// run may overwrite outside its run directory. Empty in checkpoints of nac-sim 0.1.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub written: BTreeMap<PathBuf, String>,
}

/// The checkpoint file of a run folder.
pub fn checkpoint_path(run_dir: &Path) -> PathBuf {
    run_dir.join("checkpoint.json")
}

/// The SHA-256 of the regular file at `path` (hex); `None` when nothing is there. A symbolic
/// link or a special file is an error: an output is a regular file.
pub fn digest(path: &Path) -> Result<Option<String>> {
    let meta = match std::fs::symlink_metadata(path) {
        Ok(meta) => meta,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(Error::io(path, e)),
    };
    if !meta.is_file() {
        return Err(Error::io(
            path,
            std::io::Error::other("is not a regular file (a link, a folder or a device)"),
        ));
    }
    let mut file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    loop {
        let n = file.read(&mut buffer).map_err(|e| Error::io(path, e))?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
    }
    Ok(Some(
        hasher
            .finalize()
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect(),
    ))
}

/// `path` with `.` and `..` folded away lexically (no file system access), made absolute
/// against `base` when relative.
fn normalized(path: &Path, base: &Path) -> PathBuf {
    let joined = if path.is_absolute() {
        path.to_path_buf()
    } else {
        base.join(path)
    };
    let mut out = PathBuf::new();
    for component in joined.components() {
        match component {
            Component::ParentDir => {
                out.pop();
            }
            Component::CurDir => {}
            c => out.push(c),
        }
    }
    out
}

/// Whether `path` lies inside the folder `dir` once both are resolved (symbolic links in their
/// folders followed), and is not `dir` itself or one of the run's own files.
fn inside(path: &Path, dir: &Path) -> bool {
    let (Ok(dir), Some(parent), Some(name)) = (dir.canonicalize(), path.parent(), path.file_name())
    else {
        return false;
    };
    let Ok(parent) = parent.canonicalize() else {
        return false;
    };
    parent.starts_with(&dir) && !(parent == dir && (name == "checkpoint.json" || name == "lock"))
}

/// What kind of file an output is, recognised by its first bytes: a run's own file outside the
/// run directory must be of its kind as well as hold the bytes the run wrote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputKind {
    /// A JSON file with this `"format"` (e.g. `nac-sim policy`).
    Json(&'static str),
    /// A Rerun recording (`RRF2` magic).
    Recording,
}

impl OutputKind {
    /// Whether the file at `path` is of this kind.
    fn recognises(self, path: &Path) -> bool {
        match self {
            OutputKind::Recording => {
                let mut magic = [0u8; 4];
                std::fs::File::open(path)
                    .and_then(|mut f| f.read_exact(&mut magic))
                    .is_ok_and(|()| &magic == b"RRF2")
            }
            OutputKind::Json(format) => {
                crate::files::peek_str(path, "/format").is_ok_and(|f| f.as_deref() == Some(format))
            }
        }
    }
}

/// Where a resumed run may write an output its checkpoint names.
pub struct ResumeCheck<'a> {
    /// The checkpoint file (named in every refusal).
    pub checkpoint: &'a Path,
    /// The run directory (the checkpoint's folder).
    pub run_dir: &'a Path,
    /// What the checkpoint says the run wrote.
    pub outputs: &'a RunOutputs,
}

impl ResumeCheck<'_> {
    /// `path`, the checkpoint's output `field` (e.g. `outputs.policy`), resolved against the run
    /// directory when relative, if the resumed run may write it: inside the run directory (a
    /// regular file or nothing), or a file whose bytes are what this run wrote there (its digest
    /// in [`RunOutputs::written`]) and of the output's `kind`. `flag` names the option that
    /// writes elsewhere.
    pub fn output(
        &self,
        field: &str,
        path: &Path,
        kind: OutputKind,
        flag: &str,
    ) -> Result<PathBuf> {
        let path = normalized(path, self.run_dir);
        let refuse = |why: String| Error::Json {
            path: self.checkpoint.to_path_buf(),
            message: format!(
                "{field} names {} {why}; a resumed run writes only inside its run directory or \
                 over a file it wrote before (give {flag} to write elsewhere)",
                path.display()
            ),
        };
        let found = digest(&path).map_err(|e| refuse(format!("({e})")))?;
        if path.file_name().is_none() {
            return Err(refuse("(not a file)".into()));
        }
        if inside(&path, self.run_dir) {
            return Ok(path);
        }
        match (found, self.outputs.written.get(&path)) {
            (Some(now), Some(wrote)) if &now == wrote && kind.recognises(&path) => Ok(path),
            (Some(_), Some(_)) => Err(refuse(
                "outside the run directory, and the file there is not the one this run wrote"
                    .into(),
            )),
            (Some(_), None) => Err(refuse(
                "outside the run directory, a file this run did not write".into(),
            )),
            (None, Some(_)) => Err(refuse(
                "outside the run directory, where the file this run wrote is gone".into(),
            )),
            (None, None) => Err(refuse(
                "outside the run directory, where this run wrote nothing".into(),
            )),
        }
    }

    /// A new file `path` of this resumed part (its recording `<rrd>.from-update-N.rrd`) beside
    /// the checked output `beside`: nothing there yet, or what this run wrote there.
    pub fn sibling(
        &self,
        field: &str,
        path: &Path,
        kind: OutputKind,
        flag: &str,
    ) -> Result<PathBuf> {
        match digest(path) {
            Ok(None) => Ok(path.to_path_buf()),
            _ => self.output(field, path, kind, flag),
        }
    }
}

/// Records in `outputs` the digest of each file in `paths` as it is now (after this run wrote
/// it); a path with nothing there is dropped from the record.
pub fn record_written<'p>(
    outputs: &mut RunOutputs,
    paths: impl IntoIterator<Item = &'p Path>,
) -> Result<()> {
    for path in paths {
        match digest(path)? {
            Some(d) => {
                outputs.written.insert(path.to_path_buf(), d);
            }
            None => {
                outputs.written.remove(path);
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const POLICY: OutputKind = OutputKind::Json("nac-sim policy");
    const SUMMARY: OutputKind = OutputKind::Json("nac-sim summary");

    fn check<'a>(dir: &'a Path, checkpoint: &'a Path, outputs: &'a RunOutputs) -> ResumeCheck<'a> {
        ResumeCheck {
            checkpoint,
            run_dir: dir,
            outputs,
        }
    }

    #[test]
    fn only_the_run_directory_and_the_runs_own_files_may_be_written() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        std::fs::create_dir(&run).unwrap();
        let cp = run.join("checkpoint.json");
        let mine = tmp.path().join("policy.json");
        let theirs = tmp.path().join("important.txt");
        std::fs::write(&mine, r#"{"format": "nac-sim policy"}"#).unwrap();
        std::fs::write(&theirs, "the user's words").unwrap();
        let mut outputs = RunOutputs::default();
        record_written(&mut outputs, [mine.as_path()]).unwrap();
        let c = check(&run, &cp, &outputs);

        assert!(
            c.output("outputs.policy", &mine, POLICY, "--policy-out")
                .is_ok()
        );
        assert!(
            c.output("outputs.summary", &run.join("s.json"), SUMMARY, "--summary")
                .is_ok()
        );
        assert_eq!(
            c.output("outputs.summary", Path::new("s.json"), SUMMARY, "--summary")
                .unwrap(),
            run.join("s.json"),
            "a relative path is the run directory's"
        );
        let err = c
            .output("outputs.policy", &theirs, POLICY, "--policy-out")
            .unwrap_err();
        let text = err.to_string();
        assert!(
            text.contains("outputs.policy") && text.contains("important.txt"),
            "{text}"
        );
        assert!(
            text.contains("checkpoint.json") && text.contains("--policy-out"),
            "{text}"
        );
        for escape in ["../important.txt", "../run/../important.txt"] {
            assert!(
                c.output("outputs.policy", Path::new(escape), POLICY, "--policy-out")
                    .is_err()
            );
        }
        // The run's own files, the run directory itself, a new file elsewhere.
        for bad in [
            cp.clone(),
            run.join("lock"),
            run.clone(),
            tmp.path().join("new.json"),
        ] {
            assert!(
                c.output("outputs.summary", &bad, SUMMARY, "--summary")
                    .is_err(),
                "{bad:?}"
            );
        }
        // A file with the run's digest but not of the output's kind (a forged digest of the
        // user's file): refused.
        let mut forged = RunOutputs::default();
        record_written(&mut forged, [theirs.as_path()]).unwrap();
        let f = check(&run, &cp, &forged);
        assert!(
            f.output("outputs.policy", &theirs, POLICY, "--policy-out")
                .is_err()
        );
        // The run's file changed since (now someone else's): refused.
        std::fs::write(&mine, "edited by the user").unwrap();
        assert!(
            c.output("outputs.policy", &mine, POLICY, "--policy-out")
                .is_err()
        );
    }

    #[cfg(unix)]
    #[test]
    fn a_link_inside_the_run_directory_is_not_followed_out_of_it() {
        let tmp = tempfile::tempdir().unwrap();
        let run = tmp.path().join("run");
        std::fs::create_dir(&run).unwrap();
        let theirs = tmp.path().join("important.txt");
        std::fs::write(&theirs, "the user's words").unwrap();
        std::os::unix::fs::symlink(&theirs, run.join("summary.json")).unwrap();
        std::os::unix::fs::symlink(tmp.path(), run.join("up")).unwrap();
        let outputs = RunOutputs::default();
        let cp = run.join("checkpoint.json");
        let c = check(&run, &cp, &outputs);
        assert!(
            c.output(
                "outputs.summary",
                &run.join("summary.json"),
                SUMMARY,
                "--summary"
            )
            .is_err()
        );
        assert!(
            c.output(
                "outputs.summary",
                &run.join("up/important.txt"),
                SUMMARY,
                "--summary"
            )
            .is_err()
        );
    }

    #[test]
    fn digests_are_sha256() {
        let tmp = tempfile::tempdir().unwrap();
        let f = tmp.path().join("abc");
        std::fs::write(&f, "abc").unwrap();
        assert_eq!(
            digest(&f).unwrap().unwrap(),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(digest(&tmp.path().join("none")).unwrap(), None);
    }
}
