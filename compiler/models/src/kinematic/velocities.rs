//! Link velocities and accelerations by the forward recursion (guide 2.4.7 (2.28), 2.5.1
//! (2.32), 3.5 (3.45)–(3.49), 3.6.4.3 (3.136)–(3.138)) and the `vel` model (5.6.4).
//!
//! # The recursion
//!
//! For every frame j of the equivalent tree (1 ≤ j ≤ n, a(j) < j), in increasing j, with
//! i = a(j), jaj = [0 0 1]ᵀ, σ̄j = 1 − σj, and jAi = (iAj)ᵀ, iPj from iTj (1.3):
//!
//! ```text
//! jωi = jAi iωi                                             (3.46)
//! jωj = jωi + σ̄j q̇j jaj                                     (2.28), (3.47)
//! jVj = jAi (iVi + iωi × iPj) + σj q̇j jaj                   (2.28)
//! jω̇j = jAi iω̇i + σ̄j (q̈j jaj + jωi × q̇j jaj)                (2.32), (3.48)
//! jUj = [jω̇j ×] + [jωj ×][jωj ×]                            (2.32), (3.45)
//! jV̇j = jAi (iV̇i + iUi iPj) + σj (q̈j jaj + 2 jωi × q̇j jaj)   (2.32), (3.49)
//! ```
//!
//! A fixed frame (σj = 2) has no joint term: σ̄j = σj = 0 in every line. With q̈ = 0 and
//! 0ω̇0 = 0V̇0 = 0 ([`Level::Partial`]) the accelerations are the guide's Ψj, Φj of
//! (3.136)–(3.138), i.e. J̇q̇ (JpQp, 5.6.6).
//!
//! The initial values are the motion of the base, frame 0, projected in frame 0
//! ([`BaseMotion`]): `robot.base` W, WP, V, VP (5.4.1.3; zero for a fixed base). The kinematic
//! accelerations are *without* gravity: the dynamic models take 0V̇0 − g as their initial
//! linear acceleration (3.4: "0V̇0 = −g"), which they pass as [`BaseMotion::vp`] themselves.
//!
//! # Names
//!
//! As the guide names the Newton–Euler intermediates (3.5.2, appendix A4.4), component k
//! (1 … 3) of frame j:
//!
//! - jωi = `WIkj`, jωj = `Wkj`, jVj = `Vkj` (5.6.4);
//! - jω̇j = `WPkj`, jV̇j = `VPkj` (5.6.5), iV̇i + iUi iPj = `VSPkj`;
//! - jUj = `Ursj` with DV11j = −W1j W1j, DV22j, DV33j, DV12j = W1j W2j, DV13j, DV23j:
//!   U11j = DV22j + DV33j, U12j = DV12j − WP3j, … (3.5.2);
//! - with q̈ = 0 (JpQp, 5.6.6): the partial accelerations `WPJkj`, `VPJkj`;
//! - `Sj`, `Cj` for the sines and cosines of the joint variables.
//!
//! The sum iVi + iωi × iPj of the velocity has no name in the guide; it is an `X`
//! intermediate when shared. A vector that is an output of the model is not named as an
//! intermediate (an output and an intermediate may not share a name in generated code): when
//! it is used further (W1j of the `vel` model in the velocities of the next frames) it is an
//! `X` intermediate.

use std::collections::{HashMap, HashSet};

use robotc_ir::{Expr, FrameRole, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph};

use crate::geometric::{FrameId, Mat4, sin_cos_name, transform};
use crate::listing::{ModelListing, optimized_listing};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// A vector of three graph expressions.
pub type Vec3 = [ExprId; 3];

/// The motion of frame 0, projected in frame 0: the initial values of the recursion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BaseMotion {
    /// 0ω0.
    pub w: Vec3,
    /// 0ω̇0.
    pub wp: Vec3,
    /// 0V0.
    pub v: Vec3,
    /// 0V̇0 (without gravity for the kinematic models; the dynamic models pass 0V̇0 − g).
    pub vp: Vec3,
}

impl BaseMotion {
    /// A fixed base: every vector zero.
    pub fn fixed(g: &mut Graph) -> BaseMotion {
        let z = [g.int(0); 3];
        BaseMotion { w: z, wp: z, v: z, vp: z }
    }

    /// The base motion of `robot` (`robot.base` W, WP, V, VP; 5.4.1.3), lowered.
    pub fn of_robot(robot: &Robot, g: &mut Graph, symbols: &SymbolMap) -> BaseMotion {
        let mut lower = |v: &[Expr; 3]| -> Vec3 { std::array::from_fn(|k| lower_expr(g, &v[k], symbols)) };
        let b = &robot.base;
        BaseMotion { w: lower(&b.w), wp: lower(&b.wp), v: lower(&b.v), vp: lower(&b.vp) }
    }
}

/// How far the recursion goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// ω and V only.
    Velocities,
    /// ω, V, ω̇, U and V̇ with the joint accelerations q̈j (`QDPj`).
    Accelerations,
    /// ω, V, ω̇, U and V̇ with q̈ = 0 and the base accelerations as given, named as
    /// [`Level::Accelerations`] names them: the recursion of H = Γ(q̈ = 0) (3.104), 5.7.4.
    Bias,
    /// ω, V, and the partial accelerations Ψ = ω̇, U*, Φ = V̇ with q̈ = 0 (3.136)–(3.138);
    /// the base accelerations of [`BaseMotion`] are used as given (the guide's JpQp takes
    /// 0Ψ0 = 0Φ0 = 0: pass them zero, as [`jpqp_model`](super::jpqp::jpqp_model) does).
    Partial,
}

/// The accelerations of one frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameAcceleration {
    /// jω̇j (WPkj; Ψj with q̈ = 0).
    pub wp: Vec3,
    /// jUj = [jω̇j ×] + [jωj ×]² (Ursj; U*j with q̈ = 0), rows.
    pub u: [Vec3; 3],
    /// DV11j, DV22j, DV33j, DV12j, DV13j, DV23j (the products of the components of jωj in jUj).
    pub dv: [ExprId; 6],
    /// iV̇i + iUi iPj, i = a(j) (VSPkj); zero for frame 0.
    pub vsp: Vec3,
    /// jV̇j (VPkj; Φj with q̈ = 0).
    pub vp: Vec3,
}

/// The motion of one frame (frame 0: the base).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameMotion {
    /// The frame j.
    pub frame: usize,
    /// a(j) (0 for frame 0 itself).
    pub ant: usize,
    /// a(j)Tj (1.3); the identity for frame 0.
    pub transform: Mat4,
    /// jωi, i = a(j) (WIkj); 0ω0 for frame 0.
    pub w_ant: Vec3,
    /// jωj (Wkj).
    pub w: Vec3,
    /// jVj (Vkj).
    pub v: Vec3,
    /// The accelerations, unless the level is [`Level::Velocities`].
    pub acc: Option<FrameAcceleration>,
}

/// The result of the recursion: the base (frame 0) and every frame of the equivalent tree.
#[derive(Clone, Debug)]
pub struct LinkMotion {
    /// The level the recursion was run at.
    pub level: Level,
    /// `frames[0]` is the base; then the tree frames in increasing order.
    pub frames: Vec<FrameMotion>,
    index: HashMap<usize, usize>,
}

impl LinkMotion {
    /// The motion of frame `j` (0: the base); `None` for a cut or closure frame.
    pub fn get(&self, j: usize) -> Option<&FrameMotion> {
        self.index.get(&j).map(|&k| &self.frames[k])
    }

    /// The tree frames (the base excluded), in increasing order.
    pub fn tree(&self) -> &[FrameMotion] {
        &self.frames[1..]
    }

    /// The SYMORO+ names of the vectors and matrices of the recursion (see the module docs),
    /// in priority order: where two vectors are one node, the first name is the node's.
    /// The base's vectors are not named (they are inputs, or zero).
    pub fn names(&self) -> Vec<(String, ExprId)> {
        let partial = self.level == Level::Partial;
        let (wp, vp) = if partial { ("WPJ", "VPJ") } else { ("WP", "VP") };
        let mut out = Vec::new();
        let vec = |out: &mut Vec<(String, ExprId)>, prefix: &str, v: &Vec3, j: usize| {
            for (k, &e) in v.iter().enumerate() {
                out.push((format!("{prefix}{}{j}", k + 1), e));
            }
        };
        for f in self.tree() {
            vec(&mut out, "W", &f.w, f.frame);
            vec(&mut out, "V", &f.v, f.frame);
            if let Some(a) = &f.acc {
                vec(&mut out, wp, &a.wp, f.frame);
                vec(&mut out, vp, &a.vp, f.frame);
            }
        }
        for f in &self.frames {
            let j = f.frame;
            if j > 0 {
                vec(&mut out, "WI", &f.w_ant, j);
            }
            if let Some(a) = &f.acc {
                for (n, &e) in ["DV11", "DV22", "DV33", "DV12", "DV13", "DV23"].iter().zip(&a.dv) {
                    out.push((format!("{n}{j}"), e));
                }
                for (r, row) in a.u.iter().enumerate() {
                    for (s, &e) in row.iter().enumerate() {
                        out.push((format!("U{}{}{j}", r + 1, s + 1), e));
                    }
                }
                if j > 0 {
                    vec(&mut out, "VSP", &a.vsp, j);
                }
            }
        }
        out
    }
}

/// jAi x = (iAj)ᵀ x, with iAj the rotation of `t` = iTj.
pub(crate) fn rotate_back(g: &mut Graph, t: &Mat4, x: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[k][r], x[k])).collect();
        g.add(&terms)
    })
}

pub(crate) fn cross(g: &mut Graph, a: &Vec3, b: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let (p, q) = ((r + 1) % 3, (r + 2) % 3);
        let x = g.mul2(a[p], b[q]);
        let y = g.mul2(a[q], b[p]);
        g.sub(x, y)
    })
}

pub(crate) fn add3(g: &mut Graph, a: &Vec3, b: &Vec3) -> Vec3 {
    std::array::from_fn(|r| g.add2(a[r], b[r]))
}

/// jUj and its DV products from jωj, jω̇j, as 3.5.2 writes them.
fn u_matrix(g: &mut Graph, w: &Vec3, wp: &Vec3) -> ([Vec3; 3], [ExprId; 6]) {
    let sq = |g: &mut Graph, k: usize| {
        let p = g.mul2(w[k], w[k]);
        g.neg(p)
    };
    let (dv11, dv22, dv33) = (sq(g, 0), sq(g, 1), sq(g, 2));
    let dv12 = g.mul2(w[0], w[1]);
    let dv13 = g.mul2(w[0], w[2]);
    let dv23 = g.mul2(w[1], w[2]);
    let u = [
        [g.add2(dv22, dv33), g.sub(dv12, wp[2]), g.add2(dv13, wp[1])],
        [g.add2(dv12, wp[2]), g.add2(dv11, dv33), g.sub(dv23, wp[0])],
        [g.sub(dv13, wp[1]), g.add2(dv23, wp[0]), g.add2(dv11, dv22)],
    ];
    (u, [dv11, dv22, dv33, dv12, dv13, dv23])
}

pub(crate) fn mat_vec(g: &mut Graph, m: &[Vec3; 3], x: &Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(m[r][k], x[k])).collect();
        g.add(&terms)
    })
}

/// The forward recursion of the module docs over the frames of the equivalent tree of
/// `robot` (cut and closure frames are not visited), from the base motion `base`.
///
/// # Panics
/// If a tree frame's antecedent is not a tree frame with a smaller number (or 0).
pub fn link_motion(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, base: &BaseMotion, level: Level) -> LinkMotion {
    link_motion_at(robot, g, symbols, base, level, true)
}

/// [`link_motion`], with the joint velocities q̇j (`velocities`) or with q̇ = 0: the recursion
/// of the inertial and gravitational loads of [`partial_loads`](crate::dynamic::partial_loads).
pub(crate) fn link_motion_at(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    base: &BaseMotion,
    level: Level,
    velocities: bool,
) -> LinkMotion {
    let zero = g.int(0);
    let acc_base = (level != Level::Velocities).then(|| {
        let (u, dv) = u_matrix(g, &base.w, &base.wp);
        FrameAcceleration { wp: base.wp, u, dv, vsp: [zero; 3], vp: base.vp }
    });
    let mut frames = vec![FrameMotion {
        frame: 0,
        ant: 0,
        transform: Mat4::identity(g),
        w_ant: base.w,
        w: base.w,
        v: base.v,
        acc: acc_base,
    }];
    let mut index: HashMap<usize, usize> = HashMap::from([(0, 0)]);
    for f in robot.frames.iter().filter(|f| f.role == FrameRole::Tree) {
        let j = f.j;
        let i = f.ant;
        let prev = *index
            .get(&i)
            .filter(|_| i < j)
            .map(|&k| &frames[k])
            .unwrap_or_else(|| panic!("frame {j}: antecedent {i} is not an earlier frame of the tree"));
        let t = transform(robot, g, j as FrameId);
        let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
        let sym = |g: &mut Graph, name: &str| lower_expr(g, &Expr::sym(name), symbols);
        let (qp, qdp) = match (&f.joint, f.sigma) {
            (Some(v), Sigma::Revolute | Sigma::Prismatic) => {
                let qdp = if level == Level::Accelerations { sym(g, &v.qdp) } else { zero };
                (if velocities { sym(g, &v.qp) } else { zero }, qdp)
            }
            _ => (zero, zero),
        };
        let (revolute, prismatic) = (f.sigma == Sigma::Revolute, f.sigma == Sigma::Prismatic);
        // jωi, jωj
        let w_ant = rotate_back(g, &t, &prev.w);
        let mut w = w_ant;
        if revolute {
            w[2] = g.add2(w_ant[2], qp);
        }
        // jVj
        let wxp = cross(g, &prev.w, &p);
        let s = add3(g, &prev.v, &wxp);
        let mut v = rotate_back(g, &t, &s);
        if prismatic {
            v[2] = g.add2(v[2], qp);
        }
        let acc = prev.acc.map(|pa| {
            // jωi × q̇j jaj = (WI2j q̇j, −WI1j q̇j, 0)
            let x = g.mul2(w_ant[0], qp);
            let wxa = [g.mul2(w_ant[1], qp), g.neg(x)];
            let mut wp = rotate_back(g, &t, &pa.wp);
            if revolute {
                wp[0] = g.add2(wp[0], wxa[0]);
                wp[1] = g.add2(wp[1], wxa[1]);
                wp[2] = g.add2(wp[2], qdp);
            }
            let (u, dv) = u_matrix(g, &w, &wp);
            let up = mat_vec(g, &pa.u, &p);
            let vsp = add3(g, &pa.vp, &up);
            let mut vp = rotate_back(g, &t, &vsp);
            if prismatic {
                let two = g.int(2);
                for (k, x) in wxa.iter().enumerate() {
                    let x2 = g.mul2(two, *x);
                    vp[k] = g.add2(vp[k], x2);
                }
                vp[2] = g.add2(vp[2], qdp);
            }
            FrameAcceleration { wp, u, dv, vsp, vp }
        });
        index.insert(j, frames.len());
        frames.push(FrameMotion { frame: j, ant: i, transform: t, w_ant, w, v, acc });
    }
    LinkMotion { level, frames, index }
}

/// The naming hook of the kinematic models: `Sj`, `Cj`, then the recursion's names, never a
/// node that is one of the selected outputs.
pub(crate) fn motion_listing(
    g: Graph,
    symbols: &SymbolMap,
    motion: &LinkMotion,
    outputs: Vec<(String, ExprId)>,
    select: &[&str],
) -> ModelListing {
    named_listing(g, symbols, motion.names(), outputs, select)
}

/// The naming hook of the recursive models: `Sj`, `Cj`, then `names` (the first name of a node
/// wins), never a node that is one of the selected outputs.
pub(crate) fn named_listing(
    g: Graph,
    symbols: &SymbolMap,
    names: Vec<(String, ExprId)>,
    outputs: Vec<(String, ExprId)>,
    select: &[&str],
) -> ModelListing {
    let mut by_node: HashMap<ExprId, String> = HashMap::new();
    for (n, e) in names {
        by_node.entry(e).or_insert(n);
    }
    let selected: HashSet<ExprId> = outputs
        .iter()
        .filter(|(n, _)| select.iter().any(|p| robotc_symbolic::optimize::matches(p, n)))
        .map(|(_, e)| *e)
        .collect();
    let mut hook = |g: &Graph, e: ExprId| -> Option<String> {
        if let Some(n) = sin_cos_name(g, symbols, e) {
            return Some(n);
        }
        if selected.contains(&e) {
            return None;
        }
        by_node.get(&e).cloned()
    };
    optimized_listing(g, outputs, select, &mut hook)
}

/// The outputs `{prefix}kj`, k = 1 … 3, of `v` for frame `j`.
pub(crate) fn named3(prefix: &str, j: usize, v: &Vec3) -> Vec<(String, ExprId)> {
    v.iter().enumerate().map(|(k, &e)| (format!("{prefix}{}{j}", k + 1), e)).collect()
}

/// The `vel` model (5.6.4): the velocities of the links projected in their own frames, for
/// every frame j of the equivalent tree: `W1j W2j W3j` (jωj) and `V1j V2j V3j` (jVj), from
/// the base velocities of `robot.base` (zero for a fixed base). `select` keeps the outputs
/// named exactly or by prefix (`W*`, `V16`, `*`). `options` has no effect: the recursion
/// multiplies one a(j)Aj at a time, so no sums of joint angles arise.
pub fn velocity_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let base = BaseMotion::of_robot(robot, &mut g, &symbols);
    let motion = link_motion(robot, &mut g, &symbols, &base, Level::Velocities);
    let mut outputs = Vec::new();
    for f in motion.tree() {
        outputs.extend(named3("W", f.frame, &f.w));
        outputs.extend(named3("V", f.frame, &f.v));
    }
    motion_listing(g, &symbols, &motion, outputs, select)
}
