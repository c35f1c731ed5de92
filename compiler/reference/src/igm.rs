//! An independent dense numeric search for the inverse geometric model, to check the IGM
//! solvers: from many random joint configurations, Levenberg–Marquardt iterations on the twelve
//! equations 0Tj(q) = target of the plain forward kinematics ([`Model::transform`]), with a
//! central-difference Jacobian; the converged points (every element within 1e-10 of the
//! target), revolute values wrapped into (−π, π], are kept once each (within 1e-6).
//!
//! It shares nothing with the symbolic or closed-form solvers: no elimination, no polynomial,
//! only the forward model. A dense search can miss a solution whose basin of attraction is
//! small, so a test compares in one direction: every solution it finds must be found by the
//! solver under test.

use std::f64::consts::PI;

use nalgebra::{DMatrix, DVector, Matrix4};

use crate::Model;

/// The options of [`Model::igm_search`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Search {
    /// The number of random starting configurations.
    pub starts: usize,
    /// The seed of the random starts.
    pub seed: u64,
    /// Prismatic joints start in [−reach, reach].
    pub reach: f64,
}

/// Converged: every element of the pose within this.
pub const CONVERGED: f64 = 1e-10;

/// Two solutions are one when every joint value differs by at most this (angles modulo 2π).
pub const DISTINCT: f64 = 1e-6;

fn wrap(x: f64) -> f64 {
    let y = (x + PI).rem_euclid(2.0 * PI) - PI;
    if y <= -PI { y + 2.0 * PI } else { y }
}

impl Model {
    /// Whether each joint of the joint vector is prismatic (it moves r).
    pub fn prismatic_joints(&self) -> Vec<bool> {
        let mut out = vec![false; self.dof()];
        for b in &self.bodies {
            if let Some(k) = b.dof {
                out[k] = b.s_r != 0.0;
            }
        }
        out
    }

    /// The twelve residuals of rows 1–3 of 0Tj(q) − target.
    fn pose_residual(&self, q: &[f64], j: usize, target: &Matrix4<f64>) -> DVector<f64> {
        let t = self.transform(q, j);
        DVector::from_fn(12, |i, _| t[(i / 4, i % 4)] - target[(i / 4, i % 4)])
    }

    /// Every configuration q (the whole joint vector) the search finds with 0Tj(q) = target.
    pub fn igm_search(&self, j: usize, target: &Matrix4<f64>, search: &Search) -> Vec<Vec<f64>> {
        let prismatic = self.prismatic_joints();
        let mut state = search.seed | 1;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut found: Vec<Vec<f64>> = Vec::new();
        for _ in 0..search.starts {
            let start: Vec<f64> = prismatic
                .iter()
                .map(|&p| if p { (2.0 * uniform() - 1.0) * search.reach } else { (2.0 * uniform() - 1.0) * PI })
                .collect();
            let Some(q) = self.levenberg_marquardt(start, j, target) else { continue };
            let q: Vec<f64> = q.iter().zip(&prismatic).map(|(&v, &p)| if p { v } else { wrap(v) }).collect();
            let same = |a: &[f64]| {
                a.iter().zip(&q).zip(&prismatic).all(|((x, y), &p)| (if p { x - y } else { wrap(x - y) }).abs() <= DISTINCT)
            };
            if !found.iter().any(|f| same(f)) {
                found.push(q);
            }
        }
        found
    }

    /// Levenberg–Marquardt from `q`: the point reached when it converges.
    fn levenberg_marquardt(&self, mut q: Vec<f64>, j: usize, target: &Matrix4<f64>) -> Option<Vec<f64>> {
        let n = q.len();
        let mut r = self.pose_residual(&q, j, target);
        let mut cost = r.norm_squared();
        let mut lambda = 1e-3;
        for iteration in 0..200 {
            if r.amax() <= CONVERGED {
                return Some(q);
            }
            if iteration == 60 && r.amax() > 1e-4 {
                return None;
            }
            let h = 1e-6;
            let mut jac = DMatrix::zeros(12, n);
            for k in 0..n {
                let (mut plus, mut minus) = (q.clone(), q.clone());
                plus[k] += h;
                minus[k] -= h;
                let d = (self.pose_residual(&plus, j, target) - self.pose_residual(&minus, j, target)) / (2.0 * h);
                jac.set_column(k, &d);
            }
            let jtj = jac.transpose() * &jac;
            let g = jac.transpose() * &r;
            loop {
                let mut m = jtj.clone();
                for k in 0..n {
                    m[(k, k)] += lambda * (1.0 + jtj[(k, k)]);
                }
                let step = m.lu().solve(&g)?;
                let trial: Vec<f64> = q.iter().zip(step.iter()).map(|(x, s)| x - s).collect();
                let rt = self.pose_residual(&trial, j, target);
                let ct = rt.norm_squared();
                if ct < cost {
                    (q, r, cost) = (trial, rt, ct);
                    lambda = (lambda / 3.0).max(1e-12);
                    break;
                }
                lambda *= 4.0;
                if lambda > 1e8 {
                    return None;
                }
            }
        }
        (r.amax() <= CONVERGED).then_some(q)
    }
}
