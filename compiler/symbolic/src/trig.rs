//! Trigonometric rewriting of sums of angles: [`expand_trig`] and [`contract_trig`].

use rustc_hash::FxHashMap;

use crate::eval::reached;
use crate::graph::{ExprId, Graph, Node};
use crate::number::Number;

/// Rebuilds every node reachable from `e` bottom-up (each once), mapping children through the
/// rebuilt ones, then applying `rewrite` to each rebuilt node.
fn bottom_up(g: &mut Graph, e: ExprId, mut rewrite: impl FnMut(&mut Graph, ExprId) -> ExprId) -> ExprId {
    let mut new: FxHashMap<ExprId, ExprId> = FxHashMap::default();
    for id in reached(g, &[e]) {
        let rebuilt = g.rebuild_with(id, |c| new[&c]);
        let out = rewrite(g, rebuilt);
        new.insert(id, out);
    }
    new[&e]
}

/// `(sin x, cos x)` with sums expanded: `sin(a + b) = sin a·cos b + cos a·sin b`,
/// `cos(a + b) = cos a·cos b − sin a·sin b`, recursively over all terms.
fn sin_cos(g: &mut Graph, x: ExprId) -> (ExprId, ExprId) {
    if let Node::Add(ts) = g.node(x) {
        let ts = ts.to_vec();
        let (s1, c1) = (g.sin(ts[0]), g.cos(ts[0]));
        let rest = g.add(&ts[1..]);
        let (s2, c2) = sin_cos(g, rest);
        let a = g.mul2(s1, c2);
        let b = g.mul2(c1, s2);
        let s = g.add2(a, b);
        let a = g.mul2(c1, c2);
        let b = g.mul2(s1, s2);
        let c = g.sub(a, b);
        (s, c)
    } else {
        (g.sin(x), g.cos(x))
    }
}

/// Expands sines and cosines of sums everywhere in `e`:
/// `sin(θ1 + θ2) → sin θ1·cos θ2 + cos θ1·sin θ2`, `cos(θ1 + θ2) → cos θ1·cos θ2 − sin θ1·sin θ2`
/// (sums of n terms recursively). Never changes a value.
pub fn expand_trig(g: &mut Graph, e: ExprId) -> ExprId {
    bottom_up(g, e, |g, x| match *g.node(x) {
        Node::Sin(a) if matches!(g.node(a), Node::Add(_)) => sin_cos(g, a).0,
        Node::Cos(a) if matches!(g.node(a), Node::Add(_)) => sin_cos(g, a).1,
        _ => x,
    })
}

/// Contracts products of sines and cosines in every sum of `e`:
/// `S1·C2 + C1·S2 → sin(θ1 + θ2)`, `S1·C2 − C1·S2 → sin(θ1 − θ2)`,
/// `C1·C2 − S1·S2 → cos(θ1 + θ2)`, `C1·C2 + S1·S2 → cos(θ1 − θ2)`, with any common coefficient
/// and common cofactor, repeatedly. Never changes a value.
pub fn contract_trig(g: &mut Graph, e: ExprId) -> ExprId {
    bottom_up(g, e, |g, x| if matches!(g.node(x), Node::Add(_)) { contract_sum(g, x) } else { x })
}

/// Contracts the sum `e` itself (not its subexpressions), as [`contract_trig`] does for every
/// sum: for a model built step by step whose earlier steps are already contracted, this keeps
/// each step O(1). Returns `e` when it is not a sum or nothing contracts. Never changes a value.
pub fn contract_trig_sum(g: &mut Graph, e: ExprId) -> ExprId {
    contract_sum(g, e)
}

#[derive(Clone)]
struct Term {
    coeff: Number,
    factors: Vec<ExprId>,
}

fn decompose(g: &Graph, t: ExprId) -> Term {
    match g.node(t) {
        Node::Num(n) => Term { coeff: *n, factors: vec![] },
        Node::Mul(fs) => match g.node(fs[0]) {
            Node::Num(c) => Term { coeff: *c, factors: fs[1..].to_vec() },
            _ => Term { coeff: Number::ONE, factors: fs.to_vec() },
        },
        _ => Term { coeff: Number::ONE, factors: vec![t] },
    }
}

enum Trig {
    Sin(ExprId),
    Cos(ExprId),
}

fn trig(g: &Graph, f: ExprId) -> Option<Trig> {
    match *g.node(f) {
        Node::Sin(u) => Some(Trig::Sin(u)),
        Node::Cos(u) => Some(Trig::Cos(u)),
        _ => None,
    }
}

fn sorted(mut v: Vec<ExprId>) -> Vec<ExprId> {
    v.sort_unstable();
    v
}

/// One contraction in `terms`, if any: returns the indices replaced and the new term.
fn find_contraction(g: &mut Graph, terms: &[Term]) -> Option<(usize, usize, ExprId)> {
    for (i, t) in terms.iter().enumerate() {
        for a in 0..t.factors.len() {
            for b in 0..t.factors.len() {
                if a == b {
                    continue;
                }
                // (sin u, cos v) → partner (cos u, sin v); (cos u, cos v), a < b → partner (sin u, sin v)
                let (fa, fb) = (t.factors[a], t.factors[b]);
                let (is_sin, u, v) = match (trig(g, fa), trig(g, fb)) {
                    (Some(Trig::Sin(u)), Some(Trig::Cos(v))) => (true, u, v),
                    (Some(Trig::Cos(u)), Some(Trig::Cos(v))) if a < b => (false, u, v),
                    _ => continue,
                };
                if u == v {
                    continue;
                }
                let (pa, pb) = if is_sin {
                    (g.lookup(&Node::Cos(u)), g.lookup(&Node::Sin(v)))
                } else {
                    (g.lookup(&Node::Sin(u)), g.lookup(&Node::Sin(v)))
                };
                let (Some(pa), Some(pb)) = (pa, pb) else { continue };
                let others: Vec<ExprId> =
                    t.factors.iter().enumerate().filter(|&(k, _)| k != a && k != b).map(|(_, &f)| f).collect();
                let mut partner = others.clone();
                partner.push(pa);
                partner.push(pb);
                let partner = sorted(partner);
                for (j, p) in terms.iter().enumerate() {
                    if j == i || sorted(p.factors.clone()) != partner {
                        continue;
                    }
                    let same = p.coeff == t.coeff;
                    let opposite = p.coeff == -t.coeff;
                    if !same && !opposite {
                        continue;
                    }
                    // sin: same → sin(u + v), opposite → sin(u − v)
                    // cos: opposite → cos(u + v), same → cos(u − v)
                    let plus = same == is_sin;
                    let angle = if plus { g.add2(u, v) } else { g.sub(u, v) };
                    let f = if is_sin { g.sin(angle) } else { g.cos(angle) };
                    let c = g.num(t.coeff);
                    let mut fs = others;
                    fs.push(c);
                    fs.push(f);
                    let new = g.mul(&fs);
                    return Some((i, j, new));
                }
            }
        }
    }
    None
}

fn contract_sum(g: &mut Graph, x: ExprId) -> ExprId {
    let Node::Add(ts) = g.node(x) else { return x };
    let mut terms: Vec<Term> = ts.iter().map(|&t| decompose(g, t)).collect();
    let mut extra: Vec<ExprId> = Vec::new();
    let mut changed = false;
    while let Some((i, j, new)) = find_contraction(g, &terms) {
        changed = true;
        let (hi, lo) = if i > j { (i, j) } else { (j, i) };
        terms.remove(hi);
        terms.remove(lo);
        // the new term may contract again with the remaining ones
        match g.node(new) {
            Node::Add(_) => extra.push(new),
            _ => terms.push(decompose(g, new)),
        }
    }
    if !changed {
        return x;
    }
    let mut all = extra;
    for t in terms {
        let c = g.num(t.coeff);
        let mut fs = t.factors;
        fs.push(c);
        let m = g.mul(&fs);
        all.push(m);
    }
    g.add(&all)
}
