//! Loads on the model (DESIGN §3.6). Ground motion: base accelerations read from
//! PEER NGA `.AT2` files or CSV, integrated to the kinematic motion of the ground.

pub mod ground_motion;

pub use ground_motion::{
    AccelerationRecord, AccelerationUnit, Axis, Baseline, GroundMotion, GroundMotionError,
    GroundMotionOptions,
};
