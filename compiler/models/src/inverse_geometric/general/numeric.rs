//! The numeric general method (`ragn`, 5.5.4): every real solution for up to ten poses.
//!
//! For each pose, and for a starting equation (A1-16): the system A X1 = B Y (A1-4)
//! ([`equations::system`]); Y eliminated by the left null space N of B, D = N A (A1-7);
//! the half-angle substitution of x1, x2, x3 (A1-8) (for a prismatic joint, C → r and
//! S → r²: already polynomial); Σ(x1) of (A1-13) from E and x2 E (A1-10)–(A1-12); the roots of
//! det Σ(x1) = 0 (A1-15) as the real eigenvalues of the quadratic matrix polynomial Σ(x1)
//! ([`pep`]). Then for each x1: x2 from E(x1) X2 = 0, a quadratic polynomial eigenvalue
//! problem in x2 whose 6×3 coefficients act on (x3², x3, 1); x3 from the null vector of the
//! 6×3 matrix left when x2 is known; Y by least squares from B Y = A X1, so θ5 = atan2(S5, C5)
//! and θ6 = atan2(S6, C6); θ4 from (A1-1). Each candidate is polished by Gauss–Newton steps on
//! the 12 equations of the pose and kept only if [`Problem::u0_at`] reproduces the pose to
//! 1e-9. At a singular pose the solutions kept are members of one-parameter families, or a
//! double root split by rounding: [`family::classify`] reports each family once with its free
//! joint, and a double root once.
//!
//! When Σ is not a regular pencil (A has dependent columns, (A1-17), or B has dependent
//! columns) the roots of det Σ ≡ 0 are not defined: Σ is then projected on random bases of
//! its normal rank, whose eigenvalues hold every point where the rank drops (and spurious
//! ones, which the check rejects), and the candidates of every usable starting equation
//! (A1-16a–f) are merged.

use nalgebra::{DMatrix, DVector, Matrix4};

use super::super::solve::wrap;
use super::super::{Problem, Refusal, SAME, Solutions};
use super::chain::{Chain, joint, pose_matrix, rigid_inverse};
use super::equations::{Loop, System, X1, basis, monomials, system};
use super::family;
use super::pep::{Root, real_eigenvalues};

/// The most poses one call takes (5.5.4: at most 10 points).
pub const MAX_POSES: usize = 10;

/// A pose is reproduced when every element of U0 is within this of the desired one.
pub const REPRODUCED: f64 = 1e-9;

/// Every real solution of `problem` for each pose (the desired U0, its three rows), in
/// `problem.unknowns` order, revolute values in (−π, π], distinct within [`SAME`]. `values`
/// gives the symbols without a value in the robot (parameters, known joints). Refused when the
/// general method does not apply, when a geometric parameter has no numeric value, when a pose
/// is not numeric, or for more than [`MAX_POSES`] poses (5.5.4).
pub fn solve_numeric(
    problem: &Problem,
    poses: &[[[f64; 4]; 3]],
    values: &dyn Fn(&str) -> Option<f64>,
) -> Result<Vec<Solutions>, Refusal> {
    super::applies(problem)?;
    if poses.len() > MAX_POSES {
        return Err(Refusal {
            obstacle: format!("{} poses: the numeric general method takes at most {MAX_POSES} (5.5.4)", poses.len()),
            hint: Some("split them into several runs".to_string()),
        });
    }
    let chain = Chain::of(problem, values)?;
    let mut out = Vec::with_capacity(poses.len());
    for (i, pose) in poses.iter().enumerate() {
        if let Some(v) = pose.iter().flatten().find(|v| !v.is_finite()) {
            return Err(Refusal {
                obstacle: format!("point {}: the elements n, a, P must be numeric (5.5.4); found {v}", i + 1),
                hint: None,
            });
        }
        out.push(solve_pose(problem, &chain, pose, values));
    }
    Ok(out)
}

fn solve_pose(
    problem: &Problem,
    chain: &Chain,
    pose: &[[f64; 4]; 3],
    values: &dyn Fn(&str) -> Option<f64>,
) -> Solutions {
    let target = pose_matrix(pose);
    let mut out = Solutions::default();
    let same = |a: &[f64], b: &[f64]| {
        a.iter().zip(b).zip(&chain.prismatic).all(|((x, y), &p)| (if p { x - y } else { wrap(x - y) }).abs() <= SAME)
    };
    let mut found: Vec<Vec<f64>> = Vec::new();
    for q in candidates(chain, &target) {
        let (q, err) = chain.polish(&q, &target);
        if err > REPRODUCED {
            continue;
        }
        let q: Vec<f64> = q.iter().zip(&chain.prismatic).map(|(&v, &p)| if p { v } else { wrap(v) }).collect();
        if found.iter().any(|f| same(f, &q)) {
            continue;
        }
        let Ok(u0) = problem.u0_at(&q, values) else { continue };
        let reproduced = (0..3).all(|r| (0..4).all(|s| (u0[r][s] - pose[r][s]).abs() <= REPRODUCED));
        if reproduced {
            found.push(q);
        }
    }
    out.solutions = family::classify(chain, &target, found);
    out.solutions.sort_by(|a, b| {
        let values = a.values.iter().zip(&b.values).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne());
        values.unwrap_or(std::cmp::Ordering::Equal)
    });
    if out.solutions.is_empty() {
        out.failed
            .push("det Σ(x1) = 0 (A1-15) has no real root that reproduces the pose: it is out of reach".to_string());
    }
    out
}

/// The numbers of the starting equation the symbolic method uses ([`super::general_listing`])
/// at a pose: A(q1) and B of (A1-4), and D(q1) = N A(q1) of (A1-7) (N: the left null space of
/// B), X1 in the loop's order.
#[derive(Clone, Debug)]
pub struct Matrices {
    /// A(q1), 14×9.
    pub a: DMatrix<f64>,
    /// B, 14×8.
    pub b: DMatrix<f64>,
    /// D(q1), (14 − rank B)×9.
    pub d: DMatrix<f64>,
}

/// [`Matrices`] of `problem` at `pose` and the first variable's value `q1`.
pub fn matrices(
    problem: &Problem,
    pose: &[[f64; 4]; 3],
    values: &dyn Fn(&str) -> Option<f64>,
    q1: f64,
) -> Result<Matrices, Refusal> {
    super::applies(problem)?;
    let chain = Chain::of(problem, values)?;
    let first = super::starting_equation(problem).ok_or_else(|| Refusal {
        obstacle: "no starting equation has a revolute fourth joint".to_string(),
        hint: None,
    })?;
    let l = Loop::start(&chain, &pose_matrix(pose), first);
    let s = system(&l).map_err(|obstacle| Refusal { obstacle, hint: None })?;
    let a = s.a_at(q1, l.prismatic[0]);
    let d = left_null_space(&s.b) * &a;
    Ok(Matrices { a, b: s.b, d })
}

/// A deterministic stream of numbers in (−1, 1) for the random projections.
struct Stream(u64);

impl Stream {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// An r×c matrix with orthonormal columns (r ≥ c).
    fn orthonormal(&mut self, r: usize, c: usize) -> DMatrix<f64> {
        let m = DMatrix::from_fn(r, c, |_, _| self.next());
        m.qr().q().columns(0, c).into_owned()
    }
}

/// The candidates (in the problem's order) of the first regular starting equation, or of every
/// usable one when none is regular.
pub(crate) fn candidates(chain: &Chain, target: &Matrix4<f64>) -> Vec<Vec<f64>> {
    let mut all = Vec::new();
    for first in 0..chain.g.len() {
        let l = Loop::start(chain, target, first);
        let Ok(s) = system(&l) else { continue };
        let (found, regular) = loop_candidates(&l, &s);
        for q in found {
            let mut v = vec![0.0; q.len()];
            for (i, &k) in l.order.iter().enumerate() {
                v[k] = q[i];
            }
            all.push(v);
        }
        if regular {
            break;
        }
    }
    all
}

/// The numerical rank of `m` (singular values above 1e-9 σmax).
pub(crate) fn rank(m: &DMatrix<f64>) -> usize {
    let s = m.singular_values();
    let max = s.max();
    s.iter().filter(|&&v| v > 1e-9 * max).count()
}

/// The left null space of B (its rows span {n : n B = 0}), from the SVD of [B 0] (square, so
/// that U is complete).
pub(crate) fn left_null_space(b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = b.nrows();
    let mut square = DMatrix::zeros(n, n);
    square.columns_mut(0, b.ncols()).copy_from(b);
    let svd = square.svd(true, false);
    let u = svd.u.expect("U");
    let max = svd.singular_values.max();
    let keep: Vec<usize> = (0..n).filter(|&i| svd.singular_values[i] <= 1e-9 * max).collect();
    DMatrix::from_fn(keep.len(), n, |r, c| u[(c, keep[r])])
}

/// The half-angle form of a basis function (1, C, S)·(1 + x²) as coefficients of (x², x, 1);
/// for a prismatic joint (1, r, r²) is already (x², x, 1) read backwards.
pub(crate) fn half_angle(prismatic: bool, i: usize) -> [f64; 3] {
    match (prismatic, i) {
        (false, 0) => [1.0, 0.0, 1.0],
        (false, 1) => [-1.0, 0.0, 1.0],
        (false, _) => [0.0, 2.0, 0.0],
        (true, 0) => [0.0, 0.0, 1.0],
        (true, 1) => [0.0, 1.0, 0.0],
        (true, _) => [1.0, 0.0, 0.0],
    }
}

/// X1 = T X2 (A1-9) up to the factor (1 + x2²)(1 + x3²): T is 9×9, X2 = (x2²x3², x2²x3, x2²,
/// x2x3², x2x3, x2, x3², x3, 1).
pub fn x1_of_x2(prismatic: (bool, bool)) -> DMatrix<f64> {
    DMatrix::from_fn(9, 9, |row, col| {
        let (i, j) = X1[row];
        half_angle(prismatic.0, i)[col / 3] * half_angle(prismatic.1, j)[col % 3]
    })
}

/// E(x1) = E0 + E1 x1 + E2 x1² (A1-8) from D = D0 + D1 C1 + D2 S1 (A1-7).
pub(crate) fn e_of_d(d: &[DMatrix<f64>; 3], t: &DMatrix<f64>, prismatic: bool) -> [DMatrix<f64>; 3] {
    let (h0, h1, h2) = (half_angle(prismatic, 0), half_angle(prismatic, 1), half_angle(prismatic, 2));
    // coefficient of x^k: Σ_i h_i[2 − k] D_i
    std::array::from_fn(|k| (&d[0] * h0[2 - k] + &d[1] * h1[2 - k] + &d[2] * h2[2 - k]) * t)
}

/// Σ = [E 0; 0 E] (A1-13), m rows of E each, 12 columns: X of (A1-14).
pub(crate) fn sigma_of_e(e: &DMatrix<f64>) -> DMatrix<f64> {
    let m = e.nrows();
    let mut s = DMatrix::zeros(2 * m, 12);
    s.view_mut((0, 0), (m, 9)).copy_from(e);
    s.view_mut((m, 3), (m, 9)).copy_from(e);
    s
}

/// The value of a joint from a real root of its half-angle polynomial (θ = 2 atan x; r = x).
fn value_of(prismatic: bool, root: Root) -> Option<f64> {
    match (prismatic, root) {
        (false, Root::Finite(x)) => Some(2.0 * x.atan()),
        (false, Root::Infinite) => Some(std::f64::consts::PI),
        (true, Root::Finite(x)) => Some(x),
        (true, Root::Infinite) => None,
    }
}

/// The candidates of one loop (in the loop's order) and whether its Σ is a regular 12×12
/// pencil with A of full column rank (the method proper; no other start is then needed).
fn loop_candidates(l: &Loop, s: &System) -> (Vec<Vec<f64>>, bool) {
    let p = &l.prismatic;
    let n = left_null_space(&s.b);
    let m = n.nrows();
    if m < 3 {
        return (Vec::new(), false);
    }
    let d: [DMatrix<f64>; 3] = std::array::from_fn(|i| &n * &s.a[i]);
    let t = x1_of_x2((p[1], p[2]));
    let e = e_of_d(&d, &t, p[0]);
    let sigma: Vec<DMatrix<f64>> = e.iter().map(sigma_of_e).collect();
    let at = |x: f64| &sigma[0] + &sigma[1] * x + &sigma[2] * (x * x);
    let normal = rank(&at(0.6180)).max(rank(&at(-1.3097)));
    let stacked = DMatrix::from_fn(42, 9, |r, c| s.a[r / 14][(r % 14, c)]);
    let regular = 2 * m == 12 && normal == 12 && rank(&stacked) == 9;
    let mut stream = Stream(0x9E37_79B9_7F4A_7C15);
    let pencil: Vec<DMatrix<f64>> = if regular {
        sigma
    } else {
        let u = stream.orthonormal(2 * m, normal);
        let v = stream.orthonormal(12, normal);
        sigma.iter().map(|sk| u.transpose() * sk * &v).collect()
    };
    let w = stream.orthonormal(m, 3).transpose();
    let pinv_b = s.b.clone().svd(true, true);
    let mut out = Vec::new();
    for root in real_eigenvalues(&pencil) {
        let Some(q1) = value_of(p[0], root) else { continue };
        let w1 = basis(p[0], q1);
        let dq = &d[0] * w1[0] + &d[1] * w1[1] + &d[2] * w1[2];
        let eq = &dq * &t;
        // E(x1) X2 = Σ_k x2^(2−k) blocks_k (x3², x3, 1)
        let blocks: Vec<DMatrix<f64>> = (0..3).rev().map(|k| &w * eq.columns(3 * k, 3)).collect();
        for root2 in real_eigenvalues(&blocks) {
            let Some(q2) = value_of(p[1], root2) else { continue };
            // D(q1) X1(q2, q3) = K (1, C3, S3)
            let b2 = basis(p[1], q2);
            let mut k = DMatrix::zeros(m, 3);
            for (col, &(i, j)) in X1.iter().enumerate() {
                let mut c = k.column_mut(j);
                c += dq.column(col) * b2[i];
            }
            let svd = k.svd(false, true);
            let vt = svd.v_t.expect("V");
            let smallest =
                (0..3).min_by(|&a, &b| svd.singular_values[a].total_cmp(&svd.singular_values[b])).expect("3");
            let z = vt.row(smallest);
            if z[0].abs() < 1e-12 {
                continue;
            }
            let q3 = if p[2] { z[1] / z[0] } else { (z[2] * z[0].signum()).atan2(z[1] * z[0].signum()) };
            let x1 = DVector::from_vec(monomials(&X1, (p[1], p[2]), (q2, q3)));
            let rhs = s.a_at(q1, p[0]) * x1;
            if let Ok(y) = pinv_b.solve(&rhs, 1e-12) {
                let q5 = if p[4] { y[5] } else { y[4].atan2(y[5]) };
                let q6 = if p[5] { y[7] } else { y[6].atan2(y[7]) };
                let q4 = fourth(l, [q1, q2, q3], q5, q6);
                out.push(vec![q1, q2, q3, q4, q5, q6]);
            }
            for [q4, q5, q6] in last_three(l, [q1, q2, q3]) {
                out.push(vec![q1, q2, q3, q4, q5, q6]);
            }
        }
    }
    (out, regular)
}

/// q4 from (A1-1): h4 J4 = (h1 J1 h2 J2 h3 J3)⁻¹ t (h5 J5 h6 J6)⁻¹.
pub(super) fn fourth(l: &Loop, q: [f64; 3], q5: f64, q6: f64) -> f64 {
    let mut front = Matrix4::<f64>::identity();
    for (k, &qk) in q.iter().enumerate() {
        front = front * l.h[k] * joint(l.prismatic[k], qk);
    }
    let back = l.h[4] * joint(l.prismatic[4], q5) * l.h[5] * joint(l.prismatic[5], q6);
    let j4 = rigid_inverse(&l.h[3]) * rigid_inverse(&front) * l.t * rigid_inverse(&back);
    if l.prismatic[3] { j4[(2, 3)] } else { j4[(1, 0)].atan2(j4[(0, 0)]) }
}

/// θ4, θ5, θ6 of three revolute joints once q1, q2, q3 are known, when Y is not unique (B with
/// dependent columns, a spherical wrist): h4 Rz(θ4) Q(θ5) Rz(θ6) = W with Q = h5 Rz(θ5) h6. The
/// third row of the rotation, z·Q(θ5) z = z·W' z (W' = h4⁻¹ W), is linear in C5 and S5: its two
/// roots; then θ4 from Rz(θ4) Q z = W' z and θ6 from the rest. Empty for prismatic joints, or
/// when the equation for θ5 vanishes (the solutions then come from Y).
fn last_three(l: &Loop, q: [f64; 3]) -> Vec<[f64; 3]> {
    if l.prismatic[3..].iter().any(|&p| p) {
        return Vec::new();
    }
    let mut front = Matrix4::<f64>::identity();
    for (k, &qk) in q.iter().enumerate() {
        front = front * l.h[k] * joint(l.prismatic[k], qk);
    }
    let w = rigid_inverse(&l.h[3]) * rigid_inverse(&front) * l.t;
    let zq = |t5: f64| l.h[4] * joint(false, t5) * l.h[5];
    // z·Q(θ5) z = a + b C5 + c S5
    let f = [zq(0.0)[(2, 2)], zq(std::f64::consts::FRAC_PI_2)[(2, 2)], zq(std::f64::consts::PI)[(2, 2)]];
    let (a, b, c) = ((f[0] + f[2]) / 2.0, (f[0] - f[2]) / 2.0, f[1] - (f[0] + f[2]) / 2.0);
    let rhs = w[(2, 2)] - a;
    let radius = b.hypot(c);
    if radius < 1e-12 {
        return Vec::new();
    }
    let ratio = (rhs / radius).clamp(-1.0, 1.0);
    let phase = c.atan2(b);
    let mut out = Vec::new();
    for t5 in [phase + ratio.acos(), phase - ratio.acos()] {
        let m = zq(t5);
        let (ux, uy) = (m[(0, 2)], m[(1, 2)]);
        if ux.hypot(uy) < 1e-12 {
            continue;
        }
        let t4 = w[(1, 2)].atan2(w[(0, 2)]) - uy.atan2(ux);
        let j6 = rigid_inverse(&(joint(false, t4) * m)) * w;
        out.push([t4, t5, j6[(1, 0)].atan2(j6[(0, 0)])]);
    }
    out
}
