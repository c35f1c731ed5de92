//! Code generators: an optimized listing of [`robotc_symbolic`] (intermediates, then outputs)
//! as source code.
//!
//! A [`Listing`] gathers what every emitter needs: the model and robot names, the graph, the
//! assignments of [`robotc_symbolic::Optimized`], the inputs (every symbol the assignments use
//! that is not one of their intermediates, in symbol-table order) and the operation counts.
//! Each module turns it into one language:
//!
//! | module      | output                                                                   |
//! |-------------|--------------------------------------------------------------------------|
//! | [`listing`] | SYMORO+'s customized text form (`S1=sin(th1)`, then the operation count) |
//! | [`c`]       | a C99 header and source: input/output structs, plus an array wrapper     |
//! | [`rust`]    | a Rust module: `Inputs`/`Outputs` structs, a function, an array wrapper  |
//! | [`python`]  | a `math` module, or a `numpy`-vectorised one                             |
//! | [`matlab`]  | an Octave-compatible function file (element-wise operators)              |
//! | [`fortran`] | a Fortran 90 module with one subroutine (`real(8)`, `intent(in/out)`)    |
//! | [`julia`]   | a Julia function returning a `NamedTuple`                                |
//! | [`json`]    | the outputs and intermediates as expression trees                        |
//! | [`controller`] | a control law as a typed Rust module, C header and source, or Python module: `Params`, `Gains`, `State`, `Reference`, `Controller::torque` |
//!
//! # The solve epilogue
//!
//! A listing may end with a numeric linear solve ([`Listing::solve`], a
//! [`robotc_symbolic::LinearSolve`]): A·X = B (or −B) where A and B are variables the
//! assignments compute. The assignments after the intermediates are then the solve's inputs
//! (local variables of the generated code), and the outputs are the entries of X. Every emitter
//! prints the solve after the assignments: C, Rust, Python (`math`) and Fortran with a small
//! LU-with-partial-pivoting or Cholesky routine of their own (plain loops over local arrays, no
//! allocation); numpy `numpy.linalg.solve` / `cholesky` over the batch shape of the inputs;
//! MATLAB/Octave `A \ B` / `chol`; Julia `A \ B` / `cholesky`; the text listing and JSON state
//! it. A singular (or, for Cholesky, not positive definite) matrix, by the one rule of
//! [`robotc_symbolic::solve::SINGULARITY_RULE`] (a pivot not above n·ε·‖A‖∞), is reported: C
//! returns 1, Rust an `Err(SolveError)`, Python, Fortran (`info`), MATLAB and Julia raise or set
//! an error.
//!
//! A solve may also be in the middle of the listing ([`robotc_symbolic::LinearSolve::then`]):
//! after it come intermediates and the outputs, which read X through the symbols of its entries'
//! names. Every emitter (and the [`controller`] modules) then binds the entries of X that these
//! assignments read to local variables (C `const double`, Rust `let`, …) after the solve, and
//! prints the rest as it prints a listing without a solve.
//!
//! # Division checks
//!
//! A listing that divides by a non-constant expression (`ddm`'s `1/Hj`, a symbolic inverse's
//! `1/det`; `divisions`) is checked as the evaluator checks it
//! (`robotc_models::listing::singular_denominator`, the 1×1 case of
//! [`robotc_symbolic::solve::SINGULARITY_RULE`]): before the first assignment that divides by a
//! denominator d, every emitter but the text listing and JSON tests `|d| > t·ε·Σ|tᵢ|`
//! (`regular_denominator`), and the functions report a status as with a solve
//! ([`Listing::has_status`]): C returns 1 (outputs NaN), Rust `Err(SolveError)`, Python raises
//! `ZeroDivisionError`, MATLAB `robotc:division`, Fortran sets `info`, Julia raises. A listing
//! that neither solves nor divides keeps its plain signature.
//!
//! # Conventions shared by the emitters
//!
//! - **Deterministic**: no dates, no hash-map order; the same listing gives the same text.
//! - **Identifiers**: names are kept when they are valid identifiers of the target language;
//!   otherwise characters outside `[A-Za-z0-9_]` become `_`, a leading digit gets a `v`
//!   prefix, and keywords, the target's function names and names already taken (in Fortran
//!   regardless of case) get a `_` then a number appended. Every generated file lists the
//!   original names with their identifiers, kinds and indices in a comment block.
//! - **Constants** are `f64` literals with a `.0` or exponent (never integer division):
//!   `p/q` is printed `p.0/q.0`, which is the same correctly rounded value that
//!   [`robotc_symbolic::evaluate`] uses; a coefficient is that constant in parentheses,
//!   `(5173.0/100000.0)*x`, which compilers fold (a power-of-two denominator divides:
//!   `x/2.0`, exact); π is the literal `3.141592653589793`.
//! - **Integer powers** `x^k`: languages with an integer power operator use it (`x**k`,
//!   `x.^k`, `x^k`, Rust `f64::powi`). In C and `no_std` Rust, `x^2` and `x^3` of a plain
//!   variable become `(x*x)`, `(x*x*x)`; other powers call `pow(x, k.0)` (`libm::pow`; C has
//!   no integer power, and
//!   repeating a non-trivial base would compute it twice). Negative powers are divisions:
//!   `a*b/(c*d^2)`, `1.0/x`.
//! - **`sign`** follows `robotc_symbolic::sign_f64`: 1, −1, and 0 for ±0 (NaN stays NaN). C,
//!   Rust, Python (`math`) and Fortran get a small helper (emitted only when used); numpy,
//!   MATLAB and Julia's own `sign` already behave so.
//! - **`atan2(y, x)`** keeps the graph's argument order (Julia: `atan(y, x)`, numpy:
//!   `arctan2`).

#![warn(missing_docs)]

pub mod c;
pub mod controller;
mod defaults;
mod expr;
pub mod fortran;
pub mod header;
pub mod igm;
pub mod json;
pub mod julia;
pub mod listing;
pub mod matlab;
mod names;
pub mod python;
pub mod rust;

use std::collections::{HashMap, HashSet};

use robotc_symbolic::{Assignment, ExprId, Graph, LinearSolve, Node, OpCount, Optimized, SymbolId, SymbolKind};

/// An input of a listing: a symbol the assignments use that is not one of its intermediates.
#[derive(Clone, Debug, PartialEq)]
pub struct Input {
    /// The symbol in the graph's table.
    pub symbol: SymbolId,
    /// Its name.
    pub name: String,
    /// Its kind.
    pub kind: SymbolKind,
    /// Its default: the symbol's numeric value in the graph (the spec's `param X = …`), if it
    /// has a finite one: the one place the emitters read the defaults of the generated code from.
    pub value: Option<f64>,
}

/// An optimized model ready to be emitted.
#[derive(Clone, Debug)]
pub struct Listing<'g> {
    /// The model (`fgm`, `dyn`, …).
    pub model: String,
    /// The robot.
    pub robot: String,
    /// The graph the assignments live in.
    pub graph: &'g Graph,
    /// Intermediates (in dependency order), then outputs.
    pub assignments: Vec<Assignment>,
    /// The number of leading assignments that are intermediates.
    pub intermediates: usize,
    /// The inputs, in symbol-table order.
    pub inputs: Vec<Input>,
    /// The output names, in order: those of `assignments[intermediates..]`, or with a
    /// [`solve`](Listing::solve), the entries of X (row-major).
    pub outputs: Vec<String>,
    /// The naive cost (outputs as independent trees).
    pub before: OpCount,
    /// The cost of the assignments.
    pub after: OpCount,
    /// A numeric linear solve after the assignments that compute its A and B
    /// ([`Listing::with_solve`]); its X are the outputs, or with
    /// [`then`](LinearSolve::then), what the last assignments read.
    pub solve: Option<LinearSolve>,
    /// The robot's joints in frame order ([`Listing::with_joints`]): the arrays of a
    /// [`controller`] module's `State`. Empty: the controller emitters take the joints the
    /// inputs name.
    pub joints: Vec<controller::Joint>,
}

impl<'g> Listing<'g> {
    /// The listing of `optimized` (built from `graph`) for model `model` of robot `robot`.
    pub fn new(model: &str, robot: &str, graph: &'g Graph, optimized: &Optimized) -> Listing<'g> {
        let assignments = optimized.assignments.clone();
        let intermediates = optimized.intermediates;
        let own: Vec<SymbolId> = assignments[..intermediates].iter().filter_map(|a| a.symbol).collect();
        let inputs = find_inputs(graph, &assignments, &own);
        let outputs = assignments[intermediates..].iter().map(|a| a.name.clone()).collect();
        Listing {
            model: model.to_owned(),
            robot: robot.to_owned(),
            graph,
            assignments,
            intermediates,
            inputs,
            outputs,
            before: optimized.before,
            after: optimized.after,
            solve: None,
            joints: Vec::new(),
        }
    }

    /// The listing with the robot's joints (for the [`controller`] emitters).
    pub fn with_joints(mut self, joints: Vec<controller::Joint>) -> Listing<'g> {
        self.joints = joints;
        self
    }

    /// The listing with the numeric linear solve `solve` (none: unchanged). The assignments
    /// after the intermediates become the solve's inputs, the entries of X the outputs; with
    /// [`then`](LinearSolve::then), the last assignments of the listing follow the solve (its
    /// intermediates, then the outputs), and X's symbols are not inputs.
    ///
    /// # Panics
    ///
    /// If the solve is malformed ([`LinearSolve::check`]), reads a name no assignment before it
    /// assigns, or its `then` does not name the listing's last assignments.
    pub fn with_solve(mut self, solve: Option<LinearSolve>) -> Listing<'g> {
        let Some(solve) = solve else { return self };
        if let Err(e) = solve.check() {
            panic!("{e}");
        }
        let split = self.assignments.len().checked_sub(solve.after()).filter(|&k| k >= self.intermediates);
        let split = split.expect("the assignments after the solve follow the intermediates");
        for name in solve.inputs() {
            assert!(
                self.assignments[..split].iter().any(|a| a.name == name),
                "the linear solve reads `{name}`, which the listing does not assign before it"
            );
        }
        if let Some(then) = &solve.then {
            let last: Vec<&str> = self.assignments[self.assignments.len() - then.outputs.len()..]
                .iter()
                .map(|a| a.name.as_str())
                .collect();
            assert_eq!(last, then.outputs, "the outputs after the solve are the listing's last assignments");
            let mut own: Vec<SymbolId> = self.assignments.iter().filter_map(|a| a.symbol).collect();
            own.extend(solve.results().iter().filter_map(|x| self.graph.symbol_by_name(x)));
            self.inputs = find_inputs(self.graph, &self.assignments, &own);
        }
        self.outputs = solve.outputs();
        self.solve = Some(solve);
        self
    }

    /// The intermediate assignments.
    pub fn intermediate_assignments(&self) -> &[Assignment] {
        &self.assignments[..self.intermediates]
    }

    /// The assignments after the intermediates: the outputs, or with a solve, its inputs.
    pub fn output_assignments(&self) -> &[Assignment] {
        &self.assignments[self.intermediates..self.assignments.len() - self.after_solve()]
    }

    /// The number of assignments after the solve ([`LinearSolve::then`]; 0 without).
    fn after_solve(&self) -> usize {
        self.solve.as_ref().map_or(0, LinearSolve::after)
    }

    /// The intermediates after a solve in the middle ([`LinearSolve::then`]; empty without).
    pub fn then_intermediate_assignments(&self) -> &[Assignment] {
        let n = self.assignments.len();
        let outputs = self.solve.as_ref().and_then(|s| s.then.as_ref()).map_or(0, |t| t.outputs.len());
        &self.assignments[n - self.after_solve()..n - outputs]
    }

    /// The outputs after a solve in the middle ([`LinearSolve::then`]; empty without).
    pub fn then_output_assignments(&self) -> &[Assignment] {
        let n = self.assignments.len();
        let outputs = self.solve.as_ref().and_then(|s| s.then.as_ref()).map_or(0, |t| t.outputs.len());
        &self.assignments[n - outputs..]
    }

    /// Whether the solve is in the middle of the listing ([`LinearSolve::then`]).
    pub fn solve_continues(&self) -> bool {
        self.solve.as_ref().is_some_and(|s| s.then.is_some())
    }

    /// Whether the generated functions report a status (C `int`, Rust `Result`, Fortran `info`;
    /// Python, MATLAB and Julia raise): the listing has a solve, or divides by a non-constant
    /// denominator (`divisions`), which they check by the evaluator's rule.
    pub fn has_status(&self) -> bool {
        self.solve.is_some() || !divisions(self).is_empty()
    }

    /// Whether some assignment uses `sign`.
    pub(crate) fn uses_sign(&self) -> bool {
        let mut seen = vec![false; self.graph.len()];
        let mut stack: Vec<ExprId> = self.assignments.iter().map(|a| a.expr).collect();
        while let Some(e) = stack.pop() {
            if std::mem::replace(&mut seen[e.index()], true) {
                continue;
            }
            if matches!(self.graph.node(e), Node::Sign(_)) {
                return true;
            }
            stack.extend(self.graph.children(e));
        }
        false
    }

    /// `robot_model` as an identifier base (sanitised).
    pub(crate) fn base_name(&self) -> String {
        let raw = if self.robot.is_empty() { self.model.clone() } else { format!("{}_{}", self.robot, self.model) };
        names::sanitize(&raw)
    }
}

/// The symbols the assignments read, by symbol index.
pub(crate) fn symbols_read(graph: &Graph, assignments: &[Assignment]) -> Vec<SymbolId> {
    let mut seen = vec![false; graph.len()];
    let mut found: Vec<SymbolId> = Vec::new();
    let mut stack: Vec<ExprId> = assignments.iter().map(|a| a.expr).collect();
    while let Some(e) = stack.pop() {
        if std::mem::replace(&mut seen[e.index()], true) {
            continue;
        }
        if let Node::Sym(s) = graph.node(e) {
            if !found.contains(s) {
                found.push(*s);
            }
        } else {
            stack.extend(graph.children(e));
        }
    }
    found.sort();
    found
}

/// The symbols the assignments use that are not `own` (their intermediates), by symbol index.
fn find_inputs(graph: &Graph, assignments: &[Assignment], own: &[SymbolId]) -> Vec<Input> {
    symbols_read(graph, assignments)
        .into_iter()
        .filter(|s| !own.contains(s))
        .map(|s| {
            let info = graph.symbol_info(s);
            Input { symbol: s, name: info.name.clone(), kind: info.kind, value: info.value.filter(|x| x.is_finite()) }
        })
        .collect()
}

/// The assignments after a solve in the middle with their identifiers: its intermediates, then
/// the outputs (empty without such a solve).
pub(crate) fn then_assignments<'a>(l: &'a Listing<'_>, names: &'a names::Names) -> Vec<(&'a str, &'a Assignment)> {
    let ids = names.after.iter().chain(if l.solve_continues() { &names.outputs[..] } else { &[] });
    ids.map(String::as_str).zip(l.then_intermediate_assignments().iter().chain(l.then_output_assignments())).collect()
}

/// ε, the f64 machine epsilon of the singularity rule
/// ([`robotc_symbolic::solve::SINGULARITY_RULE`]), as a C and Python literal.
pub(crate) fn epsilon_literal() -> String {
    format!("{:e}", f64::EPSILON)
}

/// The solve of a listing as the expressions an emitter puts into its arrays.
pub(crate) struct SolveCode {
    /// n, m.
    pub n: usize,
    pub m: usize,
    /// A's entries (identifiers), row-major.
    pub a: Vec<Vec<String>>,
    /// The right-hand side's entries, sign included (`-WA11`, `1.0`, `0.0`), row-major.
    pub b: Vec<Vec<String>>,
    /// The method.
    pub method: robotc_symbolic::SolveMethod,
}

/// The arrays of `l`'s solve under the identifiers `names`, `one` and `zero` being the
/// target's literals for 1 and 0.
pub(crate) fn solve_code(l: &Listing<'_>, names: &names::Names, one: &str, zero: &str) -> Option<SolveCode> {
    let s = l.solve.as_ref()?;
    let (n, m) = (s.n(), s.m());
    let sign = if s.negate { "-" } else { "" };
    let b = match names.solve_b(s) {
        Some(b) => b.iter().map(|r| r.iter().map(|id| format!("{sign}{id}")).collect()).collect(),
        None => (0..n)
            .map(|i| (0..n).map(|j| if i == j { format!("{sign}{one}") } else { zero.to_owned() }).collect())
            .collect(),
    };
    Some(SolveCode { n, m, a: names.solve_a(s), b, method: s.method })
}

/// A human name for the conventional [`SymbolKind`]s (`kind 42` otherwise).
pub fn kind_name(kind: SymbolKind) -> String {
    match kind {
        SymbolKind::GENERIC => "generic".into(),
        SymbolKind::JOINT_VAR => "joint variable".into(),
        SymbolKind::VELOCITY => "velocity".into(),
        SymbolKind::ACCELERATION => "acceleration".into(),
        SymbolKind::CONSTANT => "constant".into(),
        SymbolKind::INERTIAL => "inertial parameter".into(),
        SymbolKind::GRAVITY => "gravity".into(),
        SymbolKind::BASE_MOTION => "base motion".into(),
        SymbolKind::WRENCH => "external wrench".into(),
        SymbolKind::INTERMEDIATE => "intermediate".into(),
        SymbolKind(k) => format!("kind {k}"),
    }
}

/// The comment lines every emitter puts in front: model, robot, inputs (index, name,
/// identifier, kind), outputs (index, name, identifier) and operation counts. `ids` gives the
/// identifier of an input (by position) and of an output (by position).
pub(crate) fn describe(
    l: &Listing<'_>,
    input_id: &dyn Fn(usize) -> String,
    output_id: &dyn Fn(usize) -> String,
) -> Vec<String> {
    let mut v = vec![
        format!("Model {} of robot {}, generated by robotc (do not edit).", l.model, l.robot),
        format!("Inputs ({}):", l.inputs.len()),
    ];
    for (i, inp) in l.inputs.iter().enumerate() {
        let id = input_id(i);
        let alias = if id == inp.name { String::new() } else { format!(" (as {id})") };
        v.push(format!("  [{i}] {}{alias}: {}{}", inp.name, kind_name(inp.kind), defaults::note(inp)));
    }
    v.push(format!("Outputs ({}):", l.outputs.len()));
    for (i, name) in l.outputs.iter().enumerate() {
        let id = output_id(i);
        let alias = if id == *name { String::new() } else { format!(" (as {id})") };
        v.push(format!("  [{i}] {name}{alias}"));
    }
    v.push(format!("Before optimization: {}", l.before.to_string().replace('\n', "; ")));
    v.push(format!("After optimization:  {}", l.after.to_string().replace('\n', "; ")));
    if let Some(s) = &l.solve {
        v.push(format!(
            "Then {}: {} by {}.",
            s.summary().trim_start_matches("plus "),
            s.equation(),
            s.method.describe()
        ));
    }
    v
}

/// One generated source file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Source {
    /// The suggested file name (`rx90_fgm.m`; MATLAB requires it to match the function).
    pub file_name: String,
    /// The entry point (function or subroutine) the file defines.
    pub function: String,
    /// The text.
    pub text: String,
}

/// The output formats of the emitters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// SYMORO+'s customized text form ([`listing`]).
    Listing,
    /// A C99 header and source ([`c`]).
    C,
    /// A Rust module on `std` ([`rust`]).
    Rust,
    /// A Rust module for `#![no_std]` crates, math through `libm` ([`rust::RustMath::Libm`]).
    RustNoStd,
    /// Python on `math` ([`python::emit`]).
    Python,
    /// Python on numpy arrays ([`python::emit_numpy`]).
    Numpy,
    /// A MATLAB/Octave function file ([`matlab`]).
    Matlab,
    /// A Fortran 90 module ([`fortran`]).
    Fortran,
    /// A Julia function ([`julia`]).
    Julia,
    /// Expression trees for tools ([`json`]).
    Json,
    /// A control law as a typed Rust module on `std` ([`controller::emit_rust`]).
    RustController,
    /// The same for `#![no_std]` crates, math through `libm`.
    RustControllerNoStd,
    /// A control law as a typed C header and source ([`controller::emit_c`]).
    CController,
    /// A control law as a typed Python module ([`controller::emit_python`]).
    PythonController,
}

impl Format {
    /// Whether the format is one of the controller modules ([`controller`]), which only a
    /// control law (no linear solve) can be emitted in.
    pub fn is_controller(self) -> bool {
        matches!(
            self,
            Format::RustController | Format::RustControllerNoStd | Format::CController | Format::PythonController
        )
    }
}

/// The files of a listing in `format`, `(file name, text)`: the emitters' own file names, and
/// `{robot}_{model}.{model}` (lower-case robot) for the listing, `.json` for JSON.
pub fn files(l: &Listing<'_>, format: Format) -> Vec<(String, String)> {
    let base = format!("{}_{}", l.robot.to_lowercase(), l.model);
    let one = |s: Source| vec![(s.file_name, s.text)];
    match format {
        Format::Listing => vec![(format!("{base}.{}", l.model), listing::emit(l))],
        Format::Json => vec![(format!("{base}.json"), json::emit(l))],
        Format::C => {
            let c = c::emit(l);
            vec![(c.header_name, c.header), (c.source_name, c.source)]
        }
        Format::Rust => one(rust::emit(l)),
        Format::RustNoStd => one(rust::emit_with(l, rust::RustMath::Libm)),
        Format::Python => one(python::emit(l)),
        Format::Numpy => one(python::emit_numpy(l)),
        Format::Matlab => one(matlab::emit(l)),
        Format::Fortran => one(fortran::emit(l)),
        Format::Julia => one(julia::emit(l)),
        Format::RustController => one(controller::emit_rust(l, rust::RustMath::Std)),
        Format::RustControllerNoStd => one(controller::emit_rust(l, rust::RustMath::Libm)),
        Format::CController => {
            let c = controller::emit_c(l);
            vec![(c.header_name, c.header), (c.source_name, c.source)]
        }
        Format::PythonController => one(controller::emit_python(l)),
    }
}

/// A division of an assignment by a non-constant denominator (`1/H2`, `x/det`): the generated
/// code checks it with the evaluator's rule (`robotc_models::listing::singular_denominator`, the
/// 1×1 case of [`robotc_symbolic::solve::SINGULARITY_RULE`]) before the assignment.
pub(crate) struct Division {
    /// The denominator.
    pub denominator: ExprId,
    /// Its number of terms (1 when it is not a sum).
    pub terms: usize,
}

/// The divisions of `l`'s assignments by a non-constant denominator, by assignment expression:
/// each denominator under the first assignment that divides by it (the generated locals are
/// constant, so one check covers the later ones), in node order.
pub(crate) fn divisions(l: &Listing<'_>) -> HashMap<ExprId, Vec<Division>> {
    let g = l.graph;
    let mut seen = vec![false; g.len()];
    let mut checked: HashSet<ExprId> = HashSet::new();
    let mut plan: HashMap<ExprId, Vec<Division>> = HashMap::new();
    for a in &l.assignments {
        let mut found: Vec<ExprId> = Vec::new();
        let mut stack = vec![a.expr];
        while let Some(e) = stack.pop() {
            if std::mem::replace(&mut seen[e.index()], true) {
                continue;
            }
            if let Node::Pow(b, k) = g.node(e)
                && *k < 0
                && reads_a_symbol(g, *b)
                && checked.insert(*b)
            {
                found.push(*b);
            }
            stack.extend(g.children(e));
        }
        found.sort();
        let found = found
            .into_iter()
            .map(|d| Division { denominator: d, terms: if let Node::Add(ts) = g.node(d) { ts.len() } else { 1 } });
        plan.entry(a.expr).or_default().extend(found);
    }
    plan.retain(|_, v| !v.is_empty());
    plan
}

/// Whether `e` reads a symbol (is not a constant).
fn reads_a_symbol(g: &Graph, e: ExprId) -> bool {
    matches!(g.node(e), Node::Sym(_)) || g.children(e).into_iter().any(|c| reads_a_symbol(g, c))
}

/// How a language writes the test of `regular_denominator`.
pub(crate) struct CheckSyntax<'a> {
    /// The absolute value (`fabs`, `abs`, `np.abs`, `robotc_abs`).
    pub abs: &'a str,
    /// The product operator (`*`; MATLAB's element-wise ` .* `).
    pub times: &'a str,
    /// ε (a literal, or Fortran's `epsilon(1.0d0)`).
    pub epsilon: &'a str,
    /// What makes the number of terms a floating-point literal (`.0`, Fortran's `.0d0`).
    pub float: &'a str,
}

impl CheckSyntax<'_> {
    /// C, Rust (`abs` = `robotc_abs`), Python (`abs`, numpy `np.abs`) and Julia: `*` and ε's
    /// literal ([`epsilon_literal`]).
    pub(crate) fn plain<'a>(abs: &'a str, epsilon: &'a str) -> CheckSyntax<'a> {
        CheckSyntax { abs, times: "*", epsilon, float: ".0" }
    }
}

/// The test that `d` is regular, `ABS(d) > t*ε*Σ|tᵢ|`, in a language whose expressions
/// `print` gives, written by `syntax`: the negation of the evaluator's `singular_denominator`
/// (NaN fails it). The magnitude Σ|tᵢ| is the evaluator's: a sum, the sum of its terms'
/// magnitudes; a product, their product; a positive power, the power of the base's; anything
/// else (a symbol, a function, a quotient), its absolute value.
pub(crate) fn regular_denominator(
    g: &Graph,
    d: &Division,
    print: &dyn Fn(ExprId) -> String,
    syntax: &CheckSyntax<'_>,
) -> String {
    fn magnitude(g: &Graph, e: ExprId, print: &dyn Fn(ExprId) -> String, syntax: &CheckSyntax<'_>) -> String {
        let join = |fs: Vec<String>, op: &str| format!("({})", fs.join(op));
        match g.node(e) {
            Node::Add(ts) => join(ts.iter().map(|&t| magnitude(g, t, print, syntax)).collect(), " + "),
            Node::Mul(fs) => join(fs.iter().map(|&f| magnitude(g, f, print, syntax)).collect(), syntax.times),
            Node::Pow(b, k) if *k > 0 => join(vec![magnitude(g, *b, print, syntax); *k as usize], syntax.times),
            _ => format!("{}({})", syntax.abs, print(e)),
        }
    }
    let times = syntax.times;
    format!(
        "{}({}) > {}{}{times}{}{times}{}",
        syntax.abs,
        print(d.denominator),
        d.terms,
        syntax.float,
        syntax.epsilon,
        magnitude(g, d.denominator, print, syntax)
    )
}
