//! `bench mujoco-arms`: the cost of a physics step against the number of driven joints, in
//! nac-sim and in MuJoCo, on the shipped arm and on real arms from a robot package
//! (example-robot-data), each swinging its own generated demonstration. Costs are instructions
//! counted by callgrind (the machine's load does not change them), per physics step of one
//! unrecorded swing, beside the number of times its joints ran into a position limit (steps
//! that strike or rest on a stop run at more substeps in nac-sim's drive).

use std::path::Path;

use nac_sim::sim::mesh::PackagePaths;
use nac_sim::tasks::baseball::{SwingConfig, SwingSetup, run_swing};
use nac_sim::{Error, Result};

use super::accuracy::{MujocoRun, instructions};
use super::figures::Figures;

/// The arms: a name for the figures, the URDF in example-robot-data's share folder and the end
/// link; `None` for the shipped arm.
const ARMS: [(&str, Option<(&str, &str)>); 6] = [
    ("arm7", None),
    ("z1", Some(("robots/z1_description/urdf/z1.urdf", "link06"))),
    (
        "ur5",
        Some(("robots/ur_description/urdf/ur5_robot.urdf", "tool0")),
    ),
    (
        "panda",
        Some(("robots/panda_description/urdf/panda.urdf", "panda_hand")),
    ),
    (
        "xarm7",
        Some(("robots/xarm_description/urdf/xarm7.urdf", "link_eef")),
    ),
    (
        "human_body",
        Some(("robots/human_description/robots/human.urdf", "right_hand")),
    ),
];

/// The swing setup of arm `name` of [`ARMS`] as a new user gives it (the real ones from
/// `robot_data`, example-robot-data's share folder).
fn setup_of(name: &str, robot_data: &Path) -> Result<std::sync::Arc<SwingSetup>> {
    let arm = ARMS
        .iter()
        .find(|(n, _)| *n == name)
        .ok_or_else(|| Error::invalid("arm", format!("no arm {name}")))?
        .1;
    let mut config = SwingConfig::default();
    if let Some((urdf, end_link)) = arm {
        config.scene.urdf = robot_data.join(urdf);
        config.scene.end_link = end_link.into();
        let mut packages = PackagePaths::default();
        packages
            .0
            .insert("example-robot-data".into(), robot_data.to_path_buf());
        config.scene.package_paths = packages;
    }
    SwingSetup::load(config).map_err(|e| Error::environment(format!("the arm {name}"), e))
}

/// The swing whose instructions are counted (callgrind counts within this function alone: the
/// setup, whose demonstration generation swings too, is not).
#[inline(never)]
fn counted_swing(setup: &std::sync::Arc<SwingSetup>) -> Result<usize> {
    Ok(run_swing(setup, &setup.dmp.param_vector(), false)?
        .outcome
        .physics_steps)
}

/// The counted swing of arm `name`, run under callgrind by [`mujoco_arms`] (`bench mujoco-arms
/// --counted-swing NAME`).
pub fn counted(name: &str, robot_data: &Path) -> Result<()> {
    let setup = setup_of(name, robot_data)?;
    counted_swing(&setup)?;
    Ok(())
}

/// Measures every arm of [`ARMS`] (the real ones from `robot_data`, example-robot-data's share
/// folder) with MuJoCo run by `python`.
pub fn mujoco_arms(python: &str, robot_data: &Path, figures: &mut Figures) -> Result<()> {
    for (name, arm) in ARMS {
        let setup = setup_of(name, robot_data)?;
        let swing = vec![
            "bench".to_string(),
            "mujoco-arms".into(),
            "--robot-data".into(),
            robot_data.display().to_string(),
            "--counted-swing".into(),
            name.into(),
        ];
        let params = setup.dmp.param_vector();
        let recorded = run_swing(&setup, &params, true)?;
        let trace = recorded
            .trace
            .as_ref()
            .ok_or_else(|| Error::Internal("a recorded swing has no trace".into()))?;
        let outcome = run_swing(&setup, &params, false)?.outcome;
        let steps = outcome.physics_steps;
        let mut run = MujocoRun::of(python, &setup, trace, steps, 2, steps)?;
        run.bare = arm.is_some();
        let Some((ours, theirs)) = instructions(&run, &swing, "*counted_swing*")? else {
            return Err(Error::environment(
                "valgrind",
                "not on PATH: bench mujoco-arms counts instructions with callgrind",
            ));
        };
        let per_step = |n: f64| n / steps as f64;
        println!("  {name}:");
        figures.single(
            &format!("arms.{name}.joints"),
            "    driven joints",
            "joints",
            setup.dof() as f64,
        );
        figures.single(
            &format!("arms.{name}.steps"),
            "    physics steps of the swing",
            "steps",
            steps as f64,
        );
        figures.single(
            &format!("arms.{name}.limit_hits"),
            "    stops struck (times a joint ran into a position limit)",
            "hits",
            outcome.joint_limit_hits as f64,
        );
        figures.single(
            &format!("arms.{name}.nac_sim_step_instructions"),
            "    nac-sim: instructions per physics step",
            "instructions",
            per_step(ours),
        );
        figures.single(
            &format!("arms.{name}.mujoco_step_instructions"),
            "    MuJoCo: instructions per physics step",
            "instructions",
            per_step(theirs),
        );
        figures.single(
            &format!("arms.{name}.ratio"),
            "    nac-sim / MuJoCo",
            "×",
            ours / theirs,
        );
    }
    Ok(())
}
