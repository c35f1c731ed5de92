//! The inverse geometric models on the command line (guide 2.3, 5.5.3, 5.5.4, 5.5.6):
//! `robotc model --model pau|pie|igm|rag` and `robotc eval --model pau|pie|igm|ragn`.
//!
//! - The problem: the chain from the base to `--link` (default `problem::end_effector`: the last link no loop passes through), the joints
//!   held known (`--known t3`, 2.3.4), the vectors of U0 to satisfy (`--satisfy a,P`, 2.3.5).
//! - The methods: Paul (`pau`), Pieper (`pie`), the automatic choice (`igm`: Pieper, else Paul,
//!   else the general method, and why); on a closed-loop robot the active joints off the direct
//!   path follow from the loops ([`inverse_geometric::loops`], 2.3.8).
//! - `eval`: every solution at the poses of `--values` ([`crate::pose`]), as JSON: the joint
//!   variables named as in the spec, `"free"` on a one-parameter family, `"reason"` when a pose
//!   has none.

use std::collections::BTreeMap;
use std::path::Path;

use robotc_ir::Robot;
use robotc_models::geometric::FrameId;
use robotc_models::inverse_geometric::{
    self, ClosedForm, Elements, Method, Problem, Refusal, Request, Solutions, loops as igm_loops,
};
use serde::Serialize;
use serde::ser::SerializeMap;

use robotc_codegen::igm as igm_code;
use robotc_models::inverse_geometric::{EquationType, StepSolve};
use robotc_models::{ModelListing, ModelOptions};

use crate::model::{Emit, FrameRef, Model};
use crate::pose;
use crate::report::Reporter;

/// The choices of the inverse geometric models: `--link`, `--known`, `--satisfy`.
#[derive(Clone, Debug, Default)]
pub struct Options {
    /// The terminal frame (default `problem::end_effector`: the last link no loop passes through).
    pub link: Option<FrameRef>,
    /// Joint variables held known (inputs of the model).
    pub known: Vec<String>,
    /// `s,n,a,P`: the vectors of U0 to satisfy.
    pub satisfy: Option<String>,
    /// `rag`: the stop point of the symbolic general method (`4`, `8`, `13`).
    pub stop: Option<String>,
}

/// Whether `model` is one of the inverse geometric models, which this module builds.
pub fn is_inverse_geometric(model: Model) -> bool {
    matches!(model, Model::Pau | Model::Pie | Model::Igm | Model::Rag | Model::Ragn)
}

/// The problem of `options` on `robot`.
pub fn problem(robot: &Robot, options: &Options) -> Result<Problem, String> {
    let terminal = match &options.link {
        Some(f) => f.resolve(robot)?,
        None => inverse_geometric::problem::end_effector(robot),
    };
    let satisfy = options.satisfy.as_deref().map(Elements::parse).transpose()?;
    let request = Request { terminal: Some(terminal), known: options.known.clone(), satisfy };
    inverse_geometric::problem(robot, &request).map_err(|r| refused(robot, None, terminal, &r))
}

/// A refusal as an error message: the method that refused (none: the problem itself), the
/// obstacle, the hint.
fn refused(robot: &Robot, method: Option<Method>, terminal: FrameId, r: &Refusal) -> String {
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
    /// The general method (chosen by `igm`), with the reason.
    General(String),
}

/// The method's name in messages: `Paul's method`.
fn method_title(m: Method) -> &'static str {
    match m {
        Method::Paul => "Paul's method",
        Method::Pieper => "Pieper's method",
        Method::General => "the general method",
    }
}

/// Builds `model` (pau, pie, igm) of `problem`.
pub fn build(robot: &Robot, model: Model, problem: &Problem) -> Result<Built, String> {
    let method = match model {
        Model::Pau => Some(Method::Paul),
        Model::Pie => Some(Method::Pieper),
        _ => None,
    };
    let closed = match method {
        Some(m) => {
            let solved = match m {
                Method::Paul => inverse_geometric::paul::paul(problem),
                _ => inverse_geometric::pieper::pieper(problem),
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
        None => match inverse_geometric::automatic(problem) {
            Ok(inverse_geometric::Choice::ClosedForm(m)) => m,
            Ok(inverse_geometric::Choice::General(why)) => return Ok(Built::General(why)),
            Err(r) => return Err(refused(robot, None, problem.terminal, &r)),
        },
    };
    let with_loops =
        igm_loops::with_loop_joints(robot, problem, closed).map_err(|r| refused(robot, None, problem.terminal, &r))?;
    Ok(Built::ClosedForm(Box::new(with_loops)))
}

/// The inputs of `--values`: the symbol values (parameters, known joints) and the poses.
struct Inputs {
    /// The poses were given as a list (`"poses"`): one answer each.
    listed: bool,
    /// Every pose with the symbol values it is solved at (the file's, then the pose's own).
    poses: Vec<BTreeMap<String, f64>>,
}

/// Reads `--values`: a JSON object of symbol values (the parameters without a value, the known
/// joints) and either one pose ([`pose`]'s keys) or `"poses": [{…}, …]`, each pose an object of
/// pose keys (and values of its own for other symbols).
fn read_inputs(path: &Path) -> Result<Inputs, String> {
    let at = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| format!("{at}: {e}"))?;
    let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{at}: not JSON: {e}"))?;
    let object = json.as_object().ok_or_else(|| format!("{at}: expected an object {{\"PX\": 0.5, …}}"))?;
    let numbers = |object: &serde_json::Map<String, serde_json::Value>, at: &str| {
        object
            .iter()
            .filter(|(k, _)| k.as_str() != "poses")
            .map(|(k, v)| {
                v.as_f64()
                    .filter(|x| x.is_finite())
                    .map(|x| (k.clone(), x))
                    .ok_or_else(|| format!("{at}: `{k}` is not a finite number"))
            })
            .collect::<Result<BTreeMap<String, f64>, String>>()
    };
    let common = numbers(object, &at)?;
    let Some(list) = object.get("poses") else {
        return Ok(Inputs { listed: false, poses: vec![common] });
    };
    if let Some(k) = common.keys().find(|k| pose::is_pose_key(k)) {
        return Err(format!("{at}: `{k}` is outside `poses`: give every pose in the list"));
    }
    let list = list.as_array().ok_or_else(|| format!("{at}: `poses` is a list of poses [{{\"PX\": …}}, …]"))?;
    if list.is_empty() {
        return Err(format!("{at}: `poses` is empty"));
    }
    let poses = list
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let at = format!("{at}: poses[{k}]");
            let object = p.as_object().ok_or_else(|| format!("{at}: a pose is an object {{\"PX\": …}}"))?;
            let mut values = common.clone();
            values.extend(numbers(object, &at)?);
            Ok(values)
        })
        .collect::<Result<_, String>>()?;
    Ok(Inputs { listed: true, poses })
}

/// One solution as JSON: the joint variables in order, then `"free"` if it is a family.
struct SolutionJson<'a> {
    values: Vec<(&'a str, f64)>,
    free: Vec<&'a str>,
}

impl Serialize for SolutionJson<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.values.len() + usize::from(!self.free.is_empty())))?;
        for (name, v) in &self.values {
            map.serialize_entry(name, v)?;
        }
        if !self.free.is_empty() {
            map.serialize_entry("free", &self.free)?;
        }
        map.end()
    }
}

/// The answer for one pose.
#[derive(Serialize)]
struct PoseJson<'a> {
    solutions: Vec<SolutionJson<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    reason: Option<String>,
}

/// What `robotc eval` prints: the method, why it was chosen (`igm`), and the answer for one
/// pose or for each of `poses`.
#[derive(Serialize)]
struct AnswerJson<'a> {
    method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    why: Option<String>,
    #[serde(flatten)]
    answer: Answers<'a>,
}

#[derive(Serialize)]
#[serde(untagged)]
enum Answers<'a> {
    One(PoseJson<'a>),
    Each { poses: Vec<PoseJson<'a>> },
}

/// The solutions of one pose as JSON, the joint variables named `names`.
fn pose_json<'a>(names: &'a [String], answer: &Solutions) -> PoseJson<'a> {
    let solutions = answer
        .solutions
        .iter()
        .map(|s| SolutionJson {
            values: names.iter().map(String::as_str).zip(s.values.iter().copied()).collect(),
            free: s.free.iter().map(|&k| names[k].as_str()).collect(),
        })
        .collect();
    PoseJson { solutions, reason: answer.reason() }
}

/// The symbols `--values` may name for a model of `robot`: the robot's and the pose keys.
fn input_symbols(robot: &Robot) -> Vec<String> {
    let mut names = crate::values::robot_symbols(robot);
    names.extend(pose::ELEMENTS.iter().flatten().chain(&pose::EULER).map(|s| s.to_string()));
    names
}

/// `robotc eval --model pau|pie|igm|ragn`: every solution at each pose of `path`.
pub fn eval(robot: &Robot, model: Model, options: &Options, path: &Path, out: &Reporter) -> Result<String, String> {
    let inputs = read_inputs(path)?;
    let known = input_symbols(robot);
    for values in &inputs.poses {
        crate::values::warn_unknown(out, path, values, &robot.name, &known);
    }
    let problem = problem(robot, options)?;
    let at = |k: usize| {
        if inputs.listed { format!("{}: poses[{k}]", path.display()) } else { path.display().to_string() }
    };
    let (method, why, answers) = match model {
        Model::Ragn => (Method::General, None, general(robot, &problem, &inputs, &at)?),
        _ => match build(robot, model, &problem)? {
            Built::General(why) => (Method::General, Some(why), general(robot, &problem, &inputs, &at)?),
            Built::ClosedForm(closed) => {
                let names: Vec<String> = closed.unknowns.iter().map(|u| u.name.clone()).collect();
                let mut answers = Vec::new();
                for (k, values) in inputs.poses.iter().enumerate() {
                    answers.push((names.clone(), solve(&closed, values, &at(k))?));
                }
                let why = if model == Model::Igm { closed.notes.first().cloned() } else { None };
                (closed.method, why, answers)
            }
        },
    };
    let mut poses: Vec<PoseJson> = answers.iter().map(|(names, answer)| pose_json(names, answer)).collect();
    let answer = if inputs.listed { Answers::Each { poses } } else { Answers::One(poses.remove(0)) };
    let json = AnswerJson { method: method.name(), why, answer };
    Ok(serde_json::to_string_pretty(&json).expect("serializable"))
}

/// The values of a pose's symbols: the file's and the pose's own, and `SX … PZ`.
fn with_pose(values: &BTreeMap<String, f64>, at: &str) -> Result<BTreeMap<String, f64>, String> {
    let pose = pose::read(values, at)?;
    let mut all = values.clone();
    all.extend(pose::values(&pose).map(|(k, v)| (k.to_string(), v)));
    Ok(all)
}

/// Every solution of `model` at the pose and symbol values of `values` (read from `at`); the
/// symbols the model reads that have no value are named at once.
fn solve(model: &ClosedForm, values: &BTreeMap<String, f64>, at: &str) -> Result<Solutions, String> {
    let all = with_pose(values, at)?;
    let g = &model.graph;
    let missing = std::cell::RefCell::new(std::collections::BTreeSet::new());
    let answer = model.solve(&|s| {
        let info = g.symbol_info(s);
        all.get(&info.name).copied().or_else(|| {
            // a stand-in, so that the run goes on and meets every missing symbol
            info.value.is_none().then(|| {
                missing.borrow_mut().insert(info.name.clone());
                1.0
            })
        })
    });
    let missing = missing.into_inner();
    if let Some(first) = missing.first() {
        let names: Vec<&str> = missing.iter().map(String::as_str).collect();
        return Err(format!(
            "no value for {} symbol(s): {}; give them in {at} (`{{\"{first}\": 0.1, …}}`)",
            names.len(),
            names.join(", ")
        ));
    }
    answer.map_err(|e| format!("{at}: {e}"))
}

/// The numeric general method (`ragn`, 5.5.4) at every pose of `inputs`, the active joints off
/// the direct path of a closed-loop robot appended ([`igm_loops::loop_relations`]).
fn general(
    robot: &Robot,
    problem: &Problem,
    inputs: &Inputs,
    at: &dyn Fn(usize) -> String,
) -> Result<Vec<(Vec<String>, Solutions)>, String> {
    let most = inverse_geometric::general::MAX_POSES;
    if inputs.poses.len() > most {
        return Err(format!(
            "{} poses: the numeric general method takes at most {most} (5.5.4); split them into several runs",
            inputs.poses.len()
        ));
    }
    let relations =
        igm_loops::loop_relations(robot, problem).map_err(|r| refused(robot, None, problem.terminal, &r))?;
    let parameters = robotc_ir::param_values(&robot.params);
    let mut names: Vec<String> = problem.unknowns.iter().map(|u| u.name.clone()).collect();
    names.extend(relations.iter().map(|r| r.q.clone()));
    let mut out = Vec::new();
    // one pose at a time: each may give its own values to the other symbols
    for (k, values) in inputs.poses.iter().enumerate() {
        let all = with_pose(values, &at(k))?;
        let lookup = |name: &str| all.get(name).copied();
        let u0 = desired(problem, &all).map_err(|e| format!("{}: {e}", at(k)))?;
        let mut answer = inverse_geometric::general::solve_numeric(problem, &[u0], &lookup)
            .map_err(|r| refused(robot, Some(Method::General), problem.terminal, &r))?
            .remove(0);
        for solution in &mut answer.solutions {
            for r in &relations {
                let value = |s: &str| {
                    let joint = problem.unknowns.iter().position(|u| u.name == s).map(|j| solution.values[j]);
                    joint.or_else(|| all.get(s).copied()).or_else(|| parameters.get(s).copied())
                };
                let v = r
                    .expr
                    .eval(&value)
                    .ok_or_else(|| format!("{}: {} = {} is not numeric", at(k), r.q, r.expr.guide()))?;
                solution.values.push(if r.prismatic { v } else { inverse_geometric::solve::wrap(v) });
            }
        }
        out.push((names.clone(), answer));
    }
    Ok(out)
}

/// U0 = Z⁻¹ fTEd E⁻¹ (2.7) of `problem` at the pose `SX … PZ` and the symbol values of `values`:
/// the pose itself when Z and E are the identity, else the problem's preamble evaluated.
fn desired(problem: &Problem, values: &BTreeMap<String, f64>) -> Result<[[f64; 4]; 3], String> {
    use robotc_models::inverse_geometric::problem::POSE_INPUTS;
    let g = &problem.graph;
    let lookup = |s: robotc_symbolic::SymbolId| {
        let info = g.symbol_info(s);
        values.get(&info.name).copied().or(info.value)
    };
    if problem.preamble.is_empty() {
        return Ok(POSE_INPUTS.map(|row| row.map(|name| values[name])));
    }
    let roots: Vec<_> = problem.preamble.iter().map(|n| n.expr).collect();
    let v = robotc_symbolic::evaluate(g, &roots, &lookup).map_err(|e| e.to_string())?;
    Ok(std::array::from_fn(|r| std::array::from_fn(|s| v[r * 4 + s])))
}

/// What `robotc model` / `robotc build` write for an inverse geometric model.
pub struct Generated {
    /// `(file name, text)` pairs.
    pub files: Vec<(String, String)>,
    /// The operation count of the model.
    pub ops: robotc_symbolic::OpCount,
    /// Which method and why (`igm`), for standard error.
    pub note: Option<String>,
}

/// `robotc model --model pau|pie|igm --format F`: the closed form through the emitters of
/// `robotc_codegen::igm`.
pub fn generate(robot: &Robot, model: Model, options: &Options, format: Emit) -> Result<Generated, String> {
    if model == Model::Ragn {
        return Err("`ragn` is numeric: `robotc eval --model ragn --values V.json` gives the solutions at given \
                    poses (the symbolic general method is `--model rag`)"
            .to_string());
    }
    let problem = problem(robot, options)?;
    let general = |note: Option<String>| -> Result<Generated, String> {
        let listing = general_listing(robot, &problem, options)?;
        crate::model::refuse_non_finite(&listing)?;
        Ok(Generated { files: crate::model::emit(robot, Model::Rag, &listing, format), ops: listing.after, note })
    };
    if model == Model::Rag {
        return general(None);
    }
    let closed = match build(robot, model, &problem)? {
        Built::ClosedForm(m) => m,
        Built::General(why) => return general(Some(format!("{why}: the symbolic general method (`rag`)"))),
    };
    let note = (model == Model::Igm).then(|| closed.notes.first().cloned()).flatten();
    let program = program(&closed);
    let format = code_format(format)?;
    let ops = robotc_symbolic::count_ops_tree(&closed.graph, &program.expressions());
    Ok(Generated { files: igm_code::files(&program, format), ops, note })
}

/// The symbolic general method (`rag`) of `problem` up to `options.stop` (default (A1-13)).
fn general_listing(robot: &Robot, problem: &Problem, options: &Options) -> Result<ModelListing, String> {
    use inverse_geometric::general::Stop;
    let stop = options.stop.as_deref().map(Stop::parse).transpose()?.unwrap_or(Stop::A13);
    inverse_geometric::general::general_listing(problem, stop, &ModelOptions::default())
        .map_err(|r| refused(robot, Some(Method::General), problem.terminal, &r))
}

/// `robotc eval --model rag`: the outputs of the symbolic general method at `--values` (the
/// pose given as for the other models, [`pose`]), as `robotc eval` prints any listing; with
/// `--stop 15`, the characteristic polynomial of (A1-15) or (A1-18) at that pose
/// ([`inverse_geometric::general::characteristic`]: its coefficients in x1, the spurious
/// factors split off, the values of the first variable).
pub fn eval_listing(robot: &Robot, options: &Options, path: &Path, out: &Reporter) -> Result<String, String> {
    use inverse_geometric::general::Stop;
    let inputs = read_inputs(path)?;
    if inputs.listed {
        return Err(format!("{}: `rag` is evaluated at one pose (`poses` is for `ragn`)", path.display()));
    }
    let values = with_pose(&inputs.poses[0], &path.display().to_string())?;
    let problem = problem(robot, options)?;
    crate::values::warn_unknown(out, path, &inputs.poses[0], &robot.name, &input_symbols(robot));
    if options.stop.as_deref().map(Stop::parse).transpose()? == Some(Stop::A15) {
        let u0 = desired(&problem, &values).map_err(|e| format!("{}: {e}", path.display()))?;
        let lookup = |name: &str| values.get(name).copied();
        let c = inverse_geometric::general::characteristic(&problem, &u0, &lookup)
            .map_err(|r| refused(robot, Some(Method::General), problem.terminal, &r))?;
        let x = if c.prismatic { c.variable.clone() } else { format!("tan({}/2)", c.variable) };
        let json = serde_json::json!({
            "method": Method::General.name(),
            "system": c.system,
            "starting": c.starting,
            "x": x,
            "determinant": c.determinant,
            "at_infinity": c.at_infinity,
            "spurious": format!("(1 + x^2)^{}", c.spurious),
            "eliminated": c.eliminated,
            "factor": c.factor,
            "degree": c.degree(),
            "roots": c.roots,
            "values": { c.variable.as_str(): c.values },
        });
        return Ok(serde_json::to_string_pretty(&json).expect("serializable"));
    }
    let listing = general_listing(robot, &problem, options)?;
    let (outputs, _) = crate::model::evaluate(&listing, &values, path)?;
    Ok(serde_json::to_string_pretty(&outputs).expect("serializable"))
}

/// The emitter format of `--format`.
fn code_format(format: Emit) -> Result<igm_code::Format, String> {
    use igm_code::Format as F;
    Ok(match format {
        Emit::Listing => F::Listing,
        Emit::C => F::C,
        Emit::Rust => F::Rust,
        Emit::RustNoStd => F::RustNoStd,
        Emit::Python => F::Python,
        Emit::Matlab => F::Matlab,
        Emit::Fortran => F::Fortran,
        Emit::Julia => F::Julia,
        Emit::Json => F::Json,
        Emit::Numpy => {
            return Err("--format numpy evaluates arrays of inputs; an inverse geometric model branches per \
                        pose: use --format python"
                .to_string());
        }
        Emit::RustController | Emit::RustControllerNoStd | Emit::CController | Emit::PythonController => {
            return Err("the controller formats are for the control laws".to_string());
        }
    })
}

/// The closed form as the emitters' [`igm_code::Program`], field by field.
pub fn program(cf: &ClosedForm) -> igm_code::Program<'_> {
    let named = |n: &inverse_geometric::Named| igm_code::Named { name: n.name.clone(), symbol: n.symbol, expr: n.expr };
    let step = |s: &inverse_geometric::Step| igm_code::Step {
        solves: s.solves.clone(),
        equation: match s.equation {
            EquationType::Paul(k) => igm_code::Equation::Paul(k),
            EquationType::Pieper(k) => igm_code::Equation::Pieper(k),
            EquationType::Loop => igm_code::Equation::Loop,
        },
        source: s.source.clone(),
        equations: s.equations.clone(),
        intermediates: s.intermediates.iter().map(named).collect(),
        guards: s.guards.iter().map(|g| igm_code::Guard { symbol: g.symbol, text: g.text.clone() }).collect(),
        free: s.free.as_ref().map(|f| igm_code::Free {
            zero: f.zero.clone(),
            unknown: f.unknown,
            text: f.text.clone(),
        }),
        solve: match &s.solve {
            StepSolve::Branches(bs) => igm_code::Solve::Branches(
                bs.iter()
                    .map(|b| igm_code::Branch {
                        label: b.label.clone(),
                        nonzero: b.nonzero.clone(),
                        values: b.values.clone(),
                    })
                    .collect(),
            ),
            StepSolve::Roots(r) => igm_code::Solve::Roots(igm_code::Roots {
                coefficients: r.coefficients.clone(),
                root: r.root,
                half_angle: r.half_angle,
                values: r.values.clone(),
                nonzero: r.nonzero.clone(),
            }),
        },
    };
    igm_code::Program {
        model: cf.method.id().to_string(),
        robot: cf.robot.clone(),
        graph: &cf.graph,
        unknowns: cf
            .unknowns
            .iter()
            .map(|u| igm_code::Unknown { name: u.name.clone(), symbol: u.symbol, prismatic: u.prismatic })
            .collect(),
        preamble: cf.preamble.iter().map(named).collect(),
        steps: cf.steps.iter().map(step).collect(),
        notes: cf.notes.clone(),
    }
}
