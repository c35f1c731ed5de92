//! The optimizer: select outputs, drop what they do not use, turn every shared non-trivial
//! node into a named intermediate variable, and list the assignments in computation order.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::count::{OpCount, count_ops_tree};
use crate::eval::{reachable, reached};
use crate::graph::{ExprId, Graph, Node, SymbolId, SymbolKind};

/// Whether `name` is selected by `pattern`: an exact name, a prefix ending in `*` (`GAM*`,
/// `T0T6*`), or `*` for everything.
pub fn matches(pattern: &str, name: &str) -> bool {
    match pattern.strip_suffix('*') {
        Some(prefix) => name.starts_with(prefix),
        None => pattern == name,
    }
}

/// One line of the optimized listing: `name = expr`.
#[derive(Clone, Debug, PartialEq)]
pub struct Assignment {
    /// The variable assigned.
    pub name: String,
    /// For an intermediate, the symbol (of kind [`SymbolKind::INTERMEDIATE`]) that later
    /// assignments use to refer to it; `None` for an output.
    pub symbol: Option<SymbolId>,
    /// The value: an expression over the caller's symbols and earlier intermediates.
    pub expr: ExprId,
}

/// The result of [`optimize`].
#[derive(Clone, Debug, PartialEq)]
pub struct Optimized {
    /// Intermediates (in topological order), then the selected outputs (in the caller's order).
    pub assignments: Vec<Assignment>,
    /// The number of leading assignments that are intermediates.
    pub intermediates: usize,
    /// The cost of the selected outputs as independent trees (the naive, expanded cost).
    pub before: OpCount,
    /// The cost of the assignments (each shared node computed once).
    pub after: OpCount,
    /// Patterns that selected no output.
    pub unmatched: Vec<String>,
}

impl Optimized {
    /// The output assignments.
    pub fn outputs(&self) -> &[Assignment] {
        &self.assignments[self.intermediates..]
    }

    /// The listing `name = expr`, one assignment a line.
    pub fn listing(&self, graph: &Graph) -> String {
        let mut s = String::new();
        for a in &self.assignments {
            s.push_str(&format!("{} = {}\n", a.name, graph.display(a.expr)));
        }
        s
    }
}

/// The naming hook of [`Options`]: the name of an intermediate for a node, if the caller has one.
pub type NamingHook<'a> = dyn FnMut(&Graph, ExprId) -> Option<String> + 'a;

/// Options of [`optimize`].
pub struct Options<'a> {
    /// The prefix of default intermediate names (`X` gives `X1, X2, …`).
    pub prefix: &'a str,
    /// The naming hook: called for every non-trivial node the selected outputs use (in
    /// topological order); `Some(name)` makes the node an intermediate with that name even if it
    /// is used once (e.g. `S1` for `sin(th1)`). A name already taken falls back to the default.
    pub naming: Option<&'a mut NamingHook<'a>>,
}

impl Default for Options<'_> {
    fn default() -> Self {
        Options { prefix: "X", naming: None }
    }
}

/// A node that is never worth a variable: a constant, π, a symbol, a negation of one factor,
/// or `x⁻¹` (the use site divides by `x`).
fn trivial(g: &Graph, e: ExprId) -> bool {
    match g.node(e) {
        Node::Num(_) | Node::Pi | Node::Sym(_) | Node::Pow(_, -1) => true,
        Node::Mul(fs) => fs.len() == 2 && matches!(g.node(fs[0]), Node::Num(n) if n.is_minus_one()),
        _ => false,
    }
}

/// The sums and products the outputs use, indexed by their smallest element: where
/// [`sub_node`] looks for the sub-sums of a long sum (the moment of a link inside the moment
/// of its antecedent, 3.54).
type SubIndex = FxHashMap<ExprId, Vec<ExprId>>;

fn sub_index(g: &Graph, reachable: &[bool]) -> SubIndex {
    let mut index: SubIndex = FxHashMap::default();
    for (i, &m) in reachable.iter().enumerate() {
        let id = ExprId(i as u32);
        if let (true, Node::Add(items) | Node::Mul(items)) = (m, g.node(id))
            && let Some(&min) = items.iter().min()
        {
            index.entry(min).or_default().push(id);
        }
    }
    index
}

/// Creates, for every used sum of three terms or more, the sum of the terms it shares with the
/// used sum that shares most with it (at least two terms), and enters it in `reachable` and
/// `index`: GAMj = N3j + IAj q̈j and N3,j−1 = … + N3j (3.54, 3.55) share the flattened terms of
/// N3j although no node holds exactly them. [`sub_node`] then finds it; a shared sum that ends
/// up used once is inlined again.
/// The sums that contain the negation of a sum (N2,j−1 = … − N3j under a rotation α = −π/2):
/// `(the sum, the terms that are left)`, keyed by the containing sum.
type NegatedSubs = FxHashMap<ExprId, (ExprId, Vec<ExprId>)>;

fn common_sums(g: &mut Graph, reachable: &mut Vec<bool>, index: &mut SubIndex) -> NegatedSubs {
    let sums: Vec<ExprId> = (0..reachable.len())
        .filter(|&i| reachable[i])
        .map(|i| ExprId(i as u32))
        .filter(|&e| matches!(g.node(e), Node::Add(ts) if ts.len() >= 3))
        .collect();
    let mut by_term: FxHashMap<ExprId, Vec<ExprId>> = FxHashMap::default();
    for &s in &sums {
        if let Node::Add(ts) = g.node(s) {
            for &t in ts.iter() {
                by_term.entry(t).or_default().push(s);
            }
        }
    }
    let mut created: Vec<ExprId> = Vec::new();
    let mut negated: NegatedSubs = FxHashMap::default();
    for &s in &sums {
        let Node::Add(ts) = g.node(s) else { continue };
        let ts: Vec<ExprId> = ts.to_vec();
        let neg: Vec<ExprId> = ts.iter().map(|&t| g.neg(t)).collect();
        let mut shared: FxHashMap<ExprId, u32> = FxHashMap::default();
        for t in &neg {
            let others = by_term.get(t).map(Vec::as_slice).unwrap_or(&[]);
            if others.len() > 64 {
                continue;
            }
            for &o in others.iter().filter(|&&o| o != s) {
                *shared.entry(o).or_default() += 1;
            }
        }
        let Some((&other, &n)) = shared.iter().max_by_key(|&(&o, &n)| (n, std::cmp::Reverse(o))) else { continue };
        if n < 2 {
            continue;
        }
        // S = rest − C with C the sum of the terms of `other` that S holds negated
        let Node::Add(os) = g.node(other) else { continue };
        let in_other: FxHashSet<ExprId> = os.iter().copied().collect();
        type Pairs = Vec<(ExprId, ExprId)>;
        let (common, rest): (Pairs, Pairs) =
            ts.iter().copied().zip(neg.iter().copied()).partition(|(_, m)| in_other.contains(m));
        if common.len() < 2 {
            continue;
        }
        let common: Vec<ExprId> = common.into_iter().map(|(_, m)| m).collect();
        let c = g.add(&common);
        if g.is_negative_form(c) {
            // the other orientation: `other` holds −C, found from its side
            continue;
        }
        negated.insert(s, (c, rest.into_iter().map(|(t, _)| t).collect()));
        created.push(c);
    }
    for &s in &sums {
        let Node::Add(ts) = g.node(s) else { continue };
        let ts: Vec<ExprId> = ts.to_vec();
        let mut shared: FxHashMap<ExprId, u32> = FxHashMap::default();
        for t in &ts {
            let others = by_term.get(t).map(Vec::as_slice).unwrap_or(&[]);
            if others.len() > 64 {
                continue;
            }
            for &o in others.iter().filter(|&&o| o != s) {
                *shared.entry(o).or_default() += 1;
            }
        }
        let Some((&other, &n)) = shared.iter().max_by_key(|&(&o, &n)| (n, std::cmp::Reverse(o))) else { continue };
        if n < 2 {
            continue;
        }
        let Node::Add(os) = g.node(other) else { continue };
        let os: FxHashSet<ExprId> = os.iter().copied().collect();
        let common: Vec<ExprId> = ts.iter().copied().filter(|t| os.contains(t)).collect();
        if common.len() < 2 || common.len() == ts.len() || common.len() == os.len() {
            continue;
        }
        created.push(g.add(&common));
    }
    for c in created {
        if reachable.len() < g.len() {
            reachable.resize(g.len(), false);
        }
        if std::mem::replace(&mut reachable[c.index()], true) {
            continue;
        }
        if let Node::Add(items) = g.node(c)
            && let Some(&min) = items.iter().min()
        {
            index.entry(min).or_default().push(c);
        }
    }
    negated
}

/// The sub-product (sub-sum) of `e` that the arena already has, if any: for `C1*C2*L` when
/// `C1*C2` exists, `(C1*C2, [L])`; for `-2*x*y` when `x*y` does, `(x*y, [-2])`. The largest
/// such subset is taken, one the outputs use (`reachable`) first among equal sizes: all subsets
/// up to 6 elements are tried, else the subsets missing one element, and, at any size, every
/// sum or product of `index` (those the outputs use) whose elements are among `e`'s. A
/// sub-node that ends up used once is simply inlined again.
fn sub_node(g: &Graph, e: ExprId, reachable: &[bool], index: &SubIndex) -> Option<(ExprId, Vec<ExprId>)> {
    let (is_mul, fixed, items): (bool, Vec<ExprId>, Vec<ExprId>) = match g.node(e) {
        Node::Mul(fs) => match g.node(fs[0]) {
            Node::Num(_) => (true, vec![fs[0]], fs[1..].to_vec()),
            _ => (true, vec![], fs.to_vec()),
        },
        Node::Add(ts) => (false, vec![], ts.to_vec()),
        _ => return None,
    };
    let k = items.len();
    let max = if fixed.is_empty() { k.saturating_sub(1) } else { k };
    if max < 2 {
        return None;
    }
    if k >= 64 {
        return None;
    }
    let mut best: Option<(u32, bool, u64, ExprId)> = None;
    {
        // the used sums (products) whose elements all are elements of e
        let position: FxHashMap<ExprId, usize> = items.iter().enumerate().map(|(i, &x)| (x, i)).collect();
        for &x in &items {
            for &c in index.get(&x).map(Vec::as_slice).unwrap_or(&[]).iter().take(256) {
                let sub = match (g.node(c), is_mul) {
                    (Node::Add(ts), false) | (Node::Mul(ts), true) => ts,
                    _ => continue,
                };
                if c == e || sub.len() < 2 || sub.len() > max {
                    continue;
                }
                let Some(mask) = sub.iter().try_fold(0u64, |m, t| position.get(t).map(|&i| m | (1 << i))) else {
                    continue;
                };
                let key = (mask.count_ones(), true);
                if best.is_none_or(|(n, u, _, _)| key > (n, u)) {
                    best = Some((key.0, key.1, mask, c));
                }
            }
        }
    }
    {
        let full: u64 = (1u64 << k) - 1;
        let masks: Vec<u64> = if k <= 6 {
            (0..=full).filter(|m| (2..=max).contains(&(m.count_ones() as usize))).collect()
        } else {
            let mut v: Vec<u64> = (0..k).map(|i| full & !(1 << i)).collect();
            if !fixed.is_empty() {
                v.push(full);
            }
            v
        };
        for mask in masks {
            let sub: Box<[ExprId]> = (0..k).filter(|&i| mask & (1 << i) != 0).map(|i| items[i]).collect();
            let node = if is_mul { Node::Mul(sub) } else { Node::Add(sub) };
            let Some(id) = g.lookup(&node) else { continue };
            if id == e {
                continue;
            }
            let used = reachable.get(id.index()).copied().unwrap_or(false);
            let key = (mask.count_ones(), used);
            if best.is_none_or(|(n, u, _, _)| key > (n, u)) {
                best = Some((key.0, key.1, mask, id));
            }
        }
    }
    let (_, _, mask, id) = best?;
    let mut rest = fixed;
    rest.extend((0..k).filter(|&i| mask & (1 << i) == 0).map(|i| items[i]));
    Some((id, rest))
}

/// The first assignment whose expression holds a non-finite constant (∞, NaN), with that
/// constant: an emitter would write it as `INFINITY` or `NAN`. Costs what the assignments reach
/// (an intermediate is a symbol in the later ones).
pub fn non_finite_constant<'a>(graph: &Graph, assignments: &'a [Assignment]) -> Option<(&'a str, f64)> {
    assignments.iter().find_map(|a| {
        reached(graph, &[a.expr]).into_iter().find_map(|e| match graph.node(e) {
            Node::Num(n) if !n.to_f64().is_finite() => Some((a.name.as_str(), n.to_f64())),
            _ => None,
        })
    })
}

/// Optimizes the outputs selected by `selection` (exact names or `PREFIX*` patterns) among
/// `outputs`:
///
/// 1. only the nodes the selected outputs reach are considered (dead intermediates vanish);
/// 2. a product or sum whose sub-product (sub-sum) exists as a node is computed from it
///    (`C1*C2*L` from `C1*C2`, `-x*y` from `x*y`);
/// 3. every non-trivial node used twice or more, and every node the naming hook names, becomes
///    an intermediate variable (default names `{prefix}1, {prefix}2, …` in topological order);
/// 4. the assignments are listed intermediates first (in dependency order), then the outputs.
///
/// Deterministic: the same graph and outputs give the same listing.
pub fn optimize(
    graph: &mut Graph,
    outputs: &[(String, ExprId)],
    selection: &[&str],
    mut options: Options<'_>,
) -> Optimized {
    let selected: Vec<(String, ExprId)> =
        outputs.iter().filter(|(n, _)| selection.iter().any(|p| matches(p, n))).cloned().collect();
    let unmatched: Vec<String> =
        selection.iter().filter(|p| !outputs.iter().any(|(n, _)| matches(p, n))).map(|p| p.to_string()).collect();
    let roots: Vec<ExprId> = selected.iter().map(|(_, e)| *e).collect();
    let before = count_ops_tree(graph, &roots);

    // effective children: the real ones, or a shared sub-node plus the remaining elements
    let mut mark = reachable(graph, &roots);
    // A non-finite constant (∞, NaN) breaks the identities the sharing relies on (NaN·x is
    // not a product with a sub-product): such outputs are listed without sharing sub-nodes.
    let finite = mark
        .iter()
        .enumerate()
        .all(|(i, &m)| !m || !matches!(graph.node(ExprId(i as u32)), Node::Num(n) if !n.to_f64().is_finite()));
    let mut index = sub_index(graph, &mark);
    let negated = common_sums(graph, &mut mark, &mut index);
    // (computed as the walk below reaches a node: a sub-node the outputs did not use before
    // gets its own sub-node)
    // (sub-node, whether it is subtracted, the remaining elements)
    let mut virt: FxHashMap<ExprId, (ExprId, bool, Vec<ExprId>)> = FxHashMap::default();
    let mut children = |g: &Graph, e: ExprId| -> Vec<ExprId> {
        if !finite {
            return g.children(e);
        }
        let plus = sub_node(g, e, &mark, &index).map(|(sub, rest)| (sub, false, rest));
        let minus = negated.get(&e).map(|(sub, rest)| (*sub, true, rest.clone()));
        // the decomposition that leaves fewer elements
        let best = match (plus, minus) {
            (Some(p), Some(m)) => {
                let used = |x: ExprId| mark.get(x.index()).copied().unwrap_or(false);
                // fewer elements left, then a sub-node the outputs use
                Some(if (m.2.len(), !used(m.0)) < (p.2.len(), !used(p.0)) { m } else { p })
            }
            (p, m) => p.or(m),
        };
        if let Some(v) = best {
            virt.insert(e, v);
        }
        match virt.get(&e) {
            Some((sub, _, rest)) => std::iter::once(*sub).chain(rest.iter().copied()).collect(),
            None => g.children(e),
        }
    };

    // the nodes used (iterative DFS from the roots) and their use counts
    let mut seen: FxHashSet<ExprId> = FxHashSet::default();
    let mut uses: FxHashMap<ExprId, u32> = FxHashMap::default();
    let mut deps: FxHashMap<ExprId, Vec<ExprId>> = FxHashMap::default();
    let mut stack: Vec<ExprId> = Vec::new();
    for &r in &roots {
        *uses.entry(r).or_default() += 1;
        if seen.insert(r) {
            stack.push(r);
        }
        while let Some(e) = stack.pop() {
            let cs = children(graph, e);
            for &c in &cs {
                *uses.entry(c).or_default() += 1;
                if seen.insert(c) {
                    stack.push(c);
                }
            }
            deps.insert(e, cs);
        }
    }
    // topological order, smallest id first among the ready nodes (close to construction order)
    let mut pending: FxHashMap<ExprId, usize> = FxHashMap::default();
    let mut parents: FxHashMap<ExprId, Vec<ExprId>> = FxHashMap::default();
    let mut ready: BinaryHeap<Reverse<ExprId>> = BinaryHeap::new();
    for (&e, cs) in &deps {
        let mut distinct = cs.clone();
        distinct.sort_unstable();
        distinct.dedup();
        for &c in &distinct {
            parents.entry(c).or_default().push(e);
        }
        pending.insert(e, distinct.len());
        if distinct.is_empty() {
            ready.push(Reverse(e));
        }
    }
    let mut order: Vec<ExprId> = Vec::with_capacity(deps.len());
    while let Some(Reverse(e)) = ready.pop() {
        order.push(e);
        for p in parents.get(&e).map(Vec::as_slice).unwrap_or(&[]) {
            let n = pending.get_mut(p).expect("parent is used");
            *n -= 1;
            if *n == 0 {
                ready.push(Reverse(*p));
            }
        }
    }
    debug_assert_eq!(order.len(), deps.len(), "the effective graph is acyclic");

    let mut taken: FxHashSet<String> = FxHashSet::default();
    let mut counter = 0usize;
    let mut new: FxHashMap<ExprId, ExprId> = FxHashMap::default();
    let mut assignments: Vec<Assignment> = Vec::new();
    let free = |g: &Graph, name: &str, taken: &FxHashSet<String>| {
        !taken.contains(name)
            && g.symbol_by_name(name).is_none_or(|s| g.symbol_info(s).kind == SymbolKind::INTERMEDIATE)
    };
    for &id in &order {
        let rebuilt = match virt.get(&id) {
            Some((sub, negated, rest)) => {
                let sub = if *negated { graph.neg(new[sub]) } else { new[sub] };
                let items: Vec<ExprId> = std::iter::once(sub).chain(rest.iter().map(|c| new[c])).collect();
                if matches!(graph.node(id), Node::Mul(_)) { graph.mul(&items) } else { graph.add(&items) }
            }
            None => graph.rebuild_with(id, |c| new[&c]),
        };
        if trivial(graph, id) {
            new.insert(id, rebuilt);
            continue;
        }
        let hooked = options.naming.as_mut().and_then(|f| f(graph, id)).filter(|n| free(graph, n, &taken));
        let name = match hooked {
            Some(n) => Some(n),
            None if uses[&id] >= 2 => loop {
                counter += 1;
                let n = format!("{}{counter}", options.prefix);
                if free(graph, &n, &taken) {
                    break Some(n);
                }
            },
            None => None,
        };
        match name {
            Some(n) if !trivial(graph, rebuilt) => {
                let s = graph.symbol(&n, SymbolKind::INTERMEDIATE);
                taken.insert(n.clone());
                assignments.push(Assignment { name: n, symbol: Some(s), expr: rebuilt });
                let v = graph.sym(s);
                new.insert(id, v);
            }
            _ => {
                new.insert(id, rebuilt);
            }
        }
    }
    let intermediates = assignments.len();
    for (name, e) in &selected {
        assignments.push(Assignment { name: name.clone(), symbol: None, expr: new[e] });
    }
    let after = assignments.iter().fold(OpCount::default(), |acc, a| acc + count_ops_tree(graph, &[a.expr]));
    Optimized { assignments, intermediates, before, after, unmatched }
}
