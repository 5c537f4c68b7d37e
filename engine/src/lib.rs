//! `engine`: the numerical half of rubble.
//!
//! A reinforced-concrete frame is cut into rigid cuboid blocks tied by breakable
//! concrete and steel springs (Discrete Element Method). Data flows one way:
//! scene file -> `scene::Scene` -> [`model::Model`] -> `pipeline::Simulation`
//! -> [`record::Frame`] -> a [`record::FrameSink`] (HDF5 recorder or a live channel).

pub mod bench;
pub mod bond;
pub mod chart;
pub mod contact;
pub mod dynamics;
pub mod loads;
pub mod metrics;
pub mod model;
pub mod pipeline;
pub mod pushover;
pub mod record;
pub mod scene;
pub mod study;
pub mod sweep;
