//! `baseball`: learn the swing.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::experiment::Experiment;
use nac_sim::experiment::baseball::{BaseballExperiment, BaseballSummary, ExplorationKind};
use nac_sim::files;
use nac_sim::record::BaseballRecorder;
use nac_sim::sim::scene::SceneConfig;
use nac_sim::train::Observers;

use super::learning::{Command, Prepared, prepare};
use super::{ConfigArgs, LearnArgs, RecordArgs, RobotArgs, RunArgs, config};

#[derive(Args, Debug)]
pub struct BaseballArgs {
    #[command(flatten)]
    config: ConfigArgs,
    #[command(flatten)]
    learn: LearnArgs,
    #[command(flatten)]
    record: RecordArgs,
    #[command(flatten)]
    run: RunArgs,
    #[command(flatten)]
    robot: RobotArgs,
    /// Where exploration enters: action (noise on the forcing term every control period, the
    /// paper's) or parameter (noise on the weights once per swing).
    #[arg(long, value_name = "KIND", value_enum, conflicts_with = "resume")]
    exploration: Option<ExplorationKind>,
    /// Save the learned policy here (replay it with `swing --policy PATH`) [default:
    /// baseball_policy.json].
    #[arg(long, value_name = "PATH")]
    policy_out: Option<PathBuf>,
    /// The demonstration the primitive imitates (e.g. one written by `nac-sim demo`).
    #[arg(long, value_name = "PATH", conflicts_with = "resume")]
    demo: Option<PathBuf>,
    /// Also save the best policy the run evaluated (by return) here; under step halving (the
    /// gradient learners' default) it is the final one.
    #[arg(long, value_name = "PATH")]
    best_out: Option<PathBuf>,
}

pub fn run(args: BaseballArgs) -> Result<()> {
    if args.run.resume.is_some() && args.robot.any() {
        return Err(nac_sim::Error::invalid(
            "--resume",
            "continues a run with its own arm: --urdf, --end-link, --package-path, --joints and --srdf cannot change it",
        )
        .into());
    }
    let command = Command {
        name: BaseballExperiment::NAME,
        config: &args.config,
        record: &args.record,
        learn: &args.learn,
        run: &args.run,
        policy_out: Some((args.policy_out.clone(), "baseball_policy.json")),
    };
    let fresh = || configure(&args);
    let Some(mut prepared) = prepare::<BaseballExperiment>(&command, fresh)? else {
        return Ok(());
    };
    let cfg = prepared.config.clone();
    print_header(&prepared);
    let recorder = prepared.open_recorder("nac-sim baseball")?;
    let mut recording = recorder
        .as_ref()
        .map(|r| {
            let setup = prepared.built.as_ref().map(|b| b.task.setup());
            BaseballRecorder::new(
                r.stream.clone(),
                cfg.record_every,
                cfg.settings_markdown(setup.map(|s| s.as_ref())),
            )
        })
        .transpose()?;
    let finished = {
        let mut observers = Observers::new();
        if let Some(r) = recording.as_mut() {
            observers.push(r);
        }
        prepared.execute(observers)?
    };
    let policy = cfg.policy_file(&finished);
    let summary = prepared.conclude(&finished, recorder, Some(&policy))?;
    print_report(&cfg, &summary);
    if let Some(path) = &prepared.outputs.policy {
        println!(
            "  policy            {} (replay: nac-sim swing --policy {})",
            path.display(),
            path.display()
        );
    }
    if let Some(path) = &args.best_out {
        let best = cfg.best_policy_file(&finished)?;
        files::save(path, &best)?;
        println!(
            "  best policy       {} ({:.2} m, after {} episodes)",
            path.display(),
            best.flight_distance_m,
            best.episodes
        );
    }
    prepared.print_outputs();
    if let Some(r) = &recording {
        println!(
            "  recorded swings   mean swings after updates {:?}",
            r.recorded
        );
    }
    Ok(())
}

/// The configuration of a fresh run: the defaults for the algorithm and exploration, the file,
/// then this command's flags.
fn configure(args: &BaseballArgs) -> nac_sim::Result<BaseballExperiment> {
    config::experiment::<BaseballExperiment>(
        &args.config,
        &args.learn,
        |preset| {
            if args.exploration.is_some() {
                preset.exploration = args.exploration;
            }
        },
        |cfg| {
            if let Some(kind) = args.exploration {
                cfg.exploration = kind;
            }
            if let Some(demo) = &args.demo {
                cfg.swing.demonstration = demo.clone();
            }
            args.robot.apply(&mut cfg.swing.scene)
        },
    )
}

/// The run's first lines: learner, exploration, size, seed, threads, and a foreign arm.
fn print_header(prepared: &Prepared<BaseballExperiment>) {
    let cfg = &prepared.config;
    let start = prepared.start_update();
    println!(
        "baseball: {} with {} exploration (σ = {}), {}, seed {}, {} threads{}",
        cfg.learner.algorithm.name(),
        cfg.exploration.name(),
        cfg.sigma,
        cfg.run_size(),
        cfg.train.seed,
        prepared.pool.current_num_threads(),
        if start > 0 {
            format!(", resumed at update {start}")
        } else {
            String::new()
        }
    );
    let scene = &cfg.swing.scene;
    if *scene != SceneConfig::default() {
        println!(
            "  arm               {} (end link {}){}",
            scene.urdf.display(),
            scene.end_link,
            scene
                .srdf
                .as_ref()
                .map_or(String::new(), |s| format!(", SRDF {}", s.display()))
        );
        if let Some(built) = &prepared.built {
            let setup = built.task.setup();
            super::print_robot(&setup.robot, &setup.config.scene.actuators);
        }
    }
}

/// What the run achieved: distances, strikes, the swing's figures, step halving, wall time.
fn print_report(cfg: &BaseballExperiment, s: &BaseballSummary) {
    let ratio = s.final_distance_m / s.initial_distance_m;
    println!("  imitation swing   {:.2} m", s.initial_distance_m);
    if ratio.is_finite() {
        println!(
            "  final swing       {:.2} m ({ratio:.2}× the imitation)",
            s.final_distance_m
        );
    } else {
        println!("  final swing       {:.2} m", s.final_distance_m);
    }
    println!(
        "  best              {:.2} m at update {}",
        s.best_distance_m, s.best_update
    );
    println!(
        "  episodes          {} ({} struck the body, {} the ground, {} the tee, {} diverged)",
        s.episodes, s.self_collisions, s.ground_strikes, s.tee_strikes, s.diverged_rollouts
    );
    let (a, b) = (&s.initial_swing, &s.final_swing);
    println!(
        "  bat speed         {:.1} → {:.1} m/s at {:.2} → {:.2} m from the knob",
        a.bat_speed_mps, b.bat_speed_mps, a.impact_from_knob_m, b.impact_from_knob_m
    );
    println!(
        "  exit speed        {:.1} → {:.1} m/s, launch {:.1}° → {:.1}°, backspin {:.0} → {:.0} rpm",
        a.exit_speed_mps,
        b.exit_speed_mps,
        a.launch_angle_deg,
        b.launch_angle_deg,
        a.backspin_rpm,
        b.backspin_rpm
    );
    println!(
        "  joint speed       ≤ {:.2} → ≤ {:.2} of the limits (any mean swing: ≤ {:.2})",
        a.max_joint_speed_ratio, b.max_joint_speed_ratio, s.max_joint_speed_ratio
    );
    if let Some(scale) = s.duration_scale {
        println!(
            "  duration          {:.3} s learned ({scale:.2}× the demonstration's)",
            s.duration_s
        );
    }
    if let Some(offsets) = &s.goal_offset_rad {
        let shown: Vec<String> = offsets.iter().map(|g| format!("{g:+.3}")).collect();
        println!(
            "  goal              learned, offsets [{}] rad",
            shown.join(", ")
        );
    }
    if s.ridge {
        println!(
            "  regression        ridge, its penalty by generalized cross-validation (steps from the second swing)"
        );
    }
    if !s.line_search.is_empty() {
        println!(
            "  line search       {} of {} steps found no better swing (the run stayed)",
            s.rejected_policies, s.updates
        );
    } else if cfg.train.step_halving {
        println!(
            "  step halving      {} of {} steps rejected (the run went back to the best policy)",
            s.rejected_policies, s.updates
        );
    }
    println!("  wall time         {:.1} s", s.wall_s);
}
