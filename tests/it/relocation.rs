//! nac-sim runs anywhere with only its binary: the shipped arm, its demonstration, the plot font
//! and the MuJoCo script are compiled in (`nac_sim::assets`).
//!
//! The test meets the binary as a user on a cluster node or in a container does: copied out of
//! the checkout into a temporary folder, run from another folder with another `HOME`, and the
//! checkout itself hidden behind an empty folder in a private mount namespace (`unshare -m`,
//! root only), so that any path compiled into the binary (the checkout's, through
//! `CARGO_MANIFEST_DIR`) leads nowhere. Every default command runs, and the swing's summary is
//! the one the binary gives in the checkout. Where the namespace cannot be made (not root, no
//! `unshare`) the test says so and skips, unless `NAC_SIM_REQUIRE_RELOCATION=1` (`.ci/run` sets
//! it where it runs as root).

use std::path::Path;
use std::process::Command;

use super::common;

/// Whether a private mount namespace with a bind mount can be made here; or a note why not.
fn namespaces(scratch: &Path) -> Result<(), String> {
    let (a, b) = (scratch.join("a"), scratch.join("b"));
    for dir in [&a, &b] {
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
    }
    let out = Command::new("unshare")
        .arg("-m")
        .args(["mount", "--bind"])
        .args([&a, &b])
        .output()
        .map_err(|e| format!("no unshare: {e}"))?;
    if out.status.success() {
        Ok(())
    } else {
        Err(format!(
            "unshare -m mount --bind failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ))
    }
}

/// The commands a user runs first, each with only its defaults and short sizes.
const COMMANDS: &[&str] = &[
    "swing --summary swing.json --rrd swing.rrd",
    "swing --no-rrd --summary plain.json",
    "baseball --episodes 8 --threads 2 --summary baseball.json",
    "swing --policy baseball_policy.json --no-rrd",
    "baseball --resume baseball_run --no-rrd",
    "baseball --print-config",
    "demo --out demo.json",
    "swing --demo demo.json --no-rrd",
    "flight --speed 40 --launch-angle 30 --backspin-rpm 2000",
    "lqr --episodes 40 --no-rrd",
    "cartpole --episodes 40 --no-rrd",
    "toy --episodes 60 --no-rrd",
    "compare --task toy --seeds 2 --episodes 60 --out compare_toy",
    "bench swing --repeats 1",
];

#[test]
fn the_binary_runs_every_default_command_with_the_checkout_hidden() {
    let tmp = tempfile::tempdir().unwrap();
    if let Err(why) = namespaces(&tmp.path().join("probe")) {
        assert!(
            std::env::var_os("NAC_SIM_REQUIRE_RELOCATION").is_none(),
            "NAC_SIM_REQUIRE_RELOCATION is set but {why}"
        );
        eprintln!("SKIPPED: the relocation test needs a private mount namespace ({why})");
        return;
    }
    let (bin, work, home, empty) = (
        tmp.path().join("bin"),
        tmp.path().join("work"),
        tmp.path().join("home"),
        tmp.path().join("empty"),
    );
    for dir in [&bin, &work, &home, &empty] {
        std::fs::create_dir(dir).unwrap();
    }
    let binary = bin.join("nac-sim");
    std::fs::copy(env!("CARGO_BIN_EXE_nac-sim"), &binary).unwrap();
    let checkout = common::root().canonicalize().unwrap();
    assert!(
        !tmp.path().starts_with(&checkout),
        "the temporary folder must lie outside the checkout"
    );

    let mut script = format!(
        "set -e\nmount --bind '{}' '{}'\ntest ! -e '{}/Cargo.toml'\ncd '{}'\n",
        empty.display(),
        checkout.display(),
        checkout.display(),
        work.display()
    );
    for command in COMMANDS {
        script.push_str(&format!(
            "echo '>>> nac-sim {command}'\n'{}' {command}\n",
            binary.display()
        ));
    }
    let out = Command::new("unshare")
        .args(["-m", "sh", "-c", &script])
        .env("HOME", &home)
        .env_remove("ROS_PACKAGE_PATH")
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "a default command failed with the checkout hidden ({}):\n{}\n{}",
        out.status,
        stdout.lines().rev().take(30).collect::<Vec<_>>().join("\n"),
        common::stderr(&out)
    );
    for command in COMMANDS {
        assert!(
            stdout.contains(&format!(">>> nac-sim {command}")),
            "{command} did not run"
        );
    }
    for file in [
        "swing.json",
        "swing.rrd",
        "baseball.rrd",
        "baseball_policy.json",
        "baseball_run/checkpoint.json",
        "demo.json",
        "compare_toy/compare.png",
        "compare_toy/compare.json",
    ] {
        assert!(work.join(file).is_file(), "{file} was not written");
    }

    // The same swing as the binary gives beside the checkout, to the last digit.
    let beside = tempfile::tempdir().unwrap();
    let here = common::nac_sim(
        beside.path(),
        &["swing", "--no-rrd", "--summary", "plain.json"],
    );
    assert!(here.status.success(), "{}", common::stderr(&here));
    let read = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join("plain.json")).unwrap()).unwrap()
    };
    let (hidden, visible) = (read(&work), read(beside.path()));
    assert_eq!(hidden["flight_distance_m"], visible["flight_distance_m"]);
    assert_eq!(hidden["urdf"], "urdf/arm7.urdf");
    assert_eq!(
        hidden, visible,
        "the swing's summary depends on where it ran"
    );
}

/// No library or binary source finds a file through the path of the checkout it was built in.
#[test]
fn no_source_reads_files_through_the_build_path() {
    let mut offenders = Vec::new();
    let mut stack = vec![
        common::root().join("src"),
        common::root().join("python/src"),
    ];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs")
                && std::fs::read_to_string(&path)
                    .unwrap()
                    .contains(concat!("CARGO_", "MANIFEST_DIR"))
            {
                offenders.push(path);
            }
        }
    }
    assert!(offenders.is_empty(), "{offenders:?} use the build path");
}
