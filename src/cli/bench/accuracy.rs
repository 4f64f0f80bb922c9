//! `bench accuracy` and `bench mujoco`: what each setting of Rapier's substeps costs and how far
//! it is from a converged swing, and the same swing in MuJoCo side by side.

use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

use nac_sim::assets;
use nac_sim::sim::actuator::Drive;
use nac_sim::sim::urdf::Geometry;
use nac_sim::tasks::baseball::accuracy::{swing_errors, swing_set};
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};
use nac_sim::{Error, Result};

use super::figures::{Figures, median, timed};

/// Solver substeps per 1 ms physics step of the reference swing.
pub const REFERENCE_SUBSTEPS: usize = 64;
/// The swing set: the imitation and seven swings around it (weights perturbed by N(0, 10²)).
const SET_SIZE: usize = 8;
const SET_SCALE: f64 = 10.0;
const SET_SEED: u64 = 7;

fn setup_with(drive: Drive, substeps: usize) -> Result<std::sync::Arc<SwingSetup>> {
    let mut config = SwingConfig::default();
    config.scene.actuators.drive = drive;
    config.scene.solver_iterations = substeps;
    SwingSetup::load(config)
}

/// For each drive and its substeps (motor rows: 2, 4, 8, 16; implicit PD: 1, 2, 4): the cost of
/// one rollout and the largest errors over the swing set against motor rows at 64 substeps (which
/// follows Pinocchio's continuous-law reference to 0.003 rad, `tests/it/driven_dynamics.rs`).
pub fn accuracy(repeats: usize, figures: &mut Figures) -> Result<()> {
    let reference = setup_with(Drive::MotorRows, REFERENCE_SUBSTEPS)?;
    let swings = swing_set(&reference, SET_SIZE, SET_SCALE, SET_SEED);
    let settings = [
        (Drive::MotorRows, 2),
        (Drive::MotorRows, 4),
        (Drive::MotorRows, 8),
        (Drive::MotorRows, 16),
        (Drive::ImplicitPd, 1),
        (Drive::ImplicitPd, 2),
        (Drive::ImplicitPd, 4),
    ];
    for (drive, substeps) in settings {
        let setup = setup_with(drive, substeps)?;
        let params = setup.dmp.param_vector();
        let mut ms = Vec::with_capacity(repeats);
        for _ in 0..repeats {
            let (s, r) = timed(|| run_swing(&setup, &params, false));
            r?;
            ms.push(s * 1e3);
        }
        let (key, label) = match drive {
            Drive::MotorRows => ("motor_rows", "motor rows"),
            Drive::ImplicitPd => ("implicit_pd", "implicit PD"),
        };
        let name = format!("accuracy.{key}.substeps_{substeps}");
        println!("  {label}, {substeps} substeps per 1 ms step:");
        figures.samples(
            &format!("{name}.rollout_ms"),
            "    one rollout (the imitation swing)",
            "ms",
            ms,
        );
        let e = swing_errors(&setup, &reference, &swings)?;
        for (what, label, unit, value) in [
            (
                "joint_rad",
                "    joint angle, up to the impact",
                "rad",
                e.joint_rad,
            ),
            (
                "bat_speed_mps",
                "    bat speed at the impact",
                "m/s",
                e.bat_speed_mps,
            ),
            ("exit_speed_mps", "    exit speed", "m/s", e.exit_speed_mps),
            (
                "launch_angle_deg",
                "    launch angle",
                "deg",
                e.launch_angle_deg,
            ),
            ("backspin_rpm", "    backspin", "rpm", e.backspin_rpm),
            ("distance_m", "    flight distance", "m", e.distance_m),
            (
                "contact_mismatches",
                "    swings hitting under one setting only",
                "swings",
                e.contact_mismatches as f64,
            ),
        ] {
            figures.single(&format!("{name}.error.{what}"), label, unit, value);
        }
    }
    Ok(())
}

/// Rollouts per engine in each round of `bench mujoco`: a round times this many nac-sim
/// rollouts, then as many MuJoCo rollouts in the script's serving process, so that the two are
/// timed within some 50 ms of each other, under the same load of the machine.
const ROLLOUTS_PER_ROUND: usize = 5;

/// The imitation swing in nac-sim and in MuJoCo (`scripts/mujoco_swing.py`, run with `python`),
/// on the same arm, targets, step and rollout length: cost per rollout and per step over
/// `rounds` interleaved rounds of [`ROLLOUTS_PER_ROUND`] rollouts each (each engine's median over
/// all its rollouts; the ratio of the two engines' medians within each round, its median and
/// range over the rounds), and each engine's joint error against its own much finer step.
pub fn mujoco(rounds: usize, python: &str, figures: &mut Figures) -> Result<()> {
    let setup = SwingSetup::load(SwingConfig::default())?;
    let params = setup.dmp.param_vector();
    let result = run_swing(&setup, &params, true)?;
    // A recorded swing runs on to the landing; an unrecorded one stops once the ball is hit.
    let steps = run_swing(&setup, &params, false)?.outcome.physics_steps;
    let horizon_ms = result
        .outcome
        .contact_time_s
        .map_or(steps, |t| (t * 1e3) as usize);
    let trace = result
        .trace
        .as_ref()
        .ok_or_else(|| Error::Internal("a recorded swing has no trace".into()))?;
    let run = MujocoRun::of(python, &setup, trace, steps, ROLLOUTS_PER_ROUND, horizon_ms)?;
    // MuJoCo's version and accuracy from one plain run of the script.
    let mj = run.measure()?;
    let mut server = run.serve()?;
    let rounds = rounds.max(1);
    let mut ours = Vec::with_capacity(rounds * ROLLOUTS_PER_ROUND);
    let mut theirs = Vec::with_capacity(rounds * ROLLOUTS_PER_ROUND);
    let mut ratios = Vec::with_capacity(rounds);
    for _ in 0..rounds {
        let mut ms = Vec::with_capacity(ROLLOUTS_PER_ROUND);
        for _ in 0..ROLLOUTS_PER_ROUND {
            let (s, r) = timed(|| run_swing(&setup, &params, false));
            r?;
            ms.push(s * 1e3);
        }
        let mut mj_ms = server.batch(ROLLOUTS_PER_ROUND)?;
        ratios.push(median(&mut ms) / median(&mut mj_ms));
        ours.extend(ms);
        theirs.extend(mj_ms);
    }
    server.finish()?;
    let rollout = figures.samples(
        "mujoco.nac_sim_rollout_ms",
        "nac-sim (Rapier, the default drive and substeps): one rollout",
        "ms",
        ours,
    );
    figures.single(
        "mujoco.nac_sim_step_us",
        "nac-sim: per physics step",
        "µs",
        rollout * 1e3 / steps as f64,
    );
    let reference = setup_with(Drive::MotorRows, REFERENCE_SUBSTEPS)?;
    let e = swing_errors(&setup, &reference, &[params])?;
    figures.single(
        "mujoco.nac_sim_joint_error_rad",
        "nac-sim: joint error vs motor rows at 64 substeps, to the impact",
        "rad",
        e.joint_rad,
    );
    println!(
        "  MuJoCo {}, implicitfast integrator, 1 ms steps:",
        mj.mujoco
    );
    let mujoco_rollout = figures.samples(
        "mujoco.rollout_ms",
        "  MuJoCo: one rollout (its C++ rollout, one thread)",
        "ms",
        theirs,
    );
    figures.single(
        "mujoco.step_us",
        "  MuJoCo: per physics step",
        "µs",
        mujoco_rollout * 1e3 / steps as f64,
    );
    figures.single(
        "mujoco.joint_error_rad",
        "  MuJoCo: joint error vs a 40× finer step, to the impact",
        "rad",
        mj.joint_error_rad_vs_fine,
    );
    figures.samples(
        "mujoco.rollout_ratio",
        "nac-sim / MuJoCo, per rollout, by round",
        "×",
        ratios,
    );
    let swing = ["swing".to_string(), "--no-rrd".into()];
    match instructions(&run, &swing, "nac_sim::rollout::run_episode_in*")? {
        Some(n) => {
            figures.single(
                "mujoco.nac_sim_rollout_instructions",
                "nac-sim: instructions per rollout (the episode, flight included)",
                "instructions",
                n.episode,
            );
            figures.single(
                "mujoco.nac_sim_physics_instructions",
                "nac-sim: of which Rapier's physics steps",
                "instructions",
                n.physics,
            );
            figures.single(
                "mujoco.rollout_instructions",
                "  MuJoCo: instructions per rollout (its mj_step calls)",
                "instructions",
                n.mujoco,
            );
            figures.single(
                "mujoco.instruction_ratio",
                "nac-sim / MuJoCo, instructions per rollout",
                "×",
                n.episode / n.mujoco,
            );
        }
        None => println!("  note: valgrind is not on PATH; instructions per rollout not counted"),
    }
    Ok(())
}

/// MuJoCo rollouts whose instructions are counted (after the script's warm-up rollout, also
/// counted): the count is divided by this plus one.
const COUNTED_MUJOCO_ROLLOUTS: usize = 2;

/// Instructions per rollout, counted by valgrind's callgrind (`Ir`, the machine's load does not
/// change them), where valgrind is on PATH: nac-sim's, within the functions matching `within`
/// of one unrecorded swing run by the command `swing` (the episode: the DMP, the policy, contact
/// and flight included), and MuJoCo's `mj_step` calls of one rollout of `run`'s script.
pub(super) fn instructions(
    run: &MujocoRun,
    swing: &[String],
    within: &str,
) -> Result<Option<Instructions>> {
    if Command::new("valgrind").arg("--version").output().is_err() {
        return Ok(None);
    }
    let dir = std::env::temp_dir().join(format!("nac-sim-callgrind-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let result = instructions_in(run, swing, within, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    result.map(Some)
}

fn instructions_in(
    run: &MujocoRun,
    swing: &[String],
    within: &str,
    dir: &Path,
) -> Result<Instructions> {
    let exe = std::env::current_exe().map_err(|e| Error::environment("nac-sim's own path", e))?;
    let ours_out = dir.join("nac-sim.callgrind");
    let mut ours = Command::new("valgrind");
    ours.args(callgrind_args(&ours_out, within))
        .arg(exe)
        .args(swing)
        .current_dir(dir);
    let episode = collected(ours, &ours_out)?;
    let physics = inclusive(&ours_out, PHYSICS_STEP)?;
    let theirs_out = dir.join("mujoco.callgrind");
    let script = run.command(dir)?;
    let mut theirs = Command::new("valgrind");
    theirs
        .args(callgrind_args(&theirs_out, "mj_step"))
        .arg(script.get_program())
        .args(script.get_args())
        .args([
            "--no-accuracy",
            "--repeats",
            &COUNTED_MUJOCO_ROLLOUTS.to_string(),
        ]);
    let mujoco = collected(theirs, &theirs_out)? / (COUNTED_MUJOCO_ROLLOUTS + 1) as f64;
    Ok(Instructions {
        episode,
        physics,
        mujoco,
    })
}

/// Instructions of one rollout ([`instructions`]).
pub(super) struct Instructions {
    /// nac-sim's whole episode.
    pub(super) episode: f64,
    /// Of which Rapier's physics steps ([`PHYSICS_STEP`]).
    pub(super) physics: f64,
    /// MuJoCo's `mj_step` calls.
    pub(super) mujoco: f64,
}

/// Rapier's physics step, as callgrind_annotate names it.
const PHYSICS_STEP: &str = "rapier3d::pipeline::physics_world::PhysicsWorld::step";

/// The inclusive instructions of the function named by `function` in callgrind's output `out`
/// (by `callgrind_annotate --inclusive=yes`).
fn inclusive(out: &Path, function: &str) -> Result<f64> {
    let what = "callgrind_annotate";
    let report = Command::new(what)
        .arg("--inclusive=yes")
        .arg(out)
        .output()
        .map_err(|e| Error::environment(what, e))?;
    inclusive_in(&String::from_utf8_lossy(&report.stdout), function)
        .ok_or_else(|| Error::environment(what, format!("no {function} in {}", out.display())))
}

/// The largest inclusive count that `report` (callgrind_annotate's text) gives `function`. A
/// function's line reads `count (share) file:function`, followed by ` [object]` unless the object
/// lies under the directory it was run from.
fn inclusive_in(report: &str, function: &str) -> Option<f64> {
    report
        .lines()
        .filter_map(|l| {
            let mut words = l.split_whitespace();
            let count = words.next()?.replace(',', "").parse::<f64>().ok()?;
            let _share = words.next()?;
            let (_file, name) = words.next()?.rsplit_once(".rs:")?;
            (name == function).then_some(count)
        })
        .fold(None, |m: Option<f64>, v| Some(m.map_or(v, |m| m.max(v))))
}

/// Callgrind's options: its output to `out`, counting only inside functions matching `within`.
fn callgrind_args(out: &Path, within: &str) -> Vec<String> {
    vec![
        "--tool=callgrind".into(),
        format!("--callgrind-out-file={}", out.display()),
        format!("--toggle-collect={within}"),
    ]
}

/// Runs `command` (a program under callgrind) and reads the instructions it collected from
/// `out` (the `summary:` line).
fn collected(mut command: Command, out: &Path) -> Result<f64> {
    let what = format!("{:?}", command.get_program());
    let status = command
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map_err(|e| Error::environment(&what, e))?;
    if !status.success() {
        return Err(Error::environment(what, format!("exited with {status}")));
    }
    let text = std::fs::read_to_string(out).map_err(|e| Error::io(out, e))?;
    text.lines()
        .find_map(|l| l.strip_prefix("summary:"))
        .and_then(|v| v.trim().parse::<f64>().ok())
        .filter(|&n| n > 0.0)
        .ok_or_else(|| Error::environment(what, "callgrind counted no instructions"))
}

/// What `scripts/mujoco_swing.py --json` writes.
#[derive(serde::Deserialize)]
struct MujocoFigures {
    /// MuJoCo's version.
    mujoco: String,
    /// Largest joint error against a 40× finer step, to the impact (rad).
    joint_error_rad_vs_fine: f64,
}

/// The bat nac-sim attaches to the arm's end link, for the MuJoCo script (`--bat`): the end
/// link's name, the grip frame in it (position m, quaternion w, x, y, z), the bat's mass (kg),
/// centre of mass and principal moments (kg·m², about its axis first) in the grip frame, and
/// its collision capsules (end points in the grip frame, radius, m). `None` when the end link is
/// the bat itself (the URDF then carries it).
fn held_bat_json(setup: &SwingSetup) -> Result<Option<String>> {
    let Some(held) = &setup.robot.held else {
        return Ok(None);
    };
    let link = held.spec.link("bat");
    let inertial = link
        .inertial
        .ok_or_else(|| Error::Internal("a made bat has no inertial".into()))?;
    let capsules: Vec<serde_json::Value> = link
        .collisions
        .iter()
        .filter_map(|shape| match shape.geometry {
            Geometry::Capsule { radius, length } => {
                let half = shape.origin.rotation * nalgebra::Vector3::z() * (length / 2.0);
                let (a, b) = (
                    shape.origin.translation.vector - half,
                    shape.origin.translation.vector + half,
                );
                Some(serde_json::json!({
                    "fromto": [a.x, a.y, a.z, b.x, b.y, b.z],
                    "radius": radius,
                }))
            }
            _ => None,
        })
        .collect();
    let q = held.grip.rotation;
    let c = inertial.origin.translation.vector;
    let d = inertial.inertia.diagonal();
    Ok(Some(
        serde_json::json!({
            "parent": setup.config.scene.end_link,
            "pos": [held.grip.translation.x, held.grip.translation.y, held.grip.translation.z],
            "quat": [q.w, q.i, q.j, q.k],
            "mass": inertial.mass,
            "com": [c.x, c.y, c.z],
            "inertia": [d.x, d.y, d.z],
            "capsules": capsules,
        })
        .to_string(),
    ))
}

/// One run of the MuJoCo script on the same swing.
pub(super) struct MujocoRun<'a> {
    python: &'a str,
    urdf: &'a Path,
    joints_csv: String,
    /// The held bat (see [`held_bat_json`]).
    bat_json: Option<String>,
    steps: usize,
    repeats: usize,
    horizon_ms: usize,
    /// The root's place (m) and yaw about Z (deg).
    mount: [f64; 4],
    /// The driven joints' efforts (N·m).
    efforts: Vec<f64>,
    /// Whether MuJoCo loads the URDF without its meshes, the joints nac-sim holds fixed (a
    /// robot package's URDF).
    pub(super) bare: bool,
}

impl<'a> MujocoRun<'a> {
    /// The run of `setup`'s swing, its targets from `trace`, `steps` physics steps long.
    pub(super) fn of(
        python: &'a str,
        setup: &'a SwingSetup,
        trace: &nac_sim::sim::swing::SwingTrace,
        steps: usize,
        repeats: usize,
        horizon_ms: usize,
    ) -> Result<Self> {
        let scene = &setup.config.scene;
        let [x, y, z] = scene.mount_position;
        Ok(Self {
            python,
            urdf: setup.urdf_path(),
            joints_csv: nac_sim::record::swing_report::joints_csv(trace, &setup.joint_names),
            bat_json: held_bat_json(setup)?,
            steps,
            repeats,
            horizon_ms,
            mount: [x, y, z, scene.mount_yaw_deg],
            efforts: setup.model.scene().robot.effort.clone(),
            bare: false,
        })
    }
}

impl MujocoRun<'_> {
    /// Runs the script in a temporary folder and reads its figures.
    fn measure(&self) -> Result<MujocoFigures> {
        let dir = std::env::temp_dir().join(format!("nac-sim-mujoco-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let result = self.measure_in(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        result
    }

    fn measure_in(&self, dir: &Path) -> Result<MujocoFigures> {
        let json = dir.join("mujoco.json");
        let mut command = self.command(dir)?;
        let what = || format!("{} {}", self.python, assets::MUJOCO_SCRIPT);
        let out = command
            .args(["--repeats", &self.repeats.to_string()])
            .args(["--horizon-ms", &self.horizon_ms.to_string()])
            .args(["--json", &json.to_string_lossy()])
            .output()
            .map_err(|e| Error::environment(what(), e))?;
        if !out.status.success() {
            return Err(Error::environment(
                what(),
                format!(
                    "failed (is MuJoCo installed? pip install mujoco==4.1.0): {}",
                    String::from_utf8_lossy(&out.stderr)
                        .lines()
                        .last()
                        .unwrap_or("")
                ),
            ));
        }
        let text = std::fs::read_to_string(&json).map_err(|e| Error::io(&json, e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::Internal(format!("MuJoCo script's JSON: {e}")))
    }
}

impl MujocoRun<'_> {
    /// The script's command on this swing, with what every run of it takes: the targets and
    /// the held bat written to `dir`, the URDF, the rollout's length and the integrator.
    fn command(&self, dir: &Path) -> Result<Command> {
        let csv = dir.join("joints.csv");
        std::fs::write(&csv, &self.joints_csv).map_err(|e| Error::io(&csv, e))?;
        // The script and the shipped URDF are compiled into nac-sim: written out for Python.
        let script = assets::on_disk(Path::new(assets::MUJOCO_SCRIPT), dir)?;
        let urdf = assets::on_disk(self.urdf, dir)?;
        let mut command = Command::new(self.python);
        command
            .arg(script)
            .arg(&csv)
            .args(["--urdf", &urdf.to_string_lossy()])
            .args(["--steps", &self.steps.to_string()])
            .args(["--integrator", "implicitfast"])
            .arg("--mount")
            .args(self.mount.map(|v| v.to_string()))
            .arg("--efforts")
            .arg(
                self.efforts
                    .iter()
                    .map(|e| e.to_string())
                    .collect::<Vec<_>>()
                    .join(","),
            );
        if self.bare {
            command.arg("--bare");
        }
        if let Some(json) = &self.bat_json {
            let path = dir.join("bat.json");
            std::fs::write(&path, json).map_err(|e| Error::io(&path, e))?;
            command.arg("--bat").arg(&path);
        }
        Ok(command)
    }

    /// Starts the script in its serving mode (`--serve`), with the targets in `dir`, and waits
    /// until it is ready to time batches.
    fn serve(&self) -> Result<MujocoServer> {
        let dir = std::env::temp_dir().join(format!("nac-sim-mujoco-serve-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let what = format!("{} {} --serve", self.python, assets::MUJOCO_SCRIPT);
        let mut child = self
            .command(&dir)?
            .args(["--no-accuracy", "--serve"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| Error::environment(&what, e))?;
        let stdin = child.stdin.take();
        let stdout = child.stdout.take().map(BufReader::new);
        let (Some(stdin), Some(stdout)) = (stdin, stdout) else {
            return Err(Error::environment(&what, "no pipe to the script"));
        };
        let mut server = MujocoServer {
            child,
            stdin: Some(stdin),
            stdout,
            what,
            dir,
        };
        let line = server.line()?;
        if line.trim() != "ready" {
            return Err(Error::environment(&server.what, format!("said {line:?}")));
        }
        Ok(server)
    }
}

/// The MuJoCo script serving timed batches of rollouts over its standard input and output.
struct MujocoServer {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    what: String,
    dir: PathBuf,
}

impl MujocoServer {
    /// The next line the script writes (an error once it has ended).
    fn line(&mut self) -> Result<String> {
        let mut line = String::new();
        let n = self
            .stdout
            .read_line(&mut line)
            .map_err(|e| Error::environment(&self.what, e))?;
        if n == 0 {
            return Err(Error::environment(
                &self.what,
                "ended early (is MuJoCo installed? pip install mujoco==4.1.0)",
            ));
        }
        Ok(line)
    }

    /// Times `n` MuJoCo rollouts; their times (ms).
    fn batch(&mut self, n: usize) -> Result<Vec<f64>> {
        let stdin = self
            .stdin
            .as_mut()
            .ok_or_else(|| Error::Internal("the MuJoCo server was finished".into()))?;
        writeln!(stdin, "{n}")
            .and_then(|()| stdin.flush())
            .map_err(|e| Error::environment(&self.what, e))?;
        let line = self.line()?;
        let seconds: Vec<f64> = serde_json::from_str(&line)
            .map_err(|e| Error::environment(&self.what, format!("wrote {line:?}: {e}")))?;
        Ok(seconds.into_iter().map(|s| s * 1e3).collect())
    }

    /// Ends the script (its input closes) and checks that it exited cleanly.
    fn finish(mut self) -> Result<()> {
        drop(self.stdin.take());
        let status = self
            .child
            .wait()
            .map_err(|e| Error::environment(&self.what, e))?;
        if status.success() {
            Ok(())
        } else {
            Err(Error::environment(
                &self.what,
                format!("exited with {status}"),
            ))
        }
    }
}

impl Drop for MujocoServer {
    fn drop(&mut self) {
        drop(self.stdin.take());
        let _ = self.child.wait();
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[cfg(test)]
mod tests {
    use super::{PHYSICS_STEP, inclusive_in};

    #[test]
    fn the_physics_step_is_read_with_or_without_its_object() {
        let away = "28,980,127 (81.45%)  /work/main/vendor/rapier3d/src/pipeline/physics_world.rs:\
                    rapier3d::pipeline::physics_world::PhysicsWorld::step [/work/main/target/release/nac-sim]\n\
                    28,967,950 (81.42%)  vendor/rapier3d/src/pipeline/physics_pipeline/mod.rs:\
                    rapier3d::pipeline::physics_world::PhysicsWorld::step\n";
        let within = away.replace(" [/work/main/target/release/nac-sim]", "");
        assert_eq!(inclusive_in(away, PHYSICS_STEP), Some(28_980_127.0));
        assert_eq!(inclusive_in(&within, PHYSICS_STEP), Some(28_980_127.0));
        let callee = "1,000 (1.00%)  src/a.rs:rapier3d::pipeline::physics_world::PhysicsWorld::step_inner\n\
                      2,000 (2.00%)  => src/b.rs:rapier3d::pipeline::physics_world::PhysicsWorld::step (451x)\n";
        assert_eq!(inclusive_in(callee, PHYSICS_STEP), None);
    }
}
