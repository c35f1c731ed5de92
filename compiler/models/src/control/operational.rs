//! Decoupling nonlinear control in the operational space (guide 3.6.4.3), for a serial robot
//! with six joints and a fixed base:
//!
//! ```text
//! Γ = Â J⁻¹ (W − J̇q̇) + Ĥ                                  (3.128)
//! W = Ẍd + Kd (Ẋd − Ẋ) + Kp ex                             (3.129)
//! ex = [dXp; dXr], dXp = 0Pnd − 0Pn,                        (3.132)
//!      dXr = ½ (0sn × 0snd + 0nn × 0nnd + 0an × 0and)       (3.133)
//! Ẋ = [0Vn; 0ωn]                                           (3.134)
//! ```
//!
//! computed as the guide's figure 3.4 does, by the Newton–Euler algorithm with the current
//! positions and velocities and the accelerations q̈ = J⁻¹ (W − J̇q̇) (3.131):
//!
//! - 0Tn by the geometric model, Ẋ from the velocity recursion (2.28) (nVn, nωn turned by 0An);
//! - J̇q̇ = [0An nΦn; 0An nΨn] by the recursion of `jpqp` (3.136)–(3.138), q̈ = 0;
//! - J⁻¹ through the Jacobian iJn,j of the kinematic models, whose inverse is symbolic for the
//!   frames the guide recommends (2.46)–(2.47): 0Jn = diag(0Ai, 0Ai) [I −L̂; 0 I] iJn,j with
//!   L = iLj,n, so J⁻¹ y = iJn,j⁻¹ z, z = [I L̂; 0 I] diag(iA0, iA0) y. The frames are the
//!   caller's, else (p, p + 1) with p = n/2 (3J6,4 for six joints, 2.5), else the first pair of
//!   frames of the chain whose iJn,j has a symbolic inverse, else (p, p + 1) again;
//! - when that iJn,j has no symbolic inverse (no spherical wrist: a UR5-type arm), q̈ is the
//!   result of a generated numeric LU solve iJn,j q̈ = z in the middle of the listing, as the
//!   guide advises for such matrices (5.6.3): the listing computes the elements `JJrs` of
//!   iJn,j and `YJk` of z, the solve gives q̈ as the symbols `QDPCj`
//!   ([`crate::LinearSolve::then`]), and the assignments after it are the Newton–Euler
//!   recursion that reads them;
//! - the `dyn` recursion with QDPj replaced by q̈j.
//!
//! The Newton–Euler step reuses Φj and Ψj (3.139)–(3.143): jV̇j = jΦj + jbj,
//! jω̇j = jΨj + jej, jUj = jU*j + [jej×], where jbj, jej are the accelerations of q̈ alone
//! (jbj = jAi (ibi + iei × iPj) + σj q̈j jaj, jej = jAi iei + σ̄j q̈j jaj, 0b0 = −g, 0e0 = 0);
//! the forces and torques are then those of `dyn`.
//!
//! # Names
//!
//! Inputs besides q, q̇ and the robot's parameters: the desired situation `PXD PYD PZD`
//! (0Pnd), `SXD SYD SZD`, `NXD NYD NZD`, `AXD AYD AZD` (the columns 0snd, 0nnd, 0and of the
//! desired orientation), the desired velocity `VXD VYD VZD WXD WYD WZD` (0Vnd, 0ωnd) and
//! acceleration `VPXD … WPZD`, and the gains `KPXk`, `KDXk`, k = 1 … 6 over the rows of X
//! (vx, vy, vz, ωx, ωy, ωz). Intermediates: `EXk` (ex), `XPk` (Ẋ), `QDPCj` (q̈j of the law;
//! with the numeric solve, its results), and with the numeric solve the solve's inputs `JJrs`
//! (iJn,j, 1-based) and `YJk` (z, k = 1 … 6).

use std::collections::HashMap;

use robotc_ir::{Expr, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph, SymbolKind};

use super::ControlError;
use crate::dynamic::newton_euler::newton_euler_of_motion;
use crate::dynamic::{Terms, tree_joints};
use crate::geometric::{FrameId, transform_between};
use crate::kinematic::inverse::{InverseKind, inverse_kind, symbolic_inverse};
use crate::kinematic::jacobian::{jacobian_columns, jacobian_matrix};
use crate::kinematic::velocities::{
    BaseMotion, Level, LinkMotion, Vec3, add3, cross, link_motion, named_listing, rotate_back,
};
use crate::listing::ModelListing;
use crate::listing::{LinearSolve, Rhs, SolveMethod};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// The desired situation, velocity and acceleration inputs, in the order of the module docs.
pub const DESIRED: [&str; 24] = [
    "PXD", "PYD", "PZD", "SXD", "SYD", "SZD", "NXD", "NYD", "NZD", "AXD", "AYD", "AZD", "VXD", "VYD", "VZD", "WXD",
    "WYD", "WZD", "VPXD", "VPYD", "VPZD", "WPXD", "WPYD", "WPZD",
];

/// The frames (r, i, j) the law of `robot` uses: terminal frame r (default: the last frame),
/// projection i and intermediate frame j of iJr,j (module docs). The caller's i and j are
/// taken as they are (without a symbolic inverse, the law solves numerically); by default, the
/// guide's pair or the first with a symbolic inverse, else the guide's pair.
pub fn operational_frames(
    robot: &Robot,
    r: Option<FrameId>,
    i: Option<FrameId>,
    j: Option<FrameId>,
    options: &ModelOptions,
) -> Result<(FrameId, FrameId, FrameId), ControlError> {
    let err = |s: String| Err(ControlError::Operational(s));
    if !robot.loops.is_empty() {
        return err("closed loops: the operational-space law is for serial robots".into());
    }
    let b = &robot.base;
    let zero = |e: &Expr| e.eval(&|_| None) == Some(0.0);
    if !b.w.iter().chain(&b.wp).chain(&b.v).chain(&b.vp).all(zero) {
        return err("a moving base: the operational-space law is for a fixed base".into());
    }
    let r = r.unwrap_or(robot.n_links() as FrameId);
    let columns = jacobian_columns(robot, r);
    let joints: Vec<FrameId> = tree_joints(robot).iter().map(|&(f, _)| f as FrameId).collect();
    if columns.len() != 6 || joints != columns {
        return err(format!(
            "the operational-space law needs six joints, all on the chain to frame {r} (it has {} of {})",
            columns.len(),
            joints.len()
        ));
    }
    if i.is_some() || j.is_some() {
        let i = i.unwrap_or(0);
        return Ok((r, i, j.unwrap_or(i)));
    }
    let symbolic = |i: FrameId, j: FrameId| inverse_kind(robot, r, i, j, &[], &[], options) != InverseKind::Numeric;
    let guide = (columns[columns.len() / 2 - 1], columns[columns.len() / 2]);
    let mut candidates = vec![guide];
    let frames: Vec<FrameId> = std::iter::once(0).chain(columns.iter().copied()).collect();
    for &a in &frames {
        for &c in &frames {
            candidates.push((a, c));
        }
    }
    let (i, j) = candidates.into_iter().find(|&(i, j)| symbolic(i, j)).unwrap_or(guide);
    Ok((r, i, j))
}

fn rotate(g: &mut Graph, t: &crate::geometric::Mat4, x: &Vec3) -> Vec3 {
    std::array::from_fn(|row| {
        let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(t.m[row][k], x[k])).collect();
        g.add(&ts)
    })
}

/// The `ctc-operational` model (module docs): `GAMj` of the six joints.
#[allow(clippy::too_many_arguments)]
pub fn operational_model(
    robot: &Robot,
    r: Option<FrameId>,
    i: Option<FrameId>,
    j: Option<FrameId>,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ControlError> {
    let (r, i, j) = operational_frames(robot, r, i, j, options)?;
    let declared: std::collections::HashSet<&str> = robot.params.iter().map(|p| p.name.as_str()).collect();
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let g = &mut g;
    let input = |g: &mut Graph, name: &str, kind: SymbolKind| -> Result<ExprId, ControlError> {
        if declared.contains(name) {
            return Err(ControlError::NameClash(name.to_string()));
        }
        let s = g.symbol(name, kind);
        Ok(g.sym(s))
    };
    let mut desired = Vec::new();
    for (k, name) in DESIRED.iter().enumerate() {
        let kind = match k {
            0..12 => SymbolKind::JOINT_VAR,
            12..18 => SymbolKind::VELOCITY,
            _ => SymbolKind::ACCELERATION,
        };
        desired.push(input(g, name, kind)?);
    }
    let mut kp = Vec::new();
    let mut kd = Vec::new();
    for k in 1..=6 {
        kp.push(input(g, &format!("KPX{k}"), SymbolKind::CONSTANT)?);
    }
    for k in 1..=6 {
        kd.push(input(g, &format!("KDX{k}"), SymbolKind::CONSTANT)?);
    }
    // the situation error (3.132), (3.133)
    let t0r = transform_between(robot, g, 0, r as FrameId);
    let col = |t: &crate::geometric::Mat4, c: usize| -> Vec3 { [t.m[0][c], t.m[1][c], t.m[2][c]] };
    let d3 = |k: usize| -> Vec3 { [desired[k], desired[k + 1], desired[k + 2]] };
    let mut ex: Vec<ExprId> = (0..3).map(|k| g.sub(desired[k], t0r.m[k][3])).collect();
    let half = g.rat(1, 2);
    let (sxs, nxn, axa) =
        (cross(g, &col(&t0r, 0), &d3(3)), cross(g, &col(&t0r, 1), &d3(6)), cross(g, &col(&t0r, 2), &d3(9)));
    for k in 0..3 {
        let s = g.add(&[sxs[k], nxn[k], axa[k]]);
        ex.push(g.mul2(half, s));
    }
    // Ẋ (3.134) and J̇q̇ (3.136)–(3.138), projected in frame 0
    let fixed = BaseMotion::fixed(g);
    let motion = link_motion(robot, g, &symbols, &fixed, Level::Partial);
    let fr = *motion.get(r as usize).expect("the terminal frame");
    let acc = fr.acc.expect("partial accelerations");
    let xp: Vec<ExprId> = [rotate(g, &t0r, &fr.v), rotate(g, &t0r, &fr.w)].concat();
    let jpqp: Vec<ExprId> = [rotate(g, &t0r, &acc.vp), rotate(g, &t0r, &acc.wp)].concat();
    // y = W − J̇q̇ (3.129)
    let y: Vec<ExprId> = (0..6)
        .map(|k| {
            let ev = g.sub(desired[12 + k], xp[k]);
            let d = g.mul2(kd[k], ev);
            let p = g.mul2(kp[k], ex[k]);
            let m = g.neg(jpqp[k]);
            g.add(&[desired[18 + k], d, p, m])
        })
        .collect();
    // J⁻¹ y = iJr,j⁻¹ [I L̂; 0 I] diag(iA0, iA0) y
    let ti0 = transform_between(robot, g, i, 0);
    let uv = rotate(g, &ti0, &[y[0], y[1], y[2]]);
    let uw = rotate(g, &ti0, &[y[3], y[4], y[5]]);
    let parts = jacobian_matrix(robot, g, r, i, j, options);
    let lxu = cross(g, &parts.l, &uw);
    let z: Vec<ExprId> = (0..3).map(|k| g.add2(uv[k], lxu[k])).chain(uw).collect();
    // q̈ = iJr,j⁻¹ z: symbolic, or the results of a numeric solve iJr,j q̈ = z (module docs)
    let (qdd, solve) = match symbolic_inverse(g, &parts.jj) {
        Some(inv) => {
            let qdd = inv
                .iter()
                .map(|row| {
                    let ts: Vec<ExprId> = row.iter().zip(&z).map(|(&a, &b)| g.mul2(a, b)).collect();
                    g.add(&ts)
                })
                .collect();
            (qdd, None)
        }
        None => {
            let (qdd, solve, inputs) = numeric_solve(g, &parts.jj, &z, &parts.columns, &declared)?;
            (qdd, Some((solve, inputs)))
        }
    };
    // Newton–Euler with q̈ = J⁻¹ (W − J̇q̇) (3.131), its accelerations from Φj, Ψj (3.139)–(3.143)
    let mut qdd_of: HashMap<usize, ExprId> = HashMap::new();
    let mut extra: Vec<(String, ExprId)> = Vec::new();
    for (&frame, &a) in parts.columns.iter().zip(&qdd) {
        qdd_of.insert(frame as usize, a);
        extra.push((format!("QDPC{frame}"), a));
    }
    let mut joint_acc = |g: &mut Graph, j: usize| -> Option<ExprId> {
        if let Some(&a) = qdd_of.get(&j) {
            return Some(a);
        }
        let v = robot.frame(j).and_then(|f| f.joint.as_ref())?;
        Some(lower_expr(g, &Expr::sym(&v.qdp), &symbols))
    };
    let full = accelerations_from_partial(robot, g, &symbols, &motion, &mut joint_acc);
    let ne = newton_euler_of_motion(robot, g, &symbols, terms, full, &mut joint_acc);
    extra.extend(ex.iter().enumerate().map(|(k, &e)| (format!("EX{}", k + 1), e)));
    extra.extend(xp.iter().enumerate().map(|(k, &e)| (format!("XP{}", k + 1), e)));
    extra.extend(ne.names());
    // Ψj, Φj (their U*j are not named: Ursj is jUj's)
    extra.extend(motion.names().into_iter().filter(|(n, _)| n.starts_with("WPJ") || n.starts_with("VPJ")));
    let mut outputs: Vec<(String, ExprId)> = ne.torques.iter().map(|&(f, e)| (format!("GAM{f}"), e)).collect();
    let graph = std::mem::take(g);
    let Some((solve, inputs)) = solve else { return Ok(named_listing(graph, &symbols, extra, outputs, select)) };
    // the solve's inputs are outputs of the optimizer too, always selected
    let names: Vec<String> = inputs.iter().map(|(n, _)| n.clone()).collect();
    let select: Vec<&str> = names.iter().map(String::as_str).chain(select.iter().copied()).collect();
    outputs.splice(0..0, inputs);
    Ok(named_listing(graph, &symbols, extra, outputs, &select).with_solve_in_the_middle(solve))
}

/// The solve iJr,j q̈ = z (module docs) of `jj` (iJr,j, one column per joint of `columns`)
/// and `z`: the symbols `QDPCj` of its results q̈, the solve, and its inputs `JJrs`, `YJk` (an
/// error if the robot declares one of these names).
#[allow(clippy::type_complexity)]
fn numeric_solve(
    g: &mut Graph,
    jj: &[Vec<ExprId>],
    z: &[ExprId],
    columns: &[FrameId],
    declared: &std::collections::HashSet<&str>,
) -> Result<(Vec<ExprId>, LinearSolve, Vec<(String, ExprId)>), ControlError> {
    let fresh = |name: String| {
        if declared.contains(name.as_str()) { Err(ControlError::NameClash(name)) } else { Ok(name) }
    };
    let mut a = Vec::new();
    let mut inputs = Vec::new();
    for (r, row) in jj.iter().enumerate() {
        let mut names = Vec::new();
        for (c, &e) in row.iter().enumerate() {
            let name = fresh(format!("JJ{}{}", r + 1, c + 1))?;
            inputs.push((name.clone(), e));
            names.push(name);
        }
        a.push(names);
    }
    let mut b = Vec::new();
    for (k, &e) in z.iter().enumerate() {
        let name = fresh(format!("YJ{}", k + 1))?;
        inputs.push((name.clone(), e));
        b.push(vec![name]);
    }
    let mut x = Vec::new();
    let mut qdd = Vec::new();
    for &frame in columns {
        let name = fresh(format!("QDPC{frame}"))?;
        let s = g.symbol(&name, SymbolKind::INTERMEDIATE);
        qdd.push(g.sym(s));
        x.push(vec![name]);
    }
    let solve = LinearSolve { method: SolveMethod::Lu, a, b: Rhs::Matrix(b), negate: false, x, then: None };
    Ok((qdd, solve, inputs))
}

/// The accelerations of the Newton–Euler recursion from the partial ones (q̈ = 0) of `partial`
/// (3.139)–(3.143): jV̇j = jΦj + jbj, jω̇j = jΨj + jej, jUj = jU*j + [jej×], with
/// jbj = jAi (ibi + iei × iPj) + σj q̈j jaj, jej = jAi iei + σ̄j q̈j jaj, 0b0 = −g, 0e0 = 0
/// (the base fixed), q̈j = `qdd(j)`.
fn accelerations_from_partial(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    partial: &LinkMotion,
    qdd: &mut dyn FnMut(&mut Graph, usize) -> Option<ExprId>,
) -> LinkMotion {
    let zero = g.int(0);
    let gravity: Vec3 = std::array::from_fn(|k| {
        let gk = lower_expr(g, &robot.gravity[k], symbols);
        g.neg(gk)
    });
    let mut be: HashMap<usize, (Vec3, Vec3)> = HashMap::from([(0, (gravity, [zero; 3]))]);
    let mut full = partial.clone();
    full.level = Level::Accelerations;
    for f in full.frames.iter_mut().skip(1) {
        let (bi, ei) = be[&f.ant];
        let t = f.transform;
        let p: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
        let exp = cross(g, &ei, &p);
        let s = add3(g, &bi, &exp);
        let mut b = rotate_back(g, &t, &s);
        let mut e = rotate_back(g, &t, &ei);
        let frame = robot.frame(f.frame).expect("frame");
        if let Some(a) = frame.joint.as_ref().and(qdd(g, f.frame)) {
            match frame.sigma {
                Sigma::Prismatic => b[2] = g.add2(b[2], a),
                Sigma::Revolute => e[2] = g.add2(e[2], a),
                Sigma::Fixed => {}
            }
        }
        be.insert(f.frame, (b, e));
        let acc = f.acc.as_mut().expect("partial accelerations");
        acc.wp = add3(g, &acc.wp, &e);
        acc.vp = add3(g, &acc.vp, &b);
        // [e×]
        let skew = [[zero, g.neg(e[2]), e[1]], [e[2], zero, g.neg(e[0])], [g.neg(e[1]), e[0], zero]];
        for (row, s) in acc.u.iter_mut().zip(&skew) {
            *row = add3(g, row, s);
        }
    }
    full
}
