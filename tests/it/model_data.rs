//! The compiled swing and its data: one model per run, every episode's state reset in place to
//! it, with the bits of an episode started anew.

use std::sync::Arc;

use nac_sim::policy::{Exploration, Policy, Sigma};
use nac_sim::rng::{Purpose, stream};
use nac_sim::rollout::{Rollout, run_episode, run_episode_in};
use nac_sim::tasks::baseball::{Baseball, SwingEpisode, SwingResult, SwingSetup, ThetaLayout};

use crate::common;

/// Everything a rollout gives, in a form that tells any two bit patterns apart (`{:?}` prints
/// each float's shortest round trip).
fn fingerprint(r: &Rollout<SwingResult>) -> String {
    let bits: Vec<u64> = r.trajectory.rewards.iter().map(|x| x.to_bits()).collect();
    format!(
        "{bits:?} {:?} {:?} {:?}",
        r.trajectory.actions, r.outcome.outcome, r.outcome.trace
    )
}

/// The default swing's policy with exploration noise `sigma` (forcing units) on every weight,
/// the log-duration and the goal offsets learned too: wide enough that some swings strike
/// the tee or the ground, miss, or run a joint into its stop.
fn exploring(setup: &Arc<SwingSetup>, sigma: f64) -> (Baseball, Policy) {
    let layout = ThetaLayout::new(setup, true, true);
    let policy = Policy::new(
        setup.dof(),
        setup.basis_count(),
        setup.dmp.param_vector(),
        Exploration::Action {
            sigma: Sigma::Fixed { sigma },
        },
        0.0,
    )
    .unwrap()
    .with_episodic(vec![0.0; 1 + setup.dof()], vec![0.3; 1 + setup.dof()])
    .unwrap();
    (Baseball::with_layout(setup.clone(), true, &layout), policy)
}

#[test]
fn episodes_reset_in_place_give_the_bits_of_new_ones() {
    let setup = common::default_setup();
    for sigma in [1.0, 60.0] {
        let (task, policy) = exploring(&setup, sigma);
        let mut slot = None;
        let mut kinds = std::collections::BTreeSet::new();
        for k in 0..6u64 {
            let mut fresh_rng = stream(5, Purpose::Rollout, &[k]);
            let fresh = run_episode(&task, &policy, &mut fresh_rng, true).unwrap();
            let mut reused_rng = stream(5, Purpose::Rollout, &[k]);
            let reused = run_episode_in(&task, &policy, &mut reused_rng, true, &mut slot).unwrap();
            assert_eq!(
                fingerprint(&fresh),
                fingerprint(&reused),
                "sigma {sigma}, rollout {k}"
            );
            let o = &fresh.outcome.outcome;
            kinds.insert(if o.contact {
                "hit"
            } else if o.struck() {
                "struck"
            } else {
                "missed"
            });
            assert!(
                slot.is_some(),
                "the slot keeps the state for the next episode"
            );
        }
        // The wide noise must reach swings that end early (the state reset after a strike).
        if sigma > 1.0 {
            assert!(kinds.len() > 1, "sigma {sigma}: only {kinds:?}");
        }
    }
}

#[test]
fn every_episode_of_a_setup_starts_from_its_one_model() {
    let setup = common::default_setup();
    let a = SwingEpisode::new(setup.clone(), false).unwrap();
    let b = SwingEpisode::adjusted(setup.clone(), false, 1.1, &[]).unwrap();
    assert!(Arc::ptr_eq(a.sim().model(), &setup.model));
    assert!(Arc::ptr_eq(b.sim().model(), &setup.model));
    // A setup changed after loading (its fields are public) compiles its own model, and the
    // episode swings in the changed scene.
    let mut changed = (*setup).clone();
    changed.config.scene.tee_height = 0.9;
    let changed = Arc::new(changed);
    let c = SwingEpisode::new(changed, false).unwrap();
    assert!(!Arc::ptr_eq(c.sim().model(), &setup.model));
    let rest = c.sim().scene().ball_rest.z;
    assert!((rest - (0.9 + 0.0366)).abs() < 1e-12, "ball at {rest} m");
}

#[test]
fn a_swing_adjusted_after_its_first_step_is_refused() {
    let setup = common::default_setup();
    let mut e = SwingEpisode::new(setup.clone(), false).unwrap();
    e.step(&vec![0.0; setup.dof()]).unwrap();
    let err = e.adjust(1.0, &[]).unwrap_err().to_string();
    assert!(err.contains("first step"), "{err}");
}
