//! Model generators over the robot IR ([`robotc_ir::Robot`]), built on the symbolic engine
//! ([`robotc_symbolic`]). One module per model, named as the SYMORO+ guide names it.
//!
//! - [`geometric`]: the direct geometric model (guide 1.3–1.6, 2.2, 5.5.1, 5.5.2, 5.5.5):
//!   elementary transforms (1.1)–(1.4), iTj between any two frames (1.9), the transformation
//!   matrix in expanded form (`trm`), the fast geometric model with intermediate matrices
//!   (`fgm`) and the U matrices of Paul's method (`mpi`).
//! - [`inverse_geometric`]: the inverse geometric models (guide 2.3, Appendix 1, 5.5.3, 5.5.4,
//!   5.5.6): Paul's method (`pau`), Pieper's (`pie`), the general method of Raghavan and Roth
//!   (`rag`, numeric `ragn`) and the automatic choice (`igm`), every solution of a pose.
//! - [`control`]: the generated controllers of 3.6.4: computed torque (3.121)–(3.124), the
//!   predictive law (3.125), gravity compensation and feed-forward torque, by the Newton–Euler
//!   algorithm with its inputs substituted, on the active joints of closed-loop robots; and
//!   the operational-space decoupling control (3.126)–(3.143).
//! - [`loops`]: closed loops (guide 1.5, 2.2, 2.6–2.7, 5.5.7, 5.6.7–5.6.8): the geometric
//!   constraint equations (`cgel`), the loop-closure solver, explicit solutions, the
//!   kinematic constraint equations (`ckel`) and their resolution (`ickel`), and the loop
//!   checks behind the E06xx / W06xx diagnostics.
//!
//! Shared by every model: [`ModelOptions`] (the user's choices, such as [`AngleSums`]),
//! [`SymbolMap`] and [`lower_expr`], which bring the IR's parameter
//! expressions into a [`robotc_symbolic::Graph`], and [`ModelListing`], the result of a model.

#![warn(missing_docs)]

pub mod control;
pub mod dynamic;
pub mod geometric;
pub mod identification;
pub mod inverse_geometric;
pub mod kinematic;
mod listing;
pub mod loops;
mod lower;
mod options;

pub use listing::{
    Condition, LinearSolve, ModelListing, Rhs, Run, SolveMethod, Then, singular_denominator, solve_numerically,
    substitute,
};
pub use lower::{SymbolMap, lower_expr};
pub use options::{AngleSums, ModelOptions};
