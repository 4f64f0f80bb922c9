//! The physical world: the robot from URDF with its actuators, the T-ball scene in Rapier, the
//! bat–ball impact, strikes (with the link pairs not checked), and the ball's flight. Knows nothing of learning.

pub mod actuator;
pub mod convert;
pub mod flight;
pub mod ik;
pub mod impact;
pub mod mesh;
pub mod motion;
pub mod robot;
pub mod scene;
pub mod srdf;
pub mod strikes;
pub mod swing;
pub mod urdf;
