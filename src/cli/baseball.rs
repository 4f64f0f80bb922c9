//! `baseball`: learn the swing.

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::Result;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use nac_sim::baseball::{BaseballConfig, ExplorationKind, learn};
use nac_sim::learn::Algorithm;
use nac_sim::record::{BaseballRecorder, Recorder, write_json_atomically};
use nac_sim::swing::SwingSetup;
use nac_sim::tasks::baseball::Baseball;
use nac_sim::train::{Observer, UpdateContext, thread_pool};
use nac_sim::{Error, Result as LibResult};

use super::{Common, config, print_config, recording_target};

#[derive(Args, Debug)]
pub struct BaseballArgs {
    #[command(flatten)]
    common: Common,
    /// Policy updates.
    #[arg(long)]
    updates: Option<usize>,
    /// Exploring rollouts per update (eNAC needs at least dim θ + 1 = 57 with the default primitive).
    #[arg(long)]
    rollouts: Option<usize>,
    /// Master seed of all random streams.
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads for rollouts (0: one per core); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Learning algorithm.
    #[arg(long, value_enum)]
    algo: Option<Algorithm>,
    /// Where exploration enters.
    #[arg(long, value_enum)]
    exploration: Option<ExplorationKind>,
    /// Rerun recording to write.
    #[arg(long, value_name = "PATH", default_value = "baseball.rrd")]
    rrd: PathBuf,
    /// Write no recording.
    #[arg(long, conflicts_with = "connect")]
    no_rrd: bool,
    /// Save the learned policy here (replay it with `swing --policy PATH`).
    #[arg(long, value_name = "PATH", default_value = "baseball_policy.json")]
    policy_out: PathBuf,
}

/// Progress: a bar on a terminal, a plain line per update otherwise (on standard error).
struct Progress {
    bar: Option<ProgressBar>,
    updates: usize,
    best: f64,
}

impl Progress {
    fn new(updates: usize) -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::new(updates as u64);
            if let Ok(style) = ProgressStyle::with_template(
                "{elapsed_precise} [{bar:30}] update {pos}/{len} {msg}",
            ) {
                bar.set_style(style.progress_chars("=> "));
            }
            bar
        });
        Self {
            bar,
            updates,
            best: f64::NEG_INFINITY,
        }
    }
}

impl Observer<Baseball> for Progress {
    fn on_update(&mut self, c: &UpdateContext<'_, Baseball>) -> LibResult<()> {
        let Some(eval) = c.evaluation.first() else {
            return Ok(());
        };
        let d = eval.outcome.outcome.flight_distance_m;
        self.best = self.best.max(d);
        let episodes = c.point.episodes + c.batch.len();
        let message = format!(
            "episodes {episodes}  distance {d:.2} m  best {:.2} m",
            self.best
        );
        match &self.bar {
            Some(bar) => {
                bar.set_position(
                    c.update.min(self.updates) as u64 + u64::from(!c.batch.is_empty()),
                );
                bar.set_message(message);
                if c.batch.is_empty() {
                    bar.finish();
                }
            }
            None => eprintln!("update {}/{}  {message}", c.point.update, self.updates),
        }
        Ok(())
    }
}

pub fn run(args: BaseballArgs) -> Result<()> {
    let algo = match args.algo {
        Some(a) => a,
        None => match config::peek(args.common.config.as_deref(), "/learner/algorithm")? {
            Some(name) => {
                serde_json::from_value(serde_json::Value::String(name.clone())).map_err(|_| {
                    Error::invalid(
                        "learner.algorithm",
                        format!("unknown algorithm '{name}' (enac, gpomdp, reinforce)"),
                    )
                })?
            }
            None => Algorithm::Enac,
        },
    };
    let exploration = match args.exploration {
        Some(e) => e,
        None => match config::peek(args.common.config.as_deref(), "/exploration")?.as_deref() {
            Some("action") => ExplorationKind::Action,
            _ => ExplorationKind::Parameter,
        },
    };
    let mut cfg: BaseballConfig = config::layered(
        &BaseballConfig::defaults_for(algo, exploration),
        args.common.config.as_deref(),
    )?;
    cfg.learner.algorithm = algo;
    cfg.exploration = exploration;
    if let Some(u) = args.updates {
        if u == 0 {
            return Err(Error::invalid("--updates", "must be at least 1").into());
        }
        cfg.train.updates = u;
    }
    if let Some(r) = args.rollouts {
        if r == 0 {
            return Err(Error::invalid("--rollouts", "must be at least 1").into());
        }
        cfg.train.rollouts = r;
    }
    if let Some(s) = args.seed {
        cfg.train.seed = s;
    }
    cfg.validate()?;
    if print_config(&args.common, &cfg)? {
        return Ok(());
    }
    let setup = SwingSetup::load(cfg.swing.clone())?;
    let dim = setup.dof() * setup.basis_count();
    cfg.train
        .validate(cfg.learner.build()?.as_ref(), dim)
        .map_err(|e| match e {
            Error::Invalid { field, message } if field == "rollouts" => {
                Error::invalid("--rollouts", message)
            }
            other => other,
        })?;
    let pool = thread_pool(args.threads)?;
    let threads = pool.current_num_threads();
    let target = recording_target(&args.common, (!args.no_rrd).then_some(args.rrd.as_path()));
    let recorder = target
        .map(|t| Recorder::open("nac-sim baseball", t))
        .transpose()?;
    println!(
        "baseball: {} with {} exploration (σ = {}), {} updates × {} rollouts, seed {}, {threads} threads",
        cfg.learner.algorithm.name(),
        match cfg.exploration {
            ExplorationKind::Parameter => "parameter",
            ExplorationKind::Action => "action",
        },
        cfg.sigma,
        cfg.train.updates,
        cfg.train.rollouts,
        cfg.train.seed
    );
    let mut progress = Progress::new(cfg.train.updates);
    let mut recording = recorder
        .as_ref()
        .map(|r| BaseballRecorder::new(r.stream.clone(), setup.clone(), cfg.record_every))
        .transpose()?;
    let learned = {
        let mut observers: Vec<&mut dyn Observer<Baseball>> = vec![&mut progress];
        if let Some(r) = recording.as_mut() {
            observers.push(r);
        }
        learn(&cfg, &setup, &pool, threads, &mut observers)?
    };
    let s = &learned.summary;
    let ratio = s.final_distance_m / s.initial_distance_m;
    println!("  imitation swing   {:.2} m", s.initial_distance_m);
    println!(
        "  final swing       {:.2} m ({ratio:.2}× the imitation)",
        s.final_distance_m
    );
    println!(
        "  best              {:.2} m at update {}",
        s.best_distance_m, s.best_update
    );
    println!("  episodes          {}", s.episodes);
    println!("  wall time         {:.1} s", s.wall_s);
    learned.policy_file.save(&args.policy_out)?;
    println!(
        "  policy            {} (replay: cargo run --release -- swing --policy {})",
        args.policy_out.display(),
        args.policy_out.display()
    );
    if let Some(path) = &args.common.summary {
        write_json_atomically(path, s)?;
        println!("  summary           {}", path.display());
    }
    if let Some(recorder) = recorder {
        recorder.finish()?;
        if args.common.connect.is_none() && !args.no_rrd {
            let updates = recording.map(|r| r.recorded).unwrap_or_default();
            println!(
                "  recording         {} (mean swings after updates {:?})",
                args.rrd.display(),
                updates
            );
        }
    }
    Ok(())
}
