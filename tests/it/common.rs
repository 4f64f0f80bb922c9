//! Helpers shared by the integration tests.

use std::path::PathBuf;
use std::process::{Command, Output};
use std::sync::Arc;

use nac_sim::tasks::baseball::{SwingConfig, SwingSetup};

/// The repository's root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The shipped arm.
pub fn arm_urdf() -> PathBuf {
    root().join("urdf/arm7.urdf")
}

/// The default swing setup (the shipped arm and demonstration).
pub fn default_setup() -> Arc<SwingSetup> {
    SwingSetup::load(SwingConfig::default()).expect("default setup loads")
}

/// Runs the `nac-sim` binary with `args` in `dir`.
pub fn nac_sim(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("nac-sim runs")
}

/// Standard error of a finished command as text.
pub fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Whether some run directory under a comparison's `partial` folder holds a checkpoint.
pub fn a_pair_checkpointed(partial: &std::path::Path) -> bool {
    std::fs::read_dir(partial).is_ok_and(|d| {
        d.filter_map(|e| e.ok())
            .any(|e| e.path().join("checkpoint.json").exists())
    })
}

/// Sends `signal` (e.g. `libc::SIGINT`) to the child process `child`; whether it was delivered.
pub fn send_signal(child: &std::process::Child, signal: i32) -> bool {
    // SAFETY: kill(2) with a pid this test spawned and still holds; no memory is shared.
    #[allow(unsafe_code)]
    let status = unsafe { libc::kill(child.id() as i32, signal) };
    status == 0
}

/// The `example-robot-data` share folder (`NAC_SIM_ROBOT_DATA`, by default
/// `target/robot-data/example-robot-data`), or `None` (with a note) where it was not fetched;
/// a test failure instead where `NAC_SIM_REQUIRE_ROBOT_DATA` is set.
pub fn robot_data() -> Option<PathBuf> {
    let dir = std::env::var_os("NAC_SIM_ROBOT_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target/robot-data/example-robot-data"));
    if ["ur_description", "human_description"]
        .iter()
        .all(|robot| dir.join("robots").join(robot).is_dir())
    {
        return Some(dir);
    }
    assert!(
        std::env::var_os("NAC_SIM_REQUIRE_ROBOT_DATA").is_none(),
        "NAC_SIM_REQUIRE_ROBOT_DATA is set but {} holds no robots",
        dir.display()
    );
    eprintln!(
        "note: real robot descriptions not fetched (scripts/fetch-robot-data.sh target/robot-data); skipped"
    );
    None
}

/// The first interpreter named by the environment variables `vars` that imports `module`, or
/// `None` with a note naming `what` skips; the variable `require` set turns the note into a failure.
fn python_with(module: &str, vars: &[&str], require: &str, what: &str) -> Option<String> {
    let python = vars.iter().find_map(|v| std::env::var(v).ok());
    let works = python.as_ref().is_some_and(|p| {
        std::process::Command::new(p)
            .args(["-c", &format!("import {module}")])
            .output()
            .is_ok_and(|o| o.status.success())
    });
    if works {
        return python;
    }
    assert!(
        std::env::var_os(require).is_none(),
        "{require} is set but {python:?} cannot import {module}"
    );
    eprintln!("note: no Python with {module} ({}); {what} skip", vars[0]);
    None
}

/// The Python interpreter with MuJoCo (`NAC_SIM_MUJOCO_PYTHON`, else Pinocchio's), or `None`
/// (with a note); `NAC_SIM_REQUIRE_MUJOCO` turns the note into a failure.
pub fn mujoco() -> Option<String> {
    python_with(
        "mujoco",
        &["NAC_SIM_MUJOCO_PYTHON", "NAC_SIM_PINOCCHIO_PYTHON"],
        "NAC_SIM_REQUIRE_MUJOCO",
        "the MuJoCo reference tests",
    )
}

/// The Python interpreter with Pinocchio, or `None` (with a note).
pub fn pinocchio() -> Option<String> {
    python_with(
        "pinocchio",
        &["NAC_SIM_PINOCCHIO_PYTHON"],
        "NAC_SIM_REQUIRE_PINOCCHIO",
        "the Pinocchio reference tests",
    )
}

/// Every file under `dir` (links not followed) with its bytes, or for a link its target: what
/// must be the same, byte for byte, after a command that was not asked to touch it.
pub fn snapshot(dir: &std::path::Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    let mut out = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in std::fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let meta = std::fs::symlink_metadata(&path).unwrap();
            if meta.file_type().is_symlink() {
                let target = std::fs::read_link(&path).unwrap();
                out.insert(path, format!("-> {}", target.display()).into_bytes());
            } else if meta.is_dir() {
                stack.push(path);
            } else if meta.is_file() {
                out.insert(path.clone(), std::fs::read(&path).unwrap());
            }
        }
    }
    out
}

/// Runs `nac-sim ARGS` in `dir` and asserts that it is refused with exit code 2 and a message
/// that names `culprit`.
pub fn assert_refused(dir: &std::path::Path, args: &[&str], culprit: &str) {
    let out = nac_sim(dir, args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    assert!(stderr(&out).contains(culprit), "{}", stderr(&out));
}
