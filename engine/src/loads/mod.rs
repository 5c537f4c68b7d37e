//! Loads on the model. Ground motion: base accelerations read from
//! PEER NGA `.AT2` files or column files, integrated to the kinematic motion of the
//! ground.

pub mod applied;
#[cfg(test)]
mod applied_tests;
mod at2;
mod columns;
pub mod correction;
#[cfg(test)]
mod correction_tests;
pub mod ground_motion;
pub mod record;
mod record_error;
#[cfg(test)]
mod record_tests;

pub use ground_motion::{
    AccelerationRecord, AccelerationUnit, Axis, Baseline, GroundMotion, GroundMotionError,
    GroundMotionOptions, RecordFormat, RecordInput,
};
