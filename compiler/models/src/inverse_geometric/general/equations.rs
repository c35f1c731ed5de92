//! The 14 equations (A1-3) and the system A X1 = B Y (A1-4) in numbers, for one starting
//! equation (A1-16a–f).
//!
//! The loop is written h1 J1 h2 J2 … h6 J6 = t (for (A1-16d), hk = Gk and t = U0; for the
//! others, the cyclic shift of the chain with U0⁻¹ inserted, t = I). (A1-1) is
//! h1 J1 h2 J2 h3 J3 h4 J4 = t J6⁻¹ h6⁻¹ J5⁻¹ h5⁻¹: its third and fourth columns a and P do not
//! read q4 (J4 fixes z and the origin when joint 4 is revolute), the left side reads q1, q2,
//! q3, the right side q5, q6. Each side of (A1-3) is linear in the products of the joints'
//! bases (1, C, S) — for a prismatic joint (1, r, r²) —, so its coefficients are found exactly
//! by evaluating it at three values of each variable (θ = 0, π/2, π; r = 0, 1, −1), and then
//! checked at random points.

use std::f64::consts::PI;

use nalgebra::{DMatrix, Matrix4, Vector3};

use super::chain::{Chain, joint, rigid_inverse};

/// The loop closure h1 J1 … h6 J6 = t of one starting equation.
#[derive(Clone, Debug)]
pub(crate) struct Loop {
    /// h1 … h6.
    pub h: Vec<Matrix4<f64>>,
    /// σ of the loop's joints.
    pub prismatic: Vec<bool>,
    /// The right side.
    pub t: Matrix4<f64>,
    /// `order[i]`: the index in the problem's unknowns of the loop's joint i.
    pub order: Vec<usize>,
}

impl Loop {
    /// The starting equation whose first variable is the problem's unknown `first` (0:
    /// (A1-16d), 1: (A1-16e), 2: (A1-16f), 3: (A1-16a), 4: (A1-16b), 5: (A1-16c)).
    pub fn start(chain: &Chain, target: &Matrix4<f64>, first: usize) -> Loop {
        let n = chain.g.len();
        let order: Vec<usize> = (0..n).map(|i| (first + i) % n).collect();
        if first == 0 {
            return Loop { h: chain.g.clone(), prismatic: chain.prismatic.clone(), t: *target, order };
        }
        let inv = rigid_inverse(target);
        let h = order.iter().map(|&k| if k == 0 { inv * chain.g[0] } else { chain.g[k] }).collect();
        Loop { h, prismatic: order.iter().map(|&k| chain.prismatic[k]).collect(), t: Matrix4::identity(), order }
    }

    /// h1 J1 h2 J2 h3 J3 h4 at q1, q2, q3: its columns a and P are the left side of (A1-1).
    pub fn left(&self, q: [f64; 3]) -> Matrix4<f64> {
        let mut m = Matrix4::<f64>::identity();
        for k in 0..3 {
            m = m * self.h[k] * joint(self.prismatic[k], q[k]);
        }
        m * self.h[3]
    }

    /// t J6⁻¹ h6⁻¹ J5⁻¹ h5⁻¹ at q5, q6: the right side of (A1-1).
    pub fn right(&self, q5: f64, q6: f64) -> Matrix4<f64> {
        self.t
            * rigid_inverse(&joint(self.prismatic[5], q6))
            * rigid_inverse(&self.h[5])
            * rigid_inverse(&joint(self.prismatic[4], q5))
            * rigid_inverse(&self.h[4])
    }
}

/// The 14 quantities of (A1-3) of a side whose columns 3 and 4 are a and P: a (A1-3a), P
/// (A1-3b), a·P (A1-3c), P·P (A1-3d), a×P (A1-3e), a(P·P) − 2P(a·P) (A1-3f).
pub(crate) fn fourteen(m: &Matrix4<f64>) -> [f64; 14] {
    let a = Vector3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]);
    let p = Vector3::new(m[(0, 3)], m[(1, 3)], m[(2, 3)]);
    let (ap, pp) = (a.dot(&p), p.dot(&p));
    let x = a.cross(&p);
    let f = a * pp - p * (2.0 * ap);
    [a.x, a.y, a.z, p.x, p.y, p.z, ap, pp, x.x, x.y, x.z, f.x, f.y, f.z]
}

/// The three values a joint's basis is interpolated on: θ = 0, π/2, π or r = 0, 1, −1.
pub(crate) fn nodes(prismatic: bool) -> [f64; 3] {
    if prismatic { [0.0, 1.0, -1.0] } else { [0.0, PI / 2.0, PI] }
}

/// The coefficients (of 1, C, S; or 1, r, r²) of a function of that form from its values at
/// [`nodes`].
pub(crate) fn interpolate(prismatic: bool, f: [f64; 3]) -> [f64; 3] {
    if prismatic {
        let one = f[0];
        [one, (f[1] - f[2]) / 2.0, (f[1] + f[2]) / 2.0 - one]
    } else {
        let one = (f[0] + f[2]) / 2.0;
        [one, (f[0] - f[2]) / 2.0, f[1] - one]
    }
}

/// The basis (1, C, S) or (1, r, r²) at q.
pub(crate) fn basis(prismatic: bool, q: f64) -> [f64; 3] {
    if prismatic { [1.0, q, q * q] } else { [1.0, q.cos(), q.sin()] }
}

/// X1 of (A1-5) as pairs of basis indices (0: 1, 1: C, 2: S) of the second and third joints:
/// S2S3, S2C3, C2S3, C2C3, S2, C2, S3, C3, 1.
pub(crate) const X1: [(usize, usize); 9] = [(2, 2), (2, 1), (1, 2), (1, 1), (2, 0), (1, 0), (0, 2), (0, 1), (0, 0)];

/// Y of (A1-6), the same for the fifth and sixth joints: S5S6, S5C6, C5S6, C5C6, S5, C5, S6, C6.
pub(crate) const Y: [(usize, usize); 8] = [(2, 2), (2, 1), (1, 2), (1, 1), (2, 0), (1, 0), (0, 2), (0, 1)];

/// A X1 = B Y (A1-4) of one loop: A = a[0] + a[1] C1 + a[2] S1 (or 1, r1, r1²).
#[derive(Clone, Debug)]
pub(crate) struct System {
    /// The 14×9 coefficient matrices of A.
    pub a: [DMatrix<f64>; 3],
    /// The 14×8 B.
    pub b: DMatrix<f64>,
    /// The constant term of the right side, moved into A's last column.
    pub constant: [f64; 14],
}

impl System {
    /// A(q1).
    pub fn a_at(&self, q1: f64, prismatic: bool) -> DMatrix<f64> {
        let w = basis(prismatic, q1);
        &self.a[0] * w[0] + &self.a[1] * w[1] + &self.a[2] * w[2]
    }
}

/// X1 at q2, q3 (or Y at q5, q6).
pub(crate) fn monomials(pairs: &[(usize, usize)], prismatic: (bool, bool), q: (f64, f64)) -> Vec<f64> {
    let (u, v) = (basis(prismatic.0, q.0), basis(prismatic.1, q.1));
    pairs.iter().map(|&(i, j)| u[i] * v[j]).collect()
}

/// The system of `l`, or why it does not have the form of (A1-4) (a prismatic fourth joint).
pub(crate) fn system(l: &Loop) -> Result<System, String> {
    if l.prismatic[3] {
        return Err("its fourth joint is prismatic: a and P of (A1-1) depend on it".to_string());
    }
    let p = &l.prismatic;
    let (n1, n2, n3) = (nodes(p[0]), nodes(p[1]), nodes(p[2]));
    // left[i][j][k]: the 14 values at the nodes; then interpolated along each axis
    let mut c = [[[[0.0; 14]; 3]; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                c[i][j][k] = fourteen(&l.left([n1[i], n2[j], n3[k]]));
            }
        }
    }
    for e in 0..14 {
        for i in 0..3 {
            for j in 0..3 {
                let f = interpolate(p[2], [c[i][j][0][e], c[i][j][1][e], c[i][j][2][e]]);
                (0..3).for_each(|k| c[i][j][k][e] = f[k]);
            }
            for k in 0..3 {
                let f = interpolate(p[1], [c[i][0][k][e], c[i][1][k][e], c[i][2][k][e]]);
                (0..3).for_each(|j| c[i][j][k][e] = f[j]);
            }
        }
        for j in 0..3 {
            for k in 0..3 {
                let f = interpolate(p[0], [c[0][j][k][e], c[1][j][k][e], c[2][j][k][e]]);
                (0..3).for_each(|i| c[i][j][k][e] = f[i]);
            }
        }
    }
    let (n5, n6) = (nodes(p[4]), nodes(p[5]));
    let mut r = [[[0.0; 14]; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = fourteen(&l.right(n5[i], n6[j]));
        }
    }
    for e in 0..14 {
        for i in 0..3 {
            let f = interpolate(p[5], [r[i][0][e], r[i][1][e], r[i][2][e]]);
            (0..3).for_each(|j| r[i][j][e] = f[j]);
        }
        for j in 0..3 {
            let f = interpolate(p[4], [r[0][j][e], r[1][j][e], r[2][j][e]]);
            (0..3).for_each(|i| r[i][j][e] = f[i]);
        }
    }
    let a: [DMatrix<f64>; 3] =
        std::array::from_fn(|i| DMatrix::from_fn(14, 9, |e, col| c[i][X1[col].0][X1[col].1][e]));
    let mut a = a;
    for e in 0..14 {
        a[0][(e, 8)] -= r[0][0][e];
    }
    let b = DMatrix::from_fn(14, 8, |e, col| r[Y[col].0][Y[col].1][e]);
    let system = System { a, b, constant: r[0][0] };
    check(l, &system)?;
    Ok(system)
}

/// A(q1) X1(q2, q3) − B Y(q5, q6) against the 14 equations at random points: the form of
/// (A1-4) holds exactly (to rounding).
fn check(l: &Loop, s: &System) -> Result<(), String> {
    let p = &l.prismatic;
    let points = [[0.31, -1.27, 2.09, 0.77, -2.61], [-2.2, 0.57, -0.43, 1.91, 1.13], [1.4, 2.8, -3.0, -0.9, 0.2]];
    for q in points {
        let left = fourteen(&l.left([q[0], q[1], q[2]]));
        let right = fourteen(&l.right(q[3], q[4]));
        let x1 = DMatrix::from_vec(9, 1, monomials(&X1, (p[1], p[2]), (q[1], q[2])));
        let y = DMatrix::from_vec(8, 1, monomials(&Y, (p[4], p[5]), (q[3], q[4])));
        let ax = s.a_at(q[0], p[0]) * x1;
        let by = &s.b * y;
        let scale = 1.0 + left.iter().chain(&right).fold(0.0f64, |m, v| m.max(v.abs()));
        for e in 0..14 {
            let lhs = (ax[e] + s.constant[e] - left[e]).abs();
            let rhs = (by[e] + s.constant[e] - right[e]).abs();
            if lhs.max(rhs) > 1e-9 * scale * scale || !lhs.is_finite() || !rhs.is_finite() {
                return Err(format!("equation {} of (A1-3) is not linear in X1 and Y", e + 1));
            }
        }
    }
    Ok(())
}
