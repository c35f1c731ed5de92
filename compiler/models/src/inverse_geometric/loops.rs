//! Closed loops (2.3.8, 2.3.9, 5.5.7): after the inverse geometric model of the direct path
//! from the base to the terminal frame, the active joints off that path
//! ([`Problem::loop_joints`]) from the geometric constraint equations of the loops (2.4).
//!
//! With every joint of the direct path known (2.3.9's remark: μ = 1 on the path, μ = 0 off
//! it), each loop is itself a small inverse geometric problem. The product around loop l,
//! k+BTj … iTk = I4 (the factors of [`crate::geometric::chain`] from the closure frame k+B to
//! the cut frame k), is F0 A1(q1) F1 … F(m−1) Am(qm) = I4, where A1 … Am carry the loop's joints
//! off the path (passive, active and cut: its unknowns; the last is the cut joint k) and
//! F0 … F(m−1) are products of constant factors and of the path's joints. Folding F1 … F(m−1)
//! into the next unknown's factor (as [`super::problem`] folds the joints held known), the chain
//! of the unknowns must reach U0 = F0⁻¹, known from the path side; its elements that are not
//! constants are named `LTlrs` (l the loop, r the row, s the column). Paul's method ([`super::paul`]) solves that chain by the equation
//! types of table 2.1, with its guards and every branch: for the AKR-3000's planar four-bars
//! the prismatic joint is a distance (type 3 gives the angle of the passive joint, then type 1
//! the length), for the SR400's parallelogram the two assembly modes (the parallelogram itself
//! and the crossed one, the antiparallelogram; type 2 in the angle of joint 8) are two branches.
//!
//! The loops are taken in the order of the spec; a loop is solved when it holds an active joint
//! off the path not solved yet, and the joints it solves are known to the loops after it. A
//! loop whose chain has more unknowns than its constraint equations fix (four passive joints in
//! a planar loop, seven in a spatial one), or whose equations are of no type of table 2.1, is
//! refused, naming the loop, its unknowns and Paul's obstacle.
//!
//! The solutions then hold the loop's unknowns after the path's joints: the configuration of
//! the whole mechanism, each assembly mode of each loop once.

use std::collections::{HashMap, HashSet};

use nalgebra::DMatrix;

use robotc_ir::{Robot, Sigma};
use robotc_symbolic::{EvalError, ExprId, Graph, Node, SymbolId, SymbolKind};

use super::equations::collect::Probes;
use super::{
    ClosedForm, Elements, Method, Named, Problem, Refusal, Solution, Solutions, Step, StepSolve, Unknown, paul,
};
use crate::geometric::{FrameId, Mat4, chain, inverse_transform, path_to_world, transform};

/// The loop solution of `problem`'s robot: a closed form whose unknowns are the joints off the
/// direct path that the loops determine (see the module docs), whose inputs are the path's
/// joint variables (read by name, as the poses are); `None` for a chain without loop joints.
/// Its graph extends `graph` (the model of the direct path, or the problem's), so every id of
/// `graph` stays valid in it.
pub fn loop_model(robot: &Robot, problem: &Problem, graph: &Graph) -> Result<Option<ClosedForm>, Refusal> {
    if problem.loop_joints.is_empty() {
        return Ok(None);
    }
    let path: HashSet<FrameId> = path_to_world(robot, problem.terminal).into_iter().filter(|&x| x > 0).collect();
    let mut model = ClosedForm {
        robot: robot.name.clone(),
        method: Method::Paul,
        graph: graph.clone(),
        unknowns: Vec::new(),
        preamble: Vec::new(),
        steps: Vec::new(),
        notes: Vec::new(),
    };
    for (index, lp) in robot.loops.iter().enumerate() {
        let solved: Vec<FrameId> = model.unknowns.iter().map(|u| u.frame).collect();
        let unknown = |x: FrameId| variable(robot, x).is_some() && !path.contains(&x) && !solved.contains(&x);
        let factors = chain(robot, lp.closure as FrameId, lp.cut as FrameId);
        let needed = factors.iter().any(|f| unknown(f.frame) && problem.loop_joints.contains(&f.frame));
        if !needed {
            continue;
        }
        let sub = loop_problem(robot, problem, &model.graph, index, &unknown)?;
        let solved = paul::paul(&sub).map_err(|r| loop_refusal(robot, problem, &sub, &lp.name, &r))?;
        append(&mut model, solved, &sub, &lp.name);
    }
    if let Some(&j) = problem.loop_joints.iter().find(|&&j| !model.unknowns.iter().any(|u| u.frame == j)) {
        let q = variable(robot, j).map(|(q, _)| q).unwrap_or_default();
        return Err(Refusal {
            obstacle: format!("the active joint {q} (frame {j}, off the direct path) is in no loop of the robot"),
            hint: None,
        });
    }
    Ok(Some(model))
}

/// `model` (the inverse geometric model of the direct path of `problem`) with the steps of
/// [`loop_model`] appended: its unknowns after the path's, its notes after the path's. A robot
/// without loops gets `model` unchanged.
pub fn with_loop_joints(robot: &Robot, problem: &Problem, mut model: ClosedForm) -> Result<ClosedForm, Refusal> {
    let Some(lm) = loop_model(robot, problem, &model.graph)? else { return Ok(model) };
    let offset = model.unknowns.len();
    model.graph = lm.graph;
    model.unknowns.extend(lm.unknowns);
    model.steps.extend(lm.steps.into_iter().map(|step| shifted(step, offset)));
    model.notes.extend(lm.notes);
    Ok(model)
}

/// The answers of `path` (the solutions of the direct path, whose unknowns are
/// `path_unknowns`) extended by the loop solution `lm` ([`loop_model`]): each path solution once
/// per assembly mode of the loops, its loop unknowns appended; a path solution whose loops do
/// not close is dropped, and the failed conditions join `failed`. `values` gives the other
/// symbols (parameters).
pub fn extend_solutions(
    lm: &ClosedForm,
    path_unknowns: &[Unknown],
    path: Solutions,
    values: &dyn Fn(SymbolId) -> Option<f64>,
) -> Result<Solutions, EvalError> {
    let mut out = Solutions { solutions: Vec::new(), failed: path.failed };
    for s in path.solutions {
        let at = |id: SymbolId| {
            let name = &lm.graph.symbol_info(id).name;
            path_unknowns.iter().position(|u| &u.name == name).map(|k| s.values[k]).or_else(|| values(id))
        };
        let modes = lm.solve(&at)?;
        for t in &modes.failed {
            if !out.failed.contains(t) {
                out.failed.push(t.clone());
            }
        }
        for m in modes.solutions {
            let mut free = s.free.clone();
            free.extend(m.free.iter().map(|k| k + path_unknowns.len()));
            out.solutions.push(Solution { values: s.values.iter().chain(&m.values).copied().collect(), free });
        }
    }
    Ok(out)
}

/// The joint variable of frame `x` and whether it is a length, when `x` has a joint that moves.
fn variable(robot: &Robot, x: FrameId) -> Option<(String, bool)> {
    let f = robot.frame(usize::try_from(x).ok()?)?;
    match (&f.joint, f.sigma) {
        (Some(v), Sigma::Revolute | Sigma::Prismatic) => Some((v.q.clone(), f.sigma == Sigma::Prismatic)),
        _ => None,
    }
}

/// The inverse geometric problem of loop `index`: its unknowns (the frames for which `unknown`
/// holds, in the order of the product around the loop), one factor each, U0 = F0⁻¹ named
/// `LTlrs` in the preamble (module docs). In a graph extending `graph`.
fn loop_problem(
    robot: &Robot,
    problem: &Problem,
    graph: &Graph,
    index: usize,
    unknown: &dyn Fn(FrameId) -> bool,
) -> Result<Problem, Refusal> {
    let lp = &robot.loops[index];
    let mut g = graph.clone();
    let mut unknowns = Vec::new();
    let mut factors = Vec::new();
    let mut pending = Mat4::identity(&mut g); // the known factors since the last unknown
    let mut head: Option<Mat4> = None; // F0
    for f in chain(robot, lp.closure as FrameId, lp.cut as FrameId) {
        let t = if f.inverse { inverse_transform(robot, &mut g, f.frame) } else { transform(robot, &mut g, f.frame) };
        if !unknown(f.frame) {
            pending = pending.mul(&mut g, &t);
            continue;
        }
        let (q, prismatic) = variable(robot, f.frame).expect("an unknown of the loop has a joint variable");
        if head.is_none() {
            head = Some(pending);
            factors.push(t);
        } else {
            factors.push(pending.mul(&mut g, &t));
        }
        pending = Mat4::identity(&mut g);
        let symbol = g.symbol_by_name(&q).expect("the robot's joint variables are declared");
        unknowns.push(Unknown { name: q, symbol, frame: f.frame, prismatic });
    }
    let head = head.expect("the loop has an unknown");
    if unknowns.len() > 6 {
        let names: Vec<&str> = unknowns.iter().map(|u| u.name.as_str()).collect();
        return Err(Refusal {
            obstacle: format!(
                "loop `{}`: its {} joints off the direct path ({}) are more than its six constraint equations fix",
                lp.name,
                unknowns.len(),
                names.join(", ")
            ),
            hint: Some("the numeric loop closure solves it at one configuration: `--model cgel`".to_string()),
        });
    }
    // the chain of the unknowns reaches U0 = F0⁻¹ (the product ends with the cut frame's
    // factor, an unknown: nothing follows it)
    let mut m = head.rigid_inverse(&mut g).m;
    let mut preamble = Vec::new();
    for (r, row) in m.iter_mut().enumerate() {
        for (s, cell) in row.iter_mut().enumerate() {
            if g.as_num(*cell).is_some() {
                continue;
            }
            let mut name = format!("LT{}{}{}", index + 1, r + 1, s + 1);
            while g.symbol_by_name(&name).is_some() {
                name.push('_');
            }
            let symbol = g.symbol(&name, SymbolKind::GENERIC);
            preamble.push(Named { name, symbol, expr: *cell });
            *cell = g.sym(symbol);
        }
    }
    Ok(Problem {
        robot: robot.name.clone(),
        graph: g,
        symbols: problem.symbols.clone(),
        terminal: lp.cut as FrameId,
        unknowns,
        factors,
        desired: Mat4 { m },
        preamble,
        satisfy: Elements::ALL,
        known: Vec::new(),
        loop_joints: Vec::new(),
    })
}

/// Appends the model of one loop (`solved`, of the problem `sub`) to `model`: its unknowns,
/// its preamble as the first step's intermediates (they read the path's joints, known by then),
/// its steps with their sources and conditions prefixed by the loop.
fn append(model: &mut ClosedForm, solved: ClosedForm, sub: &Problem, name: &str) {
    let offset = model.unknowns.len();
    // the elements of U0 that a step reads
    let mut roots: Vec<ExprId> = Vec::new();
    for step in &solved.steps {
        roots.extend(step.equations.iter().flat_map(|&(l, r)| [l, r]));
        roots.extend(step.intermediates.iter().map(|n| n.expr));
        roots.extend(step.free.iter().flat_map(|f| f.zero.iter().copied()));
        match &step.solve {
            StepSolve::Branches(bs) => {
                roots.extend(bs.iter().flat_map(|b| b.values.iter().copied().chain(b.nonzero.iter().map(|n| n.0))))
            }
            StepSolve::Roots(r) => {
                roots.extend(r.coefficients.iter().chain(&r.values).copied().chain(r.nonzero.iter().map(|n| n.0)))
            }
        }
    }
    let read = reads(&solved.graph, &roots);
    let mut preamble: Vec<Named> = solved.preamble.into_iter().filter(|n| read.contains(&n.symbol)).collect();
    model.graph = solved.graph;
    model.unknowns.extend(solved.unknowns);
    for (k, step) in solved.steps.into_iter().enumerate() {
        let mut step = shifted(step, offset);
        if k == 0 {
            preamble.append(&mut step.intermediates);
            step.intermediates = std::mem::take(&mut preamble);
        }
        step.source = format!("loop {name}: {} (2.3.8)", step.source);
        // the conditions say which loop they are of (the reason of an empty answer)
        let of_loop = |text: &mut String| *text = format!("loop {name}: {text}");
        step.guards.iter_mut().for_each(|g| of_loop(&mut g.text));
        step.free.iter_mut().for_each(|f| of_loop(&mut f.text));
        match &mut step.solve {
            StepSolve::Branches(bs) => bs.iter_mut().flat_map(|b| &mut b.nonzero).for_each(|n| of_loop(&mut n.1)),
            StepSolve::Roots(r) => r.nonzero.iter_mut().for_each(|n| of_loop(&mut n.1)),
        }
        model.steps.push(step);
    }
    let names: Vec<&str> = sub.unknowns.iter().map(|u| u.name.as_str()).collect();
    model.notes.push(format!(
        "loop {name} (2.3.8): its joints off the direct path {} by Paul's method on the loop's constraint \
         equations (2.4), the path's joints known",
        names.join(", ")
    ));
}

/// `step` with its unknowns' indices moved by `offset` (appended after `offset` unknowns).
fn shifted(mut step: Step, offset: usize) -> Step {
    for u in &mut step.solves {
        *u += offset;
    }
    if let Some(free) = &mut step.free {
        free.unknown += offset;
    }
    step
}

/// The symbols read by `roots`.
fn reads(g: &Graph, roots: &[ExprId]) -> HashSet<SymbolId> {
    let mut seen = HashSet::new();
    let mut out = HashSet::new();
    let mut stack = roots.to_vec();
    while let Some(e) = stack.pop() {
        if !seen.insert(e) {
            continue;
        }
        if let Node::Sym(s) = g.node(e) {
            out.insert(*s);
        }
        stack.extend(g.children(e));
    }
    out
}

/// The rank of the loop's constraint equations in its unknowns: the largest rank, over a few
/// random configurations of the chain, of the derivatives of the twelve elements of
/// U0 = F1 … Fm by the m unknowns (central differences). Below m, the equations leave a family
/// of assemblies at every pose.
fn rank(sub: &Problem) -> Option<usize> {
    let probes = Probes::new(sub, 3, 23)?;
    let mut best = 0;
    for p in &probes.points {
        let by_name: HashMap<String, f64> =
            p.values.iter().map(|(&s, &v)| (sub.graph.symbol_info(s).name.clone(), v)).collect();
        let at = |q: &[f64]| sub.u0_at(q, &|n| by_name.get(n).copied()).ok();
        let h = 1e-6;
        let mut jacobian = DMatrix::<f64>::zeros(12, p.q.len());
        for k in 0..p.q.len() {
            let (mut plus, mut minus) = (p.q.clone(), p.q.clone());
            plus[k] += h;
            minus[k] -= h;
            let (a, b) = (at(&plus)?, at(&minus)?);
            for e in 0..12 {
                jacobian[(e, k)] = (a[e / 4][e % 4] - b[e / 4][e % 4]) / (2.0 * h);
            }
        }
        let sv = jacobian.svd(false, false).singular_values;
        best = best.max(sv.iter().filter(|&&x| x > 1e-6 * sv.max().max(1.0)).count());
    }
    Some(best)
}

/// The refusal of a loop whose chain Paul's method does not solve.
fn loop_refusal(robot: &Robot, problem: &Problem, sub: &Problem, name: &str, r: &Refusal) -> Refusal {
    let names: Vec<&str> = sub.unknowns.iter().map(|u| u.name.as_str()).collect();
    let active: Vec<&str> =
        sub.unknowns.iter().filter(|u| problem.loop_joints.contains(&u.frame)).map(|u| u.name.as_str()).collect();
    let why = match rank(sub) {
        Some(k) if k < names.len() => format!(
            "its constraint equations fix only {k} of them (the rank of their derivatives at random \
             configurations): a family of assemblies at every pose, the robot is redundant for this pose"
        ),
        _ => r.obstacle.clone(),
    };
    Refusal {
        obstacle: format!(
            "loop `{name}`: its constraint equations (2.4) give the active joint{} {} (off the direct path) in no \
             closed form: with the path's joints known, its {} joints {} must reach a known transform, and {why}",
            if active.len() == 1 { "" } else { "s" },
            active.join(", "),
            names.len(),
            names.join(", "),
        ),
        hint: Some(format!(
            "the loop's constraint equations are `--model cgel`, closed numerically at one configuration of {}; \
             without loop `{name}` in the description, the direct path alone is solved (`--link {}`)",
            robot.name, problem.terminal
        )),
    }
}
