//! The small experiments from the command line: results, determinism across thread counts, and
//! clear errors for bad options.

use crate::common;

use std::fs;

fn summary(dir: &std::path::Path, name: &str) -> serde_json::Value {
    serde_json::from_slice(&fs::read(dir.join(name)).unwrap()).unwrap()
}

#[test]
fn toy_summary_is_the_same_for_one_and_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    for (threads, name) in [("1", "a.json"), ("2", "b.json")] {
        let out = common::nac_sim(
            dir.path(),
            &[
                "toy",
                "--threads",
                threads,
                "--episodes",
                "600",
                "--summary",
                name,
            ],
        );
        assert!(out.status.success(), "{}", common::stderr(&out));
    }
    let (a, b) = (summary(dir.path(), "a.json"), summary(dir.path(), "b.json"));
    assert_eq!(a, b);
    assert_eq!(a["episodes"], 600);
    assert_eq!(a["algorithm"], "enac");
    assert!(a["curve"].as_array().unwrap().len() == 21);
    assert!(a["final_return"].as_f64().unwrap() > a["curve"][0]["return"].as_f64().unwrap());
}

#[test]
fn lqr_writes_the_gradient_fields_and_a_recording() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::nac_sim(
        dir.path(),
        &["lqr", "--field", "--rrd", "lqr.rrd", "--summary", "s.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let csv = fs::read_to_string(dir.path().join("lqr_field.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "k,sigma,J,dJ_dk,dJ_dsigma,natural_k,natural_sigma"
    );
    assert!(lines.count() > 300);
    assert!(fs::metadata(dir.path().join("lqr.rrd")).unwrap().len() > 1000);
    let s = summary(dir.path(), "s.json");
    let k = s["final_parameters"][0].as_f64().unwrap();
    assert!((k + 0.9).abs() < 0.1, "learned gain {k}");
}

#[test]
fn bad_options_get_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["toy", "--episodes", "0"], "--episodes"),
        (vec!["toy", "--rollouts", "0"], "--rollouts"),
        (vec!["toy", "--algo", "sarsa"], "--algo"),
        (
            vec!["cartpole", "--algo", "enac", "--rollouts", "3"],
            "rollouts",
        ),
        (vec!["toy", "--config", "neg.json"], "exploration.sigma"),
        (
            vec!["toy", "--config", "inf.json"],
            "out of range at line 1 column 15",
        ),
        (vec!["toy", "--config", "unknown.json"], "sigmaa"),
        (vec!["toy", "--config", "algo.json"], "learner.algorithm"),
        (vec!["toy", "--config", "missing.json"], "missing.json"),
        (vec!["lqr", "--seed", "nan"], "--seed"),
    ];
    fs::write(p.join("neg.json"), r#"{"sigma": -1.0}"#).unwrap();
    fs::write(p.join("inf.json"), r#"{"sigma": 1e999}"#).unwrap();
    fs::write(p.join("unknown.json"), r#"{"sigmaa": 1.0}"#).unwrap();
    fs::write(
        p.join("algo.json"),
        r#"{"learner": {"algorithm": "sarsa"}}"#,
    )
    .unwrap();
    for (args, culprit) in cases {
        let out = common::nac_sim(p, &args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            common::stderr(&out)
        );
        let err = common::stderr(&out);
        assert!(
            err.contains(culprit),
            "{args:?} should name {culprit}: {err}"
        );
    }
}

#[test]
fn printed_configurations_load_back_unchanged() {
    let dir = tempfile::tempdir().unwrap();
    for command in ["lqr", "cartpole", "toy", "swing", "baseball"] {
        let out = common::nac_sim(
            dir.path(),
            &[command, "--print-config", "--seed", "7"]
                .iter()
                .copied()
                .filter(|a| command != "swing" || (*a != "--seed" && *a != "7"))
                .collect::<Vec<_>>(),
        );
        assert!(out.status.success(), "{command}: {}", common::stderr(&out));
        let path = dir.path().join(format!("{command}.json"));
        fs::write(&path, &out.stdout).unwrap();
        let again = common::nac_sim(
            dir.path(),
            &[
                command,
                "--config",
                path.to_str().unwrap(),
                "--print-config",
            ],
        );
        assert!(
            again.status.success(),
            "{command}: {}",
            common::stderr(&again)
        );
        assert_eq!(
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&again.stdout),
            "{command}"
        );
    }
}

#[test]
fn bench_mujoco_arms_without_robot_data_names_the_option() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::nac_sim(dir.path(), &["bench", "mujoco-arms"]);
    assert!(!out.status.success());
    let err = common::stderr(&out);
    assert!(err.contains("--robot-data"), "{err}");
    // An interpreter that does not exist is an error naming it, not a panic.
    let out = common::nac_sim(
        dir.path(),
        &[
            "bench",
            "mujoco",
            "--repeats",
            "1",
            "--python",
            "/nonexistent/python",
        ],
    );
    assert!(!out.status.success());
    let err = common::stderr(&out);
    assert!(
        err.contains("/nonexistent/python") && !err.contains("panicked"),
        "{err}"
    );
}
