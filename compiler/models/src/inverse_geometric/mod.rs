//! The inverse geometric models (guide 2.3, Appendix 1, 5.5.3, 5.5.4, 5.5.6): given the desired
//! location of the end effector, every configuration of the chain that reaches it.
//!
//! - [`problem`]: the problem of (2.6)–(2.7) for the chain from the base to a terminal frame:
//!   the unknown joint variables, one factor a(j)Tj per unknown (fixed frames and known joints
//!   folded into their neighbours, Z and the end-effector frames E into U0), and the symbols of
//!   U0 = [s n a P] (`SX SY SZ NX NY NZ AX AY AZ PX PY PZ`).
//! - [`paul`]: Paul's method (2.3.3–2.3.5, 5.5.6): the equations Uj = jTj−1 Uj−1 (2.11), forward
//!   then backward, solved by the equation types of table 2.1 ([`equations`]).
//! - [`pieper`]: Pieper's method (2.3.6, 5.5.3): three intersecting revolute axes or three
//!   prismatic joints; the position then the orientation problem, table 2.2.
//! - [`general`]: the general method of Raghavan and Roth (2.3.7, Appendix 1, 5.5.4),
//!   symbolically (the matrices of (A1-4) … (A1-15)) and numerically (every real solution).
//! - [`loops`]: closed loops (2.3.8): the joints off the direct path from the loops'
//!   constraint equations, each loop's chain solved by Paul's equation types, appended as steps.
//! - [`solve`]: the numeric evaluation of a closed-form solution ([`ClosedForm::solve`]): the
//!   semantics every emitter of generated code follows.
//!
//! A closed-form solution ([`ClosedForm`]) is an ordered sequence of [`Step`]s. Each step solves
//! one joint variable (or a coupled pair, types 6–8 of table 2.1) from known quantities: the pose
//! inputs, the parameters, and the variables of the steps before it. A step has named
//! intermediates (the X, Y, Z of table 2.1), guards on them (a discriminant that must be ≥ 0),
//! an optional degenerate case (every coefficient zero: the joint is free, a one-parameter
//! family) and either closed-form branches (±sqrt, the two signs of atan2) or the real roots of
//! a polynomial (the quartic of table 2.2). The solutions are every path through the branches of
//! every step whose guards hold.
//!
//! Invariants:
//! - A step's expressions read only the inputs, the parameters, the symbols of its own
//!   intermediates and earlier intermediates, and the unknowns of earlier steps.
//! - A value is never computed from a guard that failed: a [`Guard`]'s intermediate is checked
//!   ≥ −[`TOLERANCE`] and then clamped to ≥ 0 before any branch reads it; a branch's
//!   [`Branch::nonzero`] denominators are checked |x| > [`TOLERANCE`] before its values are
//!   computed. So no NaN ever becomes a solution.
//! - Revolute solutions are wrapped into (−π, π]; solutions equal within [`SAME`] (angles modulo
//!   2π) are reported once.

pub mod equations;
pub mod general;
pub mod loops;
pub mod paul;
pub mod pieper;
pub mod problem;
pub mod solve;

use robotc_symbolic::{ExprId, Graph, SymbolId};

pub use problem::{Elements, Problem, Request, problem};
pub use solve::{Solution, Solutions};

/// The absolute tolerance of the guards (a discriminant ≥ −TOLERANCE), of the nonzero
/// denominators (|x| > TOLERANCE) and of the degenerate cases (every coefficient within
/// TOLERANCE of 0).
pub const TOLERANCE: f64 = 1e-10;

/// Two solutions are the same when every joint variable differs by at most SAME (angles modulo
/// 2π).
pub const SAME: f64 = 1e-9;

/// The three methods of the guide.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// Paul's method (2.3.3, 5.5.6), `--model pau`.
    Paul,
    /// Pieper's method (2.3.6, 5.5.3), `--model pie`.
    Pieper,
    /// The general method of Raghavan and Roth (Appendix 1, 5.5.4), `--model rag` / `ragn`.
    General,
}

impl Method {
    /// The `--model` name and file extension: `pau`, `pie`, `rag`.
    pub fn id(self) -> &'static str {
        match self {
            Method::Paul => "pau",
            Method::Pieper => "pie",
            Method::General => "rag",
        }
    }

    /// The name printed in listings and in `robotc eval`'s `"method"`: `paul`, `pieper`,
    /// `general`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paul => "paul",
            Method::Pieper => "pieper",
            Method::General => "general",
        }
    }
}

/// A joint variable the model solves for.
#[derive(Clone, Debug, PartialEq)]
pub struct Unknown {
    /// Its name in the spec (`t1`, `r3`).
    pub name: String,
    /// Its symbol in the graph (the model's expressions read it once its step has solved it).
    pub symbol: SymbolId,
    /// The frame j whose joint variable it is.
    pub frame: i64,
    /// σj = 1: a length, not wrapped.
    pub prismatic: bool,
}

/// A named value computed by the model: `name = expr`, readable afterwards through `symbol`.
#[derive(Clone, Debug, PartialEq)]
pub struct Named {
    /// The name in the listing and the generated code (`X1`, `Y1`, `Z1`, `D1`).
    pub name: String,
    /// The symbol later expressions read it by.
    pub symbol: SymbolId,
    /// Its value, over the inputs and what was computed before it.
    pub expr: ExprId,
}

/// The equation a step solves, as the guide's tables name it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EquationType {
    /// Type k (1–10) of table 2.1 (Paul's method).
    Paul(u8),
    /// Type k (1–6) of table 2.2 (Pieper's method).
    Pieper(u8),
}

/// A discriminant that must be ≥ 0 for the step to have a real solution: the intermediate
/// `symbol` of the step (say `D1 = X² + Y² − Z²`), checked ≥ −[`TOLERANCE`], then clamped to
/// ≥ 0 before the branches read it.
#[derive(Clone, Debug, PartialEq)]
pub struct Guard {
    /// The intermediate (one of the step's [`Step::intermediates`]).
    pub symbol: SymbolId,
    /// The condition in words, for the reason of an empty answer: `X² + Y² ≥ Z² (type 2 for
    /// t3 from U1(2,4))`.
    pub text: String,
}

/// The degenerate case of a step: when every expression of `zero` is within [`TOLERANCE`] of
/// 0, the equation no longer determines the joint (a singular wrist: S5 = 0); the joint
/// `unknown` is then free, set to 0, and the solution is reported as a one-parameter family in
/// it. The step's branches are then not used.
#[derive(Clone, Debug, PartialEq)]
pub struct Free {
    /// The coefficients whose vanishing makes the joint free.
    pub zero: Vec<ExprId>,
    /// The index in [`ClosedForm::unknowns`] of the joint that becomes free (the step's only
    /// unknown).
    pub unknown: usize,
    /// The case in words: `S5 = 0: t4 is free (a singular wrist); t4 + t6 is determined`.
    pub text: String,
}

/// One branch of a closed-form step: a sign choice (`+`, `-`, `eps=+1, eps'=-1`).
#[derive(Clone, Debug, PartialEq)]
pub struct Branch {
    /// The branch as the listing labels it.
    pub label: String,
    /// Denominators that must be nonzero (|x| > [`TOLERANCE`]) before `values` are computed,
    /// each with its condition in words; a branch whose denominator vanishes gives no solution.
    pub nonzero: Vec<(ExprId, String)>,
    /// The value of each unknown of the step ([`Step::solves`], same order).
    pub values: Vec<ExprId>,
}

/// The real roots of a polynomial in one variable (table 2.2 types 2, 5, 6; a half-angle
/// tangent x = tan(θ/2) for an angle), each root a branch.
#[derive(Clone, Debug, PartialEq)]
pub struct Roots {
    /// The coefficients, highest degree first: a_d, …, a_1, a_0 (d ≤ 4). When a_d vanishes the
    /// degree drops (and for a half-angle tangent, θ = π is a root: x = ∞).
    pub coefficients: Vec<ExprId>,
    /// The symbol the values read a root by.
    pub root: SymbolId,
    /// `root` is x = tan(θ/2) of the step's first unknown: the root x = ∞ (θ = π) is a solution
    /// when the leading coefficient vanishes.
    pub half_angle: bool,
    /// The value of each unknown of the step, over `root` (and the step's intermediates).
    pub values: Vec<ExprId>,
    /// As [`Branch::nonzero`], for every root.
    pub nonzero: Vec<(ExprId, String)>,
}

/// How a step gives its values.
#[derive(Clone, Debug, PartialEq)]
pub enum StepSolve {
    /// Closed-form branches.
    Branches(Vec<Branch>),
    /// The real roots of a polynomial.
    Roots(Roots),
}

/// One step of a closed-form solution: the unknowns it solves, from which equations, how.
#[derive(Clone, Debug, PartialEq)]
pub struct Step {
    /// The indices in [`ClosedForm::unknowns`] of the variables this step solves (1 or 2).
    pub solves: Vec<usize>,
    /// The equation type recognised.
    pub equation: EquationType,
    /// Where the equations come from, for the listing: `U1(1,4), U1(2,4) forward`.
    pub source: String,
    /// The equations identified, left = right.
    pub equations: Vec<(ExprId, ExprId)>,
    /// Computed first, in order.
    pub intermediates: Vec<Named>,
    /// Checked after the intermediates; a failing guard ends this path with no solution.
    pub guards: Vec<Guard>,
    /// The degenerate case, checked after the guards.
    pub free: Option<Free>,
    /// The branches or roots.
    pub solve: StepSolve,
}

impl Step {
    /// The number of values this step gives in general: its branches, or its polynomial's
    /// degree.
    pub fn branch_count(&self) -> usize {
        match &self.solve {
            StepSolve::Branches(b) => b.len(),
            StepSolve::Roots(r) => r.coefficients.len().saturating_sub(1),
        }
    }
}

/// A closed-form inverse geometric model (Paul or Pieper).
#[derive(Clone, Debug)]
pub struct ClosedForm {
    /// The robot's name.
    pub robot: String,
    /// Paul or Pieper.
    pub method: Method,
    /// Every id below lives here.
    pub graph: Graph,
    /// The joint variables solved, in the order of the chain (then the loop joints of 2.3.8).
    pub unknowns: Vec<Unknown>,
    /// Computed before the steps: U0 = Z⁻¹ fTEd E⁻¹ (2.7) when Z or E is not the identity.
    pub preamble: Vec<Named>,
    /// The steps in order.
    pub steps: Vec<Step>,
    /// Remarks for the listing and the editor: the direction used, the joints held fixed, the
    /// elements satisfied, why this method was chosen.
    pub notes: Vec<String>,
}

impl ClosedForm {
    /// The number of solutions in general position: the product of the steps' branch counts.
    pub fn generic_count(&self) -> usize {
        self.steps.iter().map(Step::branch_count).product()
    }
}

/// Why a method does not give a model of this robot: the obstacle, and what to try instead.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refusal {
    /// The obstacle in words: `no equation of table 2.1 isolates t2 or t3 after t1 (U1 forward,
    /// U1 backward)`.
    pub obstacle: String,
    /// A fix or another method: `the general method solves any 6R: --model rag`.
    pub hint: Option<String>,
}

impl std::fmt::Display for Refusal {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.obstacle)?;
        if let Some(h) = &self.hint {
            write!(f, "; {h}")?;
        }
        Ok(())
    }
}

/// The automatic choice (`--model igm`): Pieper where it applies, else Paul, else the general
/// method; the reason is the first note of the result.
pub fn automatic(problem: &Problem) -> Result<Choice, Refusal> {
    let pieper = pieper::pieper(problem);
    if let Ok(mut m) = pieper {
        m.notes.insert(0, "Pieper's method applies (2.3.6)".to_string());
        return Ok(Choice::ClosedForm(m));
    }
    let paul = paul::paul(problem);
    let why_not_pieper = pieper.err().map(|r| r.obstacle).unwrap_or_default();
    if let Ok(mut m) = paul {
        m.notes.insert(0, format!("Paul's method (Pieper's does not apply: {why_not_pieper})"));
        return Ok(Choice::ClosedForm(m));
    }
    let why_not_paul = paul.err().map(|r| r.obstacle).unwrap_or_default();
    match general::applies(problem) {
        Ok(()) => Ok(Choice::General(format!(
            "the general method (Pieper's does not apply: {why_not_pieper}; Paul's: {why_not_paul})"
        ))),
        Err(r) => Err(Refusal {
            obstacle: format!(
                "no method gives this chain: Pieper: {why_not_pieper}; Paul: {why_not_paul}; general: {}",
                r.obstacle
            ),
            hint: r.hint,
        }),
    }
}

/// What [`automatic`] chose.
#[derive(Clone, Debug)]
#[allow(clippy::large_enum_variant)] // one value per model build: boxing would buy nothing
pub enum Choice {
    /// A closed form (Pieper or Paul), its reason in its first note.
    ClosedForm(ClosedForm),
    /// The general method, with the reason.
    General(String),
}
