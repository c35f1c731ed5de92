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

use robotc_codegen::igm as igm_code;
use robotc_generate::igm::{Built, refused};
use robotc_ir::Robot;
use robotc_models::inverse_geometric::{
    self, ClosedForm, Elements, Method, Problem, Request, Solutions, loops as igm_loops,
};
use robotc_models::{ModelListing, ModelOptions};
use serde::Serialize;
use serde::ser::SerializeMap;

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

/// Builds `model` (pau, pie, igm) of `problem` ([`robotc_generate::igm::build`]).
pub fn build(robot: &Robot, model: Model, problem: &Problem) -> Result<Built, String> {
    let method = match model {
        Model::Pau => Some(Method::Paul),
        Model::Pie => Some(Method::Pieper),
        _ => None,
    };
    robotc_generate::igm::build(robot, method, problem)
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
/// the direct path of a closed-loop robot appended ([`igm_loops::extend_solutions`]).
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
    let loops = igm_loops::loop_model(robot, problem, &problem.graph)
        .map_err(|r| refused(robot, None, problem.terminal, &r))?;
    let mut names: Vec<String> = problem.unknowns.iter().map(|u| u.name.clone()).collect();
    if let Some(lm) = &loops {
        names.extend(lm.unknowns.iter().map(|u| u.name.clone()));
    }
    let mut out = Vec::new();
    // one pose at a time: each may give its own values to the other symbols
    for (k, values) in inputs.poses.iter().enumerate() {
        let all = with_pose(values, &at(k))?;
        let lookup = |name: &str| all.get(name).copied();
        let u0 = desired(problem, &all).map_err(|e| format!("{}: {e}", at(k)))?;
        let mut answer = inverse_geometric::general::solve_numeric(problem, &[u0], &lookup)
            .map_err(|r| refused(robot, Some(Method::General), problem.terminal, &r))?
            .remove(0);
        if let Some(lm) = &loops {
            let symbol = |s: robotc_symbolic::SymbolId| {
                let info = lm.graph.symbol_info(s);
                all.get(&info.name).copied().or(info.value)
            };
            answer = igm_loops::extend_solutions(lm, &problem.unknowns, answer, &symbol)
                .map_err(|e| format!("{}: the loops: {e}", at(k)))?;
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
    // the files are named after the model asked for (`RX90_igm.c`): the method is in their header
    let general = |note: Option<String>| -> Result<Generated, String> {
        let listing = general_listing(robot, &problem, options)?;
        crate::model::refuse_non_finite(&listing)?;
        Ok(Generated { files: crate::model::emit(robot, model, &listing, format), ops: listing.after, note })
    };
    if model == Model::Rag {
        return general(None);
    }
    let closed = match build(robot, model, &problem)? {
        Built::ClosedForm(m) => m,
        Built::General(why) => return general(Some(format!("{why}: the symbolic general method (`rag`)"))),
    };
    let note = (model == Model::Igm).then(|| closed.notes.first().cloned()).flatten();
    let emitted = robotc_generate::igm::emit(&closed, model.extension(), &[code_format(format)?]);
    Ok(Generated { files: emitted.files, ops: emitted.ops, note })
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
        Emit::Numpy => F::Numpy,
        Emit::RustController | Emit::RustControllerNoStd | Emit::CController | Emit::PythonController => {
            return Err("the controller formats are for the control laws".to_string());
        }
    })
}
