//! The dynamic coefficients of the Lagrange model (guide 3.3, appendix 2, 5.7.2: `lag`), for
//! serial and tree robots (the equivalent tree of a closed loop), with a fixed base:
//!
//! ```text
//! Γ = A q̈ + B q̇q̇ + C q̇² + Q                                            (A2.1)
//! q̇q̇ = [q̇1q̇2 … q̇1q̇n  q̇2q̇3 … q̇n−1q̇n]ᵀ,   q̇² = [q̇1² … q̇n²]ᵀ
//! ```
//!
//! # The algorithm
//!
//! A is the inertia matrix of the composite-link algorithm
//! ([`inertia_matrix`](super::inertia_matrix), the generalized links of 3.6.1, with IAj on the
//! diagonal unless [`Terms`] leaves it out). B and C are obtained by exact symbolic
//! differentiation of its entries with respect to the joint variables (A2.2), (A2.3):
//!
//! ```text
//! B(i,j,k) = ∂A(i,j)/∂qk + ∂A(i,k)/∂qj − ∂A(j,k)/∂qi        (j < k)      (A2.2)
//! C(i,j)   = ∂A(i,j)/∂qj − ½ ∂A(j,j)/∂qi                                  (A2.3)
//! ```
//!
//! rather than by the customized b(i,j,k) of A2.2 (whose case formulas the guide's text does
//! not give reliably). Q = ∂U/∂q with U = −gᵀ Σj (0Aj jMSj + 0Pj Mj) (A2.4) is written, as
//! appendix 2 does, through the generalized links: 0Aj does not depend on the variables of
//! the links after j and ∂(0Aj)/∂θj = 0Aj [z]^, ∂(0Pj)/∂rj = 0aj, so
//!
//! ```text
//! Q(j) = −gᵀ 0Aj (σ̄j [−MY+j  MX+j  0]ᵀ + σj [0  0  M+j]ᵀ)
//! ```
//!
//! with g the gravity in frame 0. The motion of the base (5.4.1.3) and the wrench of the links
//! on the environment are not part of this model; friction is only in the optional torques.
//!
//! # Names
//!
//! The indices are the joints of the equivalent tree in frame order, written with their frame
//! numbers (as `GAMj` and `Aij` are), with `_` between the indices when one has two digits:
//!
//! - `Aij` (`Ai_j`), i ≥ j: the lower triangle of A (A is symmetric);
//! - `Bijk` (`Bi_j_k`), j < k: the coefficient of q̇jq̇k in Γi;
//! - `Cij` (`Ci_j`): the coefficient of q̇j² in Γi (`Cii` = 0);
//! - `Qj`: the gravity torque of joint j;
//! - `GAMj`, only when `select` names them (`GAM*`, `GAM3`): SYMORO+'s `.lag` gives the
//!   coefficients only; the torque Γj = (A q̈)j + (B q̇q̇)j + (C q̇²)j + Qj + FSj sign(q̇j) +
//!   FVj q̇j (IAj q̈j is in A) is the Newton–Euler `GAMj` of a fixed base without wrench.
//!
//! The intermediates are those of [`inertia_matrix`](super::inertia_matrix) (A2.3: `XXPj` …
//! `MPj`, `ASkj`, `AJrsj`, `AJArsj`), and `PMArsj` for the elements of 0Aj (A2.3).

use std::collections::HashMap;

use robotc_ir::{Expr, Robot};
use robotc_symbolic::{ExprId, Graph, Node, SymbolId};

use super::inertia_matrix::{Named, inertia_matrix};
use super::{LinkParams, Terms, tree_joints};
use crate::geometric::{FrameId, Mat4, transform};
use crate::kinematic::velocities::named_listing;
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::{AngleSums, ModelOptions};

/// ∂e/∂s, with `memo` the derivatives already known for this `s`.
fn partial(g: &mut Graph, e: ExprId, s: SymbolId, memo: &mut HashMap<ExprId, ExprId>) -> ExprId {
    robotc_symbolic::derivative(g, e, &mut |g, x| g.int(i64::from(x == s)), memo)
}

/// The name `{prefix}` followed by `indices`, separated by `_` when one has two digits.
fn label(prefix: &str, indices: &[usize]) -> String {
    let sep = if indices.iter().all(|&i| i < 10) { "" } else { "_" };
    let parts: Vec<String> = indices.iter().map(|i| i.to_string()).collect();
    format!("{prefix}{}", parts.join(sep))
}

/// The coefficients of `robot` in `g`: the outputs `Aij`, `Bijk`, `Cij`, `Qj` (module docs)
/// and the names of the intermediates; then Γj, by joint, for the optional `GAMj`.
fn coefficients(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    terms: Terms,
    sums: AngleSums,
) -> (Named, Named, Vec<(usize, ExprId)>) {
    let (a_out, mut names) = inertia_matrix(robot, g, symbols, terms);
    let joints = tree_joints(robot);
    let n = joints.len();
    let zero = g.int(0);
    let a_name: HashMap<String, ExprId> = a_out.iter().cloned().collect();
    // A as a full symmetric matrix, by joint index
    let a: Vec<Vec<ExprId>> = (0..n)
        .map(|r| {
            (0..n)
                .map(|c| {
                    let (hi, lo) = if r >= c { (joints[r].0, joints[c].0) } else { (joints[c].0, joints[r].0) };
                    a_name.get(&label("A", &[hi, lo])).copied().unwrap_or(zero)
                })
                .collect()
        })
        .collect();
    // the joint variables and their derivatives: d[k][r][c] = ∂A(r,c)/∂qk
    let vars: Vec<(SymbolId, ExprId, ExprId)> = joints
        .iter()
        .map(|&(j, _)| {
            let v = robot.frame(j).expect("frame").joint.as_ref().expect("joint");
            let q = lower_expr(g, &Expr::sym(&v.q), symbols);
            let Node::Sym(s) = *g.node(q) else { panic!("the joint variable {} is a symbol", v.q) };
            let qp = lower_expr(g, &Expr::sym(&v.qp), symbols);
            let qdp = lower_expr(g, &Expr::sym(&v.qdp), symbols);
            (s, qp, qdp)
        })
        .collect();
    let d: Vec<Vec<Vec<ExprId>>> = vars
        .iter()
        .map(|&(s, _, _)| {
            let mut memo = HashMap::new();
            let lower: Vec<Vec<ExprId>> =
                (0..n).map(|r| (0..=r).map(|c| partial(g, a[r][c], s, &mut memo)).collect()).collect();
            (0..n).map(|r| (0..n).map(|c| if r >= c { lower[r][c] } else { lower[c][r] }).collect()).collect()
        })
        .collect();
    let mut outputs = a_out;
    let mut torque: Vec<Vec<ExprId>> = vec![Vec::new(); n];
    // (A2.2)
    for i in 0..n {
        for j in 0..n {
            for k in j + 1..n {
                let neg = g.neg(d[i][j][k]);
                let b = g.add(&[d[k][i][j], d[j][i][k], neg]);
                outputs.push((label("B", &[joints[i].0, joints[j].0, joints[k].0]), b));
                let qq = g.mul2(vars[j].1, vars[k].1);
                torque[i].push(g.mul2(b, qq));
            }
        }
    }
    // (A2.3)
    let half = g.rat(1, 2);
    for i in 0..n {
        for j in 0..n {
            let h = g.mul2(half, d[i][j][j]);
            let c = g.sub(d[j][i][j], h);
            outputs.push((label("C", &[joints[i].0, joints[j].0]), c));
            let q2 = g.pow(vars[j].1, 2);
            torque[i].push(g.mul2(c, q2));
        }
    }
    // (A2.4) through the generalized links: 0Aj by composition
    let composite: HashMap<String, ExprId> = names.iter().cloned().collect();
    let gravity: Vec<ExprId> = robot.gravity.iter().map(|e| lower_expr(g, e, symbols)).collect();
    let mut base_to: HashMap<usize, Mat4> = HashMap::new();
    for f in robot.frames.iter().filter(|f| f.role == robotc_ir::FrameRole::Tree) {
        let t = transform(robot, g, f.j as FrameId);
        let t0 = match base_to.get(&f.ant) {
            Some(p) => p.mul(g, &t),
            None => t,
        };
        let t0 = if sums == AngleSums::Contracted { t0.contracted(g) } else { t0 };
        for r in 0..3 {
            for s in 0..3 {
                names.push((format!("PMA{}{}{}", r + 1, s + 1, f.j), t0.m[r][s]));
            }
        }
        base_to.insert(f.j, t0);
    }
    for (idx, &(j, prismatic)) in joints.iter().enumerate() {
        let t0 = &base_to[&j];
        let get = |n: &str| composite[&format!("{n}P{j}")];
        let local: [ExprId; 3] = if prismatic {
            [zero, zero, get("M")]
        } else {
            let my = get("MY");
            [g.neg(my), get("MX"), zero]
        };
        let mut ts = Vec::new();
        for (row, &gr) in t0.m.iter().zip(&gravity) {
            for (&e, &l) in row.iter().zip(&local) {
                ts.push(g.mul(&[gr, e, l]));
            }
        }
        let sum = g.add(&ts);
        let q = g.neg(sum);
        outputs.push((label("Q", &[j]), q));
        torque[idx].push(q);
    }
    let mut gam = Vec::new();
    for (i, &(j, _)) in joints.iter().enumerate() {
        let mut ts = std::mem::take(&mut torque[i]);
        for (c, v) in vars.iter().enumerate() {
            ts.push(g.mul2(a[i][c], v.2));
        }
        let p = LinkParams::of_frame(robot, j, g, symbols, terms);
        let sign = g.sign(vars[i].1);
        ts.push(g.mul2(p.fs, sign));
        ts.push(g.mul2(p.fv, vars[i].1));
        gam.push((j, g.add(&ts)));
    }
    (outputs, names, gam)
}

/// The `lag` model (5.7.2): the dynamic coefficients `Aij`, `Bijk`, `Cij`, `Qj` of the
/// equivalent tree (module docs), and the torques `GAMj` when `select` names them.
pub fn lagrange_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let (mut outputs, names, gam) = coefficients(robot, &mut g, &symbols, terms, options.angle_sums);
    if select.iter().any(|p| p.starts_with("GAM")) {
        outputs.extend(gam.into_iter().map(|(j, e)| (format!("GAM{j}"), e)));
    }
    named_listing(g, &symbols, names, outputs, select)
}
