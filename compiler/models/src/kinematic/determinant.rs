//! The determinant of a Jacobian matrix (guide 2.9.4, 5.6.2): the singularity conditions.
//!
//! The matrix is J = iJr,j of [`jacobian_matrix`] (the "J" of the guide's L*J, 5.6.1, which
//! SYMORO+ keeps in its `.Mjac` file for the determinant and the inverse), with the rows and
//! columns `remove_rows`, `remove_cols` (1-based: rows 1…6, columns 1…n) removed, as the window
//! of figure 5.8 allows. L is unimodular (det L = 1), so for the full square matrix
//! det(iJr,j) = det(iJr); for a submatrix of iJr itself take j = r (then L = I).
//!
//! - Square: det J by Laplace expansion along the rows, memoised over the minors (each set of
//!   columns of the remaining rows is expanded once), then factorised with
//!   [`robotc_symbolic::factor`] (the factors are the singularity conditions).
//! - Not square: the guide gives det(J·Jᵀ); for more rows than columns J·Jᵀ is singular, so the
//!   Gram matrix of the smaller size is used: det(J·Jᵀ) when rows < columns, det(Jᵀ·J) when
//!   rows > columns. Its determinant is factorised too.
//!
//! # Names
//!
//! The guide names no output ("robot-name.det"). `DET` is the determinant written as the
//! product of its factors, `DETF1 … DETFk` the factors themselves (each to the power 1;
//! a repeated factor appears once, its multiplicity is in `DET`), monomial factors first.

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Factored, Graph, factor};

use crate::geometric::{FrameId, sin_cos_name};
use crate::kinematic::jacobian::jacobian_matrix;
use crate::listing::{ModelListing, optimized_listing};
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

/// The rows and columns of `m` that are kept when `remove_rows`, `remove_cols` (1-based) are
/// removed.
pub fn submatrix(m: &[Vec<ExprId>], remove_rows: &[usize], remove_cols: &[usize]) -> Vec<Vec<ExprId>> {
    m.iter()
        .enumerate()
        .filter(|(r, _)| !remove_rows.contains(&(r + 1)))
        .map(|(_, row)| {
            row.iter().enumerate().filter(|(c, _)| !remove_cols.contains(&(c + 1))).map(|(_, &e)| e).collect()
        })
        .collect()
}

/// det of the square matrix `m` by Laplace expansion along the rows, memoised over the minors
/// (key: first row, set of columns); zero elements are skipped. Not expanded.
pub fn laplace(g: &mut Graph, m: &[Vec<ExprId>]) -> ExprId {
    let n = m.len();
    assert!(m.iter().all(|r| r.len() == n), "the determinant of a square matrix");
    assert!(n <= 64, "at most 64 columns");
    let mut memo: HashMap<(usize, u64), ExprId> = HashMap::new();
    let all = if n == 64 { u64::MAX } else { (1u64 << n) - 1 };
    minor(g, m, 0, all, &mut memo)
}

fn minor(g: &mut Graph, m: &[Vec<ExprId>], row: usize, cols: u64, memo: &mut HashMap<(usize, u64), ExprId>) -> ExprId {
    if row == m.len() {
        return g.int(1);
    }
    if let Some(&e) = memo.get(&(row, cols)) {
        return e;
    }
    let mut terms = Vec::new();
    let mut pos = 0;
    for c in 0..m.len() {
        if cols & (1 << c) == 0 {
            continue;
        }
        let a = m[row][c];
        if !g.as_num(a).is_some_and(|x| x.is_zero()) {
            let sub = minor(g, m, row + 1, cols & !(1 << c), memo);
            let t = g.mul2(a, sub);
            terms.push(if pos % 2 == 0 { t } else { g.neg(t) });
        }
        pos += 1;
    }
    let e = g.add(&terms);
    memo.insert((row, cols), e);
    e
}

/// `a · b` (plain sums of products).
pub fn mat_mul(g: &mut Graph, a: &[Vec<ExprId>], b: &[Vec<ExprId>]) -> Vec<Vec<ExprId>> {
    let inner = b.len();
    let cols = b.first().map_or(0, |r| r.len());
    a.iter()
        .map(|row| {
            (0..cols)
                .map(|c| {
                    let ts: Vec<ExprId> = (0..inner).map(|k| g.mul2(row[k], b[k][c])).collect();
                    g.add(&ts)
                })
                .collect()
        })
        .collect()
}

/// The transpose.
pub fn transpose(m: &[Vec<ExprId>]) -> Vec<Vec<ExprId>> {
    let cols = m.first().map_or(0, |r| r.len());
    (0..cols).map(|c| m.iter().map(|r| r[c]).collect()).collect()
}

/// The matrix whose determinant is taken: the submatrix itself when square, else its Gram
/// matrix of the smaller size (J·Jᵀ when rows < columns, Jᵀ·J otherwise).
pub fn determinant_matrix(g: &mut Graph, m: &[Vec<ExprId>]) -> Vec<Vec<ExprId>> {
    let (rows, cols) = (m.len(), m.first().map_or(0, |r| r.len()));
    if rows == cols {
        m.to_vec()
    } else if rows < cols {
        let t = transpose(m);
        mat_mul(g, m, &t)
    } else {
        let t = transpose(m);
        mat_mul(g, &t, m)
    }
}

/// The determinant of the (sub)matrix of iJr,j and its factorisation (see the module docs).
#[allow(clippy::too_many_arguments)]
pub fn jacobian_determinant(
    robot: &Robot,
    g: &mut Graph,
    (r, i, j): (FrameId, FrameId, FrameId),
    remove_rows: &[usize],
    remove_cols: &[usize],
    options: &ModelOptions,
) -> (ExprId, Factored) {
    let parts = jacobian_matrix(robot, g, r, i, j, options);
    let m = submatrix(&parts.jj, remove_rows, remove_cols);
    let m = determinant_matrix(g, &m);
    let det = laplace(g, &m);
    let f = factor(g, det);
    (det, f)
}

/// The `det` model (5.6.2): `DET` = the factored determinant, `DETF1 … DETFk` its factors,
/// through the optimizer with `Sj`, `Cj` (`S23` …) for the sines and cosines.
#[allow(clippy::too_many_arguments)]
pub fn determinant_model(
    robot: &Robot,
    r: FrameId,
    i: FrameId,
    j: FrameId,
    remove_rows: &[usize],
    remove_cols: &[usize],
    select: &[&str],
    options: &ModelOptions,
) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let (_, f) = jacobian_determinant(robot, &mut g, (r, i, j), remove_rows, remove_cols, options);
    let det = f.to_expr(&mut g);
    let mut outputs = vec![("DET".to_string(), det)];
    for (k, &(e, _)) in f.factors.iter().enumerate() {
        outputs.push((format!("DETF{}", k + 1), e));
    }
    let mut hook = |g: &Graph, e: ExprId| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}
