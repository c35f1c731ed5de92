//! URDF robot descriptions (ROS's Unified Robot Description Format).
//!
//! - [`model`]: the description as read, plain data with the line and column of each element.
//! - [`read()`]: URDF text → [`model::Urdf`] on roxmltree, with urdfdom's required attributes,
//!   defaults and rejections. Reading never panics; it reports every independent error of the
//!   file (not only the first), each once, in document order, with its line and column (columns
//!   count characters) and a fix hint where one exists; an error that follows from another is
//!   not reported. A xacro file gets one error that says to expand it first. On success the
//!   links and joints form one tree (unique names, one root, no cycle, each link the child of
//!   at most one joint), every number is finite, axes are unit vectors.

pub mod model;
mod read;

pub use read::read;
