//! A link's SYMORO+ inertial parameters as a URDF `<inertial>`.

use robotc_ir::physical::centre_of_mass_inertia;

/// A URDF inertial in the link frame's axes: the centre of mass (the origin's xyz, rpy 0), the
/// mass, and the inertia about the centre of mass (ixx ixy ixz iyy iyz izz, the tensor's entries
/// as SYMORO+'s XX … ZZ are).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UrdfInertial {
    pub com: [f64; 3],
    pub mass: f64,
    pub inertia: [f64; 6],
}

/// Why a link's parameters have no URDF inertial.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoInertial {
    /// Every parameter is 0: no `<inertial>` (URDF's massless link).
    Massless,
    /// M = 0 with first moments: a centre of mass at infinity.
    FirstMomentsWithoutMass,
}

/// The inertial of the parameters XX XY XZ YY YZ ZZ (about the origin of frame j), MX MY MZ, M:
/// c = MS/M and the inertia about c, J − M(|c|²·1 − c·cᵀ) (Huygens–Steiner, guide 3.2).
pub fn inertial(inertia: [f64; 6], ms: [f64; 3], mass: f64) -> Result<UrdfInertial, NoInertial> {
    if mass == 0.0 {
        if ms.iter().any(|&x| x != 0.0) {
            return Err(NoInertial::FirstMomentsWithoutMass);
        }
        if inertia.iter().all(|&x| x == 0.0) {
            return Err(NoInertial::Massless);
        }
        return Ok(UrdfInertial { com: [0.0; 3], mass, inertia });
    }
    Ok(UrdfInertial { com: ms.map(|x| x / mass), mass, inertia: centre_of_mass_inertia(&inertia, &ms, mass) })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point mass m at c has, about the origin, J = m(|c|²·1 − c·cᵀ) and MS = m·c: its
    /// inertial is m at c with no inertia of its own.
    #[test]
    fn a_point_mass_has_no_central_inertia() {
        let (m, c) = (2.5, [0.1, -0.2, 0.3]);
        let c2 = c.iter().map(|x| x * x).sum::<f64>();
        let j = [
            m * (c2 - c[0] * c[0]),
            -m * c[0] * c[1],
            -m * c[0] * c[2],
            m * (c2 - c[1] * c[1]),
            -m * c[1] * c[2],
            m * (c2 - c[2] * c[2]),
        ];
        let got = inertial(j, c.map(|x| m * x), m).unwrap();
        assert_eq!(got.mass, m);
        for (got, c) in got.com.iter().zip(c) {
            assert!((got - c).abs() < 1e-15);
        }
        assert!(got.inertia.iter().all(|x| x.abs() < 1e-15), "{:?}", got.inertia);
    }

    #[test]
    fn massless_and_inconsistent_links() {
        assert_eq!(inertial([0.0; 6], [0.0; 3], 0.0), Err(NoInertial::Massless));
        assert_eq!(inertial([0.0; 6], [0.0, 0.1, 0.0], 0.0), Err(NoInertial::FirstMomentsWithoutMass));
        let rotor = [0.0, 0.0, 0.0, 0.0, 0.0, 0.01];
        assert_eq!(inertial(rotor, [0.0; 3], 0.0), Ok(UrdfInertial { com: [0.0; 3], mass: 0.0, inertia: rotor }));
    }
}
