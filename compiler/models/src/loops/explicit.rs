//! Explicit solutions of the geometric constraint equations (guide 5.5.7, Appendix 3).
//!
//! Two forms are recognised, generically, from the loop system at seeded random closed
//! configurations:
//!
//! 1. **Affine relations** (the parallelogram form): a passive or cut variable whose velocity
//!    relation q̇ = W q̇a has the same integer coefficients at every configuration is
//!    q = Σ w·qa + c; the constant c (equal at every configuration, modulo 2π for an angle)
//!    is written as a rational multiple of π plus, if needed, ± the angle parameters of the
//!    loop's frames. For the SR400 (Appendix 3): θ3 = π/2 − θ2 + θ7, θ8 = θ2 − θ7 (and the
//!    cut θ9).
//! 2. **The angle sum of a planar loop**: when the rotation axes of every revolute joint of a
//!    loop are parallel (the rotational rows of the loop have rank 1), the signed sum of
//!    their angles is constant around the loop: Σ sx·qx + C = 0 (mod 2π), sx = ±1. It gives
//!    the cut variable in terms of the others (when the cut variable has no affine relation).
//!
//! The position equations of a general planar loop (a four-bar with three passive joints)
//! have no affine solution; they are not solved explicitly here (use [`super::close_loops`]).
//!
//! The listing model [`explicit_model`] names the solved value of the joint variable of frame
//! j `Qj` (as the guide's `Q[[i, j]]`, Appendix 3): `Q3 = pi/2 - t2 + t7`.

use std::collections::HashMap;

use nalgebra::DMatrix;
use robotc_ir::{Expr, Number, Robot};
use robotc_symbolic::Graph;

use super::system::{LoopSystem, Rng, TOLERANCE, VarKind, generic_value};
use crate::geometric::sin_cos_name;
use crate::listing::{ModelListing, optimized_listing};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

use std::f64::consts::PI;

/// `x` in (−π, π].
fn wrap(x: f64) -> f64 {
    let y = x.rem_euclid(2.0 * PI);
    if y > PI { y - 2.0 * PI } else { y }
}

/// `y ≈ p/q` with q ≤ 24.
fn rational(y: f64) -> Option<(i64, i64)> {
    (1..=24).find_map(|q| {
        let p = (y * q as f64).round();
        ((y * q as f64 - p).abs() < 1e-8 * q as f64).then_some((p as i64, q))
    })
}

/// Integer multiples of symbols: (coefficient, name).
type Terms = Vec<(i64, String)>;

/// A constant angle c as a rational multiple of π plus ± some of the `candidates`
/// (name, value), modulo 2π.
fn recognise(c: f64, candidates: &[(String, f64)]) -> Option<(Terms, (i64, i64))> {
    let m = candidates.len().min(6);
    let combos = 3usize.pow(m as u32);
    for code in 0..combos {
        let mut k = code;
        let mut terms = Vec::new();
        let mut rest = c;
        for (name, v) in candidates.iter().take(m) {
            let coef = (k % 3) as i64 - 1;
            k /= 3;
            if coef != 0 {
                terms.push((coef, name.clone()));
                rest -= coef as f64 * v;
            }
        }
        if let Some(r) = rational(wrap(rest) / PI) {
            return Some((terms, r));
        }
    }
    None
}

/// Σ coef·sym + (p/q)π as an IR expression.
fn build(terms: &[(i64, String)], (p, q): (i64, i64)) -> Expr {
    let mut e: Option<Expr> = (p != 0).then(|| Expr::Pi(Number::rational(p as i128, q as i128)));
    for (coef, name) in terms {
        let magnitude = coef.abs();
        let t = if magnitude == 1 {
            Expr::sym(name.clone())
        } else {
            Expr::Mul(Box::new(Expr::Num(Number::int(magnitude))), Box::new(Expr::sym(name.clone())))
        };
        e = Some(match (e, *coef < 0) {
            (None, false) => t,
            (None, true) => Expr::Neg(Box::new(t)),
            (Some(a), false) => Expr::Add(Box::new(a), Box::new(t)),
            (Some(a), true) => Expr::Sub(Box::new(a), Box::new(t)),
        });
    }
    e.unwrap_or_else(Expr::zero)
}

fn integer(x: f64) -> Option<i64> {
    let r = x.round();
    ((x - r).abs() < 1e-6).then_some(r as i64)
}

/// The explicit relations of `robot`'s loops: (joint variable, expression), passive
/// variables first then cut variables, in frame order (see the module docs). Empty for a
/// robot without loops or with loops that do not close.
pub fn explicit_solution(robot: &Robot) -> Vec<(String, Expr)> {
    if robot.loops.is_empty() {
        return Vec::new();
    }
    let sys = LoopSystem::new(robot, &HashMap::new());
    let mut rng = Rng::new(0xE1);
    // one assembly mode: the nominal closure (active joints at 0, from 0), then configurations
    // reached from it by continuation with the active joints moved at random
    let unknowns: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != VarKind::Active).collect();
    let mut x0 = vec![0.0; sys.vars.len()];
    let x0 = if sys.solve(&mut x0, &unknowns) < TOLERANCE {
        Some(x0)
    } else {
        let mut y = vec![0.0; sys.vars.len()];
        let all: Vec<usize> = (0..sys.vars.len()).collect();
        (sys.solve(&mut y, &all) < TOLERANCE).then_some(y)
    };
    let Some(x0) = x0 else { return Vec::new() };
    let mut configs = vec![x0.clone()];
    for _ in 0..3 {
        let mut x = x0.clone();
        let mut ok = true;
        // small steps, each from the previous closed configuration
        let target: Vec<f64> =
            sys.vars.iter().map(|v| if v.kind == VarKind::Active { rng.sym(0.6) } else { 0.0 }).collect();
        for step in 1..=4 {
            for (k, v) in sys.vars.iter().enumerate() {
                if v.kind == VarKind::Active {
                    x[k] = x0[k] + target[k] * step as f64 / 4.0;
                }
            }
            ok &= sys.solve(&mut x, &unknowns) < TOLERANCE;
        }
        if ok {
            configs.push(x);
        }
    }
    if configs.len() < 3 {
        return Vec::new();
    }
    let jacobians: Vec<DMatrix<f64>> = configs.iter().map(|x| sys.twist_jacobian(x)).collect();
    let active = sys.of_kind(VarKind::Active);
    let pc: Vec<usize> = sys.of_kind(VarKind::Passive).into_iter().chain(sys.of_kind(VarKind::Cut)).collect();
    let symbols = SymbolMap::new(robot);
    // the angle parameters of the loops' frames: the constant symbols of γ and θ
    let mut candidates: Vec<(String, f64)> = Vec::new();
    for lp in &sys.loops {
        for &(x, _) in &lp.factors {
            let f = &robot.frames[x - 1];
            for e in [&f.gamma, &f.theta] {
                for s in e.symbols() {
                    if symbols.joint_frame(s).is_none() && !candidates.iter().any(|(n, _)| n == s) {
                        candidates.push((s.to_string(), symbols.get(s).1.unwrap_or_else(|| generic_value(s))));
                    }
                }
            }
        }
    }
    // W at each configuration: [Jp Jc] X = −Ja (least squares)
    let ws: Vec<Option<DMatrix<f64>>> = jacobians
        .iter()
        .map(|j| {
            let jpc = DMatrix::from_fn(j.nrows(), pc.len(), |r, c| j[(r, pc[c])]);
            let ja = DMatrix::from_fn(j.nrows(), active.len(), |r, c| -j[(r, active[c])]);
            let x = super::limits::svd(jpc.clone(), true, true)?.solve(&ja, 1e-9).ok()?;
            ((&jpc * &x - &ja).abs().max() < 1e-6).then_some(x)
        })
        .collect();
    let mut out = Vec::new();
    let mut solved: Vec<usize> = Vec::new();
    if ws.iter().all(Option::is_some) {
        let ws: Vec<DMatrix<f64>> = ws.into_iter().flatten().collect();
        for (row, &v) in pc.iter().enumerate() {
            let coefs: Option<Vec<i64>> = (0..active.len())
                .map(|a| {
                    let w0 = ws[0][(row, a)];
                    if ws.iter().any(|w| (w[(row, a)] - w0).abs() > 1e-6) {
                        return None;
                    }
                    integer(w0)
                })
                .collect();
            let Some(coefs) = coefs else { continue };
            let constants: Vec<f64> = configs
                .iter()
                .map(|x| x[v] - active.iter().zip(&coefs).map(|(&a, &c)| c as f64 * x[a]).sum::<f64>())
                .collect();
            let prismatic = sys.vars[v].prismatic;
            let same = constants
                .iter()
                .all(|c| if prismatic { (c - constants[0]).abs() < 1e-7 } else { wrap(c - constants[0]).abs() < 1e-7 });
            if !same || prismatic {
                continue;
            }
            let Some((mut terms, pi)) = recognise(constants[0], &candidates) else { continue };
            let mut vars: Vec<(i64, String)> = active
                .iter()
                .zip(&coefs)
                .filter(|(_, c)| **c != 0)
                .map(|(&a, &c)| (c, sys.vars[a].name.clone()))
                .collect();
            vars.append(&mut terms);
            out.push((sys.vars[v].name.clone(), build(&vars, pi)));
            solved.push(v);
        }
    }
    // the angle sum of planar loops, for their cut variable
    for lp in &sys.loops {
        // the variable of the cut frame k (the last cut variable of the loop: a composite cut
        // joint's elements come first)
        let Some(&cut) = lp.vars.iter().rev().find(|&&k| sys.vars[k].kind == VarKind::Cut) else { continue };
        if solved.contains(&cut) || sys.vars[cut].prismatic {
            continue;
        }
        let l = sys.loops.iter().position(|x| x.name == lp.name).unwrap_or(0);
        let signs: Option<Vec<(usize, i64)>> = (|| {
            let mut signs: Vec<(usize, i64)> = Vec::new();
            for (s, j) in jacobians.iter().enumerate() {
                let omega = |k: usize| [j[(6 * l + 3, k)], j[(6 * l + 4, k)], j[(6 * l + 5, k)]];
                let n = omega(cut);
                for &k in &lp.vars {
                    let w = omega(k);
                    if sys.vars[k].prismatic {
                        if w.iter().any(|x| x.abs() > 1e-7) {
                            return None;
                        }
                        continue;
                    }
                    let dot: f64 = (0..3).map(|i| w[i] * n[i]).sum();
                    let sign = integer(dot).filter(|d| d.abs() == 1)?;
                    if (0..3).any(|i| (w[i] - sign as f64 * n[i]).abs() > 1e-6) {
                        return None;
                    }
                    if s == 0 {
                        signs.push((k, sign));
                    } else if !signs.contains(&(k, sign)) {
                        return None;
                    }
                }
            }
            Some(signs)
        })();
        let Some(signs) = signs else { continue };
        // the cut angle is relative: its sign is 1 by construction (n = its axis)
        let sums: Vec<f64> = configs.iter().map(|x| signs.iter().map(|&(k, s)| s as f64 * x[k]).sum()).collect();
        if sums.iter().any(|c| wrap(c - sums[0]).abs() > 1e-7) {
            continue;
        }
        // q_cut = −Σ_{x≠cut} sx·qx + Σ  (Σ the constant sum)
        let Some((mut terms, pi)) = recognise(sums[0], &candidates) else { continue };
        let mut vars: Vec<(i64, String)> =
            signs.iter().filter(|(k, _)| *k != cut).map(|&(k, s)| (-s, sys.vars[k].name.clone())).collect();
        vars.append(&mut terms);
        out.push((sys.vars[cut].name.clone(), build(&vars, pi)));
    }
    out
}

/// The explicit solution as a listing: outputs `Qj` for the joint variable of frame j (see
/// the module docs), in the order of [`explicit_solution`].
pub fn explicit_model(robot: &Robot, select: &[&str], _options: &ModelOptions) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let outputs: Vec<(String, robotc_symbolic::ExprId)> = explicit_solution(robot)
        .iter()
        .map(|(var, e)| {
            let j = symbols.joint_frame(var).unwrap_or(0);
            (format!("Q{j}"), lower_expr(&mut g, e, &symbols))
        })
        .collect();
    let mut hook = |g: &Graph, e| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}
