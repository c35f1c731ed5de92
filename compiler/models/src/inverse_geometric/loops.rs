//! Closed loops (2.3.8, 2.3.9, 5.5.7): after the inverse geometric model of the direct path
//! from the base to the terminal frame, the active joints off that path
//! ([`Problem::loop_joints`]) as functions of the path's joint variables.
//!
//! They come from the geometric constraint equations of the loops, solved explicitly as
//! [`crate::loops::explicit_solution`] solves them (affine relations such as the SR400's
//! parallelogram, the angle sum of a planar loop), with the roles swapped as 2.3.9's remark
//! says ("the parameters μ can be changed manually … and then recalculate the geometric
//! constraint equations"): every joint of the direct path is taken as known (μ = 1), every
//! joint off it as unknown (μ = 0). For the SR400 this gives θ7 = θ2 + θ3 − π/2.
//!
//! A loop joint whose loop has no explicit form (the four-bar of the AKR-3000, whose prismatic
//! joint is a distance) is refused, naming the loop.

use robotc_ir::{Expr, Robot, Sigma};

use super::{Branch, ClosedForm, EquationType, Problem, Refusal, Step, StepSolve, Unknown};
use crate::geometric::{FrameId, chain, path_to_world};
use crate::lower::{SymbolMap, lower_expr};

/// An active joint off the direct path as a function of the path's joint variables.
#[derive(Clone, Debug, PartialEq)]
pub struct LoopRelation {
    /// The frame whose joint it is.
    pub frame: FrameId,
    /// Its joint variable (`t7`).
    pub q: String,
    /// σ = 1.
    pub prismatic: bool,
    /// The loop whose constraint equations give it.
    pub loop_name: String,
    /// Its value, over the path's joint variables and the parameters.
    pub expr: Expr,
}

/// The relations of every joint of `problem.loop_joints`, in frame order; a Refusal naming
/// the loop of the first joint without an explicit form.
pub fn loop_relations(robot: &Robot, problem: &Problem) -> Result<Vec<LoopRelation>, Refusal> {
    if problem.loop_joints.is_empty() {
        return Ok(Vec::new());
    }
    let path: Vec<FrameId> = path_to_world(robot, problem.terminal).into_iter().filter(|&x| x > 0).collect();
    // 2.3.9's remark: μ = 1 on the direct path, μ = 0 off it
    let mut swapped = robot.clone();
    for f in &mut swapped.frames {
        if f.joint.is_some() && f.sigma != Sigma::Fixed {
            f.mu = path.contains(&(f.j as FrameId));
        }
    }
    let explicit = crate::loops::explicit_solution(&swapped);
    let mut out = Vec::new();
    for &j in &problem.loop_joints {
        let frame = robot.frame(j as usize).expect("a loop joint is a frame of the robot");
        let q = frame.joint.as_ref().expect("a loop joint has a joint variable").q.clone();
        let loop_name = loop_of(robot, j);
        let Some((_, expr)) = explicit.iter().find(|(name, _)| *name == q) else {
            let path_names: Vec<&str> = path
                .iter()
                .rev()
                .filter_map(|&x| robot.frame(x as usize).and_then(|f| f.joint.as_ref()).map(|v| v.q.as_str()))
                .collect();
            return Err(Refusal {
                obstacle: format!(
                    "loop `{loop_name}`: its constraint equations give the active joint {q} (off the direct path) \
                     in no explicit form over the path's joints {} (2.3.8: an affine relation or the angle sum \
                     of a planar loop)",
                    path_names.join(", ")
                ),
                hint: Some(format!(
                    "the loop's constraint equations are `--model cgel`; without loop `{loop_name}` in the \
                     description, the direct path alone is solved (`--link {}`)",
                    problem.terminal
                )),
            });
        };
        out.push(LoopRelation {
            frame: j,
            q,
            prismatic: frame.sigma == Sigma::Prismatic,
            loop_name,
            expr: expr.clone(),
        });
    }
    Ok(out)
}

/// The name of the first loop whose chain k+BTk passes through frame `j`.
fn loop_of(robot: &Robot, j: FrameId) -> String {
    robot
        .loops
        .iter()
        .find(|lp| chain(robot, lp.closure as FrameId, lp.cut as FrameId).iter().any(|f| f.frame == j))
        .map(|lp| lp.name.clone())
        .unwrap_or_default()
}

/// `model` (the inverse geometric model of the direct path of `problem`) with one step
/// ([`EquationType::Loop`]) per active joint off the path, in frame order, appended to its
/// unknowns and steps. A robot without loops gets `model` unchanged.
pub fn with_loop_joints(robot: &Robot, problem: &Problem, mut model: ClosedForm) -> Result<ClosedForm, Refusal> {
    let relations = loop_relations(robot, problem)?;
    let symbols = SymbolMap::new(robot);
    for r in relations {
        let expr = lower_expr(&mut model.graph, &r.expr, &symbols);
        let symbol = model.graph.symbol_by_name(&r.q).expect("the robot's joint variables are declared");
        let unknown = model.unknowns.len();
        model.unknowns.push(Unknown { name: r.q.clone(), symbol, frame: r.frame, prismatic: r.prismatic });
        let left = model.graph.sym(symbol);
        model.steps.push(Step {
            solves: vec![unknown],
            equation: EquationType::Loop,
            source: format!("loop {}: its constraint equations, μ swapped (2.3.8, 2.3.9)", r.loop_name),
            equations: vec![(left, expr)],
            intermediates: Vec::new(),
            guards: Vec::new(),
            free: None,
            solve: StepSolve::Branches(vec![Branch { label: String::new(), nonzero: Vec::new(), values: vec![expr] }]),
        });
        model.notes.push(format!("{} = {} (loop {}, 2.3.8)", r.q, r.expr.guide(), r.loop_name));
    }
    Ok(model)
}
