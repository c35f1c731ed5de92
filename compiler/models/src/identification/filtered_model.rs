//! The filtered dynamic identification model (guide 3.6.3.3, appendix 5, 5.8.4: `fdi`).
//!
//! By Lagrange's equation, Γ = d/dt(∂E/∂q̇) − ∂E/∂q + ∂U/∂q + friction (A5-3), and E and U are
//! linear in the parameters, so
//!
//! ```text
//! Γ = [d/dt D1(q, q̇) + D2(q, q̇)] K                              (A5-4)
//! D1 K = ∂E/∂q̇,   D2 K = −∂E/∂q + ∂U/∂q + FS sign(q̇) + FV q̇
//! ```
//!
//! Neither D1 nor D2 needs q̈: filtering both sides by F(s) = a²/(s+a)² gives
//! Γf = F'(D1) K + F(D2) K with F'(s) = a² s/(s+a)² (A5-6), (A5-7), the model `robotc identify
//! --model fdi` solves. Element i of the column of Kk is `DEPiKk` in D1 and `DLQiKk` in D2
//! (5.8.4).
//!
//! # The algorithm (appendix 5)
//!
//! The kinetic energy is E = Σ e K (A5-8): for link j, with jωj = [ω1 ω2 ω3]ᵀ, jVj = [V1 V2 V3]ᵀ
//! from the forward recursion of the velocities ([`link_motion`], fixed base),
//!
//! ```text
//! eXX = ½ω1²   eXY = ω1ω2   eXZ = ω1ω3   eYY = ½ω2²   eYZ = ω2ω3   eZZ = ½ω3²    (A5-10)
//! eMX = ω3V2 − ω2V3   eMY = ω1V3 − ω3V1   eMZ = ω2V1 − ω1V2   eM = ½ VᵀV   eIAj = ½ q̇j²
//! ```
//!
//! and its derivatives along x = qi or q̇i are the products of the appendix, ∂eXX/∂x = ω1
//! ∂ω1/∂x, ∂eMX/∂x = ∂ω3/∂x V2 + ω3 ∂V2/∂x − ∂ω2/∂x V3 − ω2 ∂V3/∂x, …, ∂eM/∂x = Vᵀ ∂V/∂x,
//! over ∂ω/∂x and ∂V/∂x. Those are the derivatives of the recursion's vectors, computed once
//! per joint variable along the recursion (the chain rule on its shared expressions,
//! [`robotc_symbolic::derivative`]): they are zero for the links before joint i, and ∂/∂q̇i
//! gives the appendix's σi jai − σ̄i (jai × jPi) and σ̄i jai.
//!
//! The potential energy is U = Σ u K with uMX = −gᵀ 0sj, uMY = −gᵀ 0nj, uMZ = −gᵀ 0aj,
//! uM = −gᵀ 0Pj, 0Tj = [0sj 0nj 0aj 0Pj]; for joint i on the path of link j (appendix 5):
//!
//! ```text
//! ∂0sj/∂qi = σ̄i 0ai × 0sj  (and 0nj, 0aj),   ∂0Pj/∂qi = σ̄i 0ai × (0Pj − 0Pi) + σi 0ai
//! ∂uMXj/∂qi = −σ̄i (g × 0ai)ᵀ 0sj,            ∂uMj/∂qi = −σ̄i (g × 0ai)ᵀ (0Pj − 0Pi) − σi gᵀ 0ai
//! ```
//!
//! Friction: DLQjFVj = q̇j, DLQjFSj = sign(q̇j); rotor inertia: DEPjIAj = q̇j. The model is that
//! of a fixed base (as `lag`): the base motion and the wrench of the links on the environment
//! (5.4.1.3) are not part of it.
//!
//! A column whose D1 and D2 are identically 0 (a parameter with no effect on Γ) is not an
//! output ([`IdentificationModel::dropped`]), nor are the elements that are identically 0.
//!
//! # Names
//!
//! The forward recursion's `Wkj`, `Vkj`, `WIkj`; the elements of 0Tj `T0Tjrs` (as `fgm`);
//! g × 0ai `GAkj`; the derivatives ∂(jωj)k/∂qi `WkjQi`, ∂(jVj)k/∂qi `VkjQi` and along q̇i
//! `WkjQPi`, `VkjQPi`; the outputs `DEPiP`, `DLQiP`.

use std::collections::HashMap;

use robotc_ir::{Expr, FrameRole, Robot};
use robotc_symbolic::{ExprId, Graph, Node, SymbolId};

use super::dynamic_model::{Column, IdentificationModel, standard_columns};
use super::parameters::Kind;
use crate::dynamic::{Terms, tree_joints};
use crate::geometric::{FrameId, Mat4, transform};
use crate::kinematic::velocities::{BaseMotion, Level, Vec3, cross, link_motion, named_listing};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::{AngleSums, ModelOptions};

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| n.is_zero())
}

fn dot(g: &mut Graph, a: &Vec3, b: &Vec3) -> ExprId {
    let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(a[k], b[k])).collect();
    g.add(&ts)
}

/// One joint of the equivalent tree.
struct Joint {
    frame: usize,
    prismatic: bool,
    q: SymbolId,
    qp_sym: SymbolId,
    qp: ExprId,
}

/// ∂e/∂x of the kinetic-energy coefficient of `kind` (A5-10) of a link with velocities
/// `w`, `v` and their derivatives `dw`, `dv` along x.
fn energy_derivative(g: &mut Graph, kind: Kind, w: &Vec3, v: &Vec3, dw: &Vec3, dv: &Vec3) -> ExprId {
    let prod = |g: &mut Graph, a: usize, b: usize| {
        // ∂(ωa ωb)/∂x
        let x = g.mul2(dw[a], w[b]);
        let y = g.mul2(w[a], dw[b]);
        g.add2(x, y)
    };
    // ∂(ωa Vb − ωb Va)/∂x
    let mixed = |g: &mut Graph, a: usize, b: usize| {
        let t1 = g.mul2(dw[a], v[b]);
        let t2 = g.mul2(w[a], dv[b]);
        let t3 = g.mul2(dw[b], v[a]);
        let t4 = g.mul2(w[b], dv[a]);
        let p = g.add2(t1, t2);
        let m = g.add2(t3, t4);
        g.sub(p, m)
    };
    match kind {
        Kind::XX => g.mul2(w[0], dw[0]),
        Kind::YY => g.mul2(w[1], dw[1]),
        Kind::ZZ => g.mul2(w[2], dw[2]),
        Kind::XY => prod(g, 0, 1),
        Kind::XZ => prod(g, 0, 2),
        Kind::YZ => prod(g, 1, 2),
        // eMX = ω3V2 − ω2V3
        Kind::MX => mixed(g, 2, 1),
        // eMY = ω1V3 − ω3V1
        Kind::MY => mixed(g, 0, 2),
        // eMZ = ω2V1 − ω1V2
        Kind::MZ => mixed(g, 1, 0),
        Kind::M => dot(g, v, dv),
        _ => g.int(0),
    }
}

/// The `fdi` model (5.8.4) of the columns `columns` (a parameter and the suffix of its output
/// names, as [`dynamic_identification`](super::dynamic_model::dynamic_identification) takes
/// them): `DEPiP` and `DLQiP` for every joint i of the equivalent tree and every column P
/// that is not identically 0, except the elements that are identically 0.
pub fn filtered_identification(
    robot: &Robot,
    columns: &[Column],
    select: &[&str],
    options: &ModelOptions,
) -> IdentificationModel {
    let (symbols, mut graph) = SymbolMap::with_graph(robot);
    let g = &mut graph;
    let base = BaseMotion::fixed(g);
    let motion = link_motion(robot, g, &symbols, &base, Level::Velocities);
    let mut names = motion.names();
    let symbol_of = |g: &mut Graph, name: &str| {
        let e = lower_expr(g, &Expr::sym(name), &symbols);
        let Node::Sym(s) = *g.node(e) else { panic!("the joint variable {name} is a symbol") };
        (s, e)
    };
    let joints: Vec<Joint> = tree_joints(robot)
        .into_iter()
        .map(|(frame, prismatic)| {
            let v = robot.frame(frame).expect("frame").joint.as_ref().expect("joint");
            let (q, _) = symbol_of(g, &v.q);
            let (qp_sym, qp) = symbol_of(g, &v.qp);
            Joint { frame, prismatic, q, qp_sym, qp }
        })
        .collect();
    let joint_at: HashMap<usize, usize> = joints.iter().enumerate().map(|(k, j)| (j.frame, k)).collect();
    // 0Tj by composition (as `lag` does), and g × 0ai of every joint
    let gravity: Vec3 = std::array::from_fn(|k| lower_expr(g, &robot.gravity[k], &symbols));
    let mut base_to: HashMap<usize, Mat4> = HashMap::new();
    for f in robot.frames.iter().filter(|f| f.role == FrameRole::Tree) {
        let t = transform(robot, g, f.j as FrameId);
        let t0 = match base_to.get(&f.ant) {
            Some(p) => p.mul(g, &t),
            None => t,
        };
        let t0 = if options.angle_sums == AngleSums::Contracted { t0.contracted(g) } else { t0 };
        for r in 0..3 {
            for s in 0..4 {
                names.push((format!("T0T{}{}{}", f.j, r + 1, s + 1), t0.m[r][s]));
            }
        }
        base_to.insert(f.j, t0);
    }
    let column = |t: &Mat4, c: usize| -> Vec3 { [t.m[0][c], t.m[1][c], t.m[2][c]] };
    let ga: Vec<Vec3> = joints
        .iter()
        .map(|j| {
            let a = column(&base_to[&j.frame], 2);
            let c = cross(g, &gravity, &a);
            for (k, &e) in c.iter().enumerate() {
                names.push((format!("GA{}{}", k + 1, j.frame), e));
            }
            c
        })
        .collect();
    // the derivatives of the velocities along every qi and q̇i, memoised per direction
    let mut memo_q: Vec<HashMap<ExprId, ExprId>> = joints.iter().map(|_| HashMap::new()).collect();
    let mut memo_qp: Vec<HashMap<ExprId, ExprId>> = joints.iter().map(|_| HashMap::new()).collect();
    let mut velocity_derivatives: HashMap<(usize, usize, bool), (Vec3, Vec3)> = HashMap::new();
    let mut derivatives = |g: &mut Graph, names: &mut Vec<(String, ExprId)>, frame: usize, i: usize, dot: bool| {
        if let Some(d) = velocity_derivatives.get(&(frame, i, dot)) {
            return *d;
        }
        let fm = motion.get(frame).expect("tree frame");
        let (s, memo) = if dot { (joints[i].qp_sym, &mut memo_qp[i]) } else { (joints[i].q, &mut memo_q[i]) };
        let mut d =
            |g: &mut Graph, e: ExprId| robotc_symbolic::derivative(g, e, &mut |g, x| g.int(i64::from(x == s)), memo);
        let dw: Vec3 = std::array::from_fn(|k| d(g, fm.w[k]));
        let dv: Vec3 = std::array::from_fn(|k| d(g, fm.v[k]));
        let tag = if dot { "QP" } else { "Q" };
        for k in 0..3 {
            names.push((format!("W{}{frame}{tag}{}", k + 1, joints[i].frame), dw[k]));
            names.push((format!("V{}{frame}{tag}{}", k + 1, joints[i].frame), dv[k]));
        }
        velocity_derivatives.insert((frame, i, dot), (dw, dv));
        (dw, dv)
    };
    let mut outputs = Vec::new();
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    for (p, suffix) in columns {
        // (joint index, DEP, DLQ)
        let mut elements: Vec<(usize, ExprId, ExprId)> = Vec::new();
        let zero = g.int(0);
        if p.kind.is_inertial() {
            let Some(fm) = motion.get(p.frame) else {
                dropped.push((*p, suffix.clone()));
                continue;
            };
            let (w, v) = (fm.w, fm.v);
            // the joints on the path from the link to the base
            let mut path = Vec::new();
            let mut x = p.frame;
            while x != 0 {
                if let Some(&k) = joint_at.get(&x) {
                    path.push(k);
                }
                x = motion.get(x).expect("tree frame").ant;
            }
            path.reverse();
            let t0 = base_to[&p.frame];
            for &i in &path {
                let (dw, dv) = derivatives(g, &mut names, p.frame, i, true);
                let dep = energy_derivative(g, p.kind, &w, &v, &dw, &dv);
                let (dw, dv) = derivatives(g, &mut names, p.frame, i, false);
                let de = energy_derivative(g, p.kind, &w, &v, &dw, &dv);
                // ∂u/∂qi
                let ji = &joints[i];
                let du = match p.kind {
                    Kind::MX | Kind::MY | Kind::MZ if !ji.prismatic => {
                        let c = column(&t0, p.kind.column() - Kind::MX.column());
                        let d = dot(g, &ga[i], &c);
                        g.neg(d)
                    }
                    Kind::M => {
                        let a = column(&base_to[&ji.frame], 2);
                        if ji.prismatic {
                            let d = dot(g, &gravity, &a);
                            g.neg(d)
                        } else {
                            let pj = column(&t0, 3);
                            let pi = column(&base_to[&ji.frame], 3);
                            let r: Vec3 = std::array::from_fn(|k| g.sub(pj[k], pi[k]));
                            let d = dot(g, &ga[i], &r);
                            g.neg(d)
                        }
                    }
                    _ => zero,
                };
                let dlq = g.sub(du, de);
                elements.push((i, dep, dlq));
            }
        } else if let Some(&i) = joint_at.get(&p.frame) {
            let qp = joints[i].qp;
            match p.kind {
                Kind::IA => elements.push((i, qp, zero)),
                Kind::FV => elements.push((i, zero, qp)),
                _ => {
                    let s = g.sign(qp);
                    elements.push((i, zero, s));
                }
            }
        }
        if elements.iter().all(|&(_, a, b)| is_zero(g, a) && is_zero(g, b)) {
            dropped.push((*p, suffix.clone()));
            continue;
        }
        for &(i, dep, _) in &elements {
            if !is_zero(g, dep) {
                outputs.push((format!("DEP{}{suffix}", joints[i].frame), dep));
            }
        }
        for &(i, _, dlq) in &elements {
            if !is_zero(g, dlq) {
                outputs.push((format!("DLQ{}{suffix}", joints[i].frame), dlq));
            }
        }
        kept.push((*p, suffix.clone()));
    }
    let listing = named_listing(graph, &symbols, names, outputs, select);
    IdentificationModel { listing, kept, dropped }
}

/// The `fdi` model of the standard parameters (inertial, and rotor inertia and friction as
/// `terms` keeps them): [`filtered_identification`] of [`standard_columns`].
pub fn filtered_identification_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> IdentificationModel {
    filtered_identification(robot, &standard_columns(robot, terms), select, options)
}
