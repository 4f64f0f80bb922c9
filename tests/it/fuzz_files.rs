//! Fuzzing the file loaders past URDF and configuration: meshes (STL binary and ASCII,
//! OBJ, COLLADA), policies, checkpoints, demonstrations and comparison runs, each mutated by a
//! seeded, structure-aware mutator (JSON: values swapped for edge cases, keys dropped or added;
//! text: numbers, spans, names; binary STL: bytes, counts, extreme floats, truncation). Every
//! case must load or fail with an error naming the file, within a time bound (no hang); a sample
//! of the accepted cases goes on through the binary (`swing --policy`, `baseball --resume`,
//! `swing --demo`), which must not panic. Files over the size limits are refused with the limit
//! named (no runaway memory). `NAC_SIM_FUZZ_CASES=100000` runs the deep pass.

use crate::common;
use crate::fuzz_loaders::{cases, mutate_json, mutate_text};

use nac_sim::experiment::Experiment as _;
use nac_sim::experiment::baseball::BaseballExperiment;
use nac_sim::files;
use nac_sim::rng::{Purpose, Rng, stream};
use nac_sim::saved::PolicyFile;
use rand::RngExt as _;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// No single case may take longer than this (a hang detector, far above any real case).
const CASE_BOUND: Duration = Duration::from_secs(20);

/// Accepted cases that are also run through the binary, per loader: every eighth, at most twelve.
#[derive(Default)]
struct BinarySample {
    seen: usize,
    taken: usize,
}

impl BinarySample {
    /// Whether this accepted case goes through the binary.
    fn take(&mut self) -> bool {
        self.seen += 1;
        let take = self.seen % 8 == 1 && self.taken < 12;
        self.taken += usize::from(take);
        take
    }
}

/// One run of the fuzzer over a loader: how many cases loaded and how many were refused.
#[derive(Debug, Default)]
struct Tally {
    accepted: usize,
    refused: usize,
}

/// Mutates `base` `n` times (streams `seed`, case) into `file` and loads each with `load`, which
/// returns `Ok(true)` for an accepted case, `Ok(false)` for a refused one whose message named
/// the file, or `Err` for a broken contract. Each case is timed against [`CASE_BOUND`].
fn fuzz(
    n: u64,
    seed: u64,
    file: &Path,
    mutate: &dyn Fn(&mut Rng) -> Vec<u8>,
    load: &mut dyn FnMut(u64, &Path) -> Result<bool, String>,
) -> Tally {
    let mut tally = Tally::default();
    for case in 0..n {
        let mut rng = stream(seed, Purpose::Fixture, &[case]);
        std::fs::write(file, mutate(&mut rng)).unwrap();
        let start = Instant::now();
        match load(case, file) {
            Ok(true) => tally.accepted += 1,
            Ok(false) => tally.refused += 1,
            Err(why) => panic!("case {case} of {}: {why}", file.display()),
        }
        let took = start.elapsed();
        assert!(
            took < CASE_BOUND,
            "case {case} of {} took {took:?}",
            file.display()
        );
    }
    eprintln!("fuzzed {}: {tally:?}", file.display());
    tally
}

/// A refusal is fine when its message names the file and it is an input error (exit code 2).
fn refused(e: &nac_sim::Error, file: &Path) -> Result<bool, String> {
    let message = e.to_string();
    let name = file.file_name().unwrap().to_string_lossy().into_owned();
    if !message.contains(&name) {
        return Err(format!("the error does not name the file: {message}"));
    }
    if e.exit_code() != 2 {
        return Err(format!(
            "exit code {} for bad input: {message}",
            e.exit_code()
        ));
    }
    Ok(false)
}

/// A JSON text mutated either as a structure (a value, a key) or as text.
fn mutate_json_text(base: &Value, text: &str, rng: &mut Rng) -> Vec<u8> {
    if rng.random_bool(0.7) {
        let mut v = base.clone();
        for _ in 0..rng.random_range(1..4) {
            mutate_json(&mut v, rng);
        }
        serde_json::to_vec(&v).unwrap()
    } else {
        mutate_text(text, rng).into_bytes()
    }
}

/// Runs the binary with `args` in `dir`, killing it after 120 s; fails on a panic or a hang.
fn binary_survives(dir: &Path, args: &[&str]) -> Result<(), String> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_nac-sim"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            if status.code() == Some(101) || err.contains("panicked") {
                return Err(format!("nac-sim {} panicked: {err}", args.join(" ")));
            }
            if !status.success() && !err.starts_with("error: ") {
                return Err(format!(
                    "nac-sim {} failed without an error line: {err}",
                    args.join(" ")
                ));
            }
            return Ok(());
        }
        if start.elapsed() > Duration::from_secs(120) {
            let _ = child.kill();
            return Err(format!("nac-sim {} hung", args.join(" ")));
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// A short learned run's policy and checkpoint, made by the binary in `dir`.
fn learned_run(dir: &Path) -> (PathBuf, PathBuf) {
    let out = common::nac_sim(
        dir,
        &[
            "baseball",
            "--episodes",
            "20",
            "--no-rrd",
            "--run-dir",
            "run",
            "--policy-out",
            "policy.json",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    (dir.join("policy.json"), dir.join("run"))
}

#[test]
fn mutated_policies_load_cleanly_or_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let (policy, _) = learned_run(dir.path());
    let text = std::fs::read_to_string(&policy).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    let file = dir.path().join("fuzz_policy.json");
    let mut sample = BinarySample::default();
    let tally = fuzz(
        cases(2000),
        31,
        &file,
        &|rng| mutate_json_text(&base, &text, rng),
        &mut |_, path| match files::load::<PolicyFile>(path) {
            Err(e) => refused(&e, path),
            Ok(p) => {
                // A primitive the file's numbers cannot make is refused with a message.
                if let Err(e) = p.primitive() {
                    assert!(!e.to_string().is_empty());
                }
                if sample.take() {
                    binary_survives(
                        path.parent().unwrap(),
                        &["swing", "--policy", "fuzz_policy.json", "--no-rrd"],
                    )?;
                }
                Ok(true)
            }
        },
    );
    assert!(tally.accepted > 50 && tally.refused > 500, "{tally:?}");
}

#[test]
fn mutated_checkpoints_load_cleanly_or_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let (_, run) = learned_run(dir.path());
    let text = std::fs::read_to_string(files::checkpoint_path(&run)).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    let fuzz_dir = dir.path().join("fuzz_run");
    std::fs::create_dir(&fuzz_dir).unwrap();
    let file = files::checkpoint_path(&fuzz_dir);
    let mut sample = BinarySample::default();
    let tally = fuzz(
        cases(2000),
        32,
        &file,
        &|rng| mutate_json_text(&base, &text, rng),
        &mut |_, path| {
            let dir = path.parent().unwrap();
            match nac_sim::experiment::load_checkpoint::<BaseballExperiment>(dir) {
                Err(e) => refused(&e, path),
                Ok(c) => {
                    // What a resume does first: rebuild the learner and restore its state.
                    let learner = c.config.learner().build();
                    if let Ok(learner) = learner
                        && let Err(e) = nac_sim::train::Run::resume(c.run.clone(), learner)
                    {
                        assert!(!e.to_string().is_empty());
                    }
                    if sample.take() {
                        binary_survives(
                            dir.parent().unwrap(),
                            &["baseball", "--resume", "fuzz_run", "--no-rrd"],
                        )?;
                    }
                    Ok(true)
                }
            }
        },
    );
    assert!(tally.accepted > 50 && tally.refused > 500, "{tally:?}");
}

#[test]
fn mutated_demonstrations_load_cleanly_or_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(common::root().join("assets/demo_swing.json")).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    let file = dir.path().join("fuzz_demo.json");
    let mut sample = BinarySample::default();
    let tally = fuzz(
        cases(1000),
        33,
        &file,
        &|rng| mutate_json_text(&base, &text, rng),
        &mut |_, path| match nac_sim::dmp::Demonstration::load(path) {
            Err(e) => refused(&e, path),
            Ok(demo) => {
                let fit = nac_sim::dmp::fit_weights(&demo, Default::default());
                if let Err(e) = fit {
                    assert!(!e.to_string().is_empty());
                }
                if sample.take() {
                    binary_survives(
                        path.parent().unwrap(),
                        &["swing", "--demo", "fuzz_demo.json", "--no-rrd"],
                    )?;
                }
                Ok(true)
            }
        },
    );
    assert!(tally.accepted > 20 && tally.refused > 200, "{tally:?}");
}

#[test]
fn mutated_comparison_runs_merge_cleanly_or_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::nac_sim(
        dir.path(),
        &[
            "compare",
            "--task",
            "toy",
            "--algos",
            "enac",
            "--seeds",
            "1",
            "--episodes",
            "30",
            "--no-rrd",
            "--out",
            "base",
        ],
    );
    assert!(out.status.success(), "{}", common::stderr(&out));
    let text = std::fs::read_to_string(dir.path().join("base/runs/enac_seed0001.json")).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    let shard = dir.path().join("shard");
    std::fs::create_dir_all(shard.join("runs")).unwrap();
    let file = shard.join("runs/enac_seed0001.json");
    let tally = fuzz(
        cases(2000),
        34,
        &file,
        &|rng| mutate_json_text(&base, &text, rng),
        &mut |_, path| {
            let shard = path.parent().unwrap().parent().unwrap().to_path_buf();
            match nac_sim::compare::merge(&[shard]) {
                Err(nac_sim::Error::Invalid { .. }) => Ok(false),
                Err(e) => refused(&e, path),
                Ok((spec, runs)) => {
                    let table =
                        nac_sim::compare::summarize(&spec, &runs, spec.task.score_label(), None);
                    assert!(!table.markdown().is_empty());
                    Ok(true)
                }
            }
        },
    );
    assert!(tally.accepted > 20 && tally.refused > 500, "{tally:?}");
}

/// A unit cube as ASCII STL, binary STL and OBJ.
fn cube_meshes() -> (String, Vec<u8>, String) {
    let v: [[f32; 3]; 8] = [
        [0.0, 0.0, 0.0],
        [0.1, 0.0, 0.0],
        [0.1, 0.1, 0.0],
        [0.0, 0.1, 0.0],
        [0.0, 0.0, 0.1],
        [0.1, 0.0, 0.1],
        [0.1, 0.1, 0.1],
        [0.0, 0.1, 0.1],
    ];
    let faces: [[usize; 3]; 12] = [
        [0, 2, 1],
        [0, 3, 2],
        [4, 5, 6],
        [4, 6, 7],
        [0, 1, 5],
        [0, 5, 4],
        [1, 2, 6],
        [1, 6, 5],
        [2, 3, 7],
        [2, 7, 6],
        [3, 0, 4],
        [3, 4, 7],
    ];
    let mut ascii = String::from("solid cube\n");
    let mut binary = vec![0u8; 80];
    binary.extend_from_slice(&(faces.len() as u32).to_le_bytes());
    let mut obj = String::new();
    for p in &v {
        obj.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for f in &faces {
        ascii.push_str(" facet normal 0 0 0\n  outer loop\n");
        binary.extend_from_slice(&[0u8; 12]);
        for &i in f {
            ascii.push_str(&format!("   vertex {} {} {}\n", v[i][0], v[i][1], v[i][2]));
            for x in v[i] {
                binary.extend_from_slice(&x.to_le_bytes());
            }
        }
        binary.extend_from_slice(&[0u8; 2]);
        ascii.push_str("  endloop\n endfacet\n");
        obj.push_str(&format!("f {} {} {}\n", f[0] + 1, f[1] + 1, f[2] + 1));
    }
    ascii.push_str("endsolid cube\n");
    (ascii, binary, obj)
}

/// One random mutation of binary mesh bytes: a byte flipped, a word set to an extreme (a count,
/// an index, a NaN or infinite coordinate), a span cut, duplicated or truncated.
fn mutate_bytes(base: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = base.to_vec();
    for _ in 0..rng.random_range(1..4) {
        let len = b.len().max(1);
        match rng.random_range(0..6) {
            0 => {
                let i = rng.random_range(0..len);
                if let Some(x) = b.get_mut(i) {
                    *x ^= 1 << rng.random_range(0..8);
                }
            }
            1 | 2 => {
                let words: [[u8; 4]; 6] = [
                    u32::MAX.to_le_bytes(),
                    0u32.to_le_bytes(),
                    f32::NAN.to_le_bytes(),
                    f32::INFINITY.to_le_bytes(),
                    1e30f32.to_le_bytes(),
                    0x4000_0000u32.to_le_bytes(),
                ];
                // The triangle count (bytes 80..84) half the time, else anywhere.
                let at = if rng.random_bool(0.3) {
                    80
                } else {
                    rng.random_range(0..len)
                };
                let word = words[rng.random_range(0..words.len())];
                for (k, x) in word.iter().enumerate() {
                    if let Some(y) = b.get_mut(at + k) {
                        *y = *x;
                    }
                }
            }
            3 => b.truncate(rng.random_range(0..len)),
            4 => {
                let a = rng.random_range(0..len).min(b.len());
                let e = (a + rng.random_range(1..200)).min(b.len());
                b.drain(a..e);
            }
            _ => {
                let a = rng.random_range(0..len).min(b.len());
                let e = (a + rng.random_range(1..400)).min(b.len());
                let span = b[a..e].to_vec();
                b.splice(e..e, span);
            }
        }
    }
    b
}

#[test]
fn mutated_meshes_load_cleanly_or_fail_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let (ascii, binary, obj) = cube_meshes();
    let dae = std::fs::read_to_string(common::root().join("tests/fixtures/finger.dae")).unwrap();
    let load = |_: u64, path: &Path| -> Result<bool, String> {
        match nac_sim::sim::mesh::load(path, [1.0, 1.0, 1.0]) {
            Err(message) => {
                let name = path.file_name().unwrap().to_string_lossy().into_owned();
                if message.contains(&name) {
                    Ok(false)
                } else {
                    Err(format!("the error does not name the file: {message}"))
                }
            }
            Ok(mesh) => {
                if !mesh.hull.is_empty() {
                    let _ = mesh.collision_shape();
                }
                assert!(mesh.bounding_radius().is_finite());
                Ok(true)
            }
        }
    };
    let n = cases(1000);
    let stl_binary = fuzz(
        n,
        41,
        &dir.path().join("fuzz_b.stl"),
        &|rng| mutate_bytes(&binary, rng),
        &mut { load },
    );
    let stl_ascii = fuzz(
        n,
        42,
        &dir.path().join("fuzz_a.stl"),
        &|rng| mutate_text(&ascii, rng).into_bytes(),
        &mut { load },
    );
    let obj = fuzz(
        n,
        43,
        &dir.path().join("fuzz.obj"),
        &|rng| mutate_text(&obj, rng).into_bytes(),
        &mut { load },
    );
    let dae = fuzz(
        n,
        44,
        &dir.path().join("fuzz.dae"),
        &|rng| mutate_text(&dae, rng).into_bytes(),
        &mut { load },
    );
    for (format, tally) in [
        ("binary STL", stl_binary),
        ("ASCII STL", stl_ascii),
        ("OBJ", obj),
        ("COLLADA", dae),
    ] {
        assert!(
            tally.accepted > 20 && tally.refused > 20,
            "{format}: {tally:?}"
        );
    }
}

/// Absurd sizes are refused before they are read, with the limit named: sparse files just over
/// the limits, for every loader.
#[test]
fn files_over_the_size_limits_are_refused_with_the_limit_named() {
    let dir = tempfile::tempdir().unwrap();
    let sparse = |name: &str, bytes: u64| {
        let path = dir.path().join(name);
        std::fs::File::create(&path)
            .unwrap()
            .set_len(bytes)
            .unwrap();
        path
    };
    let json = sparse("huge.json", files::MAX_INPUT_BYTES + 1);
    let limit = files::MAX_INPUT_BYTES.to_string();
    let named = |e: nac_sim::Error| {
        let message = e.to_string();
        assert!(
            message.contains("huge") && message.contains(&limit),
            "{message}"
        );
        assert_eq!(e.exit_code(), 2);
    };
    named(files::load::<PolicyFile>(&json).unwrap_err());
    named(nac_sim::dmp::Demonstration::load(&json).unwrap_err());
    let urdf = sparse("huge.urdf", files::MAX_INPUT_BYTES + 1);
    named(nac_sim::sim::model::RobotModel::load(&urdf, &Default::default()).unwrap_err());
    let run = dir.path().join("huge_run");
    std::fs::create_dir(&run).unwrap();
    std::fs::File::create(files::checkpoint_path(&run))
        .unwrap()
        .set_len(files::MAX_INPUT_BYTES + 1)
        .unwrap();
    named(nac_sim::experiment::load_checkpoint::<BaseballExperiment>(&run).unwrap_err());
    let mesh = sparse("huge.stl", nac_sim::sim::mesh::MAX_MESH_BYTES + 1);
    let message = nac_sim::sim::mesh::load(&mesh, [1.0; 3]).unwrap_err();
    assert!(
        message.contains("huge.stl")
            && message.contains(&nac_sim::sim::mesh::MAX_MESH_BYTES.to_string()),
        "{message}"
    );
    // Through the binary: one line, exit code 2, nothing panics.
    let out = common::nac_sim(dir.path(), &["swing", "--policy", "huge.json", "--no-rrd"]);
    assert_eq!(out.status.code(), Some(2), "{}", common::stderr(&out));
    assert!(common::stderr(&out).contains(&limit));
}

/// A checkpoint whose policy lost a parameter (a case the fuzzer above found panicking at
/// resume) is refused with one error line before the run.
#[test]
fn a_checkpoint_whose_policy_has_another_shape_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let (_, run) = learned_run(dir.path());
    let path = files::checkpoint_path(&run);
    let mut checkpoint: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    let theta = checkpoint
        .pointer_mut("/run/policy/theta")
        .and_then(Value::as_array_mut)
        .expect("a checkpoint holds its policy's θ");
    theta.pop();
    std::fs::write(&path, checkpoint.to_string()).unwrap();
    let out = common::nac_sim(dir.path(), &["baseball", "--resume", "run", "--no-rrd"]);
    let err = common::stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.starts_with("error: invalid checkpoint: holds a policy of"),
        "{err}"
    );
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
}

/// The path fields of a checkpoint (its outputs and their digests) set to hostile places:
/// absolute paths out of the case's folder, `..`, links inside the run folder pointing out,
/// devices, the run folder itself and its own files, forged digests of the user's files.
/// Resuming each with the binary writes nothing outside the case's folder: the files beside it
/// stay byte for byte, and no file appears there.
#[cfg(unix)]
#[test]
fn checkpoint_output_paths_never_write_outside_the_case() {
    let tmp = tempfile::tempdir().unwrap();
    let outside = tmp.path().join("outside");
    std::fs::create_dir_all(outside.join("folder")).unwrap();
    std::fs::write(outside.join("important.txt"), "the user's words\n").unwrap();
    std::fs::write(
        outside.join("policy.json"),
        "{\"format\": \"nac-sim policy\", \"version\": 1}\n",
    )
    .unwrap();
    std::fs::write(outside.join("run.rrd"), b"RRF2 not this run's").unwrap();
    std::os::unix::fs::symlink(outside.join("important.txt"), outside.join("link.txt")).unwrap();
    let case = tmp.path().join("case");
    std::fs::create_dir(&case).unwrap();
    let (_, run) = learned_run(&case);
    let text = std::fs::read_to_string(files::checkpoint_path(&run)).unwrap();
    let base: Value = serde_json::from_str(&text).unwrap();
    std::os::unix::fs::symlink(outside.join("important.txt"), run.join("planted.json")).unwrap();
    std::os::unix::fs::symlink(&outside, run.join("up")).unwrap();
    let before = common::snapshot(&outside);
    let digest = |p: &Path| nac_sim::files::outputs::digest(p).unwrap().unwrap();
    let o = |name: &str| outside.join(name).display().to_string();
    let pool: Vec<String> = vec![
        o("important.txt"),
        o("policy.json"),
        o("run.rrd"),
        o("link.txt"),
        o("folder"),
        o("new.json"),
        o("folder/../important.txt"),
        "../../outside/important.txt".into(),
        "../outside/new.json".into(),
        "up/important.txt".into(),
        run.join("planted.json").display().to_string(),
        run.display().to_string(),
        run.join("checkpoint.json").display().to_string(),
        run.join("lock").display().to_string(),
        "/dev/full".into(),
        "/dev/null".into(),
        "/".into(),
        "".into(),
        ".".into(),
        "inside.json".into(),
        case.join("policy.json").display().to_string(),
    ];
    let mut tally = Tally::default();
    for n in 0..cases(150) {
        let mut rng = stream(33, Purpose::Fixture, &[n]);
        let mut c = base.clone();
        for field in ["policy", "summary", "recording"] {
            if rng.random_bool(0.7) {
                c["outputs"][field] = pool[rng.random_range(0..pool.len())].clone().into();
            }
        }
        if rng.random_bool(0.5) {
            let mut written = serde_json::Map::new();
            // Forged digests of the user's files (a digest proves a file's bytes, not who
            // wrote them, so a forged digest of a nac-sim file of the output's kind would let
            // the run replace it by its own output: the one case the rule leaves, out of this
            // test).
            if rng.random_bool(0.7) {
                written.insert(
                    o("important.txt"),
                    digest(&outside.join("important.txt")).into(),
                );
            }
            c["outputs"]["written"] = Value::Object(written);
        }
        std::fs::write(
            files::checkpoint_path(&run),
            serde_json::to_vec(&c).unwrap(),
        )
        .unwrap();
        let out = common::nac_sim(&case, &["baseball", "--resume", "run"]);
        let err = common::stderr(&out);
        assert!(!err.contains("panicked"), "case {n}: {err}");
        if out.status.success() {
            tally.accepted += 1;
        } else {
            assert!(
                err.starts_with("error: ") && err.lines().count() == 1,
                "case {n}: {err}"
            );
            tally.refused += 1;
        }
        assert_eq!(
            common::snapshot(&outside),
            before,
            "case {n} wrote outside its folder: {}",
            c["outputs"]
        );
    }
    eprintln!("fuzzed checkpoint output paths: {tally:?}");
    assert!(tally.accepted >= 3 && tally.refused > 50, "{tally:?}");
}
