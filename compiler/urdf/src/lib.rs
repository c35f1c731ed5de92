//! URDF robot descriptions (ROS's Unified Robot Description Format).
//!
//! - [`model`]: the description as read, plain data with the line and column of each element.

pub mod model;
