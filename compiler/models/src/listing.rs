//! The result of a model generator, and graph rewrites shared by the generators.

use std::collections::HashMap;

use robotc_symbolic::optimize::Options;
use robotc_symbolic::{Assignment, EvalError, ExprId, Graph, OpCount, Optimized, SymbolId, evaluate, optimize};

/// A generated model: the graph, the named outputs (full expressions over the robot's
/// symbols), the listing of assignments that computes them (intermediates first, then the
/// outputs, as SYMORO+ prints a model file), and the operation counts.
#[derive(Clone, Debug)]
pub struct ModelListing {
    /// The graph every id below lives in.
    pub graph: Graph,
    /// The outputs as full expressions over the robot's symbols (no intermediates).
    pub outputs: Vec<(String, ExprId)>,
    /// The assignments in computation order: intermediates, then one per output.
    pub assignments: Vec<Assignment>,
    /// The number of leading assignments that are intermediates.
    pub intermediates: usize,
    /// The cost of the outputs as independent expanded trees.
    pub before: OpCount,
    /// The cost of the assignments.
    pub after: OpCount,
}

impl ModelListing {
    /// The listing as the optimizer's result (what the emitters take).
    pub fn optimized(&self) -> Optimized {
        Optimized {
            assignments: self.assignments.clone(),
            intermediates: self.intermediates,
            before: self.before,
            after: self.after,
            unmatched: Vec::new(),
        }
    }

    /// The listing `name = expr`, one assignment a line.
    pub fn listing(&self) -> String {
        let mut s = String::new();
        for a in &self.assignments {
            s.push_str(&format!("{} = {}\n", a.name, self.graph.display(a.expr)));
        }
        s
    }

    /// Evaluates the assignments in order (as the generated code would), the caller's symbol
    /// values first, then the symbols' default values; returns the outputs' values by name.
    pub fn run(&self, values: &dyn Fn(SymbolId) -> Option<f64>) -> Result<Vec<(String, f64)>, EvalError> {
        let mut computed: HashMap<SymbolId, f64> = HashMap::new();
        let mut out = Vec::new();
        for (k, a) in self.assignments.iter().enumerate() {
            let v = evaluate(&self.graph, &[a.expr], &|s| computed.get(&s).copied().or_else(|| values(s)))?[0];
            if let Some(s) = a.symbol {
                computed.insert(s, v);
            }
            if k >= self.intermediates {
                out.push((a.name.clone(), v));
            }
        }
        Ok(out)
    }
}

/// Rewrites `roots` bottom-up: every reachable node `e` for which `f(g, e)` is `Some(r)` is
/// replaced by `r` (its children are not visited further), every other node is rebuilt from
/// its rewritten children through the simplifying constructors.
pub fn substitute(
    g: &mut Graph,
    roots: &[ExprId],
    mut f: impl FnMut(&mut Graph, ExprId) -> Option<ExprId>,
) -> Vec<ExprId> {
    let mut memo: HashMap<ExprId, ExprId> = HashMap::new();
    roots.iter().map(|&r| rewrite(g, r, &mut f, &mut memo)).collect()
}

fn rewrite(
    g: &mut Graph,
    root: ExprId,
    f: &mut impl FnMut(&mut Graph, ExprId) -> Option<ExprId>,
    memo: &mut HashMap<ExprId, ExprId>,
) -> ExprId {
    // iterative post-order: children have smaller ids, so recursion depth is bounded by the
    // expression depth, which is small for models; an explicit stack keeps it safe anyway
    let mut stack = vec![(root, false)];
    while let Some((e, expanded)) = stack.pop() {
        if memo.contains_key(&e) {
            continue;
        }
        if !expanded {
            if let Some(r) = f(g, e) {
                memo.insert(e, r);
                continue;
            }
            stack.push((e, true));
            for c in g.children(e) {
                if !memo.contains_key(&c) {
                    stack.push((c, false));
                }
            }
        } else {
            let r = g.rebuild_with(e, |c| memo[&c]);
            memo.insert(e, r);
        }
    }
    memo[&root]
}

/// The terms of a sum (the expression itself if it is not a sum).
fn terms(g: &Graph, e: ExprId) -> Vec<ExprId> {
    match g.node(e) {
        robotc_symbolic::Node::Add(ts) => ts.to_vec(),
        _ => vec![e],
    }
}

/// `a·b` with the product distributed over the sums of `a` and `b` (both already expanded).
pub(crate) fn expand_mul(g: &mut Graph, a: ExprId, b: ExprId) -> ExprId {
    let (ta, tb) = (terms(g, a), terms(g, b));
    let mut out = Vec::with_capacity(ta.len() * tb.len());
    for &x in &ta {
        for &y in &tb {
            let p = g.mul2(x, y);
            out.extend(terms(g, p));
        }
    }
    g.add(&out)
}

/// Expands `e` fully: products distributed over sums, positive integer powers of sums
/// multiplied out (arguments of functions are expanded too).
pub(crate) fn expand(g: &mut Graph, e: ExprId) -> ExprId {
    use robotc_symbolic::Node;
    let mut memo: HashMap<ExprId, ExprId> = HashMap::new();
    let mut stack = vec![(e, false)];
    while let Some((x, done)) = stack.pop() {
        if memo.contains_key(&x) {
            continue;
        }
        if !done {
            stack.push((x, true));
            for c in g.children(x) {
                if !memo.contains_key(&c) {
                    stack.push((c, false));
                }
            }
            continue;
        }
        let r = match g.node(x).clone() {
            Node::Mul(fs) => {
                let mut acc = g.int(1);
                for f in fs.iter() {
                    let f = memo[f];
                    acc = expand_mul(g, acc, f);
                }
                acc
            }
            Node::Pow(b, k) if k > 1 && matches!(g.node(memo[&b]), Node::Add(_)) => {
                let b = memo[&b];
                let mut acc = b;
                for _ in 1..k {
                    acc = expand_mul(g, acc, b);
                }
                acc
            }
            _ => g.rebuild_with(x, |c| memo[&c]),
        };
        memo.insert(x, r);
    }
    memo[&e]
}

/// Optimizes the selected `outputs` (intermediates named by `naming`, else `X1, X2, …`) and
/// packages the listing.
pub(crate) fn optimized_listing(
    mut g: Graph,
    mut outputs: Vec<(String, ExprId)>,
    select: &[&str],
    naming: &mut dyn FnMut(&Graph, ExprId) -> Option<String>,
) -> ModelListing {
    let opt = optimize(&mut g, &outputs, select, Options { prefix: "X", naming: Some(naming) });
    outputs.retain(|(name, _)| select.iter().any(|p| robotc_symbolic::optimize::matches(p, name)));
    ModelListing {
        graph: g,
        outputs,
        assignments: opt.assignments,
        intermediates: opt.intermediates,
        before: opt.before,
        after: opt.after,
    }
}
