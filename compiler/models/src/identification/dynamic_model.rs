//! The dynamic identification model (guide 3.5.2.1 (3.59), 3.6.3.1, 5.8.3: `dim`).
//!
//! Γ is linear in the dynamic parameters: Γ = D(q, q̇, q̈) K (3.59). The column Dk of the
//! parameter Kk is Γ with Kk = 1 and every other parameter 0 (3.6.3.1); element i of it, the
//! coefficient of Kk in Γi, is `DGiKk` (5.8.3): `DG1XX2`, `DG3FV3`.
//!
//! # The algorithm
//!
//! As the guide says, "the forward recursive calculation of the velocities and accelerations
//! is common to all of the columns": one forward recursion ([`link_motion`], with 0V̇0 − g as
//! the Newton–Euler model starts it), then, for each column, a backward recursion that starts
//! at the parameter's link j and only goes down the path from j to the base (the other links
//! carry no parameter of this column, so their forces are 0). At link j, with the unit
//! parameter (one of jJj, jMSj, Mj equal to 1):
//!
//! ```text
//! jfj = Mj jV̇j + jUj jMSj                                 (3.50)
//! jnj = jJj jω̇j + jωj × (jJj jωj) + jMSj × jV̇j            (3.51), (3.54)
//!     XXj: [WP1j, DV13j, −DV12j]   MXj: jfj = [U11j U21j U31j]ᵀ, jnj = [0, −VP3j, VP2j]
//! ifi = iAk kfk,  ini = iAk knk + iPk × ifi               (3.53), (3.54), i = a(k), down to 0
//! DGiKk = (σi ifi + σ̄i ini)ᵀ iai                          (3.55), i a joint on the path
//! ```
//!
//! The friction and rotor parameters of joint j have one non-zero element, on row j:
//! DGjFVj = q̇j, DGjFSj = sign(q̇j), DGjIAj = q̈j (3.44). The wrench of the links on the
//! environment (5.4.1.3) is not a parameter: it is left out (Γ = D K is the model without it).
//!
//! A column that is identically 0 (a parameter with no effect on Γ, (3.61): XX1, XY1, … of a
//! first revolute link about the vertical) is not an output; [`IdentificationModel::dropped`]
//! lists those parameters.
//!
//! # Names
//!
//! The forward recursion keeps the names of `dyn` (`Wkj`, `WPkj`, `DVrsj`, `Ursj`, `VPkj`, …).
//! The backward recursion of the column of parameter `P` names jfj `EkjP` and jnj `NkjP`
//! (`E31XX2`: the third element of 1f1 in the column of XX2); the outputs are `DGiP`.

use std::collections::HashMap;

use robotc_ir::{Expr, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph};

use super::parameters::{Extra, Kind, Parameter, standard_parameters};
use crate::dynamic::{Terms, tree_joints};
use crate::kinematic::velocities::{
    BaseMotion, FrameAcceleration, Level, LinkMotion, Vec3, add3, cross, link_motion, named_listing,
};
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// A column to generate: the parameter and the suffix of its output names (`XX6` in `DG1XX6`;
/// the base parameters name their regrouped columns `XXR6`, `ZZR1`, …).
pub type Column = (Parameter, String);

/// The columns of the standard parameters (3.59): the ten inertial parameters of every link
/// that can carry mass, and IAj, FVj, FSj of every joint as `terms` keeps rotor inertia and
/// friction; each named by its guide name (`XX6`).
pub fn standard_columns(robot: &Robot, terms: Terms) -> Vec<Column> {
    let extra = Extra { rotor_inertia: terms.rotor_inertia, friction: terms.friction };
    standard_parameters(robot, extra).into_iter().map(|p| (p, p.name())).collect()
}

/// The columns of the base parameters of the symbolic method
/// ([`base_parameters`](super::base_symbolic::base_parameters): the standard parameters that
/// stay, named `XXR2` where others are grouped on them), then FVj, FSj of every joint as
/// `terms` keeps friction (friction parameters are not grouped). Passed to
/// [`dynamic_identification`] it gives the model on the base parameters.
pub fn base_columns(robot: &Robot, terms: Terms) -> Vec<Column> {
    let base = super::base_symbolic::base_parameters(robot);
    let mut out: Vec<Column> = Vec::new();
    for (p, name) in standard_columns(robot, terms) {
        if !p.kind.is_inertial() && p.kind != Kind::IA {
            out.push((p, name));
        } else if let Some(b) = base.base.iter().find(|b| b.param == p) {
            out.push((b.param, b.name.clone()));
        }
    }
    out
}

/// The `dim` model and what it left out.
#[derive(Clone, Debug)]
pub struct IdentificationModel {
    /// The listing: outputs `DGiP` for every kept column P and every joint i of the equivalent
    /// tree where the element is not identically 0 (a missing element is 0).
    pub listing: ModelListing,
    /// The columns that are generated, in the order asked.
    pub kept: Vec<Column>,
    /// The parameters whose column is identically 0 (3.61): no effect on Γ, not output.
    pub dropped: Vec<Column>,
}

/// jAk x, with jAk the rotation of `t` = jTk.
fn rotate(g: &mut Graph, t: &crate::geometric::Mat4, x: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[r][k], x[k])).collect();
        g.add(&terms)
    })
}

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| n.is_zero())
}

/// jfj, jnj of link j with the unit parameter `kind` (module docs).
fn unit_wrench(g: &mut Graph, kind: Kind, acc: &FrameAcceleration) -> (Vec3, Vec3) {
    let zero = g.int(0);
    let z3 = [zero; 3];
    let [dv11, dv22, dv33, dv12, dv13, dv23] = acc.dv;
    let wp = acc.wp;
    let u = acc.u;
    let vp = acc.vp;
    let neg = |g: &mut Graph, x: ExprId| g.neg(x);
    // jJj jω̇j + jωj × (jJj jωj), by 3.5.1.2 with one inertia parameter 1
    let moment = match kind {
        // PIS1 = 0, PIS2 = 1, PIS3 = −1
        Kind::XX => [wp[0], dv13, neg(g, dv12)],
        // PIS1 = −1, PIS3 = 1
        Kind::YY => [neg(g, dv23), wp[1], dv12],
        // PIS1 = 1, PIS2 = −1
        Kind::ZZ => [dv23, neg(g, dv13), wp[2]],
        // No1 = −U31, No2 = U32, No3 = DV22 − DV11
        Kind::XY => [neg(g, u[2][0]), u[2][1], g.sub(dv22, dv11)],
        // No1 = U21, No2 = DV11 − DV33, No3 = −U23
        Kind::XZ => [u[1][0], g.sub(dv11, dv33), neg(g, u[1][2])],
        // No1 = DV33 − DV22, No2 = −U12, No3 = U13
        Kind::YZ => [g.sub(dv33, dv22), neg(g, u[0][1]), u[0][2]],
        _ => z3,
    };
    match kind {
        // jUj e_k and e_k × jV̇j
        Kind::MX => ([u[0][0], u[1][0], u[2][0]], [zero, neg(g, vp[2]), vp[1]]),
        Kind::MY => ([u[0][1], u[1][1], u[2][1]], [vp[2], zero, neg(g, vp[0])]),
        Kind::MZ => ([u[0][2], u[1][2], u[2][2]], [neg(g, vp[1]), vp[0], zero]),
        Kind::M => (vp, z3),
        _ => (z3, moment),
    }
}

/// The column of one inertial parameter of link `j`: `(frame, DG)` of every joint on the path
/// from j to the base, and the names of the backward recursion.
fn inertial_column(
    robot: &Robot,
    g: &mut Graph,
    motion: &LinkMotion,
    p: Parameter,
    suffix: &str,
    names: &mut Vec<(String, ExprId)>,
) -> HashMap<usize, ExprId> {
    let mut out = HashMap::new();
    let Some(fm) = motion.get(p.frame) else { return out };
    let acc = fm.acc.as_ref().expect("the recursion computes accelerations");
    let (mut f, mut n) = unit_wrench(g, p.kind, acc);
    let mut j = p.frame;
    loop {
        for k in 0..3 {
            names.push((format!("E{}{j}{suffix}", k + 1), f[k]));
            names.push((format!("N{}{j}{suffix}", k + 1), n[k]));
        }
        let frame = robot.frame(j).expect("frame");
        if frame.joint.is_some() && frame.sigma != Sigma::Fixed {
            out.insert(j, if frame.sigma == Sigma::Prismatic { f[2] } else { n[2] });
        }
        let fm = motion.get(j).expect("tree frame");
        if fm.ant == 0 {
            break;
        }
        let t = fm.transform;
        let fdi = rotate(g, &t, &f);
        let an = rotate(g, &t, &n);
        let pos: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
        let pxf = cross(g, &pos, &fdi);
        n = add3(g, &an, &pxf);
        f = fdi;
        j = fm.ant;
    }
    out
}

/// The `dim` model (5.8.3) of the columns `columns` (a parameter and the suffix of its output
/// names: [`standard_columns`] for the standard parameters; the base parameters pass the
/// columns they keep): `DGiP` for every joint i of the equivalent tree and every column P
/// that is not identically 0, except the elements that are identically 0 (DGiP = 0 for the
/// joints i after the link of P or off its path to the base). `select` keeps outputs by name or prefix (`DG*`, `DG*XX6`).
pub fn dynamic_identification(
    robot: &Robot,
    columns: &[Column],
    select: &[&str],
    options: &ModelOptions,
) -> IdentificationModel {
    let _ = options;
    let (symbols, mut graph) = SymbolMap::with_graph(robot);
    let g = &mut graph;
    let mut base = BaseMotion::of_robot(robot, g, &symbols);
    // 0V̇0 − g (3.4)
    for k in 0..3 {
        let gk = lower_expr(g, &robot.gravity[k], &symbols);
        base.vp[k] = g.sub(base.vp[k], gk);
    }
    let motion = link_motion(robot, g, &symbols, &base, Level::Accelerations);
    let joints = tree_joints(robot);
    let mut names = motion.names();
    let mut outputs = Vec::new();
    let (mut kept, mut dropped) = (Vec::new(), Vec::new());
    for (p, suffix) in columns {
        let column: HashMap<usize, ExprId> = if p.kind.is_inertial() {
            inertial_column(robot, g, &motion, *p, suffix, &mut names)
        } else {
            let v = robot.frame(p.frame).and_then(|f| f.joint.as_ref());
            let e = v.map(|v| {
                let qp = lower_expr(g, &Expr::sym(&v.qp), &symbols);
                match p.kind {
                    Kind::FV => qp,
                    Kind::FS => g.sign(qp),
                    _ => lower_expr(g, &Expr::sym(&v.qdp), &symbols),
                }
            });
            e.map(|e| HashMap::from([(p.frame, e)])).unwrap_or_default()
        };
        if column.values().all(|&e| is_zero(g, e)) {
            dropped.push((*p, suffix.clone()));
            continue;
        }
        for &(j, _) in &joints {
            if let Some(&e) = column.get(&j).filter(|&&e| !is_zero(g, e)) {
                outputs.push((format!("DG{j}{suffix}"), e));
            }
        }
        kept.push((*p, suffix.clone()));
    }
    let listing = named_listing(graph, &symbols, names, outputs, select);
    IdentificationModel { listing, kept, dropped }
}

/// The `dim` model of the standard parameters (inertial, and rotor inertia and friction as
/// `terms` keeps them): [`dynamic_identification`] of [`standard_columns`].
pub fn dynamic_identification_model(
    robot: &Robot,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> IdentificationModel {
    dynamic_identification(robot, &standard_columns(robot, terms), select, options)
}
