//! The energy identification model (guide 3.6.3.2, 5.8.2: `eim`) and the power model
//! (3.113: `pim`).
//!
//! The total energy H = E + U is linear in the standard parameters (3.68): H = Σ hi Ki. Per
//! link j, with jωj = [ω1 ω2 ω3]ᵀ and jVj = [V1 V2 V3]ᵀ from the velocity recursion (2.28) and
//! g the gravity in frame 0 (3.73), (3.74):
//!
//! ```text
//! hXXj = ½ ω1²    hXYj = ω1 ω2    hXZj = ω1 ω3    hYYj = ½ ω2²    hYZj = ω2 ω3    hZZj = ½ ω3²
//! hMXj = ω3 V2 − ω2 V3 − gᵀ 0sj      hMYj = ω1 V3 − ω3 V1 − gᵀ 0nj      hMZj = ω2 V1 − ω1 V2 − gᵀ 0aj
//! hMj  = ½ jVjᵀ jVj − gᵀ 0Pj         hIAj = ½ q̇j²
//! ```
//!
//! gᵀ 0Aj is the gravity projected in frame j, jgj = a(j)Ajᵀ a(j)g, computed down the tree
//! (`GXj`, `GYj`, `GZj`), and gᵀ 0Pj = gᵀ 0Pa(j) + a(j)gᵀ a(j)Pj (`GPj`). The coefficients are
//! named as 5.8.2 names them, `HK` and the parameter: `HKXX1`, …, `HKIA6`. The power model's
//! coefficients are their time derivatives (3.113), ΓᵀQ̇ = Σ ḣi Ki, by the chain rule through
//! q̇ and q̈: `DHKXX1`, ….
//!
//! Friction dissipates energy and has no coefficient here (3.109, footnote): the energy and
//! power models take the inertial parameters and the rotor inertias. The base must be at rest
//! (the potential energy is measured in frame 0).

use std::collections::HashMap;

use robotc_ir::Robot;
use robotc_symbolic::{ExprId, Graph, derivative};

use super::parameters::{Kind, Parameter};
use crate::kinematic::velocities::{BaseMotion, Level, LinkMotion, Vec3, link_motion, named_listing};
use crate::listing::ModelListing;
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// The energy functions of a robot: the velocity recursion, the gravity in every frame, and
/// hi of every standard parameter asked for.
#[derive(Clone, Debug)]
pub struct EnergyFunctions {
    /// The velocity recursion (W, V).
    pub motion: LinkMotion,
    /// `(frame, jgj, gᵀ 0Pj)` for every tree frame.
    pub gravity: Vec<(usize, Vec3, ExprId)>,
    /// `(parameter, hi)` in the order asked for.
    pub h: Vec<(Parameter, ExprId)>,
}

/// Whether the base of `robot` is at rest (no base velocity given): the energy models measure
/// the potential energy in frame 0.
pub fn base_at_rest(robot: &Robot) -> bool {
    robot.base.w.iter().chain(&robot.base.v).all(|e| e.is_zero())
}

/// The energy functions hi (3.73), (3.74) of `params` (friction parameters get 0: they are
/// not in the energy).
pub fn energy_functions(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, params: &[Parameter]) -> EnergyFunctions {
    let base = BaseMotion::of_robot(robot, g, symbols);
    let motion = link_motion(robot, g, symbols, &base, Level::Velocities);
    let g0: Vec3 = std::array::from_fn(|k| lower_expr(g, &robot.gravity[k], symbols));
    let zero = g.int(0);
    let mut in_frame: HashMap<usize, (Vec3, ExprId)> = HashMap::from([(0, (g0, zero))]);
    let mut gravity = Vec::new();
    for f in motion.tree() {
        let (ga, gpa) = in_frame[&f.ant];
        let t = &f.transform;
        // jgj = a(j)Ajᵀ a(j)g
        let gj: Vec3 = std::array::from_fn(|c| {
            let ts: Vec<ExprId> = (0..3).map(|r| g.mul2(t.m[r][c], ga[r])).collect();
            g.add(&ts)
        });
        // gᵀ 0Pj = gᵀ 0Pa(j) + a(j)gᵀ a(j)Pj
        let mut ts: Vec<ExprId> = (0..3).map(|r| g.mul2(ga[r], t.m[r][3])).collect();
        ts.push(gpa);
        let gp = g.add(&ts);
        in_frame.insert(f.frame, (gj, gp));
        gravity.push((f.frame, gj, gp));
    }
    let half = g.rat(1, 2);
    let mut h = Vec::new();
    for &p in params {
        let e = match motion.get(p.frame) {
            Some(m) => {
                let (gj, gp) = in_frame[&p.frame];
                coefficient(g, p.kind, &m.w, &m.v, &gj, gp, half, robot, p.frame, symbols)
            }
            None => zero,
        };
        h.push((p, e));
    }
    EnergyFunctions { motion, gravity, h }
}

/// hi of one parameter of link j (3.73), (3.74).
#[allow(clippy::too_many_arguments)]
fn coefficient(
    g: &mut Graph,
    kind: Kind,
    w: &Vec3,
    v: &Vec3,
    gj: &Vec3,
    gp: ExprId,
    half: ExprId,
    robot: &Robot,
    frame: usize,
    symbols: &SymbolMap,
) -> ExprId {
    let sq = |g: &mut Graph, x: ExprId| {
        let x2 = g.mul2(x, x);
        g.mul2(half, x2)
    };
    // ωa Vb − ωb Vc − gk
    let moment = |g: &mut Graph, a: usize, b: usize, c: usize, d: usize, k: usize| {
        let p = g.mul2(w[a], v[b]);
        let m = g.mul2(w[c], v[d]);
        let pm = g.sub(p, m);
        g.sub(pm, gj[k])
    };
    match kind {
        Kind::XX => sq(g, w[0]),
        Kind::XY => g.mul2(w[0], w[1]),
        Kind::XZ => g.mul2(w[0], w[2]),
        Kind::YY => sq(g, w[1]),
        Kind::YZ => g.mul2(w[1], w[2]),
        Kind::ZZ => sq(g, w[2]),
        Kind::MX => moment(g, 2, 1, 1, 2, 0),
        Kind::MY => moment(g, 0, 2, 2, 0, 1),
        Kind::MZ => moment(g, 1, 0, 0, 1, 2),
        Kind::M => {
            let vv: Vec<ExprId> = v.iter().map(|&x| g.mul2(x, x)).collect();
            let s = g.add(&vv);
            let e = g.mul2(half, s);
            g.sub(e, gp)
        }
        Kind::IA => match robot.frame(frame).and_then(|f| f.joint.as_ref()) {
            Some(var) => {
                let qp = lower_expr(g, &robotc_ir::Expr::sym(&var.qp), symbols);
                sq(g, qp)
            }
            None => g.int(0),
        },
        Kind::FV | Kind::FS => g.int(0),
    }
}

fn names(f: &EnergyFunctions) -> Vec<(String, ExprId)> {
    let mut out = f.motion.names();
    for (j, gj, gp) in &f.gravity {
        for (k, axis) in ["GX", "GY", "GZ"].iter().enumerate() {
            out.push((format!("{axis}{j}"), gj[k]));
        }
        out.push((format!("GP{j}"), *gp));
    }
    out
}

/// The energy-model columns of `columns`: `(parameter, name)` pairs, the name being the
/// parameter's (`XX6`) or its base parameter's (`XXR6`); friction parameters are skipped.
fn energy_columns(columns: &[(Parameter, String)]) -> Vec<(Parameter, String)> {
    columns.iter().filter(|(p, _)| !matches!(p.kind, Kind::FV | Kind::FS)).cloned().collect()
}

/// The columns without friction, and the energy functions of the rest, for the `what` model.
type Prepared = (Vec<(Parameter, String)>, SymbolMap, Graph, EnergyFunctions);

fn prepare(robot: &Robot, columns: &[(Parameter, String)], what: &str) -> Result<Prepared, String> {
    if !base_at_rest(robot) {
        return Err(format!("the {what} model needs the base at rest (the potential energy is measured in frame 0)"));
    }
    let columns = energy_columns(columns);
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let params: Vec<Parameter> = columns.iter().map(|(p, _)| *p).collect();
    let f = energy_functions(robot, &mut g, &symbols, &params);
    Ok((columns, symbols, g, f))
}

/// The `eim` model (5.8.2): `HK<name>` for every column, in the given order.
pub fn energy_identification_model(
    robot: &Robot,
    columns: &[(Parameter, String)],
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, String> {
    let _ = options;
    let (columns, symbols, g, f) = prepare(robot, columns, "energy")?;
    let outputs = columns.iter().zip(&f.h).map(|((_, n), (_, e))| (format!("HK{n}"), *e)).collect();
    Ok(named_listing(g, &symbols, names(&f), outputs, select))
}

/// The power model (3.113): `DHK<name>` = dhi/dt for every column, by the chain rule
/// d/dt = Σ q̇j ∂/∂qj + q̈j ∂/∂q̇j.
pub fn power_identification_model(
    robot: &Robot,
    columns: &[(Parameter, String)],
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, String> {
    let _ = options;
    let (columns, symbols, mut g, f) = prepare(robot, columns, "power")?;
    // d/dt of each joint symbol: q → q̇, q̇ → q̈
    let mut next: HashMap<String, String> = HashMap::new();
    for fr in &robot.frames {
        if let Some(v) = &fr.joint {
            next.insert(v.q.clone(), v.qp.clone());
            next.insert(v.qp.clone(), v.qdp.clone());
        }
    }
    let mut leaf = |g: &mut Graph, s: robotc_symbolic::SymbolId| match next.get(&g.symbol_info(s).name).cloned() {
        Some(n) => lower_expr(g, &robotc_ir::Expr::sym(&n), &symbols),
        None => g.int(0),
    };
    let mut memo = HashMap::new();
    let mut outputs = Vec::new();
    for ((_, n), (_, e)) in columns.iter().zip(&f.h) {
        let d = derivative(&mut g, *e, &mut leaf, &mut memo);
        outputs.push((format!("DHK{n}"), d));
    }
    Ok(named_listing(g, &symbols, names(&f), outputs, select))
}
