//! Numeric evaluation, memoised over the DAG.

use std::fmt;

use crate::graph::{ExprId, Graph, Node, SymbolId};

/// Why an evaluation failed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// A reachable symbol has neither a caller value nor a default value.
    MissingSymbol(String),
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::MissingSymbol(name) => write!(f, "no value for symbol `{name}`"),
        }
    }
}

impl std::error::Error for EvalError {}

/// Marks the nodes reachable from `roots`; the result is indexed by node index, up to the
/// largest root. Uses the invariant that children have smaller indices than their parents.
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
    let mark = reachable(graph, roots);
    let mut val = vec![0.0f64; mark.len()];
    for i in 0..mark.len() {
        if !mark[i] {
            continue;
        }
        let v = |e: &ExprId| val[e.index()];
        let x = match graph.node(ExprId(i as u32)) {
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
        val[i] = x;
    }
    Ok(roots.iter().map(|r| val[r.index()]).collect())
}
