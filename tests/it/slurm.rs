//! The Slurm job-array scripts, for real: a single-node cluster started by the test
//! (scripts/slurm/local-cluster.sh) runs a comparison as two array tasks and a dependent merge
//! job; one task is requeued while it runs (as preemption does), and the merged result must
//! equal the unsharded comparison byte for byte. Without Slurm installed the test says so and
//! passes, unless NAC_SIM_REQUIRE_SLURM=1 (CI installs it).

use crate::common;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Stops the cluster when the test ends, however it ends.
struct Cluster<'a>(&'a Path);

impl Drop for Cluster<'_> {
    fn drop(&mut self) {
        let _ = Command::new(common::root().join("scripts/slurm/local-cluster.sh"))
            .arg("stop")
            .arg(self.0)
            .status();
    }
}

/// Runs a Slurm client command with the test cluster's configuration.
fn slurm(conf: &str, args: &[&str]) -> std::process::Output {
    Command::new(args[0])
        .args(&args[1..])
        .env("SLURM_CONF", conf)
        .output()
        .unwrap()
}

#[test]
fn a_slurm_job_array_requeued_mid_run_gives_exactly_the_unsharded_comparison() {
    let required = std::env::var("NAC_SIM_REQUIRE_SLURM").is_ok_and(|v| v == "1");
    let dir = tempfile::tempdir().unwrap();
    let cluster_dir = dir.path().join("cluster");
    let start = Command::new(common::root().join("scripts/slurm/local-cluster.sh"))
        .arg("start")
        .arg(&cluster_dir)
        .output()
        .unwrap();
    let _cluster = Cluster(&cluster_dir);
    if !start.status.success() {
        let why = String::from_utf8_lossy(&start.stderr).into_owned();
        assert!(
            !required,
            "Slurm required but the cluster did not start: {why}"
        );
        eprintln!("skipping the Slurm test: {why}");
        return;
    }
    let conf = String::from_utf8_lossy(&start.stdout).trim().to_string();
    let options = [
        "--task",
        "baseball",
        "--algos",
        "enac,power",
        "--seeds",
        "2",
        "--episodes",
        "600",
        "--no-rrd",
    ];
    let out = dir.path().join("slurm_out");
    let submit = Command::new(common::root().join("scripts/slurm/submit-compare.sh"))
        .arg("2")
        .arg(&out)
        .args(options)
        .env("SLURM_CONF", &conf)
        .env("NAC_SIM", env!("CARGO_BIN_EXE_nac-sim"))
        .output()
        .unwrap();
    assert!(
        submit.status.success(),
        "submit: {}",
        String::from_utf8_lossy(&submit.stderr)
    );
    let ids = String::from_utf8_lossy(&submit.stdout).into_owned();
    let array = ids.split_whitespace().next().unwrap().to_string();
    // Requeue task 1 once its first run has checkpointed: Slurm sends it SIGTERM and queues it
    // again (held 2 min before it is eligible; the test lets it start at once).
    let partial = out.join("shard_1/partial");
    let checkpointed = || common::a_pair_checkpointed(&partial);
    let deadline = Instant::now() + Duration::from_secs(120);
    while !checkpointed() {
        assert!(Instant::now() < deadline, "shard 1 never checkpointed");
        std::thread::sleep(Duration::from_millis(10));
    }
    let task = format!("{array}_1");
    let requeue = slurm(&conf, &["scontrol", "requeue", &task]);
    assert!(
        requeue.status.success(),
        "requeue: {}",
        common::stderr(&requeue)
    );
    // Until the task has started again (its log shows a second start).
    let restarted = || {
        std::fs::read_to_string(out.join("logs/shard_1.log"))
            .is_ok_and(|log| log.matches("(shard 1/2)").count() >= 2)
    };
    let deadline = Instant::now() + Duration::from_secs(300);
    while !restarted() {
        assert!(Instant::now() < deadline, "task 1 did not start again");
        let _ = slurm(
            &conf,
            &[
                "scontrol",
                "update",
                &format!("JobId={task}"),
                "StartTime=now",
            ],
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    let merge_log = out.join("logs/merge.log");
    let merged = || std::fs::read_to_string(&merge_log).is_ok_and(|log| log.contains("outputs"));
    let deadline = Instant::now() + Duration::from_secs(300);
    while !merged() {
        assert!(
            Instant::now() < deadline,
            "no merged result after 300 s; logs in {}",
            out.join("logs").display()
        );
        std::thread::sleep(Duration::from_millis(500));
    }
    for k in 1..=2 {
        let runs = std::fs::read_dir(out.join(format!("shard_{k}/runs")))
            .unwrap()
            .count();
        assert_eq!(runs, 2, "shard {k} ran {runs} pairs");
        assert!(!out.join(format!("shard_{k}/partial")).exists());
    }
    let log = std::fs::read_to_string(out.join("logs/shard_1.log")).unwrap();
    assert!(
        log.contains("DUE TO JOB REQUEUE")
            && log.contains("interrupted by SIGTERM")
            && log.contains("resumed after update"),
        "shard 1 was not requeued and resumed:\n{log}"
    );
    let local = dir.path().join("local");
    let unsharded = common::nac_sim(
        dir.path(),
        &[
            &["compare"],
            &options[..],
            &["--out", local.to_str().unwrap()],
        ]
        .concat(),
    );
    assert!(unsharded.status.success(), "{}", common::stderr(&unsharded));
    let mut files = vec![
        "compare.json".to_string(),
        "compare.csv".into(),
        "compare.md".into(),
    ];
    for run in std::fs::read_dir(local.join("runs")).unwrap() {
        let name = run.unwrap().file_name().to_string_lossy().into_owned();
        files.push(format!("runs/{name}"));
    }
    for file in files {
        assert_eq!(
            std::fs::read(out.join(&file)).unwrap(),
            std::fs::read(local.join(&file)).unwrap(),
            "{file} differs between the requeued Slurm array and the unsharded run"
        );
    }
}
