//! The semantic layer: from the syntax tree of a robot to the robot IR, with the frame
//! errors of the guide as diagnostics.
//!
//! Invariants:
//! - Pure functions of their inputs: no files, no salsa, no LSP. The database crate wraps
//!   them in tracked queries.
//! - Lowering never fails: it returns an IR (with placeholders where the spec is wrong) and
//!   the diagnostics. Every diagnostic has a span in the text the tree was parsed from.
//! - Geometry and dynamics are lowered separately ([`lower_geometry`], [`lower_dynamics`]),
//!   so that an edit of dynamic parameters does not invalidate geometric validation.

mod dynamics;
mod expr;
pub mod fields;
mod geometry;
mod joint_type;
mod limits;
mod names;
mod numeric;
mod params;
mod physical;
mod units;
mod validate;

use robotc_ir::{FrameRole, Robot, Structure};
use robotc_syntax::{Diagnostic, ast};

pub use dynamics::{Dynamics, lower_dynamics};
pub use geometry::{FrameSource, Geometry, LoopSource, lower_geometry};
pub use joint_type::{ElementDef, JointTypeDef, JointTypes, lower_joint_type};
pub use names::{did_you_mean, suggest};
pub use validate::validate_geometry;

/// Parameters declared and never used (W0302).
pub fn unused_params(g: &Geometry, d: &Dynamics) -> Vec<Diagnostic> {
    g.params
        .iter()
        .zip(&g.param_spans)
        .filter(|(p, _)| !g.used.contains(&p.name) && !d.used.contains(&p.name))
        .map(|(p, span)| {
            Diagnostic::warning("W0302", span.clone(), format!("parameter `{}` is never used", p.name))
                .with_hint("remove it, or use it in a joint or link")
        })
        .collect()
}

/// The robot IR from its lowered parts.
pub fn assemble(g: &Geometry, d: &Dynamics) -> Robot {
    let structure = if !g.loops.is_empty() {
        Structure::Closed
    } else if g.frames.iter().filter(|f| f.role == FrameRole::Tree).all(|f| f.ant + 1 == f.j) {
        Structure::Serial
    } else {
        Structure::Tree
    };
    // Only the loops that lowered cleanly are in `g.loops`; frames of broken loops are kept
    // for diagnostics but the IR must stay consistent (n + 2B frames).
    let mut frames = g.frames.clone();
    if g.loops.len() != g.loop_sources.len() || frames.len() != g.n_tree + 2 * g.loops.len() {
        frames.truncate(g.n_tree);
        let b = g.loops.len();
        let mut cuts = Vec::new();
        let mut closures = Vec::new();
        for (index, lp) in g.loops.iter().enumerate() {
            let mut cut = g.frames[lp.cut - 1].clone();
            let mut closure = g.frames[lp.closure - 1].clone();
            cut.j = g.n_tree + index + 1;
            cut.role = FrameRole::Cut { loop_index: index };
            closure.j = g.n_tree + b + index + 1;
            closure.role = FrameRole::Closure { loop_index: index };
            cuts.push(cut);
            closures.push(closure);
        }
        frames.extend(cuts);
        frames.extend(closures);
    }
    let loops = g
        .loops
        .iter()
        .enumerate()
        .map(|(index, lp)| robotc_ir::Loop {
            cut: g.n_tree + index + 1,
            closure: g.n_tree + g.loops.len() + index + 1,
            ..lp.clone()
        })
        .collect();
    Robot {
        name: g.name.clone(),
        structure,
        frames,
        links: d.links.clone(),
        loops,
        params: g.params.clone(),
        gravity: d.gravity.clone(),
        base: d.base.clone(),
    }
}

/// Everything about one robot at once: for tests and tools that do not need incrementality.
pub struct Analysis {
    pub robot: Robot,
    pub diagnostics: Vec<Diagnostic>,
}

pub fn analyze_robot(robot: &ast::Robot, types: &dyn JointTypes) -> Analysis {
    let g = lower_geometry(robot, types);
    let d = lower_dynamics(robot, &g);
    let mut geometric = g.diagnostics.clone();
    geometric.extend(validate_geometry(&g));
    Analysis { robot: assemble(&g, &d), diagnostics: robot_diagnostics(geometric, &g, &d) }
}

/// All the diagnostics of a robot in source order: the geometric ones (lowering and
/// [`validate_geometry`]), then those of the dynamics and the unused parameters.
pub fn robot_diagnostics(geometric: Vec<Diagnostic>, g: &Geometry, d: &Dynamics) -> Vec<Diagnostic> {
    let mut out = geometric;
    out.extend(d.diagnostics.iter().cloned());
    out.extend(unused_params(g, d));
    out.sort_by_key(|d| (d.span.start, d.code));
    out
}
