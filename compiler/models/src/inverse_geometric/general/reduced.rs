//! The reduced system of Appendix 1 ("Reducing the dimension of matrix Σ"), in numbers.
//!
//! D(θ1) X1 = 0 (A1-7), D = D0 + D1 C1 + D2 S1 (or 1, r1, r1² for a prismatic first joint), is
//! what the elimination of Y leaves. When the columns of D are dependent for every θ1, Σ has
//! dependent columns too and det Σ ≡ 0. The columns are grouped as (A1-17) groups those of A:
//! a basis of a independent columns is kept (the constant column of X1 first, then in the order
//! of (A1-5)), and each other column j, D(:, j) = Σb D(:, b) p(b, j), is added to the basis
//! elements of X1: X1R(b) = X1(b) + Σj p(b, j) X1(j), so that D X1 = DR X1R with DR the basis
//! columns of D. The dependencies are those of D, not only of A: D = N A (N the left null space
//! of B) can have more (a spherical wrist), and the guide's proportional columns are the case
//! of a single p. Since the grouped vector X1R keeps the constant 1 of X1 (it is a basis
//! column), X1R ≠ 0 at every solution.
//!
//! When a ≤ 6 (and D has at least a rows), E and Σ are not needed (A1-18): C(x1) X1R = 0 with
//! C the a×a matrix of a rows of DR (the others eliminated), C1, S1 replaced by their half-angle
//! forms and the whole multiplied by (1 + x1²): C(x1) = C0 + C1 x1 + C2 x1². det C(x1) = 0 gives
//! x1; then θ2 and θ3 follow from D(θ1) X1(θ2, θ3) = 0 (every pair: "multiple solutions may
//! be obtained in this step"; where several solutions share θ1, D(θ1) has rank 2 and the pairs
//! are the common roots of two equations, by their resultant), Y from B Y = A X1 (least
//! squares), θ5, θ6 from Y and θ4 from (A1-1). When B has dependent columns (a wrist at the end
//! of the starting equation), Y is not unique and this misses solutions; `ragn` (module
//! [`numeric`](super::numeric)) does not use this route.
//!
//! The rows kept are the first a that are independent at two values of θ1 (by elimination with
//! pivoting on the rows): "arbitrarily", as the guide says, but so that det C is not ≡ 0. The
//! roots of det C that the discarded rows do not satisfy give no X1R (the null vector of all of
//! DR(θ1) is checked) and so no solution.

use nalgebra::{DMatrix, DVector, Matrix4};

use super::super::solve::wrap;
use super::super::{Problem, Refusal, SAME};
use super::chain::{Chain, pose_matrix};
use super::equations::system;
use super::equations::{Loop, System, X1, basis, monomials};
use super::numeric::{REPRODUCED, e_of_d, fourth, left_null_space, rank, x1_of_x2};
use super::pep::{Root, real_eigenvalues};

/// The index in X1 (A1-5) of its constant element 1.
const CONSTANT: usize = 8;

/// Two values of θ1 (or r1) at which the rows and columns of D are judged.
const PROBES: [f64; 2] = [0.6180, -1.3097];

/// The grouping of (A1-17) of a matrix D(θ1) and, when a ≤ 6, the system of (A1-18).
#[derive(Clone, Debug)]
pub(crate) struct Reduced {
    /// The a columns of X1 kept (indices into (A1-5)), the constant column first.
    pub basis: Vec<usize>,
    /// X1R = R X1: R is a×9, R(b, basis[b]) = 1 and R(b, j) = p(b, j) for the grouped columns.
    pub grouping: DMatrix<f64>,
    /// DR0, DR1, DR2: the basis columns of D0, D1, D2 (m×a).
    pub dr: [DMatrix<f64>; 3],
}

/// The (A1-18) system: C(x1) = C0 + C1 x1 + C2 x1² (a×a), of a rows of DR.
#[derive(Clone, Debug)]
pub(crate) struct SquareSystem {
    /// The a rows of D kept.
    pub rows: Vec<usize>,
    /// C0, C1, C2.
    pub c: [DMatrix<f64>; 3],
}

impl Reduced {
    /// The grouping of the columns of D = (D0, D1, D2); `None` when its 9 columns are
    /// independent (no reduction).
    pub fn of(d: &[DMatrix<f64>; 3]) -> Option<Reduced> {
        let m = d[0].nrows();
        let stacked = DMatrix::from_fn(3 * m, 9, |r, c| d[r / m][(r % m, c)]);
        let scale = stacked.amax();
        if scale == 0.0 || rank(&stacked) == 9 {
            return None;
        }
        let columns = |cols: &[usize]| DMatrix::from_fn(3 * m, cols.len(), |r, c| stacked[(r, cols[c])]);
        let mut kept: Vec<usize> = Vec::new();
        for j in std::iter::once(CONSTANT).chain(0..CONSTANT) {
            let mut trial = kept.clone();
            trial.push(j);
            if stacked.column(j).amax() > 1e-12 * scale && rank(&columns(&trial)) == trial.len() {
                kept = trial;
            }
        }
        let a = kept.len();
        let base = columns(&kept);
        let svd = base.clone().svd(true, true);
        let mut grouping = DMatrix::zeros(a, 9);
        for (b, &j) in kept.iter().enumerate() {
            grouping[(b, j)] = 1.0;
        }
        for j in (0..9).filter(|j| !kept.contains(j)) {
            let column = stacked.column(j).into_owned();
            let p = svd.solve(&column, 1e-12).unwrap_or_else(|_| DVector::zeros(a));
            for b in 0..a {
                grouping[(b, j)] = p[b];
            }
        }
        let dr = std::array::from_fn(|i| DMatrix::from_fn(m, a, |r, c| d[i][(r, kept[c])]));
        Some(Reduced { basis: kept, grouping, dr })
    }

    /// The number a of independent columns.
    pub fn a(&self) -> usize {
        self.basis.len()
    }

    /// DR(q1).
    pub fn dr_at(&self, q1: f64, prismatic: bool) -> DMatrix<f64> {
        let w = basis(prismatic, q1);
        &self.dr[0] * w[0] + &self.dr[1] * w[1] + &self.dr[2] * w[2]
    }

    /// The system of (A1-18) when a ≤ 6 and a rows of DR are independent; `None` otherwise
    /// (then Σ must be computed, the guide's case a > 6).
    pub fn square(&self, prismatic: bool) -> Option<SquareSystem> {
        let a = self.a();
        if a > 6 || self.dr[0].nrows() < a {
            return None;
        }
        let at: Vec<DMatrix<f64>> = PROBES.iter().map(|&q| self.dr_at(q, prismatic)).collect();
        let rows = independent_rows(&at, a)?;
        let pick = |m: &DMatrix<f64>| DMatrix::from_fn(a, a, |r, c| m[(rows[r], c)]);
        let identity = DMatrix::identity(a, a);
        let c = e_of_d(&[pick(&self.dr[0]), pick(&self.dr[1]), pick(&self.dr[2])], &identity, prismatic);
        Some(SquareSystem { rows, c })
    }
}

/// `a` rows independent in every matrix of `at`, by elimination with row pivoting on the
/// first; `None` when there are not a of them.
fn independent_rows(at: &[DMatrix<f64>], a: usize) -> Option<Vec<usize>> {
    let mut rows: Vec<usize> = Vec::new();
    for r in 0..at[0].nrows() {
        let mut trial = rows.clone();
        trial.push(r);
        let full = at.iter().all(|m| {
            let sub = DMatrix::from_fn(trial.len(), m.ncols(), |i, c| m[(trial[i], c)]);
            rank(&sub) == trial.len()
        });
        if full {
            rows = trial;
        }
        if rows.len() == a {
            return Some(rows);
        }
    }
    None
}

/// θ = 2 atan x for a half-angle tangent (x = ∞: π), r = x for a length.
fn value_of_root(prismatic: bool, root: Root) -> Option<f64> {
    match (prismatic, root) {
        (false, Root::Finite(x)) => Some(2.0 * x.atan()),
        (false, Root::Infinite) => Some(std::f64::consts::PI),
        (true, Root::Finite(x)) => Some(x),
        (true, Root::Infinite) => None,
    }
}

/// The reduced system of a loop's (A1-4): D = N A, grouped; `None` when D has independent
/// columns or fewer than three rows.
pub(crate) fn reduced_of(s: &System) -> Option<([DMatrix<f64>; 3], Reduced)> {
    let n = left_null_space(&s.b);
    if n.nrows() < 3 {
        return None;
    }
    let d: [DMatrix<f64>; 3] = std::array::from_fn(|i| &n * &s.a[i]);
    let r = Reduced::of(&d)?;
    Some((d, r))
}

/// The candidates (in the loop's order) of the (A1-18) route: the real roots of det C(x1), then
/// θ2, θ3 from D(θ1) X1 = 0, Y from B Y = A X1 (B of full column rank), θ4 from (A1-1). `None`
/// when the route does not apply (no reduction, a > 6, or a prismatic fourth joint or later).
fn candidates(l: &Loop, s: &System) -> Option<Vec<Vec<f64>>> {
    let p = &l.prismatic;
    let (d, reduced) = reduced_of(s)?;
    let square = reduced.square(p[0])?;
    let b_svd = s.b.clone().svd(true, true);
    let mut out = Vec::new();
    for root in real_eigenvalues(&square.c) {
        let Some(q1) = value_of_root(p[0], root) else { continue };
        let w1 = basis(p[0], q1);
        let dq = &d[0] * w1[0] + &d[1] * w1[1] + &d[2] * w1[2];
        for (q2, q3) in second_and_third(&dq, (p[1], p[2])) {
            let x1 = DVector::from_vec(monomials(&X1, (p[1], p[2]), (q2, q3)));
            let Ok(y) = b_svd.solve(&(s.a_at(q1, p[0]) * x1), 1e-12) else { continue };
            let q5 = if p[4] { y[5] } else { y[4].atan2(y[5]) };
            let q6 = if p[5] { y[7] } else { y[6].atan2(y[7]) };
            let q4 = fourth(l, [q1, q2, q3], q5, q6);
            out.push(vec![q1, q2, q3, q4, q5, q6]);
        }
    }
    Some(out)
}

/// Every (q2, q3) with D X1(q2, q3) = 0 for D (m×9) at a known θ1: the half-angle form in x2
/// and x3, M(x2) (x3², x3, 1) = 0 with M quadratic in x2 (m×3) ([`second_roots`]); then q3
/// from the null vector of D X1(q2, ·) = K (1, C3, S3) (or (1, r3, r3²)).
fn second_and_third(d: &DMatrix<f64>, prismatic: (bool, bool)) -> Vec<(f64, f64)> {
    let m = d.nrows();
    let mut out = Vec::new();
    for root in second_roots(d, prismatic) {
        let Some(q2) = value_of_root(prismatic.0, root) else { continue };
        let b2 = basis(prismatic.0, q2);
        let mut k = DMatrix::zeros(m, 3);
        for (col, &(i, j)) in X1.iter().enumerate() {
            let mut c = k.column_mut(j);
            c += d.column(col) * b2[i];
        }
        let svd = k.svd(false, true);
        let vt = svd.v_t.expect("V");
        let smallest = (0..3).min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b])).expect("3");
        let z = vt.row(smallest);
        if z[0].abs() < 1e-12 {
            continue;
        }
        let q3 = if prismatic.1 { z[1] / z[0] } else { (z[2] * z[0].signum()).atan2(z[1] * z[0].signum()) };
        out.push((q2, q3));
    }
    out
}

/// The x2 of D X1(x2, x3) = 0 (x2 = tan(θ2/2) or r2), by the rank r of D: r ≥ 3, the quadratic
/// eigenproblem of three combinations of the rows, det (W M(x2)) = 0; r = 2 (several solutions
/// share θ1, the null space of D(θ1) has grown), two equations quadratic in x3: their
/// resultant, the determinant of the 4×4 Sylvester matrix, quadratic in x2; r ≤ 1: none (a
/// family, not isolated solutions).
fn second_roots(d: &DMatrix<f64>, prismatic: (bool, bool)) -> Vec<Root> {
    let m = d.nrows();
    let r = rank(d);
    if r < 2 {
        return Vec::new();
    }
    let combinations = r.min(3);
    let w = DMatrix::from_fn(combinations, m, |r, c| (((r * 31 + c * 17 + 5) % 23) as f64 / 11.0 - 1.0).sin());
    // row e of W D T: the coefficient of x2^(2−i) x3^(2−j) at column 3i + j
    let rows = &w * d * x1_of_x2(prismatic);
    if combinations == 3 {
        let blocks: Vec<DMatrix<f64>> = (0..3).rev().map(|k| rows.columns(3 * k, 3).into_owned()).collect();
        return real_eigenvalues(&blocks);
    }
    // Sylvester: [P0 P1 P2 0; 0 P0 P1 P2; Q0 Q1 Q2 0; 0 Q0 Q1 Q2] (t³, t², t, 1) with
    // P_j = Σ_i row(3i + j) x2^(2−i): the coefficient matrix of x2^k reads i = 2 − k
    let sylvester: Vec<DMatrix<f64>> = (0..3)
        .map(|k| {
            let i = 2 - k;
            let mut s = DMatrix::zeros(4, 4);
            for e in 0..2 {
                for shift in 0..2 {
                    for j in 0..3 {
                        s[(2 * e + shift, j + shift)] = rows[(e, 3 * i + j)];
                    }
                }
            }
            s
        })
        .collect();
    real_eigenvalues(&sylvester)
}

/// The system of (A1-18) of a problem at one pose: the first starting equation (A1-16d, e, f,
/// a, b, c) whose D(θ1) has at most six independent columns.
pub struct Eighteen {
    chain: Chain,
    target: Matrix4<f64>,
    l: Loop,
    s: System,
    reduced: Reduced,
    square: SquareSystem,
}

impl Eighteen {
    /// The (A1-18) system of `problem` at `pose`, `None` when no starting equation reaches it
    /// (the columns of D are independent, or more than six of them are).
    pub fn of(
        problem: &Problem,
        pose: &[[f64; 4]; 3],
        values: &dyn Fn(&str) -> Option<f64>,
    ) -> Result<Option<Eighteen>, Refusal> {
        super::applies(problem)?;
        let chain = Chain::of(problem, values)?;
        let target = pose_matrix(pose);
        for first in 0..chain.g.len() {
            let l = Loop::start(&chain, &target, first);
            let Ok(s) = system(&l) else { continue };
            let Some((_, reduced)) = reduced_of(&s) else { continue };
            let Some(square) = reduced.square(l.prismatic[0]) else { continue };
            return Ok(Some(Eighteen { chain, target, l, s, reduced, square }));
        }
        Ok(None)
    }

    /// a: the number of independent columns (the order of C).
    pub fn a(&self) -> usize {
        self.reduced.a()
    }

    /// The index in the problem's unknowns of the starting equation's first variable (0:
    /// (A1-16d)).
    pub fn first(&self) -> usize {
        self.l.order[0]
    }

    /// The elements of X1 kept in X1R (1-based, as (A1-5) numbers them), the constant first.
    pub fn basis(&self) -> Vec<usize> {
        self.reduced.basis.iter().map(|b| b + 1).collect()
    }

    /// |C(x1) X1R| / (|C(x1)| |X1R|) at the configuration `q` (in the problem's order): zero at
    /// a solution of the pose.
    pub fn residual(&self, q: &[f64]) -> f64 {
        let p = &self.l.prismatic;
        let at: Vec<f64> = self.l.order.iter().map(|&k| q[k]).collect();
        let x = if p[0] { at[0] } else { (at[0] / 2.0).tan() };
        let c = &self.square.c[0] + &self.square.c[1] * x + &self.square.c[2] * (x * x);
        let x1r = &self.reduced.grouping * DVector::from_vec(monomials(&X1, (p[1], p[2]), (at[1], at[2])));
        (&c * &x1r).amax() / (c.amax() * x1r.amax()).max(f64::MIN_POSITIVE)
    }

    /// The candidates of the (A1-18) route in the problem's order, before any polish.
    pub fn candidates(&self) -> Vec<Vec<f64>> {
        candidates(&self.l, &self.s)
            .unwrap_or_default()
            .into_iter()
            .map(|q| {
                let mut v = vec![0.0; q.len()];
                for (i, &k) in self.l.order.iter().enumerate() {
                    v[k] = q[i];
                }
                v
            })
            .collect()
    }

    /// The distinct candidates that reproduce the pose to [`REPRODUCED`] after the Gauss–Newton
    /// polish of [`Chain::polish`], revolute values wrapped into (−π, π].
    pub fn solutions(&self) -> Vec<Vec<f64>> {
        let prismatic = &self.chain.prismatic;
        let mut found: Vec<Vec<f64>> = Vec::new();
        for q in self.candidates() {
            let (q, err) = self.chain.polish(&q, &self.target);
            if err > REPRODUCED {
                continue;
            }
            let q: Vec<f64> = q.iter().zip(prismatic).map(|(&v, &p)| if p { v } else { wrap(v) }).collect();
            let same = |f: &Vec<f64>| {
                f.iter().zip(&q).zip(prismatic).all(|((x, y), &p)| (if p { x - y } else { wrap(x - y) }).abs() <= SAME)
            };
            if !found.iter().any(same) {
                found.push(q);
            }
        }
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportional_and_zero_columns_are_grouped() {
        // D = [u, 2u, 0, v, w, 0, 0, 0, c] over x: columns 2 = 2·col 1, 3 and 6–8 zero
        let u = DMatrix::from_row_slice(3, 1, &[1.0, 2.0, -1.0]);
        let v = DMatrix::from_row_slice(3, 1, &[0.5, -1.0, 3.0]);
        let w = DMatrix::from_row_slice(3, 1, &[2.0, 0.1, 0.7]);
        let c = DMatrix::from_row_slice(3, 1, &[-0.3, 1.1, 0.4]);
        let part = |k: f64| {
            let mut d = DMatrix::zeros(3, 9);
            d.set_column(0, &(&u * k).column(0));
            d.set_column(1, &(&u * (2.0 * k)).column(0));
            d.set_column(3, &(&v * (1.0 - k)).column(0));
            d.set_column(4, &(&w * (k * k)).column(0));
            d.set_column(8, &(&c * (1.0 + k)).column(0));
            d
        };
        let r = Reduced::of(&[part(0.0), part(1.0), part(-2.0)]).expect("a reduction");
        assert_eq!(r.basis, vec![8, 0, 3, 4]);
        assert!((r.grouping[(1, 1)] - 2.0).abs() < 1e-12, "{}", r.grouping);
        assert!(r.grouping.row(0).iter().enumerate().all(|(j, &x)| (x - f64::from(u8::from(j == 8))).abs() < 1e-12));
        assert_eq!(r.a(), 4);
    }
}
