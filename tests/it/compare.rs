//! `compare`: learners over seeds, deterministic for any thread count and any sharding, with
//! clear errors for bad requests.

use crate::common;

use nac_sim::compare::{CompareSpec, CompareTask};
use nac_sim::learn::Algorithm;

const OPTIONS: [&str; 8] = [
    "--task",
    "toy",
    "--seeds",
    "3",
    "--episodes",
    "300",
    "--algos",
    "enac,gpomdp,power,cmaes",
];

fn compare(dir: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let args: Vec<&str> = ["compare"]
        .iter()
        .chain(OPTIONS.iter())
        .chain(extra.iter())
        .copied()
        .collect();
    common::nac_sim(dir, &args)
}

#[test]
fn shards_merge_into_exactly_the_unsharded_result_for_any_thread_count() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let whole = compare(d, &["--out", "whole", "--threads", "2"]);
    assert!(whole.status.success(), "{}", common::stderr(&whole));
    let stdout = String::from_utf8_lossy(&whole.stdout);
    assert!(stdout.contains("| cmaes |"), "{stdout}");
    for (k, threads) in [(1, "1"), (2, "2"), (3, "1")] {
        let out = compare(
            d,
            &[
                "--shard",
                &format!("{k}/3"),
                "--out",
                &format!("s{k}"),
                "--threads",
                threads,
            ],
        );
        assert!(out.status.success(), "{}", common::stderr(&out));
    }
    let merged = common::nac_sim(
        d,
        &["compare", "--merge", "s1", "s2", "s3", "--out", "merged"],
    );
    assert!(merged.status.success(), "{}", common::stderr(&merged));
    for file in ["compare.json", "compare.csv", "compare.md", "compare.png"] {
        assert_eq!(
            std::fs::read(d.join("whole").join(file)).unwrap(),
            std::fs::read(d.join("merged").join(file)).unwrap(),
            "{file}"
        );
    }
    // Every file: the merged folder holds the runs as the unsharded one does.
    let names = |folder: &str| {
        let mut n: Vec<_> = std::fs::read_dir(d.join(folder).join("runs"))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        n.sort();
        n
    };
    assert_eq!(names("whole"), names("merged"));
    assert_eq!(names("whole").len(), 12);
    for name in names("whole") {
        assert_eq!(
            std::fs::read(d.join("whole/runs").join(&name)).unwrap(),
            std::fs::read(d.join("merged/runs").join(&name)).unwrap(),
            "{name:?}"
        );
    }
    // The same command again, after an interruption lost two runs and the table: only the lost
    // runs run again, and the result is byte for byte the uninterrupted one.
    let before: Vec<(std::ffi::OsString, Vec<u8>)> = names("whole")
        .into_iter()
        .map(|n| {
            (
                n.clone(),
                std::fs::read(d.join("whole/runs").join(&n)).unwrap(),
            )
        })
        .collect();
    let table_before = std::fs::read(d.join("whole/compare.json")).unwrap();
    let kept = d.join("whole/runs").join(&before[5].0);
    let kept_time = std::fs::metadata(&kept).unwrap().modified().unwrap();
    std::fs::remove_file(d.join("whole/runs").join(&before[0].0)).unwrap();
    std::fs::remove_file(d.join("whole/runs").join(&before[7].0)).unwrap();
    std::fs::remove_file(d.join("whole/compare.json")).unwrap();
    let again = compare(d, &["--out", "whole", "--threads", "2"]);
    assert!(again.status.success(), "{}", common::stderr(&again));
    assert_eq!(
        std::fs::read(d.join("whole/compare.json")).unwrap(),
        table_before
    );
    for (name, bytes) in &before {
        assert_eq!(
            &std::fs::read(d.join("whole/runs").join(name)).unwrap(),
            bytes
        );
    }
    assert_eq!(
        std::fs::metadata(&kept).unwrap().modified().unwrap(),
        kept_time
    );
    let png = std::fs::read(d.join("whole/compare.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG\r\n\x1a\n") && png.len() > 20_000,
        "{} bytes",
        png.len()
    );
    // The table: every algorithm over 3 seeds, and eNAC improves on the initial cost.
    let table: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("whole/compare.json")).unwrap()).unwrap();
    let rows = table["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for row in rows {
        assert_eq!(row["runs"], 3);
        let q = row["final_score"].as_array().unwrap();
        let (p25, med, p75) = (
            q[0].as_f64().unwrap(),
            q[1].as_f64().unwrap(),
            q[2].as_f64().unwrap(),
        );
        assert!(p25 <= med && med <= p75, "{row}");
    }
    let csv = std::fs::read_to_string(d.join("whole/compare.csv")).unwrap();
    let first = csv.lines().nth(1).unwrap();
    let initial: f64 = first.rsplit(',').next().unwrap().parse().unwrap();
    let enac = rows[0]["final_score"][1].as_f64().unwrap();
    assert!(
        enac > initial + 0.3 * initial.abs(),
        "eNAC {enac} vs initial {initial}"
    );
    // The same runs measured against a given reference: a return of 0 (no cost at all) is above
    // every run's, so nobody gets 90 % of the way there, while the scores stay as they were.
    let referenced = common::nac_sim(
        d,
        &[
            "compare",
            "--merge",
            "s1",
            "s2",
            "s3",
            "--out",
            "ref",
            "--reference",
            "0",
        ],
    );
    assert!(
        referenced.status.success(),
        "{}",
        common::stderr(&referenced)
    );
    assert!(
        String::from_utf8_lossy(&referenced.stdout).contains("reference         0.000"),
        "{}",
        String::from_utf8_lossy(&referenced.stdout)
    );
    let r: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.join("ref/compare.json")).unwrap()).unwrap();
    assert_eq!(r["reference"].as_f64(), Some(0.0));
    assert_eq!(r["best_of_all"], table["best_of_all"]);
    for (row, plain) in r["rows"].as_array().unwrap().iter().zip(rows) {
        assert_eq!(row["reached_90"], 0, "{row}");
        assert_eq!(row["final_score"], plain["final_score"]);
    }
    // Merging an incomplete set names what is missing, and writes nothing.
    let partial = common::nac_sim(d, &["compare", "--merge", "s1", "--out", "partial"]);
    assert_eq!(partial.status.code(), Some(2));
    assert!(
        common::stderr(&partial).contains("missing runs"),
        "{}",
        common::stderr(&partial)
    );
    assert!(!d.join("partial/compare.json").exists());
}

#[test]
fn bad_requests_are_named() {
    let dir = tempfile::tempdir().unwrap();
    for (args, culprit) in [
        (
            vec!["compare", "--task", "baseball", "--algos", "lstdq"],
            "lstdq",
        ),
        (vec!["compare", "--task", "golf"], "golf"),
        (vec!["compare", "--task", "toy", "--shard", "3/2"], "3/2"),
        (
            vec!["compare", "--task", "toy", "--algos", "enac,enac"],
            "twice",
        ),
        (vec!["compare", "--merge", "nowhere"], "nowhere"),
        (
            vec!["compare", "--task", "toy", "--reference", "NaN"],
            "--reference",
        ),
    ] {
        let out = common::nac_sim(dir.path(), &args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            common::stderr(&out)
        );
        assert!(
            common::stderr(&out).contains(culprit),
            "{args:?}: {}",
            common::stderr(&out)
        );
    }
}

#[test]
fn shards_partition_the_pairs() {
    let spec = CompareSpec {
        task: CompareTask::Baseball,
        algorithms: vec![Algorithm::Enac, Algorithm::Cmaes],
        seeds: (1..=5).collect(),
        episodes: 100,
    };
    let mut all: Vec<usize> = (1..=4)
        .flat_map(|k| spec.shard(k, 4).unwrap())
        .map(|p| p.index)
        .collect();
    all.sort();
    assert_eq!(all, (0..10).collect::<Vec<_>>());
    assert!(spec.shard(0, 4).is_err() && spec.shard(5, 4).is_err());
}

/// The files of a comparison folder that must not depend on interruptions: the table, the
/// curves and every run's file, by name.
fn results(dir: &std::path::Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = ["compare.json", "compare.csv", "compare.md"]
        .iter()
        .map(|f| (f.to_string(), std::fs::read(dir.join(f)).unwrap()))
        .collect();
    let mut runs: Vec<_> = std::fs::read_dir(dir.join("runs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    runs.sort();
    for run in runs {
        let name = format!("runs/{}", run.file_name().unwrap().to_string_lossy());
        files.push((name, std::fs::read(&run).unwrap()));
    }
    files
}

/// A comparison sent SIGTERM mid-run (as Slurm does at a time limit or on preemption)
/// ends its runs after their current update, checkpoints them and exits 143; the same command run
/// again skips the finished runs, resumes the others from their checkpoints, and gives exactly
/// the uninterrupted comparison, every file, with no run directory left behind.
#[test]
fn a_comparison_killed_by_sigterm_resumes_to_exactly_the_uninterrupted_result() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let args = [
        "compare",
        "--task",
        "baseball",
        "--algos",
        "enac,power",
        "--seeds",
        "2",
        "--episodes",
        "300",
        "--threads",
        "2",
        "--no-rrd",
        "--out",
        "killed",
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(args)
        .current_dir(p)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let partial = p.join("killed/partial");
    let checkpointed = || common::a_pair_checkpointed(&partial);
    let start = Instant::now();
    while !checkpointed() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(common::send_signal(&child, libc::SIGTERM));
    let out = child.wait_with_output().unwrap();
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(143), "{err}");
    assert!(
        err.contains("interrupted by SIGTERM") && err.contains("run the same command again"),
        "{err}"
    );
    let left: Vec<_> = std::fs::read_dir(&partial)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(!left.is_empty(), "no unfinished run kept");
    for run in &left {
        assert!(run.join("checkpoint.json").exists(), "{}", run.display());
    }
    assert!(!p.join("killed/compare.json").exists(), "no table yet");

    let resumed = common::nac_sim(p, &args);
    assert!(resumed.status.success(), "{}", common::stderr(&resumed));
    assert!(!partial.exists(), "run directories left behind");
    let mut whole = args.to_vec();
    *whole.last_mut().unwrap() = "whole";
    let uninterrupted = common::nac_sim(p, &whole);
    assert!(
        uninterrupted.status.success(),
        "{}",
        common::stderr(&uninterrupted)
    );
    assert_eq!(
        results(&p.join("killed")),
        results(&p.join("whole")),
        "the resumed comparison differs from the uninterrupted one"
    );
}
