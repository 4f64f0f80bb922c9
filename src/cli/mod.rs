//! Parsing, configuration and reporting for each command; the library does the work.
//!
//! Every command's effective configuration is a serde struct: defaults, then `--config FILE`
//! (JSON, unknown keys rejected), then command-line flags; `--print-config` prints it as JSON
//! and exits. The option groups ([`ConfigArgs`], [`RecordArgs`], [`LearnArgs`], [`RunArgs`],
//! [`RobotArgs`]) are declared once here and flattened into every command that takes them.

mod baseball;
mod bench;
mod check;
mod compare;
mod config;
mod demo;
mod experiments;
mod flight;
mod learning;
mod signals;
mod swing;

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use serde::Serialize;

use nac_sim::learn::Algorithm;
use nac_sim::record::{DEFAULT_VIEWER, RecordingTarget};
use nac_sim::sim::scene::SceneConfig;

#[derive(Parser, Debug)]
#[command(
    name = "nac-sim",
    version,
    about = "Natural Actor-Critic (Peters & Schaal 2008): a URDF arm learns a baseball swing in Rapier, recorded to Rerun"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Learn the swing with episodic NAC (the main job): prints progress and a report, writes
    /// baseball.rrd and baseball_policy.json.
    Baseball(baseball::BaseballArgs),
    /// Simulate one swing of the imitation-initialised primitive (or a saved policy) and report
    /// the ball's flight.
    Swing(swing::SwingArgs),
    /// The paper's scalar LQR (Fig. 1): learn u ~ N(k x, σ²); `--field` writes the vanilla and
    /// natural gradient fields over (k, σ).
    Lqr(experiments::LqrArgs),
    /// The paper's cart-pole (Fig. 3): learn u ~ N(K x, σ²) with NAC or vanilla gradients.
    Cartpole(experiments::ExperimentArgs),
    /// The paper's single-DOF motor primitive (Fig. 4).
    Toy(experiments::ExperimentArgs),
    /// Generate an imitation swing for any arm (inverse kinematics of a batter's arc), checked in
    /// simulation.
    Demo(demo::DemoArgs),
    /// The flight of one batted ball from the tee: carry, hang time, apex, landing point.
    Flight(flight::FlightArgs),
    /// Compare learners over many seeds (median and interquartile range), optionally as shards
    /// merged later (Slurm job arrays: scripts/slurm/compare.sbatch).
    Compare(compare::CompareArgs),
    /// Measure speed and size (see `bench --help`).
    Bench(bench::BenchArgs),
    /// Print what nac-sim reads of a URDF (tree, joints driven or held, masses, bounds,
    /// warnings), or refuse it in one line with exit code 2.
    Check(check::CheckArgs),
}

/// Configuration and summary options every command takes.
#[derive(Args, Debug, Clone)]
pub struct ConfigArgs {
    /// JSON configuration file; command-line flags override it.
    #[arg(long, value_name = "PATH")]
    pub config: Option<PathBuf>,
    /// Print the effective configuration as JSON and exit.
    #[arg(long)]
    pub print_config: bool,
    /// Write a JSON summary here.
    #[arg(long, value_name = "PATH")]
    pub summary: Option<PathBuf>,
}

/// Recording options every command that records takes.
#[derive(Args, Debug, Clone)]
pub struct RecordArgs {
    /// Rerun recording to write [default: <command>.rrd].
    #[arg(long, value_name = "PATH", conflicts_with = "no_rrd")]
    pub rrd: Option<PathBuf>,
    /// Write no recording.
    #[arg(long, conflicts_with = "connect")]
    pub no_rrd: bool,
    /// Stream the recording to a running Rerun viewer instead of a file [default address:
    /// rerun+http://127.0.0.1:9876/proxy].
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = DEFAULT_VIEWER)]
    pub connect: Option<String>,
}

impl RecordArgs {
    /// Where the recording goes: the viewer, the file (`default_file` unless `--rrd`), or nowhere.
    pub fn target(&self, default_file: &str) -> Option<RecordingTarget> {
        if let Some(address) = &self.connect {
            Some(RecordingTarget::Viewer(address.clone()))
        } else if self.no_rrd {
            None
        } else {
            Some(RecordingTarget::File(
                self.rrd.clone().unwrap_or_else(|| default_file.into()),
            ))
        }
    }
}

/// Which robot and how it is read: the options `baseball`, `swing` and `demo` share.
#[derive(Args, Debug, Clone)]
pub struct RobotArgs {
    /// The batter: `arm` (the shipped one-arm batter, the default) or `human` (the shipped
    /// full-body batter, both hands on the bat: urdf/batter.urdf and its scene); the other robot
    /// options apply over it.
    #[arg(long, value_name = "BATTER", value_parser = ["arm", "human"])]
    pub batter: Option<String>,
    /// Another robot's URDF file (its bat/end link is named by --end-link or the configuration).
    #[arg(long, value_name = "PATH")]
    pub urdf: Option<PathBuf>,
    /// The link that is (or holds) the bat.
    #[arg(long, value_name = "NAME")]
    pub end_link: Option<String>,
    /// Where `package://NAME/…` mesh URIs point (repeatable; before ROS_PACKAGE_PATH).
    #[arg(long, value_name = "NAME=DIR", value_parser = parse_package_path)]
    pub package_path: Vec<(String, PathBuf)>,
    /// Comma-separated joints the swing drives [default: the revolute chain from the root to the
    /// end link]; the others are held at zero.
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    pub joints: Vec<String>,
    /// A MoveIt SRDF whose <disable_collisions> link pairs are not checked for self-collision.
    #[arg(long, value_name = "PATH")]
    pub srdf: Option<PathBuf>,
    /// A joint's actuator limits, replacing the URDF's: effort (N·m) and velocity (rad/s)
    /// (repeatable; scene.joint_limits).
    #[arg(long, value_name = "NAME=EFFORT,VELOCITY", value_parser = parse_joint_limit)]
    pub joint_limit: Vec<(String, nac_sim::sim::urdf::ActuatorLimit)>,
    /// A counterbalance spring the URDF leaves out, on a driven joint: the share (0–1) of the
    /// arm's own gravity torque there it gives (repeatable; scene.counterbalance).
    #[arg(long, value_name = "NAME=SHARE", value_parser = parse_counterbalance)]
    pub counterbalance: Vec<(String, f64)>,
    /// The axis of the robot's root frame that points up: z (URDF's convention), y or x
    /// (scene.up_axis).
    #[arg(long, value_name = "AXIS", value_parser = parse_up_axis)]
    pub up_axis: Option<nac_sim::sim::scene::UpAxis>,
}

impl RobotArgs {
    /// Whether any robot option was given.
    pub fn any(&self) -> bool {
        self.batter.is_some()
            || self.urdf.is_some()
            || self.end_link.is_some()
            || !self.package_path.is_empty()
            || !self.joints.is_empty()
            || self.srdf.is_some()
            || !self.joint_limit.is_empty()
            || !self.counterbalance.is_empty()
            || self.up_axis.is_some()
    }

    /// Sets the given options on `scene` (package paths are added to the configured ones).
    pub fn apply(&self, scene: &mut SceneConfig) -> nac_sim::Result<()> {
        if let Some(name) = &self.batter {
            *scene = std::mem::take(scene).with_batter(name)?;
        }
        if let Some(urdf) = &self.urdf {
            scene.urdf = urdf.clone();
        }
        if let Some(end_link) = &self.end_link {
            scene.end_link = end_link.clone();
        }
        for (name, dir) in &self.package_path {
            scene.package_paths.0.insert(name.clone(), dir.clone());
        }
        if !self.joints.is_empty() {
            scene.joints = self.joints.clone();
        }
        if let Some(srdf) = &self.srdf {
            scene.srdf = Some(srdf.clone());
        }
        for (joint, limit) in &self.joint_limit {
            scene.joint_limits.insert(joint.clone(), *limit);
        }
        for (joint, share) in &self.counterbalance {
            scene.counterbalance.insert(joint.clone(), *share);
        }
        if let Some(up) = self.up_axis {
            scene.up_axis = up;
        }
        Ok(())
    }
}

/// What a loaded robot's report says besides the swing: its URDF's warnings (on standard error),
/// the actuators' torque–speed law, the bat and its grip, the joints held (by reason), the
/// bodies whose mass was bounded, and the link pairs not checked for self-collision.
pub fn print_robot(
    robot: &nac_sim::sim::loader::LoadedRobot,
    actuators: &nac_sim::sim::actuator::ActuatorConfig,
) {
    let model = &robot.model;
    for warning in model.warnings() {
        eprintln!("warning: URDF {}: {warning}", model.source().display());
    }
    let law = actuators.for_model(model).torque_velocity;
    let why = match (actuators.torque_velocity, model.is_shipped_arm()) {
        (nac_sim::sim::actuator::TorqueVelocity::Auto, true) => " (human joint strengths)",
        (nac_sim::sim::actuator::TorqueVelocity::Auto, false) => " (the URDF's limits)",
        _ => "",
    };
    println!("  torque–speed     {law}{why}");
    if let Some(bat) = &robot.held {
        println!("  bat              {bat}");
    }
    let mut reasons: Vec<(String, Vec<&str>)> = Vec::new();
    for h in model.held() {
        let why = h.reason.to_string();
        match reasons.iter_mut().find(|(w, _)| *w == why) {
            Some((_, names)) => names.push(&h.name),
            None => reasons.push((why, vec![&h.name])),
        }
    }
    for (why, names) in reasons {
        let shown = if names.len() > 6 {
            format!("{}, … ({} joints)", names[..6].join(", "), names.len())
        } else {
            names.join(", ")
        };
        println!("  held at zero     {shown} ({why})");
    }
    if !model.regularized().is_empty() {
        let bounded: Vec<String> = model
            .regularized()
            .iter()
            .map(ToString::to_string)
            .collect();
        println!("  mass bounded     {}", bounded.join(", "));
    }
    if let Some(pairs) = robot.unchecked_report() {
        println!("  not checked      {pairs}");
    }
}

/// `NAME=DIR` of `--package-path`.
pub fn parse_package_path(text: &str) -> std::result::Result<(String, PathBuf), String> {
    match text.split_once('=') {
        Some((name, dir)) if !name.is_empty() && !dir.is_empty() && !name.contains('/') => {
            Ok((name.to_string(), PathBuf::from(dir)))
        }
        _ => Err(format!("expected NAME=DIR, got '{text}'")),
    }
}

/// `x`, `y` or `z` of `--up-axis`.
pub fn parse_up_axis(text: &str) -> std::result::Result<nac_sim::sim::scene::UpAxis, String> {
    use nac_sim::sim::scene::UpAxis;
    match text {
        "x" => Ok(UpAxis::X),
        "y" => Ok(UpAxis::Y),
        "z" => Ok(UpAxis::Z),
        _ => Err(format!("expected x, y or z, got '{text}'")),
    }
}

/// `NAME=EFFORT,VELOCITY` of `--joint-limit`.
pub fn parse_joint_limit(
    text: &str,
) -> std::result::Result<(String, nac_sim::sim::urdf::ActuatorLimit), String> {
    let usage = || format!("expected NAME=EFFORT,VELOCITY (N·m, rad/s), got '{text}'");
    let (name, values) = text.split_once('=').ok_or_else(usage)?;
    let (effort, velocity) = values.split_once(',').ok_or_else(usage)?;
    let limit = nac_sim::sim::urdf::ActuatorLimit {
        effort: effort.trim().parse().map_err(|_| usage())?,
        velocity: velocity.trim().parse().map_err(|_| usage())?,
    };
    if name.is_empty() {
        return Err(usage());
    }
    limit.validate().map_err(|e| e.to_string())?;
    Ok((name.to_string(), limit))
}

/// Parses `NAME=SHARE` for `--counterbalance`: a joint and a share in [0, 1].
pub fn parse_counterbalance(text: &str) -> std::result::Result<(String, f64), String> {
    let usage = || format!("expected NAME=SHARE with a share in [0, 1], got '{text}'");
    let (name, share) = text.split_once('=').ok_or_else(usage)?;
    let share: f64 = share.trim().parse().map_err(|_| usage())?;
    if name.is_empty() || !(0.0..=1.0).contains(&share) {
        return Err(usage());
    }
    Ok((name.to_string(), share))
}

/// Learning options every learning command takes.
#[derive(Args, Debug, Clone)]
pub struct LearnArgs {
    /// Learning algorithm [default: the task's own: lstdq for cartpole, enac otherwise].
    #[arg(long, value_name = "NAME", value_enum)]
    pub algo: Option<Algorithm>,
    /// Master seed of all random streams.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Exploring episodes to run, rounded up to whole updates of --rollouts.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=nac_sim::train::MAX_EPISODES as u64))]
    pub episodes: Option<u64>,
    /// Exploring rollouts per update.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=nac_sim::train::MAX_EPISODES as u64))]
    pub rollouts: Option<u64>,
    /// Step length: α of a fixed step or ε of a normalised one (the learner's rule stays).
    #[arg(long, value_name = "X", allow_negative_numbers = true, value_parser = parse_positive)]
    pub step_size: Option<f64>,
    /// Worker threads for rollouts (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// Checkpoint options every learning command takes.
#[derive(Args, Debug, Clone)]
pub struct RunArgs {
    /// Run folder: a checkpoint is written there after every update [default: <command>_run].
    #[arg(long, value_name = "DIR")]
    pub run_dir: Option<PathBuf>,
    /// Continue the run whose folder is DIR from its last checkpoint, with its configuration and
    /// outputs (the rest of its recording goes to <rrd>.from-update-N.rrd).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["algo", "seed", "episodes", "rollouts", "step_size", "config", "run_dir"])]
    pub resume: Option<PathBuf>,
}

/// A finite number in [`low`, `high`].
pub fn parse_finite(text: &str, low: f64, high: f64) -> std::result::Result<f64, String> {
    let x: f64 = text.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && (low..=high).contains(&x) {
        Ok(x)
    } else {
        Err(format!(
            "must be a finite number in [{low}, {high}], got {text}"
        ))
    }
}

fn parse_positive(text: &str) -> std::result::Result<f64, String> {
    let x: f64 = text.parse().map_err(|e| format!("{e}"))?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("must be a finite number > 0, got {text}"))
    }
}

/// Runs the command line. A usage error is one line on standard error and exit code 2 (help and
/// version print as usual).
pub fn run() -> Result<()> {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => e.exit(),
        Err(e) => {
            eprintln!("{}", one_line(&e.render().to_string()));
            std::process::exit(2);
        }
    };
    match cli.command {
        Command::Baseball(args) => baseball::run(args),
        Command::Swing(args) => swing::run(args),
        Command::Lqr(args) => experiments::lqr(args),
        Command::Cartpole(args) => experiments::cartpole(args),
        Command::Toy(args) => experiments::toy(args),
        Command::Demo(args) => demo::run(args),
        Command::Flight(args) => flight::run(args),
        Command::Compare(args) => compare::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Check(args) => check::run(args),
    }
}

/// A clap error as one line: its first line, with the indented lines that name the culprits
/// (e.g. the missing arguments) joined to it.
fn one_line(text: &str) -> String {
    let mut lines = text.lines();
    let mut out = lines.next().unwrap_or("error: bad usage").to_string();
    for line in lines {
        if line.starts_with("  ") && !line.trim_start().starts_with("tip:") {
            out.push(' ');
            out.push_str(line.trim());
        } else if !out.is_empty() && line.trim().is_empty() {
            break;
        }
    }
    out
}

/// Prints `config` as JSON when asked; returns whether it did.
pub fn print_config(args: &ConfigArgs, config: &impl Serialize) -> Result<bool> {
    if args.print_config {
        println!("{}", serde_json::to_string_pretty(config)?);
    }
    Ok(args.print_config)
}

/// `path` made absolute against the working directory, so that a resumed run writes where the
/// original would have.
pub fn absolute(path: &Path) -> nac_sim::Result<PathBuf> {
    std::path::absolute(path).map_err(|e| nac_sim::Error::io(path, e))
}
