//! A demonstration for any arm: the bat's sweet spot (the impact model's, 0.15 m from the tip by
//! default) and tip follow a batter's arc, a horizontal circle at the ball's height about the
//! point below the arm's root, the bat held radially, through the ball at the arc's fastest point,
//! moving towards centre field; inverse kinematics (damped least squares on the two points, joint
//! limits enforced) turns the path into joint trajectories at 500 Hz.
//!
//! The arc sweeps 100° of wind-up and 60° of follow-through with a minimum-jerk profile over
//! 0.8 s, slowed down uniformly for an arm whose joints would drive past half their speed limits
//! ([`DEMO_MAX_SPEED_RATIO`]); where the planned path strikes the arm's own body, the ground or
//! the tee, the arc is shortened (75°/45°, then 50°/30°).
//!
//! Joints that the scene turns on schedules of their own ([`SceneConfig::demo_turns`], a
//! hitter's pelvis and trunk) take their scheduled angle at every sample, and inverse kinematics
//! moves only the others (and finds only the first contact pose).
//!
//! The plan is then checked in simulation and the loop closed on it: a joint-space PD lags its
//! targets, so the swing is run, each joint's tracking error against the plan is added to the
//! demonstration (iterative learning control, Arimoto et al. 1984, with a gain of
//! [`LEARNING_GAIN`]), and the primitive refitted, until the bat meets the ball within
//! [`SWEET_SPOT_TOLERANCE`] of its sweet spot (at most [`REFINEMENTS`] times). Arcs a little
//! inside and outside the ball (±2, ±4 cm) are the fallback.

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::dmp::{Demonstration, fit_weights};
use crate::error::{Error, Result, Within};
use crate::sim::ik::ik_seed;
use crate::sim::loader::LoadedRobot;
use crate::sim::model::RobotModel;
use crate::sim::scene::{Scene, SceneConfig};
use crate::sim::strikes::Strike;
use crate::sim::swing::{SwingOutcome, SwingTrace};
use crate::sim::turns::{BodyTurn, min_jerk};
use crate::tasks::baseball::mount::{
    self, CONTACT_ITERATIONS, CONTACT_RESTARTS, MAX_CONTACT_ERROR,
};
use crate::tasks::baseball::run_swing;
use crate::tasks::baseball::swing::{SwingConfig, SwingSetup};

/// The swing's duration (s).
pub const DEMO_DURATION_S: f64 = 0.8;
/// Samples per second.
pub const DEMO_RATE_HZ: f64 = 500.0;
/// Wind-up and follow-through of the arcs tried (deg), longest first.
const ARCS_DEG: [(f64, f64); 3] = [(100.0, 60.0), (75.0, 45.0), (50.0, 30.0)];
/// Radius offsets of the fallback arcs from the ball (m).
const OFFSETS_M: [f64; 5] = [0.0, -0.02, 0.02, -0.04, 0.04];
/// How far from the bat's sweet spot the simulated swing may meet the ball (m).
pub const SWEET_SPOT_TOLERANCE: f64 = 0.1;
/// Closed-loop refinements of the demonstration at most.
pub const REFINEMENTS: usize = 8;
/// The share of each tracking error added to the demonstration per refinement.
pub const LEARNING_GAIN: f64 = 0.8;

/// The largest fraction of any joint's speed limit a generated demonstration asks for: the
/// shipped arm's hand-made demonstration peaks at 0.44, and under Hill's curve a joint at half its
/// limit still has a sixth of its torque. A faster path is slowed down uniformly to it.
pub const DEMO_MAX_SPEED_RATIO: f64 = 0.5;

/// A generated demonstration and what its check found.
#[derive(Clone, Debug)]
pub struct GeneratedDemo {
    /// The demonstration.
    pub demo: Demonstration,
    /// Radius offset of the chosen arc from the ball (m).
    pub offset_m: f64,
    /// Its wind-up and follow-through (deg).
    pub arc_deg: (f64, f64),
    /// Largest IK error of the sweet spot and tip at contact (m).
    pub contact_error_m: f64,
    /// Its duration (s): [`DEMO_DURATION_S`], or longer for joints too slow for it.
    pub duration_s: f64,
    /// Closed-loop refinements it took.
    pub refinements: usize,
    /// The checked swing: whether it hit, where on the bat, how far.
    pub outcome: SwingOutcome,
    /// Distance of the impact from the bat's sweet spot (m); infinite without contact.
    pub from_sweet_spot_m: f64,
    /// Where the arm's root was mounted for it (m).
    pub mount_position: [f64; 3],
    /// The root's yaw (deg).
    pub mount_yaw_deg: f64,
    /// Whether the mount was placed automatically
    /// ([`crate::sim::scene::SceneConfig::auto_mount`]).
    pub auto_mount: bool,
    /// The arm's reach bound (m), [`LoadedRobot::reach`].
    pub reach_m: f64,
}

impl GeneratedDemo {
    /// Whether its swing hits the ball.
    pub fn contact(&self) -> bool {
        self.outcome.contact
    }

    /// Whether it hits within [`SWEET_SPOT_TOLERANCE`] of the sweet spot.
    pub fn on_the_sweet_spot(&self) -> bool {
        self.outcome.contact && self.from_sweet_spot_m <= SWEET_SPOT_TOLERANCE
    }

    /// Ranks candidates: on the sweet spot, then contact, then nearer the sweet spot, then the
    /// closer miss.
    fn better_than(&self, other: &Self) -> bool {
        let key = |d: &Self| {
            (
                d.on_the_sweet_spot(),
                d.contact(),
                -d.from_sweet_spot_m,
                -d.outcome.closest_gap_m,
            )
        };
        key(self).partial_cmp(&key(other)) == Some(std::cmp::Ordering::Greater)
    }
}

/// Samples either side over which the slow-down of [`retimed`] is smoothed.
const RETIME_WINDOW: usize = 25;

/// Sample times for joint positions planned at [`DEMO_RATE_HZ`]: each interval stretched as much
/// as keeps every joint within [`DEMO_MAX_SPEED_RATIO`] of its speed limit, the stretch smoothed
/// (the largest within [`RETIME_WINDOW`] samples, then averaged over as many) so that the
/// accelerations stay finite; a path already slow enough keeps its times.
fn retimed(model: &RobotModel, positions: &[Vec<f64>]) -> Vec<f64> {
    let limits: Vec<f64> = model
        .actuated_joints()
        .iter()
        .map(|&j| model.joints()[j].velocity)
        .collect();
    let need: Vec<f64> = positions
        .windows(2)
        .map(|w| {
            w[0].iter()
                .zip(&w[1])
                .zip(&limits)
                .map(|((a, b), limit)| {
                    (b - a).abs() * DEMO_RATE_HZ / (DEMO_MAX_SPEED_RATIO * limit)
                })
                .fold(1.0, f64::max)
        })
        .collect();
    let window =
        |v: &[f64], i: usize| i.saturating_sub(RETIME_WINDOW)..(i + RETIME_WINDOW + 1).min(v.len());
    let widest: Vec<f64> = (0..need.len())
        .map(|i| need[window(&need, i)].iter().copied().fold(1.0, f64::max))
        .collect();
    let smooth: Vec<f64> = (0..widest.len())
        .map(|i| {
            let part = &widest[window(&widest, i)];
            part.iter().sum::<f64>() / part.len() as f64
        })
        .collect();
    std::iter::once(0.0)
        .chain(smooth.iter().scan(0.0, |t, s| {
            *t += s / DEMO_RATE_HZ;
            Some(*t)
        }))
        .collect()
}

/// A planned arc: its joint path and how well inverse kinematics met it at contact.
struct Plan {
    demo: Demonstration,
    contact_error: f64,
}

/// The joints of [`SceneConfig::demo_turns`] as the generator applies them: each turned
/// joint's index among the driven joints and its turn, and which joints inverse kinematics still
/// moves.
struct Turns {
    turned: Vec<(usize, BodyTurn)>,
    free: Vec<bool>,
}

impl Turns {
    /// The turns of `scene` on `model`'s driven joints (`None` without any); an unknown joint,
    /// or a turn past its joint's limits, is an error that names it.
    fn of(scene: &SceneConfig, model: &RobotModel) -> Result<Option<Self>> {
        if scene.demo_turns.is_empty() {
            return Ok(None);
        }
        let names = model.actuated_joint_names();
        let limits = model.actuated_limits();
        let mut free = vec![true; names.len()];
        let mut turned = Vec::new();
        for (i, turn) in scene.demo_turns.iter().enumerate() {
            let Some(k) = names.iter().position(|n| *n == turn.joint) else {
                return Err(Error::invalid(
                    format!("scene.demo_turns[{i}].joint"),
                    format!(
                        "'{}' is not a driven joint of {} (its driven joints: {}); drive it, or leave its turn out (\"demo_turns\": [] for none)",
                        turn.joint,
                        model.name(),
                        names.join(", ")
                    ),
                ));
            };
            let (lower, upper) = limits[k];
            for (field, deg) in [("from_deg", turn.from_deg), ("to_deg", turn.to_deg)] {
                if !(lower..=upper).contains(&deg.to_radians()) {
                    return Err(Error::invalid(
                        format!("scene.demo_turns[{i}].{field}"),
                        format!(
                            "{deg}° is outside {}'s limits [{:.1}°, {:.1}°]",
                            turn.joint,
                            lower.to_degrees(),
                            upper.to_degrees()
                        ),
                    ));
                }
            }
            free[k] = false;
            turned.push((k, turn.clone()));
        }
        Ok(Some(Self { turned, free }))
    }

    /// Puts the turned joints of `q` at their angles at `t` s.
    fn set(&self, q: &mut [f64], t: f64) {
        for (k, turn) in &self.turned {
            q[*k] = turn.angle_at(t);
        }
    }
}

/// The turned joints of `turns` in `q` at `t` s, and the mask of the joints left to inverse
/// kinematics (`None`: all of them).
fn turned<'a>(turns: Option<&'a Turns>, q: &mut [f64], t: f64) -> Option<&'a [bool]> {
    turns.map(|turns| {
        turns.set(q, t);
        turns.free.as_slice()
    })
}

/// The smallest radius of an arc (m): a root nearer above the ball has nothing to swing around.
const MIN_ARC_RADIUS_M: f64 = 0.1;

/// The bat's targets along an arc `offset` m outside the ball (negative: inside) with `wind_up`
/// and `follow_through` (rad): the sweet spot and the tip per sample, and the contact sample;
/// none when the arc's radius would be under [`MIN_ARC_RADIUS_M`] (the root above the ball).
fn arc_targets(
    scene: &SceneConfig,
    offset: f64,
    (wind_up, follow_through): (f64, f64),
) -> Option<(Vec<[Vector3<f64>; 2]>, usize)> {
    let sweet_spot = scene.impact.sweet_spot_from_tip;
    let ball = scene.ball_rest();
    let root = scene.mount().translation.vector;
    let centre = Vector3::new(root.x, root.y, ball.z);
    let to_ball = ball - centre;
    let radius = to_ball.xy().norm() + offset;
    if radius < MIN_ARC_RADIUS_M {
        return None;
    }
    let phi_ball = to_ball.y.atan2(to_ball.x);
    // Towards centre field (+X) at contact.
    let tangent = Vector3::new(-phi_ball.sin(), phi_ball.cos(), 0.0);
    let sign = if tangent.x >= 0.0 { 1.0 } else { -1.0 };
    // The progress at which the arc passes the ball.
    let total = wind_up + follow_through;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if min_jerk(mid) * total < wind_up {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let u_contact = 0.5 * (lo + hi);
    let samples = (DEMO_DURATION_S * DEMO_RATE_HZ).round() as usize + 1;
    let at = |phi: f64, r: f64| centre + Vector3::new(r * phi.cos(), r * phi.sin(), 0.0);
    let contact_sample = (u_contact * (samples - 1) as f64).round() as usize;
    let targets = (0..samples)
        .map(|i| {
            let u = i as f64 / (samples - 1) as f64;
            let phi = phi_ball + sign * (min_jerk(u) * total - wind_up);
            [at(phi, radius), at(phi, radius + sweet_spot)]
        })
        .collect();
    Some((targets, contact_sample))
}

/// Distinct contact poses tried for an arc whose path strikes something, and the starts drawn
/// to find them.
const CONTACT_POSES: usize = 6;
const CONTACT_TRIES: usize = 40;

/// The joint paths of an arc (see [`arc_targets`]), one per distinct contact pose inverse
/// kinematics finds (the first from the usual seed), each slowed for a slow arm.
fn plan_arc(
    scene: &SceneConfig,
    robot: &LoadedRobot,
    offset: f64,
    arc_deg: (f64, f64),
) -> Result<Vec<Plan>> {
    let model = &robot.model;
    let arc = (arc_deg.0 * PI / 180.0, arc_deg.1 * PI / 180.0);
    let Some((targets, contact_sample)) = arc_targets(scene, offset, arc) else {
        return Ok(Vec::new());
    };
    let bat = robot.bat_points(&scene.mount(), scene.impact.sweet_spot_from_tip);
    let turns = Turns::of(scene, model)?;
    // The usual contact pose first (from the seed, with restarts), then others (with turned
    // joints, only the first: the others would turn them too).
    let mut first = ik_seed(model);
    let free = turned(
        turns.as_ref(),
        &mut first,
        contact_sample as f64 / DEMO_RATE_HZ,
    );
    let first_error = bat.solve_moving_with_restarts(
        &mut first,
        &targets[contact_sample],
        CONTACT_ITERATIONS,
        CONTACT_RESTARTS,
        MAX_CONTACT_ERROR,
        free,
    );
    let mut contacts = vec![(first.clone(), first_error)];
    if first_error <= MAX_CONTACT_ERROR && turns.is_none() {
        for q in bat.solutions(
            &first,
            &targets[contact_sample],
            CONTACT_ITERATIONS,
            CONTACT_TRIES,
            CONTACT_POSES,
            MAX_CONTACT_ERROR,
        ) {
            if q.iter().zip(&first).any(|(a, b)| (a - b).abs() > 0.1) {
                let error = bat.error(&q, &targets[contact_sample]);
                contacts.push((q, error));
            }
        }
    }
    Ok(contacts
        .into_iter()
        .map(|(q, contact_error)| {
            path_through(
                robot,
                &bat,
                turns.as_ref(),
                &targets,
                contact_sample,
                q,
                contact_error,
                arc_deg,
                offset,
                scene,
            )
        })
        .collect())
}

/// The joint path through `targets` from the contact pose `contact` outwards (each sample
/// warm-started from its neighbour), slowed for a slow arm.
#[allow(clippy::too_many_arguments)]
fn path_through(
    robot: &LoadedRobot,
    bat: &crate::sim::ik::LinkPoints<'_>,
    turns: Option<&Turns>,
    targets: &[[Vector3<f64>; 2]],
    contact_sample: usize,
    contact: Vec<f64>,
    contact_error: f64,
    arc_deg: (f64, f64),
    offset: f64,
    scene: &SceneConfig,
) -> Plan {
    let model = &robot.model;
    let samples = targets.len();
    let mut positions = vec![Vec::new(); samples];
    positions[contact_sample] = contact;
    let solve = |i: usize, mut qi: Vec<f64>| {
        let free = turned(turns, &mut qi, i as f64 / DEMO_RATE_HZ);
        bat.solve_moving(&mut qi, &targets[i], 30, free);
        qi
    };
    for i in (0..contact_sample).rev() {
        positions[i] = solve(i, positions[i + 1].clone());
    }
    for i in contact_sample + 1..samples {
        positions[i] = solve(i, positions[i - 1].clone());
    }
    let hand_error = place_second_hand(robot, scene, &mut positions, contact_sample);
    let contact_error = contact_error.max(hand_error);
    // A slow arm (an industrial arm's joints turn at 2–3 rad/s) gets the same path, slower
    // where its joints would be too fast.
    let time_s = retimed(model, &positions);
    let duration = time_s.last().copied().unwrap_or(0.0);
    let stretch = duration / DEMO_DURATION_S;
    let radius = (scene.ball_rest() - scene.mount().translation.vector)
        .xy()
        .norm()
        + offset;
    Plan {
        demo: Demonstration {
            description: format!(
                "Generated by `nac-sim demo` for {}: the sweet spot on a horizontal arc of radius {radius:.3} m about the point below the root at the ball's height, bat radial, minimum-jerk over {duration:.3} s ({:.0}° wind-up, {:.0}° follow-through), damped-least-squares IK, {:.1} Hz, refined in closed loop on the simulated swing.",
                model.name(),
                arc_deg.0,
                arc_deg.1,
                DEMO_RATE_HZ / stretch
            ),
            joint_names: model.actuated_joint_names(),
            time_s,
            positions_rad: positions,
        },
        contact_error,
    }
}

/// Puts the second hand (if one holds the bat) on the bat along a path: at each sample, the
/// joints that move the hand but not the bat placed by inverse kinematics so that the hand's grip
/// point meets the bat's (from the contact sample outwards, each warm-started from its
/// neighbour, the contact pose with restarts). Returns the largest distance left (m; 0 without a
/// second hand).
fn place_second_hand(
    robot: &LoadedRobot,
    scene: &SceneConfig,
    positions: &mut [Vec<f64>],
    contact_sample: usize,
) -> f64 {
    let Some(hand) = &robot.second_hand else {
        return 0.0;
    };
    let model = &robot.model;
    let mount = scene.mount();
    let moving: Vec<bool> = model
        .actuated_joints()
        .into_iter()
        .map(|j| {
            let child = model.joints()[j].child;
            model.is_below(hand.link, child) && !model.is_below(robot.end_link, child)
        })
        .collect();
    let points = crate::sim::ik::LinkPoints {
        model,
        mount,
        link: hand.link,
        points: vec![hand.grip],
        limited: true,
    };
    let target = |q: &[f64]| hand.bat_point(&model.link_poses(q), &mount, robot.end_link);
    let solve = |q: &mut Vec<f64>, iterations: usize, restarts: usize| {
        let goal = [target(q)];
        points.solve_moving_with_restarts(
            q,
            &goal,
            iterations,
            restarts,
            MAX_CONTACT_ERROR / 10.0,
            Some(&moving),
        )
    };
    let carry = |from: &[f64], to: &mut [f64]| {
        for (k, &m) in moving.iter().enumerate() {
            if m {
                to[k] = from[k];
            }
        }
    };
    let mut worst = solve(
        &mut positions[contact_sample],
        CONTACT_ITERATIONS,
        CONTACT_RESTARTS,
    );
    for i in (0..contact_sample).rev() {
        let from = positions[i + 1].clone();
        carry(&from, &mut positions[i]);
        worst = worst.max(solve(&mut positions[i], 30, 0));
    }
    for i in contact_sample + 1..positions.len() {
        let from = positions[i - 1].clone();
        carry(&from, &mut positions[i]);
        worst = worst.max(solve(&mut positions[i], 30, 0));
    }
    worst
}

/// The first sample of `demo` at which the arm, posed kinematically, strikes its own body, the
/// ground or the tee in `scene`, and what it strikes.
fn path_strike(
    scene: &Scene,
    demo: &Demonstration,
    mount: &nalgebra::Isometry3<f64>,
) -> Option<Strike> {
    demo.positions_rad
        .iter()
        .find_map(|q| scene.strike_at(mount, q))
}

/// Generates a demonstration for `robot` mounted as `config` says and checks it in simulation:
/// the first arc whose planned path strikes nothing, refined in closed loop until its swing meets
/// the ball on the sweet spot; else the best candidate found (with contact first, then nearest
/// the sweet spot, then the closest miss).
pub fn generate(config: &SwingConfig, robot: &LoadedRobot) -> Result<GeneratedDemo> {
    search_swing(config, robot)?.map_err(|why| no_swing(with_turns(&config.scene, why)))
}

/// `why` no swing was found, with the turned joints named when the scene turns some (the
/// generator tried no swing without them).
fn with_turns(scene: &SceneConfig, why: String) -> String {
    if scene.demo_turns.is_empty() {
        return why;
    }
    let joints: Vec<&str> = scene.demo_turns.iter().map(|t| t.joint.as_str()).collect();
    format!(
        "{why} (with scene.demo_turns turning {}; \"demo_turns\": [] lets inverse kinematics place them)",
        joints.join(", ")
    )
}

/// The error of a mount where no swing was found (`why`).
fn no_swing(why: String) -> Error {
    Error::invalid(
        "scene.mount_position",
        format!(
            "no demonstration swing for this arm: {why}; move the mount (scene.mount_position) or choose another bat (scene.bat)"
        ),
    )
}

/// Stances at which [`stand_and_generate`] tries for a swing.
pub const SWING_STANCES: usize = 6;

/// Mounts `robot` and [`generate`]s its demonstration: at the configured mount, or at the first
/// stance of the automatic search ([`mount::search_from`]) where a swing is found, trying up to
/// [`SWING_STANCES`] stances of different root yaws and elevations (a humanoid's arm that strikes
/// its own pelvis at one stance may swing clear at the next). Returns the scene as mounted and
/// the demonstration; the error lists each stance's reason.
pub fn stand_and_generate(
    config: &SwingConfig,
    robot: &LoadedRobot,
) -> Result<(SceneConfig, GeneratedDemo)> {
    let mut whys: Vec<String> = Vec::new();
    let mut skip = 0;
    for _ in 0..SWING_STANCES {
        let stance = mount::search_from(&config.scene, robot, skip);
        let mut placed = config.clone();
        placed.scene = match &stance {
            mount::Stance::Failed(why) if whys.is_empty() => {
                return Err(Error::invalid(
                    "scene.mount_position",
                    format!("no stance puts the bat on the ball: {why}"),
                ));
            }
            mount::Stance::Failed(_) => break,
            _ => mount::placed(&config.scene, &stance),
        };
        match search_swing(&placed, robot)? {
            Ok(demo) => return Ok((placed.scene, demo)),
            Err(why) => whys.push(why),
        }
        match stance {
            mount::Stance::Found { next, .. } => skip = next,
            _ => break,
        }
    }
    if let [why] = whys.as_slice() {
        return Err(no_swing(with_turns(&config.scene, why.clone())));
    }
    // Each distinct reason once, with the stances (1-based, in the order tried) it stopped.
    let mut distinct: Vec<(&str, Vec<String>)> = Vec::new();
    for (k, why) in whys.iter().enumerate() {
        match distinct.iter_mut().find(|(w, _)| *w == why) {
            Some((_, at)) => at.push((k + 1).to_string()),
            None => distinct.push((why, vec![(k + 1).to_string()])),
        }
    }
    let listed: Vec<String> = distinct
        .iter()
        .map(|(why, at)| format!("{why} (stance {})", at.join(", ")))
        .collect();
    Err(no_swing(with_turns(
        &config.scene,
        format!(
            "at {} stances of different yaws and heights: {}",
            whys.len(),
            listed.join("; ")
        ),
    )))
}

/// [`generate`]'s search: the demonstration, or why there is none at this mount.
fn search_swing(
    config: &SwingConfig,
    robot: &LoadedRobot,
) -> Result<std::result::Result<GeneratedDemo, String>> {
    let scene = &config.scene;
    let mount = scene.mount();
    let joint_names = robot.model.actuated_joint_names();
    let posed = Scene::build(scene, robot, &ik_seed(&robot.model))?;
    let mut best: Option<GeneratedDemo> = None;
    let mut struck = None;
    for offset in OFFSETS_M {
        'arcs: for arc in ARCS_DEG {
            let plans = plan_arc(scene, robot, offset, arc)?;
            if plans.iter().all(|p| p.contact_error > MAX_CONTACT_ERROR) {
                break;
            }
            for plan in plans
                .into_iter()
                .filter(|p| p.contact_error <= MAX_CONTACT_ERROR)
            {
                if let Some(strike) = path_strike(&posed, &plan.demo, &mount) {
                    struck = Some(strike);
                    continue;
                }
                let candidate = refine(config, robot, &joint_names, plan, offset, arc)?;
                if candidate.on_the_sweet_spot() {
                    return Ok(Ok(candidate));
                }
                if best.as_ref().is_none_or(|b| candidate.better_than(b)) {
                    best = Some(candidate);
                }
                break 'arcs;
            }
        }
    }
    Ok(best.ok_or_else(|| match struck {
        Some(s) => format!(
            "every arc the arm can follow strikes {} first",
            s.between.join("–")
        ),
        // Every arc's radius under the smallest: the root above the ball.
        None if (scene.ball_rest() - scene.mount().translation.vector)
            .xy()
            .norm()
            + OFFSETS_M.iter().fold(f64::MIN, |m, &o| m.max(o))
            < MIN_ARC_RADIUS_M =>
        {
            "the root stands above the ball, with nothing to swing around".to_string()
        }
        None => format!(
            "no arc within {MAX_CONTACT_ERROR} m of the ball at {:?} m",
            scene.ball_rest().as_slice()
        ),
    }))
}

/// The swing of `plan`, refined in closed loop (see the module's documentation).
fn refine(
    config: &SwingConfig,
    robot: &LoadedRobot,
    joint_names: &[String],
    plan: Plan,
    offset: f64,
    arc_deg: (f64, f64),
) -> Result<GeneratedDemo> {
    let limits = robot.model.actuated_limits();
    let target = plan.demo.positions_rad.clone();
    let mut demo = plan.demo;
    let mut best: Option<GeneratedDemo> = None;
    for refinements in 0..=REFINEMENTS {
        let dmp = fit_weights(&demo, config.dmp.clone())?;
        let setup = SwingSetup::with_dmp(config.clone(), robot.clone(), joint_names.to_vec(), dmp)?;
        let result = run_swing(&setup, &setup.dmp.param_vector(), true)?;
        let outcome = result.outcome;
        let sweet = robot.bat.length() - config.scene.impact.sweet_spot_from_tip;
        let candidate = GeneratedDemo {
            duration_s: demo.time_s.last().copied().unwrap_or(0.0),
            demo: demo.clone(),
            offset_m: offset,
            arc_deg,
            contact_error_m: plan.contact_error,
            refinements,
            from_sweet_spot_m: if outcome.contact {
                (outcome.impact_from_knob_m - sweet).abs()
            } else {
                f64::INFINITY
            },
            outcome,
            mount_position: config.scene.mount_position,
            mount_yaw_deg: config.scene.mount_yaw_deg,
            auto_mount: mount::mounts_automatically(&config.scene, robot),
            reach_m: robot.reach(config.scene.impact.sweet_spot_from_tip),
        };
        let done = candidate.on_the_sweet_spot();
        if best.as_ref().is_none_or(|b| candidate.better_than(b)) {
            best = Some(candidate);
        }
        let Some(trace) = result.trace.filter(|_| !done) else {
            break;
        };
        correct(&mut demo, &target, &trace, &limits);
    }
    best.ok_or_else(|| Error::Internal("a refinement loop ran no swing".into()))
}

/// Adds [`LEARNING_GAIN`] of each joint's tracking error (the planned `target` minus the angle
/// `trace` measured at the sample's time) to `demo`, within the joint `limits`.
fn correct(
    demo: &mut Demonstration,
    target: &[Vec<f64>],
    trace: &SwingTrace,
    limits: &[(f64, f64)],
) {
    for ((t, row), planned) in demo
        .time_s
        .iter()
        .zip(demo.positions_rad.iter_mut())
        .zip(target)
    {
        let Some(measured) = measured_at(trace, *t) else {
            continue;
        };
        for (k, q) in row.iter_mut().enumerate() {
            let error = planned[k] - measured[k];
            *q = (*q + LEARNING_GAIN * error).clamp(limits[k].0, limits[k].1);
        }
    }
}

/// The joint angles `trace` measured at time `t` (s), linear between its rows; `None` past its
/// end.
fn measured_at(trace: &SwingTrace, t: f64) -> Option<Vec<f64>> {
    let i = trace.time.iter().position(|&s| s >= t)?;
    if i == 0 {
        return trace.q.first().cloned();
    }
    let (t0, t1) = (trace.time[i - 1], trace.time[i]);
    let f = if t1 > t0 { (t - t0) / (t1 - t0) } else { 0.0 };
    Some(
        trace.q[i - 1]
            .iter()
            .zip(&trace.q[i])
            .map(|(a, b)| a + (b - a) * f)
            .collect(),
    )
}

/// Loads the arm of `config` (once), places its mount and generates its demonstration
/// ([`stand_and_generate`]).
pub fn load_and_generate(config: &SwingConfig) -> Result<GeneratedDemo> {
    config.validate()?;
    let robot = config.scene.load_robot().within("scene")?;
    Ok(stand_and_generate(config, &robot)
        .map_err(|e| robot.annotate(e))?
        .1)
}
