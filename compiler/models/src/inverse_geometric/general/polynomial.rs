//! The characteristic polynomial of the general method in numbers (`rag --stop 15`): det Σ(x1)
//! of (A1-15), or det C(x1) of (A1-18) when the reduced system applies, as a polynomial in the
//! first variable x1 = tan(θ1/2) (r1 for a prismatic first joint), for numeric geometric
//! parameters and one pose.
//!
//! - The matrix: of the first starting equation (A1-16d, e, f, a, b, c in that order) that
//!   gives either the square system C(x1) of (A1-18) (module [`reduced`](super::reduced)) or a
//!   Σ(x1) that is regular (of rank 12 at a generic x1). Σ with dependent columns and more than
//!   six independent ones (the guide's case a > 6) is refused: det Σ ≡ 0.
//! - The coefficients: P(x1) = P0 + P1 x1 + P2 x1² (n×n) has det P of degree ≤ 2n; det P at the
//!   2n + 1 roots of unity (nalgebra's complex LU), then the discrete Fourier transform gives the
//!   coefficients exactly up to rounding. They are scaled to a largest coefficient of 1.
//! - The factorisation: leading coefficients below 1e-9 lower the degree (each a root at
//!   x1 = ∞: θ1 = π); the spurious factor (1 + x1²)^k (the half-angle substitution's x1 = ±i,
//!   (A1-8)) is divided out while the remainder of the division vanishes; what remains is the
//!   polynomial whose roots are the first joint's values (degree ≤ 16 for a general 6R: det Σ
//!   has degree 24 and k = 4).
//! - Its real roots ([`solve::real_roots`](super::super::solve::real_roots): the eigenvalues of
//!   the companion matrix) and the joint values θ1 = 2 atan x1, θ1 = π for a root at ∞.

use nalgebra::{Complex, DMatrix, Schur};

use super::super::solve::{real_roots, wrap};
use super::super::{Problem, Refusal};
use super::chain::{Chain, pose_matrix};
use super::equations::{Loop, system};
use super::numeric::{e_of_d, left_null_space, rank, sigma_of_e, x1_of_x2};
use super::pep::{Root, real_eigenvalues};
use super::reduced::reduced_of;

/// The characteristic polynomial of one pose.
#[derive(Clone, Debug, PartialEq)]
pub struct Characteristic {
    /// The determinant and its equation: `det Σ(x1) (A1-15), Σ 12×12 of (A1-13)`.
    pub system: String,
    /// The starting equation used: `(A1-16d)`.
    pub starting: String,
    /// The name of the first variable (`t1`, or the first of the starting equation).
    pub variable: String,
    /// The first variable is a length: x1 = r1.
    pub prismatic: bool,
    /// n of the n×n matrix: the bound 2n of the degree.
    pub order: usize,
    /// det as a polynomial in x1, highest degree first, its largest coefficient ±1, the
    /// vanishing leading coefficients removed.
    pub determinant: Vec<f64>,
    /// The degree lost below 2n: roots at x1 = ∞ (θ1 = π).
    pub at_infinity: usize,
    /// k of the spurious factor (1 + x1²)^k divided out.
    pub spurious: usize,
    /// The number of roots divided out because the whole reduced system does not vanish there:
    /// brought by the rows eliminated (A1-18), not roots of the system.
    pub eliminated: usize,
    /// det / (1 + x1²)^k without the eliminated roots, highest degree first.
    pub factor: Vec<f64>,
    /// The real roots of `factor`, ascending (companion matrix: a multiple root may split).
    pub roots: Vec<f64>,
    /// The distinct values of the first variable, ascending: θ1 = 2 atan x1 (π for x1 = ∞), r1 =
    /// x1 for a prismatic joint, from the real eigenvalues of the matrix polynomial (where a
    /// multiple root of several solutions sharing θ1 is well conditioned).
    pub values: Vec<f64>,
}

impl Characteristic {
    /// The degree of the remaining factor.
    pub fn degree(&self) -> usize {
        self.factor.len().saturating_sub(1)
    }
}

/// The names of the starting equations by their first variable: (A1-16d) for the first, …
const STARTING: [&str; 6] = ["(A1-16d)", "(A1-16e)", "(A1-16f)", "(A1-16a)", "(A1-16b)", "(A1-16c)"];

/// The characteristic polynomial of `problem` at `pose` (its three rows), the symbols without
/// a value in the robot from `values`. Refused where the general method does not apply, for
/// symbolic geometric parameters, and when no starting equation gives a determinant that is
/// not ≡ 0.
pub fn characteristic(
    problem: &Problem,
    pose: &[[f64; 4]; 3],
    values: &dyn Fn(&str) -> Option<f64>,
) -> Result<Characteristic, Refusal> {
    super::applies(problem)?;
    let chain = Chain::of(problem, values)?;
    let target = pose_matrix(pose);
    let mut tried = Vec::new();
    for (first, &starting) in STARTING.iter().enumerate().take(chain.g.len()) {
        let l = Loop::start(&chain, &target, first);
        let s = match system(&l) {
            Ok(s) => s,
            Err(why) => {
                tried.push(format!("{starting}: {why}"));
                continue;
            }
        };
        let p0 = l.prismatic[0];
        let unknown = &problem.unknowns[l.order[0]];
        let labels = |system: String| (system, starting, unknown.name.as_str());
        if let Some((_, r)) = reduced_of(&s)
            && let Some(square) = r.square(p0)
        {
            let a = r.a();
            let system = format!("det C(x1) (A1-18), C {a}×{a}: the reduced system of (A1-17), Σ not needed");
            let genuine = |z: Complex<f64>| {
                let m = r.dr[0].nrows();
                let dr = DMatrix::from_fn(m, a, |i, j| {
                    let w = half_angle_basis(p0, z);
                    w[0] * r.dr[0][(i, j)] + w[1] * r.dr[1][(i, j)] + w[2] * r.dr[2][(i, j)]
                });
                let sv = dr.singular_values();
                sv.min() / sv.max()
            };
            return Ok(polynomial_of(&square.c, &genuine, labels(system), p0));
        }
        let n = left_null_space(&s.b);
        let d: [DMatrix<f64>; 3] = std::array::from_fn(|i| &n * &s.a[i]);
        let e = e_of_d(&d, &x1_of_x2((l.prismatic[1], l.prismatic[2])), p0);
        let sigma: [DMatrix<f64>; 3] = std::array::from_fn(|k| sigma_of_e(&e[k]));
        let at = |x: f64| &sigma[0] + &sigma[1] * x + &sigma[2] * (x * x);
        if sigma[0].nrows() != 12 || rank(&at(0.6180)).max(rank(&at(-1.3097))) < 12 {
            tried.push(format!(
                "{}: Σ ({}×12) is singular for every x1 (dependent columns, more than 6 independent ones)",
                starting,
                sigma[0].nrows()
            ));
            continue;
        }
        let system = "det Σ(x1) (A1-15), Σ 12×12 of (A1-13)".to_string();
        return Ok(polynomial_of(&sigma, &|_| 0.0, labels(system), p0));
    }
    Err(Refusal {
        obstacle: format!("no starting equation gives a characteristic polynomial: {}", tried.join("; ")),
        hint: Some(
            "`robotc eval --model ragn` finds the solutions by the projected pencil of the numeric method".to_string(),
        ),
    })
}

/// σmin/σmax of the whole reduced system DR(z) at a root z of det C (A1-18): near 0 at a root
/// of the system, not at one that the elimination of rows brought.
type Genuine<'a> = dyn Fn(Complex<f64>) -> f64 + 'a;

/// A root of the polynomial is kept below this ratio: the companion matrix splits a multiple
/// root (several solutions sharing θ1) by ~ε^(1/k), and σmin grows with the split.
const LOOSE: f64 = 1e-3;

/// An eigenvalue of the pencil (accurate, a multiple root included) is a value below this.
const TIGHT: f64 = 1e-6;

/// An eigenvalue beyond this in magnitude is at infinity (a prismatic first joint has none
/// there): the Möbius map of the eigenproblem puts x = ∞ at y = 0, where rounding leaves
/// |x| of order 1/√ε.
const FAR: f64 = 1e5;

/// det (P0 + P1 x + P2 x²) as a [`Characteristic`]; the roots that `genuine` rejects are
/// divided out with the spurious factor (1 + x²)^k.
fn polynomial_of(
    p: &[DMatrix<f64>; 3],
    genuine: &Genuine,
    labels: (String, &str, &str),
    prismatic: bool,
) -> Characteristic {
    let (system, starting, variable) = labels;
    let n = p[0].nrows();
    let count = 2 * n + 1;
    let unit = |k: usize| Complex::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / count as f64);
    let at = |x: Complex<f64>| {
        DMatrix::from_fn(n, n, |r, c| Complex::new(p[0][(r, c)], 0.0) + x * p[1][(r, c)] + x * x * p[2][(r, c)])
    };
    let dets: Vec<Complex<f64>> = (0..count).map(|k| at(unit(k)).determinant()).collect();
    // the inverse DFT: coefficient j of x^j
    let mut low_first: Vec<f64> = (0..count)
        .map(|j| {
            let sum: Complex<f64> = dets.iter().enumerate().map(|(k, d)| d * unit((j * k) % count).conj()).sum();
            sum.re / count as f64
        })
        .collect();
    let scale = low_first.iter().fold(0.0f64, |m, c| m.max(c.abs()));
    for c in low_first.iter_mut() {
        *c /= scale;
    }
    let mut determinant: Vec<f64> = low_first.into_iter().rev().collect();
    let lead = determinant.iter().position(|c| c.abs() > 1e-9).unwrap_or(determinant.len());
    determinant.drain(..lead);
    let (halved, spurious) = without_spurious(&determinant);
    let (factor, eliminated) = without_rejected(&halved, genuine);
    // the values from the eigenvalues of the pencil: a multiple root of det P that is a
    // semisimple eigenvalue (several solutions with one θ1) stays well conditioned there
    let mut values: Vec<f64> = Vec::new();
    for root in real_eigenvalues(p) {
        let (v, z) = match root {
            Root::Finite(x) if prismatic && x.abs() > FAR => continue,
            Root::Finite(x) => (if prismatic { x } else { wrap(2.0 * x.atan()) }, Complex::new(x, 0.0)),
            Root::Infinite if !prismatic => (std::f64::consts::PI, Complex::new(f64::INFINITY, 0.0)),
            Root::Infinite => continue,
        };
        let known = values.iter().any(|w| (if prismatic { w - v } else { wrap(w - v) }).abs() <= 1e-7);
        if !known && (z.re.is_infinite() || genuine(z) <= TIGHT) {
            values.push(v);
        }
    }
    values.sort_by(f64::total_cmp);
    let (roots, _) = real_roots(&factor);
    Characteristic {
        system,
        starting: starting.to_string(),
        variable: variable.to_string(),
        prismatic,
        order: n,
        determinant,
        at_infinity: lead,
        spurious,
        eliminated,
        factor,
        roots,
        values,
    }
}

/// `poly` (highest degree first) without its roots that `genuine` rejects at [`LOOSE`], and
/// their number: the product of (x − z) over the roots kept (the companion matrix's
/// eigenvalues), times the leading coefficient.
fn without_rejected(poly: &[f64], genuine: &Genuine) -> (Vec<f64>, usize) {
    let d = poly.len().saturating_sub(1);
    if d == 0 {
        return (poly.to_vec(), 0);
    }
    let mut companion = DMatrix::<f64>::zeros(d, d);
    for k in 0..d {
        companion[(0, k)] = -poly[k + 1] / poly[0];
        if k + 1 < d {
            companion[(k + 1, k)] = 1.0;
        }
    }
    // nalgebra's `complex_eigenvalues` iterates until convergence: cap the iterations
    let Some(schur) = Schur::try_new(companion, f64::EPSILON, 10_000) else {
        return (poly.to_vec(), 0);
    };
    let roots = schur.complex_eigenvalues();
    let kept: Vec<Complex<f64>> = roots.iter().copied().filter(|&z| genuine(z) <= LOOSE).collect();
    if kept.len() == d {
        return (poly.to_vec(), 0);
    }
    let mut product = vec![Complex::new(poly[0], 0.0)];
    for z in &kept {
        // product · (x − z), highest degree first
        let mut next = product.clone();
        next.push(Complex::new(0.0, 0.0));
        for (i, c) in product.iter().enumerate() {
            next[i + 1] -= c * z;
        }
        product = next;
    }
    (product.iter().map(|c| c.re).collect(), d - kept.len())
}

/// (1, C, S)·(1 + x²) at a complex half-angle tangent x (C = (1 − x²)/(1 + x²), S = 2x/(1 + x²)),
/// or (1, r, r²) at r = x.
fn half_angle_basis(prismatic: bool, x: Complex<f64>) -> [Complex<f64>; 3] {
    let one = Complex::new(1.0, 0.0);
    if prismatic { [one, x, x * x] } else { [one + x * x, one - x * x, x * 2.0] }
}

/// `poly` (highest degree first) divided by (1 + x²) as long as the remainder vanishes (to
/// 1e-8 of its largest coefficient), and the number of divisions.
fn without_spurious(poly: &[f64]) -> (Vec<f64>, usize) {
    let mut p = poly.to_vec();
    let mut k = 0;
    while p.len() >= 3 {
        let scale = p.iter().fold(0.0f64, |m, c| m.max(c.abs()));
        // p = q (x² + 1) + r: q_i = p_i − q_{i−2}
        let d = p.len() - 1;
        let mut q = vec![0.0; d - 1];
        for i in 0..d - 1 {
            q[i] = p[i] - if i >= 2 { q[i - 2] } else { 0.0 };
        }
        let r1 = p[d - 1] - if d >= 3 { q[d - 3] } else { 0.0 };
        let r0 = p[d] - q[d - 2];
        if r1.abs().max(r0.abs()) > 1e-8 * scale {
            break;
        }
        p = q;
        k += 1;
    }
    (p, k)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spurious_factor_is_divided_out() {
        // (x − 2)(x + 0.5)(x² + 1)² = (x² − 1.5x − 1)(x⁴ + 2x² + 1)
        let p = [1.0, -1.5, 1.0, -3.0, -1.0, -1.5, -1.0];
        let (q, k) = without_spurious(&p);
        assert_eq!(k, 2);
        assert_eq!(q.len(), 3);
        for (a, b) in q.iter().zip([1.0, -1.5, -1.0]) {
            assert!((a - b).abs() < 1e-12, "{q:?}");
        }
    }

    #[test]
    fn a_diagonal_matrix_polynomial_has_the_product_of_its_entries() {
        // diag(x² + 1, 2x − 1, x + 3): det = 2x⁴ + 5x³ − x² + 5x − 3 … with one (1 + x²)
        let d = |v: [f64; 3]| DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&v));
        let p = [d([1.0, -1.0, 3.0]), d([0.0, 2.0, 1.0]), d([1.0, 0.0, 0.0])];
        let c = polynomial_of(&p, &|_| 0.0, (String::new(), "", "t1"), false);
        assert_eq!(c.spurious, 1);
        assert_eq!(c.at_infinity, 2);
        assert_eq!(c.degree(), 2);
        let want = [0.5, -3.0];
        for (x, w) in c.roots.iter().zip([-3.0, 0.5]) {
            assert!((x - w).abs() < 1e-10, "{:?} vs {want:?}", c.roots);
        }
        assert_eq!(c.values.len(), 3, "two roots and θ1 = π: {:?}", c.values);
    }
}
