//! The real eigenvalues of a square matrix polynomial P(x) = P0 + P1 x + … + Pd x^d (the
//! condition det Σ(x1) = 0 of (A1-15) and the back-substitution of x2), by linearisation: the
//! eigenvalues of a block companion matrix, computed by nalgebra.
//!
//! The leading matrix Pd may be singular (the degree of det P drops, or x = ∞ is a root: the
//! half-angle tangent of θ = π). So the variable is changed first by the Möbius map
//! x = t0 + 1/y, with t0 chosen where P(t0) is best conditioned: Q(y) = y^d P(t0 + 1/y) has the
//! leading matrix P(t0), invertible, and x = ∞ becomes y = 0.

use nalgebra::{Complex, DMatrix, Schur};

/// A real eigenvalue.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Root {
    /// A finite x.
    Finite(f64),
    /// x = ∞ (θ = π for a half-angle tangent).
    Infinite,
}

/// The shifts tried for t0.
const SHIFTS: [f64; 8] = [0.3819, -1.2917, 2.6931, -0.6180, 1.0731, -2.2114, 0.1577, -0.0913];

/// The eigenvalues of `m` (nalgebra's real Schur form), or `None` when `m` is not finite or the
/// QR iteration does not converge within 100 sweeps per row (nalgebra's `complex_eigenvalues`
/// iterates without bound, and never returns on some degenerate matrices).
pub(crate) fn eigenvalues(m: DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if m.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let n = m.nrows();
    let schur = Schur::try_new(m, f64::EPSILON, 100 * n.max(1))?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// σmin / σmax of `m`.
pub(crate) fn rcond(m: &DMatrix<f64>) -> f64 {
    let s = m.singular_values();
    let max = s.max();
    if max == 0.0 || !max.is_finite() { 0.0 } else { s.min() / max }
}

/// The real eigenvalues of Σ p[k] x^k (p[k] square, same size); empty when P is singular for
/// every x (det P ≡ 0). A pair with a small imaginary part (|Im y| ≤ 1e-6 (1 + |y|)) counts
/// as real: a double root splits so; the caller verifies every candidate.
pub(crate) fn real_eigenvalues(p: &[DMatrix<f64>]) -> Vec<Root> {
    let d = p.len() - 1;
    let n = p[0].nrows();
    let at = |t: f64| p.iter().rev().fold(DMatrix::<f64>::zeros(n, n), |acc, m| acc * t + m);
    let (t0, lead) =
        SHIFTS.iter().map(|&t| (t, at(t))).max_by(|a, b| rcond(&a.1).total_cmp(&rcond(&b.1))).expect("shifts");
    if rcond(&lead) < 1e-14 {
        return Vec::new();
    }
    // Q(y) = Σ_k Pk (t0 y + 1)^k y^(d−k): the coefficient of y^m
    let mut q = vec![DMatrix::<f64>::zeros(n, n); d + 1];
    for (k, pk) in p.iter().enumerate() {
        let mut binomial = 1.0;
        for j in 0..=k {
            q[j + d - k] += pk * (binomial * t0.powi(j as i32));
            binomial = binomial * (k - j) as f64 / (j + 1) as f64;
        }
    }
    let lu = lead.lu();
    let mut c = DMatrix::<f64>::zeros(n * d, n * d);
    for (m, qm) in q.iter().enumerate().take(d) {
        let a = lu.solve(qm).unwrap_or_else(|| DMatrix::zeros(n, n));
        // the first block row holds −A_{d−1} … −A_0
        c.view_mut((0, (d - 1 - m) * n), (n, n)).copy_from(&(-a));
    }
    for k in 0..d.saturating_sub(1) {
        c.view_mut(((k + 1) * n, k * n), (n, n)).fill_with_identity();
    }
    let mut roots = Vec::new();
    for y in eigenvalues(c).unwrap_or_default() {
        if !y.re.is_finite() || y.im.abs() > 1e-6 * (1.0 + y.re.abs()) {
            continue;
        }
        roots.push(if y.re.abs() < 1e-14 { Root::Infinite } else { Root::Finite(t0 + 1.0 / y.re) });
    }
    roots
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag(v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(v))
    }

    #[test]
    fn a_diagonal_quadratic_has_the_roots_of_its_entries() {
        // (x − 1)(x − 2) and (x + 3)(x − 0.5) on the diagonal, plus a singular leading matrix
        // (x − 4, degree 1) and x = ∞ as the dropped degree
        let p0 = diag(&[2.0, -1.5, -4.0]);
        let p1 = diag(&[-3.0, 2.5, 1.0]);
        let p2 = diag(&[1.0, 1.0, 0.0]);
        let roots = real_eigenvalues(&[p0, p1, p2]);
        let mut finite: Vec<f64> =
            roots.iter().filter_map(|r| if let Root::Finite(x) = r { Some(*x) } else { None }).collect();
        finite.sort_by(f64::total_cmp);
        let want = [-3.0, 0.5, 1.0, 2.0, 4.0];
        assert_eq!(finite.len(), want.len(), "{roots:?}");
        for (x, w) in finite.iter().zip(want) {
            assert!((x - w).abs() < 1e-9, "{x} vs {w}");
        }
        assert!(roots.iter().any(|r| *r == Root::Infinite || matches!(r, Root::Finite(x) if x.abs() > 1e12)));
    }
}
