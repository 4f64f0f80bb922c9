//! Loading a swing setup from its configuration: the robot loaded once, its stance placed, the
//! demonstration read (or generated for an arm the default demonstration does not fit) and the
//! primitive fitted by imitation. Apart from the setup itself ([`crate::tasks::baseball::swing`]),
//! which the demonstration's generator ([`crate::tasks::baseball::demo`]) swings to refine it.

use std::sync::Arc;

use crate::dmp::{Demonstration, Dmp, fit_weights};
use crate::error::{Result, Within};
use crate::sim::loader::LoadedRobot;
use crate::tasks::baseball::swing::{SwingConfig, SwingSetup};
use crate::tasks::baseball::{demo, mount};

impl SwingSetup {
    /// Loads the robot (once), places its mount, reads the demonstration (or generates one for
    /// an arm the default demonstration does not fit) and fits the primitive by imitation.
    pub fn load(config: SwingConfig) -> Result<Arc<Self>> {
        config.validate()?;
        let robot = config.scene.load_robot().within("scene")?;
        let given = config.clone();
        let mut config = config;
        let joint_names = robot.model.actuated_joint_names();
        let (dmp, generated_demo) =
            primitive_for(&mut config, &robot, &joint_names).map_err(|e| robot.annotate(e))?;
        Self::build(given, config, robot, joint_names, dmp, generated_demo)
    }
}

/// The primitive of `robot` (actuated joints `joint_names`) fitted by imitation, and whether its
/// demonstration was generated: the configured demonstration at the stance searched for it, or,
/// for an arm the default demonstration does not fit, one generated for it with its stance
/// (`config.scene` is left as mounted).
fn primitive_for(
    config: &mut SwingConfig,
    robot: &LoadedRobot,
    joint_names: &[String],
) -> Result<(Dmp, bool)> {
    let demo_path = config.demonstration.clone();
    let demo = Demonstration::load(&demo_path)?;
    match demo.check_joints(joint_names, &demo_path) {
        Ok(()) => {
            config.scene = mount::stand(&config.scene, robot).within("scene")?;
            Ok((fit_weights(&demo, config.dmp.clone())?, false))
        }
        // The default demonstration is the shipped arm's: another arm gets one generated for it
        // (and the stance searched with it). A demonstration the user named must fit.
        Err(mismatch) if config.demonstration != SwingConfig::default().demonstration => {
            Err(mismatch)
        }
        Err(_) => {
            let (scene, generated) = demo::stand_and_generate(config, robot)?;
            config.scene = scene;
            Ok((fit_weights(&generated.demo, config.dmp.clone())?, true))
        }
    }
}
