//! The placement of a frame on its antecedent as a URDF `<origin xyz rpy>`.

use nalgebra::{Matrix3, Matrix4};

/// sin and cos of `angle`, exact (0, ±1) at the multiples of π/2 that the tables are full of,
/// so that `alpha = 90 deg` gives an exact rotation and no 6e-17 in the URDF.
fn sin_cos(angle: f64) -> (f64, f64) {
    let quarters = angle / std::f64::consts::FRAC_PI_2;
    let k = quarters.round();
    if (quarters - k).abs() <= 4.0 * f64::EPSILON * k.abs().max(1.0) {
        match (k as i64).rem_euclid(4) {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        angle.sin_cos()
    }
}

fn rot_z(angle: f64) -> Matrix4<f64> {
    let (s, c) = sin_cos(angle);
    Matrix4::new(c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn rot_x(angle: f64) -> Matrix4<f64> {
    let (s, c) = sin_cos(angle);
    Matrix4::new(1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0)
}

fn trans(x: f64, z: f64) -> Matrix4<f64> {
    Matrix4::new(1.0, 0.0, 0.0, x, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, z, 0.0, 0.0, 0.0, 1.0)
}

/// a(j)Tj = Rot(z, γ) Trans(z, b) Rot(x, α) Trans(x, d) Rot(z, θ) Trans(z, r)  (1.3)
pub fn kk_transform([gamma, b, alpha, d, theta, r]: [f64; 6]) -> Matrix4<f64> {
    rot_z(gamma) * trans(0.0, b) * rot_x(alpha) * trans(d, 0.0) * rot_z(theta) * trans(0.0, r)
}

/// A URDF origin: the translation and the roll, pitch, yaw with R = Rz(yaw)·Ry(pitch)·Rx(roll).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Origin {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

impl Origin {
    pub fn of(t: &Matrix4<f64>) -> Origin {
        let r = t.fixed_view::<3, 3>(0, 0).into_owned();
        Origin { xyz: [t[(0, 3)], t[(1, 3)], t[(2, 3)]], rpy: rpy(&r) }
    }

    pub fn is_identity(&self) -> bool {
        self.xyz == [0.0; 3] && self.rpy == [0.0; 3]
    }
}

/// Roll, pitch, yaw of a rotation, R = Rz(yaw)·Ry(pitch)·Rx(roll), accurate for every rotation,
/// also at pitch = ±π/2 where only yaw ± roll is defined (there the yaw is what the first
/// column gives, 0 when it is exactly vertical, and the roll makes up the rest).
///
/// The yaw comes from the first column; then M = Rz(−yaw)·R = Ry(pitch)·Rx(roll) is
/// [[cp, sp·sr, sp·cr], [0, cr, −sr], [−sp, cp·sr, cp·cr]], whose entries give the pitch and
/// the roll each from a well-conditioned pair, however close cp is to 0.
pub fn rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    let (sy, cy) = sin_cos(yaw);
    let unyaw = Matrix3::new(cy, sy, 0.0, -sy, cy, 0.0, 0.0, 0.0, 1.0);
    let m = unyaw * r;
    let pitch = (-m[(2, 0)]).atan2(m[(0, 0)]);
    let roll = (-m[(1, 2)]).atan2(m[(1, 1)]);
    [roll, pitch, yaw].map(|a| if a == 0.0 { 0.0 } else { a })
}

/// The rotation of roll, pitch, yaw (URDF's convention).
#[cfg(test)]
pub fn rotation([roll, pitch, yaw]: [f64; 3]) -> Matrix3<f64> {
    let rz = rot_z(yaw).fixed_view::<3, 3>(0, 0).into_owned();
    let rx = rot_x(roll).fixed_view::<3, 3>(0, 0).into_owned();
    let (sp, cp) = sin_cos(pitch);
    let ry = Matrix3::new(cp, 0.0, sp, 0.0, 1.0, 0.0, -sp, 0.0, cp);
    rz * ry * rx
}

#[cfg(test)]
mod tests {
    use std::f64::consts::{FRAC_PI_2, PI};

    use super::*;

    /// A rotation from its rpy and back: the same rotation to 1e-15, also at pitch = ±π/2
    /// (and within 1e-9 of it), where the naive atan2(R21, R22) roll is 0/0.
    #[test]
    fn rpy_gives_back_every_rotation() {
        let mut angles = vec![0.0, 0.3, -1.2, FRAC_PI_2, -FRAC_PI_2, PI, -PI, 2.9];
        angles.extend([FRAC_PI_2 - 1e-9, -FRAC_PI_2 + 1e-9, FRAC_PI_2 + 1e-12, FRAC_PI_2 - 1e-15]);
        let mut checked = 0;
        for &roll in &angles {
            for &pitch in &angles {
                for &yaw in &angles {
                    let r = rotation([roll, pitch, yaw]);
                    let back = rotation(rpy(&r));
                    let error = (back - r).abs().max();
                    assert!(error < 1e-15, "rpy {roll} {pitch} {yaw}: {error:e}");
                    assert!(rpy(&r)[1].abs() <= FRAC_PI_2, "the pitch is in [-pi/2, pi/2]");
                    checked += 1;
                }
            }
        }
        assert_eq!(checked, angles.len().pow(3));
    }

    /// At the multiples of π/2 the rotation is exact, and so are the angles read back.
    #[test]
    fn quarter_turns_are_exact() {
        let t = kk_transform([0.0, 0.0, FRAC_PI_2, 0.45, -FRAC_PI_2, 0.2]);
        for v in t.iter() {
            assert!([0.0, 1.0, -1.0, 0.45, 0.2, -0.2].contains(v), "{t}");
        }
        let r = t.fixed_view::<3, 3>(0, 0).into_owned();
        let angles = rpy(&r);
        assert!(angles.iter().all(|a| [0.0, FRAC_PI_2, -FRAC_PI_2, PI, -PI].contains(a)), "{angles:?}");
        assert_eq!(rotation(angles), r);
    }
}
