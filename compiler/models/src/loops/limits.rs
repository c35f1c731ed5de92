//! The limits of the iterative numeric routines of the loops (closure by damped Newton, the
//! restarts, the random closed configurations, the rank estimates by SVD), in one place.
//!
//! Every routine is bounded by an iteration count, so that its result does not depend on the
//! speed of the machine; [`TIME_BUDGET`] is only a last guard against a pathological system
//! that is slow to evaluate. A non-finite input (∞, NaN) is refused before any iteration: an
//! SVD never converges on it.

use std::time::{Duration, Instant};

use nalgebra::DMatrix;
use nalgebra::linalg::SVD;

/// Damped Newton iterations of one [`super::LoopSystem::solve`].
pub const MAX_NEWTON_ITERATIONS: usize = 100;

/// Damping increases (λ ← 10λ) tried in one Newton iteration before it gives up.
pub const MAX_DAMPING_TRIES: usize = 12;

/// Random draws of one [`super::LoopSystem::random_closed`].
pub const MAX_RANDOM_DRAWS: usize = 4;

/// Implicit-shift QR sweeps of one singular value decomposition (nalgebra's count, over all
/// the singular values): a matrix of the loops (6 rows a loop, one column a joint variable)
/// converges in a few per singular value.
pub const MAX_SVD_ITERATIONS: usize = 10_000;

/// The wall time of one call of an iterative routine of [`super::LoopSystem`] (a closure, its
/// restarts, a random closed configuration), counted from its start; past it, the routine stops
/// at its next iteration and returns what it reached (a failure to close). A last guard only:
/// the iteration caps above end each call long before on every robot of the tests, so results
/// do not depend on the machine's speed (a system used for a long identification run is not
/// limited as a whole).
pub const TIME_BUDGET: Duration = Duration::from_secs(10);

/// A deadline: [`TIME_BUDGET`] from its creation.
#[derive(Clone, Copy, Debug)]
pub struct Deadline(Instant);

impl Deadline {
    /// [`TIME_BUDGET`] from now.
    pub fn start() -> Deadline {
        Deadline(Instant::now() + TIME_BUDGET)
    }

    /// The budget is spent.
    pub fn passed(self) -> bool {
        Instant::now() >= self.0
    }
}

/// The singular value decomposition of `m`, bounded by [`MAX_SVD_ITERATIONS`]; `None` for a
/// matrix with a non-finite element (on which it would never converge) or one that does not
/// converge in the bound.
pub fn svd(m: DMatrix<f64>, compute_u: bool, compute_v: bool) -> Option<SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    if !m.iter().all(|x| x.is_finite()) {
        return None;
    }
    m.try_svd(compute_u, compute_v, 5.0 * f64::EPSILON, MAX_SVD_ITERATIONS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn svd_refuses_non_finite_input() {
        for bad in [f64::NAN, f64::INFINITY] {
            let m = DMatrix::from_row_slice(2, 2, &[1.0, bad, 0.0, 1.0]);
            assert!(svd(m, true, true).is_none());
        }
        let m = DMatrix::from_row_slice(2, 2, &[3.0, 0.0, 0.0, 2.0]);
        let s = svd(m, false, false).expect("a finite matrix converges");
        assert_eq!(s.singular_values.as_slice(), &[3.0, 2.0]);
    }
}
