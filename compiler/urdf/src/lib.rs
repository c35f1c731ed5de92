//! URDF robot descriptions (ROS's Unified Robot Description Format).
//!
//! - [`model`]: the description as read, plain data with the line and column of each element.
//! - [`import`]: a [`model::Urdf`] as `.symo` text. Invariants: the `.symo`'s joint variable of
//!   every moving URDF joint is the URDF joint position (zj along the URDF axis, same sign, the
//!   zero in θ or r); every kept URDF link is a `frame` of its (sanitised) name whose pose is the
//!   URDF link's; frames are re-chosen as the SYMORO+ guide 1.3–1.4 prescribe and a URDF link
//!   frame that already satisfies them is kept exactly; the only approximations are the
//!   snapping of angles within 1e-10 rad of a multiple of π/2 and of lengths within 1e-12 m of
//!   0; import never panics on a model that the reader accepts.

pub mod import;
pub mod model;

pub use import::{ImportOptions, Imported, import};
