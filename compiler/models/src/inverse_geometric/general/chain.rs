//! The chain of a [`Problem`] in numbers: U0 = G1 J1(q1) G2 J2(q2) … G6 J6(q6), each Gk a
//! constant rigid transform and Jk the joint's screw about z (Rz(θ) or Tz(r)), and the
//! Gauss–Newton polish of a candidate on the 12 equations of the pose.
//!
//! A factor Fk of the problem is Ck Rz(qk + γ) Tz(r) (revolute) or Ck Rz(θ) Tz(qk + b)
//! (prismatic), with Ck constant: the screw after Rz(qk) commutes with it, so Fk(qk) =
//! Fk(0) J(qk) and Gk = Fk(0). This is checked at a random value of each joint.

use nalgebra::{DMatrix, DVector, Matrix4, Vector3};
use robotc_symbolic::{Node, SymbolId, evaluate};

use super::super::{Problem, Refusal};

/// The numeric chain of a problem.
#[derive(Clone, Debug)]
pub(crate) struct Chain {
    /// G1 … G6.
    pub g: Vec<Matrix4<f64>>,
    /// σk = 1.
    pub prismatic: Vec<bool>,
}

/// Rz(q) or Tz(q).
pub(crate) fn joint(prismatic: bool, q: f64) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    if prismatic {
        m[(2, 3)] = q;
    } else {
        let (s, c) = q.sin_cos();
        m[(0, 0)] = c;
        m[(0, 1)] = -s;
        m[(1, 0)] = s;
        m[(1, 1)] = c;
    }
    m
}

/// d/dq of [`joint`].
fn joint_derivative(prismatic: bool, q: f64) -> Matrix4<f64> {
    let mut m = Matrix4::zeros();
    if prismatic {
        m[(2, 3)] = 1.0;
    } else {
        let (s, c) = q.sin_cos();
        m[(0, 0)] = -s;
        m[(0, 1)] = -c;
        m[(1, 0)] = c;
        m[(1, 1)] = -s;
    }
    m
}

/// The inverse of a rigid transform.
pub(crate) fn rigid_inverse(m: &Matrix4<f64>) -> Matrix4<f64> {
    let r = m.fixed_view::<3, 3>(0, 0).transpose();
    let p: Vector3<f64> = -(r * m.fixed_view::<3, 1>(0, 3));
    let mut out = Matrix4::identity();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    out.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
    out
}

/// The 4×4 matrix of the three rows of a pose.
pub(crate) fn pose_matrix(rows: &[[f64; 4]; 3]) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    for (r, row) in rows.iter().enumerate() {
        for (s, v) in row.iter().enumerate() {
            m[(r, s)] = *v;
        }
    }
    m
}

impl Chain {
    /// The chain of `problem`, its parameters from the graph or `values`. A symbol of a factor
    /// without a value (other than the unknowns) is a refusal naming every such symbol
    /// (5.5.4: the geometric parameters must be numeric).
    pub fn of(problem: &Problem, values: &dyn Fn(&str) -> Option<f64>) -> Result<Chain, Refusal> {
        let g = &problem.graph;
        let value = |s: SymbolId| {
            let info = g.symbol_info(s);
            values(&info.name).or(info.value)
        };
        let missing = symbols_without_value(problem, &value);
        if !missing.is_empty() {
            return Err(Refusal {
                obstacle: format!(
                    "the numeric general method needs numeric geometric parameters: {} {} no value (5.5.4)",
                    missing.iter().map(|m| format!("`{m}`")).collect::<Vec<_>>().join(", "),
                    if missing.len() == 1 { "has" } else { "have" }
                ),
                hint: Some("give them values, or use `--model rag` for the symbolic matrices".to_string()),
            });
        }
        let factor_at = |k: usize, q: f64| -> Result<Matrix4<f64>, Refusal> {
            let roots: Vec<_> = problem.factors[k].m.iter().flatten().copied().collect();
            let lookup = |s| if s == problem.unknowns[k].symbol { Some(q) } else { value(s) };
            let v = evaluate(g, &roots, &lookup).map_err(|e| Refusal { obstacle: e.to_string(), hint: None })?;
            Ok(pose_matrix(&std::array::from_fn(|r| std::array::from_fn(|s| v[r * 4 + s]))))
        };
        let mut chain = Chain { g: Vec::new(), prismatic: Vec::new() };
        for (k, u) in problem.unknowns.iter().enumerate() {
            let gk = factor_at(k, 0.0)?;
            let q = 0.7318;
            let direct = factor_at(k, q)?;
            if (direct - gk * joint(u.prismatic, q)).abs().max() > 1e-12 * (1.0 + gk.abs().max()) {
                return Err(Refusal {
                    obstacle: format!(
                        "the factor of `{}` is not a constant transform times a screw of its joint about z",
                        u.name
                    ),
                    hint: None,
                });
            }
            chain.g.push(gk);
            chain.prismatic.push(u.prismatic);
        }
        Ok(chain)
    }

    /// The 12 residuals of the pose (rows 1–3 of forward(q) − target) and their Jacobian.
    pub(crate) fn residual(&self, q: &[f64], target: &Matrix4<f64>) -> (DVector<f64>, DMatrix<f64>) {
        let n = self.g.len();
        let mut prefix = vec![Matrix4::<f64>::identity(); n + 1];
        for k in 0..n {
            prefix[k + 1] = prefix[k] * self.g[k] * joint(self.prismatic[k], q[k]);
        }
        let mut suffix = vec![Matrix4::<f64>::identity(); n + 1];
        for k in (0..n).rev() {
            suffix[k] = self.g[k] * joint(self.prismatic[k], q[k]) * suffix[k + 1];
        }
        let t = prefix[n];
        let r = DVector::from_fn(12, |i, _| t[(i / 4, i % 4)] - target[(i / 4, i % 4)]);
        let mut jac = DMatrix::zeros(12, n);
        for k in 0..n {
            let d = prefix[k] * self.g[k] * joint_derivative(self.prismatic[k], q[k]) * suffix[k + 1];
            for i in 0..12 {
                jac[(i, k)] = d[(i / 4, i % 4)];
            }
        }
        (r, jac)
    }

    /// A few Gauss–Newton steps from `q` on the 12 equations of the pose; the point reached
    /// and its largest residual.
    pub fn polish(&self, q: &[f64], target: &Matrix4<f64>) -> (Vec<f64>, f64) {
        let mut q = q.to_vec();
        let mut best = f64::INFINITY;
        for k in 0..30 {
            let (r, jac) = self.residual(&q, target);
            let err = r.amax();
            if !err.is_finite() {
                return (q, f64::INFINITY);
            }
            if err < 1e-15 || (err >= best && err < 1e-13) || (k >= 10 && err > 1e-3) {
                break;
            }
            best = best.min(err);
            let Ok(step) = jac.svd(true, true).solve(&r, 1e-12) else {
                break;
            };
            for (x, s) in q.iter_mut().zip(step.iter()) {
                *x -= s;
            }
        }
        let (r, _) = self.residual(&q, target);
        (q, r.amax())
    }
}

/// The symbols the factors read, other than the unknowns, that have no value: the symbolic
/// geometric parameters (in the order met).
pub(crate) fn symbols_without_value(problem: &Problem, value: &dyn Fn(SymbolId) -> Option<f64>) -> Vec<String> {
    let g = &problem.graph;
    let mut seen = std::collections::HashSet::new();
    let mut stack: Vec<_> = problem.factors.iter().flat_map(|f| f.m.iter().flatten().copied()).collect();
    let mut out = Vec::new();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        match g.node(e) {
            Node::Sym(s) => {
                let name = &g.symbol_info(*s).name;
                if !problem.unknowns.iter().any(|u| u.symbol == *s) && value(*s).is_none() && !out.contains(name) {
                    out.push(name.clone());
                }
            }
            _ => stack.extend(g.children(e)),
        }
    }
    out.sort();
    out
}
