//! The desired pose of the inverse geometric models in `robotc eval --values V.json` (guide
//! 2.3.2, 5.5.4): fTEd = [s n a P] given as
//!
//! - the twelve elements `SX SY SZ NX NY NZ AX AY AZ PX PY PZ`;
//! - n and a (`NX NY NZ AX AY AZ`) with P, s = n × a (5.5.4);
//! - the Euler angles `PHI THETA PSI` (radians) with P: [s n a] = rot(z,φ) rot(x,θ) rot(z,ψ)
//!   (5.5.4, figure 5.5).
//!
//! The orientation must be a rotation: n and a unit and orthogonal (and s = n × a when s is
//! given) to [`ORTHONORMAL`]; a pose that is not gets an error naming what fails.

use std::collections::BTreeMap;

/// How far from orthonormal the given vectors may be: |n| − 1, |a| − 1, n·a (and s − n × a).
pub const ORTHONORMAL: f64 = 1e-6;

/// The names of U0's elements, column by column: s, n, a, P.
pub const ELEMENTS: [[&str; 3]; 4] = [["SX", "SY", "SZ"], ["NX", "NY", "NZ"], ["AX", "AY", "AZ"], ["PX", "PY", "PZ"]];

/// The Euler angles of 5.5.4.
pub const EULER: [&str; 3] = ["PHI", "THETA", "PSI"];

/// Whether `key` names a pose input (an element of U0 or an Euler angle).
pub fn is_pose_key(key: &str) -> bool {
    ELEMENTS.iter().flatten().chain(&EULER).any(|k| *k == key)
}

/// A pose: the columns s, n, a, P.
pub type Pose = [[f64; 3]; 4];

fn cross(u: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
}

fn dot(u: [f64; 3], v: [f64; 3]) -> f64 {
    u.iter().zip(&v).map(|(a, b)| a * b).sum()
}

/// [s n a] = rot(z,φ) rot(x,θ) rot(z,ψ) (5.5.4): the columns s, n, a.
pub fn euler(phi: f64, theta: f64, psi: f64) -> [[f64; 3]; 3] {
    let rot_z = |t: f64| {
        let (s, c) = t.sin_cos();
        [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    };
    let (s, c) = theta.sin_cos();
    let rot_x = [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]];
    let mul = |a: [[f64; 3]; 3], b: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
        std::array::from_fn(|r| std::array::from_fn(|k| (0..3).map(|m| a[r][m] * b[m][k]).sum()))
    };
    let m = mul(mul(rot_z(phi), rot_x), rot_z(psi));
    std::array::from_fn(|col| std::array::from_fn(|row| m[row][col]))
}

/// The pose in `values` (its keys [`is_pose_key`]; `at` names it in errors: the file, or the
/// file and the index in `poses`).
pub fn read(values: &BTreeMap<String, f64>, at: &str) -> Result<Pose, String> {
    let get = |k: &str| values.get(k).copied();
    let vector = |col: usize| -> Option<[f64; 3]> {
        let [x, y, z] = ELEMENTS[col].map(get);
        Some([x?, y?, z?])
    };
    let has = |keys: &[&str]| keys.iter().any(|k| values.contains_key(*k));
    let missing = |keys: &[&str]| -> Vec<String> {
        keys.iter().filter(|k| !values.contains_key(**k)).map(|k| k.to_string()).collect()
    };
    let forms = "give SX … PZ, or NX NY NZ AX AY AZ with PX PY PZ (s = n x a), or PHI THETA PSI with PX PY PZ";
    let p = vector(3).ok_or_else(|| format!("{at}: the pose has no {}: {forms}", missing(&ELEMENTS[3]).join(", ")))?;
    let euler_given = has(&EULER);
    let (n_given, a_given, s_given) = (has(&ELEMENTS[1]), has(&ELEMENTS[2]), has(&ELEMENTS[0]));
    if euler_given && (n_given || a_given || s_given) {
        return Err(format!("{at}: the orientation is given twice (Euler angles and direction cosines): {forms}"));
    }
    let [s, n, a] = if euler_given {
        let [phi, theta, psi] = EULER.map(get);
        let (Some(phi), Some(theta), Some(psi)) = (phi, theta, psi) else {
            return Err(format!("{at}: the Euler angles lack {}", missing(&EULER).join(", ")));
        };
        euler(phi, theta, psi)
    } else {
        let lacking: Vec<String> = [1, 2].iter().flat_map(|&c| missing(&ELEMENTS[c])).collect();
        let (Some(n), Some(a)) = (vector(1), vector(2)) else {
            return Err(format!("{at}: the orientation lacks {}: {forms}", lacking.join(", ")));
        };
        for (name, v) in [("n", n), ("a", a)] {
            let norm = dot(v, v).sqrt();
            if (norm - 1.0).abs() > ORTHONORMAL {
                return Err(format!(
                    "{at}: {name} is not a unit vector: |{name}| = {norm} (tolerance {ORTHONORMAL:e})"
                ));
            }
        }
        let na = dot(n, a);
        if na.abs() > ORTHONORMAL {
            return Err(format!("{at}: n and a are not orthogonal: n·a = {na:e} (tolerance {ORTHONORMAL:e})"));
        }
        let sn = cross(n, a);
        if s_given {
            let s = vector(0).ok_or_else(|| format!("{at}: s lacks {}", missing(&ELEMENTS[0]).join(", ")))?;
            let far = (0..3).map(|k| (s[k] - sn[k]).abs()).fold(0.0, f64::max);
            if far > ORTHONORMAL {
                return Err(format!(
                    "{at}: s is not n x a (a rotation's first column): they differ by {far:e} \
                     (tolerance {ORTHONORMAL:e}); leave out SX SY SZ to have s = n x a"
                ));
            }
            [s, n, a]
        } else {
            [sn, n, a]
        }
    };
    Ok([s, n, a, p])
}

/// The pose as the symbol values `SX … PZ`.
pub fn values(pose: &Pose) -> impl Iterator<Item = (&'static str, f64)> + '_ {
    ELEMENTS.iter().zip(pose).flat_map(|(names, column)| names.iter().copied().zip(column.iter().copied()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(pairs: &[(&str, f64)]) -> BTreeMap<String, f64> {
        pairs.iter().map(|(k, v)| (k.to_string(), *v)).collect()
    }

    /// The pose given by n, a and P = (1, 2, 3).
    fn n_a(n: [f64; 3], a: [f64; 3]) -> BTreeMap<String, f64> {
        let names = ["NX", "NY", "NZ", "AX", "AY", "AZ", "PX", "PY", "PZ"];
        let values = n.iter().chain(&a).chain(&[1.0, 2.0, 3.0]);
        names.iter().zip(values).map(|(k, &v)| (k.to_string(), v)).collect()
    }

    /// The matrix printed in 5.5.4, element by element.
    #[test]
    fn euler_angles_give_the_guide_matrix() {
        let (phi, theta, psi) = (0.3_f64, -1.1_f64, 2.0_f64);
        let (sf, cf, st, ct, sp, cp) = (phi.sin(), phi.cos(), theta.sin(), theta.cos(), psi.sin(), psi.cos());
        let guide = [
            [cf * cp - sf * ct * sp, -cf * sp - sf * ct * cp, sf * st],
            [sf * cp + cf * ct * sp, -sf * sp + cf * ct * cp, -cf * st],
            [st * sp, st * cp, ct],
        ];
        let m = euler(phi, theta, psi);
        for (r, row) in guide.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                assert!((m[c][r] - x).abs() < 1e-15, "({r}, {c})");
            }
        }
    }

    #[test]
    fn s_is_n_cross_a_and_bad_vectors_are_named() {
        let pose = read(&n_a([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]), "v").unwrap();
        assert_eq!(pose[0], [1.0, 0.0, 0.0]);
        let e = read(&n_a([0.0, 1.1, 0.0], [0.0, 0.0, 1.0]), "v").unwrap_err();
        assert!(e.contains("n is not a unit vector"), "{e}");
        let e = read(&n_a([0.0, 1.0, 0.0], [0.0, 0.6, 0.8]), "v").unwrap_err();
        assert!(e.contains("not orthogonal"), "{e}");
        let e = read(&map(&[("PHI", 0.1), ("NX", 1.0), ("PX", 1.0), ("PY", 2.0), ("PZ", 3.0)]), "v").unwrap_err();
        assert!(e.contains("given twice"), "{e}");
        let e = read(&map(&[("PHI", 0.1), ("PX", 1.0), ("PY", 2.0), ("PZ", 3.0)]), "v").unwrap_err();
        assert!(e.contains("THETA, PSI"), "{e}");
        // a left-handed frame: s = −(n × a)
        let mut flipped = n_a([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]);
        flipped.extend(map(&[("SX", -1.0), ("SY", 0.0), ("SZ", 0.0)]));
        assert!(read(&flipped, "v").unwrap_err().contains("s is not n x a"));
    }
}
