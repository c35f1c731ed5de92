//! Symbolic differentiation by the chain rule.

use std::collections::HashMap;

use crate::graph::{ExprId, Graph, Node, SymbolId};

/// The derivative of `e` along a direction given by the derivatives of the symbols: `leaf(g, s)`
/// is ds (1 or 0 for a partial derivative ∂/∂x; the velocity q̇j of a joint position qj for
/// the time derivative d/dt = Σ q̇j ∂/∂qj). `sign` is taken as constant (its derivative is 0
/// away from 0). `memo` holds the derivatives already computed for this direction: pass the
/// same map to differentiate several expressions along it.
pub fn derivative(
    g: &mut Graph,
    e: ExprId,
    leaf: &mut dyn FnMut(&mut Graph, SymbolId) -> ExprId,
    memo: &mut HashMap<ExprId, ExprId>,
) -> ExprId {
    if let Some(&d) = memo.get(&e) {
        return d;
    }
    let d = match g.node(e).clone() {
        Node::Num(_) | Node::Pi | Node::Sign(_) => g.int(0),
        Node::Sym(s) => leaf(g, s),
        Node::Add(ts) => {
            let ds: Vec<ExprId> = ts.iter().map(|&t| derivative(g, t, leaf, memo)).collect();
            g.add(&ds)
        }
        Node::Mul(fs) => {
            let mut terms = Vec::new();
            for i in 0..fs.len() {
                let di = derivative(g, fs[i], leaf, memo);
                if g.as_num(di).is_some_and(|n| n.is_zero()) {
                    continue;
                }
                let mut factors: Vec<ExprId> =
                    fs.iter().enumerate().filter(|(j, _)| *j != i).map(|(_, &f)| f).collect();
                factors.push(di);
                terms.push(g.mul(&factors));
            }
            g.add(&terms)
        }
        Node::Pow(b, k) => {
            let db = derivative(g, b, leaf, memo);
            let kk = g.int(i64::from(k));
            let p = g.pow(b, k - 1);
            g.mul(&[kk, p, db])
        }
        Node::Sin(x) => {
            let dx = derivative(g, x, leaf, memo);
            let c = g.cos(x);
            g.mul2(c, dx)
        }
        Node::Cos(x) => {
            let dx = derivative(g, x, leaf, memo);
            let s = g.sin(x);
            let m = g.mul2(s, dx);
            g.neg(m)
        }
        Node::Sqrt(x) => {
            let dx = derivative(g, x, leaf, memo);
            let two = g.int(2);
            let r = g.sqrt(x);
            let den = g.mul2(two, r);
            g.div(dx, den)
        }
        Node::Atan2(y, x) => {
            let dy = derivative(g, y, leaf, memo);
            let dx = derivative(g, x, leaf, memo);
            let a = g.mul2(x, dy);
            let b = g.mul2(y, dx);
            let num = g.sub(a, b);
            let (x2, y2) = (g.pow(x, 2), g.pow(y, 2));
            let den = g.add2(x2, y2);
            g.div(num, den)
        }
    };
    memo.insert(e, d);
    d
}
