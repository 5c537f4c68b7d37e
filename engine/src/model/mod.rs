//! The discrete model: blocks, interfaces and the springs on them.

pub mod blocks;

pub use blocks::{BlockInfo, BlockSet};
