//! `demo`: generate an imitation swing for any arm by inverse kinematics, checked in simulation.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::files;
use nac_sim::tasks::baseball::demo::{DEMO_MAX_SPEED_RATIO, GeneratedDemo, load_and_generate};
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
    args.robot.apply(&mut config.scene)?;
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
    print_demo(&config, &generated);
    println!(
        "  demonstration    {} (use: swing --demo {} / baseball config swing.demonstration)",
        args.out.display(),
        args.out.display()
    );
    Ok(())
}

/// What the generator found: the arc, the stance, the duration and the checked swing.
fn print_demo(config: &SwingConfig, g: &GeneratedDemo) {
    println!(
        "demo for {} ({} joints): arc {:+.2} m from the ball, {:.0}° wind-up, {:.0}° follow-through, IK error at contact {:.1} mm",
        config.scene.urdf.display(),
        g.demo.joint_names.len(),
        g.offset_m,
        g.arc_deg.0,
        g.arc_deg.1,
        g.contact_error_m * 1e3
    );
    if g.auto_mount {
        let m = g.mount_position;
        println!(
            "  mount (auto)     [{:.3}, {:.3}, {:.3}] m, yaw {:.0}°, reach {:.2} m",
            m[0], m[1], m[2], g.mount_yaw_deg, g.reach_m
        );
    }
    println!(
        "  duration         {:.3} s (joints at ≤ {} of their speed limits)",
        g.duration_s, DEMO_MAX_SPEED_RATIO
    );
    let o = &g.outcome;
    let checked = if o.contact {
        format!(
            "contact {:.3} m from the sweet spot after {} refinements, bat {:.2} m/s, {:.2} m",
            g.from_sweet_spot_m, g.refinements, o.bat_speed_mps, o.flight_distance_m
        )
    } else {
        match &o.strike {
            Some(s) => format!("no contact: struck {} first", s.between.join("–")),
            None => format!("no contact (missed by {:.3} m)", o.closest_gap_m),
        }
    };
    println!("  checked swing    {checked}");
}
