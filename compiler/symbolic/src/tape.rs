//! Compiled straight-line evaluation of a set of roots, for repeated numeric evaluation.

use rustc_hash::FxHashMap;

use crate::graph::{ExprId, Graph, Node, SymbolId};

/// One instruction of a [`Tape`].
enum Op {
    Const(f64),
    Input(usize),
    Add(Vec<u32>),
    Mul(Vec<u32>),
    Pow(u32, i32),
    Sin(u32),
    Cos(u32),
    Sqrt(u32),
    Atan2(u32, u32),
    Sign(u32),
}

/// A straight-line program over `f64`: the nodes of a graph that some roots reach, in
/// topological order, with the symbols either inputs (by position) or constants. For models
/// evaluated many times at different inputs (a Newton iteration): compiled once, each
/// evaluation is a pass over a vector, with no hashing.
pub struct Tape {
    ops: Vec<Op>,
    outputs: Vec<u32>,
}

impl Tape {
    /// Compiles `roots`; `symbol` maps each symbol to its input position (`Ok`) or to a
    /// constant value (`Err`).
    pub fn new(g: &Graph, roots: &[ExprId], symbol: &dyn Fn(SymbolId) -> Result<usize, f64>) -> Tape {
        let mut seen: FxHashMap<ExprId, ()> = FxHashMap::default();
        let mut stack: Vec<ExprId> = roots.to_vec();
        let mut nodes = Vec::new();
        while let Some(e) = stack.pop() {
            if seen.insert(e, ()).is_some() {
                continue;
            }
            nodes.push(e);
            stack.extend(g.children(e));
        }
        nodes.sort_unstable();
        let index: FxHashMap<ExprId, u32> = nodes.iter().enumerate().map(|(k, &e)| (e, k as u32)).collect();
        let ix = |e: &ExprId| index[e];
        let ops = nodes
            .iter()
            .map(|&e| match g.node(e) {
                Node::Num(n) => Op::Const(n.to_f64()),
                Node::Pi => Op::Const(std::f64::consts::PI),
                Node::Sym(s) => match symbol(*s) {
                    Ok(k) => Op::Input(k),
                    Err(v) => Op::Const(v),
                },
                Node::Add(ts) => Op::Add(ts.iter().map(ix).collect()),
                Node::Mul(fs) => Op::Mul(fs.iter().map(ix).collect()),
                Node::Pow(b, k) => Op::Pow(ix(b), *k),
                Node::Sin(x) => Op::Sin(ix(x)),
                Node::Cos(x) => Op::Cos(ix(x)),
                Node::Sqrt(x) => Op::Sqrt(ix(x)),
                Node::Atan2(y, x) => Op::Atan2(ix(y), ix(x)),
                Node::Sign(x) => Op::Sign(ix(x)),
            })
            .collect();
        Tape { ops, outputs: roots.iter().map(ix).collect() }
    }

    /// Evaluates the roots at `inputs` into `out`; `buf` is scratch space, reused across calls.
    pub fn eval(&self, inputs: &[f64], buf: &mut Vec<f64>, out: &mut Vec<f64>) {
        buf.clear();
        for op in &self.ops {
            let v = |k: &u32| buf[*k as usize];
            let x = match op {
                Op::Const(c) => *c,
                Op::Input(k) => inputs[*k],
                Op::Add(ts) => ts.iter().map(v).sum(),
                Op::Mul(fs) => fs.iter().map(v).product(),
                Op::Pow(b, k) => v(b).powi(*k),
                Op::Sin(x) => v(x).sin(),
                Op::Cos(x) => v(x).cos(),
                Op::Sqrt(x) => v(x).sqrt(),
                Op::Atan2(y, x) => v(y).atan2(v(x)),
                Op::Sign(x) => crate::eval::sign_f64(v(x)),
            };
            buf.push(x);
        }
        out.clear();
        out.extend(self.outputs.iter().map(|&k| buf[k as usize]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The tape computes what `evaluate` does.
    #[test]
    fn tape_equals_evaluate() {
        let mut g = Graph::new();
        let x = g.var("x", crate::SymbolKind::JOINT_VAR);
        let y = g.var("y", crate::SymbolKind::CONSTANT);
        let s = g.sin(x);
        let c = g.cos(y);
        let p = g.mul(&[s, c, y]);
        let q = g.pow(x, -2);
        let e = g.add(&[p, q]);
        let a = g.atan2(e, y);
        let ys = g.symbol_by_name("y").unwrap();
        let tape = Tape::new(&g, &[e, a], &|sym| if sym == ys { Err(0.7) } else { Ok(0) });
        let (mut buf, mut out) = (Vec::new(), Vec::new());
        for xv in [0.3, -1.2, 2.5] {
            tape.eval(&[xv], &mut buf, &mut out);
            let want = crate::evaluate(&g, &[e, a], &|sym| Some(if sym == ys { 0.7 } else { xv })).unwrap();
            assert_eq!(out, want);
        }
    }
}
