//! One-parameter families among the solutions of the numeric general method (`ragn`): at a
//! singular pose (a singular wrist, θ5 = 0; the wrist centre on the first axis) the solutions
//! are not isolated, and the roots of det Σ(x1) (A1-15) give only some members of a family. A
//! solution whose Jacobian of the 12 pose equations has a rank below 6 is tested: its free joint
//! is the first whose motion along the null direction is not negligible; the family is followed
//! (continuation: predictor along the null direction, then Gauss–Newton on the five other
//! joints with that one held) to the free joint + 0.5 (a true family, not a double root where
//! the rank drops at one point only) and to the free joint = 0, where it is reported as the
//! closed forms report a family ([`Solution::free`]). Two solutions of a rank-deficient
//! Jacobian within [`MERGED`] of each other (a double root split by rounding) are one.

use nalgebra::{DMatrix, DVector, Matrix4};

use super::super::solve::wrap;
use super::super::{SAME, Solution};
use super::chain::Chain;

/// The Jacobian is rank-deficient when σmin ≤ SINGULAR·σmax.
const SINGULAR: f64 = 1e-6;

/// Two solutions of a rank-deficient Jacobian this close (each joint, angles modulo 2π) are
/// one double root.
pub const MERGED: f64 = 1e-6;

/// The length of one continuation step of the free joint.
const STEP: f64 = 0.25;

/// The probe: a family reaches the free joint + PROBE.
const PROBE: f64 = 0.5;

/// The solutions `found` (each reproducing `target`), families recognised and reported once with
/// their free joint at 0, double roots merged.
pub(crate) fn classify(chain: &Chain, target: &Matrix4<f64>, found: Vec<Vec<f64>>) -> Vec<Solution> {
    let mut out: Vec<(Solution, bool)> = Vec::new();
    for q in found {
        let (solution, singular) = match null_direction(chain, &q, target) {
            None => (Solution { values: q, free: Vec::new() }, false),
            Some(v) => match family(chain, &q, &v, target) {
                Some(s) => (s, true),
                None => (Solution { values: q, free: Vec::new() }, true),
            },
        };
        let tolerance = |other_singular: bool| if singular && other_singular { MERGED } else { SAME };
        let duplicate = out.iter().any(|(s, other)| {
            s.free == solution.free && distance(chain, &s.values, &solution.values) <= tolerance(*other)
        });
        if !duplicate {
            out.push((solution, singular));
        }
    }
    out.into_iter().map(|(s, _)| s).collect()
}

fn distance(chain: &Chain, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .zip(&chain.prismatic)
        .map(|((x, y), &p)| (if p { x - y } else { wrap(x - y) }).abs())
        .fold(0.0, f64::max)
}

/// The unit null vector of the Jacobian at `q` when its rank is below 6.
fn null_direction(chain: &Chain, q: &[f64], target: &Matrix4<f64>) -> Option<DVector<f64>> {
    let (_, jac) = chain.residual(q, target);
    let svd = jac.svd(false, true);
    let s = &svd.singular_values;
    let (k, min) = s.iter().copied().enumerate().min_by(|a, b| a.1.total_cmp(&b.1))?;
    if min > SINGULAR * s.max() {
        return None;
    }
    let vt = svd.v_t?;
    Some(vt.row(k).transpose())
}

/// The family through `q` along `v`, at its free joint = 0; `None` when it is not one.
fn family(chain: &Chain, q: &[f64], v: &DVector<f64>, target: &Matrix4<f64>) -> Option<Solution> {
    let most = v.amax();
    let k = (0..v.len()).find(|&i| v[i].abs() > 1e-3 * most)?;
    // the probe, then the free joint to 0 (from q: the nearer way round for an angle)
    follow(chain, q, k, q[k] + PROBE, target)?;
    let to = if chain.prismatic[k] { 0.0 } else { q[k] - wrap(q[k]) };
    let mut at = follow(chain, q, k, to, target)?;
    at[k] = 0.0;
    for (x, &p) in at.iter_mut().zip(&chain.prismatic) {
        if !p {
            *x = wrap(*x);
        }
    }
    Some(Solution { values: at, free: vec![k] })
}

/// Follows the solutions with joint k held, from `q` to q_k = `to`, in steps of at most
/// [`STEP`]; the point reached, or `None` when a step does not converge.
fn follow(chain: &Chain, q: &[f64], k: usize, to: f64, target: &Matrix4<f64>) -> Option<Vec<f64>> {
    let steps = ((to - q[k]).abs() / STEP).ceil().max(1.0) as usize;
    let mut x = q.to_vec();
    let start = q[k];
    for i in 1..=steps {
        let value = start + (to - start) * i as f64 / steps as f64;
        // predictor: along the tangent of the family (the null direction), scaled to the step
        if let Some(v) = null_direction(chain, &x, target).filter(|v| v[k].abs() > 1e-9) {
            let t = (value - x[k]) / v[k];
            for (xi, vi) in x.iter_mut().zip(v.iter()) {
                *xi += t * vi;
            }
        }
        x[k] = value;
        x = held(chain, &x, k, target)?;
    }
    Some(x)
}

/// Gauss–Newton on the 12 pose equations in the five joints other than k; `None` unless the
/// pose is reproduced to 1e-12.
fn held(chain: &Chain, q: &[f64], k: usize, target: &Matrix4<f64>) -> Option<Vec<f64>> {
    let mut q = q.to_vec();
    for _ in 0..30 {
        let (r, jac) = chain.residual(&q, target);
        if r.amax() < 1e-13 {
            return Some(q);
        }
        let others: Vec<usize> = (0..q.len()).filter(|&i| i != k).collect();
        let j = DMatrix::from_fn(12, others.len(), |row, c| jac[(row, others[c])]);
        let step = j.svd(true, true).solve(&r, 1e-12).ok()?;
        for (c, &i) in others.iter().enumerate() {
            q[i] -= step[c];
        }
    }
    let (r, _) = chain.residual(&q, target);
    (r.amax() < 1e-12).then_some(q)
}
