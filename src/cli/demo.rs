//! `demo`: generate an imitation swing for any arm by inverse kinematics, checked in simulation.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::files;
use nac_sim::tasks::baseball::demo::load_and_generate;
use nac_sim::tasks::baseball::swing::SwingConfig;

use super::{ConfigArgs, RobotArgs, config, print_config};

#[derive(Args, Debug)]
pub struct DemoArgs {
    #[command(flatten)]
    config: ConfigArgs,
    #[command(flatten)]
    robot: RobotArgs,
    /// Where to write the demonstration.
    #[arg(long, value_name = "PATH", default_value = "demo.json")]
    out: PathBuf,
}

pub fn run(args: DemoArgs) -> Result<()> {
    let mut config = config::with_file(&SwingConfig::default(), &args.config)?;
    args.robot.apply(&mut config.scene);
    config.validate()?;
    if print_config(&args.config, &config)? {
        return Ok(());
    }
    let generated = load_and_generate(&config)?;
    files::write_atomically(
        &args.out,
        serde_json::to_string(&generated.demo)
            .map_err(|e| nac_sim::Error::Internal(e.to_string()))?
            .as_bytes(),
    )?;
    println!(
        "demo for {} ({} joints): arc {:+.2} m from the ball, IK error at contact {:.1} mm",
        config.scene.resolved_urdf().display(),
        generated.demo.joint_names.len(),
        generated.offset_m,
        generated.contact_error_m * 1e3
    );
    if generated.auto_mount {
        let m = generated.mount_position;
        println!(
            "  mount (auto)     [{:.3}, {:.3}, {:.3}] m, reach {:.2} m",
            m[0], m[1], m[2], generated.reach_m
        );
    }
    println!(
        "  duration         {:.3} s (joints at ≤ {} of their speed limits)",
        generated.duration_s,
        nac_sim::tasks::baseball::demo::DEMO_MAX_SPEED_RATIO
    );
    println!(
        "  checked swing    {}, {:.2} m",
        if generated.contact {
            "contact"
        } else {
            "no contact (the closest arc)"
        },
        generated.distance_m
    );
    println!(
        "  demonstration    {} (use: swing --demo {} / baseball config swing.demonstration)",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}
