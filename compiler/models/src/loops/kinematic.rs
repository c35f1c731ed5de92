//! The kinematic constraint equations of the loops (guide 2.6, (2.33)–(2.39), 5.6.7 `ckel`,
//! 5.6.8 `ickel`).
//!
//! # The equations
//!
//! For loop l with cut joint k (a(k) = i) and closure frame k+B (a(k+B) = j), (2.33): the
//! twist of frame k through the i branch (joints e … i and the cut joint k) equals the twist
//! of frame k+B through the j branch (joints d … j), (2.34a)–(2.35):
//! kJk q̇1 − k+BJk+B q̇2 = 0. The column of a joint x is, with [A P] = kTx (k+BTx on the j
//! branch) and a = A·(0 0 1)ᵀ the axis zx: revolute (P × a ; a), prismatic (a ; 0), the j
//! branch with a minus sign. The six rows of a loop are (vx vy vz ωx ωy ωz) of frame k,
//! projected in frame k on the i branch and k+B on the j branch (guide (2.35); at a closed
//! configuration the two frames coincide).
//!
//! # Rows and columns (2.36)
//!
//! - Columns: q̇a every active joint of the robot in frame order (N columns, zero for the
//!   active joints outside the loops), q̇p the passive joints of the tree in the loops, q̇c the
//!   cut variables loop by loop: the cut joint k, or all the element variables of a composite
//!   cut joint (spherical 3, universal 2, cylindrical 2; guide 2.6, remark 1), the elements
//!   before k being passive frames of the tree that are not in q̇p.
//! - The rows of a loop along its cut joint are the only ones where q̇c appears: they are the
//!   second block row (Wac Wpc Wc), as many rows as the loop has cut variables, so that Wc is
//!   square (block diagonal over the loops). An elementary cut: ωz (revolute) or vz
//!   (prismatic). A composite cut: the loop's rows are projected in the frame e1 of its first
//!   element, at the origin of e1 (the j branch through e1Tk · k+BTx), where the columns of
//!   the standard types are confined to rows independent of the configuration: spherical
//!   ωx ωy ωz, universal ωy ωz, cylindrical vz ωz (projected in k, the two axes of a universal
//!   joint would mix ωx and ωy with the angle of k). A user-defined type whose columns are
//!   not confined so takes the rows, angular first, that raise the rank of its columns.
//! - Of the other rows of each loop, the redundant ones are eliminated (guide 2.6,
//!   remark 3): taking the rows loop by loop, component by component, a row is kept when it
//!   raises the numeric rank of the kept rows of [Wa Wp] at one of two seeded random closed
//!   configurations. A planar loop with a revolute cut keeps vx, vy (and ωz in the second
//!   block): the guide's "rows (3,4,5) must be eliminated". Entries that vanish at both
//!   configurations are written 0.
//!
//! # Names
//!
//! `WArc` (Wa), `WPrc` (Wp), `WACrc`, `WPCrc`, `WCrc` for the second block, `Wrc` for
//! W = −Wp⁻¹Wa, r and c 1-based in the orders above; when a dimension exceeds 9 the two
//! indices are separated by `_` (`WP10_2`). [`kinematic_layout`] gives the orders. The
//! quadratic terms of (2.40): `PSIr` (the rows of Wa Wp) and `PHIr` (the rows along the cut
//! joints), over the joint positions and velocities `QPj`.
//!
//! # Accelerations (2.40)
//!
//! [Wa Wp 0; Wac Wpc Wc] q̈ + [Psi; Phi] = 0, with Psi, Phi the time derivative of the rows
//! above at q̈ = 0: Σ over the columns of (d/dt entry)·q̇, d/dt = Σj q̇j ∂/∂qj (a symbolic
//! derivative of the entries; valid along closed motions, where the rows vanish
//! identically).
//!
//! # Resolution (2.39)
//!
//! W = −Wp⁻¹Wa is solved symbolically by blocks: a loop whose kept rows involve as many
//! still-unknown passive joints as it has rows (at most 3) is solved by the closed-form
//! inverse of that block, its passive velocities then known in the other loops (the AKR-3000:
//! loop 2 gives θ̇2, θ̇4, then loop 1 θ̇3, θ̇7); when no such block exists and at most three
//! unknowns remain, they are solved together. A passive joint with an affine explicit
//! solution in the active joints (the parallelogram, [`super::explicit_solution`]) takes the
//! derivative of that solution instead, as SYMORO+ does (guide 2.6a): for the SR400,
//! θ̇3 = −θ̇2 + θ̇7, θ̇8 = θ̇2 − θ̇7 (Appendix 3), valid in the parallelogram's assembly mode.
//! Otherwise (a block of more than three passive joints, [`LoopResolutionRoute::NumericLu`])
//! [`loop_resolution_model`] computes `WA…`, `WP…` symbolically and ends the listing with a
//! generated numeric LU solve Wp·W = −Wa ([`crate::LinearSolve`]): the generated code solves
//! it itself, and `robotc eval` solves it as [`numeric_resolution`] does.
//!

use std::collections::HashMap;

use nalgebra::DMatrix;
use robotc_ir::{FrameRole, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph};

use super::checks::numeric_rank;
use super::system::{LoopSystem, Rng, VarKind};
use crate::geometric::{FrameId, sin_cos_name, transform_between};
use crate::listing::{LinearSolve, ModelListing, Rhs, SolveMethod, optimized_listing};
use crate::lower::SymbolMap;
use crate::options::{AngleSums, ModelOptions};

/// The names of the six rows of a loop.
pub const COMPONENTS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];

/// The rows and columns of (2.36).
#[derive(Clone, Debug, PartialEq)]
pub struct KinematicLayout {
    /// The columns of Wa: every active joint variable, in frame order.
    pub active: Vec<String>,
    /// The columns of Wp: the passive joint variables of the loops.
    pub passive: Vec<String>,
    /// The columns of Wc: the cut joint variables.
    pub cut: Vec<String>,
    /// The rows of [Wa Wp]: (loop index, component index into [`COMPONENTS`]).
    pub rows: Vec<(usize, usize)>,
    /// The rows of [Wac Wpc Wc].
    pub c_rows: Vec<(usize, usize)>,
    /// The numeric value of every entry at the sample configurations, by (loop, component,
    /// variable): used to write 0 for the entries that vanish.
    zero: Vec<((usize, usize), String)>,
}

/// The samples used to choose the rows.
fn samples(sys: &LoopSystem) -> Vec<DMatrix<f64>> {
    let mut rng = Rng::new(0xC0FFEE);
    (0..2).filter_map(|_| sys.random_closed(&mut rng)).map(|x| sys.twist_jacobian(&x)).collect()
}

/// The rows and columns of the kinematic constraint equations of `robot` (see the module
/// docs).
pub fn kinematic_layout(robot: &Robot) -> KinematicLayout {
    let sys = LoopSystem::new(robot, &HashMap::new());
    let active: Vec<String> = robot
        .frames
        .iter()
        .filter(|f| f.role == FrameRole::Tree && f.mu && f.sigma != Sigma::Fixed)
        .filter_map(|f| f.joint.as_ref().map(|v| v.q.clone()))
        .collect();
    let names = |kind| sys.of_kind(kind).into_iter().map(|k| sys.vars[k].name.clone()).collect::<Vec<_>>();
    let passive = names(VarKind::Passive);
    // the cut variables loop by loop: the elements of a composite cut joint, then k
    let cut_vars: Vec<Vec<usize>> = robot
        .loops
        .iter()
        .map(|lp| {
            let frames = lp.cut_frames();
            frames.iter().filter_map(|&f| sys.vars.iter().position(|v| v.frame == f)).collect()
        })
        .collect();
    let cut: Vec<String> = cut_vars.iter().flatten().map(|&k| sys.vars[k].name.clone()).collect();
    let jacobians = samples(&sys);
    let c_rows: Vec<(usize, usize)> =
        (0..sys.loops.len()).flat_map(|l| cut_rows(robot, l, &cut_vars[l], &jacobians)).collect();
    let ap: Vec<usize> = (0..sys.vars.len()).filter(|&k| sys.vars[k].kind != VarKind::Cut).collect();
    let mut rows: Vec<(usize, usize)> = Vec::new();
    let mut ranks = vec![0; jacobians.len()];
    for l in 0..sys.loops.len() {
        for c in 0..6 {
            if c_rows.contains(&(l, c)) {
                continue;
            }
            if jacobians.is_empty() {
                rows.push((l, c));
                continue;
            }
            let mut keep = false;
            let mut new_ranks = ranks.clone();
            for (s, j) in jacobians.iter().enumerate() {
                let candidate: Vec<(usize, usize)> = rows.iter().copied().chain([(l, c)]).collect();
                let m = DMatrix::from_fn(candidate.len(), ap.len(), |r, q| {
                    let (ll, cc) = candidate[r];
                    j[(6 * ll + cc, ap[q])]
                });
                // a rank the bounded SVD cannot give raises nothing
                new_ranks[s] = numeric_rank(&m).unwrap_or(0);
                keep |= new_ranks[s] > ranks[s];
            }
            if keep {
                rows.push((l, c));
                ranks = new_ranks;
            }
        }
    }
    let mut zero = Vec::new();
    if !jacobians.is_empty() {
        for l in 0..sys.loops.len() {
            for c in 0..6 {
                for (k, v) in sys.vars.iter().enumerate() {
                    if jacobians.iter().all(|j| j[(6 * l + c, k)].abs() < 1e-9) {
                        zero.push(((l, c), v.name.clone()));
                    }
                }
            }
        }
    }
    KinematicLayout { active, passive, cut, rows, c_rows, zero }
}

/// The rows of loop `l` along its cut joint, one per cut variable (`vars`): an elementary
/// cut, ωz (revolute) or vz (prismatic); a composite one, the rows where its columns do not
/// vanish at the samples when they are as many as its variables (spherical: ωx ωy ωz;
/// universal: ωy ωz; cylindrical: vz ωz, in the frame of its first element), else the rows,
/// angular first, that raise the rank of its columns.
fn cut_rows(robot: &Robot, l: usize, vars: &[usize], jacobians: &[DMatrix<f64>]) -> Vec<(usize, usize)> {
    let lp = &robot.loops[l];
    if lp.cut_elements.is_empty() || jacobians.is_empty() {
        let c = if robot.frames[lp.cut - 1].sigma == Sigma::Prismatic { 2 } else { 5 };
        return if lp.cut_elements.is_empty() {
            vec![(l, c)]
        } else {
            (6 - vars.len().min(6)..6).map(|c| (l, c)).collect()
        };
    }
    let nonzero: Vec<usize> =
        (0..6).filter(|&c| jacobians.iter().any(|j| vars.iter().any(|&k| j[(6 * l + c, k)].abs() > 1e-9))).collect();
    if nonzero.len() == vars.len() {
        return nonzero.into_iter().map(|c| (l, c)).collect();
    }
    let mut rows: Vec<usize> = Vec::new();
    for c in [5, 4, 3, 2, 1, 0] {
        if rows.len() == vars.len() {
            break;
        }
        let candidate: Vec<usize> = rows.iter().copied().chain([c]).collect();
        let raises = jacobians.iter().all(|j| {
            let m = DMatrix::from_fn(candidate.len(), vars.len(), |r, q| j[(6 * l + candidate[r], vars[q])]);
            numeric_rank(&m) == Some(candidate.len())
        });
        if raises {
            rows.push(c);
        }
    }
    rows.sort_unstable();
    rows.into_iter().map(|c| (l, c)).collect()
}

/// The six symbolic rows of every loop: `columns[l][var]` = the column of variable `var` in
/// loop l (absent: zero).
fn loop_columns(robot: &Robot, g: &mut Graph, sums: AngleSums) -> Vec<HashMap<String, [ExprId; 6]>> {
    let mut out = Vec::new();
    for lp in &robot.loops {
        let mut cols = HashMap::new();
        // a composite cut joint: the rows in the frame e1 of its first element (the j branch
        // through e1Tk·k+BTx, k = k+B at closure); see `LoopSystem::twist_jacobian`
        let e1 = lp.cut_elements.first().map(|&e| e as FrameId);
        let e1_k = e1.map(|e1| transform_between(robot, g, e1, lp.cut as FrameId));
        for f in crate::geometric::chain(robot, lp.closure as FrameId, lp.cut as FrameId) {
            let frame = &robot.frames[f.frame as usize - 1];
            let Some(v) = &frame.joint else { continue };
            if frame.sigma == Sigma::Fixed {
                continue;
            }
            // the i branch (direct factors, up to k) in frame k; the j branch in frame k+B
            let mut t = match (e1, e1_k) {
                (Some(e1), _) if !f.inverse => transform_between(robot, g, e1, f.frame),
                (Some(_), Some(e1_k)) => {
                    let t = transform_between(robot, g, lp.closure as FrameId, f.frame);
                    e1_k.mul(g, &t)
                }
                _ => {
                    let reference = if f.inverse { lp.closure } else { lp.cut } as FrameId;
                    transform_between(robot, g, reference, f.frame)
                }
            };
            if sums == AngleSums::Contracted {
                t = t.contracted(g);
            }
            let a = [t.m[0][2], t.m[1][2], t.m[2][2]];
            let p = [t.m[0][3], t.m[1][3], t.m[2][3]];
            let zero = g.int(0);
            let mut col = if frame.sigma == Sigma::Prismatic {
                [a[0], a[1], a[2], zero, zero, zero]
            } else {
                let cross = |g: &mut Graph, u: usize, w: usize| {
                    let x = g.mul2(p[u], a[w]);
                    let y = g.mul2(p[w], a[u]);
                    g.sub(x, y)
                };
                [cross(g, 1, 2), cross(g, 2, 0), cross(g, 0, 1), a[0], a[1], a[2]]
            };
            if f.inverse {
                col = col.map(|e| g.neg(e));
            }
            cols.insert(v.q.clone(), col);
        }
        out.push(cols);
    }
    out
}

/// The symbolic blocks of (2.36): `(wa, wp, wac, wpc, wc)` as row-major matrices of ids.
type Blocks = [Vec<Vec<ExprId>>; 5];

fn blocks(robot: &Robot, g: &mut Graph, layout: &KinematicLayout, sums: AngleSums) -> Blocks {
    let columns = loop_columns(robot, g, sums);
    let zero = g.int(0);
    let entry = |(l, c): (usize, usize), var: &String| -> ExprId {
        if layout.zero.iter().any(|(lc, v)| *lc == (l, c) && v == var) {
            return zero;
        }
        columns[l].get(var).map(|col| col[c]).unwrap_or(zero)
    };
    let matrix = |rows: &[(usize, usize)], vars: &[String]| -> Vec<Vec<ExprId>> {
        rows.iter().map(|&rc| vars.iter().map(|v| entry(rc, v)).collect()).collect()
    };
    [
        matrix(&layout.rows, &layout.active),
        matrix(&layout.rows, &layout.passive),
        matrix(&layout.c_rows, &layout.active),
        matrix(&layout.c_rows, &layout.passive),
        matrix(&layout.c_rows, &layout.cut),
    ]
}

/// d/dt of `e` = Σj q̇j ∂e/∂qj, `velocity` mapping the joint position symbols to their
/// velocity expressions.
fn time_derivative(
    g: &mut Graph,
    e: ExprId,
    velocity: &HashMap<robotc_symbolic::SymbolId, ExprId>,
    memo: &mut HashMap<ExprId, ExprId>,
) -> ExprId {
    robotc_symbolic::derivative(g, e, &mut |g, s| velocity.get(&s).copied().unwrap_or_else(|| g.int(0)), memo)
}

/// Psi (or Phi): for each row, Σ over the columns of d/dt(entry)·q̇ (2.40).
fn quadratic_terms(robot: &Robot, g: &mut Graph, rows: &[&[Vec<ExprId>]], vars: &[&[String]]) -> Vec<ExprId> {
    let symbols = SymbolMap::new(robot);
    let mut velocity = HashMap::new();
    let mut rate: HashMap<String, ExprId> = HashMap::new();
    for f in &robot.frames {
        if let Some(v) = &f.joint {
            let (kind, _) = symbols.get(&v.qp);
            let qp = g.var(&v.qp, kind);
            let (qkind, _) = symbols.get(&v.q);
            let q = g.var(&v.q, qkind);
            if let robotc_symbolic::Node::Sym(s) = g.node(q) {
                velocity.insert(*s, qp);
            }
            rate.insert(v.q.clone(), qp);
        }
    }
    let mut memo = HashMap::new();
    let n = rows.first().map_or(0, |b| b.len());
    (0..n)
        .map(|r| {
            let mut terms = Vec::new();
            for (block, names) in rows.iter().zip(vars) {
                for (c, name) in names.iter().enumerate() {
                    let e = block[r][c];
                    let d = time_derivative(g, e, &velocity, &mut memo);
                    if g.as_num(d).is_some_and(|x| x.is_zero()) {
                        continue;
                    }
                    terms.push(g.mul2(d, rate[name]));
                }
            }
            g.add(&terms)
        })
        .collect()
}

/// `{prefix}{r}{c}` (1-based), `{prefix}{r}_{c}` when a dimension exceeds 9.
pub fn element_name(prefix: &str, r: usize, c: usize, wide: bool) -> String {
    if wide { format!("{prefix}{}_{}", r + 1, c + 1) } else { format!("{prefix}{}{}", r + 1, c + 1) }
}

fn named(prefix: &str, m: &[Vec<ExprId>], out: &mut Vec<(String, ExprId)>) {
    let wide = m.len() > 9 || m.first().is_some_and(|r| r.len() > 9);
    for (r, row) in m.iter().enumerate() {
        for (c, &e) in row.iter().enumerate() {
            out.push((element_name(prefix, r, c, wide), e));
        }
    }
}

/// The `ckel` model: Wa, Wp (the first block row of (2.36)) and Wac, Wpc, Wc (the rows along
/// the cut joints), outputs `WArc`, `WPrc`, `WACrc`, `WPCrc`, `WCrc`, and the quadratic terms
/// of (2.40), `PSIr`, `PHIr` (see the module docs), through the optimizer with `Sj`, `Cj` for
/// the sines and cosines.
pub fn kinematic_constraints_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let layout = kinematic_layout(robot);
    let [wa, wp, wac, wpc, wc] = blocks(robot, &mut g, &layout, options.angle_sums);
    let mut outputs = Vec::new();
    for (prefix, m) in [("WA", &wa), ("WP", &wp), ("WAC", &wac), ("WPC", &wpc), ("WC", &wc)] {
        named(prefix, m, &mut outputs);
    }
    let no_cut: Vec<Vec<ExprId>> = vec![Vec::new(); wa.len()];
    let psi = quadratic_terms(robot, &mut g, &[&wa, &wp, &no_cut], &[&layout.active, &layout.passive, &Vec::new()]);
    let phi = quadratic_terms(robot, &mut g, &[&wac, &wpc, &wc], &[&layout.active, &layout.passive, &layout.cut]);
    for (prefix, v) in [("PSI", psi), ("PHI", phi)] {
        for (r, e) in v.into_iter().enumerate() {
            outputs.push((format!("{prefix}{}", r + 1), e));
        }
    }
    let mut hook = |g: &Graph, e| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}

/// The closed-form inverse of a k×k matrix, k ≤ 3 (adjugate over the determinant).
fn inverse(g: &mut Graph, m: &[Vec<ExprId>]) -> Vec<Vec<ExprId>> {
    let k = m.len();
    match k {
        1 => {
            let one = g.int(1);
            vec![vec![g.div(one, m[0][0])]]
        }
        2 => {
            let (a, b, c, d) = (m[0][0], m[0][1], m[1][0], m[1][1]);
            let ad = g.mul2(a, d);
            let bc = g.mul2(b, c);
            let det = g.sub(ad, bc);
            let nb = g.neg(b);
            let nc = g.neg(c);
            [[d, nb], [nc, a]].iter().map(|row| row.iter().map(|&e| g.div(e, det)).collect()).collect()
        }
        _ => {
            let minor = |g: &mut Graph, r: usize, c: usize| {
                let rs: Vec<usize> = (0..3).filter(|&x| x != r).collect();
                let cs: Vec<usize> = (0..3).filter(|&x| x != c).collect();
                let x = g.mul2(m[rs[0]][cs[0]], m[rs[1]][cs[1]]);
                let y = g.mul2(m[rs[0]][cs[1]], m[rs[1]][cs[0]]);
                g.sub(x, y)
            };
            let cof: Vec<Vec<ExprId>> = (0..3)
                .map(|r| {
                    (0..3)
                        .map(|c| {
                            let e = minor(g, r, c);
                            if (r + c) % 2 == 1 { g.neg(e) } else { e }
                        })
                        .collect()
                })
                .collect();
            let terms: Vec<ExprId> = (0..3).map(|c| g.mul2(m[0][c], cof[0][c])).collect();
            let det = g.add(&terms);
            // inverse = adjugate / det, adjugate = cofactorsᵀ
            (0..3).map(|r| (0..3).map(|c| g.div(cof[c][r], det)).collect()).collect()
        }
    }
}

/// W = −Wp⁻¹Wa by blocks (see the module docs); `None` when a block of more than three
/// unknowns would be needed.
fn solve_blocks(
    g: &mut Graph,
    layout: &KinematicLayout,
    wa: &[Vec<ExprId>],
    wp: &[Vec<ExprId>],
) -> Option<Vec<Vec<ExprId>>> {
    let p = layout.passive.len();
    let n = layout.active.len();
    if layout.rows.len() != p {
        return None;
    }
    let is_zero = |g: &Graph, e: ExprId| g.as_num(e).is_some_and(|x| x.is_zero());
    let loops: Vec<usize> = {
        let mut v: Vec<usize> = layout.rows.iter().map(|r| r.0).collect();
        v.dedup();
        v
    };
    let mut solved: Vec<Option<Vec<ExprId>>> = vec![None; p];
    let mut pending: Vec<Vec<usize>> =
        loops.iter().map(|&l| (0..p).filter(|&r| layout.rows[r].0 == l).collect()).collect();
    while solved.iter().any(Option::is_none) {
        let unknown_support = |g: &Graph, rows: &[usize], solved: &[Option<Vec<ExprId>>]| -> Vec<usize> {
            (0..p).filter(|&c| solved[c].is_none() && rows.iter().any(|&r| !is_zero(g, wp[r][c]))).collect()
        };
        let block = pending
            .iter()
            .position(|rows| {
                let s = unknown_support(g, rows, &solved);
                !rows.is_empty() && s.len() == rows.len() && s.len() <= 3
            })
            .or_else(|| {
                let all: Vec<usize> = pending.iter().flatten().copied().collect();
                let s = unknown_support(g, &all, &solved);
                (s.len() == all.len() && s.len() <= 3).then(|| {
                    pending = vec![all];
                    0
                })
            })?;
        let rows = pending.remove(block);
        let cols = unknown_support(g, &rows, &solved);
        let m: Vec<Vec<ExprId>> = rows.iter().map(|&r| cols.iter().map(|&c| wp[r][c]).collect()).collect();
        let inv = inverse(g, &m);
        // rhs = Wa(rows) + Wp(rows, known)·W(known)
        let mut rhs: Vec<Vec<ExprId>> = Vec::new();
        for &r in &rows {
            let mut row = Vec::with_capacity(n);
            for a in 0..n {
                let mut terms = vec![wa[r][a]];
                for (c, w) in solved.iter().enumerate() {
                    if let Some(w) = w
                        && !is_zero(g, wp[r][c])
                    {
                        terms.push(g.mul2(wp[r][c], w[a]));
                    }
                }
                row.push(g.add(&terms));
            }
            rhs.push(row);
        }
        for (u, &c) in cols.iter().enumerate() {
            let w: Vec<ExprId> = (0..n)
                .map(|a| {
                    let terms: Vec<ExprId> = (0..rows.len()).map(|r| g.mul2(inv[u][r], rhs[r][a])).collect();
                    let s = g.add(&terms);
                    g.neg(s)
                })
                .collect();
            solved[c] = Some(w);
        }
    }
    Some(solved.into_iter().map(|w| w.unwrap_or_default()).collect())
}

/// How [`loop_resolution_model`] obtains W = −Wp⁻¹Wa.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LoopResolutionRoute {
    /// Symbolically, block by block (blocks of at most three passive joints, see the module
    /// docs), with the explicit solution's derivative where it is affine.
    Symbolic,
    /// A block of more than three passive joints: Wp and Wa are computed symbolically and W
    /// by a generated numeric LU solve (Wp·W = −Wa).
    NumericLu,
    /// Wp is not square (as many kept rows as passive joints): no resolution.
    Unsolvable,
}

/// The route [`loop_resolution_model`] takes for `robot`.
pub fn loop_resolution_route(robot: &Robot, options: &ModelOptions) -> LoopResolutionRoute {
    let mut g = Graph::new();
    let layout = kinematic_layout(robot);
    if layout.rows.len() != layout.passive.len() || layout.passive.is_empty() {
        return LoopResolutionRoute::Unsolvable;
    }
    let [wa, wp, ..] = blocks(robot, &mut g, &layout, options.angle_sums);
    match solve_blocks(&mut g, &layout, &wa, &wp) {
        Some(_) => LoopResolutionRoute::Symbolic,
        None => LoopResolutionRoute::NumericLu,
    }
}

/// The names `{prefix}rc` of an r×c matrix ([`element_name`]).
fn element_names(prefix: &str, rows: usize, cols: usize) -> Vec<Vec<String>> {
    let wide = rows > 9 || cols > 9;
    (0..rows).map(|r| (0..cols).map(|c| element_name(prefix, r, c, wide)).collect()).collect()
}

/// The `ickel` model: W = −Wp⁻¹Wa (2.39), q̇p = W q̇a, outputs `Wrc` (r over the passive
/// joints, c over the active ones, the orders of [`kinematic_layout`]). When the closed form
/// needs a block of more than three unknowns ([`LoopResolutionRoute::NumericLu`]), the
/// assignments compute `WArc` and `WPrc` (as `ckel` does; all of them, `select` does not
/// narrow the solve) and the listing ends with a generated numeric LU solve Wp·W = −Wa
/// ([`crate::LinearSolve`]) whose X are the `Wrc`. `None` when Wp is not square.
pub fn loop_resolution_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> Option<ModelListing> {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let layout = kinematic_layout(robot);
    let [wa, wp, ..] = blocks(robot, &mut g, &layout, options.angle_sums);
    let Some(mut w) = solve_blocks(&mut g, &layout, &wa, &wp) else {
        let (p, n) = (layout.passive.len(), layout.active.len());
        if layout.rows.len() != p || p == 0 || n == 0 {
            return None;
        }
        let mut outputs = Vec::new();
        named("WA", &wa, &mut outputs);
        named("WP", &wp, &mut outputs);
        let mut hook = |g: &Graph, e| sin_cos_name(g, &symbols, e);
        let mut listing = optimized_listing(g, outputs, &["*"], &mut hook);
        listing.solve = Some(LinearSolve {
            method: SolveMethod::Lu,
            a: element_names("WP", p, p),
            b: Rhs::Matrix(element_names("WA", p, n)),
            negate: true,
            x: element_names("W", p, n),
            then: None,
        });
        return Some(listing);
    };
    affine_rows(robot, &mut g, &layout, &mut w, None);
    let mut outputs = Vec::new();
    named("W", &w, &mut outputs);
    let mut hook = |g: &Graph, e| sin_cos_name(g, &symbols, e);
    Some(optimized_listing(g, outputs, select, &mut hook))
}

/// Guide 2.6a: where the explicit solution of a passive joint is affine in the active
/// variables (the parallelogram), its row of W is that solution's derivative, constant, and
/// its entry of Wp⁻¹Psi (`rho`: −Wp⁻¹Psi, the q̈p of q̈a = 0) is 0.
fn affine_rows(
    robot: &Robot,
    g: &mut Graph,
    layout: &KinematicLayout,
    w: &mut [Vec<ExprId>],
    mut rho: Option<&mut Vec<ExprId>>,
) {
    for (var, e) in super::explicit_solution(robot) {
        let Some(row) = layout.passive.iter().position(|p| *p == var) else { continue };
        if !e.symbols().iter().all(|s| layout.active.iter().any(|a| a == s)) {
            continue;
        }
        let at = |one: Option<&str>| e.eval(&|s| Some(if Some(s) == one { 1.0 } else { 0.0 }));
        let Some(base) = at(None) else { continue };
        let coefficients: Option<Vec<i64>> = layout
            .active
            .iter()
            .map(|a| {
                let c = at(Some(a))? - base;
                ((c - c.round()).abs() < 1e-12).then_some(c.round() as i64)
            })
            .collect();
        if let Some(cs) = coefficients {
            w[row] = cs.iter().map(|&c| g.int(c)).collect();
            if let Some(rho) = rho.as_deref_mut() {
                rho[row] = g.int(0);
            }
        }
    }
}

/// The symbolic resolution of the loops of `robot` in `g`: what the closed-loop dynamic
/// models project with (guide 4.3.5, (4.42)–(4.49)).
#[derive(Clone, Debug)]
pub struct Resolution {
    /// The rows and columns.
    pub layout: KinematicLayout,
    /// W = −Wp⁻¹Wa (2.39), p × N: q̇p = W q̇a.
    pub w: Vec<Vec<ExprId>>,
    /// ρ = −Wp⁻¹Psi (4.46): q̈p = W q̈a + ρ, a function of q and of the velocities of the
    /// active, passive and cut joints.
    pub rho: Vec<ExprId>,
    /// Wcut = −Wc⁻¹(Wac + Wpc W), c × N: q̇c = Wcut q̇a (the second row of (2.36)).
    pub wcut: Vec<Vec<ExprId>>,
}

/// W and ρ by the symbolic route of [`loop_resolution_model`] (blocks of at most three
/// passive joints, the parallelogram's derivative); `None` where that route does not apply
/// ([`LoopResolutionRoute::NumericLu`], [`LoopResolutionRoute::Unsolvable`]).
pub fn symbolic_resolution(robot: &Robot, g: &mut Graph, options: &ModelOptions) -> Option<Resolution> {
    let layout = kinematic_layout(robot);
    if layout.passive.is_empty() || layout.rows.len() != layout.passive.len() {
        return None;
    }
    let [wa, wp, wac, wpc, wc] = blocks(robot, g, &layout, options.angle_sums);
    let no_cut: Vec<Vec<ExprId>> = vec![Vec::new(); wa.len()];
    let psi = quadratic_terms(robot, g, &[&wa, &wp, &no_cut], &[&layout.active, &layout.passive, &Vec::new()]);
    // Psi as one more column of Wa: −Wp⁻¹[Wa Psi] = [W ρ]
    let extended: Vec<Vec<ExprId>> =
        wa.iter().zip(&psi).map(|(row, &p)| row.iter().copied().chain([p]).collect()).collect();
    let mut wide = layout.clone();
    wide.active.push(String::new());
    let solved = solve_blocks(g, &wide, &extended, &wp)?;
    let n = layout.active.len();
    let mut w: Vec<Vec<ExprId>> = solved.iter().map(|row| row[..n].to_vec()).collect();
    let mut rho: Vec<ExprId> = solved.iter().map(|row| row[n]).collect();
    affine_rows(robot, g, &layout, &mut w, Some(&mut rho));
    let wcut = cut_velocities(g, &layout, &w, &wac, &wpc, &wc)?;
    Some(Resolution { layout, w, rho, wcut })
}

/// −Wc⁻¹(Wac + Wpc W) by the diagonal blocks of Wc (one a loop, at most 3×3).
fn cut_velocities(
    g: &mut Graph,
    layout: &KinematicLayout,
    w: &[Vec<ExprId>],
    wac: &[Vec<ExprId>],
    wpc: &[Vec<ExprId>],
    wc: &[Vec<ExprId>],
) -> Option<Vec<Vec<ExprId>>> {
    let (n, c) = (layout.active.len(), layout.cut.len());
    let is_zero = |g: &Graph, e: ExprId| g.as_num(e).is_some_and(|x| x.is_zero());
    // the right-hand side Wac + Wpc W, c × N
    let rhs: Vec<Vec<ExprId>> = (0..c)
        .map(|r| {
            (0..n)
                .map(|a| {
                    let mut ts = vec![wac[r][a]];
                    for (p, row) in w.iter().enumerate() {
                        ts.push(g.mul2(wpc[r][p], row[a]));
                    }
                    g.add(&ts)
                })
                .collect()
        })
        .collect();
    let zero = g.int(0);
    let mut out = vec![vec![zero; n]; c];
    let mut loops: Vec<usize> = layout.c_rows.iter().map(|r| r.0).collect();
    loops.dedup();
    for l in loops {
        let rows: Vec<usize> = (0..c).filter(|&r| layout.c_rows[r].0 == l).collect();
        let cols: Vec<usize> = (0..c).filter(|&k| rows.iter().any(|&r| !is_zero(g, wc[r][k]))).collect();
        if cols.len() != rows.len() || rows.len() > 3 {
            return None;
        }
        let block: Vec<Vec<ExprId>> = rows.iter().map(|&r| cols.iter().map(|&k| wc[r][k]).collect()).collect();
        let inv = inverse(g, &block);
        for (u, &k) in cols.iter().enumerate() {
            for a in 0..n {
                let ts: Vec<ExprId> = rows.iter().enumerate().map(|(v, &r)| g.mul2(inv[u][v], rhs[r][a])).collect();
                let x = g.add(&ts);
                out[k][a] = g.neg(x);
            }
        }
    }
    Some(out)
}

/// The numeric route of (2.39): W = −Wp⁻¹Wa by LU; `None` when Wp is singular or not square.
pub fn numeric_resolution(wa: &DMatrix<f64>, wp: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    if !wp.is_square() || wp.nrows() != wa.nrows() {
        return None;
    }
    wp.clone().lu().solve(wa).map(|x| -x)
}
