//! The dynamic models of closed-loop robots (guide 4.3, (4.36)–(4.49)): the models of the
//! equivalent tree projected on the active joints through the kinematic constraints of the
//! loops. SYMORO+ stops at the equivalent tree (5.7.1); these models go on to the actuated
//! joints.
//!
//! # The projection
//!
//! With the symbolic resolution of the loops ([`symbolic_resolution`]): q̇p = W q̇a (2.39) and
//! q̈p = W q̈a + ρ, ρ = −Wp⁻¹Psi (4.46), and G = [I; W] over (q̇a, q̇p) (4.28):
//!
//! ```text
//! Γm = Gᵀ Γar = Γa + Wᵀ Γp                      (4.39), (4.40)
//! Ac = Gᵀ A G = Aaa + Aap W + Wᵀ Apa + Wᵀ App W  (4.48)
//! Hc = Gᵀ (H + A[:, p] ρ)                        (4.49): Ha + Wᵀ Hp − (Aap + Wᵀ App) Wp⁻¹ Psi
//! q̈a = Ac⁻¹ (Γm − Hc)                            (3.6.1 remark: by a Cholesky solve)
//! ```
//!
//! Γar, A and H are the Newton–Euler torques, the composite-link inertia matrix and the
//! centrifugal, Coriolis and gravity torques of the equivalent tree. The models take the
//! positions of every joint of the tree (a closed configuration: the loop-closure solver or
//! the explicit solution gives the passive ones) and the velocities and accelerations of the
//! active joints only: q̇p and q̈p are substituted by the relations above, so the passive
//! velocities never need to be supplied consistently. Cut joints carry no link and appear in
//! no equation; the element frames of a composite cut are massless.
//!
//! # Names
//!
//! The outputs are those of the tree models restricted to the active joints, frame numbers as
//! there: `GAMj` (Γm), `Aij` (Ac, i ≥ j), `Hj` (Hc), `QDPj` (q̈a, after a generated Cholesky
//! solve, whose right-hand side is `RHSj` = GAMj − Hj with the torques `GAMj` as inputs).

use std::collections::HashMap;

use robotc_ir::{Expr, Robot};
use robotc_symbolic::{ExprId, Graph, LinearSolve, Node, Rhs, SolveMethod, SymbolId};

use super::inertia_matrix::inertia_matrix;
use super::newton_euler::newton_euler;
use super::{Terms, tree_joints};
use crate::kinematic::velocities::named_listing;
use crate::listing::{ModelListing, substitute};
use crate::loops::{Resolution, symbolic_resolution};
use crate::lower::{SymbolMap, lower_expr};
use crate::options::ModelOptions;

/// The models [`closed_loop_model`] builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedLoopModel {
    /// Γm (4.39).
    InverseDynamics,
    /// Ac (4.48).
    InertiaMatrix,
    /// Hc (4.49).
    Ccg,
    /// q̈a = Ac⁻¹(Γm − Hc).
    DirectDynamics,
}

/// Why a closed-loop model cannot be built.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ClosedLoopError {
    /// The robot has no loop: the tree models are the models.
    NoLoop,
    /// W has no symbolic form (a block of more than three passive joints, or Wp not square).
    NoSymbolicResolution,
}

impl std::fmt::Display for ClosedLoopError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ClosedLoopError::NoLoop => f.write_str("the robot has no closed loop: use the tree models"),
            ClosedLoopError::NoSymbolicResolution => f.write_str(
                "W = -Wp^-1 Wa has no symbolic form here (a block of more than 3 passive joints, or Wp not square)",
            ),
        }
    }
}

/// The projection G: the active columns, W, ρ, and the passive velocity and acceleration
/// substitutions.
struct Projection {
    /// (frame, variable names) of the active joints, in layout order.
    active: Vec<(usize, String)>,
    /// (frame, name) of the passive joints of the loops, in layout order.
    passive: Vec<(usize, String)>,
    res: Resolution,
}

fn projection(robot: &Robot, g: &mut Graph, options: &ModelOptions) -> Result<Projection, ClosedLoopError> {
    if robot.loops.is_empty() {
        return Err(ClosedLoopError::NoLoop);
    }
    let res = symbolic_resolution(robot, g, options).ok_or(ClosedLoopError::NoSymbolicResolution)?;
    let frame_of = |q: &str| {
        robot.frames.iter().find(|f| f.joint.as_ref().is_some_and(|v| v.q == q)).map(|f| f.j).expect("joint variable")
    };
    let active = res.layout.active.iter().map(|q| (frame_of(q), q.clone())).collect();
    let passive = res.layout.passive.iter().map(|q| (frame_of(q), q.clone())).collect();
    Ok(Projection { active, passive, res })
}

/// The symbol of the velocity (`acc` false) or acceleration of the joint of frame `j`.
fn joint_symbol(robot: &Robot, g: &mut Graph, symbols: &SymbolMap, j: usize, acc: bool) -> ExprId {
    let v = robot.frame(j).and_then(|f| f.joint.as_ref()).expect("joint");
    lower_expr(g, &Expr::sym(if acc { &v.qdp } else { &v.qp }), symbols)
}

/// Replaces q̇p by W q̇a and q̈p by W q̈a + ρ (ρ itself with q̇p = W q̇a) in `roots`.
fn substitute_passive(
    robot: &Robot,
    g: &mut Graph,
    symbols: &SymbolMap,
    pr: &Projection,
    roots: &[ExprId],
) -> Vec<ExprId> {
    let qa: Vec<ExprId> = pr.active.iter().map(|&(j, _)| joint_symbol(robot, g, symbols, j, false)).collect();
    let qdda: Vec<ExprId> = pr.active.iter().map(|&(j, _)| joint_symbol(robot, g, symbols, j, true)).collect();
    let combine = |g: &mut Graph, row: &[ExprId], x: &[ExprId]| {
        let ts: Vec<ExprId> = row.iter().zip(x).map(|(&w, &v)| g.mul2(w, v)).collect();
        g.add(&ts)
    };
    let sym_of = |g: &Graph, e: ExprId| -> SymbolId {
        match g.node(e) {
            Node::Sym(s) => *s,
            _ => unreachable!("a joint symbol"),
        }
    };
    let mut velocity: HashMap<SymbolId, ExprId> = HashMap::new();
    for (row, &(j, _)) in pr.res.w.iter().zip(&pr.passive) {
        let s = joint_symbol(robot, g, symbols, j, false);
        let v = combine(g, row, &qa);
        velocity.insert(sym_of(g, s), v);
    }
    // the cut joints' velocities, which Psi holds (ρ only: the tree's models do not)
    for (row, q) in pr.res.wcut.iter().zip(&pr.res.layout.cut) {
        let v = robot.frames.iter().filter_map(|f| f.joint.as_ref()).find(|v| v.q == *q).expect("cut variable");
        let s = lower_expr(g, &Expr::sym(&v.qp), symbols);
        let x = combine(g, row, &qa);
        velocity.insert(sym_of(g, s), x);
    }
    let rho = substitute(g, &pr.res.rho, |g, e| by_symbol(g, e, &velocity));
    let mut both = velocity.clone();
    for ((row, &(j, _)), r) in pr.res.w.iter().zip(&pr.passive).zip(rho) {
        let s = joint_symbol(robot, g, symbols, j, true);
        let wq = combine(g, row, &qdda);
        let a = g.add2(wq, r);
        both.insert(sym_of(g, s), a);
    }
    substitute(g, roots, |g, e| by_symbol(g, e, &both))
}

/// The replacement of a symbol node in `map`.
fn by_symbol(g: &mut Graph, e: ExprId, map: &HashMap<SymbolId, ExprId>) -> Option<ExprId> {
    match g.node(e) {
        Node::Sym(s) => map.get(s).copied(),
        _ => None,
    }
}

/// Gᵀ v for a vector `v` over the tree joints (`at`: index of a frame in `v`).
fn project(g: &mut Graph, pr: &Projection, v: &[ExprId], at: &HashMap<usize, usize>) -> Vec<ExprId> {
    (0..pr.active.len())
        .map(|a| {
            let mut ts = vec![v[at[&pr.active[a].0]]];
            for (p, &(j, _)) in pr.passive.iter().enumerate() {
                ts.push(g.mul2(pr.res.w[p][a], v[at[&j]]));
            }
            g.add(&ts)
        })
        .collect()
}

/// The element of G for tree joint `frame` and active column `a`.
fn g_entry(g: &mut Graph, pr: &Projection, frame: usize, a: usize) -> Option<ExprId> {
    if pr.active[a].0 == frame {
        return Some(g.int(1));
    }
    if pr.active.iter().any(|&(j, _)| j == frame) {
        return None;
    }
    pr.passive.iter().position(|&(j, _)| j == frame).map(|p| pr.res.w[p][a])
}

fn label(i: usize, j: usize) -> String {
    if i < 10 && j < 10 { format!("A{i}{j}") } else { format!("A{i}_{j}") }
}

/// A closed-loop dynamic model of `robot` (module docs).
pub fn closed_loop_model(
    robot: &Robot,
    model: ClosedLoopModel,
    terms: Terms,
    select: &[&str],
    options: &ModelOptions,
) -> Result<ModelListing, ClosedLoopError> {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let pr = projection(robot, &mut g, options)?;
    let joints = tree_joints(robot);
    let at: HashMap<usize, usize> = joints.iter().enumerate().map(|(k, &(j, _))| (j, k)).collect();
    let n_a = pr.active.len();
    let mut names: Vec<(String, ExprId)> = Vec::new();
    // A[:, p] ρ + H, and Ac, as needed
    let inertia = |g: &mut Graph, names: &mut Vec<(String, ExprId)>| {
        let (entries, inm_names) = inertia_matrix(robot, g, &symbols, terms);
        names.extend(inm_names);
        let by_name: HashMap<String, ExprId> = entries.into_iter().collect();
        move |i: usize, j: usize| -> ExprId {
            let (a, b) = if i >= j { (i, j) } else { (j, i) };
            by_name[&label(a, b)]
        }
    };
    let mut outputs: Vec<(String, ExprId)> = Vec::new();
    let torques = |g: &mut Graph, names: &mut Vec<(String, ExprId)>, bias: bool| -> Vec<ExprId> {
        let ne = newton_euler(robot, g, &symbols, terms, bias);
        let gam: Vec<ExprId> = ne.torques.iter().map(|&(_, e)| e).collect();
        names.extend(ne.motion.names());
        gam
    };
    let mut solve = None;
    match model {
        ClosedLoopModel::InverseDynamics => {
            let gam = torques(&mut g, &mut names, false);
            let gm = project(&mut g, &pr, &gam, &at);
            let gm = substitute_passive(robot, &mut g, &symbols, &pr, &gm);
            outputs.extend(pr.active.iter().zip(gm).map(|(&(j, _), e)| (format!("GAM{j}"), e)));
        }
        ClosedLoopModel::InertiaMatrix => {
            let a = inertia(&mut g, &mut names);
            let ac = closed_inertia(&mut g, &pr, &joints, &a);
            outputs.extend(lower_triangle(&pr, &ac));
        }
        ClosedLoopModel::Ccg | ClosedLoopModel::DirectDynamics => {
            let h = torques(&mut g, &mut names, true);
            let a = inertia(&mut g, &mut names);
            // H + A[:, p] ρ over the tree joints
            let full: Vec<ExprId> = joints
                .iter()
                .map(|&(i, _)| {
                    let mut ts = vec![h[at[&i]]];
                    for (p, &(j, _)) in pr.passive.iter().enumerate() {
                        ts.push(g.mul2(a(i, j), pr.res.rho[p]));
                    }
                    g.add(&ts)
                })
                .collect();
            let hc = project(&mut g, &pr, &full, &at);
            let hc = substitute_passive(robot, &mut g, &symbols, &pr, &hc);
            if model == ClosedLoopModel::Ccg {
                outputs.extend(pr.active.iter().zip(hc).map(|(&(j, _), e)| (format!("H{j}"), e)));
            } else {
                let ac = closed_inertia(&mut g, &pr, &joints, &a);
                outputs.extend(lower_triangle(&pr, &ac));
                let a_names: Vec<Vec<String>> =
                    (0..n_a).map(|r| (0..n_a).map(|c| active_label(&pr, r, c)).collect()).collect();
                let mut rhs_names = Vec::new();
                for (&(j, _), h) in pr.active.iter().zip(hc) {
                    let gam = lower_expr(&mut g, &Expr::sym(format!("GAM{j}")), &symbols);
                    let r = g.sub(gam, h);
                    outputs.push((format!("RHS{j}"), r));
                    rhs_names.push(vec![format!("RHS{j}")]);
                }
                solve = Some(LinearSolve {
                    method: SolveMethod::Cholesky,
                    a: a_names,
                    b: Rhs::Matrix(rhs_names),
                    negate: false,
                    x: pr.active.iter().map(|&(j, _)| vec![format!("QDP{j}")]).collect(),
                    then: None,
                });
            }
        }
    }
    let select: Vec<&str> = if solve.is_some() { vec!["*"] } else { select.to_vec() };
    let mut listing = named_listing(g, &symbols, names, outputs, &select);
    listing.solve = solve;
    Ok(listing)
}

/// The name of the element (r, c) of Ac (active indices): `Aij`, i ≥ j the frames.
fn active_label(pr: &Projection, r: usize, c: usize) -> String {
    let (i, j) = (pr.active[r].0, pr.active[c].0);
    label(i.max(j), i.min(j))
}

/// The lower triangle of Ac, named.
fn lower_triangle(pr: &Projection, ac: &[Vec<ExprId>]) -> Vec<(String, ExprId)> {
    ac.iter()
        .enumerate()
        .flat_map(|(r, row)| row.iter().take(r + 1).enumerate().map(move |(c, &e)| (active_label(pr, r, c), e)))
        .collect()
}

/// Ac = Gᵀ A G (4.48), n_a × n_a, `a(i, j)` the tree's A by frame numbers.
fn closed_inertia(
    g: &mut Graph,
    pr: &Projection,
    joints: &[(usize, bool)],
    a: &impl Fn(usize, usize) -> ExprId,
) -> Vec<Vec<ExprId>> {
    let n_a = pr.active.len();
    // A G: column c over the tree joints
    let ag: Vec<Vec<ExprId>> = (0..n_a)
        .map(|c| {
            joints
                .iter()
                .map(|&(i, _)| {
                    let ts: Vec<ExprId> = joints
                        .iter()
                        .filter_map(|&(k, _)| g_entry(g, pr, k, c).map(|gk| (k, gk)))
                        .collect::<Vec<_>>()
                        .into_iter()
                        .map(|(k, gk)| g.mul2(a(i, k), gk))
                        .collect();
                    g.add(&ts)
                })
                .collect()
        })
        .collect();
    (0..n_a)
        .map(|r| {
            (0..n_a)
                .map(|c| {
                    let ts: Vec<ExprId> = joints
                        .iter()
                        .enumerate()
                        .filter_map(|(x, &(i, _))| g_entry(g, pr, i, r).map(|gi| (x, gi)))
                        .collect::<Vec<_>>()
                        .into_iter()
                        .map(|(x, gi)| g.mul2(gi, ag[c][x]))
                        .collect();
                    g.add(&ts)
                })
                .collect()
        })
        .collect()
}
