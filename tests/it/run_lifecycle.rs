//! The learning loop's lifecycle: observers hear start, every update and the finish; every
//! experiment (not only baseball) checkpoints after each update and resumes to exactly the result
//! of an uninterrupted run; a resumed run keeps the outputs it started with.

use crate::common;

use std::fs;
use std::path::Path;

use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::experiment::cartpole::CartPoleExperiment;
use nac_sim::experiment::lqr::LqrExperiment;
use nac_sim::experiment::toy::ToyExperiment;
use nac_sim::experiment::{
    CheckpointTarget, Experiment, RunOptions, load_checkpoint, run, run_and_summarize,
};
use nac_sim::learn::Algorithm;
use nac_sim::rollout::Task;
use nac_sim::train::{
    FinishContext, Observer, Observers, StartContext, UpdateContext, thread_pool,
};

/// Asks to stop after `after` updates and logs the calls it gets.
struct Script {
    after: usize,
    calls: Vec<String>,
}

impl<T: Task> Observer<T> for Script {
    fn on_start(&mut self, c: &StartContext<'_, T>) -> nac_sim::Result<()> {
        self.calls.push(format!("start {}", c.run.update));
        Ok(())
    }
    fn on_update(&mut self, c: &UpdateContext<'_, T>) -> nac_sim::Result<()> {
        assert_eq!(c.point().update + 1, c.run.update);
        self.calls.push(format!("update {}", c.run.update));
        Ok(())
    }
    fn on_finish(&mut self, c: &FinishContext<'_, T>) -> nac_sim::Result<()> {
        assert_eq!(c.complete, c.final_point.is_some());
        assert_eq!(c.complete, !c.evaluation.is_empty());
        self.calls
            .push(format!("finish {} {}", c.run.update, c.complete));
        Ok(())
    }
    fn stop_requested(&self) -> bool {
        self.calls.len() > self.after
    }
}

fn without_wall_time<S: serde::Serialize>(s: &S) -> serde_json::Value {
    let mut v = serde_json::to_value(s).unwrap();
    if let Some(o) = v.as_object_mut() {
        o.remove("wall_s");
        o.remove("threads");
    }
    v
}

/// Runs `e` uninterrupted, then stopped after `after` updates with checkpoints and resumed from
/// the checkpoint: both must end with the same summary (apart from wall time).
fn resumes_exactly<E: Experiment>(e: &E, after: usize) {
    let pool = thread_pool(2).unwrap();
    let full = run_and_summarize(e, &pool).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let target = CheckpointTarget {
        dir: dir.path().to_path_buf(),
        ..CheckpointTarget::default()
    };
    let mut script = Script {
        after,
        calls: Vec::new(),
    };
    let part = run(
        e,
        &pool,
        RunOptions {
            checkpoints: Some(target),
            resume: None,
        },
        Observers::new().with(&mut script),
    )
    .unwrap();
    assert!(!part.complete, "{}: stopped early", E::NAME);
    let mut expected: Vec<String> = vec!["start 0".into()];
    expected.extend((1..=after).map(|u| format!("update {u}")));
    expected.push(format!("finish {after} false"));
    assert_eq!(script.calls, expected, "{}", E::NAME);

    let checkpoint = load_checkpoint::<E>(dir.path()).unwrap();
    assert_eq!(checkpoint.run.update, after);
    let mut script = Script {
        after: usize::MAX,
        calls: Vec::new(),
    };
    let resumed = run(
        e,
        &pool,
        RunOptions {
            checkpoints: None,
            resume: Some(checkpoint),
        },
        Observers::new().with(&mut script),
    )
    .unwrap();
    assert!(resumed.complete);
    assert_eq!(script.calls.first().unwrap(), &format!("start {after}"));
    // A run that searches along its steps ends when its swings reach the budget, which may be
    // before `train.updates()`; the summaries below say whether it ended where the full run did.
    let last = script.calls.last().unwrap();
    let finished_at: usize = last
        .strip_prefix("finish ")
        .and_then(|rest| rest.strip_suffix(" true"))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{}: last call {last}", E::NAME));
    assert!(finished_at > after && finished_at <= e.train().updates());
    let resumed = e.summarize(&resumed).unwrap();
    assert_eq!(
        without_wall_time(&resumed),
        without_wall_time(&full),
        "{}",
        E::NAME
    );
}

#[test]
fn every_experiment_checkpoints_and_resumes_bit_identically() {
    let mut lqr = LqrExperiment::default();
    lqr.train.episodes = 200;
    resumes_exactly(&lqr, 4);
    let mut cartpole = CartPoleExperiment::default();
    cartpole.train.episodes = 40;
    resumes_exactly(&cartpole, 17);
    let mut toy = ToyExperiment::default();
    toy.train.episodes = 300;
    resumes_exactly(&toy, 6);
    let mut baseball = BaseballExperiment::default();
    baseball.train.episodes = 180;
    baseball.train.rollouts = 60;
    resumes_exactly(&baseball, 1);
    // The learners that carry state of their own (CMA-ES's search distribution, PoWER's kept
    // rollouts) and step halving's best policy and scale resume exactly too.
    for algorithm in [Algorithm::Cmaes, Algorithm::Power] {
        let mut toy = ToyExperiment::preset(algorithm);
        toy.train.episodes = 300;
        resumes_exactly(&toy, 4);
    }
    let mut halving = BaseballExperiment::default();
    halving.train.episodes = 80;
    halving.train.rollouts = 10;
    halving.arm_line_search = false;
    assert!(halving.train.step_halving && halving.learner.forgetting == 0.9);
    resumes_exactly(&halving, 7);
    // The default run: eNAC's ridge regression carried over updates of 4 swings, the line
    // search along each step (4 more swings), the learned duration.
    let mut searched = BaseballExperiment::default();
    searched.train.episodes = 64;
    resumes_exactly(&searched, 3);
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

#[test]
fn small_experiments_resume_from_their_run_folder_on_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    for command in ["lqr", "cartpole", "toy"] {
        let out = common::nac_sim(
            p,
            &[
                command,
                "--episodes",
                "60",
                "--no-rrd",
                "--run-dir",
                "run",
                "--summary",
                "first.json",
            ],
        );
        assert!(out.status.success(), "{command}: {}", common::stderr(&out));
        let checkpoint = json(&p.join("run/checkpoint.json"));
        assert_eq!(checkpoint["format"], "nac-sim checkpoint");
        assert_eq!(checkpoint["experiment"], command);
        // Resuming the finished run only evaluates its final policy: the same summary.
        let out = common::nac_sim(p, &[command, "--resume", "run", "--summary", "again.json"]);
        assert!(out.status.success(), "{command}: {}", common::stderr(&out));
        let strip = |mut v: serde_json::Value| {
            v.as_object_mut().unwrap().remove("wall_s");
            v
        };
        assert_eq!(
            strip(json(&p.join("first.json"))),
            strip(json(&p.join("again.json"))),
            "{command}"
        );
        // Another experiment's checkpoint is refused, naming the file.
        let other = if command == "toy" { "lqr" } else { "toy" };
        let out = common::nac_sim(p, &[other, "--resume", "run"]);
        assert_eq!(out.status.code(), Some(2));
        assert!(
            common::stderr(&out).contains("checkpoint.json")
                && common::stderr(&out).contains(command),
            "{}",
            common::stderr(&out)
        );
        fs::remove_dir_all(p.join("run")).unwrap();
    }
}

#[test]
fn a_resumed_run_keeps_its_outputs_and_writes_no_recording_it_was_not_asked_for() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    fs::create_dir(p.join("elsewhere")).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args([
            "baseball",
            "--no-rrd",
            "--episodes",
            "300",
            "--rollouts",
            "60",
            "--run-dir",
            "run",
            "--summary",
            "summary.json",
            "--policy-out",
            "policy.json",
        ])
        .current_dir(p)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = p.join("run/checkpoint.json");
    let start = Instant::now();
    while !checkpoint.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    // SAFETY: sending a signal to our own child process.
    assert!(common::send_signal(&child, libc::SIGINT));
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", common::stderr(&out));
    // The interrupted run wrote its summary and its policy so far.
    assert!(json(&p.join("summary.json"))["complete"] == false);
    assert!(p.join("policy.json").exists());

    // An output the run wrote outside its run directory and the user removed since is not
    // written again from the checkpoint alone: a resumed run writes there only over the
    // run's own file, or where its command line says.
    let summary = fs::read(p.join("summary.json")).unwrap();
    fs::remove_file(p.join("summary.json")).unwrap();
    let out = common::nac_sim(&p.join("elsewhere"), &["baseball", "--resume", "../run"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(
        common::stderr(&out).contains("outputs.summary"),
        "{}",
        common::stderr(&out)
    );
    assert!(!p.join("summary.json").exists());
    fs::write(p.join("summary.json"), summary).unwrap();

    // Resume from another folder with no output flags: the original outputs, no recording.
    let out = common::nac_sim(&p.join("elsewhere"), &["baseball", "--resume", "../run"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("recording         none"), "{stdout}");
    assert!(json(&p.join("summary.json"))["complete"] == true);
    assert!(p.join("policy.json").exists());
    for folder in [p.to_path_buf(), p.join("elsewhere")] {
        let recordings: Vec<_> = fs::read_dir(&folder)
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".rrd"))
            .collect();
        assert!(
            recordings.is_empty(),
            "{recordings:?} in {}",
            folder.display()
        );
    }
}

#[test]
fn environment_failures_are_not_reported_as_bad_input() {
    assert_eq!(
        nac_sim::Error::environment("signal handlers", "denied").exit_code(),
        1
    );
    assert_eq!(nac_sim::Error::Internal("bug".into()).exit_code(), 1);
    assert_eq!(nac_sim::Error::invalid("--rollouts", "0").exit_code(), 2);
}

/// One process per run directory: a second run given a live run's `--run-dir` is
/// refused with one line naming the holder and leaves the holder's checkpoint alone; once the
/// holder is killed (no clean-up), the next run takes its stale lock over with a note.
#[test]
fn a_run_directory_in_use_is_refused_and_a_dead_holders_lock_is_taken_over() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let run = |episodes: &str| {
        vec![
            "baseball".to_string(),
            "--no-rrd".into(),
            "--episodes".into(),
            episodes.into(),
            "--run-dir".into(),
            "shared".into(),
            "--summary".into(),
            format!("summary-{episodes}.json"),
            "--policy-out".into(),
            format!("policy-{episodes}.json"),
        ]
    };
    let mut holder = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(run("100000"))
        .current_dir(p)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let checkpoint = p.join("shared/checkpoint.json");
    let start = Instant::now();
    while !checkpoint.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    let before = fs::read(&checkpoint).unwrap();
    let args = run("20");
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let out = common::nac_sim(p, &args);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains(&format!("is in use by pid {} on host", holder.id())) && err.contains("since"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!p.join("summary-20.json").exists() && !p.join("policy-20.json").exists());
    // The holder's checkpoint is its own (it may have written a newer one meanwhile, never ours).
    let now = fs::read(&checkpoint).unwrap();
    assert!(now == before || json(&checkpoint)["run"]["update"].as_u64() > Some(0));
    // SIGKILL: no clean-up, the lock file still names the dead holder.
    holder.kill().unwrap();
    holder.wait().unwrap();
    let out = common::nac_sim(p, &args);
    let err = common::stderr(&out);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("note: took over the run directory")
            && err.contains(&format!("pid {}", holder.id())),
        "{err}"
    );
    // A clean end leaves no holder behind: the next run takes the directory without a note.
    let out = common::nac_sim(p, &args);
    assert!(out.status.success());
    assert!(!common::stderr(&out).contains("took over"));
}

/// A second SIGTERM ends the process at once with 143: no waiting for the current
/// update, no clean-up message; the checkpoint of the last finished update stays.
#[test]
fn a_second_signal_ends_the_run_at_once() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    // Updates of 400 swings on one thread: seconds each, so both signals land in one update.
    let child = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args([
            "baseball",
            "--no-rrd",
            "--episodes",
            "2000",
            "--rollouts",
            "400",
            "--threads",
            "1",
            "--run-dir",
            "run",
        ])
        .current_dir(p)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = p.join("run/checkpoint.json");
    let start = Instant::now();
    while !checkpoint.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(10));
    }
    let update = |path: &std::path::Path| json(path)["run"]["update"].as_u64().unwrap();
    let before = update(&checkpoint);
    assert!(common::send_signal(&child, libc::SIGTERM));
    std::thread::sleep(Duration::from_millis(50));
    assert!(common::send_signal(&child, libc::SIGTERM));
    let out = child.wait_with_output().unwrap();
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(143), "{err}");
    assert!(!err.contains("interrupted after update"), "{err}");
    assert_eq!(
        update(&checkpoint),
        before,
        "the current update was finished"
    );
}
