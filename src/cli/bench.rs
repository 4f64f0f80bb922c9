//! `bench`: measured speed and size figures.

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

use nac_sim::record::write_json_atomically;
use nac_sim::swing::{SwingConfig, SwingSetup};

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[arg(value_enum, default_value = "swing")]
    what: BenchTarget,
    /// Repetitions per figure (medians are reported).
    #[arg(long, default_value_t = 30)]
    repeats: usize,
    /// Write the figures as JSON here.
    #[arg(long, value_name = "PATH")]
    summary: Option<PathBuf>,
    /// Seeds (initial policies) per algorithm and learning rate, for `cartpole` and `toy`.
    #[arg(long, default_value_t = 20)]
    seeds: u64,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// For `baseball`: only the throughput figures, no learning runs.
    #[arg(long)]
    quick: bool,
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
}

pub fn run(args: BenchArgs) -> Result<()> {
    match args.what {
        BenchTarget::Swing => {
            let setup = SwingSetup::load(SwingConfig::default())?;
            let b = nac_sim::bench::swing(&setup, args.repeats)?;
            println!(
                "swing benchmark, medians of {} repetitions, one thread",
                b.repeats
            );
            println!(
                "  physics steps per second (full scene)  {:.0}",
                b.steps_per_second
            );
            println!(
                "  one swing rollout incl. flight         {:.2} ms ({} physics steps)",
                b.rollout_ms, b.rollout_physics_steps
            );
            println!(
                "  free flight to the ground (40 m/s)     {:.3} ms",
                b.flight_ms
            );
            println!(
                "  swing recorded and logged              {:.2} ms",
                b.recorded_rollout_ms
            );
            println!(
                "  one-swing recording                    {:.0} KB",
                b.recording_bytes as f64 / 1024.0
            );
            if let Some(path) = &args.summary {
                write_json_atomically(path, &b)?;
            }
        }
        BenchTarget::Cartpole => {
            let pool = nac_sim::train::thread_pool(args.threads)?;
            let budget = 180.0;
            let results = nac_sim::bench::cartpole_convergence(args.seeds, budget, &pool)?;
            println!(
                "cart-pole: simulated minutes until ‖K − K*‖/‖K*‖ ≤ 5 %, {} random initial policies K*∘U(0.5, 1.5), budget {budget} min",
                args.seeds
            );
            print_convergence(&results, "min");
            if let Some(path) = &args.summary {
                write_json_atomically(path, &results)?;
            }
        }
        BenchTarget::Baseball => {
            let b = nac_sim::bench::baseball(args.repeats.min(10), !args.quick)?;
            print_baseball(&b);
            if let Some(path) = &args.summary {
                write_json_atomically(path, &b)?;
            }
        }
        BenchTarget::Long => {
            let r = nac_sim::bench::long_run(10)?;
            println!(
                "long baseball run: {} updates, {} episodes, recorded",
                r.updates, r.episodes
            );
            println!("  wall time          {:.1} s", r.wall_s);
            println!("  peak memory        {:.1} MiB", r.peak_memory_mib);
            println!(
                "  recording          {:.1} MB",
                r.recording_bytes as f64 / 1e6
            );
            println!(
                "  distance           final {:.2} m, best {:.2} m",
                r.final_distance_m, r.best_distance_m
            );
            if let Some(path) = &args.summary {
                write_json_atomically(path, &r)?;
            }
        }
        BenchTarget::Toy => {
            let pool = nac_sim::train::thread_pool(args.threads)?;
            let mut all = Vec::new();
            for (threshold, budget) in [(0.05, 30_000), (0.01, 30_000)] {
                let results = nac_sim::bench::toy_episodes(args.seeds, threshold, budget, &pool)?;
                println!(
                    "motor-primitive toy: episodes until J ≤ J* + {threshold}·(J₀ − J*), {} seeds, budget {budget} episodes",
                    args.seeds
                );
                print_convergence(&results, "episodes");
                if let [a, b] = results.as_slice()
                    && let (Some(x), Some(y)) = (a.median, b.median)
                {
                    println!("  ratio {} / {}: {:.1}", b.algorithm, a.algorithm, y / x);
                }
                all.push(serde_json::json!({ "threshold": threshold, "budget": budget, "results": results }));
            }
            if let Some(path) = &args.summary {
                write_json_atomically(path, &all)?;
            }
        }
    }
    Ok(())
}

fn print_baseball(b: &nac_sim::bench::BaseballBench) {
    println!("baseball benchmark (default configuration)");
    println!(
        "  rollouts per second, 1 thread     {:.1}",
        b.rollouts_per_second_1
    );
    println!(
        "  rollouts per second, 2 threads    {:.1}",
        b.rollouts_per_second_2
    );
    println!(
        "  parallel efficiency at 2 threads  {:.1} %",
        100.0 * b.parallel_efficiency
    );
    println!("  one update, recording off         {:.2} s", b.update_s);
    println!(
        "  one update, mean swing recorded   {:.2} s",
        b.recorded_update_s
    );
    for (label, s) in &b.runs {
        let at = |episodes: usize| {
            s.curve
                .iter()
                .rev()
                .find(|p| p.episodes <= episodes)
                .map_or(f64::NAN, |p| p.distance_m)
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
}

fn print_convergence(results: &[nac_sim::bench::AlgorithmConvergence], unit: &str) {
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
    }
}
