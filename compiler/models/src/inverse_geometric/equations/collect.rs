//! Equations as polynomials in the sines and cosines of unknown angles and in unknown lengths,
//! with coefficients free of them; and the numeric probes that decide which coefficients vanish.
//!
//! An element of (2.11) is, after [`expand_trig`] and full expansion, a sum of products in which
//! each unknown angle θ enters as sin θ and cos θ, and each unknown length r as r. [`collect`]
//! gathers the coefficient of every monomial, reducing sin²θ to 1 − cos²θ, so that an equation
//! linear in (sin θ, cos θ) is recognised whatever form the product took.
//!
//! Whether a coefficient vanishes is decided numerically ([`Probes`]): at random configurations
//! q of the chain, with U0 = F1 … Fm(q) (so an identity that holds only for a rigid transform,
//! s·s = 1, is a zero too), every coefficient is evaluated; it is zero when it is below
//! [`ZERO`] at every probe. The probes are also the numeric check of a model built from the
//! equations ([`super::super::paul`]).

use std::collections::{BTreeMap, HashMap};
use std::f64::consts::PI;

use robotc_symbolic::{ExprId, Graph, Node, SymbolId, evaluate, expand_trig};

use crate::inverse_geometric::Problem;
use crate::listing::expand;

/// A coefficient is zero when its value at every probe is at most this.
pub const ZERO: f64 = 1e-9;

/// An unknown of a polynomial: an angle (atoms sin θ, cos θ) or a length (atom r).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Var {
    /// The joint variable's symbol.
    pub symbol: SymbolId,
    /// A length: the atom is the symbol itself.
    pub prismatic: bool,
}

/// The exponents of one monomial, per [`Var`]: (sin θ, cos θ) for an angle, (r, 0) for a length.
pub type Monomial = Vec<(u8, u8)>;

/// A polynomial: the coefficient (free of the variables) of each monomial that occurs.
#[derive(Clone, Debug, PartialEq)]
pub struct Poly {
    /// The monomials with their coefficients; sin²θ never occurs (reduced to 1 − cos²θ).
    pub terms: BTreeMap<Monomial, ExprId>,
}

impl Poly {
    /// The coefficient of `m` (0 when absent).
    pub fn coefficient(&self, g: &mut Graph, m: &[(u8, u8)]) -> ExprId {
        self.terms.get(m).copied().unwrap_or_else(|| g.int(0))
    }
}

/// Whether `e` reads one of `symbols`.
pub fn reads(g: &Graph, e: ExprId, symbols: &[SymbolId]) -> bool {
    let mut stack = vec![e];
    let mut seen = std::collections::HashSet::new();
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        if let Node::Sym(s) = g.node(x)
            && symbols.contains(s)
        {
            return true;
        }
        stack.extend(g.children(x));
    }
    false
}

/// Which of `vars` an atom is: (index, 0 for sin θ or r, 1 for cos θ).
fn atom(g: &Graph, e: ExprId, vars: &[Var]) -> Option<(usize, usize)> {
    let find = |x: ExprId, prismatic: bool| match g.node(x) {
        Node::Sym(s) => vars.iter().position(|v| v.symbol == *s && v.prismatic == prismatic),
        _ => None,
    };
    match *g.node(e) {
        Node::Sin(x) => find(x, false).map(|k| (k, 0)),
        Node::Cos(x) => find(x, false).map(|k| (k, 1)),
        Node::Sym(_) => find(e, true).map(|k| (k, 0)),
        _ => None,
    }
}

/// `e` as a polynomial in `vars`; `None` when a variable occurs otherwise than through its atoms
/// (a negative power, inside a square root …).
pub fn collect(g: &mut Graph, e: ExprId, vars: &[Var]) -> Option<Poly> {
    let e = expand_trig(g, e);
    let e = expand(g, e);
    let symbols: Vec<SymbolId> = vars.iter().map(|v| v.symbol).collect();
    let terms: Vec<ExprId> = match g.node(e) {
        Node::Add(ts) => ts.to_vec(),
        Node::Num(n) if n.is_zero() => Vec::new(),
        _ => vec![e],
    };
    let mut work: Vec<(Monomial, ExprId)> = Vec::with_capacity(terms.len());
    for t in terms {
        let factors: Vec<ExprId> = match g.node(t) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![t],
        };
        let mut mono: Monomial = vec![(0, 0); vars.len()];
        let mut rest = Vec::new();
        for f in factors {
            let (base, k) = match *g.node(f) {
                Node::Pow(b, k) => (b, k),
                _ => (f, 1),
            };
            match atom(g, base, vars) {
                Some((v, which)) => {
                    let k = u8::try_from(k).ok()?;
                    if which == 0 {
                        mono[v].0 += k;
                    } else {
                        mono[v].1 += k;
                    }
                }
                None if reads(g, f, &symbols) => return None,
                None => rest.push(f),
            }
        }
        let c = g.mul(&rest);
        work.push((mono, c));
    }
    // sin²θ = 1 − cos²θ
    let mut gathered: BTreeMap<Monomial, Vec<ExprId>> = BTreeMap::new();
    while let Some((m, c)) = work.pop() {
        match (0..vars.len()).find(|&k| !vars[k].prismatic && m[k].0 >= 2) {
            Some(k) => {
                let mut lower = m.clone();
                lower[k].0 -= 2;
                let mut shifted = lower.clone();
                shifted[k].1 += 2;
                let minus = g.neg(c);
                work.push((lower, c));
                work.push((shifted, minus));
            }
            None => gathered.entry(m).or_default().push(c),
        }
    }
    let terms = gathered.into_iter().map(|(m, cs)| (m, g.add(&cs))).collect();
    Some(Poly { terms })
}

/// One random configuration of the chain and the values of every symbol there.
#[derive(Clone, Debug)]
pub struct Probe {
    /// The unknowns, in [`Problem::unknowns`] order.
    pub q: Vec<f64>,
    /// U0 = F1 … Fm(q), the first three rows.
    pub u0: [[f64; 4]; 3],
    /// Every symbol of the problem's graph without a value: the unknowns at q, the symbols of
    /// U0 at u0, the others (known joints, symbolic parameters) at random.
    pub values: HashMap<SymbolId, f64>,
}

/// A few random configurations (deterministic).
#[derive(Clone, Debug)]
pub struct Probes {
    /// The configurations.
    pub points: Vec<Probe>,
}

/// xorshift64*: deterministic values without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

impl Probes {
    /// `count` configurations of `problem`; `None` when U0 cannot be evaluated there.
    pub fn new(problem: &Problem, count: usize, seed: u64) -> Option<Probes> {
        let g = &problem.graph;
        let mut rng = Rng(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1);
        let mut points = Vec::with_capacity(count);
        for _ in 0..count {
            let mut values: HashMap<SymbolId, f64> = HashMap::new();
            let mut by_name: HashMap<String, f64> = HashMap::new();
            for (k, s) in g.symbols().iter().enumerate() {
                if s.value.is_none() {
                    let x = rng.range(0.3, 1.3);
                    let id = problem_symbol(g, k);
                    values.insert(id, x);
                    by_name.insert(s.name.clone(), x);
                }
            }
            let q: Vec<f64> = problem
                .unknowns
                .iter()
                .map(|u| if u.prismatic { rng.range(0.2, 1.2) } else { rng.range(-PI, PI) })
                .collect();
            for (u, &x) in problem.unknowns.iter().zip(&q) {
                values.insert(u.symbol, x);
            }
            let u0 = problem.u0_at(&q, &|name| by_name.get(name).copied()).ok()?;
            for (r, row) in problem.desired.m.iter().enumerate() {
                for (c, &e) in row.iter().enumerate() {
                    if let Node::Sym(s) = g.node(e) {
                        values.insert(*s, u0[r][c]);
                    }
                }
            }
            points.push(Probe { q, u0, values });
        }
        Some(Probes { points })
    }

    /// The values of `e` at every probe (NaN where it cannot be evaluated).
    pub fn values(&self, g: &Graph, e: ExprId) -> Vec<f64> {
        self.points
            .iter()
            .map(|p| evaluate(g, &[e], &|s| p.values.get(&s).copied()).map_or(f64::NAN, |v| v[0]))
            .collect()
    }

    /// Whether `e` vanishes at every probe.
    pub fn is_zero(&self, g: &Graph, e: ExprId) -> bool {
        if let Some(n) = g.as_num(e) {
            return n.is_zero();
        }
        self.values(g, e).iter().all(|v| v.abs() <= ZERO)
    }
}

/// The id of the `k`-th symbol of `g`'s table.
fn problem_symbol(g: &Graph, k: usize) -> SymbolId {
    g.symbol_by_name(&g.symbols()[k].name).expect("a symbol of the table")
}

#[cfg(test)]
mod tests {
    use super::*;
    use robotc_symbolic::SymbolKind;

    #[test]
    fn a_product_of_rotations_is_linear_in_each_angle() {
        let mut g = Graph::new();
        let t1 = g.symbol("t1", SymbolKind::JOINT_VAR);
        let t2 = g.symbol("t2", SymbolKind::JOINT_VAR);
        let (x1, x2) = (g.sym(t1), g.sym(t2));
        // cos(t1 + t2 + 1/2)·a + sin(t1)² ⇒ sums expanded, sin² reduced
        let sum = g.add(&[x1, x2]);
        let half = g.float(0.5);
        let arg = g.add2(sum, half);
        let c = g.cos(arg);
        let a = g.var("a", SymbolKind::CONSTANT);
        let ca = g.mul2(c, a);
        let s1 = g.sin(x1);
        let s1sq = g.pow(s1, 2);
        let e = g.add2(ca, s1sq);
        let vars = [Var { symbol: t1, prismatic: false }, Var { symbol: t2, prismatic: false }];
        let p = collect(&mut g, e, &vars).expect("a polynomial");
        let keys: Vec<&Monomial> = p.terms.keys().collect();
        assert!(keys.iter().all(|m| m.iter().all(|&(s, _)| s <= 1)), "no sin² left: {keys:?}");
        // value check at a point: the polynomial equals the expression
        let (v1, v2, va) = (0.3, -1.1, 0.7);
        let at = |g: &Graph, x: ExprId| {
            evaluate(g, &[x], &|s| {
                if s == t1 {
                    Some(v1)
                } else if s == t2 {
                    Some(v2)
                } else {
                    Some(va)
                }
            })
            .unwrap()[0]
        };
        let mut total = 0.0;
        for (m, &coef) in &p.terms {
            let mut term = at(&g, coef);
            for (k, &(s, c)) in m.iter().enumerate() {
                let v = [v1, v2][k];
                term *= v.sin().powi(s as i32) * v.cos().powi(c as i32);
            }
            total += term;
        }
        let want = (v1 + v2 + 0.5).cos() * va + v1.sin().powi(2);
        assert!((total - want).abs() < 1e-12, "{total} vs {want}");
    }

    #[test]
    fn a_variable_inside_a_square_root_is_not_a_polynomial() {
        let mut g = Graph::new();
        let t = g.symbol("t", SymbolKind::JOINT_VAR);
        let x = g.sym(t);
        let s = g.sqrt(x);
        assert!(collect(&mut g, s, &[Var { symbol: t, prismatic: true }]).is_none());
    }
}
