//! The Khalil–Kleinfinger frame of a joint (SYMORO+ guide 1.3, 1.4), as a pose in the frame of
//! the URDF link that the joint moves: zj along the joint axis; xj along the common normal
//! between zj and the axis of the first successor, the origin where that normal meets zj; for
//! parallel axes (and nearly parallel ones, whose normal is far away) the origin is the point of
//! zj nearest the URDF link origin; for a coaxial
//! successor xj is the URDF link's x (or y) made perpendicular to zj. The caller gives a
//! terminal frame the z axis of its URDF link frame as successor (the `frame` of the link is
//! its one successor), so that frame needs no γ, b either. A URDF link frame that already
//! satisfies these rules is kept exactly.

use nalgebra::{IsometryMatrix3, Matrix3, Point3, Rotation3, Translation3, Vector3};

use super::kk::{ANGLE_SNAP, LENGTH_SNAP};

/// How far (in multiples of the distance from the link origin to the successor's axis, plus
/// 1 cm) the foot of the common normal may be from the link origin.
const FAR: f64 = 100.0;

/// A line: a point and a unit direction.
#[derive(Clone, Copy, Debug)]
pub struct Line {
    pub point: Vector3<f64>,
    pub dir: Vector3<f64>,
}

/// The frame whose z is along `z` (same direction) with x along the common normal to
/// `successor`, in the coordinates of the URDF link frame that `z` is given in.
pub fn kk_frame(z: &Line, successor: Option<&Line>) -> IsometryMatrix3<f64> {
    let a = z.dir;
    // the point of z nearest the link origin, and the x of a terminal frame
    let nearest = z.point - z.point.dot(&a) * a;
    let (origin, x) = match successor {
        None => (nearest, link_x(&a)),
        Some(s) => {
            let n = a.cross(&s.dir);
            let foot = (n.norm() > ANGLE_SNAP).then(|| {
                // the foot on z: where z meets the plane of the successor's axis and the
                // normal (normal to m), a division by ±sin, well conditioned
                let w = s.point - z.point;
                let m = s.dir.cross(&n);
                let m = m / m.norm();
                z.point + w.dot(&m) / a.dot(&m) * a
            });
            // nearly parallel axes meet their common normal far away: the frame would carry
            // its link's inertia from there, so they are taken as parallel
            let near = |f: &Vector3<f64>| (f - nearest).norm() <= FAR * ((s.point - nearest).norm() + 0.01);
            if let Some(foot) = foot.filter(near) {
                // the foot on the successor's axis
                let u = (foot - s.point).dot(&s.dir);
                let across = s.point + u * s.dir - foot;
                let x = if across.norm() > LENGTH_SNAP { across / across.norm() } else { n / n.norm() };
                (foot, like_link_x(x))
            } else {
                let w = s.point - nearest;
                let across = w - w.dot(&a) * a;
                if across.norm() > LENGTH_SNAP {
                    (nearest, like_link_x(across / across.norm()))
                } else {
                    (nearest, link_x(&a))
                }
            }
        }
    };
    // x exactly normal to z, so that the rotation is orthonormal (the feet of a nearly parallel
    // normal are only known to the precision of the data)
    let x = x - x.dot(&a) * a;
    let x = x / x.norm();
    let origin = origin.map(|c| if c.abs() <= LENGTH_SNAP { 0.0 } else { c });
    if (a - Vector3::z()).norm() <= ANGLE_SNAP && (x - Vector3::x()).norm() <= ANGLE_SNAP && origin == Vector3::zeros()
    {
        return IsometryMatrix3::identity();
    }
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, a.cross(&x), a]));
    IsometryMatrix3::from_parts(Translation3::from(Point3::from(origin).coords), rotation)
}

/// The link's x made perpendicular to `a` (its y when x is along `a`).
fn link_x(a: &Vector3<f64>) -> Vector3<f64> {
    for e in [Vector3::x(), Vector3::y()] {
        let v = e - e.dot(a) * a;
        if v.norm() > 1e-6 {
            return v / v.norm();
        }
    }
    unreachable!("x and y are not both along one axis")
}

/// `x` or `−x`, the one closer to the link's x (then y, then z): the URDF frame's own direction
/// when it is already along the common normal.
fn like_link_x(x: Vector3<f64>) -> Vector3<f64> {
    for c in [x.x, x.y, x.z] {
        if c.abs() > LENGTH_SNAP {
            return if c < 0.0 { -x } else { x };
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(p: [f64; 3], d: [f64; 3]) -> Line {
        let d = Vector3::from(d);
        Line { point: Vector3::from(p), dir: d / d.norm() }
    }

    /// The frame's z is the axis, its origin on the axis, its x perpendicular to both axes and
    /// meeting the successor's.
    #[test]
    fn common_normal() {
        let z = line([0.0; 3], [0.3, -0.2, 0.9]);
        let s = line([0.4, 0.1, -0.5], [-0.7, 0.6, 0.1]);
        let f = kk_frame(&z, Some(&s));
        let (r, o) = (f.rotation.matrix(), f.translation.vector);
        let (x, zf) = (r.column(0).into_owned(), r.column(2).into_owned());
        assert!((zf - z.dir).norm() < 1e-15);
        assert!(o.cross(&z.dir).norm() < 1e-15);
        assert!(x.dot(&s.dir).abs() < 1e-15 && x.dot(&z.dir).abs() < 1e-15);
        // the x line meets the successor: the distance between them is 0
        let n = x.cross(&s.dir);
        assert!((s.point - o).dot(&n).abs() < 1e-14);
    }

    #[test]
    fn a_valid_urdf_frame_is_kept() {
        let z = line([0.0; 3], [0.0, 0.0, 1.0]);
        let s = line([0.5, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(kk_frame(&z, Some(&s)), IsometryMatrix3::identity());
        let parallel = line([0.5, 0.0, 0.3], [0.0, 0.0, -1.0]);
        assert_eq!(kk_frame(&z, Some(&parallel)), IsometryMatrix3::identity());
        assert_eq!(kk_frame(&z, None), IsometryMatrix3::identity());
    }
}
