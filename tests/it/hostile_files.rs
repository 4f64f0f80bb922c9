//! Files people pass around are data, not instructions. A resumed run writes an output its
//! checkpoint names only inside its run directory or over the very file it wrote before
//! (`nac_sim::files::outputs`); files nac-sim names inside a folder (the lock, checkpoints and
//! their temporary files, a recording's partial file, a comparison's files) are never written
//! through a link; and a run never destroys a file it did not make.

use std::fs;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::common;

fn json(path: &Path) -> Value {
    serde_json::from_slice(&fs::read(path).unwrap()).unwrap()
}

/// A home of the user's files: words, a dotfile, a folder, and links to them.
fn home(root: &Path) -> PathBuf {
    let home = root.join("home");
    fs::create_dir_all(home.join("photos")).unwrap();
    fs::write(home.join("important.txt"), "the user's words\n").unwrap();
    fs::write(home.join(".bashrc"), "export PATH\n").unwrap();
    fs::write(home.join("photos/a.jpg"), [0xffu8, 0xd8, 0xff, 0xe0]).unwrap();
    fs::write(
        home.join("policy_of_another_run.json"),
        "{\"format\": \"nac-sim policy\"}\n",
    )
    .unwrap();
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink(home.join("important.txt"), home.join("link.txt")).unwrap();
        std::os::unix::fs::symlink(home.join("photos"), home.join("link_dir")).unwrap();
    }
    home
}

/// A short complete baseball run in `dir`: its run folder `run`, outputs beside it.
fn short_run(dir: &Path) {
    let out = common::nac_sim(
        dir,
        &[
            "baseball",
            "--episodes",
            "8",
            "--run-dir",
            "run",
            "--rrd",
            "b.rrd",
            "--summary",
            "s.json",
            "--policy-out",
            "p.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
}

/// The checkpoint of `dir/run` with `edit` applied.
fn edit_checkpoint(dir: &Path, edit: impl FnOnce(&mut Value)) {
    let path = dir.join("run/checkpoint.json");
    let mut checkpoint = json(&path);
    edit(&mut checkpoint);
    fs::write(&path, serde_json::to_vec_pretty(&checkpoint).unwrap()).unwrap();
}

#[test]
fn an_edited_checkpoint_never_writes_where_its_user_did_not_ask() {
    let tmp = tempfile::tempdir().unwrap();
    let home = home(tmp.path());
    let work = tmp.path().join("work");
    fs::create_dir(&work).unwrap();
    short_run(&work);
    let honest = fs::read(work.join("run/checkpoint.json")).unwrap();
    let before = common::snapshot(&home);

    let victim = home.join("important.txt");
    let cases: Vec<(&str, Value)> = vec![
        ("policy", victim.display().to_string().into()),
        ("policy", home.join("link.txt").display().to_string().into()),
        (
            "policy",
            home.join("policy_of_another_run.json")
                .display()
                .to_string()
                .into(),
        ),
        ("summary", victim.display().to_string().into()),
        ("summary", "../../home/.bashrc".into()),
        (
            "summary",
            home.join("new_file.json").display().to_string().into(),
        ),
        ("summary", work.join("run").display().to_string().into()),
        (
            "summary",
            work.join("run/checkpoint.json")
                .display()
                .to_string()
                .into(),
        ),
        (
            "summary",
            work.join("run/lock").display().to_string().into(),
        ),
        ("summary", "/dev/full".into()),
        (
            "recording",
            home.join("photos/a.jpg").display().to_string().into(),
        ),
        (
            "recording",
            home.join("link_dir/a.jpg").display().to_string().into(),
        ),
        ("viewer", "rerun+http://203.0.113.7:9876/proxy".into()),
    ];
    for (field, value) in cases {
        fs::write(work.join("run/checkpoint.json"), &honest).unwrap();
        edit_checkpoint(&work, |c| c["outputs"][field] = value.clone());
        let out = common::nac_sim(&work, &["baseball", "--resume", "run"]);
        let err = common::stderr(&out);
        assert_eq!(
            out.status.code(),
            Some(2),
            "outputs.{field} = {value}: {err}"
        );
        assert!(
            err.lines().count() == 1
                && err.contains(&format!("outputs.{field}"))
                && err.contains("checkpoint.json"),
            "outputs.{field} = {value}: {err}"
        );
        assert_eq!(
            common::snapshot(&home),
            before,
            "outputs.{field} = {value} touched the home"
        );
    }
    // A forged digest does not make a file the run's own.
    fs::write(work.join("run/checkpoint.json"), &honest).unwrap();
    edit_checkpoint(&work, |c| {
        c["outputs"]["policy"] = victim.display().to_string().into();
        c["outputs"]["written"][victim.display().to_string()] = "00".repeat(32).into();
    });
    let out = common::nac_sim(&work, &["baseball", "--resume", "run"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert_eq!(common::snapshot(&home), before);

    // The outputs the command line names go where they say; the honest checkpoint resumes.
    fs::write(work.join("run/checkpoint.json"), &honest).unwrap();
    edit_checkpoint(&work, |c| {
        c["outputs"]["policy"] = victim.display().to_string().into()
    });
    let out = common::nac_sim(
        &work,
        &["baseball", "--resume", "run", "--policy-out", "mine.json"],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert!(work.join("mine.json").exists());
    // That resume wrote its part of the recording and the policy where it was told, and its
    // checkpoint says so: the next resume may write over them again.
    let out = common::nac_sim(&work, &["baseball", "--resume", "run"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_eq!(common::snapshot(&home), before);
}

#[cfg(unix)]
#[test]
fn links_planted_in_a_shared_folder_are_never_written_through() {
    use std::os::unix::fs::symlink;
    let tmp = tempfile::tempdir().unwrap();
    let home = home(tmp.path());
    let work = tmp.path().join("work");
    fs::create_dir_all(work.join("run")).unwrap();
    let before = common::snapshot(&home);

    // A run folder whose lock is a link: refused, naming it.
    symlink(home.join("important.txt"), work.join("run/lock")).unwrap();
    let out = common::nac_sim(&work, &["toy", "--episodes", "30", "--run-dir", "run"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(
        common::stderr(&out).contains("lock"),
        "{}",
        common::stderr(&out)
    );
    fs::remove_file(work.join("run/lock")).unwrap();

    // Temporary and partial files of the run's own outputs planted as links: replaced.
    symlink(
        home.join("important.txt"),
        work.join("run/checkpoint.json.tmp"),
    )
    .unwrap();
    symlink(home.join(".bashrc"), work.join("run/checkpoint.json")).unwrap();
    symlink(home.join("photos/a.jpg"), work.join("toy.rrd.partial")).unwrap();
    let out = common::nac_sim(&work, &["toy", "--episodes", "30", "--run-dir", "run"]);
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_eq!(
        json(&work.join("run/checkpoint.json"))["format"],
        "nac-sim checkpoint"
    );

    // A comparison folder of links.
    let cmp = work.join("cmp");
    fs::create_dir_all(cmp.join("runs")).unwrap();
    for name in [
        "compare.json",
        "compare.csv",
        "compare.md",
        "compare.png",
        "compare.json.tmp",
    ] {
        symlink(home.join("important.txt"), cmp.join(name)).unwrap();
    }
    symlink(
        home.join(".bashrc"),
        cmp.join("runs/enac_seed0001.json.tmp"),
    )
    .unwrap();
    let out = common::nac_sim(
        &work,
        &[
            "compare",
            "--task",
            "toy",
            "--seeds",
            "1",
            "--episodes",
            "60",
            "--algos",
            "enac",
            "--out",
            "cmp",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    assert_eq!(
        common::snapshot(&home),
        before,
        "a link was written through"
    );
}

/// Every command, and every resume, with the home as working directory and outputs named into
/// it where a user would: the files that were there before are there after, byte for byte.
#[test]
fn a_run_never_destroys_what_it_did_not_make() {
    let tmp = tempfile::tempdir().unwrap();
    let home = home(tmp.path());
    let before = common::snapshot(&home);
    let runs: [&[&str]; 9] = [
        &["swing", "--no-rrd", "--summary", "out/swing.json"],
        &[
            "baseball",
            "--episodes",
            "8",
            "--run-dir",
            "out/b_run",
            "--rrd",
            "out/b.rrd",
            "--policy-out",
            "out/p.json",
        ],
        &["baseball", "--resume", "out/b_run"],
        &[
            "lqr",
            "--episodes",
            "30",
            "--run-dir",
            "out/l_run",
            "--rrd",
            "out/l.rrd",
        ],
        &["lqr", "--resume", "out/l_run"],
        &[
            "toy",
            "--episodes",
            "30",
            "--run-dir",
            "out/t_run",
            "--no-rrd",
        ],
        &[
            "flight",
            "--speed",
            "40",
            "--launch-angle",
            "30",
            "--summary",
            "out/f.json",
        ],
        &[
            "compare",
            "--task",
            "toy",
            "--seeds",
            "1",
            "--episodes",
            "60",
            "--out",
            "out/cmp",
        ],
        &["compare", "--merge", "out/cmp", "--out", "out/merged"],
    ];
    fs::create_dir(home.join("out")).unwrap();
    for args in runs {
        let out = common::nac_sim(&home, args);
        assert!(out.status.success(), "{args:?}: {}", common::stderr(&out));
    }
    let after = common::snapshot(&home);
    for (path, bytes) in &before {
        assert_eq!(after.get(path), Some(bytes), "{} changed", path.display());
    }
    let new: Vec<_> = after
        .keys()
        .filter(|p| !before.contains_key(*p) && !p.starts_with(home.join("out")))
        .collect();
    assert!(
        new.is_empty(),
        "written outside the outputs' folder: {new:?}"
    );
}

/// Runs nac-sim with `args` in `dir`, failing the test if it has not ended within 60 s.
fn within_a_minute(dir: &Path, args: &[&str]) -> std::process::Output {
    use std::time::{Duration, Instant};
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(args)
        .current_dir(dir)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("nac-sim {} waited on its input", args.join(" "));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// A named pipe where a file was expected (given, or named inside a checkpoint) is read as what
/// it holds, nothing, instead of waiting forever for a writer.
#[cfg(unix)]
#[test]
fn a_named_pipe_in_place_of_a_file_is_not_waited_on() {
    let tmp = tempfile::tempdir().unwrap();
    let work = tmp.path();
    let made = std::process::Command::new("mkfifo")
        .arg(work.join("pipe"))
        .status()
        .unwrap();
    assert!(made.success());
    let out = within_a_minute(work, &["swing", "--no-rrd", "--config", "pipe"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    short_run(work);
    let pipe = work.join("pipe").display().to_string();
    edit_checkpoint(work, |c| {
        c["config"]["swing"]["demonstration"] = pipe.clone().into()
    });
    let out = within_a_minute(work, &["baseball", "--resume", "run", "--no-rrd"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(
        common::stderr(&out).contains("pipe"),
        "{}",
        common::stderr(&out)
    );
}
