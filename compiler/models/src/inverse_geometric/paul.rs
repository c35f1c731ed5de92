//! Paul's method (2.3.3–2.3.5, 5.5.6): the equations (2.11), recognised and solved by the
//! types of table 2.1 ([`super::equations`]).
//!
//! With U0 = F1 … Fm ([`Problem::factors`], one unknown in each Fk), the equations are
//! - forward (2.11): Uj = Fj⁻¹ … F1⁻¹ U0 = F(j+1) … Fm, j = 0 … m−1 (elements `Uj(r,s)`);
//! - backward: U0 Fm⁻¹ … F(m−j+1)⁻¹ = F1 … F(m−j), j = 1 … m−1 (elements `UBj(r,s)`);
//! - mixed, as SYMORO+ mixes the two directions: Fi⁻¹ … F1⁻¹ U0 Fm⁻¹ … F(m−j+1)⁻¹ =
//!   F(i+1) … F(m−j) (elements `Ui,Bj(r,s)`);
//! - the squared distance between the origins of frames i+1 and k, when joint i+1 is revolute
//!   (its translation does not depend on its angle), measured in frame 0:
//!   ‖P(U0 Fm⁻¹ … F(k+1)⁻¹) − P(F1 … F(i+1))‖² = ‖P(F(i+2) … Fk)‖² (`‖Ui,Bj(·,4)‖²`): the sum
//!   of the squares of the three position equations, which gives the elbow of an arm in one
//!   equation of type 2, 9 or 10 (as types 6 and 8 do for two equations);
//!
//! rows 1 to 3, the columns of the vectors [`Problem::satisfy`] asks for; backward and mixed
//! equations only when every vector is satisfied (a postmultiplication mixes the columns, 5.5.6
//! remark 1). At each stage every equation in at most two joints not yet solved is written as a
//! polynomial in their sines and cosines (and unknown lengths), its coefficients over U0, the
//! parameters and the joints already solved; a coefficient is zero when it vanishes at random
//! configurations of the chain (U0 made by the chain itself, so identities of rotations count).
//! Recognised, in this order of preference:
//! 1. a unique value: type 1 (X r = Y); type 3 (two independent equations linear in Sθ, Cθ:
//!    X1 Sθ = Y1 and X2 Cθ = Y2, or any pair with a nonzero determinant), a pair with numeric
//!    coefficients of Sθ and Cθ (a constant determinant: no singular case) first;
//! 2. two values from one equation: type 2 with Z = 0 (θ and θ + π, the joint free when
//!    X = Y = 0: a singular wrist), then types 9 (X Cθ = Y) and 10 (X Sθ = Y), then type 2;
//! 3. two values from two equations in two unknowns: type 4 (X1 r Sθ = Y1, X2 r Cθ = Y2),
//!    type 5 (X1 Sθ = Y1 + Z1 r, X2 Cθ = Y2 + Z2 r), then types 6, 7 and 8: two equations
//!    linear in (Sθj, Cθj) whose matrix has orthogonal rows of equal norm; the sum of their
//!    squares eliminates θj and leaves type 2 in θi;
//!
//! and among equals the one with the smallest coefficients. Sums of angles (C23 across
//! parallel axes) need no special case: sines and cosines of sums are expanded before the
//! coefficients are read, and contracted again in the intermediates. The first complete
//! sequence is checked numerically at random configurations: every solution must reproduce U0
//! (the vectors satisfied) and the configuration must be among them; a sequence that gives a
//! spurious solution (a two-valued equation whose other value another equation excludes) is
//! dropped and the next candidates are tried (a bounded search: at most 4 candidates
//! per stage, 40 complete sequences).
//!
//! Refused: a stage where no equation of these types isolates a joint, naming the joints left,
//! the joints solved and the equations tried: a general 6R (hint `--model rag`), or a chain of
//! fewer than six joints whose satisfied vectors do not fix them all (hint `--satisfy`); and a
//! chain whose sequences all fail the numeric check.

use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph, Node, SymbolId, contract_trig};

use super::equations::collect::{Monomial, Poly, Probes, Var, collect, collect_expanded, expanded, reads};
use super::equations::{Context, Form, Linear};
use super::solve::wrap;
use super::{ClosedForm, Elements, Method, Problem, Refusal, Step, Unknown};
use crate::geometric::Mat4;

/// The most complete sequences checked before giving up.
const LEAVES: usize = 40;

/// The candidates tried at each stage.
const WIDTH: usize = 4;

/// The simplest equations in two unknowns combined into pairs.
const PAIRED_TWO: usize = 8;

/// The simplest equations read for each set of unknowns left.
const PER_SET: usize = 48;

/// The simplest equations of each unknown (or pair of unknowns) combined into pairs.
const PAIRED: usize = 12;

/// One element equation of (2.11): left = right.
#[derive(Clone, Debug)]
struct Equation {
    left: ExprId,
    right: ExprId,
    /// left − right.
    expr: ExprId,
    /// The unknowns it reads (bit k: `unknowns[k]`).
    reads: u32,
    /// `U1(2,4)` or `UB1(2,4)`.
    source: String,
    /// The unknowns each side reads.
    left_reads: u32,
    right_reads: u32,
    /// The operations of `expr`: its simplicity.
    size: usize,
    /// `expr` expanded, once needed.
    expanded: Option<ExprId>,
}

/// A candidate step.
#[derive(Clone, Debug)]
struct Candidate {
    form: Form,
    /// The unknowns it gives, in the order of the form's values.
    solves: Vec<usize>,
    equations: Vec<usize>,
    /// (branches, rank, size): lower is better.
    score: (usize, u8, usize),
}

struct Search<'a> {
    problem: &'a Problem,
    g: Graph,
    probes: Probes,
    vars: Vec<Var>,
    equations: Vec<Equation>,
    polys: HashMap<(usize, Vec<usize>), Option<Poly>>,
    /// The eliminations tried: (equations, unknown kept, unknown eliminated).
    eliminations: HashMap<(usize, usize, usize, usize), Option<Candidate>>,
    leaves: usize,
    /// The deepest stage with no candidate: the unknowns solved there.
    stuck: Option<u32>,
    /// Why the last complete sequence failed the numeric check.
    failed: Option<String>,
}

/// The inverse geometric model of `problem` by Paul's method.
pub fn paul(problem: &Problem) -> Result<ClosedForm, Refusal> {
    let probes = Probes::new(problem, 3, 16).ok_or_else(|| Refusal {
        obstacle: format!("the chain of {} cannot be evaluated at random configurations", problem.robot),
        hint: None,
    })?;
    let mut s = Search::new(problem, probes);
    let mut chosen = Vec::new();
    if let Some(model) = s.search(0, &mut chosen) {
        return Ok(model);
    }
    Err(s.refusal())
}

impl<'a> Search<'a> {
    fn new(problem: &'a Problem, probes: Probes) -> Search<'a> {
        let mut g = problem.graph.clone();
        let vars = problem.unknowns.iter().map(|u| Var { symbol: u.symbol, prismatic: u.prismatic }).collect();
        let equations = equations(problem, &mut g);
        Search {
            problem,
            g,
            probes,
            vars,
            equations,
            polys: HashMap::new(),
            eliminations: HashMap::new(),
            leaves: 0,
            stuck: None,
            failed: None,
        }
    }

    fn all(&self) -> u32 {
        (1u32 << self.problem.unknowns.len()) - 1
    }

    fn search(&mut self, solved: u32, chosen: &mut Vec<Candidate>) -> Option<ClosedForm> {
        if solved == self.all() {
            self.leaves += 1;
            return self.check(chosen);
        }
        let candidates = self.candidates(solved);
        if candidates.is_empty() {
            if self.stuck.is_none_or(|s| s.count_ones() < solved.count_ones()) {
                self.stuck = Some(solved);
            }
            return None;
        }
        for c in candidates.into_iter().take(WIDTH) {
            if self.leaves >= LEAVES {
                return None;
            }
            let next = c.solves.iter().fold(solved, |m, &k| m | 1 << k);
            chosen.push(c);
            if let Some(model) = self.search(next, chosen) {
                return Some(model);
            }
            chosen.pop();
        }
        None
    }

    /// The polynomial of equation `e` in the unknowns `over` (in that order), its vanishing
    /// coefficients dropped.
    fn poly(&mut self, e: usize, over: &[usize]) -> Option<Poly> {
        let key = (e, over.to_vec());
        if let Some(p) = self.polys.get(&key) {
            return p.clone();
        }
        let vars: Vec<Var> = over.iter().map(|&k| self.vars[k]).collect();
        let x = match self.equations[e].expanded {
            Some(x) => x,
            None => {
                let x = expanded(&mut self.g, self.equations[e].expr);
                self.equations[e].expanded = Some(x);
                x
            }
        };
        let p = collect_expanded(&mut self.g, x, &vars).map(|mut p| {
            let g = &self.g;
            p.terms.retain(|_, c| !self.probes.is_zero(g, *c));
            p
        });
        self.polys.insert(key, p.clone());
        p
    }

    fn candidates(&mut self, solved: u32) -> Vec<Candidate> {
        let n = self.problem.unknowns.len();
        let mut single: Vec<Vec<(usize, Linear)>> = vec![Vec::new(); n];
        let mut double: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
        // the simplest equations of each set of unknowns left
        let mut groups: HashMap<u32, Vec<usize>> = HashMap::new();
        for (e, eq) in self.equations.iter().enumerate() {
            let open = eq.reads & !solved;
            if open != 0 && open.count_ones() <= 2 {
                groups.entry(open).or_default().push(e);
            }
        }
        let mut eligible: Vec<usize> = Vec::new();
        for (_, mut es) in groups {
            es.sort_by_key(|&e| (self.equations[e].size, e));
            // the simplest, and every one whose sides separate the unknowns solved from the
            // others (the equations of (2.11) as SYMORO+ reads them)
            let separated = |eq: &Equation| {
                (eq.left_reads & !solved == 0 && eq.right_reads & solved == 0)
                    || (eq.right_reads & !solved == 0 && eq.left_reads & solved == 0)
            };
            for (k, e) in es.into_iter().enumerate() {
                if k < PER_SET || separated(&self.equations[e]) {
                    eligible.push(e);
                }
            }
        }
        eligible.sort_unstable();
        for e in eligible {
            let open = self.equations[e].reads & !solved;
            let over: Vec<usize> = (0..n).filter(|&k| open & 1 << k != 0).collect();
            let Some(p) = self.poly(e, &over) else { continue };
            // the unknowns that really occur
            let occurs: Vec<usize> =
                (0..over.len()).filter(|&i| p.terms.keys().any(|m| m[i] != (0, 0))).map(|i| over[i]).collect();
            match occurs.as_slice() {
                [k] => {
                    let p =
                        if over.len() == 1 { p } else { self.poly(e, &[*k]).expect("a polynomial in fewer unknowns") };
                    if let Some(l) = linear(&mut self.g, &p) {
                        single[*k].push((e, l));
                    }
                }
                [a, b] => double.entry((*a, *b)).or_default().push(e),
                _ => {}
            }
        }
        let mut out = Vec::new();
        for eqs in &mut single {
            // the simplest, and every one with numeric coefficients of S and C (a pair of them
            // has a constant determinant: no singular case)
            let mut sized: Vec<(bool, usize, usize, Linear)> = eqs
                .iter()
                .map(|&(e, l)| {
                    let numeric = self.g.as_num(l.sin).is_some() && self.g.as_num(l.cos).is_some();
                    (!numeric, self.size(&[l.sin, l.cos, l.rhs]), e, l)
                })
                .collect();
            sized.sort_by_key(|&(_, size, e, _)| (size, e));
            sized.dedup_by_key(|x| x.3);
            let mut kept: Vec<(usize, Linear)> = sized.iter().take(PAIRED).map(|x| (x.2, x.3)).collect();
            for x in sized.iter().skip(PAIRED).filter(|x| !x.0) {
                kept.push((x.2, x.3));
            }
            *eqs = kept;
        }
        for (k, eqs) in single.iter().enumerate() {
            let prismatic = self.vars[k].prismatic;
            for (i, &(e, l)) in eqs.iter().enumerate() {
                if prismatic {
                    let size = self.size(&[l.sin, l.rhs]);
                    out.push(Candidate {
                        form: Form::Length(l),
                        solves: vec![k],
                        equations: vec![e],
                        score: (1, 0, size),
                    });
                    continue;
                }
                let form = Form::Angle(l);
                let rank = match form.kind(&self.g) {
                    2 if is_zero(&self.g, l.rhs) => 2,
                    2 => 4,
                    _ => 3,
                };
                let size = self.size(&[l.sin, l.cos, l.rhs]);
                out.push(Candidate { form, solves: vec![k], equations: vec![e], score: (2, rank, size) });
                for &(f, m) in &eqs[i + 1..] {
                    let p = self.g.mul2(l.sin, m.cos);
                    let q = self.g.mul2(m.sin, l.cos);
                    let det = self.g.sub(p, q);
                    if self.probes.is_zero(&self.g, det) {
                        continue;
                    }
                    let constant = self.probes.values(&self.g, det).windows(2).all(|w| (w[0] - w[1]).abs() <= 1e-9);
                    let size = self.size(&[l.sin, l.cos, l.rhs, m.sin, m.cos, m.rhs]);
                    out.push(Candidate {
                        form: Form::Pair(l, m),
                        solves: vec![k],
                        equations: vec![e, f],
                        score: (1, if constant { 0 } else { 1 }, size),
                    });
                }
            }
        }
        out.sort_by_key(|c| c.score);
        if out.len() >= WIDTH {
            return out;
        }
        let mut pairs: Vec<((usize, usize), Vec<usize>)> = double.into_iter().collect();
        pairs.sort();
        for ((a, b), mut eqs) in pairs {
            eqs.sort_by_key(|&e| self.equations[e].size);
            eqs.truncate(PAIRED_TWO);
            for i in 0..eqs.len() {
                for &f in &eqs[i + 1..] {
                    let e = eqs[i];
                    match (self.vars[a].prismatic, self.vars[b].prismatic) {
                        (false, false) => {
                            for (u, v) in [(a, b), (b, a)] {
                                let key = (e, f, u, v);
                                let c = match self.eliminations.get(&key) {
                                    Some(c) => c.clone(),
                                    None => {
                                        let c = self.eliminate(e, f, u, v);
                                        self.eliminations.insert(key, c.clone());
                                        c
                                    }
                                };
                                out.extend(c);
                            }
                        }
                        (false, true) => out.extend(self.prismatic_pair(e, f, a, b)),
                        (true, false) => out.extend(self.prismatic_pair(e, f, b, a)),
                        (true, true) => {}
                    }
                }
            }
        }
        out.sort_by_key(|c| c.score);
        out
    }

    /// Types 6, 7, 8: eliminates `v` from equations `e`, `f`, leaving type 2 in `u`.
    fn eliminate(&mut self, e: usize, f: usize, u: usize, v: usize) -> Option<Candidate> {
        let p1 = self.poly(e, &[u, v])?;
        let p2 = self.poly(f, &[u, v])?;
        let su = self.vars[u].symbol;
        let [a1, b1, c1] = self.split(&p1, su)?;
        let [a2, b2, c2] = self.split(&p2, su)?;
        let g = &mut self.g;
        let n1 = norm2(g, a1, b1);
        let n2 = norm2(g, a2, b2);
        let dn = g.sub(n1, n2);
        let p = g.mul2(a1, a2);
        let q = g.mul2(b1, b2);
        let dot = g.add2(p, q);
        if !self.probes.is_zero(&self.g, dn) || !self.probes.is_zero(&self.g, dot) || self.probes.is_zero(&self.g, n1) {
            return None;
        }
        // (a S + b C)² summed over both rows is a1² + b1², so c1² + c2² = a1² + b1²
        let g = &mut self.g;
        let cc = norm2(g, c1, c2);
        let eq = g.sub(cc, n1);
        let vars = [self.vars[u]];
        let mut p = collect(&mut self.g, eq, &vars)?;
        let gg = &self.g;
        p.terms.retain(|_, c| !self.probes.is_zero(gg, *c));
        let l = linear(&mut self.g, &p)?;
        let g = &self.g;
        let kind = if [a1, b1, a2, b2].iter().any(|&x| reads(g, x, &[su])) {
            8
        } else if (is_zero(g, a1) && is_zero(g, b2)) || (is_zero(g, b1) && is_zero(g, a2)) {
            6
        } else {
            7
        };
        let size = self.size(&[l.sin, l.cos, l.rhs]);
        Some(Candidate { form: Form::Eliminated(kind, l), solves: vec![u], equations: vec![e, f], score: (2, 7, size) })
    }

    /// An equation a Sv + b Cv + c = 0 (v the second unknown of the polynomial) as [a, b, c]
    /// over the first unknown's symbol `su`; `None` when it is not linear in (Sv, Cv).
    fn split(&mut self, p: &Poly, su: SymbolId) -> Option<[ExprId; 3]> {
        let g = &mut self.g;
        let x = g.sym(su);
        let (s, c) = (g.sin(x), g.cos(x));
        let mut parts: [Vec<ExprId>; 3] = Default::default();
        for (m, &coef) in &p.terms {
            let slot = match m[1] {
                (1, 0) => 0,
                (0, 1) => 1,
                (0, 0) => 2,
                _ => return None,
            };
            let (ks, kc) = m[0];
            let mut fs = vec![coef];
            fs.extend(std::iter::repeat_n(s, ks as usize));
            fs.extend(std::iter::repeat_n(c, kc as usize));
            let t = g.mul(&fs);
            parts[slot].push(t);
        }
        Some(parts.map(|ts| g.add(&ts)))
    }

    /// Types 4 and 5 in the angle `t` and the length `r` from equations `e`, `f`.
    fn prismatic_pair(&mut self, e: usize, f: usize, t: usize, r: usize) -> Option<Candidate> {
        let p1 = self.poly(e, &[t, r])?;
        let p2 = self.poly(f, &[t, r])?;
        let shape = |p: &Poly| -> Option<(u8, bool)> {
            let ms: Vec<&Monomial> = p.terms.keys().filter(|m| **m != vec![(0, 0), (0, 0)]).collect();
            let has = |m: [(u8, u8); 2]| ms.iter().any(|x| x.as_slice() == m);
            let only = |allowed: &[[(u8, u8); 2]]| ms.iter().all(|x| allowed.iter().any(|a| x.as_slice() == a));
            const S: (u8, u8) = (1, 0);
            const C: (u8, u8) = (0, 1);
            const O: (u8, u8) = (0, 0);
            const R: (u8, u8) = (1, 0);
            if only(&[[S, R]]) && has([S, R]) {
                Some((4, true))
            } else if only(&[[C, R]]) && has([C, R]) {
                Some((4, false))
            } else if only(&[[S, O], [O, R]]) && has([S, O]) && has([O, R]) {
                Some((5, true))
            } else if only(&[[C, O], [O, R]]) && has([C, O]) && has([O, R]) {
                Some((5, false))
            } else {
                None
            }
        };
        let (k1, s1) = shape(&p1)?;
        let (k2, s2) = shape(&p2)?;
        if k1 != k2 || s1 == s2 {
            return None;
        }
        let (ps, pc) = if s1 { (&p1, &p2) } else { (&p2, &p1) };
        let g = &mut self.g;
        let konst = |g: &mut Graph, p: &Poly| {
            let c = p.coefficient(g, &[(0, 0), (0, 0)]);
            g.neg(c)
        };
        let (ys, yc) = (konst(g, ps), konst(g, pc));
        let form = if k1 == 4 {
            let xs = ps.coefficient(g, &[(1, 0), (1, 0)]);
            let xc = pc.coefficient(g, &[(0, 1), (1, 0)]);
            let zero = g.int(0);
            Form::Type4(Linear { sin: xs, cos: zero, rhs: ys }, Linear { sin: zero, cos: xc, rhs: yc })
        } else {
            let xs = ps.coefficient(g, &[(1, 0), (0, 0)]);
            let xc = pc.coefficient(g, &[(0, 1), (0, 0)]);
            let zs = ps.coefficient(g, &[(0, 0), (1, 0)]);
            let zc = pc.coefficient(g, &[(0, 0), (1, 0)]);
            let (zs, zc) = (g.neg(zs), g.neg(zc));
            Form::Type5([xs, ys, zs], [xc, yc, zc])
        };
        let rank = if k1 == 4 { 5 } else { 6 };
        Some(Candidate { form, solves: vec![t, r], equations: vec![e, f], score: (2, rank, 0) })
    }

    /// The number of operations of `exprs`: a measure of their simplicity.
    fn size(&self, exprs: &[ExprId]) -> usize {
        let c = robotc_symbolic::count_ops(&self.g, exprs);
        (c.add + c.mul) as usize
    }

    /// The model of `chosen`, if it passes the numeric check.
    fn check(&mut self, chosen: &[Candidate]) -> Option<ClosedForm> {
        let model = self.build(chosen);
        match verify(self.problem, &self.probes, &model) {
            Ok(()) => Some(model),
            Err(why) => {
                self.failed = Some(why);
                None
            }
        }
    }

    fn build(&self, chosen: &[Candidate]) -> ClosedForm {
        let problem = self.problem;
        let mut g = self.g.clone();
        let mut steps = Vec::new();
        for (k, c) in chosen.iter().enumerate() {
            let names: Vec<String> = c.solves.iter().map(|&u| problem.unknowns[u].name.clone()).collect();
            let sources: Vec<&str> = c.equations.iter().map(|&e| self.equations[e].source.as_str()).collect();
            let mut source = sources.join(", ");
            if let Form::Eliminated(..) = c.form {
                let v = self.equations[c.equations[0]].reads & !c.solves.iter().fold(0, |m, &u| m | 1 << u);
                let others: Vec<&str> = (0..problem.unknowns.len())
                    .filter(|&j| v & 1 << j != 0 && !chosen[..k].iter().any(|p| p.solves.contains(&j)))
                    .map(|j| problem.unknowns[j].name.as_str())
                    .collect();
                source = format!("{source} ({} eliminated)", others.join(", "));
            }
            let cx = Context { step: k + 1, names: &names, free_index: c.solves[0], source: &source };
            let parts = c.form.solve(&mut g, &cx);
            let equations = c.equations.iter().map(|&e| (self.equations[e].left, self.equations[e].right)).collect();
            steps.push(Step {
                solves: c.solves.clone(),
                equation: parts.equation,
                source,
                equations,
                intermediates: parts.intermediates,
                guards: parts.guards,
                free: parts.free,
                solve: parts.solve,
            });
        }
        let backward = problem.satisfy == Elements::ALL;
        let mut notes = vec![format!(
            "Paul's method: the {} equations (2.11), elements of {}",
            if backward { "forward and backward" } else { "forward" },
            problem.satisfy
        )];
        if !problem.known.is_empty() {
            notes.push(format!("held known (2.3.4): {}", problem.known.join(", ")));
        }
        ClosedForm {
            robot: problem.robot.clone(),
            method: Method::Paul,
            graph: g,
            unknowns: problem.unknowns.clone(),
            preamble: problem.preamble.clone(),
            steps,
            notes,
        }
    }

    fn refusal(&self) -> Refusal {
        let names = |mask: u32, want: bool| -> Vec<&str> {
            self.problem
                .unknowns
                .iter()
                .enumerate()
                .filter(|(k, _)| (mask & 1 << k != 0) == want)
                .map(|(_, u)| u.name.as_str())
                .collect()
        };
        let tried = format!(
            "{} elements of the {} equations (2.11), columns {}",
            self.equations.len(),
            if self.problem.satisfy == Elements::ALL { "forward and backward" } else { "forward" },
            self.problem.satisfy
        );
        let hint = Some(if self.problem.unknowns.len() == 6 {
            "the general method solves any 6-DOF chain: `--model rag`".to_string()
        } else {
            format!(
                "{} joints place fewer than the six elements of a pose: satisfy the vectors of U0 they can \
                 place (`--satisfy`, 2.3.5)",
                self.problem.unknowns.len()
            )
        });
        match (self.stuck, &self.failed) {
            (_, Some(why)) if self.stuck.is_none() => Refusal {
                obstacle: format!("no sequence of equations of table 2.1 passes the numeric check ({why})"),
                hint,
            },
            (stuck, _) => {
                let stuck = stuck.unwrap_or(0);
                let after = names(stuck, true);
                let after = if after.is_empty() { String::new() } else { format!(" after {}", after.join(", ")) };
                Refusal {
                    obstacle: format!(
                        "no equation of table 2.1 isolates any of {}{after} ({tried})",
                        names(stuck, false).join(", ")
                    ),
                    hint,
                }
            }
        }
    }
}

/// a² + b².
fn norm2(g: &mut Graph, a: ExprId, b: ExprId) -> ExprId {
    let (a2, b2) = (g.pow(a, 2), g.pow(b, 2));
    g.add2(a2, b2)
}

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| n.is_zero())
}

/// A polynomial in one unknown of degree ≤ 1 in its atoms: X S + Y C = Z (for a length,
/// X r = Z); `None` otherwise or when it does not depend on it.
fn linear(g: &mut Graph, p: &Poly) -> Option<Linear> {
    let zero = g.int(0);
    let mut l = Linear { sin: zero, cos: zero, rhs: zero };
    for (m, &c) in &p.terms {
        let c = contract_trig(g, c);
        match m[0] {
            (1, 0) => l.sin = c,
            (0, 1) => l.cos = c,
            (0, 0) => l.rhs = g.neg(c),
            _ => return None,
        }
    }
    (!is_zero(g, l.sin) || !is_zero(g, l.cos)).then_some(l)
}

/// The element equations of (2.11): for 0 ≤ i < k ≤ m,
/// Fi⁻¹ … F1⁻¹ U0 Fm⁻¹ … F(k+1)⁻¹ = F(i+1) … Fk (k = m: forward `Ui`; i = 0: backward
/// `UB(m−k)`; both: mixed `Ui,B(m−k)`; only k = m when a vector of U0 is not satisfied); and,
/// when P is satisfied and joint i+1 is revolute, the squared distance from the origin of
/// frame i+1 (the translation of F(i+1) does not depend on its angle) to the origin of frame k,
/// measured in frame 0 (rotations keep it):
/// ‖P(U0 Fm⁻¹ … F(k+1)⁻¹) − P(F1 … F(i+1))‖² = ‖P(F(i+2) … Fk)‖², written `‖Ui,B(m−k)(·,4)‖²`.
fn equations(problem: &Problem, g: &mut Graph) -> Vec<Equation> {
    let f = &problem.factors;
    let m = f.len();
    let all = problem.satisfy == Elements::ALL;
    let inv: Vec<Mat4> = f.iter().map(|x| x.rigid_inverse(g)).collect();
    let one = Mat4::identity(g);
    // (name, left, right, i, k, F(i+2) … Fk)
    let mut pairs: Vec<(String, Mat4, Mat4, usize, usize, Mat4)> = Vec::new();
    let mut prefix = vec![one; m + 1]; // prefix[k] = F1 … Fk
    for k in 0..m {
        prefix[k + 1] = prefix[k].mul(g, &f[k]);
    }
    // u0b[k] = U0 Fm⁻¹ … F(k+1)⁻¹
    let mut u0b = vec![problem.desired; m + 1];
    for k in (0..m).rev() {
        u0b[k] = u0b[k + 1].mul(g, &inv[k]);
    }
    let mut pre = one; // Fi⁻¹ … F1⁻¹
    for i in 0..m {
        if i > 0 {
            pre = inv[i - 1].mul(g, &pre);
        }
        let mut right = one;
        let mut tail = one; // F(i+2) … Fk
        for k in i + 1..=m {
            right = right.mul(g, &f[k - 1]);
            if k > i + 1 {
                tail = tail.mul(g, &f[k - 1]);
            }
            if !all && k < m {
                continue;
            }
            let left = pre.mul(g, &u0b[k]);
            let name = match (i, m - k) {
                (i, 0) => format!("U{i}"),
                (0, j) => format!("UB{j}"),
                (i, j) => format!("U{i},B{j}"),
            };
            pairs.push((name, left, right, i, k, tail));
        }
    }
    let symbols: Vec<SymbolId> = problem.unknowns.iter().map(|u| u.symbol).collect();
    let mut out = Vec::new();
    let mut push = |g: &mut Graph, left: ExprId, right: ExprId, source: String| {
        let expr = g.sub(left, right);
        if matches!(g.node(expr), Node::Num(_)) {
            return;
        }
        let ops = |g: &Graph, e: ExprId| {
            let c = robotc_symbolic::count_ops(g, &[e]);
            (c.add + c.mul) as usize
        };
        let size = ops(g, expr);
        let mask_of = |g: &Graph, e: ExprId| {
            symbols.iter().enumerate().fold(0u32, |m, (k, &s)| if reads(g, e, &[s]) { m | 1 << k } else { m })
        };
        let (left_reads, right_reads) = (mask_of(g, left), mask_of(g, right));
        out.push(Equation {
            left,
            right,
            expr,
            reads: left_reads | right_reads,
            left_reads,
            right_reads,
            source,
            size,
            expanded: None,
        });
    };
    for (name, l, r, i, k, tail) in pairs {
        for row in 0..3 {
            for col in (0..4).filter(|&s| problem.satisfy.column(s)) {
                push(g, l.get(row, col), r.get(row, col), format!("{name}({},{})", row + 1, col + 1));
            }
        }
        if problem.satisfy.p && !problem.unknowns[i].prismatic {
            let origin: Vec<ExprId> = (0..3).map(|row| prefix[i + 1].get(row, 3)).collect();
            if origin.iter().any(|&o| reads(g, o, &[symbols[i]])) {
                continue;
            }
            let mut ls = Vec::new();
            let mut rs = Vec::new();
            for (row, &o) in origin.iter().enumerate() {
                let d = g.sub(u0b[k].get(row, 3), o);
                ls.push(g.pow(d, 2));
                let t = tail.get(row, 3);
                rs.push(g.pow(t, 2));
            }
            let (ls, rs) = (g.add(&ls), g.add(&rs));
            push(g, ls, rs, format!("‖{name}(·,4)‖²"));
        }
    }
    out
}

/// Every solution at each probe reproduces its U0 (the vectors satisfied) and the probe's
/// configuration is among them.
fn verify(problem: &Problem, probes: &Probes, model: &ClosedForm) -> Result<(), String> {
    let mut m = model.clone();
    m.preamble.clear(); // the probes give U0 itself
    let unknowns: Vec<SymbolId> = problem.unknowns.iter().map(|u| u.symbol).collect();
    for p in &probes.points {
        let values = |s: SymbolId| if unknowns.contains(&s) { None } else { p.values.get(&s).copied() };
        let found = m.solve(&values).map_err(|e| format!("evaluation: {e}"))?;
        let by_name: HashMap<String, f64> =
            p.values.iter().map(|(&s, &v)| (problem.graph.symbol_info(s).name.clone(), v)).collect();
        for s in &found.solutions {
            let u0 = problem.u0_at(&s.values, &|n| by_name.get(n).copied()).map_err(|e| format!("evaluation: {e}"))?;
            for (r, row) in u0.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    if problem.satisfy.column(c) && (x - p.u0[r][c]).abs() > 1e-7 {
                        return Err(format!("a solution {:?} does not reproduce U0({},{})", s.values, r + 1, c + 1));
                    }
                }
            }
        }
        let hit = found.solutions.iter().any(|s| {
            s.values.iter().zip(&p.q).zip(&problem.unknowns).all(|((a, b), u): ((&f64, &f64), &Unknown)| {
                let d = if u.prismatic { a - b } else { wrap(a - b) };
                d.abs() <= 1e-6
            })
        });
        if !hit {
            return Err(format!("the configuration {:?} is not among the {} solutions", p.q, found.solutions.len()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inverse_geometric::{Request, problem};
    use robotc_ir::{Expr, Frame, FrameRole, JointVar, Robot, Sigma, Structure};

    /// A planar 2R arm and its tip frame (d = L2): frames j1, j2 revolute, j3 fixed.
    fn planar() -> Robot {
        let frame = |j: usize, d: &str, sigma: Sigma| Frame {
            j,
            name: format!("j{j}"),
            ant: j - 1,
            sigma,
            mu: sigma != Sigma::Fixed,
            role: FrameRole::Tree,
            gamma: Expr::zero(),
            b: Expr::zero(),
            alpha: Expr::zero(),
            d: if d.is_empty() { Expr::zero() } else { Expr::sym(d) },
            theta: if sigma == Sigma::Fixed { Expr::zero() } else { Expr::sym(format!("t{j}")) },
            r: Expr::zero(),
            joint: (sigma != Sigma::Fixed).then(|| JointVar {
                q: format!("t{j}"),
                qp: format!("QP{j}"),
                qdp: format!("QDP{j}"),
            }),
            stiffness: None,
            composite: None,
            limits: Default::default(),
        };
        Robot {
            name: "Planar".into(),
            structure: Structure::Tree,
            frames: vec![frame(1, "", Sigma::Revolute), frame(2, "L1", Sigma::Revolute), frame(3, "L2", Sigma::Fixed)],
            links: vec![],
            loops: vec![],
            params: vec![],
            gravity: Default::default(),
            base: Default::default(),
        }
    }

    /// The equation of type 2 that an elimination leaves holds at every probe.
    fn holds(s: &Search, c: &Candidate) {
        let Form::Eliminated(_, l) = c.form else { panic!("not an elimination: {:?}", c.form) };
        let u = s.problem.unknowns[c.solves[0]].symbol;
        let x = s.g.clone();
        for (k, p) in s.probes.points.iter().enumerate() {
            let v = |e: ExprId| robotc_symbolic::evaluate(&x, &[e], &|y| p.values.get(&y).copied()).unwrap()[0];
            let q = p.values[&u];
            let r = v(l.sin) * q.sin() + v(l.cos) * q.cos() - v(l.rhs);
            assert!(r.abs() < 1e-9, "probe {k}: residual {r}");
        }
    }

    #[test]
    fn two_equations_in_two_angles_eliminate_to_one_of_type_2() {
        let robot = planar();
        let request = Request { terminal: Some(3), satisfy: Some(Elements::parse("P").unwrap()), ..Default::default() };
        let p = problem(&robot, &request).unwrap();
        let probes = Probes::new(&p, 3, 5).unwrap();
        let mut s = Search::new(&p, probes);
        let find = |s: &Search, source: &str| s.equations.iter().position(|e| e.source == source).unwrap();
        // L1 C1 + L2 C12 = PX, L1 S1 + L2 S12 = PY: t1 eliminated, type 8 in t2
        let (e, f) = (find(&s, "U0(1,4)"), find(&s, "U0(2,4)"));
        let c = s.eliminate(e, f, 1, 0).expect("type 8");
        assert!(matches!(c.form, Form::Eliminated(8, _)), "{:?}", c.form);
        holds(&s, &c);
        // C1 PX + S1 PY − L1 = L2 C2, −S1 PX + C1 PY = L2 S2: t2 eliminated, type 6 in t1
        let (e, f) = (find(&s, "U1(1,4)"), find(&s, "U1(2,4)"));
        let c = s.eliminate(e, f, 0, 1).expect("type 6");
        assert!(matches!(c.form, Form::Eliminated(6, _)), "{:?}", c.form);
        holds(&s, &c);
        // the whole model: two solutions (elbow up, elbow down), checked at the probes
        let model = paul(&p).unwrap();
        assert_eq!(model.generic_count(), 2);
    }
}
