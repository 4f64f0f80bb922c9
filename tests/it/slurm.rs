//! The Slurm job-array scripts, for real: a single-node cluster started by the test
//! (scripts/slurm/local-cluster.sh) runs a comparison as three array tasks and a dependent merge
//! job, whose result must equal the unsharded comparison byte for byte. Without Slurm installed
//! the test says so and passes, unless NAC_SIM_REQUIRE_SLURM=1 (CI installs it).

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

#[test]
fn a_slurm_job_array_gives_exactly_the_unsharded_comparison() {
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
        "toy",
        "--seeds",
        "4",
        "--episodes",
        "300",
        "--no-rrd",
    ];
    let out = dir.path().join("slurm_out");
    let submit = Command::new(common::root().join("scripts/slurm/submit-compare.sh"))
        .arg("3")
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
    for k in 1..=3 {
        let runs = std::fs::read_dir(out.join(format!("shard_{k}/runs")))
            .unwrap()
            .count();
        assert!(runs >= 6, "shard {k} ran {runs} pairs");
    }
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
    for file in ["compare.json", "compare.csv", "compare.md"] {
        assert_eq!(
            std::fs::read(out.join(file)).unwrap(),
            std::fs::read(local.join(file)).unwrap(),
            "{file} differs between the Slurm array and the unsharded run"
        );
    }
}
