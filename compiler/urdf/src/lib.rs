//! URDF robot descriptions (ROS's Unified Robot Description Format).
//!
//! - [`model`]: the description as read, plain data with the line and column of each element.
//! - [`export`]: the robot IR as URDF text (`robotc export urdf`). Invariants: every frame of the
//!   tree is a link named as the frame and a joint of the same name from its antecedent's link,
//!   whose origin is a(j)Tj at q = 0 (1.3) and whose axis is ±z of the frame, so the URDF joint
//!   position is the `.symo` joint variable; the output holds numbers only (a symbol without a
//!   value is an error that names it); what URDF cannot hold (closed loops, IA, stiffness,
//!   wrenches, the base's motion) is a warning, never silently dropped.
//! - [`import`]: a [`model::Urdf`] as `.symo` text. Invariants: the `.symo`'s joint variable of
//!   every moving URDF joint is the URDF joint position (zj along the URDF axis, same sign, the
//!   zero in θ or r); every kept URDF link is a `frame` of its (sanitised) name whose pose is the
//!   URDF link's; frames are re-chosen as the SYMORO+ guide 1.3–1.4 prescribe and a URDF link
//!   frame that already satisfies them is kept exactly; the only approximations are the
//!   snapping of angles within 1e-10 rad of a multiple of π/2 and of lengths within 1e-12 m of
//!   0; import never panics on a model that the reader accepts.
//! - [`read()`]: URDF text → [`model::Urdf`] on roxmltree, with urdfdom's required attributes,
//!   defaults and rejections. Reading never panics; it reports every independent error of the
//!   file (not only the first), each once, in document order, with its line and column (columns
//!   count characters) and a fix hint where one exists; an error that follows from another is
//!   not reported. A xacro file gets one error that says to expand it first. On success the
//!   links and joints form one tree (unique names, one root, no cycle, each link the child of
//!   at most one joint), every number is finite, axes are unit vectors.

pub mod export;
pub mod import;
pub mod model;
mod read;

pub use export::{ExportMessage, ExportOptions, Exported, export};
pub use import::{ImportOptions, Imported, import};
pub use read::read;
