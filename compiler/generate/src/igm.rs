//! The inverse geometric models (guide 2.3) as the emitters take them: the method asked for
//! (Paul, Pieper, or the automatic choice of `--model igm`), the closed form with the active
//! joints off the direct path of a closed-loop robot appended (2.3.8), and the conversion of a
//! [`ClosedForm`] into a [`Program`], field by field.
//!
//! The files are named after the model asked for (`RX90_igm.c` for the automatic choice, so
//! that `pau`, `pie` and `igm` targets can share a directory); the method that solved it is in
//! every file's header and listing ([`Program::method`]).

use robotc_codegen::igm::{self as code, Format, Program};
use robotc_ir::Robot;
use robotc_models::geometric::FrameId;
use robotc_models::inverse_geometric::{
    self as igm, ClosedForm, EquationType, Method, Problem, Refusal, StepSolve, loops as igm_loops,
};
use robotc_symbolic::OpCount;

/// `Paul's method`, `Pieper's method`, `the general method`.
pub fn method_title(method: Method) -> &'static str {
    match method {
        Method::Paul => "Paul's method",
        Method::Pieper => "Pieper's method",
        Method::General => "the general method",
    }
}

/// A refusal as an error message: the method that refused (none: the problem itself, or the
/// automatic choice), the obstacle, the hint.
pub fn refused(robot: &Robot, method: Option<Method>, terminal: FrameId, r: &Refusal) -> String {
    let name = &robot.name;
    let mut text = match method {
        Some(m) => format!("{} cannot solve {name} (the chain to frame {terminal}): {}", method_title(m), r.obstacle),
        None => format!("no inverse geometric model of {name} (the chain to frame {terminal}): {}", r.obstacle),
    };
    if let Some(h) = &r.hint {
        text.push_str(&format!("; {h}"));
    }
    text
}

/// What a model is built as: a closed form (Paul, Pieper), or the general method.
pub enum Built {
    /// Paul's or Pieper's method, the loop joints appended; the reason of the automatic choice
    /// in its first note.
    ClosedForm(Box<ClosedForm>),
    /// The general method (chosen by the automatic choice), with the reason.
    General(String),
}

/// Builds the model of `problem` by `method` (Paul or Pieper; `None`: the automatic choice,
/// [`igm::automatic`]), then appends the active joints off the direct path (2.3.8).
pub fn build(robot: &Robot, method: Option<Method>, problem: &Problem) -> Result<Built, String> {
    let closed = match method {
        Some(m) => {
            let solved = match m {
                Method::Paul => igm::paul::paul(problem),
                _ => igm::pieper::pieper(problem),
            };
            solved.map_err(|r| {
                let hint = r.hint.clone().unwrap_or_else(|| {
                    let other = if m == Method::Paul { "pie" } else { "pau" };
                    format!("try --model rag (the general method), --model {other}, or --model igm")
                });
                let r = Refusal { obstacle: r.obstacle, hint: Some(hint) };
                refused(robot, Some(m), problem.terminal, &r)
            })?
        }
        None => match igm::automatic(problem) {
            Ok(igm::Choice::ClosedForm(m)) => m,
            Ok(igm::Choice::General(why)) => return Ok(Built::General(why)),
            Err(r) => return Err(refused(robot, None, problem.terminal, &r)),
        },
    };
    let with_loops =
        igm_loops::with_loop_joints(robot, problem, closed).map_err(|r| refused(robot, None, problem.terminal, &r))?;
    Ok(Built::ClosedForm(Box::new(with_loops)))
}

/// The files of a closed form in each of `formats`, with its operation count.
pub struct Emitted {
    /// `(file name, text)` pairs, the formats in order.
    pub files: Vec<(String, String)>,
    /// The operations of every expression of the model.
    pub ops: OpCount,
}

/// The files of `cf` as model `model` (the `--model` id asked for: `pau`, `pie`, `igm`) in
/// each of `formats`.
pub fn emit(cf: &ClosedForm, model: &str, formats: &[Format]) -> Emitted {
    let p = program(cf, model);
    let ops = p.operation_count();
    Emitted { files: formats.iter().flat_map(|&f| code::files(&p, f)).collect(), ops }
}

/// The closed form as the emitters' [`Program`], field by field, named `model` (the files and
/// functions; the method is `cf.method`).
pub fn program<'a>(cf: &'a ClosedForm, model: &str) -> Program<'a> {
    Program {
        model: model.to_string(),
        method: cf.method.id().to_string(),
        robot: cf.robot.clone(),
        graph: &cf.graph,
        unknowns: cf
            .unknowns
            .iter()
            .map(|u| code::Unknown { name: u.name.clone(), symbol: u.symbol, prismatic: u.prismatic })
            .collect(),
        preamble: cf.preamble.iter().map(named).collect(),
        steps: cf.steps.iter().map(step).collect(),
        notes: cf.notes.clone(),
    }
}

/// A named expression.
fn named(n: &igm::Named) -> code::Named {
    code::Named { name: n.name.clone(), symbol: n.symbol, expr: n.expr }
}

/// One step, field by field.
fn step(s: &igm::Step) -> code::Step {
    code::Step {
        solves: s.solves.clone(),
        equation: match s.equation {
            EquationType::Paul(k) => code::Equation::Paul(k),
            EquationType::Pieper(k) => code::Equation::Pieper(k),
        },
        source: s.source.clone(),
        equations: s.equations.clone(),
        intermediates: s.intermediates.iter().map(named).collect(),
        guards: s.guards.iter().map(|g| code::Guard { symbol: g.symbol, text: g.text.clone() }).collect(),
        free: s.free.as_ref().map(|f| code::Free { zero: f.zero.clone(), unknown: f.unknown, text: f.text.clone() }),
        solve: match &s.solve {
            StepSolve::Branches(bs) => code::Solve::Branches(
                bs.iter()
                    .map(|b| code::Branch {
                        label: b.label.clone(),
                        nonzero: b.nonzero.clone(),
                        values: b.values.clone(),
                    })
                    .collect(),
            ),
            StepSolve::Roots(r) => code::Solve::Roots(code::Roots {
                coefficients: r.coefficients.clone(),
                root: r.root,
                half_angle: r.half_angle,
                values: r.values.clone(),
                nonzero: r.nonzero.clone(),
            }),
        },
    }
}
