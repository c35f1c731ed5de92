//! Physical consistency of a link's standard inertial parameters (the SYMORO+ user guide,
//! 3.2: jJj, jMSj, Mj), as pure functions on numbers: the front end checks the values of a
//! description with them (E0505, E0506) and `robotc identify` its estimates.
//!
//! A rigid body of mass M ≥ 0, first moments MS = M·S and inertia J about an origin O is
//! physical exactly when its pseudo-inertia matrix
//!
//! ```text
//!     P = [ ½tr(J)·1 − J   MS ]      ½tr(J)·1 − J = ∫ r rᵀ dm (the second moments about O)
//!         [ MSᵀ            M  ]
//! ```
//!
//! is positive semi-definite. For M > 0 this is (a Schur complement) that the inertia about
//! the centre of mass, JG = J − M(|S|²·1 − S Sᵀ), is positive semi-definite and that its
//! principal moments satisfy the triangle inequality (A + B ≥ C): the second moments about G,
//! ½tr(JG)·1 − JG, are positive semi-definite. Boundary bodies (a point mass, a thin rod, a
//! flat plate) have zero eigenvalues and pass: eigenvalues are compared to 0 with the relative
//! tolerance [`TOLERANCE`].
//!
//! Inertias are `[XX, XY, XZ, YY, YZ, ZZ]`, the guide's jJj (products of inertia XY = −∫xy dm).

/// An eigenvalue counts as negative below −TOLERANCE × the largest: values given to six
/// significant digits (a thin rod written 0.0833333) must not be refused.
pub const TOLERANCE: f64 = 1e-6;

/// What makes an inertia tensor not that of a body.
#[derive(Clone, Debug, PartialEq)]
pub enum InertiaDefect {
    /// A moment about an axis of the frame is negative: `NAMES[index]`, its value.
    NegativeMoment { name: &'static str, value: f64 },
    /// A triangle inequality between the moments about the frame's axes, `a + b ≥ c`, broken:
    /// the names and values of a, b, c.
    Triangle { names: [&'static str; 3], values: [f64; 3] },
    /// The tensor has a negative eigenvalue (products of inertia too large for the moments).
    NotPositive { eigenvalue: f64 },
    /// The principal moments (ascending) break the triangle inequality p1 + p2 ≥ p3.
    PrincipalTriangle { moments: [f64; 3] },
}

impl InertiaDefect {
    /// The defect in words, values in kg·m².
    pub fn describe(&self) -> String {
        match self {
            InertiaDefect::NegativeMoment { name, value } => format!("{name} = {} kg·m² is negative", show(*value)),
            InertiaDefect::Triangle { names: [a, b, c], values: [x, y, z] } => format!(
                "the triangle inequality {a} + {b} ≥ {c} is broken: {} + {} < {} kg·m²",
                show(*x),
                show(*y),
                show(*z)
            ),
            InertiaDefect::NotPositive { eigenvalue } => {
                format!("it is not positive semi-definite: it has the eigenvalue {} kg·m²", show(*eigenvalue))
            }
            InertiaDefect::PrincipalTriangle { moments: [a, b, c] } => format!(
                "its principal moments {}, {}, {} kg·m² break the triangle inequality ({} + {} < {})",
                show(*a),
                show(*b),
                show(*c),
                show(*a),
                show(*b),
                show(*c)
            ),
        }
    }
}

/// What makes a pseudo-inertia matrix not positive semi-definite.
#[derive(Clone, Debug, PartialEq)]
pub enum PseudoInertiaDefect {
    /// M < 0.
    NegativeMass(f64),
    /// M = 0 with first moments: a massless body has MS = 0.
    MasslessWithMoments([f64; 3]),
    /// M > 0: the inertia about the centre of mass it implies is not that of a body.
    CentreOfMass { inertia: [f64; 6], defect: InertiaDefect },
    /// M = 0: the inertia about the origin is not that of a body.
    Origin(InertiaDefect),
    /// P has a negative eigenvalue that none of the above explains (at the tolerance's edge).
    Eigenvalue(f64),
}

impl PseudoInertiaDefect {
    /// The defect in words.
    pub fn describe(&self) -> String {
        match self {
            PseudoInertiaDefect::NegativeMass(m) => format!("the mass M = {} kg is negative", show(*m)),
            PseudoInertiaDefect::MasslessWithMoments(ms) => format!(
                "M = 0 but the first moments [MX, MY, MZ] = [{}, {}, {}] kg·m are not 0",
                show(ms[0]),
                show(ms[1]),
                show(ms[2])
            ),
            PseudoInertiaDefect::CentreOfMass { inertia, defect } => format!(
                "the inertia about the centre of mass it implies, J − M(|S|²·1 − S Sᵀ) with S = MS/M, is [{}] kg·m²: {}",
                inertia.iter().map(|x| show(*x)).collect::<Vec<_>>().join(", "),
                defect.describe()
            ),
            PseudoInertiaDefect::Origin(defect) => {
                format!("M = 0 and the inertia about the origin: {}", defect.describe())
            }
            PseudoInertiaDefect::Eigenvalue(e) => {
                format!("it has the eigenvalue {} (scaled to kg·m²)", show(*e))
            }
        }
    }
}

/// The symmetric 3×3 matrix of `[XX, XY, XZ, YY, YZ, ZZ]`.
pub fn matrix3(i: &[f64; 6]) -> [[f64; 3]; 3] {
    let [xx, xy, xz, yy, yz, zz] = *i;
    [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]]
}

/// The pseudo-inertia matrix P = [[½tr(J)·1 − J, MS], [MSᵀ, M]] of J about the origin.
pub fn pseudo_inertia(inertia: &[f64; 6], ms: &[f64; 3], mass: f64) -> [[f64; 4]; 4] {
    let j = matrix3(inertia);
    let half_trace = 0.5 * (j[0][0] + j[1][1] + j[2][2]);
    let mut p = [[0.0; 4]; 4];
    for r in 0..3 {
        for c in 0..3 {
            p[r][c] = if r == c { half_trace } else { 0.0 } - j[r][c];
        }
        p[r][3] = ms[r];
        p[3][r] = ms[r];
    }
    p[3][3] = mass;
    p
}

/// The inertia about the centre of mass, J − M(|S|²·1 − S Sᵀ), S = MS/M (M ≠ 0).
pub fn centre_of_mass_inertia(inertia: &[f64; 6], ms: &[f64; 3], mass: f64) -> [f64; 6] {
    let s = ms.map(|x| x / mass);
    let s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
    let pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
    std::array::from_fn(|k| {
        let (r, c) = pairs[k];
        inertia[k] - mass * (if r == c { s2 } else { 0.0 } - s[r] * s[c])
    })
}

/// Why `inertia` is not the inertia tensor of a body (about any point), or `None`: it is
/// positive semi-definite and its principal moments satisfy the triangle inequality. The
/// defect is the most readable one that holds: a moment, an inequality on the frame's axes,
/// then the eigenvalues.
pub fn inertia_defect(inertia: &[f64; 6]) -> Option<InertiaDefect> {
    let eigen = symmetric_eigenvalues(matrix3(inertia));
    let scale = eigen.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let tol = TOLERANCE * scale;
    let diagonal = [(0, "XX"), (3, "YY"), (5, "ZZ")].map(|(k, name)| (inertia[k], name));
    if let Some(&(value, name)) = diagonal.iter().find(|(v, _)| *v < -tol) {
        return Some(InertiaDefect::NegativeMoment { name, value });
    }
    for c in 0..3 {
        let (a, b) = ((c + 1) % 3, (c + 2) % 3);
        let (a, b) = (a.min(b), a.max(b));
        if diagonal[a].0 + diagonal[b].0 < diagonal[c].0 - tol {
            return Some(InertiaDefect::Triangle {
                names: [diagonal[a].1, diagonal[b].1, diagonal[c].1],
                values: [diagonal[a].0, diagonal[b].0, diagonal[c].0],
            });
        }
    }
    let mut moments = eigen;
    moments.sort_by(f64::total_cmp);
    if moments[0] < -tol {
        return Some(InertiaDefect::NotPositive { eigenvalue: moments[0] });
    }
    if moments[0] + moments[1] < moments[2] - tol {
        return Some(InertiaDefect::PrincipalTriangle { moments });
    }
    None
}

/// Why the pseudo-inertia matrix of (J about the origin, MS, M) is not positive
/// semi-definite, or `None` when it is. P is made homogeneous before its eigenvalues are
/// compared: its last row and column are scaled by the radius of gyration ℓ = √(tr(½tr(J)·1 −
/// J)/M), a congruence that keeps the signs of the eigenvalues and gives every entry kg·m².
pub fn pseudo_inertia_defect(inertia: &[f64; 6], ms: &[f64; 3], mass: f64) -> Option<PseudoInertiaDefect> {
    if mass < 0.0 {
        return Some(PseudoInertiaDefect::NegativeMass(mass));
    }
    let mut p = pseudo_inertia(inertia, ms, mass);
    let second_moments = p[0][0] + p[1][1] + p[2][2];
    let gyration = if mass > 0.0 && second_moments > 0.0 { (second_moments / mass).sqrt() } else { 1.0 };
    // D P D with D = diag(1, 1, 1, ℓ)
    for row in p.iter_mut() {
        row[3] *= gyration;
    }
    for x in p[3].iter_mut() {
        *x *= gyration;
    }
    let eigen = symmetric_eigenvalues(p);
    let largest = eigen.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let smallest = eigen.iter().copied().fold(f64::INFINITY, f64::min);
    if smallest >= -TOLERANCE * largest {
        return None;
    }
    if mass == 0.0 {
        if ms.iter().any(|&x| x != 0.0) {
            return Some(PseudoInertiaDefect::MasslessWithMoments(*ms));
        }
        return Some(
            inertia_defect(inertia).map_or(PseudoInertiaDefect::Eigenvalue(smallest), PseudoInertiaDefect::Origin),
        );
    }
    let com = centre_of_mass_inertia(inertia, ms, mass);
    Some(match inertia_defect(&com) {
        Some(defect) => PseudoInertiaDefect::CentreOfMass { inertia: com, defect },
        None => PseudoInertiaDefect::Eigenvalue(smallest),
    })
}

/// The eigenvalues of a symmetric matrix by cyclic Jacobi rotations (unordered).
pub fn symmetric_eigenvalues<const N: usize>(mut a: [[f64; N]; N]) -> [f64; N] {
    for _sweep in 0..64 {
        let off: f64 = (0..N)
            .flat_map(|r| (0..N).filter(move |&c| c != r).map(move |c| (r, c)))
            .map(|(r, c)| a[r][c] * a[r][c])
            .sum();
        let diag: f64 = (0..N).map(|k| a[k][k] * a[k][k]).sum();
        if off <= f64::EPSILON * f64::EPSILON * diag || off == 0.0 {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                if a[p][q] == 0.0 {
                    continue;
                }
                // the rotation that zeroes a[p][q]: t = tan φ, the smaller root of
                // t² + 2θt − 1 = 0 with θ = (a_qq − a_pp) / (2 a_pq)
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                // A ← Gᵀ A G: the columns p and q, then the rows
                for row in a.iter_mut() {
                    let (akp, akq) = (row[p], row[q]);
                    row[p] = c * akp - s * akq;
                    row[q] = s * akp + c * akq;
                }
                let (row_p, row_q) = (a[p], a[q]);
                a[p] = std::array::from_fn(|k| c * row_p[k] - s * row_q[k]);
                a[q] = std::array::from_fn(|k| s * row_p[k] + c * row_q[k]);
            }
        }
    }
    std::array::from_fn(|k| a[k][k])
}

/// A value with six significant digits at most, without trailing zeros.
pub fn show(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&magnitude) {
        let s = format!("{x:.5e}");
        let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        return format!("{mantissa}e{exponent}");
    }
    let decimals = (5 - magnitude).max(0) as usize;
    let s = format!("{x:.decimals$}");
    let s = if s.contains('.') { s.trim_end_matches('0').trim_end_matches('.').to_string() } else { s };
    if s == "-0" { "0".to_string() } else { s }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box of sides a, b, c and mass m about its centre, as `[XX, XY, XZ, YY, YZ, ZZ]`.
    fn cuboid(m: f64, [a, b, c]: [f64; 3]) -> [f64; 6] {
        [m * (b * b + c * c) / 12.0, 0.0, 0.0, m * (a * a + c * c) / 12.0, 0.0, m * (a * a + b * b) / 12.0]
    }

    /// J about O of a body with inertia `jg` about G at `s` (Huygens–Steiner, XY = −∫xy dm).
    fn about_origin(jg: [f64; 6], m: f64, s: [f64; 3]) -> ([f64; 6], [f64; 3]) {
        let s2 = s[0] * s[0] + s[1] * s[1] + s[2] * s[2];
        let pairs = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
        let j = std::array::from_fn(|k| {
            let (r, c) = pairs[k];
            jg[k] + m * (if r == c { s2 } else { 0.0 } - s[r] * s[c])
        });
        (j, s.map(|x| m * x))
    }

    /// A rotation of a tensor: R J Rᵀ, R about z then x.
    fn rotated(i: [f64; 6], a: f64, b: f64) -> [f64; 6] {
        let rz = [[a.cos(), -a.sin(), 0.0], [a.sin(), a.cos(), 0.0], [0.0, 0.0, 1.0]];
        let rx = [[1.0, 0.0, 0.0], [0.0, b.cos(), -b.sin()], [0.0, b.sin(), b.cos()]];
        let mul = |x: [[f64; 3]; 3], y: [[f64; 3]; 3]| -> [[f64; 3]; 3] {
            std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| x[r][k] * y[k][c]).sum()))
        };
        let t = |x: [[f64; 3]; 3]| -> [[f64; 3]; 3] { std::array::from_fn(|r| std::array::from_fn(|c| x[c][r])) };
        let r = mul(rx, rz);
        let j = mul(mul(r, matrix3(&i)), t(r));
        [j[0][0], j[0][1], j[0][2], j[1][1], j[1][2], j[2][2]]
    }

    #[test]
    fn eigenvalues_of_a_rotated_diagonal_matrix_are_its_diagonal() {
        let i = rotated([1.0, 0.0, 0.0, 2.0, 0.0, 5.0], 0.7, -1.1);
        let mut e = symmetric_eigenvalues(matrix3(&i));
        e.sort_by(f64::total_cmp);
        for (x, y) in e.iter().zip([1.0, 2.0, 5.0]) {
            assert!((x - y).abs() < 1e-12, "{e:?}");
        }
        // 4×4: the eigenvalues sum to the trace and multiply to the determinant of a
        // diagonal-plus-rank-one matrix (1 + vᵀD⁻¹v) Π d
        let (d, v) = ([1.0, 2.0, 3.0, 4.0], [0.5, -1.0, 0.25, 2.0]);
        let a: [[f64; 4]; 4] =
            std::array::from_fn(|r| std::array::from_fn(|c| if r == c { d[r] } else { 0.0 } + v[r] * v[c]));
        let e = symmetric_eigenvalues(a);
        let trace: f64 = (0..4).map(|k| a[k][k]).sum();
        let det = (1.0 + (0..4).map(|k| v[k] * v[k] / d[k]).sum::<f64>()) * d.iter().product::<f64>();
        assert!((e.iter().sum::<f64>() - trace).abs() < 1e-12);
        assert!((e.iter().product::<f64>() - det).abs() < 1e-10 * det);
    }

    #[test]
    fn bodies_pass_about_any_point_and_in_any_axes() {
        let bodies = [
            (2.0, cuboid(2.0, [0.3, 0.2, 0.1])),
            // a thin rod along z, a flat plate in xy, a point mass: zero eigenvalues
            (1.5, cuboid(1.5, [0.0, 0.0, 0.8])),
            (0.7, cuboid(0.7, [0.4, 0.25, 0.0])),
            (3.0, [0.0; 6]),
        ];
        for (m, jg) in bodies {
            for (a, b) in [(0.0, 0.0), (0.3, 1.2), (-2.0, 0.4)] {
                let jg = rotated(jg, a, b);
                assert_eq!(inertia_defect(&jg), None, "{jg:?}");
                for s in [[0.0, 0.0, 0.0], [0.1, -0.2, 0.35], [0.0, 0.0, -0.5]] {
                    let (j, ms) = about_origin(jg, m, s);
                    assert_eq!(pseudo_inertia_defect(&j, &ms, m), None, "m {m}, J {j:?}, MS {ms:?}");
                }
            }
        }
        // a massless link
        assert_eq!(pseudo_inertia_defect(&[0.0; 6], &[0.0; 3], 0.0), None);
        // six significant digits of a thin rod (1/12 = 0.0833333…)
        assert_eq!(inertia_defect(&[0.0833333, 0.0, 0.0, 0.0833333, 0.0, 0.0]), None);
    }

    #[test]
    fn each_defect_is_found_and_named() {
        let neg = inertia_defect(&[-0.1, 0.0, 0.0, 0.2, 0.0, 0.2]);
        assert_eq!(neg, Some(InertiaDefect::NegativeMoment { name: "XX", value: -0.1 }));
        let tri = inertia_defect(&[0.1, 0.0, 0.0, 0.1, 0.0, 0.5]);
        assert_eq!(tri, Some(InertiaDefect::Triangle { names: ["XX", "YY", "ZZ"], values: [0.1, 0.1, 0.5] }));
        let tri = inertia_defect(&[0.5, 0.0, 0.0, 0.1, 0.0, 0.1]);
        assert_eq!(tri, Some(InertiaDefect::Triangle { names: ["YY", "ZZ", "XX"], values: [0.1, 0.1, 0.5] }));
        // large products of inertia: the eigenvalues 0.2 ± 0.3 and 0.3
        let np = inertia_defect(&[0.2, 0.3, 0.0, 0.2, 0.0, 0.3]);
        assert!(
            matches!(np, Some(InertiaDefect::NotPositive { eigenvalue }) if (eigenvalue + 0.1).abs() < 1e-12),
            "{np:?}"
        );
        // principal moments 0.1, 0.1, 0.5 seen in rotated axes, where the diagonal satisfies
        // the inequalities
        let hidden = rotated([0.1, 0.0, 0.0, 0.5, 0.0, 0.1], 0.8, 0.9);
        let d = [hidden[0], hidden[3], hidden[5]];
        assert!(d[0] + d[1] >= d[2] && d[1] + d[2] >= d[0] && d[0] + d[2] >= d[1], "{d:?}");
        assert!(matches!(inertia_defect(&hidden), Some(InertiaDefect::PrincipalTriangle { .. })));

        // the pseudo-inertia: the defect of the centre-of-mass inertia is reported
        let (j, ms) = about_origin([0.1, 0.0, 0.0, 0.1, 0.0, 0.5], 2.0, [0.1, 0.2, -0.3]);
        let p = pseudo_inertia_defect(&j, &ms, 2.0);
        assert!(
            matches!(&p, Some(PseudoInertiaDefect::CentreOfMass { defect: InertiaDefect::Triangle { .. }, inertia })
                if (inertia[5] - 0.5).abs() < 1e-12),
            "{p:?}"
        );
        assert_eq!(pseudo_inertia_defect(&j, &ms, -1.0), Some(PseudoInertiaDefect::NegativeMass(-1.0)));
        let p = pseudo_inertia_defect(&[0.1, 0.0, 0.0, 0.1, 0.0, 0.1], &[0.0, 0.0, 0.2], 0.0);
        assert_eq!(p, Some(PseudoInertiaDefect::MasslessWithMoments([0.0, 0.0, 0.2])));
        // the moments of a body about the origin, but a mass too small for its first moments:
        // |MS|² > M·(second moments) along z
        let p = pseudo_inertia_defect(&[0.02, 0.0, 0.0, 0.02, 0.0, 0.0], &[0.0, 0.0, 0.5], 1.0);
        assert!(matches!(p, Some(PseudoInertiaDefect::CentreOfMass { .. })), "{p:?}");
    }

    #[test]
    fn values_are_shown_short() {
        assert_eq!(show(0.30000000000000004), "0.3");
        assert_eq!(show(-2.0), "-2");
        assert_eq!(show(1.0 / 12.0), "0.0833333");
        assert_eq!(show(1.5e-7), "1.5e-7");
        assert_eq!(show(123456.0), "123456");
        assert_eq!(show(1234567.0), "1.23457e6");
    }
}
