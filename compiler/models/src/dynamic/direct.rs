//! The direct dynamic model in customized form (guide appendix 4, 5.7.5: `ddm`): the joint
//! accelerations q̈j (`QDPj`) from q, q̇, the joint torques Γj (`GAMj`), gravity, the base
//! motion, friction, rotor inertias and the wrench of the links, by the recursive
//! articulated-body method of appendix 4 ([Armstrong 79, Featherstone 83, Brandl 86]): no
//! inertia matrix is formed or inverted; one scalar division per joint.
//!
//! # Notations (A4.2)
//!
//! Spatial (6×1) vectors put the linear part first: the kinematic screw jVj = [jVj; jωj], the
//! accelerations jV̇j = [jV̇j; jω̇j] (the classical accelerations of the origin Oj, as (3.49)
//! gives them), the forces jFj = [jfj; jnj] of link a(j) on link j at Oj. For j and i = a(j):
//!
//! ```text
//! jaj  = [σj jaj; σ̄j jaj]  (jaj = [0 0 1]ᵀ)                              (A4-2)
//! jJj  = [Mj I3, −[jMSj×]; [jMSj×], jJj]   (the spatial inertia, about Oj) (A4-3)
//! jTi  = [jAi, −jAi [iPj×]; 0, jAi]                                        (A4-6)
//! jV̇j  = jTi iV̇i + q̈j jaj + jγj                                          (A4-11)
//! jγj  = [jAi (iωi × (iωi × iPj)) + 2σj jωi × q̇j jaj; σ̄j jωi × q̇j jaj]      (A4-12)
//! jβj  = −[fej; nej] − [jωj × (jωj × jMSj); jωj × (jJj jωj)]                (A4-15)
//! τj   = Γj − FSj sign(q̇j) − FVj q̇j                                        (A4-5)
//! ```
//!
//! with fej, nej the wrench of link j on the environment (FX … CZ). The forces of the links k
//! carried by j (a(k) = j) are brought to Oj by kTjᵀ (A4-8).
//!
//! # The algorithm (A4.3)
//!
//! Backward, for j = n … 1 (the links k carried by j are done before j; a tree has any number
//! of them, a serial robot one, k = j + 1):
//!
//! ```text
//! jJj*  = jJj + Σk kTjᵀ kKk kTj                                            (A4-23)
//! jβj*  = jβj − Σk kTjᵀ kαk                                                (A4-24)
//! Hj    = jajᵀ jJj* jaj + IAj,  Dj = 1/Hj                                   (A4-17)
//! wj    = jajᵀ jβj* + τj
//! jKj   = jJj* − jJj* jaj Dj jajᵀ jJj*                                      (A4-19)
//! jαj   = jKj jγj + jJj* jaj Dj wj − jβj*                                    (A4-20)
//! ```
//!
//! then forward, for j = 1 … n, from 0V̇0 = [0V̇0 − g; 0ω̇0] (the base motion of `robot.base`
//! and gravity, as the Newton–Euler model starts, 3.4: "V̇0 = −g"):
//!
//! ```text
//! jRj   = jTi iV̇i + jγj
//! q̈j    = Dj (wj − jajᵀ jJj* jRj)
//! jV̇j   = jRj + q̈j jaj
//! jFj   = jJj* jV̇j − jβj*          (the reactions: Ekj, Nkj)
//! ```
//!
//! jajᵀ jJj* is a row of jJj* (the third for a prismatic joint, the sixth for a revolute
//! one), so the guide's jvj = jJj* jaj costs nothing. The screw transformations are never
//! formed as 6×6 matrices: jTi x = [jAi (v + ω × iPj); jAi ω], jTiᵀ [f; n] = [iAj f; iAj n +
//! iPj × iAj f], and jTiᵀ jKj jTi is computed by blocks, from K' = diag(iAj, iAj) jKj
//! diag(jAi, jAi): [K'11, K'12 − K'11 [iPj×]; ·ᵀ, K'22 + [iPj×] (K'12 − K'11 [iPj×]) +
//! ([iPj×] K'12)ᵀ], symmetric (upper triangles only). The guide's LWj is computed as
//! jωi × (jωi × JPRj).
//!
//! A fixed frame (σj = 2) has no joint: its link is rigidly attached to a(j), jaj = 0, and the
//! formulas above reduce to jKj = jJj*, jαj = jJj* jγj − jβj*, jV̇j = jRj: its inertia adds to
//! the articulated body of its antecedent. An elastic joint (`frame.stiffness = Some(Kj)`,
//! guide 1.3, example 1.5, A4.1) has no input torque: Γj = −Kj qj. Cut and closure frames are
//! not visited: for a closed loop this is the model of the equivalent tree. The accelerations
//! of the active joints of a closed loop are q̈a = Ac⁻¹ (Γm − Hc) (the inertia matrix and H of
//! the closed structure), which the closed-loop models compute, not this one.
//!
//! # Names (A4.4)
//!
//! The velocity recursion's (`WIkj`, `Wkj`, [`link_motion`]), then: `SWkj` (jωj × (jωj ×
//! jMSj)), `JWkj` (jJj jωj), `KWkj` (jωj × jJj jωj), `LWkj` (jAi (iωi × (iωi × iPj)) = jωi × (jωi × jAi iPj)),
//! `JPRkj` (jAi iPj, the guide's JPRJ), `MJEabj` (jJj*, symmetric, a ≤ b), `VBEkj` (jβj*),
//! `Hj`, `GKabj` (jKj), `VSkj` (jKj jγj + jJj* jaj Dj wj), `APkj` (jαj), `TKTabj` (jTa(j)ᵀ jKj
//! jTa(j), what link j adds to the articulated inertia of a(j)), `VRkj` (jRj), `WPkj`, `VPkj`
//! (jω̇j, jV̇j), `Ekj`, `Nkj` (jfj, jnj); the guide's Dj is `HIj` (`Dj` would collide with the
//! geometric parameters Dj), τj `TAUj` and wj `WTAUj`. The outputs are `QDPj` and the
//! reactions `Ekj`, `Nkj`.

use std::collections::HashMap;

use robotc_ir::{Expr, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph, SymbolKind};

use super::{LinkParams, Terms, tree_joints};
use crate::geometric::Mat4;
use crate::kinematic::velocities::{BaseMotion, Level, Vec3, add3, cross, link_motion, named_listing, rotate_back};
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// A spatial (6×1) vector: linear part first.
pub type Vec6 = [ExprId; 6];
/// A (6×6) matrix, rows.
pub type Mat6 = [[ExprId; 6]; 6];

/// jTi x (A4-6, A4-7) from `t` = iTj, for a motion x = [v; ω] of frame i:
/// [jAi (v + ω × iPj); jAi ω].
fn transform_motion(g: &mut Graph, t: &Mat4, x: &Vec6) -> Vec6 {
    let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
    let (v, w) = ([x[0], x[1], x[2]], [x[3], x[4], x[5]]);
    let wxp = cross(g, &w, &p);
    let s = add3(g, &v, &wxp);
    let top = rotate_back(g, t, &s);
    let bottom = rotate_back(g, t, &w);
    [top[0], top[1], top[2], bottom[0], bottom[1], bottom[2]]
}

/// jTiᵀ x (A4-8) from `t` = iTj, for a force x = [f; n] at Oj in frame j: [iAj f; iAj n + iPj ×
/// iAj f], the force at Oi in frame i.
fn transform_force(g: &mut Graph, t: &Mat4, x: &Vec6) -> Vec6 {
    let rot = |g: &mut Graph, v: &Vec3| -> Vec3 {
        std::array::from_fn(|r| {
            let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[r][k], v[k])).collect();
            g.add(&ts)
        })
    };
    let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
    let f = rot(g, &[x[0], x[1], x[2]]);
    let n = rot(g, &[x[3], x[4], x[5]]);
    let pxf = cross(g, &p, &f);
    let n = add3(g, &n, &pxf);
    [f[0], f[1], f[2], n[0], n[1], n[2]]
}

fn mat_vec6(g: &mut Graph, m: &Mat6, x: &Vec6) -> Vec6 {
    std::array::from_fn(|r| {
        let ts: Vec<ExprId> = (0..6).map(|k| g.mul2(m[r][k], x[k])).collect();
        g.add(&ts)
    })
}

type Mat3 = [Vec3; 3];

/// A m Aᵀ, A the rotation of `t` (upper triangle only when `sym`, mirrored).
fn rotate3(g: &mut Graph, t: &Mat4, m: &Mat3, sym: bool) -> Mat3 {
    // m Aᵀ: (m Aᵀ)[r][c] = Σk m[r][k] A[c][k]
    let mat: Mat3 = std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(m[r][k], t.m[c][k])).collect();
            g.add(&ts)
        })
    });
    let zero = g.int(0);
    let mut out = [[zero; 3]; 3];
    for (r, c) in (0..3).flat_map(|r| (if sym { r } else { 0 }..3).map(move |c| (r, c))) {
        let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[r][k], mat[k][c])).collect();
        out[r][c] = g.add(&ts);
        if sym {
            out[c][r] = out[r][c];
        }
    }
    out
}

/// [P×] m (column c: P × m[:, c]).
fn skew_mul(g: &mut Graph, p: &Vec3, m: &Mat3) -> Mat3 {
    let cols: [Vec3; 3] = std::array::from_fn(|c| {
        let col = [m[0][c], m[1][c], m[2][c]];
        cross(g, p, &col)
    });
    std::array::from_fn(|r| std::array::from_fn(|c| cols[c][r]))
}

/// jTa(j)ᵀ K jTa(j) for a symmetric K, with `t` = a(j)Tj = [A P]: with K' = diag(A, A) K
/// diag(Aᵀ, Aᵀ) (blocks K'11, K'12, K'22),
/// [K'11, K'12 − K'11 [P×]; ·ᵀ, K'22 + [P×] (K'12 − K'11 [P×]) + ([P×] K'12)ᵀ].
fn congruence(g: &mut Graph, t: &Mat4, k: &Mat6) -> Mat6 {
    let block = |r0: usize, c0: usize| -> Mat3 { std::array::from_fn(|r| std::array::from_fn(|c| k[r0 + r][c0 + c])) };
    let (k11, k12, k22) = (block(0, 0), block(0, 3), block(3, 3));
    let k11 = rotate3(g, t, &k11, true);
    let k12 = rotate3(g, t, &k12, false);
    let k22 = rotate3(g, t, &k22, true);
    let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
    // K'12 − K'11 [P×]: row r is K'12[r] − K'11[r] × P
    let r12: Mat3 = std::array::from_fn(|r| {
        let x = cross(g, &k11[r], &p);
        std::array::from_fn(|c| g.sub(k12[r][c], x[c]))
    });
    let w = skew_mul(g, &p, &r12);
    let x = skew_mul(g, &p, &k12);
    let zero = g.int(0);
    let mut out = [[zero; 6]; 6];
    for r in 0..3 {
        for c in 0..3 {
            out[r][c] = k11[r][c];
            out[r][c + 3] = r12[r][c];
            out[c + 3][r] = r12[r][c];
        }
        for c in r..3 {
            let e = g.add(&[k22[r][c], w[r][c], x[c][r]]);
            out[r + 3][c + 3] = e;
            out[c + 3][r + 3] = e;
        }
    }
    out
}

/// The quantities of one link of the tree.
#[derive(Clone, Debug)]
pub struct ArticulatedLink {
    /// The frame j.
    pub frame: usize,
    /// a(j).
    pub ant: usize,
    /// The component of jaj that is 1: 2 (prismatic), 5 (revolute); `None` for a fixed frame.
    pub axis: Option<usize>,
    /// a(j)Tj.
    pub transform: Mat4,
    /// jAi iPj (JPRkj).
    pub jpr: Vec3,
    /// jωj × (jωj × jMSj) (SWkj).
    pub sw: Vec3,
    /// jJj jωj (JWkj).
    pub jw: Vec3,
    /// jωj × jJj jωj (KWkj).
    pub kw: Vec3,
    /// jAi (iωi × (iωi × iPj)) (LWkj).
    pub lw: Vec3,
    /// jγj (A4-12).
    pub gamma: Vec6,
    /// jJj* (MJEabj).
    pub mje: Mat6,
    /// jβj* (VBEkj).
    pub vbe: Vec6,
    /// Hj, Dj = 1/Hj, τj, wj (joints only).
    pub h: Option<[ExprId; 4]>,
    /// jKj (GKabj).
    pub gk: Mat6,
    /// jKj jγj + jJj* jaj Dj wj (VSkj; joints only).
    pub vs: Option<Vec6>,
    /// jαj (APkj).
    pub ap: Vec6,
    /// jTa(j)ᵀ jKj jTa(j) (TKTabj).
    pub tkt: Mat6,
    /// jRj (VRkj).
    pub vr: Vec6,
    /// q̈j (joints only).
    pub qdp: Option<ExprId>,
    /// jV̇j = [jV̇j; jω̇j].
    pub acc: Vec6,
    /// jFj = [jfj; jnj] (Ekj, Nkj).
    pub force: Vec6,
}

/// The result of the two recursions.
#[derive(Clone, Debug)]
pub struct DirectDynamics {
    /// The velocity recursion.
    pub motion: crate::kinematic::velocities::LinkMotion,
    /// The links of the tree, in frame order.
    pub links: Vec<ArticulatedLink>,
}

/// Runs the recursions of the module docs on `robot`.
pub fn direct_dynamics(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, terms: Terms) -> DirectDynamics {
    let base = BaseMotion::of_robot(robot, g, symbols);
    let motion = link_motion(robot, g, symbols, &base, Level::Velocities);
    let zero = g.int(0);
    let one = g.int(1);
    let joints: HashMap<usize, bool> = tree_joints(robot).into_iter().collect();
    let mut links: Vec<ArticulatedLink> = Vec::new();
    let mut at: HashMap<usize, usize> = HashMap::new();
    // per link: Ij, βj, γj
    let mut inertia: Vec<Mat6> = Vec::new();
    let mut beta: Vec<Vec6> = Vec::new();
    let mut params: Vec<LinkParams> = Vec::new();
    for f in motion.tree() {
        let j = f.frame;
        let p = LinkParams::of_frame(robot, j, g, symbols, terms);
        let axis = joints.get(&j).map(|&prismatic| if prismatic { 2 } else { 5 });
        let pos: Vec3 = [f.transform.m[0][3], f.transform.m[1][3], f.transform.m[2][3]];
        let jpr = rotate_back(g, &f.transform, &pos);
        // LWj = jAi (iωi × (iωi × iPj))
        // = jωi × (jωi × JPRj)
        let wxp = cross(g, &f.w_ant, &jpr);
        let lw = cross(g, &f.w_ant, &wxp);
        let mut gamma: Vec6 = [lw[0], lw[1], lw[2], zero, zero, zero];
        if let Some(a) = axis {
            let v = robot.frame(j).and_then(|fr| fr.joint.as_ref()).expect("joint");
            let qp = lower_expr(g, &Expr::sym(&v.qp), symbols);
            // jωi × q̇j jaj = (WI2j q̇j, −WI1j q̇j, 0)
            let x = g.mul2(f.w_ant[0], qp);
            let wxa = [g.mul2(f.w_ant[1], qp), g.neg(x)];
            if a == 2 {
                let two = g.int(2);
                for k in 0..2 {
                    let t = g.mul2(two, wxa[k]);
                    gamma[k] = g.add2(gamma[k], t);
                }
            } else {
                gamma[3] = wxa[0];
                gamma[4] = wxa[1];
            }
        }
        // Ij (A4-3)
        let [xx, xy, xz, yy, yz, zz] = p.inertia;
        let [mx, my, mz] = p.ms;
        let (nmx, nmy, nmz) = (g.neg(mx), g.neg(my), g.neg(mz));
        let m = p.mass;
        let ij: Mat6 = [
            [m, zero, zero, zero, mz, nmy],
            [zero, m, zero, nmz, zero, mx],
            [zero, zero, m, my, nmx, zero],
            [zero, nmz, my, xx, xy, xz],
            [mz, zero, nmx, xy, yy, yz],
            [nmy, mx, zero, xz, yz, zz],
        ];
        // βj (A4-15)
        let wms = cross(g, &f.w, &p.ms);
        let sw = cross(g, &f.w, &wms);
        let jmat = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        let jw = crate::kinematic::velocities::mat_vec(g, &jmat, &f.w);
        let kw = cross(g, &f.w, &jw);
        let bj: Vec6 = std::array::from_fn(|k| {
            let (env, nl) = if k < 3 { (p.force[k], sw[k]) } else { (p.moment[k - 3], kw[k - 3]) };
            let s = g.add2(env, nl);
            g.neg(s)
        });
        at.insert(j, links.len());
        inertia.push(ij);
        beta.push(bj);
        params.push(p);
        let z6 = [zero; 6];
        links.push(ArticulatedLink {
            frame: j,
            ant: f.ant,
            axis,
            transform: f.transform,
            jpr,
            sw,
            jw,
            kw,
            lw,
            gamma,
            mje: [z6; 6],
            vbe: z6,
            h: None,
            gk: [z6; 6],
            vs: None,
            ap: z6,
            tkt: [z6; 6],
            vr: z6,
            qdp: None,
            acc: z6,
            force: z6,
        });
    }
    // backward: children have larger numbers than their antecedent
    let mut mje_sum: HashMap<usize, Vec<Mat6>> = HashMap::new();
    let mut vbe_sum: HashMap<usize, Vec<Vec6>> = HashMap::new();
    for idx in (0..links.len()).rev() {
        let j = links[idx].frame;
        let extra_m = mje_sum.remove(&j).unwrap_or_default();
        let extra_b = vbe_sum.remove(&j).unwrap_or_default();
        let mut mje = inertia[idx];
        for a in 0..6 {
            for b in a..6 {
                let mut ts = vec![inertia[idx][a][b]];
                ts.extend(extra_m.iter().map(|m| m[a][b]));
                mje[a][b] = g.add(&ts);
                mje[b][a] = mje[a][b];
            }
        }
        let vbe: Vec6 = std::array::from_fn(|k| {
            let mut ts = vec![beta[idx][k]];
            for b in &extra_b {
                ts.push(g.neg(b[k]));
            }
            g.add(&ts)
        });
        let gamma = links[idx].gamma;
        let (gk, ap, h, vs) = match links[idx].axis {
            Some(a) => {
                let frame = robot.frame(j).expect("frame");
                let v = frame.joint.as_ref().expect("joint");
                let p = &params[idx];
                let hj = g.add2(mje[a][a], p.ia);
                let dj = g.div(one, hj);
                let qp = lower_expr(g, &Expr::sym(&v.qp), symbols);
                let gam = match &frame.stiffness {
                    Some(k) => {
                        let k = lower_expr(g, k, symbols);
                        let q = lower_expr(g, &Expr::sym(&v.q), symbols);
                        let kq = g.mul2(k, q);
                        g.neg(kq)
                    }
                    None => g.var(&format!("GAM{j}"), SymbolKind::CONSTANT),
                };
                let sign = g.sign(qp);
                let fs = g.mul2(p.fs, sign);
                let fv = g.mul2(p.fv, qp);
                let (nfs, nfv) = (g.neg(fs), g.neg(fv));
                let tau = g.add(&[gam, nfs, nfv]);
                let w = g.add2(vbe[a], tau);
                // jJj* jaj = column a of jJj*
                let u: Vec6 = std::array::from_fn(|r| mje[r][a]);
                let du: Vec6 = std::array::from_fn(|r| g.mul2(dj, u[r]));
                let mut gk = mje;
                for r in 0..6 {
                    for c in r..6 {
                        let x = g.mul2(du[r], u[c]);
                        gk[r][c] = g.sub(mje[r][c], x);
                        gk[c][r] = gk[r][c];
                    }
                }
                let kg = mat_vec6(g, &gk, &gamma);
                let vs: Vec6 = std::array::from_fn(|r| {
                    let x = g.mul2(du[r], w);
                    g.add2(kg[r], x)
                });
                let ap: Vec6 = std::array::from_fn(|r| g.sub(vs[r], vbe[r]));
                (gk, ap, Some([hj, dj, tau, w]), Some(vs))
            }
            None => {
                let kg = mat_vec6(g, &mje, &gamma);
                let ap: Vec6 = std::array::from_fn(|r| g.sub(kg[r], vbe[r]));
                (mje, ap, None, None)
            }
        };
        let ant = links[idx].ant;
        if ant != 0 {
            let t = links[idx].transform;
            let tkt = congruence(g, &t, &gk);
            let tap = transform_force(g, &t, &ap);
            mje_sum.entry(ant).or_default().push(tkt);
            vbe_sum.entry(ant).or_default().push(tap);
            links[idx].tkt = tkt;
        }
        let l = &mut links[idx];
        (l.mje, l.vbe, l.gk, l.ap, l.h, l.vs) = (mje, vbe, gk, ap, h, vs);
    }
    // forward: from 0V̇0 = [0V̇0 − g; 0ω̇0]
    let mut acc0: Vec6 = [zero; 6];
    for k in 0..3 {
        let gk = lower_expr(g, &robot.gravity[k], symbols);
        acc0[k] = g.sub(base.vp[k], gk);
        acc0[k + 3] = base.wp[k];
    }
    for idx in 0..links.len() {
        let ant = links[idx].ant;
        let prev = if ant == 0 { acc0 } else { links[at[&ant]].acc };
        let l = &links[idx];
        let tv = transform_motion(g, &l.transform, &prev);
        let vr: Vec6 = std::array::from_fn(|k| g.add2(tv[k], l.gamma[k]));
        let mut acc = vr;
        let mut qdp = None;
        if let (Some(a), Some([_, dj, _, w])) = (l.axis, l.h) {
            let ts: Vec<ExprId> = (0..6)
                .map(|r| {
                    let x = g.mul2(l.mje[a][r], vr[r]);
                    g.neg(x)
                })
                .chain([w])
                .collect();
            let s = g.add(&ts);
            let q = g.mul2(dj, s);
            acc[a] = g.add2(vr[a], q);
            qdp = Some(q);
        }
        let mv = mat_vec6(g, &l.mje, &acc);
        let force: Vec6 = std::array::from_fn(|k| g.sub(mv[k], l.vbe[k]));
        let l = &mut links[idx];
        (l.vr, l.acc, l.qdp, l.force) = (vr, acc, qdp, force);
    }
    DirectDynamics { motion, links }
}

impl DirectDynamics {
    /// The names of the module docs, in priority order.
    fn names(&self) -> Vec<(String, ExprId)> {
        let mut out = self.motion.names();
        let push = |out: &mut Vec<(String, ExprId)>, prefix: &str, v: &[ExprId], j: usize| {
            for (k, &e) in v.iter().enumerate() {
                out.push((format!("{prefix}{}{j}", k + 1), e));
            }
        };
        let sym6 = |out: &mut Vec<(String, ExprId)>, prefix: &str, m: &Mat6, j: usize| {
            for (a, row) in m.iter().enumerate() {
                for (b, &e) in row.iter().enumerate().skip(a) {
                    out.push((format!("{prefix}{}{}{j}", a + 1, b + 1), e));
                }
            }
        };
        for l in &self.links {
            let j = l.frame;
            push(&mut out, "VP", &l.acc[..3], j);
            push(&mut out, "WP", &l.acc[3..], j);
            push(&mut out, "E", &l.force[..3], j);
            push(&mut out, "N", &l.force[3..], j);
        }
        for l in &self.links {
            let j = l.frame;
            push(&mut out, "JPR", &l.jpr, j);
            push(&mut out, "SW", &l.sw, j);
            push(&mut out, "JW", &l.jw, j);
            push(&mut out, "KW", &l.kw, j);
            push(&mut out, "LW", &l.lw, j);
            sym6(&mut out, "MJE", &l.mje, j);
            push(&mut out, "VBE", &l.vbe, j);
            if let Some([h, d, tau, w]) = l.h {
                out.push((format!("H{j}"), h));
                out.push((format!("HI{j}"), d));
                out.push((format!("TAU{j}"), tau));
                out.push((format!("WTAU{j}"), w));
            }
            sym6(&mut out, "GK", &l.gk, j);
            if let Some(vs) = &l.vs {
                push(&mut out, "VS", vs, j);
            }
            push(&mut out, "AP", &l.ap, j);
            sym6(&mut out, "TKT", &l.tkt, j);
            push(&mut out, "VR", &l.vr, j);
        }
        out
    }
}

/// The `ddm` model (5.7.5): `QDPj`, the acceleration of every joint of the equivalent tree,
/// and the reactions `Ekj`, `Nkj` (jfj, jnj: the force and moment of a(j) on link j) when
/// `select` asks for them (`QDP*` keeps the accelerations only). Inputs: q, q̇, `GAMj` of the
/// joints that are not elastic, and the parameters.
pub fn direct_dynamic_model(robot: &Robot, terms: Terms, select: &[&str], options: &ModelOptions) -> ModelListing {
    let _ = options;
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let dd = direct_dynamics(robot, &mut g, &symbols, terms);
    let mut outputs = Vec::new();
    for l in &dd.links {
        if let Some(q) = l.qdp {
            debug_assert!(robot.frame(l.frame).is_some_and(|f| f.sigma != Sigma::Fixed));
            outputs.push((format!("QDP{}", l.frame), q));
        }
    }
    for l in &dd.links {
        for (prefix, v) in [("E", &l.force[..3]), ("N", &l.force[3..])] {
            outputs.extend(v.iter().enumerate().map(|(k, &e)| (format!("{prefix}{}{}", k + 1, l.frame), e)));
        }
    }
    let names = dd.names();
    named_listing(g, &symbols, names, outputs, select)
}
