//! The closed-form inverse geometric models (Paul's method `pau`, Pieper's `pie`; the SYMORO+
//! user guide, 2.3.3–2.3.6, 5.5.3, 5.5.6) as a listing and as code that returns every solution.
//!
//! A [`Program`] is plain data that mirrors `robotc_models::inverse_geometric::ClosedForm`
//! (this crate does not depend on the models): the unknowns, a preamble, then the steps, each
//! with its intermediates, guards, degenerate case and branches or polynomial roots. The CLI
//! converts a `ClosedForm` field by field.
//!
//! | module      | output                                                                    |
//! |-------------|---------------------------------------------------------------------------|
//! | [`listing`] | the `.pau` / `.pie` text: per step its equation type, source, conditions, branches; the operation count |
//! | [`c`]       | a C99 header and source                                                   |
//! | [`rust`]    | a Rust module (`std`, or `no_std` with `libm`)                             |
//! | [`python`]  | a Python module on `math`; with numpy, the function over arrays of poses  |
//! | [`matlab`]  | an Octave-compatible function file                                         |
//! | [`fortran`] | a Fortran 90 module with one subroutine                                    |
//! | [`julia`]   | a Julia function                                                          |
//! | [`json`]    | the structure as data, expressions as trees                               |
//!
//! Behind them: `plan` (the function as a statement tree every language prints; `braces` prints
//! it for C and Rust), `share` (what is computed once: sines and cosines of the solved joints,
//! hoisted and common intermediates; the listing and the code both use it) and [`reasons`]
//! (the table of conditions and the text of an empty answer).
//!
//! # The contract of the generated function
//!
//! - **Inputs** ([`Program::inputs`]): the twelve elements of the desired pose in the order
//!   `SX SY SZ NX NY NZ AX AY AZ PX PY PZ` (U0 = [s n a P] of the guide, (2.10)), then every
//!   other symbol the model reads (the known joints of 2.3.4, the geometric parameters), in
//!   symbol-table order. A parameter the spec gives a value has it as its default (C
//!   `{f}_defaults`, Rust `DEFAULTS`, Python and Julia default arguments); the comment block
//!   of every file lists the inputs with their defaults.
//! - **Outputs**: at most [`Program::max_solutions`] solutions (the product of the steps'
//!   branch counts: the number in general position), each the unknowns in
//!   [`Program::unknowns`] order; their count; and per solution a bit mask of the free joints
//!   (bit k set: unknown k is free, a one-parameter family in it, reported at 0). C fills
//!   `double q[MAX][N]` and `unsigned free[MAX]` and returns the count; Rust returns a
//!   `Solutions { q, free, count }` of fixed-size arrays; Python a list of `(q, free)`; MATLAB
//!   `[q, count, free]` (MAX×N, the rows after `count` zero); Fortran `q(MAX, N)`, `count`,
//!   `free(MAX)`; Julia a `NamedTuple` `(q, count, free)`. With them, the mask of the
//!   conditions that failed on some path and its table ([`reasons`]): C `*failed`, Rust
//!   `failed`, Python `.failed`, MATLAB and Fortran `failed`, Julia `failed`.
//! - **Semantics**, exactly those of `ClosedForm::solve`: the preamble; then per step, on every
//!   path through the branches of the steps before it, its intermediates; each guard checked
//!   ≥ −[`TOLERANCE`] (else the path ends) then clamped to ≥ 0; the degenerate case (every
//!   `zero` within [`TOLERANCE`] of 0: the step's unknowns are 0, the free one flagged, the
//!   branches not used); else each branch whose nonzero denominators are above
//!   [`TOLERANCE`] in magnitude, or each real root of the polynomial (degree ≤ 4; leading
//!   coefficients within `TOLERANCE·max|aᵢ|` of 0 lower the degree, and for a half-angle
//!   tangent the root at infinity is θ = π). Revolute values are wrapped to (−π, π] (a value
//!   already there is kept as it is, where the models' `wrap` may move it by an ulp). A path
//!   whose unknowns are all finite is a solution unless an earlier one equals it within
//!   [`SAME`] (angles modulo 2π). So no NaN is ever a solution, and no language raises on a
//!   guarded square root (Python evaluates an expression that could raise — a power, a square
//!   root, a sine or cosine — as NaN when it does).
//! - **Real roots**: every language has its own routine (no library): the polynomial made
//!   monic, the real roots of its successive derivatives from the linear one up, each root
//!   bracketed between consecutive roots of the derivative and the Cauchy bound and found by
//!   Newton's method safeguarded by bisection, then two Newton steps on the original
//!   coefficients as `real_roots` of the models does; a local extremum whose value is within
//!   the reach of a complex pair of imaginary part ≤ 1e-7·(1 + |x|) (the eigenvalue test of
//!   the models) is a double root. Roots within [`SAME`]·(1 + |x|) are one.

mod braces;
pub mod c;
pub mod fortran;
pub mod json;
pub mod julia;
pub mod listing;
pub mod matlab;
mod plan;
pub mod python;
pub mod reasons;
pub mod rust;
mod share;

use robotc_symbolic::{ExprId, Graph, Node, SymbolId};

use crate::Input;

/// The absolute tolerance of the guards, nonzero denominators and degenerate cases (the
/// models' `TOLERANCE`).
pub const TOLERANCE: f64 = 1e-10;

/// Two solutions are the same when every unknown differs by at most SAME (angles modulo 2π)
/// (the models' `SAME`).
pub const SAME: f64 = 1e-9;

/// The names of the pose inputs, in input order.
pub const POSE: [&str; 12] = ["SX", "SY", "SZ", "NX", "NY", "NZ", "AX", "AY", "AZ", "PX", "PY", "PZ"];

/// A joint variable the model solves for.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    /// Its name in the spec (`t1`, `r3`).
    pub name: String,
    /// Its symbol (later expressions read it).
    pub symbol: SymbolId,
    /// A length: not wrapped.
    pub prismatic: bool,
}

/// A named value: `name = expr`, read afterwards through `symbol`.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    /// The name (`X1`, `U011`).
    pub name: String,
    /// The symbol later expressions read it by.
    pub symbol: SymbolId,
    /// Its value.
    pub expr: ExprId,
}

/// The equation a step solves, as the guide's tables name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Equation {
    /// Type k (1–10) of table 2.1 (Paul's method).
    Paul(u8),
    /// Type k (1–6) of table 2.2 (Pieper's method).
    Pieper(u8),
}

impl Equation {
    /// `type 2 of table 2.1`, `type 5 of table 2.2`.
    pub fn name(self) -> String {
        match self {
            Equation::Paul(k) => format!("type {k} of table 2.1"),
            Equation::Pieper(k) => format!("type {k} of table 2.2"),
        }
    }

    /// The form of the equation (tables 2.1 and 2.2), `None` for an unknown type.
    pub fn form(self) -> Option<&'static str> {
        let form = match self {
            Equation::Paul(1) => "X ri = Y",
            Equation::Paul(2) => "X Si + Y Ci = Z",
            Equation::Paul(3) => "X1 Si = Y1, X2 Ci = Y2",
            Equation::Paul(4) => "X1 rj Si = Y1, X2 rj Ci = Y2",
            Equation::Paul(5) => "X1 Si = Y1 + Z1 rj, X2 Ci = Y2 + Z2 rj",
            Equation::Paul(6) => "W Sj = X Ci + Y Si + Z1, W Cj = X Si - Y Ci + Z2",
            Equation::Paul(7) => "W1 Cj + W2 Sj = X Ci + Y Si + Z1, W1 Sj - W2 Cj = X Si - Y Ci + Z2",
            Equation::Paul(8) => "X Ci + Y C(i+j) = Z1, X Si + Y S(i+j) = Z2",
            Equation::Paul(9) => "X Ci = Y",
            Equation::Paul(10) => "X Si = Y",
            Equation::Pieper(1) => "a ri + b = 0",
            Equation::Pieper(2) => "a ri^2 + b ri + c = 0",
            Equation::Pieper(3) => "a Ci + b Si + c = 0",
            Equation::Pieper(4) => "a Ci + b Si + c = 0, a' Ci + b' Si + c' = 0",
            Equation::Pieper(5) => "a4 ri^4 + a3 ri^3 + a2 ri^2 + a1 ri + a0 = 0",
            Equation::Pieper(6) => "a4 Si^2 + a3 CSi + a2 Ci + a1 Si + a0 = 0",
            _ => return None,
        };
        Some(form)
    }
}

/// A discriminant that must be ≥ 0: the intermediate `symbol`, checked ≥ −[`TOLERANCE`], then
/// clamped to ≥ 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Guard {
    /// One of the step's intermediates.
    pub symbol: SymbolId,
    /// The condition in words.
    pub text: String,
}

/// The degenerate case of a step: every `zero` within [`TOLERANCE`] of 0 ⇒ the step's
/// unknowns are 0 and `unknown` is free.
#[derive(Clone, Debug, PartialEq)]
pub struct Free {
    /// The coefficients whose vanishing makes the joint free.
    pub zero: Vec<ExprId>,
    /// The index in [`Program::unknowns`] of the free joint.
    pub unknown: usize,
    /// The case in words.
    pub text: String,
}

/// One branch of a step (a sign choice).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The label (`+`, `-`, `eps=+1, eps'=-1`).
    pub label: String,
    /// Denominators that must be above [`TOLERANCE`] in magnitude, with their conditions.
    pub nonzero: Vec<(ExprId, String)>,
    /// The value of each unknown of the step ([`Step::solves`] order).
    pub values: Vec<ExprId>,
}

/// The real roots of a polynomial (degree ≤ 4), each root a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Roots {
    /// a_d … a_0, highest degree first.
    pub coefficients: Vec<ExprId>,
    /// The symbol the values read a root by.
    pub root: SymbolId,
    /// `root` is tan(θ/2) of the step's first unknown: the root at infinity is θ = π.
    pub half_angle: bool,
    /// The value of each unknown of the step, over `root`.
    pub values: Vec<ExprId>,
    /// As [`Branch::nonzero`], for every root.
    pub nonzero: Vec<(ExprId, String)>,
}

/// How a step gives its values.
#[derive(Clone, Debug, PartialEq)]
pub enum Solve {
    /// Closed-form branches.
    Branches(Vec<Branch>),
    /// The real roots of a polynomial.
    Roots(Roots),
}

/// One step: the unknowns it solves, from which equations, how.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// Indices in [`Program::unknowns`] (1 or 2).
    pub solves: Vec<usize>,
    /// The equation type.
    pub equation: Equation,
    /// Where the equations come from (`U1(1,4), U1(2,4) forward`).
    pub source: String,
    /// The equations identified, left = right.
    pub equations: Vec<(ExprId, ExprId)>,
    /// Computed first, in order.
    pub intermediates: Vec<Named>,
    /// Checked after the intermediates.
    pub guards: Vec<Guard>,
    /// The degenerate case, checked after the guards.
    pub free: Option<Free>,
    /// The branches or roots.
    pub solve: Solve,
}

impl Step {
    /// The number of values in general: the branches, or the polynomial's degree.
    pub fn branch_count(&self) -> usize {
        match &self.solve {
            Solve::Branches(b) => b.len(),
            Solve::Roots(r) => r.coefficients.len().saturating_sub(1),
        }
    }
}

/// A closed-form inverse geometric model ready to be emitted.
#[derive(Clone, Debug)]
pub struct Program<'g> {
    /// The model asked for, which names the files and functions: `pau`, `pie`, or `igm` (the
    /// automatic choice).
    pub model: String,
    /// The method that solved it: `pau` (Paul) or `pie` (Pieper).
    pub method: String,
    /// The robot.
    pub robot: String,
    /// Every id below lives here.
    pub graph: &'g Graph,
    /// The joint variables solved, in order.
    pub unknowns: Vec<Unknown>,
    /// Computed before the steps (U0 = Z⁻¹ fTEd E⁻¹, (2.7)).
    pub preamble: Vec<Named>,
    /// The steps in order.
    pub steps: Vec<Step>,
    /// Remarks for the listing.
    pub notes: Vec<String>,
}

impl Program<'_> {
    /// The method's name: `Paul's method`, `Pieper's method`.
    pub fn method(&self) -> String {
        match self.method.as_str() {
            "pau" => "Paul's method".to_string(),
            "pie" => "Pieper's method".to_string(),
            m => format!("the {m} method"),
        }
    }

    /// The number of solutions in general position, the bound of the outputs: the product of
    /// the steps' branch counts (at least 1).
    pub fn max_solutions(&self) -> usize {
        self.steps.iter().map(Step::branch_count).product::<usize>().max(1)
    }

    /// The symbols the program computes: the preamble, the intermediates, the roots and the
    /// unknowns.
    fn computed(&self) -> Vec<SymbolId> {
        let mut own: Vec<SymbolId> = self.preamble.iter().map(|n| n.symbol).collect();
        own.extend(self.unknowns.iter().map(|u| u.symbol));
        for s in &self.steps {
            own.extend(s.intermediates.iter().map(|n| n.symbol));
            if let Solve::Roots(r) = &s.solve {
                own.push(r.root);
            }
        }
        own
    }

    /// Every expression of the program (its statements, each once).
    pub fn expressions(&self) -> Vec<ExprId> {
        let mut v: Vec<ExprId> = self.preamble.iter().map(|n| n.expr).collect();
        for s in &self.steps {
            v.extend(s.intermediates.iter().map(|n| n.expr));
            if let Some(f) = &s.free {
                v.extend(&f.zero);
            }
            match &s.solve {
                Solve::Branches(bs) => {
                    for b in bs {
                        v.extend(b.nonzero.iter().map(|(e, _)| *e));
                        v.extend(&b.values);
                    }
                }
                Solve::Roots(r) => {
                    v.extend(&r.coefficients);
                    v.extend(r.nonzero.iter().map(|(e, _)| *e));
                    v.extend(&r.values);
                }
            }
        }
        v
    }

    /// The inputs: the pose elements the graph declares ([`POSE`] order), then every other
    /// symbol the expressions read that the program does not compute, in symbol-table order,
    /// each with its default (its value in the graph).
    pub fn inputs(&self) -> Vec<Input> {
        let g = self.graph;
        let own = self.computed();
        let input = |s: SymbolId| {
            let info = g.symbol_info(s);
            Input { symbol: s, name: info.name.clone(), kind: info.kind, value: info.value.filter(|x| x.is_finite()) }
        };
        let pose: Vec<SymbolId> = POSE.iter().filter_map(|n| g.symbol_by_name(n)).collect();
        let mut inputs: Vec<Input> = pose.iter().map(|&s| input(s)).collect();
        let mut read = symbols_read(g, &self.expressions());
        read.retain(|s| !own.contains(s) && !pose.contains(s));
        inputs.extend(read.into_iter().map(input));
        inputs
    }

    /// The largest number of unknowns a step solves.
    pub(crate) fn widest_step(&self) -> usize {
        self.steps.iter().map(|s| s.solves.len()).max().unwrap_or(0)
    }

    /// `robot_model` as an identifier base (sanitised).
    pub(crate) fn base_name(&self) -> String {
        crate::names::sanitize(&format!("{}_{}", self.robot, self.model))
    }

    /// The comment lines every file starts with: the model, the method, the inputs with their
    /// defaults, the unknowns, the bound on the solutions and the outputs' layout.
    pub(crate) fn describe(&self, input_id: &dyn Fn(usize) -> String) -> Vec<String> {
        let inputs = self.inputs();
        let mut v = vec![
            format!(
                "Model {} of robot {}: the inverse geometric model by {}, generated by robotc (do not edit).",
                self.model,
                self.robot,
                self.method()
            ),
            format!("Inputs ({}):", inputs.len()),
        ];
        for (i, inp) in inputs.iter().enumerate() {
            let id = input_id(i);
            let alias = if id == inp.name { String::new() } else { format!(" (as {id})") };
            v.push(format!(
                "  [{i}] {}{alias}: {}{}",
                inp.name,
                crate::kind_name(inp.kind),
                crate::defaults::note(inp)
            ));
        }
        let names: Vec<String> = self
            .unknowns
            .iter()
            .enumerate()
            .map(|(k, u)| format!("[{k}] {}{}", u.name, if u.prismatic { " (prismatic)" } else { "" }))
            .collect();
        v.push(format!("Unknowns ({}): {}", self.unknowns.len(), names.join(", ")));
        v.push(format!(
            "Solutions: at most {} (in general position), each the unknowns in this order; their count; per solution a mask of the free joints (bit k: unknown k is free, reported at 0).",
            self.max_solutions()
        ));
        let table = self.reason_table();
        v.push(format!(
            "Failed conditions ({}): a mask, bit k set when condition [k] failed on some path; when there is no solution the reason is \"no solution: <the failed conditions, joined by '; '> fails\", or \"no branch gives a solution\" when none failed:",
            table.len()
        ));
        v.extend(table.iter().enumerate().map(|(k, t)| format!("  [{k}] {t}")));
        v.push(format!(
            "Guards >= -{TOLERANCE:e} then clamped to >= 0; denominators and degenerate cases within {TOLERANCE:e}; revolute values in (-pi, pi]; solutions equal within {SAME:e} reported once; never NaN."
        ));
        v.extend(self.notes.iter().map(|n| format!("Note: {n}")));
        v
    }
}

/// The symbols `roots` read, by symbol index.
fn symbols_read(graph: &Graph, roots: &[ExprId]) -> Vec<SymbolId> {
    let mut seen = vec![false; graph.len()];
    let mut found: Vec<SymbolId> = Vec::new();
    let mut stack: Vec<ExprId> = roots.to_vec();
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

/// The output formats of the closed-form models.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// The `.pau` / `.pie` text ([`listing`]).
    Listing,
    /// A C99 header and source ([`c`]).
    C,
    /// A Rust module on `std` ([`rust`]).
    Rust,
    /// A Rust module for `#![no_std]`, math through `libm`.
    RustNoStd,
    /// Python on `math` ([`python`]).
    Python,
    /// Python with the function over arrays of poses on numpy ([`python::emit_numpy`]).
    Numpy,
    /// A MATLAB/Octave function file ([`matlab`]).
    Matlab,
    /// A Fortran 90 module ([`fortran`]).
    Fortran,
    /// A Julia function ([`julia`]).
    Julia,
    /// The structure as data ([`json`]).
    Json,
}

/// The files of `p` in `format`, `(file name, text)`: `{robot}_{model}.{model}` (lower-case
/// robot) for the listing, `.json` for JSON, the emitters' own names otherwise.
pub fn files(p: &Program<'_>, format: Format) -> Vec<(String, String)> {
    let base = format!("{}_{}", p.robot.to_lowercase(), p.model);
    let one = |s: crate::Source| vec![(s.file_name, s.text)];
    match format {
        Format::Listing => vec![(format!("{base}.{}", p.model), listing::emit(p))],
        Format::Json => vec![(format!("{base}.json"), json::emit(p))],
        Format::C => {
            let c = c::emit(p);
            vec![(c.header_name, c.header), (c.source_name, c.source)]
        }
        Format::Rust => one(rust::emit(p, crate::rust::RustMath::Std)),
        Format::RustNoStd => one(rust::emit(p, crate::rust::RustMath::Libm)),
        Format::Python => one(python::emit(p)),
        Format::Numpy => one(python::emit_numpy(p)),
        Format::Matlab => one(matlab::emit(p)),
        Format::Fortran => one(fortran::emit(p)),
        Format::Julia => one(julia::emit(p)),
    }
}
