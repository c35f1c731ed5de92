//! A numeric linear solve in a listing: A·X = B (or −B), where the entries of A and B are
//! variables of the listing, solved by the generated code itself (LU with partial pivoting, or
//! Cholesky for a symmetric positive definite A) instead of symbolically.
//!
//! The solve ends the listing (X are the model's outputs), or, with [`LinearSolve::then`], is in
//! its middle: assignments after it read the entries of X through the graph's symbols of the
//! same names (kind `INTERMEDIATE`) and compute the outputs, as when a result of the solve feeds
//! a recursion (the operational-space control law: q̈ = J⁻¹ y, then Newton–Euler with q̈).
//!
//! This is plain data: the model generators (`robotc_models`) build it, `ModelListing::run`
//! evaluates it, and every emitter of `robotc_codegen` prints it after the assignments that
//! compute A and B.

use std::fmt;

use crate::OpCount;

/// The singularity rule of every numeric solve, the evaluator's ([`solve_f64`]) and the
/// generated code's, stated once:
///
/// > the solve of the n×n matrix A is singular when a pivot p (LU: the k-th diagonal of U after
/// > the row swap, in absolute value; Cholesky: the number whose square root is the k-th
/// > diagonal of L, signed) is not greater than the tolerance n·ε·‖A‖∞ (ε the f64 machine
/// > epsilon, ‖A‖∞ the largest row sum of |aij|, of the symmetric A for Cholesky), or is not a
/// > number.
///
/// Why: LU with partial pivoting computes the exact factors of a matrix A + E with
/// ‖E‖∞ ≲ n·ε·‖A‖∞ (times the growth factor, small in practice; Higham, *Accuracy and
/// Stability of Numerical Algorithms*, 9.3). A pivot below that bound is within the rounding of a
/// zero pivot: some matrix as close to A as A's own rounding is singular, and the X computed from
/// that pivot (entries near 1/(n·ε) ≈ 10¹⁵) has no correct digit. The same bound on the Cholesky
/// pivot (which is the LU pivot of A without row swaps) says that A is not positive definite to
/// working precision. The tolerance is relative, so a scaled matrix (units) is judged alike; a
/// zero matrix, NaN or infinity is singular (`!(|p| > tol)`).
pub const SINGULARITY_RULE: &str = "singular when a pivot p has |p| <= n*eps*||A||inf (Cholesky: p <= n*eps*||A||inf), ||A||inf the largest row sum of |aij|, or p is NaN";

/// The condition number κ₁(A) = ‖A‖₁·‖A⁻¹‖₁ above which the evaluator warns that the solve is
/// ill-conditioned (while not singular by [`singular_pivot`]): 1/√ε ≈ 6.7·10⁷. X's relative error
/// is bounded by about κ·ε, so above it more than half of the 16 significant digits of X may be
/// wrong.
pub fn ill_conditioned() -> f64 {
    1.0 / f64::EPSILON.sqrt()
}

/// The tolerance of [`singular_pivot`] for an n×n matrix of norm ‖A‖∞ = `norm_inf`:
/// n·ε·‖A‖∞.
pub fn pivot_tolerance(n: usize, norm_inf: f64) -> f64 {
    n as f64 * f64::EPSILON * norm_inf
}

/// Whether `pivot` of `method` is singular for `tolerance` ([`pivot_tolerance`]): LU
/// `!(|pivot| > tolerance)`, Cholesky `!(pivot > tolerance)` (a negative pivot: not positive
/// definite); a NaN pivot or tolerance is singular, as the generated `!(p > tol)` (see
/// [`SINGULARITY_RULE`]).
pub fn singular_pivot(method: SolveMethod, pivot: f64, tolerance: f64) -> bool {
    match method {
        SolveMethod::Lu => pivot.abs() <= tolerance || pivot.is_nan() || tolerance.is_nan(),
        SolveMethod::Cholesky => pivot <= tolerance || pivot.is_nan() || tolerance.is_nan(),
    }
}

/// ‖A‖∞ of the n×n row-major `a`: the largest row sum of |aij| (the symmetric matrix of its
/// lower triangle when `lower` is set, as Cholesky reads it).
pub fn norm_inf(n: usize, a: &[f64], lower: bool) -> f64 {
    let at = |i: usize, j: usize| if lower && j > i { a[j * n + i] } else { a[i * n + j] };
    (0..n).map(|i| (0..n).map(|j| at(i, j).abs()).sum::<f64>()).fold(0.0, f64::max)
}

/// A singular pivot met by [`solve_f64`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Singular {
    /// The step (0-based column) of the factorisation.
    pub step: usize,
    /// The pivot.
    pub pivot: f64,
    /// The tolerance it was compared with.
    pub tolerance: f64,
}

/// Solves a·x = b (a n×n, b n×m, row-major) with the loops the generated C, Rust, Python and
/// Fortran run, so that the evaluator meets the same pivots and the same [rule](SINGULARITY_RULE):
/// LU with partial pivoting, or Cholesky on the lower triangle of `a`. Returns x (n×m,
/// row-major) or the first singular pivot.
pub fn solve_f64(method: SolveMethod, n: usize, m: usize, a: &[f64], b: &[f64]) -> Result<Vec<f64>, Singular> {
    let (mut a, mut b) = (a.to_vec(), b.to_vec());
    let tolerance = pivot_tolerance(n, norm_inf(n, &a, method == SolveMethod::Cholesky));
    let mut x = vec![0.0; n * m];
    match method {
        SolveMethod::Lu => {
            for k in 0..n {
                let p = (k..n).fold(k, |p, i| if a[i * n + k].abs() > a[p * n + k].abs() { i } else { p });
                let pivot = a[p * n + k];
                if singular_pivot(method, pivot, tolerance) {
                    return Err(Singular { step: k, pivot, tolerance });
                }
                for j in 0..n {
                    a.swap(k * n + j, p * n + j);
                }
                for j in 0..m {
                    b.swap(k * m + j, p * m + j);
                }
                for i in k + 1..n {
                    let f = a[i * n + k] / a[k * n + k];
                    for j in k + 1..n {
                        a[i * n + j] -= f * a[k * n + j];
                    }
                    for j in 0..m {
                        b[i * m + j] -= f * b[k * m + j];
                    }
                }
            }
            for i in (0..n).rev() {
                for j in 0..m {
                    let s = (i + 1..n).fold(b[i * m + j], |s, c| s - a[i * n + c] * x[c * m + j]);
                    x[i * m + j] = s / a[i * n + i];
                }
            }
        }
        SolveMethod::Cholesky => {
            for j in 0..n {
                let pivot = (0..j).fold(a[j * n + j], |s, k| s - a[j * n + k] * a[j * n + k]);
                if singular_pivot(method, pivot, tolerance) {
                    return Err(Singular { step: j, pivot, tolerance });
                }
                a[j * n + j] = pivot.sqrt();
                for i in j + 1..n {
                    let t = (0..j).fold(a[i * n + j], |t, k| t - a[i * n + k] * a[j * n + k]);
                    a[i * n + j] = t / a[j * n + j];
                }
            }
            for j in 0..m {
                for i in 0..n {
                    let s = (0..i).fold(b[i * m + j], |s, k| s - a[i * n + k] * b[k * m + j]);
                    b[i * m + j] = s / a[i * n + i];
                }
                for i in (0..n).rev() {
                    let s = (i + 1..n).fold(b[i * m + j], |s, k| s - a[k * n + i] * x[k * m + j]);
                    x[i * m + j] = s / a[i * n + i];
                }
            }
        }
    }
    Ok(x)
}

/// How the system is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolveMethod {
    /// Gaussian elimination with partial pivoting (row swaps to the largest |pivot|). Fails
    /// when a pivot is singular by [the rule](singular_pivot): the matrix is singular to
    /// working precision.
    Lu,
    /// A = L·Lᵀ, for a symmetric positive definite A (only its lower triangle is read). Fails
    /// when the number whose square root would be a diagonal of the factor (the pivot) is
    /// singular by [the rule](singular_pivot): A is not positive definite to working precision.
    Cholesky,
}

impl SolveMethod {
    /// `"lu"` or `"cholesky"` (the JSON spelling).
    pub fn key(self) -> &'static str {
        match self {
            SolveMethod::Lu => "lu",
            SolveMethod::Cholesky => "cholesky",
        }
    }

    /// A short human description.
    pub fn describe(self) -> &'static str {
        match self {
            SolveMethod::Lu => "LU with partial pivoting",
            SolveMethod::Cholesky => "Cholesky (A symmetric positive definite)",
        }
    }
}

/// The right-hand side B.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Rhs {
    /// The n×n identity: X = A⁻¹.
    Identity,
    /// An n×m matrix of variable names (row-major).
    Matrix(Vec<Vec<String>>),
}

/// A·X = ±B, solved numerically after the assignments of a listing that compute A and B.
///
/// `a` and `b` name variables the listing assigns (its intermediates, or the assignments in
/// the output position, which then are the inputs of the solve rather than results); `x`
/// names the results, row-major: the model's outputs, or with [`then`](LinearSolve::then)
/// the symbols that the assignments after the solve read.
///
/// The listing's assignments are, in order: its intermediates, the solve's inputs (the
/// assignments in the output position), then with `then` the intermediates after the solve
/// and the outputs ([`Then`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LinearSolve {
    /// The method.
    pub method: SolveMethod,
    /// A, n×n.
    pub a: Vec<Vec<String>>,
    /// B, n×m.
    pub b: Rhs,
    /// Whether the right-hand side is −B (X = −A⁻¹B).
    pub negate: bool,
    /// X, n×m: the output names, or with `then`, the names of the symbols that the
    /// assignments after the solve read.
    pub x: Vec<Vec<String>>,
    /// The assignments after the solve, if any (`None`: the solve ends the listing).
    pub then: Option<Then>,
}

/// The end of a listing whose solve is in its middle: after the solve come `intermediates`
/// intermediates, then one assignment per output, the last assignments of the listing; they
/// read X through the graph's symbols named as its entries.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Then {
    /// The number of intermediates after the solve.
    pub intermediates: usize,
    /// The model's outputs, the names of the listing's last assignments, in order.
    pub outputs: Vec<String>,
}

impl Then {
    /// The number of assignments after the solve.
    pub fn len(&self) -> usize {
        self.intermediates + self.outputs.len()
    }

    /// Whether nothing follows the solve.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Why a [`LinearSolve`] is malformed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShapeError(pub String);

impl fmt::Display for ShapeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "malformed linear solve: {}", self.0)
    }
}

impl std::error::Error for ShapeError {}

impl LinearSolve {
    /// The order n of A.
    pub fn n(&self) -> usize {
        self.a.len()
    }

    /// The number m of right-hand sides (columns of X).
    pub fn m(&self) -> usize {
        self.x.first().map_or(0, Vec::len)
    }

    /// The model's output names: X row-major, or with `then` its outputs.
    pub fn outputs(&self) -> Vec<String> {
        match &self.then {
            Some(t) => t.outputs.clone(),
            None => self.results(),
        }
    }

    /// The entries of X, row-major.
    pub fn results(&self) -> Vec<String> {
        self.x.iter().flatten().cloned().collect()
    }

    /// The number of assignments of the listing after the solve (0 when it ends the listing).
    pub fn after(&self) -> usize {
        self.then.as_ref().map_or(0, Then::len)
    }

    /// The variables the solve reads: A (row-major), then B; each once, in first-use order.
    pub fn inputs(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        let b: &[Vec<String>] = match &self.b {
            Rhs::Identity => &[],
            Rhs::Matrix(b) => b,
        };
        for name in self.a.iter().flatten().chain(b.iter().flatten()) {
            if !v.contains(name) {
                v.push(name.clone());
            }
        }
        v
    }

    /// Checks the shapes: A n×n with n ≥ 1, B and X n×m with m ≥ 1 (B = I: m = n), and that
    /// what follows the solve has an output.
    pub fn check(&self) -> Result<(), ShapeError> {
        let n = self.n();
        if n == 0 || self.a.iter().any(|r| r.len() != n) {
            return Err(ShapeError(format!("A must be square and non-empty ({} rows)", n)));
        }
        let m = self.m();
        if self.x.len() != n || m == 0 || self.x.iter().any(|r| r.len() != m) {
            return Err(ShapeError(format!("X must be {n}×m with m ≥ 1")));
        }
        match &self.b {
            Rhs::Identity if m != n => Err(ShapeError(format!("B = I needs X {n}×{n}, not {n}×{m}"))),
            Rhs::Matrix(b) if b.len() != n || b.iter().any(|r| r.len() != m) => {
                Err(ShapeError(format!("B must be {n}×{m} like X")))
            }
            _ if self.then.as_ref().is_some_and(|t| t.outputs.is_empty()) => {
                Err(ShapeError("the assignments after the solve must have an output".into()))
            }
            _ => Ok(()),
        }
    }

    /// The exact operation count of the loops the C, Rust, Python (`math`) and Fortran code
    /// run (also the textbook count of the library routines the other languages call):
    ///
    /// - LU: elimination n(n−1)/2 divisions and Σk (n−1−k)² = (n−1)n(2n−1)/6 multiply-subtracts
    ///   on A, m·n(n−1)/2 on B; back substitution m·n(n−1)/2 multiply-subtracts and n·m
    ///   divisions;
    /// - Cholesky: n square roots, n(n−1)/2 + n(n−1)(n−2)/6 multiply-subtracts and n(n−1)/2
    ///   divisions for L; the two triangular solves m·n(n−1) multiply-subtracts and 2·n·m
    ///   divisions.
    ///
    /// Pivot searches, row swaps and the sign changes of −B are not counted.
    pub fn ops(&self) -> OpCount {
        let (n, m) = (self.n() as u64, self.m() as u64);
        let tri = n * n.saturating_sub(1) / 2;
        let mut c = OpCount::default();
        match self.method {
            SolveMethod::Lu => {
                let sq = n.saturating_sub(1) * n * (2 * n).saturating_sub(1) / 6;
                c.add = sq + 2 * m * tri;
                c.mul = tri + sq + 2 * m * tri + n * m;
            }
            SolveMethod::Cholesky => {
                let cube = n * n.saturating_sub(1) * n.saturating_sub(2) / 6;
                c.add = tri + cube + 2 * m * tri;
                c.mul = tri + cube + tri + 2 * m * tri + 2 * n * m;
                c.sqrt = n;
            }
        }
        c
    }

    /// One line for listings: `plus a numeric LU solve (partial pivoting): 6×6, 6 right-hand
    /// sides (B = identity): 115 '+' or '-', 181 '*' or '/'`.
    pub fn summary(&self) -> String {
        let (n, m) = (self.n(), self.m());
        let method = match self.method {
            SolveMethod::Lu => "LU solve (partial pivoting)",
            SolveMethod::Cholesky => "Cholesky solve",
        };
        let sides = if m == 1 { "1 right-hand side".to_string() } else { format!("{m} right-hand sides") };
        let rhs = match (&self.b, self.negate) {
            (Rhs::Identity, false) => " (B = identity: the inverse)",
            (Rhs::Identity, true) => " (B = -identity)",
            (Rhs::Matrix(_), true) => " (right-hand side -B)",
            (Rhs::Matrix(_), false) => "",
        };
        let ops = self.ops();
        let sqrt = if ops.sqrt > 0 { format!(", {} sqrt", ops.sqrt) } else { String::new() };
        format!("plus a numeric {method}: {n}x{n}, {sides}{rhs}: {} '+' or '-', {} '*' or '/'{sqrt}", ops.add, ops.mul)
    }

    /// The equation in one line, `X = A^-1 * B` spelled with the first and last names:
    /// `[JI11 .. JI66] = [JJ11 .. JJ66]^-1 * I`.
    pub fn equation(&self) -> String {
        let span = |m: &[Vec<String>]| {
            let first = m.first().and_then(|r| r.first()).cloned().unwrap_or_default();
            let last = m.last().and_then(|r| r.last()).cloned().unwrap_or_default();
            format!("[{first} .. {last}]")
        };
        let b = match &self.b {
            Rhs::Identity => "I".to_string(),
            Rhs::Matrix(b) => span(b),
        };
        let sign = if self.negate { "-" } else { "" };
        format!("{} = {sign}{}^-1 * {b}", span(&self.x), span(&self.a))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(p: &str, n: usize, m: usize) -> Vec<Vec<String>> {
        (0..n).map(|r| (0..m).map(|c| format!("{p}{}{}", r + 1, c + 1)).collect()).collect()
    }

    #[test]
    fn shapes_and_counts() {
        let s = LinearSolve {
            method: SolveMethod::Lu,
            a: names("A", 3, 3),
            b: Rhs::Matrix(names("B", 3, 2)),
            negate: true,
            x: names("X", 3, 2),
            then: None,
        };
        s.check().unwrap();
        assert_eq!((s.n(), s.m()), (3, 2));
        // elimination on A: k=0: 2 div, 4 msub; k=1: 1 div, 1 msub; on B: (2+1)·2 msub;
        // back: (2+1+0)·2 msub, 6 div
        let c = s.ops();
        assert_eq!((c.add, c.mul), (5 + 6 + 6, 3 + 5 + 6 + 6 + 6));
        assert_eq!(s.inputs().len(), 15);
        assert_eq!(s.equation(), "[X11 .. X32] = -[A11 .. A33]^-1 * [B11 .. B32]");
        let bad = LinearSolve { b: Rhs::Identity, ..s.clone() };
        assert!(bad.check().is_err());
        // a solve in the middle: the outputs are those after it, X stays its results
        let then = Then { intermediates: 2, outputs: vec!["GAM1".into()] };
        let mid = LinearSolve { then: Some(then.clone()), ..s.clone() };
        mid.check().unwrap();
        assert_eq!((mid.outputs(), mid.results().len(), mid.after()), (vec!["GAM1".to_string()], 6, 3));
        let empty = LinearSolve { then: Some(Then { outputs: vec![], ..then }), ..s.clone() };
        assert!(empty.check().is_err());
        // Cholesky 3×3, one rhs: L: 3 sqrt, diagonal 0+1+2 msub, off-diagonal 0·2+1·1 msub,
        // 3 div; solves 2·3 msub, 6 div
        let c =
            LinearSolve { method: SolveMethod::Cholesky, b: Rhs::Matrix(names("B", 3, 1)), x: names("X", 3, 1), ..s }
                .ops();
        assert_eq!((c.add, c.mul, c.sqrt), (3 + 1 + 6, 3 + 1 + 3 + 6 + 6, 3));
    }

    /// A·x − b by plain products: the check of a solve that shares nothing with it.
    fn residual(n: usize, m: usize, a: &[f64], x: &[f64], b: &[f64]) -> f64 {
        let mut r: f64 = 0.0;
        for i in 0..n {
            for j in 0..m {
                let ax: f64 = (0..n).map(|k| a[i * n + k] * x[k * m + j]).sum();
                r = r.max((ax - b[i * m + j]).abs());
            }
        }
        r
    }

    #[test]
    fn the_singularity_rule_is_relative() {
        // regular, and the same scaled by 1e-20 (units must not matter): solved, residual ~ ε
        let a = [4.0, 1.0, 2.0, 1.0, 3.0, 0.5, 2.0, 0.5, 5.0];
        let b = [1.0, 2.0, 3.0];
        for scale in [1.0, 1e-20, 1e20] {
            let a: Vec<f64> = a.iter().map(|v| v * scale).collect();
            let b: Vec<f64> = b.iter().map(|v| v * scale).collect();
            for method in [SolveMethod::Lu, SolveMethod::Cholesky] {
                let x = solve_f64(method, 3, 1, &a, &b).unwrap();
                assert!(residual(3, 1, &a, &x, &b) < 1e-14 * scale, "{method:?} at scale {scale}");
            }
        }
        // rank 1 in exact arithmetic; in f64 the second pivot is a rounding error, not zero:
        // a zero-pivot test would solve it (into entries ~1e16), the rule does not
        let a = [0.1, 0.3, 0.3, 0.9];
        let e = solve_f64(SolveMethod::Lu, 2, 1, &a, &[1.0, 1.0]).unwrap_err();
        assert_eq!(e.step, 1);
        assert!(e.pivot != 0.0 && e.pivot.abs() <= e.tolerance, "{e:?}");
        assert_eq!(e.tolerance, 2.0 * f64::EPSILON * 1.2);
        let e = solve_f64(SolveMethod::Cholesky, 2, 1, &a, &[1.0, 1.0]).unwrap_err();
        assert!(e.pivot.abs() <= e.tolerance, "{e:?}");
        // not positive definite (a negative pivot), a zero matrix, NaN: singular
        assert!(solve_f64(SolveMethod::Cholesky, 2, 1, &[1.0, 2.0, 2.0, 1.0], &[1.0, 1.0]).is_err());
        assert!(solve_f64(SolveMethod::Lu, 2, 1, &[0.0; 4], &[1.0, 1.0]).is_err());
        assert!(solve_f64(SolveMethod::Lu, 2, 1, &[f64::NAN, 0.0, 0.0, 1.0], &[1.0, 1.0]).is_err());
        // the lower triangle only is read by Cholesky, also for the norm
        assert_eq!(norm_inf(2, &[1.0, 100.0, -2.0, 3.0], true), 5.0);
        assert_eq!(norm_inf(2, &[1.0, 100.0, -2.0, 3.0], false), 101.0);
    }
}
