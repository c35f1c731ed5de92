//! The robot IR, in the notation of the SYMORO+ guide (chapter 1 and section 5.4.1).
//!
//! This is what every model generator consumes. It is plain data: no spans, no files, no
//! salsa. Frames are numbered as the guide requires (`frames[j - 1].j == j`, a(j) < j for
//! the frames of the tree).
//!
//! - [`Robot::frames`] is the geometric table (j, a(j), μ, σ, γ, b, α, d, θ, r);
//!   Each frame carries its joint's [`JointLimits`] (SI, optional);
//! - [`Robot::links`] is the dynamic table (XX … M, IA, FV, FS) and the external wrenches;
//! - [`Robot::loops`] lists the cut joints k and closure frames k+B;
//! - [`Robot::gravity`] and [`Robot::base`] are the additional parameters.

mod expr;
mod number;
mod params;
pub mod physical;
mod robot;
pub mod table;

pub use expr::{Expr, Func};
pub use number::Number;
pub use params::param_values;
pub use robot::{Base, Frame, FrameRole, JointLimits, JointVar, Link, Loop, Param, Robot, Sigma, Structure};
