//! The command line's side of configurations (see [`nac_sim::config`]): the `--config` file of
//! a command and its learning flags.

use serde::Serialize;
use serde::de::DeserializeOwned;

use nac_sim::Result;
use nac_sim::config::{self as layering, LearnOverrides};
use nac_sim::experiment::Experiment;

use super::{ConfigArgs, LearnArgs};

/// `defaults` with the `--config` file of `args` (if any) merged over them: the configuration
/// of a command that is not a learning run.
pub fn with_file<T: Serialize + DeserializeOwned>(defaults: &T, args: &ConfigArgs) -> Result<T> {
    let file = layering::load(args.config.as_deref())?;
    layering::layered(defaults, file.as_ref())
}

/// The effective configuration of a fresh run of `E` from the command line (see
/// [`layering::experiment`]).
pub fn experiment<E: Experiment>(
    args: &ConfigArgs,
    learn: &LearnArgs,
    preset_flags: impl FnOnce(&mut E::Preset),
    flags: impl FnOnce(&mut E) -> Result<()>,
) -> Result<E> {
    let file = layering::load(args.config.as_deref())?;
    let overrides = LearnOverrides {
        algo: learn.algo,
        seed: learn.seed,
        episodes: learn.episodes,
        rollouts: learn.rollouts,
        step_size: learn.step_size,
    };
    layering::experiment(file.as_ref(), &overrides, preset_flags, flags)
}
