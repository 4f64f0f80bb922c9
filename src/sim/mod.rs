//! The physical world: the robot from URDF, the T-ball scene in Rapier, bat–ball contact and the
//! ball's flight. Knows nothing of learning.

pub mod convert;
pub mod flight;
pub mod robot;
pub mod scene;
pub mod swing;
pub mod urdf;
