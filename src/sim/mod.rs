//! The physical world: the robot from URDF with its actuators, the T-ball scene in Rapier, the
//! bat–ball impact, strikes, and the ball's flight. Knows nothing of learning.

pub mod actuator;
pub mod convert;
pub mod flight;
pub mod impact;
pub mod mesh;
pub mod motion;
pub mod robot;
pub mod scene;
pub mod strikes;
pub mod swing;
pub mod urdf;
