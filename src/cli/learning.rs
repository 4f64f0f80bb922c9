//! What every learning command does around the library's run: the effective configuration of a
//! fresh run or the checkpoint of a resumed one, the outputs (kept across a resume), progress on
//! standard error, SIGINT/SIGTERM handling, the summary, and the message of an interrupted run.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use indicatif::{ProgressBar, ProgressStyle};

use nac_sim::experiment::{
    self, Built, CheckpointOf, CheckpointTarget, Experiment, Finished, RunOptions, load_checkpoint,
};
use nac_sim::files::outputs::{OutputKind, ResumeCheck, record_written};
use nac_sim::files::{self, RunLock, RunOutputs, Summary, VersionedFile, checkpoint_path};
use nac_sim::record::{Recorder, RecordingTarget};
use nac_sim::rollout::Task;
use nac_sim::saved::PolicyFile;
use nac_sim::train::{
    CurvePoint, FinishContext, Observer, Observers, StartContext, StopRequest, UpdateContext,
    thread_pool,
};
use nac_sim::{Error, Result};

use super::{ConfigArgs, LearnArgs, RecordArgs, RunArgs, absolute};

/// The options of a learning command.
pub struct Command<'a> {
    /// The command's name (the experiment's), for default file names.
    pub name: &'static str,
    /// Configuration and summary.
    pub config: &'a ConfigArgs,
    /// Recording.
    pub record: &'a RecordArgs,
    /// Learning.
    pub learn: &'a LearnArgs,
    /// Checkpoints and resume.
    pub run: &'a RunArgs,
    /// `--policy-out`, for commands that save a policy, and its default.
    pub policy_out: Option<(Option<PathBuf>, &'static str)>,
}

/// A run ready to start: its configuration, its task built once, where it resumes from, and its
/// outputs.
pub struct Prepared<E: Experiment> {
    /// The run directory's lock, held until the run's outputs are written.
    _lock: RunLock,
    /// The effective configuration.
    pub config: E,
    /// The task and initial policy (taken by [`Prepared::execute`]).
    pub built: Option<Built<E>>,
    /// The checkpoint it resumes from.
    pub resume: Option<CheckpointOf<E>>,
    /// The run folder.
    pub run_dir: PathBuf,
    /// Its outputs (absolute paths).
    pub outputs: RunOutputs,
    /// Where this part of the run records (a resumed part: `<rrd>.from-update-N.rrd`).
    pub recording: Option<RecordingTarget>,
    /// The Rerun recording id shared by all parts.
    pub recording_id: String,
    /// Worker threads.
    pub pool: rayon::ThreadPool,
    /// The stop request of the signal handlers, once the run executes.
    stop: Option<StopRequest>,
}

/// Takes `dir`'s lock for this process, saying on stderr whose stale lock it took over.
fn lock_run_dir(dir: &Path) -> Result<RunLock> {
    let (lock, note) = RunLock::acquire(dir)?;
    if let Some(note) = note {
        eprintln!("note: {note}");
    }
    Ok(lock)
}

/// `baseball.rrd` → `baseball.from-update-7.rrd`.
fn resumed_recording(rrd: &Path, update: usize) -> PathBuf {
    let stem = rrd
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    rrd.with_file_name(format!("{stem}.from-update-{update}.rrd"))
}

/// The configuration, task and outputs of `command`'s run, or `None` after `--print-config`.
/// `fresh` gives the configuration of a fresh run (from the flags); a resumed run takes its
/// checkpoint's. The task is built once, before any output is opened.
pub fn prepare<E: Experiment>(
    command: &Command<'_>,
    fresh: impl FnOnce() -> Result<E>,
) -> anyhow::Result<Option<Prepared<E>>> {
    // A resumed run locks its directory before reading the checkpoint, so that it never reads
    // one that a live run is still writing to; a fresh run locks once it is sure to run.
    let (config, resume, run_dir, lock) = match &command.run.resume {
        Some(dir) => {
            let lock = lock_run_dir(dir)?;
            let checkpoint = load_checkpoint::<E>(dir)?;
            (
                checkpoint.config.clone(),
                Some(checkpoint),
                dir.clone(),
                Some(lock),
            )
        }
        None => (
            fresh()?,
            None,
            command
                .run
                .run_dir
                .clone()
                .unwrap_or_else(|| format!("{}_run", command.name).into()),
            None,
        ),
    };
    if super::print_config(command.config, &config)? {
        return Ok(None);
    }
    let lock = match lock {
        Some(lock) => lock,
        None => lock_run_dir(&run_dir)?,
    };
    let built = experiment::build(&config)?;
    let record = command.record;
    let default_rrd = format!("{}.rrd", command.name);
    // A fresh run's outputs come from the flags; a resumed run keeps its original outputs unless
    // a flag names another, and writes those it takes from its checkpoint only where
    // `files::outputs` allows (inside the run directory, or over its own earlier files).
    let mut outputs = resume
        .as_ref()
        .map_or_else(RunOutputs::default, |c| c.outputs.clone());
    let checkpoint_file = checkpoint_path(&run_dir);
    let check = resume.as_ref().map(|c| ResumeCheck {
        checkpoint: &checkpoint_file,
        run_dir: &run_dir,
        outputs: &c.outputs,
    });
    let recording_flag = record.rrd.is_some() || record.no_rrd || record.connect.is_some();
    if resume.is_none() || recording_flag {
        outputs.recording = None;
        outputs.viewer = None;
        match record.target(&default_rrd) {
            Some(RecordingTarget::File(p)) => outputs.recording = Some(absolute(&p)?),
            Some(RecordingTarget::Viewer(a)) => outputs.viewer = Some(a),
            _ => {}
        }
    } else if let Some(check) = &check {
        if let Some(address) = &outputs.viewer {
            return Err(Error::Json {
                path: checkpoint_file.clone(),
                message: format!(
                    "outputs.viewer: the run streamed to {address}; a resumed run connects only \
                     where its command line says (give --connect [ADDR], --rrd PATH or --no-rrd)"
                ),
            }
            .into());
        }
        if let Some(rrd) = &outputs.recording {
            let rrd = check.output(
                "outputs.recording",
                rrd,
                OutputKind::Recording,
                "--rrd PATH or --no-rrd",
            )?;
            let update = resume.as_ref().map_or(0, |c| c.run.update);
            check.sibling(
                "outputs.recording",
                &resumed_recording(&rrd, update),
                OutputKind::Recording,
                "--rrd PATH or --no-rrd",
            )?;
            outputs.recording = Some(rrd);
        }
    }
    match (&command.config.summary, &check, &outputs.summary) {
        (Some(p), _, _) => outputs.summary = Some(absolute(p)?),
        (None, Some(check), Some(p)) => {
            outputs.summary = Some(check.output(
                "outputs.summary",
                p,
                OutputKind::Json(<Summary<E::Summary> as VersionedFile>::FORMAT),
                "--summary PATH",
            )?);
        }
        _ => {}
    }
    if let Some((flag, default)) = &command.policy_out {
        match (flag, &check, &outputs.policy) {
            (Some(p), _, _) => outputs.policy = Some(absolute(p)?),
            (None, None, _) => outputs.policy = Some(absolute(Path::new(default))?),
            (None, Some(check), Some(p)) => {
                outputs.policy = Some(check.output(
                    "outputs.policy",
                    p,
                    OutputKind::Json(<PolicyFile as VersionedFile>::FORMAT),
                    "--policy-out PATH",
                )?);
            }
            (None, Some(_), None) => {}
        }
    }
    // Outputs are written at the run's end: a missing directory is refused now, not then.
    for path in [&outputs.policy, &outputs.summary, &outputs.recording]
        .into_iter()
        .flatten()
    {
        nac_sim::files::check_output_dir(path)?;
    }
    let recording = match (&outputs.viewer, &outputs.recording, &resume) {
        (Some(address), _, _) => Some(RecordingTarget::Viewer(address.clone())),
        (None, Some(rrd), Some(c)) => {
            Some(RecordingTarget::File(resumed_recording(rrd, c.run.update)))
        }
        (None, Some(rrd), None) => Some(RecordingTarget::File(rrd.clone())),
        (None, None, _) => None,
    };
    let recording_id = resume
        .as_ref()
        .and_then(|c| c.recording_id.clone())
        .unwrap_or_else(|| {
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_nanos());
            format!("nac-sim-{}-{nanos}", command.name)
        });
    let pool = thread_pool(command.learn.threads)?;
    Ok(Some(Prepared {
        _lock: lock,
        config,
        built: Some(built),
        resume,
        run_dir,
        outputs,
        recording,
        recording_id,
        pool,
        stop: None,
    }))
}

impl<E: Experiment> Prepared<E> {
    /// Opens this part's recording, if any.
    pub fn open_recorder(&self, application: &'static str) -> Result<Option<Recorder>> {
        self.recording
            .clone()
            .map(|t| Recorder::open_with_id(application, t, Some(self.recording_id.clone())))
            .transpose()
    }

    /// The update this part starts at.
    pub fn start_update(&self) -> usize {
        self.resume.as_ref().map_or(0, |c| c.run.update)
    }

    /// Runs the experiment with progress, interrupt handling and checkpoints; `observers` (e.g.
    /// recorders) see every update after those.
    pub fn execute<'a>(
        &'a mut self,
        observers: Observers<'a, E::Task>,
    ) -> anyhow::Result<Finished<E>> {
        let stop = super::signals::watch()?;
        self.stop = Some(stop.clone());
        let mut stop_observer = stop;
        let mut progress = Progress::<E>::new(self.config.train().updates());
        let mut all = Observers::new()
            .with(&mut progress)
            .with(&mut stop_observer);
        all.extend(observers);
        let options = RunOptions {
            checkpoints: Some(CheckpointTarget {
                dir: self.run_dir.clone(),
                recording_id: Some(self.recording_id.clone()),
                outputs: self.outputs.clone(),
            }),
            resume: self.resume.take(),
        };
        let built = self
            .built
            .take()
            .ok_or_else(|| Error::Internal("a prepared run executed twice".into()))?;
        Ok(experiment::run_built(
            &self.config,
            built,
            &self.pool,
            options,
            all,
        )?)
    }

    /// Writes the summary, finishes the recording and writes `policy` (the policy so far, for
    /// an interrupted run too); keeps their digests in the checkpoint, so that a resumed run
    /// may write over them ([`nac_sim::files::outputs`]); for an interrupted run, says how to
    /// continue and returns [`Error::Interrupted`].
    pub fn conclude(
        &mut self,
        finished: &Finished<E>,
        recorder: Option<Recorder>,
        policy: Option<&PolicyFile>,
    ) -> anyhow::Result<E::Summary> {
        let summary = Summary(self.config.summarize(finished)?);
        if let Some(path) = &self.outputs.summary {
            files::save(path, &summary)?;
        }
        let summary = summary.0;
        if let Some(recorder) = recorder {
            recorder.finish()?;
        }
        if let (Some(path), Some(policy)) = (&self.outputs.policy, policy) {
            files::save(path, policy)?;
        }
        self.keep_digests()?;
        if !finished.complete {
            eprintln!(
                "interrupted after update {} of {}: checkpoint in {}, summary so far{} and recording flushed; continue with `nac-sim {} --resume {}`",
                finished.run.update,
                self.config.train().updates(),
                checkpoint_path(&self.run_dir).display(),
                self.outputs
                    .summary
                    .as_ref()
                    .map_or(String::new(), |p| format!(" in {}", p.display())),
                E::NAME,
                self.run_dir.display()
            );
            return Err(Error::Interrupted {
                signal: self
                    .stop
                    .as_ref()
                    .and_then(StopRequest::signal)
                    .unwrap_or(signal_hook::consts::SIGINT),
                resume: format!(
                    "continue with nac-sim {} --resume {}",
                    E::NAME,
                    self.run_dir.display()
                ),
            }
            .into());
        }
        Ok(summary)
    }

    /// Records in the run's checkpoint the digests of the files this part wrote (its recording,
    /// summary and policy).
    fn keep_digests(&mut self) -> Result<()> {
        let path = checkpoint_path(&self.run_dir);
        if !path.exists() {
            return Ok(());
        }
        let recording = match &self.recording {
            Some(RecordingTarget::File(p)) => Some(p.clone()),
            _ => None,
        };
        let written: Vec<PathBuf> = [&self.outputs.summary, &self.outputs.policy, &recording]
            .into_iter()
            .flatten()
            .cloned()
            .collect();
        record_written(&mut self.outputs, written.iter().map(PathBuf::as_path))?;
        let mut checkpoint: CheckpointOf<E> = files::load(&path)?;
        checkpoint.outputs = self.outputs.clone();
        files::save_owned(&path, &checkpoint)
    }

    /// The lines that say where this run wrote (recording, summary, checkpoint).
    pub fn print_outputs(&self) {
        match &self.recording {
            Some(RecordingTarget::File(p)) => println!("  recording         {}", p.display()),
            Some(RecordingTarget::Viewer(a)) => println!("  recording         streamed to {a}"),
            _ => println!("  recording         none"),
        }
        if let Some(p) = &self.outputs.summary {
            println!("  summary           {}", p.display());
        }
        println!(
            "  checkpoint        {}",
            checkpoint_path(&self.run_dir).display()
        );
    }
}

/// Progress: a bar on a terminal, a plain line per update otherwise (on standard error).
struct Progress<E: Experiment> {
    bar: Option<ProgressBar>,
    updates: usize,
    best: f64,
    marker: std::marker::PhantomData<E>,
}

impl<E: Experiment> Progress<E> {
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
            marker: std::marker::PhantomData,
        }
    }

    fn show(&mut self, point: &CurvePoint<<E::Task as Task>::Stats>, done: bool) {
        let episodes = point.episodes;
        let (label, value, unit) = E::score(point);
        if value.is_finite() {
            self.best = self.best.max(value);
        }
        let message = format!(
            "episodes {episodes}  {label} {value:.2}{unit}  best {:.2}{unit}",
            self.best
        );
        match &self.bar {
            Some(bar) => {
                bar.set_position((point.update + usize::from(!done)).min(self.updates) as u64);
                bar.set_message(message);
                if done {
                    bar.finish();
                }
            }
            None => eprintln!("update {}/{}  {message}", point.update, self.updates),
        }
    }
}

impl<E: Experiment> Observer<E::Task> for Progress<E> {
    fn on_start(&mut self, c: &StartContext<'_, E::Task>) -> Result<()> {
        for p in &c.run.curve {
            let (_, value, _) = E::score(p);
            if value.is_finite() {
                self.best = self.best.max(value);
            }
        }
        Ok(())
    }
    fn on_update(&mut self, c: &UpdateContext<'_, E::Task>) -> Result<()> {
        self.show(c.point(), false);
        Ok(())
    }
    fn on_finish(&mut self, c: &FinishContext<'_, E::Task>) -> Result<()> {
        if let Some(p) = c.final_point {
            self.show(p, true);
        }
        Ok(())
    }
}
