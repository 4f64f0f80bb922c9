//! `swing`: one simulated swing.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::Error;
use nac_sim::baseball::{PolicyFile, replay};
use nac_sim::record::{Recorder, log_field, log_swing, write_json_atomically};
use nac_sim::swing::{SwingConfig, SwingSetup, run_swing};

use super::{Common, config, print_config, recording_target};

#[derive(Args, Debug)]
pub struct SwingArgs {
    #[command(flatten)]
    common: Common,
    /// Rerun recording to write.
    #[arg(long, value_name = "PATH", default_value = "swing.rrd")]
    rrd: PathBuf,
    /// Write no recording.
    #[arg(long, conflicts_with = "connect")]
    no_rrd: bool,
    /// Another robot's URDF file (its bat/end link is named by --end-link or the configuration).
    #[arg(long, value_name = "PATH")]
    urdf: Option<PathBuf>,
    /// The link that holds the bat.
    #[arg(long, value_name = "NAME")]
    end_link: Option<String>,
    /// Turn air drag off.
    #[arg(long)]
    no_drag: bool,
    /// Replay a policy saved by `baseball` (its swing configuration and primitive) instead of the
    /// imitation-initialised primitive.
    #[arg(long, value_name = "PATH")]
    policy: Option<PathBuf>,
}

pub fn run(args: SwingArgs) -> Result<()> {
    let policy = args.policy.as_deref().map(PolicyFile::load).transpose()?;
    let base = policy
        .as_ref()
        .map_or_else(SwingConfig::default, |p| p.swing.clone());
    let file = config::load(args.common.config.as_deref())?;
    let mut config: SwingConfig = config::layered(&base, file.as_ref())?;
    if let Some(urdf) = &args.urdf {
        config.scene.urdf = urdf.clone();
    }
    if let Some(end_link) = &args.end_link {
        config.scene.end_link = end_link.clone();
    }
    if args.no_drag {
        config.scene.drag.enabled = false;
    }
    config.validate()?;
    if print_config(&args.common, &config)? {
        return Ok(());
    }
    let (setup, source) = match (&policy, &args.policy) {
        (Some(file), Some(path)) => (
            policy_setup(config, file, path)?,
            format!("policy {}", path.display()),
        ),
        _ => (
            SwingSetup::load(config)?,
            "imitation-initialised primitive".to_string(),
        ),
    };
    let target = recording_target(&args.common, (!args.no_rrd).then_some(args.rrd.as_path()));
    let recorder = target
        .map(|t| Recorder::open("nac-sim swing", t))
        .transpose()?;
    let result = match &policy {
        Some(file) => replay(&setup, &file.policy)?,
        None => run_swing(&setup, &setup.dmp.weights, recorder.is_some())?,
    };
    let o = &result.outcome;
    println!(
        "swing of {} ({} joints), {source}",
        setup.urdf_path().display(),
        setup.dof()
    );
    println!(
        "  contact          {}",
        if o.contact { "yes" } else { "no (miss)" }
    );
    println!(
        "  flight distance  {:.2} m ({})",
        o.flight_distance_m,
        if o.fair { "fair" } else { "foul or miss" }
    );
    println!("  exit speed       {:.2} m/s", o.exit_speed_mps);
    println!("  launch angle     {:.1} deg", o.launch_angle_deg);
    println!("  bat speed        {:.2} m/s at contact", o.bat_speed_mps);
    println!(
        "  landing point    ({:.2}, {:.2}) m",
        o.landing_point_m[0], o.landing_point_m[1]
    );
    if let Some(recorder) = recorder {
        log_field(&recorder.stream, &setup.config.scene)?;
        log_swing(&recorder.stream, "swing", &setup, &result)?;
        recorder.finish()?;
        if args.common.connect.is_none() {
            println!("  recording        {}", args.rrd.display());
        }
    }
    if let Some(path) = &args.common.summary {
        write_json_atomically(
            path,
            &serde_json::json!({
                "command": "swing",
                "urdf": setup.urdf_path(),
                "flight_distance_m": o.flight_distance_m,
                "exit_speed_mps": o.exit_speed_mps,
                "launch_angle_deg": o.launch_angle_deg,
                "contact": o.contact,
                "fair": o.fair,
                "landing_point_m": o.landing_point_m,
                "spray_angle_deg": o.spray_angle_deg,
                "bat_speed_mps": o.bat_speed_mps,
                "landing_time_s": o.landing_time_s,
                "effort": result.effort,
                "physics_steps": o.physics_steps,
            }),
        )?;
    }
    Ok(())
}

/// The setup for replaying `file`: its primitive on the configured robot, whose joints must be
/// the ones the policy was learned for.
fn policy_setup(
    config: SwingConfig,
    file: &PolicyFile,
    path: &std::path::Path,
) -> nac_sim::Result<std::sync::Arc<SwingSetup>> {
    let robot = config.scene.load_robot()?;
    let names: Vec<String> = robot
        .model
        .actuated_joints()
        .iter()
        .map(|&j| robot.model.joints[j].name.clone())
        .collect();
    if names != file.joint_names {
        return Err(Error::Json {
            path: path.to_path_buf(),
            message: format!(
                "was learned for joints [{}] but the robot {} has [{}]",
                file.joint_names.join(", "),
                robot.model.source.display(),
                names.join(", ")
            ),
        });
    }
    SwingSetup::with_dmp(config, robot, names, file.primitive()?)
}
