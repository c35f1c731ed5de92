//! The algebra Pieper's method is written in: vectors and rotations of graph expressions, the
//! joint factors Fk = Ak·Jk(qk) (Jk = Rot(z, qk) or Trans(z, qk)), the two rings a position
//! equation is built in (plain expressions of solved joints, and polynomials in the half-angle
//! tangent or the prismatic variable of the joint being solved), and the numeric probe that
//! tells an expression that vanishes for every value of the robot's parameters.

use std::collections::HashMap;

use robotc_symbolic::{ExprId, Graph, Node, SymbolId, evaluate};

use super::super::Problem;
use crate::geometric::Mat4;
use crate::listing::substitute;

/// A vector of three expressions.
pub type Vec3 = [ExprId; 3];

/// `m · (v, 1)`: a point moved by a transform.
pub fn point(g: &mut Graph, m: &Mat4, v: Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(m.m[r][k], v[k])).chain([m.m[r][3]]).collect();
        g.add(&terms)
    })
}


/// `Rᵀ · v`, R the rotation of `m`.
pub fn rotate_back(g: &mut Graph, m: &Mat4, v: Vec3) -> Vec3 {
    std::array::from_fn(|r| {
        let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(m.m[k][r], v[k])).collect();
        g.add(&terms)
    })
}

/// `a · b`.
pub fn dot(g: &mut Graph, a: Vec3, b: Vec3) -> ExprId {
    let terms: Vec<ExprId> = (0..3).map(|k| g.mul2(a[k], b[k])).collect();
    g.add(&terms)
}

/// The translation of `m`.
pub fn translation(m: &Mat4) -> Vec3 {
    [m.m[0][3], m.m[1][3], m.m[2][3]]
}

/// The third column of the rotation of `m` (its z axis).
pub fn z_axis(m: &Mat4) -> Vec3 {
    [m.m[0][2], m.m[1][2], m.m[2][2]]
}

/// The rotation of `m` only (no translation).
pub fn rotation(g: &mut Graph, m: &Mat4) -> Mat4 {
    let zero = g.int(0);
    let mut r = *m;
    for row in &mut r.m {
        row[3] = zero;
    }
    r
}

/// One factor Fk = Ak·Jk(qk) of the chain: the joint of `unknown`, Ak = Fk at qk = 0 (the
/// joint variable enters θ or r as q + offset, so Rot(z, θ)·Trans(z, r) = Ak's part ·Jk).
#[derive(Clone, Copy, Debug)]
pub struct Joint {
    /// The index in the problem's unknowns.
    pub unknown: usize,
    /// A prismatic joint: Jk = Trans(z, qk).
    pub prismatic: bool,
    /// The symbol of qk.
    pub symbol: SymbolId,
    /// The joint enters as Jk(sign·qk): −1 in a reversed chain (Jk⁻¹).
    pub sign: i64,
}

/// Ak = Fk with qk = 0.
pub fn constant_part(g: &mut Graph, f: &Mat4, q: SymbolId) -> Mat4 {
    let node = g.sym(q);
    let zero = g.int(0);
    let cells: Vec<ExprId> = f.m.iter().flatten().copied().collect();
    let out = substitute(g, &cells, |_, e| (e == node).then_some(zero));
    Mat4 { m: std::array::from_fn(|r| std::array::from_fn(|s| out[r * 4 + s])) }
}

/// A ring the position equations are written in: the joint being solved enters through its
/// cosine and sine (revolute) or its value (prismatic).
pub trait Ring {
    /// An element.
    type T: Clone;
    /// A constant (an expression of known quantities).
    fn konst(&self, g: &mut Graph, k: ExprId) -> Self::T;
    /// `a + b`.
    fn add(&self, g: &mut Graph, a: &Self::T, b: &Self::T) -> Self::T;
    /// `a · b`.
    fn mul(&self, g: &mut Graph, a: &Self::T, b: &Self::T) -> Self::T;
    /// `k · a`, k an expression of known quantities.
    fn scale(&self, g: &mut Graph, a: &Self::T, k: ExprId) -> Self::T;
    /// cos φ, sin φ (revolute) of φ = sign·q; φ itself for a prismatic joint (both entries).
    fn trig(&self, g: &mut Graph) -> (Self::T, Self::T);
}

/// Expressions of a solved joint: φ read from its symbol.
pub struct Solved(pub Joint);

impl Ring for Solved {
    type T = ExprId;
    fn konst(&self, _: &mut Graph, k: ExprId) -> ExprId {
        k
    }
    fn add(&self, g: &mut Graph, a: &ExprId, b: &ExprId) -> ExprId {
        g.add2(*a, *b)
    }
    fn mul(&self, g: &mut Graph, a: &ExprId, b: &ExprId) -> ExprId {
        g.mul2(*a, *b)
    }
    fn scale(&self, g: &mut Graph, a: &ExprId, k: ExprId) -> ExprId {
        g.mul2(*a, k)
    }
    fn trig(&self, g: &mut Graph) -> (ExprId, ExprId) {
        let q = g.sym(self.0.symbol);
        let sign = g.int(self.0.sign);
        if self.0.prismatic {
            let v = g.mul2(sign, q);
            return (v, v);
        }
        let (c, s) = (g.cos(q), g.sin(q));
        (c, g.mul2(sign, s))
    }
}

/// A polynomial in t (coefficients from t⁰ up), over the denominator (1 + t²)^weight when t is
/// the half-angle tangent tan(φ/2) of a revolute joint (cos φ = (1 − t²)/(1 + t²),
/// sin φ = 2t/(1 + t²)); t = φ for a prismatic joint (no denominator).
#[derive(Clone, Debug)]
pub struct Poly {
    /// The numerator's coefficients, t⁰ first.
    pub c: Vec<ExprId>,
    /// The power of (1 + t²) under it (revolute only).
    pub weight: u32,
}

/// Polynomials in the joint being solved.
pub struct Unsolved {
    /// The joint is revolute: t is the half-angle tangent.
    pub revolute: bool,
}

impl Unsolved {
    fn raise(&self, g: &mut Graph, a: &Poly, to: u32) -> Poly {
        let mut p = a.clone();
        while self.revolute && p.weight < to {
            // · (1 + t²)
            let mut c = p.c.clone();
            c.extend([g.int(0), g.int(0)]);
            for k in 0..p.c.len() {
                c[k + 2] = g.add2(c[k + 2], p.c[k]);
            }
            p = Poly { c, weight: p.weight + 1 };
        }
        p
    }
}

impl Ring for Unsolved {
    type T = Poly;
    fn konst(&self, _: &mut Graph, k: ExprId) -> Poly {
        Poly { c: vec![k], weight: 0 }
    }
    fn add(&self, g: &mut Graph, a: &Poly, b: &Poly) -> Poly {
        let w = a.weight.max(b.weight);
        let (a, b) = (self.raise(g, a, w), self.raise(g, b, w));
        let n = a.c.len().max(b.c.len());
        let zero = g.int(0);
        let c = (0..n).map(|k| g.add2(*a.c.get(k).unwrap_or(&zero), *b.c.get(k).unwrap_or(&zero))).collect();
        Poly { c, weight: w }
    }
    fn mul(&self, g: &mut Graph, a: &Poly, b: &Poly) -> Poly {
        let zero = g.int(0);
        let mut c = vec![zero; a.c.len() + b.c.len() - 1];
        for (i, &x) in a.c.iter().enumerate() {
            for (j, &y) in b.c.iter().enumerate() {
                let p = g.mul2(x, y);
                c[i + j] = g.add2(c[i + j], p);
            }
        }
        Poly { c, weight: a.weight + b.weight }
    }
    fn scale(&self, g: &mut Graph, a: &Poly, k: ExprId) -> Poly {
        Poly { c: a.c.iter().map(|&x| g.mul2(x, k)).collect(), weight: a.weight }
    }
    fn trig(&self, g: &mut Graph) -> (Poly, Poly) {
        let (zero, one, two) = (g.int(0), g.int(1), g.int(2));
        if !self.revolute {
            let t = Poly { c: vec![zero, one], weight: 0 };
            return (t.clone(), t);
        }
        let m1 = g.int(-1);
        (Poly { c: vec![one, zero, m1], weight: 1 }, Poly { c: vec![zero, two, zero], weight: 1 })
    }
}

/// `Σ kᵢ·aᵢ` in a ring.
pub fn combine<R: Ring>(r: &R, g: &mut Graph, terms: &[(ExprId, &R::T)]) -> R::T {
    let zero = g.int(0);
    let mut acc = r.konst(g, zero);
    for (k, a) in terms {
        let t = r.scale(g, a, *k);
        acc = r.add(g, &acc, &t);
    }
    acc
}

/// Random values for every parameter and joint variable, and the pose they give: an
/// expression that vanishes at both samples vanishes identically for this robot (numeric
/// parameters at their values, symbolic ones generic).
pub struct Probe {
    envs: Vec<HashMap<SymbolId, f64>>,
}

impl Probe {
    /// Two samples for `problem`, the symbols looked up in `g` (the problem's graph or a
    /// clone that extends it).
    pub fn new(problem: &Problem, g: &Graph) -> Probe {
        let mut envs = Vec::new();
        for seed in [0x9e37_79b9_7f4a_7c15u64, 0xd1b5_4a32_d192_ed03] {
            let mut state = seed;
            let mut next = move || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                (state >> 11) as f64 / (1u64 << 53) as f64
            };
            let mut by_name: HashMap<String, f64> = HashMap::new();
            for s in g.symbols() {
                if s.value.is_none() {
                    by_name.insert(s.name.clone(), 0.4 + next());
                }
            }
            let q: Vec<f64> = problem.unknowns.iter().map(|_| -2.5 + 5.0 * next()).collect();
            let mut env: HashMap<SymbolId, f64> = HashMap::new();
            for (u, &v) in problem.unknowns.iter().zip(&q) {
                env.insert(u.symbol, v);
            }
            for (name, &v) in &by_name {
                if let Some(s) = g.symbol_by_name(name) {
                    env.entry(s).or_insert(v);
                }
            }
            if let Ok(u0) = problem.u0_at(&q, &|n| by_name.get(n).copied()) {
                for (r, row) in problem.desired.m.iter().enumerate() {
                    for (s, &cell) in row.iter().enumerate() {
                        if let Node::Sym(sym) = g.node(cell) {
                            env.insert(*sym, u0[r][s]);
                        }
                    }
                }
            }
            envs.push(env);
        }
        Probe { envs }
    }

    /// Whether `e` vanishes at every sample (within 1e-9).
    pub fn zero(&self, g: &Graph, e: ExprId) -> bool {
        if g.as_num(e).is_some_and(|n| n.is_zero()) {
            return true;
        }
        self.envs.iter().all(|env| evaluate(g, &[e], &|s| env.get(&s).copied()).is_ok_and(|v| v[0].abs() <= 1e-9))
    }

    /// Whether every entry of `v` vanishes.
    pub fn all_zero(&self, g: &Graph, v: &[ExprId]) -> bool {
        v.iter().all(|&e| self.zero(g, e))
    }
}
