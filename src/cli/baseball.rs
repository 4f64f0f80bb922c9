//! `baseball`: learn the swing.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::Result;
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use nac_sim::baseball::{
    BaseballConfig, Checkpoint, ExplorationKind, RunOptions, checkpoint_path, learn,
};
use nac_sim::learn::{Algorithm, StepRule};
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
    /// Step length (eNAC's normalised ε, or α of a fixed step).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    step_size: Option<f64>,
    /// Run folder: a checkpoint is written there after every update.
    #[arg(long, value_name = "DIR", default_value = "baseball_run")]
    run_dir: PathBuf,
    /// Continue the run whose folder is DIR from its last checkpoint (its configuration is the
    /// checkpoint's); the recording of the rest goes to <rrd>.from-update-N.rrd.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["updates", "rollouts", "seed", "algo", "exploration", "config", "step_size", "run_dir"])]
    resume: Option<PathBuf>,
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

/// Stops the run after the current update once SIGINT or SIGTERM arrives.
struct StopOnSignal(Arc<AtomicBool>);

impl Observer<Baseball> for StopOnSignal {
    fn stop_requested(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}

/// SIGINT and SIGTERM set the flag; a second one ends the process at once (exit 130).
fn watch_signals() -> LibResult<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let fail = |e: std::io::Error| Error::invalid("signals", e.to_string());
        signal_hook::flag::register_conditional_shutdown(signal, 130, flag.clone())
            .map_err(fail)?;
        signal_hook::flag::register(signal, flag.clone()).map_err(fail)?;
    }
    Ok(flag)
}

/// The effective configuration of a fresh run: defaults for the algorithm and exploration, the
/// configuration file, then the flags.
fn fresh_config(args: &BaseballArgs) -> LibResult<BaseballConfig> {
    let file = config::load(args.common.config.as_deref())?;
    let file = file.as_ref();
    let algo = match args.algo {
        Some(a) => a,
        None => match config::peek(file, "/learner/algorithm") {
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
        None => match config::peek(file, "/exploration").as_deref() {
            Some("parameter") => ExplorationKind::Parameter,
            Some("action") | None => ExplorationKind::Action,
            Some(other) => {
                return Err(Error::invalid(
                    "exploration",
                    format!("unknown kind '{other}' (parameter, action)"),
                ));
            }
        },
    };
    let mut cfg: BaseballConfig =
        config::layered(&BaseballConfig::defaults_for(algo, exploration), file)?;
    cfg.learner.algorithm = algo;
    cfg.exploration = exploration;
    if let Some(u) = args.updates {
        if u == 0 {
            return Err(Error::invalid("--updates", "must be at least 1"));
        }
        cfg.train.updates = u;
    }
    if let Some(r) = args.rollouts {
        if r == 0 {
            return Err(Error::invalid("--rollouts", "must be at least 1"));
        }
        cfg.train.rollouts = r;
    }
    if let Some(s) = args.seed {
        cfg.train.seed = s;
    }
    if let Some(x) = args.step_size {
        if !(x.is_finite() && x > 0.0) {
            return Err(Error::invalid(
                "--step-size",
                format!("must be a finite number > 0, got {x}"),
            ));
        }
        cfg.learner.step = match cfg.learner.step {
            StepRule::Fixed { .. } => StepRule::Fixed { alpha: x },
            StepRule::Normalized { .. } => StepRule::Normalized { epsilon: x },
        };
    }
    cfg.validate()?;
    Ok(cfg)
}

/// `baseball.rrd` → `baseball.from-update-7.rrd`.
fn resumed_recording(rrd: &Path, update: usize) -> PathBuf {
    let stem = rrd
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    rrd.with_file_name(format!("{stem}.from-update-{update}.rrd"))
}

pub fn run(args: BaseballArgs) -> Result<()> {
    let checkpoint = args.resume.as_deref().map(Checkpoint::load).transpose()?;
    let cfg = match &checkpoint {
        Some(c) => c.config.clone(),
        None => fresh_config(&args)?,
    };
    if print_config(&args.common, &cfg)? {
        return Ok(());
    }
    let run_dir = args.resume.clone().unwrap_or_else(|| args.run_dir.clone());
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
    let recording_id = checkpoint.as_ref().map_or_else(
        || {
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            format!("nac-sim-baseball-{nanos}")
        },
        |c| c.recording_id.clone(),
    );
    let rrd = match &checkpoint {
        Some(c) => resumed_recording(&args.rrd, c.update),
        None => args.rrd.clone(),
    };
    let target = recording_target(&args.common, (!args.no_rrd).then_some(rrd.as_path()));
    let recorder = target
        .map(|t| Recorder::open_with_id("nac-sim baseball", t, Some(recording_id.clone())))
        .transpose()?;
    let start_update = checkpoint.as_ref().map_or(0, |c| c.update);
    println!(
        "baseball: {} with {} exploration (σ = {}), {} updates × {} rollouts, seed {}, {threads} threads{}",
        cfg.learner.algorithm.name(),
        match cfg.exploration {
            ExplorationKind::Parameter => "parameter",
            ExplorationKind::Action => "action",
        },
        cfg.sigma,
        cfg.train.updates,
        cfg.train.rollouts,
        cfg.train.seed,
        if start_update > 0 {
            format!(", resumed at update {start_update}")
        } else {
            String::new()
        }
    );
    let stop = watch_signals()?;
    let mut stop_observer = StopOnSignal(stop.clone());
    let mut progress = Progress::new(cfg.train.updates);
    let mut recording = recorder
        .as_ref()
        .map(|r| BaseballRecorder::new(r.stream.clone(), setup.clone(), cfg.record_every))
        .transpose()?;
    let options = RunOptions {
        run_dir: Some(run_dir.clone()),
        resume: checkpoint,
        recording_id,
    };
    let learned = {
        let mut observers: Vec<&mut dyn Observer<Baseball>> =
            vec![&mut progress, &mut stop_observer];
        if let Some(r) = recording.as_mut() {
            observers.push(r);
        }
        learn(&cfg, &setup, &pool, threads, options, &mut observers)?
    };
    let s = &learned.summary;
    if let Some(path) = &args.common.summary {
        write_json_atomically(path, s)?;
    }
    if let Some(recorder) = recorder {
        recorder.finish()?;
    }
    if !s.complete {
        eprintln!(
            "interrupted after update {} of {}: checkpoint in {}, summary so far{} and recording flushed; continue with `nac-sim baseball --resume {}`",
            s.updates,
            cfg.train.updates,
            checkpoint_path(&run_dir).display(),
            args.common
                .summary
                .as_ref()
                .map_or(String::new(), |p| format!(" in {}", p.display())),
            run_dir.display()
        );
        return Err(Error::Interrupted(run_dir).into());
    }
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
    println!(
        "  episodes          {} ({} diverged)",
        s.episodes, s.diverged_rollouts
    );
    println!("  wall time         {:.1} s", s.wall_s);
    learned.policy_file.save(&args.policy_out)?;
    println!(
        "  policy            {} (replay: cargo run --release -- swing --policy {})",
        args.policy_out.display(),
        args.policy_out.display()
    );
    if let Some(path) = &args.common.summary {
        println!("  summary           {}", path.display());
    }
    if !args.no_rrd && args.common.connect.is_none() {
        let updates = recording.map(|r| r.recorded).unwrap_or_default();
        println!(
            "  recording         {} (mean swings after updates {:?})",
            rrd.display(),
            updates
        );
    }
    println!(
        "  checkpoint        {}",
        checkpoint_path(&run_dir).display()
    );
    Ok(())
}
