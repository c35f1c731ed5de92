//! Polynomial factorisation of expressions, good enough for the determinants of robot
//! Jacobians (the singularity conditions of guide 2.9.4).
//!
//! # Method
//!
//! 1. The sines and cosines of sums are expanded ([`expand_trig`]) so that every angle appears
//!    through sin u, cos u of its own.
//! 2. The expression becomes a polynomial with rational coefficients over **atoms**: symbols,
//!    `sin u`, `cos u`, and any other node that is not a sum, product, constant or positive
//!    integer power (`sqrt x`, `atan2`, `x⁻¹`, π …).
//! 3. The polynomial is **reduced** with cos²u = 1 − sin²u: every polynomial is then linear in
//!    each cosine, which is a canonical form in the ring Q[atoms]/(sin²u + cos²u − 1) (equal
//!    expressions get one form).
//! 4. Factors are extracted from it:
//!    - the numeric content (gcd of the coefficients; the sign of the leading term);
//!    - the monomial content (each atom to the least exponent of all the terms: `D3`, `S5`);
//!    - each cosine, by trial division in the reduced ring (C3 is not a monomial factor once
//!      C3² has become 1 − S3²);
//!    - sums, by trial: for each symbol or angle the polynomial depends on, its coefficients
//!      (in the basis xᵏ, or sinᵏu, sinᵏu·cos u for an angle) are free of it; a factor free of
//!      the symbol divides every coefficient, so the coefficient with fewest terms is factored
//!      recursively and each of its factors is tried on the polynomial.
//!
//!    Trial division by f in the reduced ring multiplies numerator and divisor by the conjugate
//!    of f in each cosine it holds (cos u → −cos u), which leaves a divisor without cosines, then
//!    divides exactly in Q[atoms] (lex order). What remains is returned as one factor (it may
//!    still be reducible: this is not a complete multivariate factoriser).
//! 5. Each factor is written back as an expression with [`contract_trig`]
//!    (`S2·C3 + C2·S3 → sin(θ2 + θ3)`), so factors read like the guide's.
//!
//! The product of the factors is equal to the input as a function (not necessarily as a node:
//! the identity cos² + sin² = 1 and sums of angles may have been used).

use std::collections::{BTreeMap, HashMap};

use crate::graph::{ExprId, Graph, Node};
use crate::number::Number;
use crate::trig::{contract_trig, expand_trig};

/// An expression as `coefficient · Π baseᵏ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Factored {
    /// The numeric content (0 for the zero expression, then `factors` is empty).
    pub coefficient: Number,
    /// The factors and their multiplicities, monomial factors (atoms) first, each factor
    /// with no numeric content and a positive leading coefficient.
    pub factors: Vec<(ExprId, u32)>,
}

impl Factored {
    /// `coefficient · Π baseᵏ` as one expression.
    pub fn to_expr(&self, g: &mut Graph) -> ExprId {
        let mut fs = vec![g.num(self.coefficient)];
        for &(f, k) in &self.factors {
            fs.push(g.pow(f, k as i32));
        }
        g.mul(&fs)
    }

    /// The number of factors counted with multiplicity.
    pub fn count(&self) -> u32 {
        self.factors.iter().map(|(_, k)| k).sum()
    }
}

/// Factorises `e` (see the module docs).
pub fn factor(g: &mut Graph, e: ExprId) -> Factored {
    let e = expand_trig(g, e);
    let mut ctx = Ctx { atoms: Vec::new(), index: HashMap::new(), sin_of_cos: Vec::new(), cache: HashMap::new() };
    ctx.collect_atoms(g, e);
    let p = ctx.poly_of(g, e);
    let p = ctx.reduce(&p);
    let (coefficient, fs) = ctx.factor_poly(&p);
    let mut factors = Vec::new();
    for (f, k) in fs {
        let x = ctx.to_expr(g, &f);
        let x = contract_trig(g, x);
        factors.push((x, k));
    }
    Factored { coefficient, factors }
}

/// Exponent vector over the atoms of the context (lex order on it is the monomial order).
type Mono = Vec<u16>;
/// A polynomial: monomial → non-zero coefficient.
type Poly = BTreeMap<Mono, Number>;

struct Ctx {
    atoms: Vec<ExprId>,
    index: HashMap<ExprId, usize>,
    /// (cos atom, its sin atom) pairs.
    sin_of_cos: Vec<(usize, usize)>,
    cache: HashMap<ExprId, Poly>,
}

fn is_atom(g: &Graph, e: ExprId) -> bool {
    match g.node(e) {
        Node::Num(_) | Node::Add(_) | Node::Mul(_) => false,
        Node::Pow(_, k) => *k < 0,
        _ => true,
    }
}

fn add_term(p: &mut Poly, m: Mono, c: Number) {
    let v = match p.get(&m) {
        Some(&x) => x + c,
        None => c,
    };
    if v.is_zero() || matches!(v, Number::Float(x) if x.abs() < 1e-300) {
        p.remove(&m);
    } else {
        p.insert(m, v);
    }
}

fn mono_mul(a: &Mono, b: &Mono) -> Mono {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

fn mul(a: &Poly, b: &Poly) -> Poly {
    let mut out = Poly::new();
    for (ma, ca) in a {
        for (mb, cb) in b {
            add_term(&mut out, mono_mul(ma, mb), *ca * *cb);
        }
    }
    out
}

fn add(a: &Poly, b: &Poly) -> Poly {
    let mut out = a.clone();
    for (m, c) in b {
        add_term(&mut out, m.clone(), *c);
    }
    out
}

fn scale(a: &Poly, k: Number) -> Poly {
    let mut out = Poly::new();
    for (m, c) in a {
        add_term(&mut out, m.clone(), *c * k);
    }
    out
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

/// The numeric content: gcd of numerators over lcm of denominators (rationals), with the
/// sign of the leading term; the leading coefficient when a float is involved.
fn content(p: &Poly) -> Number {
    let Some((_, &lead)) = p.last_key_value() else { return Number::ONE };
    let mut num: i128 = 0;
    let mut den: i128 = 1;
    for c in p.values() {
        match *c {
            Number::Rat(a, b) => {
                num = gcd(num, a as i128);
                let (b, d) = (b as i128, den);
                den = d / gcd(d, b) * b;
                if den > i64::MAX as i128 {
                    return lead;
                }
            }
            Number::Float(_) => return lead,
        }
    }
    let c = Number::rat(num as i64, den as i64);
    if lead.is_negative() { -c } else { c }
}

impl Ctx {
    fn atom(&mut self, e: ExprId) -> usize {
        if let Some(&i) = self.index.get(&e) {
            return i;
        }
        self.atoms.push(e);
        self.index.insert(e, self.atoms.len() - 1);
        self.atoms.len() - 1
    }

    fn collect_atoms(&mut self, g: &mut Graph, e: ExprId) {
        let mut seen = std::collections::HashSet::new();
        let mut stack = vec![e];
        let mut found = Vec::new();
        while let Some(x) = stack.pop() {
            if !seen.insert(x) {
                continue;
            }
            if is_atom(g, x) {
                found.push(x);
                continue;
            }
            stack.extend(g.children(x));
        }
        found.sort();
        for x in found {
            self.atom(x);
        }
        // every cosine gets its sine (the reduction cos² = 1 − sin² needs it)
        let mut k = 0;
        while k < self.atoms.len() {
            if let Node::Cos(u) = *g.node(self.atoms[k]) {
                let s = g.sin(u);
                if let Node::Sin(_) = g.node(s) {
                    let si = self.atom(s);
                    self.sin_of_cos.push((k, si));
                }
            }
            k += 1;
        }
    }

    fn zero_mono(&self) -> Mono {
        vec![0; self.atoms.len()]
    }

    fn constant(&self, c: Number) -> Poly {
        let mut p = Poly::new();
        add_term(&mut p, self.zero_mono(), c);
        p
    }

    fn atom_poly(&self, i: usize) -> Poly {
        let mut m = self.zero_mono();
        m[i] = 1;
        let mut p = Poly::new();
        p.insert(m, Number::ONE);
        p
    }

    fn poly_of(&mut self, g: &Graph, e: ExprId) -> Poly {
        if let Some(p) = self.cache.get(&e) {
            return p.clone();
        }
        let p = match g.node(e) {
            Node::Num(n) => self.constant(*n),
            Node::Add(ts) => {
                let mut acc = Poly::new();
                for &t in ts.iter() {
                    let q = self.poly_of(g, t);
                    acc = add(&acc, &q);
                }
                acc
            }
            Node::Mul(fs) => {
                let mut acc = self.constant(Number::ONE);
                for &f in fs.iter() {
                    let q = self.poly_of(g, f);
                    acc = mul(&acc, &q);
                }
                acc
            }
            Node::Pow(b, k) if *k > 0 => {
                let q = self.poly_of(g, *b);
                let mut acc = self.constant(Number::ONE);
                for _ in 0..*k {
                    acc = mul(&acc, &q);
                }
                acc
            }
            _ => {
                let i = self.index[&e];
                self.atom_poly(i)
            }
        };
        self.cache.insert(e, p.clone());
        p
    }

    /// cos²u → 1 − sin²u everywhere.
    fn reduce(&self, p: &Poly) -> Poly {
        let mut cur = p.clone();
        for &(ci, si) in &self.sin_of_cos {
            if !cur.keys().any(|m| m[ci] >= 2) {
                continue;
            }
            let mut out = Poly::new();
            for (m, c) in &cur {
                let k = m[ci] / 2;
                if k == 0 {
                    add_term(&mut out, m.clone(), *c);
                    continue;
                }
                let mut base = m.clone();
                base[ci] %= 2;
                // (1 − s²)^k = Σ C(k, j) (−1)^j s^{2j}
                let mut binom: i64 = 1;
                for j in 0..=k {
                    let mut mm = base.clone();
                    mm[si] += 2 * j;
                    let sign = if j % 2 == 0 { 1 } else { -1 };
                    add_term(&mut out, mm, *c * Number::int(sign * binom));
                    binom = binom * (k - j) as i64 / (j + 1) as i64;
                }
            }
            cur = out;
        }
        cur
    }

    /// `p / d` exactly in Q[atoms], or `None`.
    fn div_free(&self, p: &Poly, d: &Poly) -> Option<Poly> {
        let (lm, lc) = d.last_key_value().map(|(m, c)| (m.clone(), *c))?;
        let inv = lc.recip();
        let mut q = Poly::new();
        let mut r = p.clone();
        let mut steps = 0usize;
        while let Some((m, c)) = r.last_key_value().map(|(m, c)| (m.clone(), *c)) {
            steps += 1;
            if steps > 100_000 || m.iter().zip(&lm).any(|(a, b)| a < b) {
                return None;
            }
            let t: Mono = m.iter().zip(&lm).map(|(a, b)| a - b).collect();
            let k = c * inv;
            add_term(&mut q, t.clone(), k);
            for (dm, dc) in d {
                add_term(&mut r, mono_mul(dm, &t), -(*dc * k));
            }
            // a float leading term that did not cancel exactly
            if r.contains_key(&m) {
                r.remove(&m);
                if !matches!(c, Number::Float(_)) {
                    return None;
                }
            }
        }
        Some(q)
    }

    /// `p / f` in the reduced ring, reduced, or `None`.
    fn div_reduced(&self, p: &Poly, f: &Poly) -> Option<Poly> {
        let mut num = p.clone();
        let mut den = f.clone();
        for &(ci, _) in &self.sin_of_cos {
            if !den.keys().any(|m| m[ci] > 0) {
                continue;
            }
            let mut conj = Poly::new();
            for (m, c) in &den {
                add_term(&mut conj, m.clone(), if m[ci] % 2 == 1 { -*c } else { *c });
            }
            num = self.reduce(&mul(&num, &conj));
            den = self.reduce(&mul(&den, &conj));
        }
        if den.is_empty() {
            return None;
        }
        self.div_free(&num, &den).map(|q| self.reduce(&q))
    }

    /// The groups of atoms that act as one variable: a symbol (any atom), or an angle (its
    /// sine and cosine).
    fn variables(&self, p: &Poly) -> Vec<Vec<usize>> {
        let used: Vec<bool> = (0..self.atoms.len()).map(|i| p.keys().any(|m| m[i] > 0)).collect();
        let mut out = Vec::new();
        let mut taken = vec![false; self.atoms.len()];
        for &(ci, si) in &self.sin_of_cos {
            if used[ci] || used[si] {
                out.push(vec![si, ci]);
                taken[ci] = true;
                taken[si] = true;
            }
        }
        for i in 0..self.atoms.len() {
            if used[i] && !taken[i] {
                out.push(vec![i]);
            }
        }
        out
    }

    /// Coefficients of `p` with respect to the atoms `vars`.
    fn coefficients(&self, p: &Poly, vars: &[usize]) -> Vec<Poly> {
        let mut groups: BTreeMap<Vec<u16>, Poly> = BTreeMap::new();
        for (m, c) in p {
            let key: Vec<u16> = vars.iter().map(|&v| m[v]).collect();
            let mut rest = m.clone();
            for &v in vars {
                rest[v] = 0;
            }
            add_term(groups.entry(key).or_default(), rest, *c);
        }
        groups.into_values().collect()
    }

    fn factor_poly(&self, p: &Poly) -> (Number, Vec<(Poly, u32)>) {
        if p.is_empty() {
            return (Number::ZERO, Vec::new());
        }
        let coef = content(p);
        let mut p = scale(p, coef.recip());
        let mut out: Vec<(Poly, u32)> = Vec::new();
        let mut coef = coef;
        // monomial content
        let n = self.atoms.len();
        let mut min = vec![u16::MAX; n];
        for m in p.keys() {
            for (x, &e) in min.iter_mut().zip(m) {
                *x = (*x).min(e);
            }
        }
        if min.iter().any(|&e| e > 0) {
            let mut q = Poly::new();
            for (m, c) in &p {
                q.insert(m.iter().zip(&min).map(|(a, b)| a - b).collect(), *c);
            }
            p = q;
            for (i, &e) in min.iter().enumerate() {
                if e > 0 {
                    out.push((self.atom_poly(i), e as u32));
                }
            }
        }
        // cosines
        for &(ci, _) in &self.sin_of_cos {
            let c = self.atom_poly(ci);
            let mut k = 0;
            while p.len() > 1 && p.keys().any(|m| m[ci] > 0 || m[self.sin_of_cos_sin(ci)] > 0) {
                match self.div_reduced(&p, &c) {
                    Some(q) => {
                        p = q;
                        k += 1;
                    }
                    None => break,
                }
            }
            if k > 0 {
                push(&mut out, c, k);
            }
        }
        // sums, by trial with the factors of the simplest coefficient
        if p.len() > 1 {
            for vars in self.variables(&p) {
                if p.len() <= 1 {
                    break;
                }
                let coeffs = self.coefficients(&p, &vars);
                if coeffs.len() < 2 {
                    continue;
                }
                let Some(simplest) = coeffs.iter().min_by_key(|c| c.len()) else { continue };
                if simplest.len() < 2 {
                    continue;
                }
                let (_, fs) = self.factor_poly(simplest);
                for (f, _) in fs {
                    if f.len() < 2 {
                        continue;
                    }
                    let mut k = 0;
                    while p.len() > 1 {
                        match self.div_reduced(&p, &f) {
                            Some(q) => {
                                p = q;
                                k += 1;
                            }
                            None => break,
                        }
                    }
                    if k > 0 {
                        push(&mut out, f, k);
                    }
                }
            }
        }
        let c = content(&p);
        if !c.is_zero() {
            coef = coef * c;
            p = scale(&p, c.recip());
        }
        let one = self.constant(Number::ONE);
        if p != one && !p.is_empty() {
            if p.len() == 1 {
                // a monomial left by a division: its atoms
                let m = p.keys().next().cloned().unwrap_or_default();
                for (i, &e) in m.iter().enumerate() {
                    if e > 0 {
                        push(&mut out, self.atom_poly(i), e as u32);
                    }
                }
            } else {
                push(&mut out, p, 1);
            }
        }
        // normalise each factor: no numeric content, positive leading coefficient
        let mut norm = Vec::new();
        for (f, k) in out {
            let c = content(&f);
            coef = coef * c.powi(k as i64);
            push(&mut norm, scale(&f, c.recip()), k);
        }
        (coef, norm)
    }

    fn sin_of_cos_sin(&self, ci: usize) -> usize {
        self.sin_of_cos.iter().find(|(c, _)| *c == ci).map(|(_, s)| *s).unwrap_or(ci)
    }

    fn to_expr(&self, g: &mut Graph, p: &Poly) -> ExprId {
        let mut terms = Vec::with_capacity(p.len());
        for (m, c) in p {
            let mut fs = vec![g.num(*c)];
            for (i, &e) in m.iter().enumerate() {
                if e > 0 {
                    fs.push(g.pow(self.atoms[i], e as i32));
                }
            }
            terms.push(g.mul(&fs));
        }
        g.add(&terms)
    }
}

fn push(out: &mut Vec<(Poly, u32)>, f: Poly, k: u32) {
    if let Some(x) = out.iter_mut().find(|(g, _)| *g == f) {
        x.1 += k;
    } else {
        out.push((f, k));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::SymbolKind;

    #[test]
    fn cosine_hidden_by_the_reduction_is_found() {
        let mut g = Graph::new();
        let (x, d) = (g.var("x", SymbolKind::JOINT_VAR), g.var("D", SymbolKind::CONSTANT));
        let (s, c) = (g.sin(x), g.cos(x));
        // C·(D + S·C) = D·C + S·C² → D·C + S − S³
        let sc = g.mul2(s, c);
        let sum = g.add2(d, sc);
        let e = g.mul2(c, sum);
        let f = factor(&mut g, e);
        assert!(f.factors.iter().any(|&(b, k)| b == c && k == 1), "{:?}", f);
        assert_eq!(f.count(), 2);
    }
}
