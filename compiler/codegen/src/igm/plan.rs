//! The generated function of a [`Program`] as a small statement tree that every language
//! prints: the preamble, then per step its intermediates, guards, degenerate case and a loop
//! over its branches or roots, the next step nested in the loop, the solution stored at the
//! innermost level ([`Stmt::Leaf`]). The semantics are `ClosedForm::solve`'s (module docs of
//! [`super`]); only the syntax is left to the languages.
//!
//! Every variable is a local declared (and initialised) at the top of the function:
//! [`Plan::reals`], [`Plan::ints`], [`Plan::arrays`]; the loop variables [`Plan::loops`] count
//! iterations from 0 in the tree ([`Cond::Iteration`]), a language with 1-based loops shifts them.

use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph, SymbolId};

use super::share::Before;
use super::{Program, Solve, Step};
use crate::names::Namer;

/// A real literal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Lit {
    Zero,
    Pi,
    Infinity,
}

/// A condition.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Cond {
    /// `!(x < -TOLERANCE)`: the guard holds (NaN holds, and is clamped to 0 next).
    GuardHolds(String),
    /// `!(x > 0)`.
    NotPositive(String),
    /// `|x| <= TOLERANCE`.
    Small(String),
    /// `!(|x| <= TOLERANCE)`.
    NotSmall(String),
    /// The integer flag is not 0.
    Flag(String),
    /// The loop variable is at its iteration k (from 0).
    Iteration(String, usize),
    /// The loop variable's iteration (from 0) is below the integer variable.
    IterationBelow(String, String),
}

/// A statement.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Stmt {
    Comment(String),
    /// `x = expr`.
    Let(String, ExprId),
    /// `x = literal`.
    Real(String, Lit),
    /// `n = k` (an integer).
    Int(String, u64),
    /// `n = m` (integers).
    IntCopy(String, String),
    /// `n = n + 1`.
    IntInc(String),
    /// `x = y` (reals).
    Copy(String, String),
    /// `x = wrap(y)`, into (−π, π].
    Wrap(String, String),
    /// `x = roots[iteration of the loop variable]`.
    RootAt(String, String, String),
    /// `count = the real roots of the coefficients (highest degree first) into roots`,
    /// `infinity = 1` when the leading coefficient vanished, else 0.
    RealRoots {
        coefficients: Vec<String>,
        roots: String,
        count: String,
        infinity: String,
    },
    If(Cond, Vec<Stmt>, Vec<Stmt>),
    /// `for var in 0..count` (count an integer variable).
    For(String, String, Vec<Stmt>),
    /// To the next iteration of the innermost loop.
    Continue,
    /// The condition of this bit failed: `failed |= bit` ([`super::reasons`]).
    Fail(u64),
    /// The unknowns are a solution unless one is not finite or an earlier solution equals
    /// them; its free mask is the OR of the integer variables.
    Leaf(Vec<String>),
}

/// The function of a program in one language's identifiers.
pub(crate) struct Plan {
    /// The inputs' identifiers, in [`Program::inputs`] order.
    pub inputs: Vec<String>,
    /// The unknowns' identifiers.
    pub unknowns: Vec<String>,
    /// Whether each unknown is prismatic.
    pub prismatic: Vec<bool>,
    /// The real scalar locals, in declaration order.
    pub reals: Vec<String>,
    /// The integer locals.
    pub ints: Vec<String>,
    /// The real array locals, with their lengths.
    pub arrays: Vec<(String, usize)>,
    /// The loop variables.
    pub loops: Vec<String>,
    /// The identifiers of the computed symbols (the inputs are the language's business).
    pub symbols: HashMap<SymbolId, String>,
    /// The function body.
    pub body: Vec<Stmt>,
    /// The bound on the solutions.
    pub max: usize,
    /// Whether some step has a polynomial (the language then emits its real-root routine).
    pub has_roots: bool,
    /// The graph the statements' expressions live in: the shared program's ([`super::share`]).
    pub graph: Graph,
    /// The computed values no statement reads (an intermediate kept for the listing): C
    /// voids them.
    pub unread: Vec<String>,
}

/// The names of the helpers the languages define or use next to the plan's locals.
pub(crate) const HELPERS: &[&str] = &[
    "robotc_wrap",
    "robotc_real_roots",
    "robotc_same",
    "robotc_abs",
    "robotc_j",
    "robotc_k",
    "robotc_new",
    "robotc_count",
    "robotc_q",
    "robotc_free",
    "robotc_mask",
    "robotc_in",
    "robotc_out",
    "robotc_safe",
    "robotc_pi",
    "robotc_horner",
    "robotc_failed",
    "CONDITIONS",
    "Solutions",
    "DEFAULTS",
    "INPUT_NAMES",
    "UNKNOWN_NAMES",
    "MAX_SOLUTIONS",
    "TOLERANCE",
    "SAME",
];

struct Builder<'a, 'g> {
    p: &'a Program<'g>,
    before: &'a Before,
    plan: Plan,
    values: Vec<String>,
    check: String,
    masks: Vec<String>,
}

/// The plan of `p` with identifiers from `namer` (which has the language's reserved words).
pub(crate) fn plan(original: &Program<'_>, namer: &mut Namer) -> Plan {
    let inputs: Vec<String> = original.inputs().iter().map(|i| namer.fresh(&i.name)).collect();
    original.shared(|p, before| build(p, before, inputs, namer))
}

/// The plan of the shared program `p`.
fn build(p: &Program<'_>, before: &Before, inputs: Vec<String>, namer: &mut Namer) -> Plan {
    let mut symbols = HashMap::new();
    let mut reals = Vec::new();
    let mut fresh = |name: &str, symbol: SymbolId, reals: &mut Vec<String>| {
        let id = namer.fresh(name);
        symbols.insert(symbol, id.clone());
        reals.push(id.clone());
        id
    };
    let unknowns: Vec<String> = p.unknowns.iter().map(|u| fresh(&u.name, u.symbol, &mut reals)).collect();
    for n in &p.preamble {
        fresh(&n.name, n.symbol, &mut reals);
    }
    for (s, shared) in p.steps.iter().zip(before) {
        for n in s.intermediates.iter().chain(shared) {
            fresh(&n.name, n.symbol, &mut reals);
        }
        if let Solve::Roots(r) = &s.solve {
            fresh(&p.graph.symbol_info(r.root).name, r.root, &mut reals);
        }
    }
    let values: Vec<String> = (0..p.widest_step()).map(|i| namer.fresh(&format!("robotc_v{i}"))).collect();
    reals.extend(values.iter().cloned());
    let check = namer.fresh("robotc_d");
    let checks = p.steps.iter().any(|s| {
        s.free.is_some()
            || match &s.solve {
                Solve::Branches(bs) => bs.iter().any(|b| !b.nonzero.is_empty()),
                Solve::Roots(r) => !r.nonzero.is_empty(),
            }
    });
    if checks {
        reals.push(check.clone());
    }
    let has_roots = p.steps.iter().any(|s| matches!(s.solve, Solve::Roots(_)));
    let plan = Plan {
        inputs,
        unknowns,
        prismatic: p.unknowns.iter().map(|u| u.prismatic).collect(),
        reals,
        ints: Vec::new(),
        arrays: Vec::new(),
        loops: Vec::new(),
        symbols,
        body: Vec::new(),
        max: p.max_solutions(),
        has_roots,
        unread: Vec::new(),
        graph: Graph::new(),
    };
    let mut b = Builder { p, before, plan, values, check, masks: Vec::new() };
    // the step-local names, in step order
    let mut locals = Vec::new();
    for (k, s) in p.steps.iter().enumerate() {
        let k = k + 1;
        let mut int = |raw: String, ints: &mut Vec<String>| {
            let id = namer.fresh(&raw);
            ints.push(id.clone());
            id
        };
        let count = int(format!("robotc_nb{k}"), &mut b.plan.ints);
        let free = s
            .free
            .as_ref()
            .map(|_| (int(format!("robotc_free{k}"), &mut b.plan.ints), int(format!("robotc_f{k}"), &mut b.plan.ints)));
        let roots = match &s.solve {
            Solve::Roots(r) => {
                let n = int(format!("robotc_n{k}"), &mut b.plan.ints);
                let inf = int(format!("robotc_i{k}"), &mut b.plan.ints);
                let cs: Vec<String> =
                    (0..r.coefficients.len()).map(|i| namer.fresh(&format!("robotc_c{k}_{i}"))).collect();
                b.plan.reals.extend(cs.iter().cloned());
                let arr = namer.fresh(&format!("robotc_r{k}"));
                b.plan.arrays.push((arr.clone(), r.coefficients.len().saturating_sub(1).max(1)));
                Some((cs, arr, n, inf))
            }
            Solve::Branches(_) => None,
        };
        let var = namer.fresh(&format!("robotc_b{k}"));
        b.plan.loops.push(var.clone());
        if let Some((_, f)) = &free {
            b.masks.push(f.clone());
        }
        locals.push(Locals { count, free, roots, var });
    }
    let mut body: Vec<Stmt> = Vec::new();
    if !p.preamble.is_empty() {
        body.push(Stmt::Comment("U0 = Z^-1 fTEd E^-1 (2.7)".to_string()));
    }
    for n in &p.preamble {
        body.push(Stmt::Let(b.plan.symbols[&n.symbol].clone(), n.expr));
    }
    body.extend(b.step(0, &locals));
    b.plan.body = body;
    let read = super::symbols_read(p.graph, &p.expressions());
    let guards: Vec<SymbolId> = p.steps.iter().flat_map(|s| s.guards.iter().map(|g| g.symbol)).collect();
    let named = p.preamble.iter().chain(p.steps.iter().flat_map(|s| s.intermediates.iter()));
    b.plan.unread = named
        .filter(|n| !read.contains(&n.symbol) && !guards.contains(&n.symbol))
        .map(|n| b.plan.symbols[&n.symbol].clone())
        .collect();
    let mut plan = b.plan;
    plan.graph = p.graph.clone();
    plan
}

/// The names of one step's locals.
struct Locals {
    count: String,
    /// The degenerate-case flag and the free mask.
    free: Option<(String, String)>,
    /// The coefficients, the roots array, their count, the root-at-infinity flag.
    roots: Option<(Vec<String>, String, String, String)>,
    var: String,
}

impl Builder<'_, '_> {
    fn id(&self, s: SymbolId) -> String {
        self.plan.symbols[&s].clone()
    }

    /// The checks of nonzero denominators: the path's branch ends when one vanishes, its
    /// condition failed.
    fn nonzero(&self, checks: &[(ExprId, String)], out: &mut Vec<Stmt>) {
        for (e, text) in checks {
            out.push(Stmt::Comment(format!("nonzero: {text}")));
            out.push(Stmt::Let(self.check.clone(), *e));
            let fail = vec![Stmt::Fail(self.p.reason_bit(text)), Stmt::Continue];
            out.push(Stmt::If(Cond::Small(self.check.clone()), fail, vec![]));
        }
    }

    fn step(&self, k: usize, locals: &[Locals]) -> Vec<Stmt> {
        let Some(s) = self.p.steps.get(k) else {
            return vec![Stmt::Leaf(self.masks.clone())];
        };
        let solves: Vec<&str> = s.solves.iter().map(|&u| self.p.unknowns[u].name.as_str()).collect();
        let mut out = vec![Stmt::Comment(format!(
            "step {}: {} by {}, from {}",
            k + 1,
            solves.join(", "),
            s.equation.name(),
            s.source
        ))];
        for n in &s.intermediates {
            out.push(Stmt::Let(self.id(n.symbol), n.expr));
        }
        let mut body = self.after_guards(k, s, &locals[k], locals);
        for g in s.guards.iter().rev() {
            let id = self.id(g.symbol);
            let mut inner =
                vec![Stmt::If(Cond::NotPositive(id.clone()), vec![Stmt::Real(id.clone(), Lit::Zero)], vec![])];
            inner.extend(body);
            let fail = vec![Stmt::Fail(self.p.reason_bit(&g.text))];
            body = vec![Stmt::Comment(format!("guard: {}", g.text)), Stmt::If(Cond::GuardHolds(id), inner, fail)];
        }
        out.extend(body);
        out
    }

    fn after_guards(&self, k: usize, s: &Step, l: &Locals, locals: &[Locals]) -> Vec<Stmt> {
        let mut out: Vec<Stmt> = self.before[k].iter().map(|n| Stmt::Let(self.id(n.symbol), n.expr)).collect();
        if let (Some(f), Some((flag, _))) = (&s.free, &l.free) {
            out.push(Stmt::Comment(format!("degenerate case: {}", f.text)));
            out.push(Stmt::Int(flag.clone(), 1));
            for &z in &f.zero {
                out.push(Stmt::Let(self.check.clone(), z));
                out.push(Stmt::If(Cond::NotSmall(self.check.clone()), vec![Stmt::Int(flag.clone(), 0)], vec![]));
            }
        }
        let counted = match (&s.solve, &l.roots) {
            (Solve::Roots(r), Some((cs, arr, n, inf))) => {
                let mut v: Vec<Stmt> = cs.iter().zip(&r.coefficients).map(|(c, &e)| Stmt::Let(c.clone(), e)).collect();
                v.push(Stmt::RealRoots {
                    coefficients: cs.clone(),
                    roots: arr.clone(),
                    count: n.clone(),
                    infinity: inf.clone(),
                });
                v.push(Stmt::IntCopy(l.count.clone(), n.clone()));
                if r.half_angle {
                    v.push(Stmt::If(Cond::Flag(inf.clone()), vec![Stmt::IntInc(l.count.clone())], vec![]));
                }
                v
            }
            _ => vec![Stmt::Int(l.count.clone(), s.branch_count() as u64)],
        };
        match &l.free {
            Some((flag, _)) => {
                out.push(Stmt::If(Cond::Flag(flag.clone()), vec![Stmt::Int(l.count.clone(), 1)], counted))
            }
            None => out.extend(counted),
        }
        let dispatch = match (&s.solve, &l.roots) {
            (Solve::Branches(bs), _) => self.chain(bs, 0, &l.var),
            (Solve::Roots(r), Some((_, arr, n, _))) => {
                let x = self.id(r.root);
                let mut v = Vec::new();
                let lets = |from: usize| -> Vec<Stmt> {
                    r.values.iter().enumerate().skip(from).map(|(i, &e)| Stmt::Let(self.values[i].clone(), e)).collect()
                };
                if r.half_angle {
                    let first = self.plan.unknowns[s.solves[0]].clone();
                    v.push(Stmt::If(
                        Cond::IterationBelow(l.var.clone(), n.clone()),
                        vec![Stmt::RootAt(x.clone(), arr.clone(), l.var.clone())],
                        vec![
                            Stmt::Comment("theta = pi: tan(theta/2) is infinite".to_string()),
                            Stmt::Real(x, Lit::Infinity),
                        ],
                    ));
                    self.nonzero(&r.nonzero, &mut v);
                    let mut at_pi = vec![Stmt::Real(self.values[0].clone(), Lit::Pi), Stmt::Real(first, Lit::Pi)];
                    at_pi.extend(lets(1));
                    v.push(Stmt::If(Cond::IterationBelow(l.var.clone(), n.clone()), lets(0), at_pi));
                } else {
                    v.push(Stmt::RootAt(x, arr.clone(), l.var.clone()));
                    self.nonzero(&r.nonzero, &mut v);
                    v.extend(lets(0));
                }
                v
            }
            (Solve::Roots(_), None) => unreachable!("a polynomial step has its roots' locals"),
        };
        let mut body = Vec::new();
        match (&s.free, &l.free) {
            (Some(f), Some((flag, mask))) => {
                let mut free: Vec<Stmt> =
                    (0..s.solves.len()).map(|i| Stmt::Real(self.values[i].clone(), Lit::Zero)).collect();
                free.push(Stmt::Int(mask.clone(), 1u64 << f.unknown));
                let mut other = vec![Stmt::Int(mask.clone(), 0)];
                other.extend(dispatch);
                body.push(Stmt::If(Cond::Flag(flag.clone()), free, other));
            }
            _ => body.extend(dispatch),
        }
        for (i, &u) in s.solves.iter().enumerate() {
            let id = self.plan.unknowns[u].clone();
            let v = self.values[i].clone();
            body.push(if self.plan.prismatic[u] { Stmt::Copy(id, v) } else { Stmt::Wrap(id, v) });
        }
        body.extend(self.step(k + 1, locals));
        out.push(Stmt::For(l.var.clone(), l.count.clone(), body));
        out
    }

    /// Branch `i` and the ones after it, selected by the loop variable.
    fn chain(&self, bs: &[super::Branch], i: usize, var: &str) -> Vec<Stmt> {
        let Some(b) = bs.get(i) else { return Vec::new() };
        let mut this = vec![Stmt::Comment(format!("branch {}", b.label))];
        self.nonzero(&b.nonzero, &mut this);
        for (k, &e) in b.values.iter().enumerate() {
            this.push(Stmt::Let(self.values[k].clone(), e));
        }
        if i + 1 == bs.len() {
            this
        } else {
            vec![Stmt::If(Cond::Iteration(var.to_string(), i), this, self.chain(bs, i + 1, var))]
        }
    }
}

impl Plan {
    /// The tests that a stored solution equals the new one, per unknown k with its identifier:
    /// `term(k, id, wrapped)`, `wrapped` for a revolute one (compared modulo 2π).
    pub(crate) fn same(&self, term: &dyn Fn(usize, &str, bool) -> String) -> Vec<String> {
        self.unknowns.iter().enumerate().map(|(k, x)| term(k, x, !self.prismatic[k])).collect()
    }

    /// The printer's names: the computed symbols, and each input as `input(position, id)`.
    pub(crate) fn names(
        &self,
        inputs: &[crate::Input],
        input: &dyn Fn(usize, &str) -> String,
    ) -> HashMap<SymbolId, String> {
        let mut m = self.symbols.clone();
        for (k, inp) in inputs.iter().enumerate() {
            m.insert(inp.symbol, input(k, &self.inputs[k]));
        }
        m
    }
}
