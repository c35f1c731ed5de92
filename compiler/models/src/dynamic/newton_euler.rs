//! The inverse dynamic model by Newton–Euler in customized form (guide 3.4.2, 3.5.1, 4.2.1,
//! 5.7.1: `dyn`) and the centrifugal, Coriolis and gravity torques H (3.104, 5.7.4: `ccg`).
//!
//! # The algorithm
//!
//! The forward recursion is the one of the kinematic models
//! ([`link_motion`], (3.46)–(3.49) and (4.1)–(4.4)), started from 0ω0, 0ω̇0 and 0V̇0 − g: the
//! motion of the base (5.4.1.3) and gravity (3.4: "V̇0 = −g"). For every link j, i = a(j):
//!
//! ```text
//! jFj  = Mj jV̇j + jUj jMSj                                          (3.50), (4.5)
//! jNoj = jJj jω̇j + jωj × (jJj jωj)                                  (3.51), (4.6)
//! ```
//!
//! jNoj is computed as 3.5.1.2 writes it, through the DV products and U elements of the
//! recursion and PIS1j = ZZj − YYj, PIS2j = XXj − ZZj, PIS3j = YYj − XXj:
//! No1j = WP1j XXj + DV23j PIS1j + U21j XZj − U31j XYj + (DV33j − DV22j) YZj, and cyclically.
//! The backward recursion, for j = n … 1, over the links k carried by j (a(k) = j), with
//! fej, nej the wrench of link j on the environment (FX … CZ):
//!
//! ```text
//! jfj = jFj + fej + Σk jAk kfk                                       (3.52), (4.7)
//! jnj = jNoj + nej + Σk (jAk knk + jPk × jAk kfk) + jMSj × jV̇j       (3.54), (4.9)
//! Γj  = (σj jfj + σ̄j jnj)ᵀ jaj + FSj sign(q̇j) + FVj q̇j + IAj q̈j        (3.55), (4.10)
//! ```
//!
//! A fixed frame (σj = 2) is a link like any other: it has no Γ, and its forces go to its
//! antecedent. Cut and closure frames are not visited: for a closed loop this is the model of
//! the equivalent tree (Γ of its active and passive joints), which the closed-loop models
//! project.
//!
//! # Names (3.5.1.2, appendix A4.4)
//!
//! Those of the forward recursion (WIkj, Wkj, WPkj, DVrsj, Ursj, VSPkj, VPkj), then `Fkj`
//! (jFj), `PISkj`, `Nokj` (jNoj), `Ekj` (jfj), `Nkj` (jnj), `FDIkj` (jAk kfk, the force of
//! link k in the frame of its antecedent), `GAMj` (Γj; `Hj` for `ccg`).

use std::collections::HashMap;

use robotc_ir::{Robot, Sigma};
use robotc_symbolic::{ExprId, Graph};

use super::{LinkParams, Terms, tree_joints};
use crate::kinematic::velocities::{
    BaseMotion, FrameAcceleration, Level, LinkMotion, Vec3, add3, cross, link_motion, mat_vec, named_listing,
};
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// jAk x, with jAk the rotation of jTk.
fn rotate(g: &mut Graph, t: &crate::geometric::Mat4, x: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[r][k], x[k])).collect();
        g.add(&terms)
    })
}

/// The result of the Newton–Euler recursions.
#[derive(Clone, Debug)]
pub struct NewtonEuler {
    /// The forward recursion.
    pub motion: LinkMotion,
    /// The forces of every link of the tree, in frame order.
    pub links: Vec<LinkForces>,
    /// Γj of every joint of the equivalent tree, in frame order: `(frame, Γj)`.
    pub torques: Vec<(usize, ExprId)>,
}

/// The forces of one link.
#[derive(Clone, Copy, Debug)]
pub struct LinkForces {
    /// The frame j.
    pub frame: usize,
    /// jFj (3.50).
    pub f: Vec3,
    /// PIS1j, PIS2j, PIS3j.
    pub pis: Vec3,
    /// jNoj (3.51).
    pub no: Vec3,
    /// jfj, the force of a(j) on link j (3.52): Ekj.
    pub e: Vec3,
    /// jnj, the moment of a(j) on link j about Oj (3.54): Nkj.
    pub n: Vec3,
    /// a(j)Aj jfj (3.53): FDIkj.
    pub fdi: Vec3,
}

/// jNoj by 3.5.1.2, from the U elements and DV products of the recursion.
fn euler_moment(g: &mut Graph, p: &LinkParams, acc: &FrameAcceleration) -> (Vec3, Vec3) {
    let [xx, xy, xz, yy, yz, zz] = p.inertia;
    let pis = [g.sub(zz, yy), g.sub(xx, zz), g.sub(yy, xx)];
    let [dv11, dv22, dv33, dv12, dv13, dv23] = acc.dv;
    let u = &acc.u;
    let wp = &acc.wp;
    let term = |g: &mut Graph, parts: &[(ExprId, ExprId)]| {
        let ts: Vec<ExprId> = parts.iter().map(|&(a, b)| g.mul2(a, b)).collect();
        g.add(&ts)
    };
    // No1 = WP1 XX + DV23 PIS1 + U21 XZ − U31 XY + (DV33 − DV22) YZ
    let d1 = g.sub(dv33, dv22);
    let m31 = g.neg(u[2][0]);
    let no1 = term(g, &[(wp[0], xx), (dv23, pis[0]), (u[1][0], xz), (m31, xy), (d1, yz)]);
    // No2 = WP2 YY + DV13 PIS2 + U32 XY − U12 YZ + (DV11 − DV33) XZ
    let d2 = g.sub(dv11, dv33);
    let m12 = g.neg(u[0][1]);
    let no2 = term(g, &[(wp[1], yy), (dv13, pis[1]), (u[2][1], xy), (m12, yz), (d2, xz)]);
    // No3 = WP3 ZZ + DV12 PIS3 + U13 YZ − U23 XZ + (DV22 − DV11) XY
    let d3 = g.sub(dv22, dv11);
    let m23 = g.neg(u[1][2]);
    let no3 = term(g, &[(wp[2], zz), (dv12, pis[2]), (u[0][2], yz), (m23, xz), (d3, xy)]);
    (pis, [no1, no2, no3])
}

/// Runs the two recursions of the module docs on `robot`, with q̈ symbolic (`QDPj`) or zero
/// (`bias`: H of (3.104)), gravity and the base motion of `robot.base`.
pub fn newton_euler(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, terms: Terms, bias: bool) -> NewtonEuler {
    let mut base = BaseMotion::of_robot(robot, g, symbols);
    // 0V̇0 − g (3.4)
    for k in 0..3 {
        let gk = lower_expr(g, &robot.gravity[k], symbols);
        base.vp[k] = g.sub(base.vp[k], gk);
    }
    let level = if bias { Level::Bias } else { Level::Accelerations };
    let motion = link_motion(robot, g, symbols, &base, level);
    let mut qdp = |g: &mut Graph, j: usize| {
        let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
        (!bias).then(|| lower_expr(g, &robotc_ir::Expr::sym(&v.qdp), symbols))
    };
    newton_euler_of_motion(robot, g, symbols, terms, motion, &mut qdp)
}

/// The Newton–Euler forces and torques (3.50)–(3.55) from a forward recursion already done
/// (`motion`, with accelerations), `qdp(g, j)` the joint acceleration of frame j in the rotor
/// term IAj q̈j (`None`: no rotor term, q̈ = 0). The operational-space law passes the
/// accelerations of (3.139)–(3.143).
pub(crate) fn newton_euler_of_motion(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    terms: Terms,
    motion: LinkMotion,
    qdp: &mut dyn FnMut(&mut Graph, usize) -> Option<ExprId>,
) -> NewtonEuler {
    let params: HashMap<usize, LinkParams> =
        motion.tree().iter().map(|f| (f.frame, LinkParams::of_frame(robot, f.frame, g, symbols, terms))).collect();
    let links = link_forces(g, &motion, &params);
    let at: HashMap<usize, usize> = links.iter().enumerate().map(|(k, l)| (l.frame, k)).collect();
    // (3.55)
    let mut torques = Vec::new();
    for (j, prismatic) in tree_joints(robot) {
        let l = &links[at[&j]];
        let frame = robot.frame(j).expect("frame");
        let v = frame.joint.as_ref().expect("joint");
        let p = &params[&j];
        let qp = lower_expr(g, &robotc_ir::Expr::sym(&v.qp), symbols);
        let mut ts = vec![joint_component(l, prismatic)];
        let sign = g.sign(qp);
        ts.push(g.mul2(p.fs, sign));
        ts.push(g.mul2(p.fv, qp));
        if let Some(a) = qdp(g, j) {
            ts.push(g.mul2(p.ia, a));
        }
        debug_assert!(frame.sigma != Sigma::Fixed);
        torques.push((j, g.add(&ts)));
    }
    NewtonEuler { motion, links, torques }
}

/// (σj jfj + σ̄j jnj)ᵀ jaj: the torque of the forces of link j on its joint (3.55), without
/// friction and rotor inertia.
pub(crate) fn joint_component(l: &LinkForces, prismatic: bool) -> ExprId {
    if prismatic { l.e[2] } else { l.n[2] }
}

/// The two recursions (3.50)–(3.54) over the tree frames of `motion`, with the parameters
/// `params` of each link (the wrench included; IA, FV, FS are not used here): the forces of
/// every link, in frame order.
pub(crate) fn link_forces(g: &mut Graph, motion: &LinkMotion, params: &HashMap<usize, LinkParams>) -> Vec<LinkForces> {
    // forward: F, No (3.50), (3.51)
    let mut links: Vec<LinkForces> = Vec::new();
    let zero = g.int(0);
    for f in motion.tree() {
        let p = &params[&f.frame];
        let acc = f.acc.as_ref().expect("the dynamic recursion computes accelerations");
        let ums = mat_vec(g, &acc.u, &p.ms);
        let force: Vec3 = std::array::from_fn(|k| {
            let m = g.mul2(p.mass, acc.vp[k]);
            g.add2(m, ums[k])
        });
        let (pis, no) = euler_moment(g, p, acc);
        links.push(LinkForces { frame: f.frame, f: force, pis, no, e: [zero; 3], n: [zero; 3], fdi: [zero; 3] });
    }
    // backward (3.52)–(3.54): children have larger numbers than their antecedent
    let mut f_sum: HashMap<usize, Vec<ExprId>> = HashMap::new();
    let mut n_sum: HashMap<usize, Vec<ExprId>> = HashMap::new();
    for idx in (0..links.len()).rev() {
        let j = links[idx].frame;
        let p = &params[&j];
        let fm = motion.get(j).expect("tree frame");
        let acc = fm.acc.as_ref().expect("accelerations");
        let extra_f = f_sum.remove(&j).unwrap_or_default();
        let extra_n = n_sum.remove(&j).unwrap_or_default();
        let msxvp = cross(g, &p.ms, &acc.vp);
        let e: Vec3 = std::array::from_fn(|k| {
            let mut ts = vec![links[idx].f[k], p.force[k]];
            ts.extend(extra_f.iter().skip(k).step_by(3));
            g.add(&ts)
        });
        let n: Vec3 = std::array::from_fn(|k| {
            let mut ts = vec![links[idx].no[k], p.moment[k], msxvp[k]];
            ts.extend(extra_n.iter().skip(k).step_by(3));
            g.add(&ts)
        });
        // to the antecedent i = a(j): iAj jfj, iAj jnj + iPj × iAj jfj
        let t = fm.transform;
        let fdi = rotate(g, &t, &e);
        let an = rotate(g, &t, &n);
        let pos: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
        let pxf = cross(g, &pos, &fdi);
        let to_ant = add3(g, &an, &pxf);
        f_sum.entry(fm.ant).or_default().extend(fdi);
        n_sum.entry(fm.ant).or_default().extend(to_ant);
        links[idx].e = e;
        links[idx].n = n;
        links[idx].fdi = fdi;
    }
    links
}

impl NewtonEuler {
    /// The names of the backward recursion (module docs), in priority order.
    pub(crate) fn names(&self) -> Vec<(String, ExprId)> {
        let mut out = self.motion.names();
        for l in &self.links {
            for (prefix, v) in [("F", &l.f), ("PIS", &l.pis), ("No", &l.no), ("E", &l.e), ("N", &l.n), ("FDI", &l.fdi)]
            {
                for (k, &e) in v.iter().enumerate() {
                    out.push((format!("{prefix}{}{}", k + 1, l.frame), e));
                }
            }
        }
        out
    }

    /// The reaction outputs `Ekj`, `Nkj` of every link.
    fn reactions(&self) -> Vec<(String, ExprId)> {
        let mut out = Vec::new();
        for l in &self.links {
            for (prefix, v) in [("E", &l.e), ("N", &l.n)] {
                out.extend(v.iter().enumerate().map(|(k, &e)| (format!("{prefix}{}{}", k + 1, l.frame), e)));
            }
        }
        out
    }
}

fn listing(symbols: &SymbolMap, g: Graph, ne: &NewtonEuler, prefix: &str, select: &[&str]) -> ModelListing {
    let mut outputs: Vec<(String, ExprId)> = ne.torques.iter().map(|&(j, e)| (format!("{prefix}{j}"), e)).collect();
    outputs.extend(ne.reactions());
    named_listing(g, symbols, ne.names(), outputs, select)
}

/// The `dyn` model (5.7.1): GAMj of every joint of the equivalent tree, and the reactions
/// `Ekj`, `Nkj` (jfj, jnj) when `select` asks for them (`GAM*` keeps the torques only).
pub fn inverse_dynamic_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let ne = newton_euler(robot, &mut g, &symbols, terms, false);
    listing(&symbols, g, &ne, "GAM", select)
}

/// The `ccg` model (5.7.4): Hj = Γj with q̈ = 0 (3.104), the centrifugal, Coriolis, gravity,
/// friction and wrench torques, for every joint of the equivalent tree.
pub fn ccg_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let ne = newton_euler(robot, &mut g, &symbols, terms, true);
    listing(&symbols, g, &ne, "H", select)
}
