//! What the generated code and the listing compute once instead of on every path or every
//! branch: the same [`Program`] with its values unchanged, rewritten in three passes.
//!
//! 1. **Sines and cosines of the solved joints**: `sin(u)` and `cos(u)` of an unknown u solved
//!    by step k are read, in the steps after k, through the intermediates `Su = sin(u)`,
//!    `Cu = cos(u)` that open step k + 1 (as SYMORO+ writes `S1=sin(t1)`): computed once per
//!    path instead of in every expression.
//! 2. **Hoisting**: an intermediate moves to the earliest step where everything it reads is
//!    known — the unknowns of the steps before, and, for a guard's symbol, the guard's clamp
//!    (it stays after the guard of step g that clamps what it reads, i.e. in a step > g). A
//!    step's intermediates are computed on every path through the branches of the steps
//!    before it: one that does not depend on those branches is computed once, outside their
//!    loops.
//! 3. **Common subexpressions** of the intermediates of one step (and of the preamble): a
//!    subexpression that two of them read (the graph is hash-consed: a node with two users) is
//!    computed once, as a new intermediate `K{step}_{i}` before its first user.
//! 4. **What the branches share**: a subexpression that two branch values of one step read
//!    (`sqrt(D1)` and `atan2(Y1, 0)` of `atan2(Y1, 0) + atan2(±sqrt(D1), -Z1)`) is computed
//!    once per visit of the step, after its guards (`B{step}_{i}`), instead of in each branch.
//!    Only what cannot raise or divide is moved there (sums, products, positive powers,
//!    atan2, and square roots of a guard's clamped symbol): the branches' nonzero checks guard
//!    the rest.
//!
//! Degenerate cases, polynomial coefficients and values over a root are not moved: they stay
//! under their guards and nonzero checks. Every value is the same expression evaluated in the same
//! order, so the results are those of the program as given.

use std::collections::{HashMap, HashSet};

use robotc_symbolic::{ExprId, Graph, Node, OpCount, SymbolId, SymbolKind, count_ops_tree};

use super::{Named, Program, Solve, Step};

/// Per step, what its branches share (pass 4), computed after its guards.
pub(crate) type Before = Vec<Vec<Named>>;

impl Program<'_> {
    /// `f` of this program with its work shared (module docs of [`self`](super::share)), and
    /// per step what its branches share.
    pub(crate) fn shared<R>(&self, f: impl FnOnce(&Program<'_>, &Before) -> R) -> R {
        let (graph, preamble, mut steps) = share(self);
        let mut g = graph;
        let before: Before = steps.iter_mut().enumerate().map(|(k, s)| branches(&mut g, s, k + 1)).collect();
        f(&Program { graph: &g, preamble, steps, ..self.clone() }, &before)
    }

    /// `f` of this program with its work shared, the values the branches share read through
    /// the symbols that [`Program::operation_count`] counts (module docs of
    /// [`self`](super::share)).
    pub fn with_shared<R>(&self, f: impl FnOnce(&Program<'_>) -> R) -> R {
        self.shared(|p, _| f(p))
    }

    /// The operations of the shared program, each statement counted once as printed (the
    /// listing's `Number of operations`).
    pub fn operation_count(&self) -> OpCount {
        self.shared(|p, before| {
            let mut all = p.expressions();
            all.extend(before.iter().flatten().map(|n| n.expr));
            count_ops_tree(p.graph, &all)
        })
    }
}

/// Pass 4: the values the branches of `s` share, as named values; the branches read them.
fn branches(g: &mut Graph, s: &mut Step, step: usize) -> Vec<Named> {
    let Solve::Branches(bs) = &mut s.solve else { return Vec::new() };
    if bs.len() < 2 {
        return Vec::new();
    }
    let clamped: HashSet<SymbolId> = s.guards.iter().map(|gd| gd.symbol).collect();
    let roots: Vec<ExprId> = bs.iter().flat_map(|b| b.values.iter().copied()).collect();
    let uses = uses(g, &roots);
    let mut map: HashMap<ExprId, ExprId> = HashMap::new();
    let mut out = Vec::new();
    for &r in &roots {
        let mut order = Vec::new();
        post_order(g, r, &mut HashSet::new(), &mut order);
        for e in order {
            if map.contains_key(&e) || uses.get(&e).copied().unwrap_or(0) < 2 || trivial(g, e) || !safe(g, e, &clamped)
            {
                continue;
            }
            let symbol = new_symbol(g, &format!("B{step}_{}", out.len() + 1));
            let expr = rewrite_children(g, e, &map);
            let local = g.sym(symbol);
            map.insert(e, local);
            out.push(Named { name: g.symbol_info(symbol).name.clone(), symbol, expr });
        }
    }
    if !out.is_empty() {
        let mut memo = HashMap::new();
        for b in bs.iter_mut() {
            b.values = b.values.iter().map(|&v| rewrite(g, v, &map, &mut memo)).collect();
        }
    }
    out
}

/// Whether `e` is evaluated without raising or dividing in every language: sums, products,
/// positive powers, atan2, and square roots of a symbol in `clamped`.
fn safe(g: &Graph, e: ExprId, clamped: &HashSet<SymbolId>) -> bool {
    match g.node(e) {
        Node::Num(_) | Node::Pi | Node::Sym(_) => true,
        Node::Sqrt(x) => matches!(g.node(*x), Node::Sym(s) if clamped.contains(s)),
        Node::Pow(_, k) if *k < 0 => false,
        Node::Add(_) | Node::Mul(_) | Node::Pow(..) | Node::Atan2(..) | Node::Sign(_) => {
            g.children(e).into_iter().all(|c| safe(g, c, clamped))
        }
        Node::Sin(_) | Node::Cos(_) => false,
    }
}

/// The number of users of each node under `roots` (a root counts as one).
fn uses(g: &Graph, roots: &[ExprId]) -> HashMap<ExprId, usize> {
    let mut uses: HashMap<ExprId, usize> = HashMap::new();
    let mut seen: HashSet<ExprId> = HashSet::new();
    let mut stack = roots.to_vec();
    while let Some(e) = stack.pop() {
        *uses.entry(e).or_default() += 1;
        if seen.insert(e) {
            stack.extend(g.children(e));
        }
    }
    uses
}

/// The graph, preamble and steps of `p` with its work shared (passes 1–3).
fn share(p: &Program<'_>) -> (Graph, Vec<Named>, Vec<Step>) {
    let mut g = p.graph.clone();
    let mut steps = trig(&mut g, p);
    hoist(&g, p, &mut steps);
    let mut preamble = p.preamble.clone();
    common(&mut g, &mut preamble, 0);
    for (k, s) in steps.iter_mut().enumerate() {
        common(&mut g, &mut s.intermediates, k + 1);
    }
    (g, preamble, steps)
}

/// A symbol named `base` (or `base_`, … when taken) of kind intermediate.
fn new_symbol(g: &mut Graph, base: &str) -> SymbolId {
    let mut name = base.to_string();
    while g.symbol_by_name(&name).is_some() {
        name.push('_');
    }
    g.symbol(&name, SymbolKind::INTERMEDIATE)
}

/// Pass 1: the steps with `sin(u)`, `cos(u)` read through `Su`, `Cu` after u's step.
fn trig(g: &mut Graph, p: &Program<'_>) -> Vec<Step> {
    let reached = reached(g, &p.expressions());
    // per unknown: (node, local symbol, the local's expression)
    let mut per_unknown: Vec<Vec<(ExprId, SymbolId, ExprId)>> = vec![Vec::new(); p.unknowns.len()];
    for (u, unknown) in p.unknowns.iter().enumerate() {
        let Some(x) = g.lookup(&Node::Sym(unknown.symbol)) else { continue };
        let suffix = unknown.name.trim_start_matches(['t', 'q', 'T', 'Q']);
        let suffix = if !suffix.is_empty() && suffix.chars().all(|c| c.is_ascii_digit()) {
            suffix.to_string()
        } else {
            unknown.name.clone()
        };
        for (node, prefix) in [(Node::Sin(x), "S"), (Node::Cos(x), "C")] {
            let Some(e) = g.lookup(&node).filter(|e| reached.contains(e)) else { continue };
            let symbol = new_symbol(g, &format!("{prefix}{suffix}"));
            let local = g.sym(symbol);
            per_unknown[u].push((e, symbol, local));
        }
    }
    let mut map: HashMap<ExprId, ExprId> = HashMap::new();
    let mut steps: Vec<Step> = Vec::new();
    let mut opening: Vec<Named> = Vec::new();
    for s in &p.steps {
        let mut memo = HashMap::new();
        let mut rw = |e: ExprId| rewrite(g, e, &map, &mut memo);
        let mut t = s.clone();
        for n in &mut t.intermediates {
            n.expr = rw(n.expr);
        }
        if let Some(f) = &mut t.free {
            f.zero = f.zero.iter().map(|&z| rw(z)).collect();
        }
        match &mut t.solve {
            Solve::Branches(bs) => {
                for b in bs {
                    b.nonzero = b.nonzero.iter().map(|(e, x)| (rw(*e), x.clone())).collect();
                    b.values = b.values.iter().map(|&e| rw(e)).collect();
                }
            }
            Solve::Roots(r) => {
                r.coefficients = r.coefficients.iter().map(|&e| rw(e)).collect();
                r.nonzero = r.nonzero.iter().map(|(e, x)| (rw(*e), x.clone())).collect();
                r.values = r.values.iter().map(|&e| rw(e)).collect();
            }
        }
        t.intermediates.splice(0..0, std::mem::take(&mut opening));
        for &u in &s.solves {
            for &(e, symbol, local) in &per_unknown[u] {
                map.insert(e, local);
                opening.push(Named { name: g.symbol_info(symbol).name.clone(), symbol, expr: e });
            }
        }
        steps.push(t);
    }
    steps
}

/// Pass 2: each intermediate in the earliest step where what it reads is known.
fn hoist(g: &Graph, p: &Program<'_>, steps: &mut [Step]) {
    // the step after which a symbol is usable: an unknown after its step, a guard's symbol
    // after its guard; an intermediate where it lands
    let mut ready: HashMap<SymbolId, usize> = HashMap::new();
    for (k, s) in steps.iter().enumerate() {
        for &u in &s.solves {
            ready.insert(p.unknowns[u].symbol, k + 1);
        }
    }
    let guarded: HashMap<SymbolId, usize> =
        steps.iter().enumerate().flat_map(|(k, s)| s.guards.iter().map(move |gd| (gd.symbol, k + 1))).collect();
    let mut target: Vec<Vec<Named>> = vec![Vec::new(); steps.len()];
    for (k, s) in steps.iter().enumerate() {
        for n in &s.intermediates {
            let reads = symbols_of(g, n.expr);
            let at = reads.iter().filter_map(|s| ready.get(s)).copied().max().unwrap_or(0).min(k);
            ready.insert(n.symbol, guarded.get(&n.symbol).copied().unwrap_or(at));
            target[at].push(n.clone());
        }
    }
    for (s, t) in steps.iter_mut().zip(target) {
        s.intermediates = t;
    }
}

/// Pass 3: the subexpressions two of `named` read, as intermediates before their first user.
fn common(g: &mut Graph, named: &mut Vec<Named>, step: usize) {
    let roots: Vec<ExprId> = named.iter().map(|n| n.expr).collect();
    let uses = uses(g, &roots);
    let shared = |g: &Graph, e: ExprId| uses.get(&e).copied().unwrap_or(0) >= 2 && !trivial(g, e);
    let mut map: HashMap<ExprId, ExprId> = HashMap::new();
    let mut out: Vec<Named> = Vec::new();
    let mut count = 0;
    for n in named.drain(..) {
        let mut order = Vec::new();
        post_order(g, n.expr, &mut HashSet::new(), &mut order);
        for e in order {
            if e == n.expr || map.contains_key(&e) || !shared(g, e) {
                continue;
            }
            count += 1;
            let symbol = new_symbol(g, &format!("K{step}_{count}"));
            let expr = rewrite_children(g, e, &map);
            let local = g.sym(symbol);
            map.insert(e, local);
            out.push(Named { name: g.symbol_info(symbol).name.clone(), symbol, expr });
        }
        let expr = match map.get(&n.expr) {
            Some(&local) => local,
            None => rewrite_children(g, n.expr, &map),
        };
        if shared(g, n.expr) && !map.contains_key(&n.expr) {
            // a later intermediate that reads the same value reads this one
            let local = g.sym(n.symbol);
            map.insert(n.expr, local);
        }
        out.push(Named { expr, ..n });
    }
    *named = out;
}

/// A symbol, a number, π, or a number times one of those: not worth a name.
fn trivial(g: &Graph, e: ExprId) -> bool {
    let leaf = |e: ExprId| matches!(g.node(e), Node::Num(_) | Node::Pi | Node::Sym(_));
    match g.node(e) {
        Node::Mul(fs) => fs.len() == 2 && fs.iter().all(|&f| leaf(f)),
        _ => leaf(e),
    }
}

/// The nodes under `e` (itself last), children before parents, each once.
fn post_order(g: &Graph, e: ExprId, seen: &mut HashSet<ExprId>, out: &mut Vec<ExprId>) {
    if !seen.insert(e) {
        return;
    }
    for c in g.children(e) {
        post_order(g, c, seen, out);
    }
    out.push(e);
}

/// Every node under `roots`.
fn reached(g: &Graph, roots: &[ExprId]) -> HashSet<ExprId> {
    let mut seen = HashSet::new();
    let mut stack = roots.to_vec();
    while let Some(e) = stack.pop() {
        if seen.insert(e) {
            stack.extend(g.children(e));
        }
    }
    seen
}

/// The symbols `e` reads.
fn symbols_of(g: &Graph, e: ExprId) -> Vec<SymbolId> {
    reached(g, &[e]).into_iter().filter_map(|n| if let Node::Sym(s) = g.node(n) { Some(*s) } else { None }).collect()
}

/// `e` with its children's subtrees rewritten by `map` (`e` itself kept).
fn rewrite_children(g: &mut Graph, e: ExprId, map: &HashMap<ExprId, ExprId>) -> ExprId {
    let kids = g.children(e);
    let mut memo = HashMap::new();
    let mapped: Vec<ExprId> = kids.iter().map(|&c| rewrite(g, c, map, &mut memo)).collect();
    if mapped == kids {
        return e;
    }
    let m: HashMap<ExprId, ExprId> = kids.into_iter().zip(mapped).collect();
    g.rebuild_with(e, |c| m[&c])
}

/// `e` with the nodes of `map` replaced (`memo`: what is done).
fn rewrite(g: &mut Graph, e: ExprId, map: &HashMap<ExprId, ExprId>, memo: &mut HashMap<ExprId, ExprId>) -> ExprId {
    if let Some(&r) = map.get(&e).or_else(|| memo.get(&e)) {
        return r;
    }
    let kids = g.children(e);
    let mapped: Vec<ExprId> = kids.iter().map(|&c| rewrite(g, c, map, memo)).collect();
    let r = if mapped == kids {
        e
    } else {
        let m: HashMap<ExprId, ExprId> = kids.into_iter().zip(mapped).collect();
        g.rebuild_with(e, |c| m[&c])
    };
    memo.insert(e, r);
    r
}
