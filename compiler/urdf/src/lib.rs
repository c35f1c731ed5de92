//! URDF robot descriptions (ROS's Unified Robot Description Format).
//!
//! - [`model`]: the description as read, plain data with the line and column of each element.
//! - [`export`]: the robot IR as URDF text (`robotc export urdf`). Invariants: every frame of the
//!   tree is a link named as the frame and a joint of the same name from its antecedent's link,
//!   whose origin is a(j)Tj at q = 0 (1.3) and whose axis is ±z of the frame, so the URDF joint
//!   position is the `.symo` joint variable; the output holds numbers only (a symbol without a
//!   value is an error that names it); what URDF cannot hold (closed loops, IA, stiffness,
//!   wrenches, the base's motion) is a warning, never silently dropped.

pub mod export;
pub mod model;

pub use export::{ExportMessage, ExportOptions, Exported, export};
