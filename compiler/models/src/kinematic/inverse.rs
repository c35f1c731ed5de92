//! The inverse of a Jacobian matrix (guide 2.9.1–2.9.2, 2.9.4, 5.6.3).
//!
//! The matrix is the (sub)matrix of J = iJr,j (the "J" of L*J, 5.6.1; see
//! [`crate::kinematic::determinant`]), rows `remove_rows` and columns `remove_cols` (1-based)
//! removed; it must be square (5.6.3). With Ẋ = L·J·q̇ (2.23), q̇ = J⁻¹·L⁻¹·Ẋ (2.43), and
//! L⁻¹ = [I3, iL̂j,r; 03, I3].
//!
//! Routes ([`inverse_kind`]):
//!
//! - [`InverseKind::Symbolic`]: at most 3×3, J⁻¹ = adj(J)/det J by cofactors;
//! - [`InverseKind::BlockTriangular`]: J = [A 0; B C] (2.46) with A, C square and themselves
//!   invertible symbolically (recursively), J⁻¹ = [A⁻¹ 0; −C⁻¹BA⁻¹ C⁻¹] (2.47); the upper form
//!   [A B; 0 C] gives [A⁻¹ −A⁻¹BC⁻¹; 0 C⁻¹]. The RX-90's 3J6,4 is of this form (spherical
//!   wrist, 2.9.2);
//! - [`InverseKind::Numeric`]: anything else. As the guide advises (5.6.3: "it is more
//!   efficient in this case to calculate the numerical value of the Jacobian matrix, and then
//!   invert it numerically"), the listing computes the matrix, `JJrs` (the row and column
//!   numbers of iJr,j, 1-based), and ends with a generated numeric LU solve
//!   ([`crate::LinearSolve`], B = identity) whose X are the outputs `JIrs`: the generated
//!   code inverts the matrix itself. A non-square matrix has no inverse: the model then outputs
//!   `JJrs` only.
//!
//! # Names
//!
//! The guide names no element ("robot-name.inv"); following its `TiTjrs` pattern the element
//! (r, s) of J⁻¹ is `JIrs` (1-based within the inverse, which is columns × rows of the kept
//! submatrix: row r of J⁻¹ is the rth kept joint).

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph};

use crate::geometric::{FrameId, sin_cos_name};
use crate::kinematic::determinant::{laplace, mat_mul, submatrix};
use crate::kinematic::jacobian::{jacobian_matrix, named};
use crate::listing::{LinearSolve, ModelListing, Rhs, SolveMethod, optimized_listing};
use crate::lower::SymbolMap;
use crate::options::ModelOptions;

/// How the inverse is obtained.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InverseKind {
    /// ≤ 3×3: the adjugate over the determinant.
    Symbolic,
    /// Block-triangular (2.46), inverted by (2.47).
    BlockTriangular,
    /// Neither: the listing computes the matrix and inverts it by a generated numeric LU
    /// solve (a non-square matrix: the matrix only).
    Numeric,
}

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|x| x.is_zero())
}

fn block(m: &[Vec<ExprId>], rows: std::ops::Range<usize>, cols: std::ops::Range<usize>) -> Vec<Vec<ExprId>> {
    m[rows].iter().map(|r| r[cols.clone()].to_vec()).collect()
}

/// The route for the square matrix `m`, and the split of a block-triangular one:
/// `(k, lower)`: the first k rows and columns are A, `lower` for [A 0; B C].
fn classify(g: &Graph, m: &[Vec<ExprId>]) -> (InverseKind, Option<(usize, bool)>) {
    let n = m.len();
    if n == 0 || m.iter().any(|r| r.len() != n) {
        return (InverseKind::Numeric, None);
    }
    if n <= 3 {
        return (InverseKind::Symbolic, None);
    }
    for k in 1..n {
        let top_right = (0..k).all(|r| (k..n).all(|c| is_zero(g, m[r][c])));
        let bottom_left = (k..n).all(|r| (0..k).all(|c| is_zero(g, m[r][c])));
        for (ok, lower) in [(top_right, true), (bottom_left, false)] {
            if ok
                && classify(g, &block(m, 0..k, 0..k)).0 != InverseKind::Numeric
                && classify(g, &block(m, k..n, k..n)).0 != InverseKind::Numeric
            {
                return (InverseKind::BlockTriangular, Some((k, lower)));
            }
        }
    }
    (InverseKind::Numeric, None)
}

/// The symbolic inverse of `m` when it has one of the symbolic routes.
pub fn symbolic_inverse(g: &mut Graph, m: &[Vec<ExprId>]) -> Option<Vec<Vec<ExprId>>> {
    let n = m.len();
    match classify(g, m) {
        (InverseKind::Numeric, _) => None,
        (InverseKind::Symbolic, _) => {
            let det = laplace(g, m);
            // inv[c][r] = (−1)^{r+c} minor(r, c) / det
            let inv = (0..n)
                .map(|c| {
                    (0..n)
                        .map(|r| {
                            let minor: Vec<Vec<ExprId>> = (0..n)
                                .filter(|&x| x != r)
                                .map(|x| (0..n).filter(|&y| y != c).map(|y| m[x][y]).collect())
                                .collect();
                            let mut cof = laplace(g, &minor);
                            if (r + c) % 2 == 1 {
                                cof = g.neg(cof);
                            }
                            g.div(cof, det)
                        })
                        .collect()
                })
                .collect();
            Some(inv)
        }
        (InverseKind::BlockTriangular, split) => {
            let (k, lower) = split?;
            let a = block(m, 0..k, 0..k);
            let c = block(m, k..n, k..n);
            let ai = symbolic_inverse(g, &a)?;
            let ci = symbolic_inverse(g, &c)?;
            let zero = g.int(0);
            let mut inv = vec![vec![zero; n]; n];
            // lower: −C⁻¹·B·A⁻¹ in the lower-left block; upper: −A⁻¹·B·C⁻¹ in the upper-right
            let off = if lower {
                let b = block(m, k..n, 0..k);
                let t = mat_mul(g, &ci, &b);
                mat_mul(g, &t, &ai)
            } else {
                let b = block(m, 0..k, k..n);
                let t = mat_mul(g, &ai, &b);
                mat_mul(g, &t, &ci)
            };
            for r in 0..k {
                for s in 0..k {
                    inv[r][s] = ai[r][s];
                }
            }
            for r in 0..n - k {
                for s in 0..n - k {
                    inv[k + r][k + s] = ci[r][s];
                }
            }
            for (r, row) in off.iter().enumerate() {
                for (s, &e) in row.iter().enumerate() {
                    let x = g.neg(e);
                    if lower {
                        inv[k + r][s] = x;
                    } else {
                        inv[r][k + s] = x;
                    }
                }
            }
            Some(inv)
        }
    }
}

/// The route [`inverse_model`] takes for this (sub)matrix of iJr,j.
#[allow(clippy::too_many_arguments)]
pub fn inverse_kind(
    robot: &Robot,
    r: FrameId,
    i: FrameId,
    j: FrameId,
    remove_rows: &[usize],
    remove_cols: &[usize],
    options: &ModelOptions,
) -> InverseKind {
    let mut g = Graph::new();
    let parts = jacobian_matrix(robot, &mut g, r, i, j, options);
    let m = submatrix(&parts.jj, remove_rows, remove_cols);
    classify(&g, &m).0
}

/// The `inv` model (5.6.3): `JIrs`, the elements of the inverse of the (sub)matrix of iJr,j,
/// through the optimizer with `Sj`, `Cj` for the sines and cosines. For
/// [`InverseKind::Numeric`] the assignments compute the elements `JJrs` of the matrix (all of
/// them: `select` does not narrow the solve) and the listing's [`crate::LinearSolve`] (LU,
/// B = identity) gives the `JIrs`; a non-square matrix gives the `JJrs` only (see the module
/// docs).
#[allow(clippy::too_many_arguments)]
pub fn inverse_model(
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
    let parts = jacobian_matrix(robot, &mut g, r, i, j, options);
    let m = submatrix(&parts.jj, remove_rows, remove_cols);
    let mut hook = |g: &Graph, e: ExprId| sin_cos_name(g, &symbols, e);
    if let Some(inv) = symbolic_inverse(&mut g, &m) {
        return optimized_listing(g, named(&inv, "JI"), select, &mut hook);
    }
    let rows: Vec<usize> = (1..=6).filter(|x| !remove_rows.contains(x)).collect();
    let cols: Vec<usize> = (1..=parts.columns.len()).filter(|x| !remove_cols.contains(x)).collect();
    let names: Vec<Vec<String>> = rows.iter().map(|rr| cols.iter().map(|cc| format!("JJ{rr}{cc}")).collect()).collect();
    let mut outputs = Vec::new();
    for (a, row) in names.iter().enumerate() {
        for (b, name) in row.iter().enumerate() {
            outputs.push((name.clone(), m[a][b]));
        }
    }
    if rows.len() != cols.len() || rows.is_empty() {
        return optimized_listing(g, outputs, select, &mut hook);
    }
    // X = J⁻¹: JIrs, r over the kept columns (joints), s over the kept rows
    let n = rows.len();
    let x: Vec<Vec<String>> = (1..=n).map(|r| (1..=n).map(|s| format!("JI{r}{s}")).collect()).collect();
    let mut listing = optimized_listing(g, outputs, &["*"], &mut hook);
    listing.solve =
        Some(LinearSolve { method: SolveMethod::Lu, a: names, b: Rhs::Identity, negate: false, x, then: None });
    listing
}
