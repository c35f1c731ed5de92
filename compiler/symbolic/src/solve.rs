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

/// How the system is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolveMethod {
    /// Gaussian elimination with partial pivoting (row swaps to the largest |pivot|). Fails
    /// when a pivot is exactly zero (or not a number): the matrix is singular.
    Lu,
    /// A = L·Lᵀ, for a symmetric positive definite A (only its lower triangle is read). Fails
    /// when a diagonal of the factor would be the square root of a number ≤ 0 (or NaN): A is
    /// not positive definite.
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
}
