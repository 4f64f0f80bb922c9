//! `swing`: one simulated swing.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::Error;
use nac_sim::error::Within;
use nac_sim::files::{self, Summary};
use nac_sim::record::{Recorder, RecordingTarget, log_single_swing};
use nac_sim::saved::PolicyFile;
use nac_sim::sim::swing::SwingOutcome;
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, mean_swing, run_swing};

use super::{ConfigArgs, RecordArgs, RobotArgs, config, print_config};

#[derive(Args, Debug)]
pub struct SwingArgs {
    #[command(flatten)]
    config: ConfigArgs,
    #[command(flatten)]
    record: RecordArgs,
    #[command(flatten)]
    robot: RobotArgs,
    /// The demonstration the primitive imitates (e.g. one written by `nac-sim demo`).
    #[arg(long, value_name = "PATH", conflicts_with = "policy")]
    demo: Option<PathBuf>,
    /// Turn air drag off.
    #[arg(long)]
    no_drag: bool,
    /// Turn the Magnus lift off.
    #[arg(long)]
    no_lift: bool,
    /// Replay a policy saved by `baseball` (its swing configuration and primitive) instead of the
    /// imitation-initialised primitive.
    #[arg(long, value_name = "PATH")]
    policy: Option<PathBuf>,
    /// Write the joints' desired and measured angles (rad) at every physics step as CSV here
    /// (columns `time_s`, then `<joint>_des` and `<joint>` per joint).
    #[arg(long, value_name = "PATH")]
    joints_csv: Option<PathBuf>,
}

/// What `swing --summary` writes: the outcome and the effort of the swing.
#[derive(serde::Serialize, serde::Deserialize)]
struct SwingSummary {
    command: String,
    urdf: PathBuf,
    effort: f64,
    #[serde(flatten)]
    outcome: SwingOutcome,
}

pub fn run(args: SwingArgs) -> Result<()> {
    let policy = args
        .policy
        .as_deref()
        .map(files::load::<PolicyFile>)
        .transpose()?;
    let base = policy
        .as_ref()
        .map_or_else(SwingConfig::default, |p| p.swing.clone());
    let mut config = config::with_file(&base, &args.config)?;
    args.robot.apply(&mut config.scene)?;
    if let Some(demo) = &args.demo {
        config.demonstration = demo.clone();
    }
    if args.no_drag {
        config.scene.air.drag = false;
    }
    if args.no_lift {
        config.scene.air.lift = false;
    }
    config.validate()?;
    if print_config(&args.config, &config)? {
        return Ok(());
    }
    let (setup, source) = match (&policy, &args.policy) {
        (Some(file), Some(path)) => (
            policy_setup(config, file, path)?,
            format!("policy {}", path.display()),
        ),
        _ => {
            let setup = SwingSetup::load(config)?;
            let source = if setup.generated_demo {
                "primitive imitating a demonstration generated for this arm (nac-sim demo)"
            } else {
                "imitation-initialised primitive"
            };
            (setup, source.to_string())
        }
    };
    let target = args.record.target("swing.rrd");
    let recorder = target
        .clone()
        .map(|t| Recorder::open("nac-sim swing", t))
        .transpose()?;
    let record = recorder.is_some() || args.joints_csv.is_some();
    let result = match &policy {
        Some(file) => mean_swing(&setup, &file.layout(&setup)?, &file.policy, record)?,
        None => run_swing(&setup, &setup.dmp.param_vector(), record)?,
    };
    print_report(&setup, &source, &result.outcome);
    if let (Some(path), Some(trace)) = (&args.joints_csv, &result.trace) {
        files::write_atomically(
            path,
            nac_sim::record::swing_report::joints_csv(trace, &setup.joint_names).as_bytes(),
        )?;
        println!("  joint angles     {}", path.display());
    }
    if let Some(recorder) = recorder {
        log_single_swing(&recorder.stream, &setup, &result)?;
        recorder.finish()?;
        if let Some(RecordingTarget::File(path)) = &target {
            println!("  recording        {}", path.display());
        }
    }
    if let Some(path) = &args.config.summary {
        files::save(
            path,
            &Summary(SwingSummary {
                command: "swing".into(),
                urdf: setup.urdf_path().to_path_buf(),
                effort: result.effort,
                outcome: result.outcome.clone(),
            }),
        )?;
    }
    Ok(())
}

/// The swing's report: the arm, what is held and not checked, and the outcome's lines.
fn print_report(setup: &SwingSetup, source: &str, outcome: &SwingOutcome) {
    println!(
        "swing of {} ({} joints), {source}",
        setup.urdf_path().display(),
        setup.dof()
    );
    super::print_robot(&setup.robot, &setup.config.scene.actuators);
    for (label, value) in nac_sim::record::swing_report::outcome_lines(outcome) {
        println!("  {label:<16} {value}");
    }
}

/// The setup for replaying `file`: its primitive on the configured robot, whose joints must be
/// the ones the policy was learned for.
fn policy_setup(
    config: SwingConfig,
    file: &PolicyFile,
    path: &std::path::Path,
) -> nac_sim::Result<std::sync::Arc<SwingSetup>> {
    let robot = config.scene.load_robot().within("scene")?;
    let names = robot.model.actuated_joint_names();
    if names != file.joint_names {
        return Err(robot.annotate(Error::Json {
            path: path.to_path_buf(),
            message: format!(
                "was learned for joints [{}] but the robot {} has [{}]",
                file.joint_names.join(", "),
                robot.model.source().display(),
                names.join(", ")
            ),
        }));
    }
    let primitive = file.primitive().map_err(|e| robot.annotate(e))?;
    SwingSetup::with_dmp(config, robot, names, primitive)
}
