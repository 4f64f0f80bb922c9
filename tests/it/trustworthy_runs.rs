//! Trustworthy runs: a run interrupted by a real signal resumes to exactly the summary of an
//! uninterrupted one; every class of bad input gets exit code 2, one line naming the culprit,
//! and leaves existing outputs untouched; a diverging simulation is counted, not fed to the
//! learner.

use crate::common;

use std::fs;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const RUN: [&str; 6] = ["--episodes", "300", "--rollouts", "60", "--seed", "3"];

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

fn without_wall_time(mut v: serde_json::Value) -> serde_json::Value {
    let o = v.as_object_mut().unwrap();
    o.remove("wall_s");
    o.remove("threads");
    v
}

#[test]
fn a_run_interrupted_by_sigint_resumes_to_the_uninterrupted_summary() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let mut args = vec![
        "baseball",
        "--no-rrd",
        "--summary",
        "full.json",
        "--run-dir",
        "full_run",
        "--policy-out",
        "full_policy.json",
    ];
    args.extend_from_slice(&RUN);
    let out = common::nac_sim(p, &args);
    assert!(out.status.success(), "{}", common::stderr(&out));

    let mut args = vec![
        "baseball",
        "--rrd",
        "part.rrd",
        "--summary",
        "part.json",
        "--run-dir",
        "run",
        "--policy-out",
        "part_policy.json",
    ];
    args.extend_from_slice(&RUN);
    let child = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(&args)
        .current_dir(p)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait until two updates are checkpointed, then interrupt.
    let checkpoint = p.join("run/checkpoint.json");
    let start = Instant::now();
    loop {
        let update = fs::read(&checkpoint)
            .ok()
            .and_then(|b| serde_json::from_slice::<serde_json::Value>(&b).ok())
            .and_then(|v| v["run"]["update"].as_u64())
            .unwrap_or(0);
        if update >= 2 {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no checkpoint appeared"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: sending a signal to our own child process.
    assert!(common::send_signal(&child, libc::SIGINT));
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", common::stderr(&out));
    let err = common::stderr(&out);
    assert!(
        err.contains("interrupted after update") && err.contains("--resume run"),
        "{err}"
    );
    let part = json(&p.join("part.json"));
    assert_eq!(part["complete"], false);
    let done = part["updates"].as_u64().unwrap();
    assert!((2..5).contains(&done), "stopped after update {done}");
    assert!(
        fs::metadata(p.join("part.rrd")).unwrap().len() > 1000,
        "a flushed recording"
    );
    assert!(!p.join("part.rrd.partial").exists());
    // The policy so far, written as the run stopped (not the final one).
    let part_policy = json(&p.join("part_policy.json"));
    assert_eq!(part_policy["format"], "nac-sim policy");
    assert_ne!(
        fs::read(p.join("part_policy.json")).unwrap(),
        fs::read(p.join("full_policy.json")).unwrap()
    );

    let out = common::nac_sim(
        p,
        &[
            "baseball",
            "--resume",
            "run",
            "--rrd",
            "part.rrd",
            "--summary",
            "resumed.json",
            "--policy-out",
            "resumed_policy.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(p.join(format!("part.from-update-{done}.rrd")).exists());
    let full = json(&p.join("full.json"));
    let resumed = json(&p.join("resumed.json"));
    assert_eq!(resumed["complete"], true);
    assert_eq!(without_wall_time(resumed), without_wall_time(full));
    assert_eq!(
        fs::read(p.join("resumed_policy.json")).unwrap(),
        fs::read(p.join("full_policy.json")).unwrap()
    );
}

/// Writes a variant of the shipped arm with `from` replaced by `to`.
fn arm_variant(dir: &Path, name: &str, from: &str, to: &str) -> String {
    let text = fs::read_to_string(common::arm_urdf()).unwrap();
    assert!(text.contains(from), "{from}");
    fs::write(dir.join(name), text.replacen(from, to, 1)).unwrap();
    name.to_string()
}

#[test]
fn a_robot_that_fails_after_it_loads_says_what_loading_it_warned_about() {
    // The head drawn from a mesh that is not there (a warning: it is drawn as its collision
    // shapes), then a bat the wrist cannot hold: the one-line error names the joint and also
    // carries the warning, which would otherwise be lost with the robot.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let urdf = arm_variant(
        p,
        "headless.urdf",
        r#"<geometry><sphere radius="0.11"/></geometry>"#,
        r#"<geometry><mesh filename="missing_head.stl"/></geometry>"#,
    );
    fs::write(
        p.join("heavy_bat.json"),
        r#"{"scene":{"bat":{"length":0.84,"mass":5.0,"barrel_radius":0.033,"balance_point":0.55}}}"#,
    )
    .unwrap();
    let out = common::nac_sim(
        p,
        &[
            "swing",
            "--urdf",
            &urdf,
            "--config",
            "heavy_bat.json",
            "--no-rrd",
        ],
    );
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    assert!(
        err.contains("cannot hold") && err.contains("wrist_pitch"),
        "{err}"
    );
    assert!(
        err.contains("warned:") && err.contains("missing_head.stl"),
        "{err}"
    );
}

#[test]
fn every_class_of_bad_input_is_named_with_exit_code_2_and_outputs_stay() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let prismatic = arm_variant(
        p,
        "prismatic.urdf",
        r#"<joint name="elbow" type="revolute">"#,
        r#"<joint name="elbow" type="prismatic">"#,
    );
    fs::copy(
        common::root().join("assets/demo_swing.json"),
        p.join("demo_copy.json"),
    )
    .unwrap();
    let outputs = [
        "baseball.rrd",
        "baseball_policy.json",
        "summary.json",
        "swing.rrd",
    ];
    for o in outputs {
        fs::write(p.join(o), format!("precious {o}")).unwrap();
    }
    let urdfs = [
        (
            arm_variant(p, "malformed.urdf", "</robot>", ""),
            "malformed URDF",
        ),
        (
            arm_variant(
                p,
                "missing_link.urdf",
                r#"<child link="hand"/>"#,
                r#"<child link="palm"/>"#,
            ),
            "'palm'",
        ),
        (
            arm_variant(
                p,
                "cycle.urdf",
                "</robot>",
                r#"<joint name="loop" type="fixed"><parent link="hand"/><child link="torso"/></joint></robot>"#,
            ),
            "cycle",
        ),
        (
            arm_variant(
                p,
                "ball_joint.urdf",
                r#"<joint name="elbow" type="revolute">"#,
                r#"<joint name="elbow" type="ball">"#,
            ),
            "type 'ball'",
        ),
        (
            arm_variant(
                p,
                "nan_mass.urdf",
                r#"<mass value="2.24"/>"#,
                r#"<mass value="NaN"/>"#,
            ),
            "'upper_arm' <inertial> mass is 'NaN', not a finite number",
        ),
        (
            arm_variant(p, "inertia.urdf", r#"ixx="0.002268""#, r#"ixx="-0.002268""#),
            "negative principal moment",
        ),
        (
            arm_variant(
                p,
                "negative.urdf",
                r#"<mass value="1.28"/>"#,
                r#"<mass value="-1.28"/>"#,
            ),
            "mass -1.28",
        ),
        (
            {
                // The default end link, 'hand', renamed everywhere: the arm loads, but has no
                // link of the configured name.
                let text = fs::read_to_string(common::arm_urdf()).unwrap();
                fs::write(
                    p.join("no_hand.urdf"),
                    text.replace(r#""hand""#, r#""palm""#),
                )
                .unwrap();
                "no_hand.urdf".to_string()
            },
            "'hand'",
        ),
    ];
    for (file, text) in [
        ("rate.json", r#"{"swing": {"control": {"rate_hz": 300}}}"#),
        (
            "unknown.json",
            r#"{"swing": {"scene": {"tee_hieght": 0.8}}}"#,
        ),
        ("range.json", r#"{"swing": {"scene": {"tee_height": 30}}}"#),
        (
            "coriolis.json",
            r#"{"swing": {"scene": {"coriolis_refresh": 0}}}"#,
        ),
        (
            "saturation.json",
            r#"{"swing": {"scene": {"actuators": {"saturation_band": 0.9}}}}"#,
        ),
        ("backoff.json", r#"{"train": {"exploration_backoff": 1.5}}"#),
        (
            "backoff_without_halving.json",
            r#"{"train": {"exploration_backoff": 0.5, "step_halving": false}}"#,
        ),
        (
            "line_search_without_halving.json",
            r#"{"train": {"line_search": [1, 0.5], "step_halving": false}}"#,
        ),
        (
            "line_search_factor.json",
            r#"{"train": {"line_search": [1, -0.5]}}"#,
        ),
        (
            "power_sigma.json",
            r#"{"learner": {"algorithm": "power"}, "learn_sigma": true}"#,
        ),
    ] {
        fs::write(p.join(file), text).unwrap();
    }
    let mut cases: Vec<(Vec<String>, String)> = Vec::new();
    for (file, culprit) in &urdfs {
        cases.push((
            vec!["swing".into(), "--urdf".into(), file.clone()],
            culprit.to_string(),
        ));
        let config = format!("{file}.json");
        fs::write(
            p.join(&config),
            format!(r#"{{"swing": {{"scene": {{"urdf": "{file}"}}}}}}"#),
        )
        .unwrap();
        cases.push((
            vec!["baseball".into(), "--config".into(), config],
            culprit.to_string(),
        ));
    }
    for (args, culprit) in [
        (vec!["baseball", "--rollouts", "0"], "--rollouts"),
        (vec!["baseball", "--step-size", "-1"], "--step-size"),
        (vec!["baseball", "--step-size", "NaN"], "--step-size"),
        (vec!["cartpole", "--step-size", "nan"], "--step-size"),
        // Fields are named as the user wrote them in the file: under `swing.` for baseball.
        (
            vec!["baseball", "--config", "rate.json"],
            "invalid swing.control.rate_hz",
        ),
        (vec!["baseball", "--config", "unknown.json"], "tee_hieght"),
        (
            vec!["baseball", "--config", "range.json"],
            "invalid swing.scene.tee_height",
        ),
        (
            vec!["baseball", "--config", "coriolis.json"],
            "invalid swing.scene.coriolis_refresh",
        ),
        (
            vec!["baseball", "--config", "saturation.json"],
            "invalid swing.scene.actuators.saturation_band",
        ),
        (
            vec!["baseball", "--config", "backoff.json"],
            "invalid train.exploration_backoff",
        ),
        (
            vec!["baseball", "--config", "backoff_without_halving.json"],
            "turn step_halving on",
        ),
        (
            vec!["baseball", "--config", "line_search_without_halving.json"],
            "invalid train.line_search",
        ),
        (
            vec!["baseball", "--config", "line_search_factor.json"],
            "invalid train.line_search",
        ),
        (
            vec!["baseball", "--config", "power_sigma.json"],
            "invalid learn_sigma",
        ),
        (vec!["baseball", "--resume", "no_such_run"], "no_such_run"),
        // An output in a directory that does not exist is refused before the run, not after.
        (
            vec!["baseball", "--policy-out", "no_such_dir/policy.json"],
            "no directory",
        ),
        (
            vec!["baseball", "--summary", "no_such_dir/summary.json"],
            "no_such_dir/summary.json",
        ),
        (
            vec!["swing", "--policy", "no_such_policy.json"],
            "no_such_policy.json",
        ),
        // A prismatic elbow is held at zero, so a demonstration named for the arm no longer
        // fits it (the default one would be replaced by a generated one).
        (
            vec!["swing", "--urdf", &prismatic, "--demo", "demo_copy.json"],
            "but the robot's joints are",
        ),
    ] {
        cases.push((
            args.iter().map(|s| s.to_string()).collect(),
            culprit.to_string(),
        ));
    }
    for (args, culprit) in cases {
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        let out = common::nac_sim(p, &refs);
        let err = common::stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&culprit),
            "{args:?} should name {culprit}: {err}"
        );
        assert_eq!(
            err.trim_end().lines().count(),
            1,
            "{args:?}: one line, got {err}"
        );
        for o in outputs {
            assert_eq!(
                fs::read_to_string(p.join(o)).unwrap(),
                format!("precious {o}"),
                "{args:?} touched {o}"
            );
        }
        assert!(!p.join("baseball.rrd.partial").exists());
    }
}

#[test]
fn diverging_swings_are_counted_and_never_poison_the_learner() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    // An arm of dust: every link a milligram with no inertia to speak of, no collision shapes to
    // strike, no speed limit and a million N·m at any speed, swinging a 1 g bat: under
    // exploration its motors spin it past 1000 rad/s, which the simulator detects as divergence
    // (mass floors keep the multibody itself well posed, so it takes all of this). Driven by motor
    // rows: the default implicit PD drive is unconditionally stable and tracks even this arm.
    let text = fs::read_to_string(common::arm_urdf()).unwrap();
    let mut feather = String::new();
    let mut rest = text.as_str();
    // Drop every <collision>…</collision> block.
    while let Some(start) = rest.find("<collision>") {
        feather.push_str(&rest[..start]);
        let end = rest[start..].find("</collision>").unwrap() + start + "</collision>".len();
        rest = &rest[end..];
    }
    feather.push_str(rest);
    let replace_attr = |text: &str, tag: &str, attr: &str, value: &str| -> String {
        let mut out = String::new();
        let mut rest = text;
        while let Some(i) = rest.find(tag) {
            let close = rest[i..].find("/>").unwrap() + i;
            out.push_str(&rest[..i]);
            let element = &rest[i..close];
            let new = match element.find(&format!("{attr}=\"")) {
                Some(a) => {
                    let from = a + attr.len() + 2;
                    let to = element[from..].find('"').unwrap() + from;
                    format!("{}{value}{}", &element[..from], &element[to..])
                }
                None => element.to_string(),
            };
            out.push_str(&new);
            rest = &rest[close..];
        }
        out.push_str(rest);
        out
    };
    let feather = replace_attr(&feather, "<mass ", "value", "0.000001");
    let feather = ["ixx", "iyy", "izz"]
        .iter()
        .fold(feather, |t, a| replace_attr(&t, "<inertia ", a, "1e-12"));
    let feather = replace_attr(&feather, "<limit ", "velocity", "1000000");
    let feather = replace_attr(&feather, "<limit ", "effort", "1000000");
    assert_ne!(feather, text);
    fs::write(p.join("feather.urdf"), feather).unwrap();
    // Speeds beyond any actuator's, given as the user's own (the file's would be refused as
    // placeholders).
    let mut config: serde_json::Value = serde_json::from_str(r#"{"swing": {"scene": {"urdf": "feather.urdf", "bat": {"length": 0.84, "mass": 0.001, "barrel_radius": 0.033, "balance_point": 0.56, "transverse_moi": 1e-9, "roll_moi": 1e-12}, "actuators": {"torque_velocity": {"kind": "constant"}, "drive": "motor_rows"}, "solver_iterations": 4}}}"#).unwrap();
    let limits: serde_json::Map<String, serde_json::Value> =
        nac_sim::sim::model::SHIPPED_ARM_JOINTS
            .iter()
            .map(|j| {
                (
                    j.to_string(),
                    serde_json::json!({"effort": 1e6, "velocity": 1e6}),
                )
            })
            .collect();
    config["swing"]["scene"]["joint_limits"] = limits.into();
    fs::write(p.join("feather.json"), config.to_string()).unwrap();
    let out = common::nac_sim(
        p,
        &[
            "baseball",
            "--config",
            "feather.json",
            "--episodes",
            "120",
            "--rollouts",
            "60",
            "--no-rrd",
            "--summary",
            "s.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let s = json(&p.join("s.json"));
    let diverged = s["diverged_rollouts"].as_u64().unwrap();
    assert!(diverged > 0, "some swings diverge: {s}");
    let per_update: u64 = s["curve"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["batch_diverged"].as_u64().unwrap())
        .sum();
    assert_eq!(per_update, diverged);
    assert!(s["final_distance_m"].as_f64().unwrap().is_finite());
    let policy = json(&p.join("baseball_policy.json"));
    assert!(
        policy["policy"]["theta"]
            .as_array()
            .unwrap()
            .iter()
            .all(|v| v.as_f64().unwrap().is_finite())
    );
}

/// A full disk and a device as an output: `/dev/full` gives a clear error naming it
/// and a non-zero exit, earlier outputs stay as they were, and the device is never replaced by a
/// file (an atomic write renames onto its target; as root that would swap out `/dev/full`).
#[test]
fn a_full_disk_is_a_clear_error_and_devices_are_never_replaced() {
    use std::os::unix::fs::FileTypeExt;
    let full = Path::new("/dev/full");
    if !fs::metadata(full).is_ok_and(|m| m.file_type().is_char_device()) {
        eprintln!("note: no /dev/full here; skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    fs::write(p.join("policy.json"), "precious").unwrap();
    for args in [
        vec!["swing", "--no-rrd", "--summary", "/dev/full"],
        vec!["swing", "--no-rrd", "--joints-csv", "/dev/full"],
        vec!["swing", "--rrd", "/dev/full"],
        vec![
            "lqr",
            "--no-rrd",
            "--episodes",
            "40",
            "--summary",
            "/dev/full",
            "--run-dir",
            "r",
        ],
    ] {
        let out = common::nac_sim(p, &args);
        let err = common::stderr(&out);
        assert_ne!(out.status.code(), Some(0), "{args:?}: {err}");
        // Progress lines may come first; the error is one line, last.
        let last = err.trim_end().lines().last().unwrap_or_default();
        assert!(
            last.starts_with("error: ") && last.contains("/dev/full"),
            "{args:?}: {err}"
        );
        assert_eq!(err.matches("error: ").count(), 1, "{args:?}: {err}");
        assert!(
            fs::metadata(full).unwrap().file_type().is_char_device(),
            "{args:?} replaced /dev/full"
        );
    }
    assert_eq!(
        fs::read_to_string(p.join("policy.json")).unwrap(),
        "precious"
    );
    // A device that takes the bytes is a fine output.
    let out = common::nac_sim(p, &["swing", "--no-rrd", "--summary", "/dev/null"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
}

/// Unmounts the test's tmpfs however the test ends.
struct Mounted(std::path::PathBuf);

impl Drop for Mounted {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount").arg(&self.0).status();
    }
}

/// Every file under `dir`, recursively.
fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            found.extend(files_under(&path));
        } else {
            found.push(path);
        }
    }
    found
}

/// A real full disk: on a 1 MiB tmpfs, filled but for `room` bytes, a learning run
/// with every output fails with one error line naming the output it could not write and exit 1, leaves the earlier
/// summary as it was and no temporary or partial file behind. Needs root to mount; elsewhere it
/// says so and passes.
#[test]
fn a_run_on_a_full_tmpfs_fails_cleanly_and_keeps_earlier_outputs() {
    let dir = tempfile::tempdir().unwrap();
    let m = dir.path().join("small");
    fs::create_dir(&m).unwrap();
    let mount = std::process::Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs"])
        .arg(&m)
        .output();
    if !mount.as_ref().is_ok_and(|o| o.status.success()) {
        eprintln!("note: cannot mount a tmpfs here (not root?); the full-disk test is skipped");
        return;
    }
    let _mounted = Mounted(m.clone());
    let out = common::nac_sim(&m, &["swing", "--no-rrd", "--summary", "summary.json"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let earlier = fs::read(m.join("summary.json")).unwrap();
    for room in [0usize, 4096, 256 << 10] {
        // Fill the file system, then free `room` bytes.
        let filler = m.join("filler");
        {
            use std::io::Write;
            let mut f = fs::File::create(&filler).unwrap();
            let block = vec![0u8; 4096];
            while f.write_all(&block).and_then(|()| f.sync_all()).is_ok() {}
        }
        let size = fs::metadata(&filler).unwrap().len();
        fs::File::options()
            .write(true)
            .open(&filler)
            .unwrap()
            .set_len(size.saturating_sub(room as u64))
            .unwrap();
        let out = common::nac_sim(
            &m,
            &[
                "baseball",
                "--episodes",
                "20",
                "--run-dir",
                "run",
                "--summary",
                "summary.json",
                "--policy-out",
                "policy.json",
                "--rrd",
                "baseball.rrd",
            ],
        );
        let err = common::stderr(&out);
        assert_eq!(out.status.code(), Some(1), "room {room}: {err}");
        let last = err.trim_end().lines().last().unwrap_or_default();
        // One line naming the output it could not write (as given: relative to the folder).
        let names_an_output = ["run/", "summary.json", "policy.json", "baseball.rrd"]
            .iter()
            .any(|name| last.contains(name));
        assert!(
            last.starts_with("error: ") && names_an_output && last.contains("No space left"),
            "room {room}: {err}"
        );
        assert_eq!(
            fs::read(m.join("summary.json")).unwrap(),
            earlier,
            "room {room}: the earlier summary changed"
        );
        let left: Vec<_> = files_under(&m)
            .into_iter()
            .filter(|p| {
                let name = p.to_string_lossy();
                name.ends_with(".tmp") || name.ends_with(".partial")
            })
            .collect();
        assert!(left.is_empty(), "room {room}: {left:?} left behind");
        fs::remove_file(&filler).unwrap();
        let _ = fs::remove_dir_all(m.join("run"));
    }
}
