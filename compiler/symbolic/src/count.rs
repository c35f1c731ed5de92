//! Operation counts as SYMORO+ prints them.

use std::fmt;
use std::ops::{Add, AddAssign};

use rustc_hash::FxHashMap;

use crate::eval::reached;
use crate::graph::{ExprId, Graph, Node};

/// Numbers of operations. `add` counts `+` and `-`, `mul` counts `*` and `/`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: u64,
    /// Multiplications and divisions.
    pub mul: u64,
    /// Sines.
    pub sin: u64,
    /// Cosines.
    pub cos: u64,
    /// Square roots.
    pub sqrt: u64,
    /// Two-argument arctangents.
    pub atan2: u64,
    /// Sign functions.
    pub sign: u64,
}

impl OpCount {
    /// The number of function evaluations (sin, cos, sqrt, atan2, sign).
    pub fn functions(&self) -> u64 {
        self.sin + self.cos + self.sqrt + self.atan2 + self.sign
    }
}

impl Add for OpCount {
    type Output = OpCount;
    fn add(self, o: OpCount) -> OpCount {
        OpCount {
            add: self.add.saturating_add(o.add),
            mul: self.mul.saturating_add(o.mul),
            sin: self.sin.saturating_add(o.sin),
            cos: self.cos.saturating_add(o.cos),
            sqrt: self.sqrt.saturating_add(o.sqrt),
            atan2: self.atan2.saturating_add(o.atan2),
            sign: self.sign.saturating_add(o.sign),
        }
    }
}

impl AddAssign for OpCount {
    fn add_assign(&mut self, o: OpCount) {
        *self = *self + o;
    }
}

/// `Number of operations : A '+' or '-', M '*' or '/'`, then `Functions : 6 sin, 6 cos` on a
/// second line when there are functions.
impl fmt::Display for OpCount {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Number of operations : {} '+' or '-', {} '*' or '/'", self.add, self.mul)?;
        let parts: Vec<String> =
            [(self.sin, "sin"), (self.cos, "cos"), (self.sqrt, "sqrt"), (self.atan2, "atan2"), (self.sign, "sign")]
                .iter()
                .filter(|(n, _)| *n > 0)
                .map(|(n, name)| format!("{n} {name}"))
                .collect();
        if !parts.is_empty() {
            write!(f, "\nFunctions : {}", parts.join(", "))?;
        }
        Ok(())
    }
}

fn neg_pow(graph: &Graph, e: ExprId) -> Option<u64> {
    match graph.node(e) {
        Node::Pow(_, k) if *k < 0 => Some(k.unsigned_abs() as u64),
        _ => None,
    }
}

/// The cost of one node alone. `divides` tells, for a negative power, whether its division is
/// performed by the node itself (it is used other than as a factor of a product).
fn own_cost(graph: &Graph, e: ExprId, divides: bool) -> OpCount {
    let mut c = OpCount::default();
    match graph.node(e) {
        Node::Num(_) | Node::Pi | Node::Sym(_) => {}
        Node::Add(ts) => c.add = ts.len() as u64 - 1,
        Node::Mul(fs) => {
            // x·y⁻¹ is one division: negative powers are divided by, not inverted then multiplied.
            let mut num = 0u64;
            let mut den = 0u64;
            for &f in fs.iter() {
                match graph.node(f) {
                    Node::Num(n) if n.is_unit() => {}
                    _ if neg_pow(graph, f).is_some() => den += 1,
                    _ => num += 1,
                }
            }
            c.mul = if num == 0 { den } else { num + den - 1 };
        }
        Node::Pow(_, k) => c.mul = k.unsigned_abs() as u64 - 1 + u64::from(*k < 0 && divides),
        Node::Sin(_) => c.sin = 1,
        Node::Cos(_) => c.cos = 1,
        Node::Sqrt(_) => c.sqrt = 1,
        Node::Atan2(..) => c.atan2 = 1,
        Node::Sign(_) => c.sign = 1,
    }
    c
}

/// The operations to compute `roots` when each DAG node is computed once (shared
/// subexpressions counted once). Negation and multiplication by ±1 are free; an n-term sum is
/// n−1 additions, an n-factor product n−1 multiplications (divisions by `x^k` included); `x^k`
/// costs k−1 multiplications, `x^-k` k (k−1 when only used as a divisor in products).
pub fn count_ops(graph: &Graph, roots: &[ExprId]) -> OpCount {
    let nodes = reached(graph, roots);
    let mut divides: FxHashMap<ExprId, bool> = roots.iter().map(|&r| (r, true)).collect();
    for &e in &nodes {
        if !matches!(graph.node(e), Node::Mul(_)) {
            graph.for_each_child(e, |c| {
                divides.insert(c, true);
            });
        }
    }
    nodes.iter().fold(OpCount::default(), |acc, &e| acc + own_cost(graph, e, divides.get(&e).copied().unwrap_or(false)))
}

/// The operations to compute `roots` as independent trees (every occurrence of a shared
/// subexpression counted again): the naive cost of the expanded expressions. Saturates.
pub fn count_ops_tree(graph: &Graph, roots: &[ExprId]) -> OpCount {
    // cost[e][d]: tree cost of node e in a context where (d = 1) it must divide itself.
    let mut cost: FxHashMap<ExprId, [OpCount; 2]> = FxHashMap::default();
    for e in reached(graph, roots) {
        let in_mul = matches!(graph.node(e), Node::Mul(_));
        let mut below = OpCount::default();
        graph.for_each_child(e, |c| below += cost[&c][usize::from(!in_mul)]);
        cost.insert(e, [own_cost(graph, e, false) + below, own_cost(graph, e, true) + below]);
    }
    roots.iter().fold(OpCount::default(), |acc, r| acc + cost[r][1])
}
