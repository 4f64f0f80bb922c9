//! `bench`: measured speed and size figures. Every figure is printed and, with `--json PATH`,
//! written as `{name, value, unit, repeats, min, median, max}`; `--summary PATH` writes the
//! detailed results (every run of the convergence sweeps, the learning curves).

mod accuracy;
mod figures;
mod measure;
mod mujoco_arms;

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::files::write_json_atomically;
use nac_sim::train::thread_pool;

use figures::Figures;
use measure::AlgorithmConvergence;

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[arg(value_enum, default_value = "swing")]
    what: BenchTarget,
    /// Repetitions per figure (medians are reported).
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    repeats: u64,
    /// Write every figure as JSON (name, value, unit, repeats, min/median/max) here.
    #[arg(long, value_name = "PATH")]
    json: Option<PathBuf>,
    /// Write the detailed results as JSON here.
    #[arg(long, value_name = "PATH")]
    summary: Option<PathBuf>,
    /// Seeds (initial policies) per algorithm and learning rate, for `cartpole` and `toy`.
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    seeds: u64,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// For `baseball`: only the throughput figures, no learning runs.
    #[arg(long)]
    quick: bool,
    /// For `mujoco` and `mujoco-arms`: the Python interpreter that has the `mujoco` package.
    #[arg(long, default_value = "python3")]
    python: String,
    /// For `mujoco-arms`: example-robot-data's share folder (`scripts/fetch-robot-data.sh`).
    #[arg(long, value_name = "DIR")]
    robot_data: Option<PathBuf>,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug)]
enum BenchTarget {
    /// The swing simulation: physics steps per second, rollout wall time, recording size.
    Swing,
    /// Fig. 3: simulated minutes for NAC and vanilla PG to reach the cart-pole optimum.
    Cartpole,
    /// Fig. 4: episodes for eNAC and GPOMDP to solve the motor-primitive toy.
    Toy,
    /// Baseball: rollouts per second at 1 and 2 threads, time per update (recording on and
    /// off), distance against episodes for eNAC (parameter and action exploration), GPOMDP and
    /// REINFORCE.
    Baseball,
    /// A baseball run ten times the default length, recorded: peak memory and recording size.
    Long,
    /// Both drives at their solver substeps (implicit PD 1, 2, 4; motor rows 2, 4, 8, 16 per
    /// 1 ms step): rollout cost and errors against motor rows at 64 over eight swings.
    Accuracy,
    /// The imitation swing in nac-sim and in MuJoCo side by side (needs python3 with mujoco).
    Mujoco,
    /// Instructions per physics step against driven joints, nac-sim and MuJoCo, on the shipped
    /// arm and real arms (needs python3 with mujoco, valgrind and `--robot-data`).
    MujocoArms,
}

pub fn run(args: BenchArgs) -> Result<()> {
    let repeats = args.repeats as usize;
    match args.what {
        BenchTarget::Swing => {
            let mut figures = Figures::new("swing");
            println!("swing benchmark, one thread");
            measure::swing(repeats, &mut figures)?;
            figures.write(args.json.as_deref())?;
        }
        BenchTarget::Cartpole => cartpole(&args)?,
        BenchTarget::Baseball => baseball(&args)?,
        BenchTarget::Long => {
            println!("long baseball run: ten times the default length, recorded");
            let mut figures = Figures::new("long");
            measure::long_run(10, &mut figures)?;
            figures.write(args.json.as_deref())?;
        }
        BenchTarget::Accuracy => {
            println!(
                "accuracy benchmark, one thread: the default swing's settings against {} substeps",
                accuracy::REFERENCE_SUBSTEPS
            );
            let mut figures = Figures::new("accuracy");
            accuracy::accuracy(repeats.min(10), &mut figures)?;
            figures.write(args.json.as_deref())?;
        }
        BenchTarget::Mujoco => {
            println!("the imitation swing in nac-sim and MuJoCo, one thread, 1 ms steps");
            let mut figures = Figures::new("mujoco");
            accuracy::mujoco(repeats, &args.python, &mut figures)?;
            figures.write(args.json.as_deref())?;
        }
        BenchTarget::MujocoArms => {
            let Some(data) = &args.robot_data else {
                anyhow::bail!(
                    "bench mujoco-arms needs --robot-data DIR (scripts/fetch-robot-data.sh)"
                );
            };
            println!("instructions per physics step against driven joints, nac-sim and MuJoCo");
            let mut figures = Figures::new("mujoco_arms");
            mujoco_arms::mujoco_arms(&args.python, data, &mut figures)?;
            figures.write(args.json.as_deref())?;
        }
        BenchTarget::Toy => toy(&args)?,
    }
    Ok(())
}

/// `bench cartpole`: simulated minutes to the optimal gain over random initial policies.
fn cartpole(args: &BenchArgs) -> Result<()> {
    let pool = thread_pool(args.threads)?;
    let budget = 180.0;
    let results = measure::cartpole_convergence(args.seeds, budget, &pool)?;
    println!(
        "cart-pole: simulated minutes until ‖K − K*‖/‖K*‖ ≤ 5 %, {} random initial policies K*∘U(0.5, 1.5), budget {budget} min",
        args.seeds
    );
    let mut figures = Figures::new("cartpole");
    print_convergence(&results, "min", "cartpole", &mut figures);
    figures.write(args.json.as_deref())?;
    if let Some(path) = &args.summary {
        write_json_atomically(path, &results)?;
    }
    Ok(())
}

/// `bench baseball`: the default run's speed and its distances along the way.
fn baseball(args: &BenchArgs) -> Result<()> {
    println!("baseball benchmark (default configuration)");
    let mut figures = Figures::new("baseball");
    let runs = measure::baseball((args.repeats as usize).min(10), !args.quick, &mut figures)?;
    for (label, s) in &runs {
        let at = |episodes: usize| {
            s.curve
                .iter()
                .rev()
                .find(|p| p.episodes <= episodes)
                .map_or(f64::NAN, |p| p.stats.distance_m)
        };
        println!(
            "  {label:<34} distance at 0 / 600 / 1200 / 1800 / {} episodes: {:.1} / {:.1} / {:.1} / {:.1} / {:.1} m (best {:.1} m), {:.1} s",
            s.episodes,
            at(0),
            at(600),
            at(1200),
            at(1800),
            s.final_distance_m,
            s.best_distance_m,
            s.wall_s
        );
    }
    figures.write(args.json.as_deref())?;
    if let Some(path) = &args.summary {
        write_json_atomically(path, &runs)?;
    }
    Ok(())
}

/// `bench toy`: episodes to within 5 % and 1 % of the possible improvement, eNAC and GPOMDP.
fn toy(args: &BenchArgs) -> Result<()> {
    let pool = thread_pool(args.threads)?;
    let mut all = Vec::new();
    let mut figures = Figures::new("toy");
    for (threshold, budget) in [(0.05, 30_000), (0.01, 30_000)] {
        let results = measure::toy_episodes(args.seeds, threshold, budget, &pool)?;
        println!(
            "motor-primitive toy: episodes until J ≤ J* + {threshold}·(J₀ − J*), {} seeds, budget {budget} episodes",
            args.seeds
        );
        print_convergence(
            &results,
            "episodes",
            &format!("toy.within_{threshold}"),
            &mut figures,
        );
        if let [a, b] = results.as_slice()
            && let (Some(x), Some(y)) = (a.median, b.median)
        {
            println!("  ratio {} / {}: {:.1}", b.algorithm, a.algorithm, y / x);
        }
        all.push(
            serde_json::json!({ "threshold": threshold, "budget": budget, "results": results }),
        );
    }
    figures.write(args.json.as_deref())?;
    if let Some(path) = &args.summary {
        write_json_atomically(path, &all)?;
    }
    Ok(())
}

fn print_convergence(
    results: &[AlgorithmConvergence],
    unit: &str,
    prefix: &str,
    figures: &mut Figures,
) {
    for r in results {
        let show = |v: Option<f64>| {
            v.map_or_else(|| format!("> {} (budget)", r.budget), |v| format!("{v:.1}"))
        };
        println!(
            "  {:<10} α = {:<7} reached {:>2}/{:<2}  median {} {unit}, slowest success {}",
            r.algorithm,
            r.alpha,
            r.reached,
            r.runs.len(),
            show(r.median),
            r.max_reached.map_or("-".into(), |v| format!("{v:.1}"))
        );
        let samples: Vec<f64> = r
            .runs
            .iter()
            .map(|run| run.reached.unwrap_or(f64::INFINITY))
            .collect();
        figures.figures.push(figures::Figure {
            name: format!("{prefix}.{}", r.algorithm),
            value: r.median.unwrap_or(f64::INFINITY),
            unit: unit.into(),
            repeats: samples.len(),
            min: samples.iter().copied().fold(f64::INFINITY, f64::min),
            median: r.median.unwrap_or(f64::INFINITY),
            max: samples.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        });
    }
}
