//! `compare`: learners side by side over many seeds, optionally as shards of one comparison
//! (`--shard K/N`) merged later (`--merge DIR...`), e.g. as a Slurm job array.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Result;
use clap::Args;

use nac_sim::compare::{
    self, CompareSpec, CompareTable, CompareTask, PairFile, PairStart, summarize,
};
use nac_sim::files;
use nac_sim::learn::Algorithm;
use nac_sim::record::{Recorder, log_comparison};

use super::RecordArgs;

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// The task.
    #[arg(long, default_value = "baseball", value_enum)]
    task: CompareTask,
    /// Comma-separated algorithms [default: every one the task runs].
    #[arg(long, value_name = "A,B,...", value_delimiter = ',', value_enum)]
    algos: Vec<Algorithm>,
    /// Seeds per algorithm: --first-seed, --first-seed + 1, ….
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=10_000))]
    seeds: u64,
    /// The first seed.
    #[arg(long, default_value_t = 1)]
    first_seed: u64,
    /// Exploring episodes per run [default: the longest default run of the algorithms compared:
    /// 600 for baseball, 3000 for toy, 1000 for cartpole].
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=nac_sim::train::MAX_EPISODES as u64))]
    episodes: Option<u64>,
    /// Runs in parallel (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Run only shard K of N (1-based) of the pairs into --out; merge the shards with --merge.
    #[arg(long, value_name = "K/N", value_parser = parse_shard, conflicts_with = "merge")]
    shard: Option<(usize, usize)>,
    /// Merge the shard folders DIR... into --out instead of running.
    #[arg(long, value_name = "DIR", num_args = 1.., conflicts_with_all = ["algos", "episodes", "first_seed"])]
    merge: Vec<PathBuf>,
    /// The score the "episodes to 50 % / 90 %" columns measure against: the best known on the
    /// task, e.g. from long runs (docs/learning.md, "Comparing learners") [default: the best of the runs
    /// compared].
    #[arg(long, value_name = "SCORE", value_parser = parse_reference)]
    reference: Option<f64>,
    /// Output folder: runs/, compare.json, compare.csv, compare.md, compare.png [default:
    /// compare_<task>].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    #[command(flatten)]
    record: RecordArgs,
}

fn parse_reference(text: &str) -> std::result::Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(format!("expected a finite score, got '{text}'")),
    }
}

fn parse_shard(text: &str) -> std::result::Result<(usize, usize), String> {
    let bad = || format!("expected K/N with 1 ≤ K ≤ N, got '{text}'");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// The command line as typed, for the table's provenance.
fn command_line() -> String {
    let args: Vec<String> = std::env::args().skip(1).collect();
    format!("nac-sim {}", args.join(" "))
}

pub fn run(args: CompareArgs) -> Result<()> {
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("compare_{}", args.task.name())));
    if !args.merge.is_empty() {
        let (spec, runs) = compare::merge(&args.merge)?;
        compare::save_runs(&out, &runs)?;
        println!(
            "compare: merged {} runs of {} from {} folders",
            runs.len(),
            spec.task.name(),
            args.merge.len()
        );
        return conclude(&spec, &runs, &out, &args);
    }
    let algorithms = if args.algos.is_empty() {
        args.task.algorithms().to_vec()
    } else {
        args.algos.clone()
    };
    let spec = CompareSpec {
        task: args.task,
        episodes: args
            .episodes
            .map_or_else(|| args.task.default_episodes(&algorithms), |e| e as usize),
        algorithms,
        seeds: (0..args.seeds).map(|i| args.first_seed + i).collect(),
    };
    spec.validate()?;
    let pairs = match args.shard {
        Some((k, n)) => spec.shard(k, n)?,
        None => spec.pairs(),
    };
    let total = pairs.len();
    println!(
        "compare: {} on {}, seeds {}–{}, {} episodes each: {} runs{}",
        spec.algorithm_names(),
        spec.task.name(),
        spec.seeds[0],
        spec.seeds[spec.seeds.len() - 1],
        spec.episodes,
        total,
        args.shard
            .map_or(String::new(), |(k, n)| format!(" (shard {k}/{n})"))
    );
    let finished = AtomicUsize::new(0);
    let start = std::time::Instant::now();
    let stop = super::signals::watch()?;
    let runs = compare::run_pairs(
        &spec,
        &pairs,
        args.threads,
        &out,
        &stop,
        &|f: &PairFile, how: PairStart| {
            let n = finished.fetch_add(1, Ordering::SeqCst) + 1;
            let outcome = match (&f.failure, f.score.first(), f.score.last()) {
                (Some(why), _, _) => format!("failed: {why}"),
                (None, Some(a), Some(b)) => format!("{a:.3} → {b:.3}"),
                _ => "no curve".into(),
            };
            let how = match how {
                PairStart::Fresh => String::new(),
                PairStart::Resumed { update } => format!(", resumed after update {update}"),
                PairStart::FinishedBefore => ", finished before".into(),
            };
            eprintln!(
                "[{n}/{total}] {} seed {}: {outcome} ({:.0} s{how})",
                f.algorithm.name(),
                f.seed,
                start.elapsed().as_secs_f64()
            );
        },
    )?;
    println!("  wall time         {:.1} s", start.elapsed().as_secs_f64());
    if args.shard.is_some() {
        println!(
            "  runs              {} (merge: nac-sim compare --merge DIR...)",
            out.join("runs").display()
        );
        return Ok(());
    }
    conclude(&spec, &runs, &out, &args)
}

/// Writes the table, the curves and the recording of a complete comparison into `out`.
fn conclude(spec: &CompareSpec, runs: &[PairFile], out: &Path, args: &CompareArgs) -> Result<()> {
    let record: &RecordArgs = &args.record;
    std::fs::create_dir_all(out).map_err(|e| nac_sim::Error::io(out, e))?;
    let table = summarize(spec, runs, spec.task.score_label(), args.reference);
    files::save_owned(&out.join("compare.json"), &table)?;
    files::write_owned(&out.join("compare.csv"), CompareTable::csv(runs).as_bytes())?;
    let markdown = table.markdown();
    files::write_owned(&out.join("compare.md"), markdown.as_bytes())?;
    nac_sim::compare::plot::write_png(
        &table,
        &format!(
            "{} on {}: {} seeds × {} episodes",
            spec.algorithm_names(),
            spec.task.name(),
            spec.seeds.len(),
            spec.episodes
        ),
        &out.join("compare.png"),
    )?;
    let default_rrd = out.join("compare.rrd");
    if let Some(target) = record.target(&default_rrd.to_string_lossy()) {
        let recorder = Recorder::open("nac-sim compare", target)?;
        log_comparison(&recorder.stream, &table, &command_line())?;
        recorder.finish()?;
    }
    println!("{markdown}");
    match table.reference {
        Some(reference) => println!(
            "  reference         {reference:.3} (--reference; best of these runs {:.3}); the targets are 50 % and 90 % of the way to it from each run's start",
            table.best_of_all
        ),
        None => println!(
            "  best of all runs  {:.3}; the targets are 50 % and 90 % of the way to it from each run's start",
            table.best_of_all
        ),
    }
    println!(
        "  outputs           {}/compare.{{json,csv,md,png,rrd}}",
        out.display()
    );
    Ok(())
}
