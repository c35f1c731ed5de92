//! Numeric evaluation, memoised over the DAG.

use std::fmt;

use rustc_hash::{FxHashMap, FxHashSet};

use crate::graph::{ExprId, Graph, Node, SymbolId};

/// Why an evaluation failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// A reachable symbol has neither a caller value nor a default value.
    MissingSymbol(String),
    /// The numeric linear solve that ends a listing failed (singular or not positive
    /// definite matrix); the text says which.
    Solve(String),
    /// A division of a listing by a denominator that is zero to working precision (a zero,
    /// non-finite, or cancelled sum; `ModelListing::run`); the text says which.
    Division(String),
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::MissingSymbol(name) => write!(f, "no value for symbol `{name}`"),
            EvalError::Solve(why) | EvalError::Division(why) => write!(f, "{why}"),
        }
    }
}

impl std::error::Error for EvalError {}

/// Marks the nodes reachable from `roots`; the result is indexed by node index, up to the
/// largest root. Uses the invariant that children have smaller indices than their parents.
/// Costs O(largest root index): for one pass over most of a graph; [`reached`] is the sparse
/// form for small sub-DAGs of a large graph.
pub(crate) fn reachable(graph: &Graph, roots: &[ExprId]) -> Vec<bool> {
    let len = roots.iter().map(|r| r.index() + 1).max().unwrap_or(0);
    let mut mark = vec![false; len];
    for r in roots {
        mark[r.index()] = true;
    }
    for i in (0..len).rev() {
        if mark[i] {
            graph.for_each_child(ExprId(i as u32), |c| mark[c.index()] = true);
        }
    }
    mark
}

/// The nodes reachable from `roots`, in ascending id order (children before their parents).
/// Costs O(k log k) for k reached nodes, whatever the size of the graph.
pub(crate) fn reached(graph: &Graph, roots: &[ExprId]) -> Vec<ExprId> {
    let mut seen: FxHashSet<ExprId> = FxHashSet::default();
    let mut stack: Vec<ExprId> = Vec::new();
    for &r in roots {
        if seen.insert(r) {
            stack.push(r);
        }
    }
    let mut out = Vec::new();
    while let Some(e) = stack.pop() {
        out.push(e);
        graph.for_each_child(e, |c| {
            if seen.insert(c) {
                stack.push(c);
            }
        });
    }
    out.sort_unstable();
    out
}

/// `sign` as this crate defines it: 1, −1, 0 (NaN stays NaN).
pub fn sign_f64(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x * 0.0
    }
}

/// Evaluates every root. Each reachable node is evaluated once. A symbol's value is
/// `values(symbol)`, else its default value in the table, else an error naming it.
pub fn evaluate(
    graph: &Graph,
    roots: &[ExprId],
    values: &dyn Fn(SymbolId) -> Option<f64>,
) -> Result<Vec<f64>, EvalError> {
    let mut val: FxHashMap<ExprId, f64> = FxHashMap::default();
    for e in reached(graph, roots) {
        let v = |c: &ExprId| val[c];
        let x = match graph.node(e) {
            Node::Num(n) => n.to_f64(),
            Node::Pi => std::f64::consts::PI,
            Node::Sym(s) => match values(*s).or(graph.symbol_info(*s).value) {
                Some(x) => x,
                None => return Err(EvalError::MissingSymbol(graph.symbol_info(*s).name.clone())),
            },
            Node::Add(ts) => ts.iter().map(v).sum(),
            Node::Mul(fs) => fs.iter().map(v).product(),
            Node::Pow(b, k) => v(b).powi(*k),
            Node::Sin(x) => v(x).sin(),
            Node::Cos(x) => v(x).cos(),
            Node::Sqrt(x) => v(x).sqrt(),
            Node::Atan2(y, x) => v(y).atan2(v(x)),
            Node::Sign(x) => sign_f64(v(x)),
        };
        val.insert(e, x);
    }
    Ok(roots.iter().map(|r| val[r]).collect())
}
