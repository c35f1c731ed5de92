//! A constant transform a(j)Tj as the six Khalil–Kleinfinger parameters γ b α d θ r of the
//! SYMORO+ guide's (1.3): a(j)Tj = Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r).

use nalgebra::{IsometryMatrix3, Rotation3, Translation3, Vector3};

/// Below this sine of the angle between z(a(j)) and zj, the axes are taken as parallel (the
/// same tolerance as the snapping of angles).
const PARALLEL: f64 = ANGLE_SNAP;

/// Angles within this of a multiple of π/2 are written exactly (rad).
pub const ANGLE_SNAP: f64 = 1e-10;

/// Lengths within this of 0 are 0 (m).
pub const LENGTH_SNAP: f64 = 1e-12;

/// The six parameters of (1.3), in rad and m. `theta` and `r` are their values at q = 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Kk {
    pub gamma: f64,
    pub b: f64,
    pub alpha: f64,
    pub d: f64,
    pub theta: f64,
    pub r: f64,
}

/// (1.3): the transform that the parameters describe.
pub fn transform(p: &Kk) -> IsometryMatrix3<f64> {
    let rz = |a: f64| {
        IsometryMatrix3::from_parts(Translation3::identity(), Rotation3::from_axis_angle(&Vector3::z_axis(), a))
    };
    let rx = |a: f64| {
        IsometryMatrix3::from_parts(Translation3::identity(), Rotation3::from_axis_angle(&Vector3::x_axis(), a))
    };
    let tz = |l: f64| IsometryMatrix3::from_parts(Translation3::new(0.0, 0.0, l), Rotation3::identity());
    let tx = |l: f64| IsometryMatrix3::from_parts(Translation3::new(l, 0.0, 0.0), Rotation3::identity());
    rz(p.gamma) * tz(p.b) * rx(p.alpha) * tx(p.d) * rz(p.theta) * tz(p.r)
}

/// The parameters of `t` (frame j in frame i), exact in floating point (not snapped). u, the
/// common normal of zi and zj, is taken with a nonnegative component along xi, so that γ = 0
/// (and b = 0 when the origin of frame i is on it) whenever xi is along the common normal; for
/// parallel axes b = 0 and the offset along z is r.
pub fn decompose(t: &IsometryMatrix3<f64>) -> Kk {
    let rot = t.rotation.matrix();
    let p = t.translation.vector;
    let w: Vector3<f64> = rot.column(2).into();
    let xj: Vector3<f64> = rot.column(0).into();
    let ez = Vector3::z();
    let n = ez.cross(&w);
    let sin = n.norm();
    let (u, b, r) = if sin > PARALLEL {
        let u = toward_x(n / sin);
        // p = b zi + d u + r zj: b and r from the components of p normal to (u, zj) and to
        // (zi, u), divisions by ±sin (not by 1 − cos², which cancels for nearly parallel axes)
        let b = p.dot(&u.cross(&w)) / ez.dot(&u.cross(&w));
        let r = p.dot(&ez.cross(&u)) / w.dot(&ez.cross(&u));
        (u, b, r)
    } else {
        let perp = Vector3::new(p.x, p.y, 0.0);
        let u = if perp.norm() > LENGTH_SNAP { toward_x(perp / perp.norm()) } else { Vector3::x() };
        let d = p.dot(&u);
        (u, 0.0, (p - d * u).dot(&w))
    };
    let gamma = u.y.atan2(u.x);
    let alpha = ez.cross(&w).dot(&u).atan2(w.z);
    let d = p.dot(&u);
    let theta = u.cross(&xj).dot(&w).atan2(u.dot(&xj));
    Kk { gamma, b, alpha, d, theta, r }
}

/// `u` or `-u`, whichever has a nonnegative component along x (then along y).
fn toward_x(u: Vector3<f64>) -> Vector3<f64> {
    if u.x < -LENGTH_SNAP || (u.x.abs() <= LENGTH_SNAP && u.y < 0.0) { -u } else { u }
}

/// Angles within `angle_tolerance` of a multiple of π/2 made that multiple ([`ANGLE_SNAP`], or 0
/// for `--exact`), lengths within [`LENGTH_SNAP`] of 0 made 0.
pub fn snap(p: &Kk, angle_tolerance: f64) -> Kk {
    Kk {
        gamma: snap_angle_within(p.gamma, angle_tolerance),
        b: snap_length(p.b),
        alpha: snap_angle_within(p.alpha, angle_tolerance),
        d: snap_length(p.d),
        theta: snap_angle_within(p.theta, angle_tolerance),
        r: snap_length(p.r),
    }
}

/// The angle, a multiple of π/2 when within [`ANGLE_SNAP`] of one.
pub fn snap_angle(a: f64) -> f64 {
    snap_angle_within(a, ANGLE_SNAP)
}

/// The angle, a multiple of π/2 when within `tolerance` of one.
fn snap_angle_within(a: f64, tolerance: f64) -> f64 {
    let quarters = a / std::f64::consts::FRAC_PI_2;
    let k = quarters.round();
    if (a - k * std::f64::consts::FRAC_PI_2).abs() <= tolerance { k * std::f64::consts::FRAC_PI_2 } else { a }
}

/// The number of quarter turns of an angle that is an exact multiple of π/2 (after
/// [`snap_angle`]), or `None`.
pub fn quarter_turns(a: f64) -> Option<i64> {
    let k = (a / std::f64::consts::FRAC_PI_2).round();
    (k * std::f64::consts::FRAC_PI_2 == a).then_some(k as i64)
}

pub fn snap_length(l: f64) -> f64 {
    if l.abs() <= LENGTH_SNAP { 0.0 } else { l }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    fn close(a: &IsometryMatrix3<f64>, b: &IsometryMatrix3<f64>) -> f64 {
        (a.to_homogeneous() - b.to_homogeneous()).abs().max()
    }

    /// decompose then (1.3) gives the transform back, for general, parallel, antiparallel and
    /// intersecting axes.
    #[test]
    fn decomposition_recomposes() {
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut cases = Vec::new();
        for _ in 0..200 {
            let q = UnitQuaternion::from_euler_angles(3.0 * next(), 3.0 * next(), 3.0 * next());
            let p = Translation3::new(next(), next(), next());
            cases.push(IsometryMatrix3::from_parts(p, q.to_rotation_matrix()));
            let about_z = Rotation3::from_axis_angle(&Vector3::z_axis(), 3.0 * next());
            cases.push(IsometryMatrix3::from_parts(p, about_z));
            let flipped = about_z * Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI);
            cases.push(IsometryMatrix3::from_parts(p, flipped));
            cases.push(IsometryMatrix3::from_parts(Translation3::new(0.0, 0.0, next()), q.to_rotation_matrix()));
        }
        for t in &cases {
            let k = decompose(t);
            assert!(close(&transform(&k), t) < 1e-12, "{t} {k:?}");
        }
    }

    /// A transform with xi along the common normal needs no γ, b.
    #[test]
    fn four_parameters_when_x_is_the_normal() {
        let k = Kk { gamma: 0.0, b: 0.0, alpha: 0.7, d: -0.3, theta: 1.1, r: 0.2 };
        let back = snap(&decompose(&transform(&k)), ANGLE_SNAP);
        assert_eq!((back.gamma, back.b), (0.0, 0.0));
        assert!((back.alpha - 0.7).abs() < 1e-14 && (back.d + 0.3).abs() < 1e-14);
        assert!((back.theta - 1.1).abs() < 1e-14 && (back.r - 0.2).abs() < 1e-14);
    }

    // the URDFs' approximations of π/2 and π are the point
    #[allow(clippy::approx_constant)]
    #[test]
    fn snapping() {
        assert_eq!(snap_angle(1.57079632679), std::f64::consts::FRAC_PI_2);
        assert_eq!(snap_angle(-3.14159265359), -std::f64::consts::PI);
        assert_eq!(snap_angle(1.5708), 1.5708);
        assert_eq!(quarter_turns(snap_angle(-1.57079632679)), Some(-1));
        assert_eq!(snap_length(1e-13), 0.0);
        let k = Kk { gamma: 0.0, b: 0.0, alpha: 1.57079632679, d: 0.0, theta: 0.0, r: 0.0 };
        assert_eq!(snap(&k, ANGLE_SNAP).alpha, std::f64::consts::FRAC_PI_2);
        assert_eq!(snap(&k, 0.0).alpha, 1.57079632679, "--exact keeps the angle");
    }
}
