//! A body's dynamic parameters from the `<inertial>`s of the URDF links it carries, in the axes
//! of its Khalil–Kleinfinger frame: the mass, the centre of mass and the inertia about it
//! (the `.symo` mass form). Several links (`--merge-fixed`) combine exactly: masses add, the
//! centre of mass is the mass-weighted mean, and each inertia is moved to it by Huygens–Steiner.

use nalgebra::{IsometryMatrix3, Matrix3, Vector3};

use crate::model::Inertial;

/// The mass form of a link block: kg, m, kg·m² (XX, XY, XZ, YY, YZ, ZZ, the tensor's entries).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MassForm {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia_com: [f64; 6],
}

/// The combined body of `parts`: each inertial with the pose, in the KK frame, of the link
/// frame it is given in. `None` without any inertial.
pub fn combine(parts: &[(Inertial, IsometryMatrix3<f64>)]) -> Option<MassForm> {
    if parts.is_empty() {
        return None;
    }
    // each part's centre of mass and inertia about it, in the KK axes
    let placed: Vec<(f64, Vector3<f64>, Matrix3<f64>)> = parts
        .iter()
        .map(|(inertial, link)| {
            let frame = link * super::tree::pose(&inertial.origin);
            let r = frame.rotation.matrix();
            let [xx, xy, xz, yy, yz, zz] = inertial.inertia;
            let i = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
            (inertial.mass, frame.translation.vector, r * i * r.transpose())
        })
        .collect();
    if let [(mass, com, i)] = placed.as_slice() {
        return Some(form(*mass, *com, i));
    }
    let mass: f64 = placed.iter().map(|p| p.0).sum();
    let com =
        if mass > 0.0 { placed.iter().map(|(m, c, _)| *m * c).sum::<Vector3<f64>>() / mass } else { Vector3::zeros() };
    let inertia = placed.iter().fold(Matrix3::zeros(), |acc, (m, c, i)| {
        let s = c - com;
        acc + i + *m * (Matrix3::identity() * s.norm_squared() - s * s.transpose())
    });
    Some(form(mass, com, &inertia))
}

fn form(mass: f64, com: Vector3<f64>, i: &Matrix3<f64>) -> MassForm {
    MassForm {
        mass,
        com: [com.x, com.y, com.z],
        inertia_com: [i[(0, 0)], i[(0, 1)], i[(0, 2)], i[(1, 1)], i[(1, 2)], i[(2, 2)]],
    }
}
