//! Closed loops (SYMORO+ guide 1.5, 2.2, 2.6–2.7, 5.5.7, 5.6.7, 5.6.8, Appendix 3).
//!
//! - [`constraints`]: the geometric constraint equations (2.4), k+BTj … iTk = I4, the `cgel`
//!   model ([`constraint_model`]);
//! - [`system`]: the same products evaluated numerically, and the loop-closure solver
//!   ([`close_loops`], damped Newton / Levenberg–Marquardt);
//! - [`explicit`]: explicit solutions of the constraint equations, where the loop allows one
//!   (affine relations such as the SR400's parallelogram, the angle sum of a planar loop):
//!   [`explicit_solution`], [`explicit_model`];
//! - [`kinematic`]: the kinematic constraint equations (2.36), Wa, Wp, Wac, Wpc, Wc (`ckel`,
//!   [`kinematic_constraints_model`]) and their resolution W = −Wp⁻¹Wa (2.39) (`ickel`,
//!   [`loop_resolution_model`]);
//! - [`checks`]: closure, compatibility and mobility checks ([`loop_diagnostics`]);
//! - [`limits`]: the iteration caps and the time budget of every iterative routine above, and
//!   the bounded SVD; a non-finite parameter is refused before any iteration (E0604).
//!
//! # Parameter values
//!
//! The numeric parts need a value for every constant. A parameter with a numeric value in the
//! spec takes it; any other (`param d3`) takes a *generic* value, a pseudo-random number of
//! [0.35, 1.35) derived from its name (the same in every run), so that what is checked holds
//! for almost every value of the symbolic parameters. [`close_loops`] accepts values for them
//! in its `active` map.

pub mod checks;
pub mod constraints;
pub mod explicit;
pub mod kinematic;
pub mod limits;
pub mod system;

pub use checks::{LoopProblem, loop_diagnostics, nominal_wp_rank};
pub use constraints::constraint_model;
pub use explicit::{explicit_model, explicit_solution};
pub use kinematic::{
    KinematicLayout, Resolution, element_name, kinematic_layout, numeric_resolution, symbolic_resolution,
};
pub use kinematic::{LoopResolutionRoute, kinematic_constraints_model, loop_resolution_model, loop_resolution_route};
pub use system::{ClosureError, LoopSystem, NonFinite, Rng, TOLERANCE, VarKind, close_loops, generic_value};
