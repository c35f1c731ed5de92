//! The general method of Raghavan and Roth (2.3.7, Appendix 1, 5.5.4): the inverse geometric
//! model of any chain of six joints (6R, and with prismatic joints 5R1P, 4R2P, 3R3P …), with no
//! closed form needed. Symbolically up to a chosen stop point ([`general_listing`],
//! `--model rag`), or numerically: every real solution for up to ten poses ([`solve_numeric`],
//! `--model ragn`).
//!
//! # The steps
//! 1. The chain in screw form (module [`chain`]): U0 = G1 J1(q1) … G6 J6(q6), Gk = Fk(0)
//!    constant, Jk = Rz(qk) or Tz(qk). A starting equation (A1-16a–f) is a cyclic shift of it,
//!    h1 J1 … h6 J6 = t; (A1-16d) is the chain itself with t = U0.
//! 2. (A1-1): h1 J1 h2 J2 h3 J3 h4 J4 = t J6⁻¹ h6⁻¹ J5⁻¹ h5⁻¹. Its columns a (3) and P (4) do
//!    not read q4 when joint 4 is revolute. The 14 equations (A1-3): a, P, a·P, P·P, a×P,
//!    a(P·P) − 2P(a·P), left = right (module [`equations`]).
//! 3. (A1-4): A X1 = B Y with X1 = (S2S3, S2C3, C2S3, C2C3, S2, C2, S3, C3, 1) (A1-5),
//!    Y = (S5S6, S5C6, C5S6, C5C6, S5, C5, S6, C6) (A1-6); A (14×9) is A0 + AC C1 + AS S1, B
//!    (14×8) is constant (the constant of the right side goes into A's last column). For a
//!    prismatic joint, C → r and S → r² (Appendix 1). The coefficients are exact: each side is
//!    evaluated at three values of each variable (θ = 0, π/2, π; r = 0, 1, −1) and interpolated,
//!    then the form is checked at random points (a side that is not of this form makes the
//!    starting equation unusable).
//! 4. (A1-7): D X1 = 0 with D = N A, N the left null space of B (6×14 when B has full rank;
//!    symbolically, Y = B(R,C)⁻¹ A(R) for b = rank B rows R and columns C, a numeric solve).
//! 5. (A1-8)–(A1-9): the half-angle substitution Si = 2xi/(1 + xi²), Ci = (1 − xi²)/(1 + xi²)
//!    (for a prismatic joint xi = ri: already polynomial) gives E(x1) X2 = 0, E = E0 + E1 x1 +
//!    E2 x1², X2 = (x2²x3², x2²x3, x2², x2x3², x2x3, x2, x3², x3, 1).
//! 6. (A1-10)–(A1-14): with x2 E X3 = 0, Σ(x1) X = 0, Σ = [E 0; 0 E] (12×12).
//! 7. (A1-15): det Σ(x1) = 0. Numerically, its real roots are the real eigenvalues of the
//!    quadratic matrix polynomial Σ(x1), by the block companion linearisation (nalgebra's
//!    eigenvalues) after the Möbius change x1 = t0 + 1/y that makes the leading matrix
//!    invertible (and maps x1 = ∞, θ1 = π, to y = 0) (module [`pep`]). det Σ has degree 24 in x1;
//!    for a general 6R eight roots are ±i (the factor (1 + x1²)⁴) and 16 remain.
//! 8. Back-substitution, for each real x1: x2 from E(x1) X2 = 0 read as a quadratic polynomial
//!    eigenvalue problem in x2 on (x3², x3, 1) (6×3, projected on three random rows); x3 from
//!    the null vector of D(q1) X1(q2, ·) = K (1, C3, S3); Y by least squares from B Y = A X1, so
//!    θ5 = atan2(S5, C5), θ6 = atan2(S6, C6) (r5 = C5, r6 = C6 for prismatic joints); θ4 from
//!    (A1-1): h4 J4 = (h1 J1 h2 J2 h3 J3)⁻¹ t (h5 J5 h6 J6)⁻¹. When Y is not unique (B has
//!    dependent columns: a spherical wrist), θ4, θ5, θ6 of three revolute joints also come from
//!    the rotation of h4 Rz(θ4) h5 Rz(θ5) h6 Rz(θ6) = W: z·Q(θ5)z = z·W'z is linear in C5, S5
//!    (two roots), then θ4 and θ6.
//! 9. Every candidate is polished by Gauss–Newton steps on the 12 equations of the pose and
//!    kept only when [`Problem::u0_at`] reproduces the pose to [`REPRODUCED`] (1e-9);
//!    revolute values are wrapped into (−π, π] and solutions equal within
//!    [`SAME`](super::SAME) are reported once. A pose without any is answered with no solution
//!    and the reason (out of reach).
//!
//! # Reductions
//! When A has zero or dependent columns, Σ has dependent columns too and det Σ ≡ 0 (Appendix 1,
//! "Reducing the dimension of matrix Σ"). The columns are grouped (A1-17): A X1 = AR X1R,
//! X1R(i) = X1(i) + p X1(j) for A(:, j) = p A(:, i), zero columns dropped; the symbolic listing
//! gives X1R and AR (the dependencies are found at random values of the symbols and kept when
//! the same multiples hold at two more random points). Numerically, a Σ that is not a regular
//! 12×12 pencil (A or B with dependent columns, the robots with many zero parameters: RX-90,
//! PUMA 560, UR5, Stanford) is projected on random bases of its normal rank: the projected
//! pencil's eigenvalues hold every point where the rank of Σ drops (the spurious ones fail the
//! check of step 9); and the candidates of every usable starting equation (A1-16a–f) are merged,
//! so that what one equation misses another gives. When the first starting equation is regular
//! (a general 6R), it alone is used.
//!
//! # Starting equations
//! (A1-16d) first; a starting equation whose fourth joint is prismatic is not used (a and P of
//! (A1-1) would depend on it), nor one whose sides do not have the form of (A1-4).
//!
//! # What is refused, and why
//! - Not six unknowns, or only some vectors of U0 to satisfy: the method is for six joints
//!   and the whole pose ([`applies`]).
//! - `ragn`: a geometric parameter without a numeric value (the first error message of 5.5.4,
//!   naming every such symbol), a pose element that is not a number (the second), more than
//!   [`MAX_POSES`] poses.
//! - `rag` up to (A1-15): det Σ is a 12×12 determinant of quadratics in x1, too large to expand
//!   symbolically; the listing stops at (A1-13) and `ragn` finds the roots numerically.
//!
//! # Modules
//! - [`chain`]: the chain in numbers and the Gauss–Newton polish.
//! - [`equations`]: the 14 equations (A1-3) and A X1 = B Y (A1-4) of a starting equation.
//! - [`pep`]: the real eigenvalues of a matrix polynomial.
//! - [`family`]: one-parameter families and double roots among the solutions of `ragn`.
//! - [`numeric`], `ragn`.
//! - [`symbolic`], `rag`.

pub mod chain;
mod determinant;
pub mod equations;
pub mod family;
pub mod numeric;
pub mod pep;
pub mod polynomial;
pub mod reduced;
pub mod symbolic;

pub use numeric::{MAX_POSES, Matrices, REPRODUCED, matrices, solve_numeric};
pub use polynomial::{Characteristic, characteristic};
pub use reduced::Eighteen;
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
