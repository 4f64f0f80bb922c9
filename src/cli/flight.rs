//! `flight`: the flight of one batted ball from the tee.

use std::path::{Path, PathBuf};

use anyhow::Result;
use clap::{ArgGroup, Args};
use rerun::{Color, LineStrips3D, Points3D};

use nac_sim::files::{self, Summary};
use nac_sim::record::{
    Recorder, RecordingTarget, log_field, log_landings, log_track, paths, reach_for,
    send_flight_layout,
};
use nac_sim::sim::bat::{BatChoice, BatModel, BatName, BatPreset};
use nac_sim::sim::flight::{FOOT, Landing, Launch, fly_adaptive};
use nac_sim::sim::impact::square_blow_on_a_tee;
use nac_sim::sim::scene::SceneConfig;
use nac_sim::sim::swing::{FLIGHT_SAMPLE_INTERVAL, MAX_FLIGHT_TIME};

use super::{ConfigArgs, config, parse_finite, print_config};

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("exit").required(true).args(["speed", "bat_speed"])))]
pub struct FlightArgs {
    #[command(flatten)]
    config: ConfigArgs,
    /// Exit speed (m/s).
    #[arg(long, value_name = "M_PER_S", value_parser = parse_speed)]
    speed: Option<f64>,
    /// Instead of --speed: the speed (m/s) of the bat's sweet spot in a square blow on the tee
    /// ball; the exit speed is what the impact model gives for the scene's bat (`scene.bat`; a
    /// standard wood bat when it is `auto`).
    #[arg(long, value_name = "M_PER_S", value_parser = parse_speed)]
    bat_speed: Option<f64>,
    /// Launch angle above the horizontal (deg).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true, value_parser = parse_angle)]
    launch_angle: f64,
    /// Horizontal angle from centre field, positive to the left (deg).
    #[arg(long, value_name = "DEG", default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_angle)]
    spray_angle: f64,
    /// Backspin (rpm).
    #[arg(long, value_name = "R", default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_spin)]
    backspin_rpm: f64,
    /// Sidespin (rpm); positive curves the ball to the left.
    #[arg(long, value_name = "R", default_value_t = 0.0, allow_negative_numbers = true, value_parser = parse_spin)]
    sidespin_rpm: f64,
    /// Turn air drag off.
    #[arg(long)]
    no_drag: bool,
    /// Turn the Magnus lift off.
    #[arg(long)]
    no_lift: bool,
    /// Rerun recording of the flight to write.
    #[arg(long, value_name = "PATH")]
    rrd: Option<PathBuf>,
}

fn parse_speed(text: &str) -> std::result::Result<f64, String> {
    parse_finite(text, 0.0, 100.0)
}

fn parse_angle(text: &str) -> std::result::Result<f64, String> {
    parse_finite(text, -90.0, 90.0)
}

fn parse_spin(text: &str) -> std::result::Result<f64, String> {
    parse_finite(text, -10_000.0, 10_000.0)
}

/// What `flight --summary` writes.
#[derive(serde::Serialize, serde::Deserialize)]
struct FlightSummary {
    command: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    impact: Option<TeeImpact>,
    launch: Launch,
    air_density_kg_m3: f64,
    carry_m: f64,
    carry_ft: f64,
    hang_time_s: f64,
    apex_m: f64,
    landing_point_m: [f64; 2],
}

/// A square blow on the tee ball (`flight --bat-speed`).
#[derive(serde::Serialize, serde::Deserialize)]
struct TeeImpact {
    bat: String,
    bat_speed_mps: f64,
    from_tip_m: f64,
    cor: f64,
    bat_effective_mass_kg: f64,
    collision_efficiency: f64,
    exit_speed_mps: f64,
}

/// The exit speed of the tee ball struck squarely at the sweet spot of the scene's bat at
/// `bat_speed` m/s.
fn tee_impact(scene: &SceneConfig, bat_speed: f64) -> Result<TeeImpact> {
    let (spec, name) = match &scene.bat {
        BatChoice::Named(BatName::Auto) => (
            BatPreset::Standard.spec(),
            BatChoice::Named(BatName::Standard).describe(),
        ),
        BatChoice::Named(BatName::EndLink) => anyhow::bail!(
            "--bat-speed: scene.bat is `end_link` (a robot's own bat); name a preset or a made-to-measure bat"
        ),
        choice => (
            choice
                .spec()
                .ok_or_else(|| anyhow::anyhow!("--bat-speed: scene.bat names no bat"))?,
            choice.describe(),
        ),
    };
    let bat = BatModel::of(&spec.link("bat")).map_err(|e| anyhow::anyhow!("--bat-speed: {e}"))?;
    let from_tip = scene.impact.sweet_spot_from_tip;
    let hit = square_blow_on_a_tee(
        &scene.impact,
        scene.ball_mass,
        scene.ball_radius,
        &bat,
        bat_speed,
        from_tip,
    )
    .ok_or_else(|| {
        anyhow::anyhow!("--bat-speed {bat_speed}: a bat at rest does not strike the ball")
    })?;
    Ok(TeeImpact {
        bat: name,
        bat_speed_mps: bat_speed,
        from_tip_m: from_tip,
        cor: hit.cor,
        bat_effective_mass_kg: hit.bat_effective_mass,
        collision_efficiency: hit.collision_efficiency,
        exit_speed_mps: hit.ball.velocity.norm(),
    })
}

pub fn run(args: FlightArgs) -> Result<()> {
    let mut scene = config::with_file(&SceneConfig::default(), &args.config)?;
    if args.no_drag {
        scene.air.drag = false;
    }
    if args.no_lift {
        scene.air.lift = false;
    }
    scene.validate()?;
    if print_config(&args.config, &scene)? {
        return Ok(());
    }
    let impact = args.bat_speed.map(|v| tee_impact(&scene, v)).transpose()?;
    let speed = match (&impact, args.speed) {
        (Some(hit), _) => hit.exit_speed_mps,
        (None, Some(speed)) => speed,
        (None, None) => anyhow::bail!("flight needs --speed or --bat-speed"),
    };
    let launch = Launch {
        speed_mps: speed,
        launch_angle_deg: args.launch_angle,
        spray_angle_deg: args.spray_angle,
        backspin_rpm: args.backspin_rpm,
        sidespin_rpm: args.sidespin_rpm,
    };
    let start = launch.state(scene.ball_rest());
    let landing = fly_adaptive(
        &scene.projectile(),
        start,
        MAX_FLIGHT_TIME,
        FLIGHT_SAMPLE_INTERVAL,
    );
    let (x, y) = (landing.point.x, landing.point.y);
    let carry = x.hypot(y);
    let density = scene.air.atmosphere.density();
    println!(
        "flight of {:.2} m/s at {:.1}° (spray {:.1}°), backspin {:.0} rpm, sidespin {:.0} rpm, air {density:.3} kg/m³{}{}",
        launch.speed_mps,
        launch.launch_angle_deg,
        launch.spray_angle_deg,
        launch.backspin_rpm,
        launch.sidespin_rpm,
        if scene.air.drag { "" } else { ", no drag" },
        if scene.air.lift { "" } else { ", no lift" },
    );
    if let Some(hit) = &impact {
        println!(
            "  impact          {} at {:.2} m/s, square at {:.2} m from the tip: COR {:.3}, effective mass {:.3} kg, collision efficiency {:.3}, exit {:.2} m/s",
            hit.bat,
            hit.bat_speed_mps,
            hit.from_tip_m,
            hit.cor,
            hit.bat_effective_mass_kg,
            hit.collision_efficiency,
            hit.exit_speed_mps
        );
    }
    println!("  carry           {:.2} m ({:.0} ft)", carry, carry / FOOT);
    println!("  hang time       {:.2} s", landing.time);
    println!("  apex            {:.2} m", landing.apex);
    println!("  landing point   ({x:.2}, {y:.2}) m");
    if let Some(path) = &args.config.summary {
        files::save(
            path,
            &Summary(FlightSummary {
                command: "flight".into(),
                impact,
                launch,
                air_density_kg_m3: density,
                carry_m: carry,
                carry_ft: carry / FOOT,
                hang_time_s: landing.time,
                apex_m: landing.apex,
                landing_point_m: [x, y],
            }),
        )?;
    }
    if let Some(path) = &args.rrd {
        record(path, &scene, &landing)?;
        println!("  recording       {}", path.display());
    }
    Ok(())
}

/// Writes the flight's recording to `path`: the field, the ground track and landing from above,
/// the path and landing in 3D.
fn record(path: &Path, scene: &SceneConfig, landing: &Landing) -> nac_sim::Result<()> {
    let (x, y) = (landing.point.x, landing.point.y);
    let carry = x.hypot(y);
    let recorder = Recorder::open("nac-sim flight", RecordingTarget::File(path.to_path_buf()))?;
    let rec = &recorder.stream;
    send_flight_layout(rec)?;
    log_field(rec, scene, reach_for(carry))?;
    let track: Vec<[f64; 2]> = landing
        .path
        .iter()
        .map(|s| [s.position.x, s.position.y])
        .collect();
    let map = paths::Swing::new("flight");
    log_track(rec, &map.map_track(), &track)?;
    log_landings(
        rec,
        &map.map_landing(),
        &[[x, y]],
        Some(vec![format!("{carry:.1} m ({:.0} ft)", carry / FOOT)]),
        true,
    )?;
    let strip: Vec<[f32; 3]> = landing
        .path
        .iter()
        .map(|s| {
            [
                s.position.x as f32,
                s.position.y as f32,
                s.position.z as f32,
            ]
        })
        .collect();
    let fail = |e: rerun::RecordingStreamError| nac_sim::Error::Recording {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    rec.log_static(
        format!("{}/path", paths::FLIGHT),
        &LineStrips3D::new([strip])
            .with_radii([0.05])
            .with_colors([Color::from_rgb(255, 200, 40)]),
    )
    .map_err(fail)?;
    rec.log_static(
        format!("{}/landing", paths::FLIGHT),
        &Points3D::new([[x as f32, y as f32, 0.02]])
            .with_radii([0.5])
            .with_labels([format!("{carry:.1} m")]),
    )
    .map_err(fail)?;
    recorder.finish()
}
