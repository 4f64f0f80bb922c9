//! A crate outside nac-sim's workspace that depends on it builds and runs a swing
//! (`examples/dependent`: a path dependency and the one `[patch.crates-io]` line a dependent
//! adds, docs/architecture.md).
//!
//! The crate is built in a temporary folder as a user's project would be, beside a copy of the
//! repository (as a user's clone; a copy also keeps its build apart from this one's, whose
//! crates at the repository's own path it would otherwise rebuild). So that the build reuses
//! this build's compiled registry dependencies instead of compiling Rerun afresh (a cold build
//! takes about 15 min), it shares the target folder and the lock file and takes the
//! repository's `[profile.*]` tables (a dependent's own profiles apply to its build; these are
//! the ones the artifacts were built with). Only Rapier, nac-sim and the crate itself compile
//! (about 2 min on 2 cores).

use std::path::Path;
use std::process::Command;

use super::common;

#[test]
fn a_crate_outside_the_workspace_depends_on_nac_sim_and_swings() {
    let root = common::root().canonicalize().unwrap();
    let example = root.join("examples/dependent");
    // This build's target folder (the binary's grandparent: `CARGO_TARGET_DIR` when set), and a
    // fixed place in it, so that a second run rebuilds only what changed.
    let target = Path::new(env!("CARGO_BIN_EXE_nac-sim"))
        .ancestors()
        .nth(2)
        .expect("the binary lies in <target>/release")
        .to_path_buf();
    let work = target.join("as-dependency");
    let clone = work.join("nac-sim");
    copy_tree(&root, &clone);
    let dir = work.join("dependent");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let dir = dir.as_path();
    let manifest = std::fs::read_to_string(example.join("Cargo.toml"))
        .unwrap()
        .replace("../..", "../nac-sim");
    assert!(
        manifest.contains("[patch.crates-io]") && manifest.contains("rapier3d"),
        "the example names the one line a dependent adds"
    );
    let root_manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let profiles = &root_manifest[root_manifest
        .find("[profile.release]")
        .expect("the repository's release profile")..];
    write_if_changed(
        &dir.join("Cargo.toml"),
        format!("{manifest}\n{profiles}").as_bytes(),
    );
    write_if_changed(
        &dir.join("src/main.rs"),
        &std::fs::read(example.join("src/main.rs")).unwrap(),
    );
    write_if_changed(
        &dir.join("Cargo.lock"),
        &std::fs::read(root.join("Cargo.lock")).unwrap(),
    );

    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(&cargo);
    build
        .args(["build", "--release", "--offline", "--quiet"])
        .current_dir(dir);
    // The variables cargo sets for this test process (CARGO_MANIFEST_DIR, CARGO_PKG_*, …) are
    // not a user's: build scripts that track them (ring's) would rebuild, here and then again
    // in the next build of the repository.
    for (name, _) in std::env::vars_os() {
        if name
            .to_str()
            .is_some_and(|n| n.starts_with("CARGO_") && n != "CARGO_HOME")
        {
            build.env_remove(name);
        }
    }
    let build = build.env("CARGO_TARGET_DIR", &target).output().unwrap();
    assert!(
        build.status.success(),
        "the dependent crate does not build:\n{}",
        common::stderr(&build)
    );
    let run = Command::new(target.join("release/nac-sim-dependent"))
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", common::stderr(&run));
    let distance = String::from_utf8_lossy(&run.stdout).trim().to_string();

    let out = common::nac_sim(dir, &["swing", "--no-rrd", "--summary", "s.json"]);
    // (the binary of this build, for the distance to compare with)
    assert!(out.status.success(), "{}", common::stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("s.json")).unwrap()).unwrap();
    let expected = format!("{:.4}", summary["flight_distance_m"].as_f64().unwrap());
    assert_eq!(
        distance, expected,
        "the dependent's swing is not the binary's"
    );
}

/// Writes `bytes` to `path` unless it holds them already (so that cargo sees no change).
fn write_if_changed(path: &Path, bytes: &[u8]) {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return;
    }
    std::fs::write(path, bytes).unwrap();
}

/// Copies the repository at `from` to `to`, without its build folders and its git database;
/// files that are already there unchanged are left alone, and what `from` no longer has (a
/// file moved since an earlier copy) is removed.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(to).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if name == "target" || from.join(&name).exists() {
            continue;
        }
        if entry.file_type().unwrap().is_dir() {
            std::fs::remove_dir_all(entry.path()).unwrap();
        } else {
            std::fs::remove_file(entry.path()).unwrap();
        }
    }
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let name = entry.file_name();
        if name == "target" || name == ".git" || name == "__pycache__" {
            continue;
        }
        let path = entry.path();
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&path, &to.join(&name));
        } else if entry.file_type().unwrap().is_file() {
            write_if_changed(&to.join(&name), &std::fs::read(&path).unwrap());
        }
    }
}
