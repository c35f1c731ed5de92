//! The general method of Raghavan and Roth (2.3.7, Appendix 1, 5.5.4): the inverse geometric
//! model of any chain of six joints, symbolically up to a chosen stop point ([`general_listing`],
//! `--model rag`) or numerically, every real solution for up to ten poses ([`solve_numeric`],
//! `--model ragn`).
//!
//! - [`chain`]: the chain in numbers, U0 = G1 J1(q1) … G6 J6(q6), and the Gauss–Newton polish.
//! - [`equations`]: the 14 equations (A1-3) and A X1 = B Y (A1-4) of a starting equation
//!   (A1-16a–f).
//! - [`pep`]: the real eigenvalues of a matrix polynomial (det Σ(x1) = 0, (A1-15)).
//! - [`numeric`]: `ragn`.
//! - [`symbolic`]: `rag`.

pub mod chain;
pub mod equations;
pub mod numeric;
pub mod pep;
pub mod symbolic;

pub use numeric::{MAX_POSES, Matrices, REPRODUCED, matrices, solve_numeric};
pub use symbolic::{Stop, general_listing};

use super::{Problem, Refusal};

/// Whether the general method applies to `problem`: six unknowns, every element of U0 to
/// satisfy.
pub fn applies(problem: &Problem) -> Result<(), Refusal> {
    if problem.unknowns.len() != 6 {
        return Err(Refusal {
            obstacle: format!("{} unknowns, the general method takes 6", problem.unknowns.len()),
            hint: Some("Paul's method solves chains with fewer joints: `--model pau`".to_string()),
        });
    }
    if problem.satisfy != super::Elements::ALL {
        return Err(Refusal {
            obstacle: format!("the general method satisfies the whole pose, not only {}", problem.satisfy),
            hint: Some("leave out `--satisfy`, or use `--model pau`".to_string()),
        });
    }
    Ok(())
}

/// The starting equation used (A1-16): the index of the first variable, 0 for (A1-16d), else
/// the first whose fourth joint is revolute (a prismatic fourth joint moves a and P of (A1-1)).
pub(crate) fn starting_equation(problem: &Problem) -> Option<usize> {
    let n = problem.unknowns.len();
    (0..n).find(|&k| !problem.unknowns[(k + 3) % n].prismatic)
}
