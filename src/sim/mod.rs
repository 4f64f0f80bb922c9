//! The physical world, knowing nothing of learning: the robot read from URDF ([`urdf`], its
//! document read as urdfdom reads it [`urdf_document`], its meshes [`mesh`]) and compiled for a swing ([`model`]), loaded with its bat ([`loader`],
//! [`bat`], [`holding`], [`srdf`]); the Rapier multibody with its actuators ([`robot`], [`actuator`]); the
//! T-ball scene ([`scene`]) and one swing through it ([`swing`]) with the bat–ball impact
//! ([`impact`], [`motion`]), strikes ([`strikes`]) and the ball's flight ([`flight`]); inverse
//! kinematics ([`ik`]); typed indices into the robot's tables ([`ids`]); what was read, as data ([`inspect`]).

pub mod actuator;
pub mod bat;
pub mod convert;
pub mod flight;
pub mod gltf_mesh;
pub mod holding;
pub mod ids;
pub mod ik;
pub mod impact;
pub mod inspect;
pub mod loader;
pub mod mesh;
pub mod model;
pub mod motion;
pub mod robot;
pub mod scene;
pub mod second_hand;
pub mod srdf;
pub mod strikes;
pub mod swing;
pub mod turns;
pub mod urdf;
pub mod urdf_document;
