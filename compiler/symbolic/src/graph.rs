//! The expression arena, the symbol table and the simplifying ("smart") constructors.

use rustc_hash::FxHashMap;

use crate::number::Number;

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

/// A node of a [`Graph`]. Copy, 4 bytes. Only meaningful for the graph that made it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(pub(crate) u32);

impl ExprId {
    /// The index of the node in its graph (children always have smaller indices than parents).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A symbol of a [`Graph`]'s symbol table.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SymbolId(pub(crate) u32);

impl SymbolId {
    /// The index of the symbol in its table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An opaque tag the caller gives each symbol; this crate gives it no meaning except
/// [`SymbolKind::INTERMEDIATE`], the kind of the variables that [`crate::optimize()`] introduces.
/// The named constants are conventions for callers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct SymbolKind(pub u8);

impl SymbolKind {
    /// No particular kind.
    pub const GENERIC: SymbolKind = SymbolKind(0);
    /// A joint variable (q, θ, r).
    pub const JOINT_VAR: SymbolKind = SymbolKind(1);
    /// A velocity.
    pub const VELOCITY: SymbolKind = SymbolKind(2);
    /// An acceleration.
    pub const ACCELERATION: SymbolKind = SymbolKind(3);
    /// A constant parameter.
    pub const CONSTANT: SymbolKind = SymbolKind(4);
    /// An inertial parameter.
    pub const INERTIAL: SymbolKind = SymbolKind(5);
    /// A gravity component.
    pub const GRAVITY: SymbolKind = SymbolKind(6);
    /// A base motion quantity.
    pub const BASE_MOTION: SymbolKind = SymbolKind(7);
    /// An external wrench component.
    pub const WRENCH: SymbolKind = SymbolKind(8);
    /// An intermediate variable introduced by the optimizer.
    pub const INTERMEDIATE: SymbolKind = SymbolKind(255);
}

/// An entry of the symbol table.
#[derive(Clone, Debug, PartialEq)]
pub struct Symbol {
    /// The name (unique in the table).
    pub name: String,
    /// The caller's tag.
    pub kind: SymbolKind,
    /// A default numeric value, used by evaluation when the caller gives none.
    pub value: Option<f64>,
}

/// The content of a node. Children are [`ExprId`]s of the same graph.
///
/// See the crate documentation for the canonical form the constructors keep.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A numeric constant.
    Num(Number),
    /// The constant π (exact multiples of π are `Mul([Num(r), Pi])`).
    Pi,
    /// A symbol.
    Sym(SymbolId),
    /// A sum of ≥ 2 terms: non-constant terms sorted by their monomial, then the constant if ≠ 0.
    Add(Box<[ExprId]>),
    /// A product: the coefficient first if ≠ 1, then ≥ 1 factors sorted by their base.
    Mul(Box<[ExprId]>),
    /// `base^k`, `k ∉ {0, 1}`.
    Pow(ExprId, i32),
    /// `sin(x)`.
    Sin(ExprId),
    /// `cos(x)`.
    Cos(ExprId),
    /// `sqrt(x)`.
    Sqrt(ExprId),
    /// `atan2(y, x)`.
    Atan2(ExprId, ExprId),
    /// `sign(x)`: 1, 0 or −1.
    Sign(ExprId),
}

/// The arena of hash-consed expression nodes plus the symbol table.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    nodes: Vec<Node>,
    intern: FxHashMap<Node, ExprId>,
    symbols: Vec<Symbol>,
    symbol_names: FxHashMap<String, SymbolId>,
}

/// Half-turn count of an exact multiple of π: `Some((p, q))` for `(p/q)·π`.
type PiMultiple = (i64, i64);

impl Graph {
    /// An empty graph.
    pub fn new() -> Graph {
        Graph::default()
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the graph has no node.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node with index `i` (`i < self.len()`).
    pub fn id_at(&self, i: usize) -> ExprId {
        assert!(i < self.nodes.len(), "node index out of range");
        ExprId(i as u32)
    }

    /// The content of a node.
    pub fn node(&self, e: ExprId) -> &Node {
        &self.nodes[e.index()]
    }

    /// The children of a node (for `Atan2`: `[y, x]`).
    pub fn children(&self, e: ExprId) -> Vec<ExprId> {
        let mut v = Vec::new();
        self.for_each_child(e, |c| v.push(c));
        v
    }

    pub(crate) fn for_each_child(&self, e: ExprId, mut f: impl FnMut(ExprId)) {
        match self.node(e) {
            Node::Num(_) | Node::Pi | Node::Sym(_) => {}
            Node::Add(xs) | Node::Mul(xs) => xs.iter().copied().for_each(f),
            Node::Pow(x, _) | Node::Sin(x) | Node::Cos(x) | Node::Sqrt(x) | Node::Sign(x) => f(*x),
            Node::Atan2(y, x) => {
                f(*y);
                f(*x)
            }
        }
    }

    /// The node with this content, if it exists (creates nothing).
    pub fn lookup(&self, node: &Node) -> Option<ExprId> {
        self.intern.get(node).copied()
    }

    /// Interns `node` as is (no simplification). Children must already exist.
    fn intern(&mut self, node: Node) -> ExprId {
        crate::budget::charge();
        if let Some(&id) = self.intern.get(&node) {
            return id;
        }
        let id = ExprId(u32::try_from(self.nodes.len()).expect("more than 2^32 nodes"));
        self.nodes.push(node.clone());
        self.intern.insert(node, id);
        id
    }

    // ---- symbols -------------------------------------------------------------------------------

    /// The symbol named `name`, created with `kind` if it does not exist yet (an existing
    /// symbol keeps its kind).
    pub fn symbol(&mut self, name: &str, kind: SymbolKind) -> SymbolId {
        if let Some(&s) = self.symbol_names.get(name) {
            return s;
        }
        let id = SymbolId(u32::try_from(self.symbols.len()).expect("more than 2^32 symbols"));
        self.symbols.push(Symbol { name: name.to_owned(), kind, value: None });
        self.symbol_names.insert(name.to_owned(), id);
        id
    }

    /// The symbol named `name`, if any.
    pub fn symbol_by_name(&self, name: &str) -> Option<SymbolId> {
        self.symbol_names.get(name).copied()
    }

    /// A symbol's entry.
    pub fn symbol_info(&self, s: SymbolId) -> &Symbol {
        &self.symbols[s.index()]
    }

    /// All symbols, indexed by [`SymbolId::index`].
    pub fn symbols(&self) -> &[Symbol] {
        &self.symbols
    }

    /// Sets (or clears) the default value of a symbol.
    pub fn set_value(&mut self, s: SymbolId, value: Option<f64>) {
        self.symbols[s.index()].value = value;
    }

    /// The expression of a symbol.
    pub fn sym(&mut self, s: SymbolId) -> ExprId {
        self.intern(Node::Sym(s))
    }

    /// Shorthand: the expression of the symbol `name` (created with `kind` if new).
    pub fn var(&mut self, name: &str, kind: SymbolKind) -> ExprId {
        let s = self.symbol(name, kind);
        self.sym(s)
    }

    // ---- atoms ---------------------------------------------------------------------------------

    /// A numeric constant.
    pub fn num(&mut self, n: Number) -> ExprId {
        self.intern(Node::Num(n))
    }

    /// The integer `n`.
    pub fn int(&mut self, n: i64) -> ExprId {
        self.num(Number::int(n))
    }

    /// The rational `p/q`.
    pub fn rat(&mut self, p: i64, q: i64) -> ExprId {
        self.num(Number::rat(p, q))
    }

    /// A float constant.
    pub fn float(&mut self, x: f64) -> ExprId {
        self.num(Number::float(x))
    }

    /// π.
    pub fn pi(&mut self) -> ExprId {
        self.intern(Node::Pi)
    }

    /// `(p/q)·π`, exact.
    pub fn pi_times(&mut self, p: i64, q: i64) -> ExprId {
        let r = self.rat(p, q);
        let pi = self.pi();
        self.mul(&[r, pi])
    }

    /// The numeric value of a node if it is a constant.
    pub fn as_num(&self, e: ExprId) -> Option<Number> {
        match self.node(e) {
            Node::Num(n) => Some(*n),
            _ => None,
        }
    }

    // ---- sums ----------------------------------------------------------------------------------

    /// Splits a canonical term into (coefficient, monomial). Returns `None` for a constant.
    fn split_term(&mut self, e: ExprId) -> Option<(Number, ExprId)> {
        match self.node(e) {
            Node::Num(_) => None,
            Node::Mul(fs) => {
                if let Node::Num(c) = self.nodes[fs[0].index()] {
                    let rest: Vec<ExprId> = fs[1..].to_vec();
                    let mono = if rest.len() == 1 { rest[0] } else { self.intern(Node::Mul(rest.into())) };
                    Some((c, mono))
                } else {
                    Some((Number::ONE, e))
                }
            }
            _ => Some((Number::ONE, e)),
        }
    }

    /// `c · mono` for a canonical monomial (no re-simplification needed).
    fn make_term(&mut self, c: Number, mono: ExprId) -> ExprId {
        if c.is_one() {
            return mono;
        }
        let cn = self.num(c);
        let mut fs = vec![cn];
        match self.node(mono) {
            Node::Mul(m) => fs.extend_from_slice(m),
            _ => fs.push(mono),
        }
        self.intern(Node::Mul(fs.into()))
    }

    /// The sum of `terms`, simplified: nested sums flattened, constants folded, equal monomials
    /// collected (`2x + 3x = 5x`, `a − a = 0`), and `k·cos²u·m + k·sin²u·m = k·m`.
    pub fn add(&mut self, terms: &[ExprId]) -> ExprId {
        let mut konst = Number::ZERO;
        let mut order: Vec<ExprId> = Vec::new();
        let mut coeffs: FxHashMap<ExprId, Number> = FxHashMap::default();
        let mut stack: Vec<ExprId> = terms.iter().rev().copied().collect();
        while let Some(t) = stack.pop() {
            match self.node(t) {
                Node::Num(n) => konst = konst + *n,
                Node::Add(ts) => stack.extend(ts.iter().rev()),
                _ => {
                    let (c, mono) = self.split_term(t).expect("not a constant");
                    match coeffs.get_mut(&mono) {
                        Some(old) => *old = *old + c,
                        None => {
                            coeffs.insert(mono, c);
                            order.push(mono);
                        }
                    }
                }
            }
        }
        order.retain(|m| !coeffs[m].is_zero());
        // Pythagoras: k·cos²u·m + k·sin²u·m → k·m
        for i in 0..order.len() {
            let mono = order[i];
            if let Some((partner, rest)) = self.pythagoras_partner(mono)
                && partner != mono
                && coeffs.get(&partner).is_some_and(|c| !c.is_zero() && *c == coeffs[&mono])
            {
                let k = coeffs[&mono];
                let mut args: Vec<ExprId> = Vec::new();
                for &m in &order {
                    if m != mono && m != partner {
                        let t = self.make_term(coeffs[&m], m);
                        args.push(t);
                    }
                }
                let mut rest = rest;
                let kn = self.num(k);
                rest.push(kn);
                let rest = self.mul(&rest);
                args.push(rest);
                let kc = self.num(konst);
                args.push(kc);
                return self.add(&args);
            }
        }
        order.sort_unstable();
        let mut out: Vec<ExprId> = Vec::with_capacity(order.len() + 1);
        for &m in &order {
            let t = self.make_term(coeffs[&m], m);
            out.push(t);
        }
        if !konst.is_zero() || out.is_empty() {
            let k = self.num(konst);
            out.push(k);
        }
        if out.len() == 1 {
            return out[0];
        }
        self.intern(Node::Add(out.into()))
    }

    /// For a monomial containing the factor `cos(u)²`, the monomial with `sin(u)²` instead (if it
    /// exists) and the monomial without that factor.
    fn pythagoras_partner(&self, mono: ExprId) -> Option<(ExprId, Vec<ExprId>)> {
        let factors: Vec<ExprId> = match self.node(mono) {
            Node::Mul(fs) => fs.to_vec(),
            _ => vec![mono],
        };
        for (i, &f) in factors.iter().enumerate() {
            if let Node::Pow(b, 2) = *self.node(f)
                && let Node::Cos(u) = *self.node(b)
            {
                let s = self.lookup(&Node::Sin(u))?;
                let s2 = self.lookup(&Node::Pow(s, 2))?;
                let mut others: Vec<ExprId> = factors.clone();
                others.remove(i);
                let mut with_sin = others.clone();
                with_sin.push(s2);
                with_sin.sort_unstable_by_key(|&x| self.base_of(x));
                let partner = if with_sin.len() == 1 { with_sin[0] } else { self.lookup(&Node::Mul(with_sin.into()))? };
                return Some((partner, others));
            }
        }
        None
    }

    /// `a + b`.
    pub fn add2(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.add(&[a, b])
    }

    /// `a − b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let nb = self.neg(b);
        self.add(&[a, nb])
    }

    /// `−a` (canonically `Mul([-1, a])`, or the coefficient negated).
    pub fn neg(&mut self, a: ExprId) -> ExprId {
        // a sum term by term (not through its primitive part: −(−x − 1/2) is x + 1/2, the
        // form `add` builds, not (1/2)·(2x + 1))
        if let Node::Add(ts) = self.node(a) {
            let ts = ts.to_vec();
            let negated: Vec<ExprId> = ts.iter().map(|&t| self.neg(t)).collect();
            return self.add(&negated);
        }
        let m = self.num(Number::MINUS_ONE);
        self.mul(&[m, a])
    }

    // ---- products ------------------------------------------------------------------------------

    pub(crate) fn base_of(&self, e: ExprId) -> ExprId {
        match self.node(e) {
            Node::Pow(b, _) => *b,
            _ => e,
        }
    }

    /// The product of `factors`, simplified: nested products flattened, constants folded,
    /// equal bases collected (`x·x = x²`, `x²/x = x`), 0 and 1 absorbed, and a small rational
    /// coefficient times a single sum distributed (`−(a + b) = −a − b`, `2·(a + b) = 2a + 2b`;
    /// a float or a rational whose numerator or denominator exceeds 1000 stays a factor).
    pub fn mul(&mut self, factors: &[ExprId]) -> ExprId {
        let mut coeff = Number::ONE;
        let mut order: Vec<ExprId> = Vec::new();
        let mut exps: FxHashMap<ExprId, i64> = FxHashMap::default();
        let mut stack: Vec<ExprId> = factors.iter().rev().copied().collect();
        while let Some(f) = stack.pop() {
            let (base, k) = match self.node(f) {
                Node::Num(n) => {
                    coeff = coeff * *n;
                    continue;
                }
                Node::Mul(fs) => {
                    stack.extend(fs.iter().rev());
                    continue;
                }
                Node::Pow(b, k) => (*b, *k as i64),
                Node::Add(_) => {
                    let (c, prim) = self.primitive(f);
                    coeff = coeff * c;
                    (prim, 1)
                }
                _ => (f, 1),
            };
            match exps.get_mut(&base) {
                Some(old) => *old += k,
                None => {
                    exps.insert(base, k);
                    order.push(base);
                }
            }
        }
        if coeff.is_zero() {
            return self.num(Number::ZERO);
        }
        let mut out: Vec<ExprId> = Vec::new();
        for &b in &order {
            let k = exps[&b];
            if k == 0 {
                continue;
            }
            let p = self.pow(b, i32::try_from(k).expect("exponent overflow"));
            match self.node(p) {
                Node::Num(n) => coeff = coeff * *n,
                Node::Mul(fs) => {
                    for &g in fs.iter() {
                        match self.node(g) {
                            Node::Num(n) => coeff = coeff * *n,
                            _ => out.push(g),
                        }
                    }
                }
                _ => out.push(p),
            }
        }
        if coeff.is_zero() {
            return self.num(Number::ZERO);
        }
        out.sort_unstable_by_key(|&x| self.base_of(x));
        if out.is_empty() {
            return self.num(coeff);
        }
        if out.len() == 1 {
            if coeff.is_one() {
                return out[0];
            }
            // a small exact coefficient is distributed (−(a + b) = −a − b, (1/4)·(4a + 3π) =
            // a + 3π/4: the form `add` builds, so that x/1 = x); a float or a large rational
            // stays a factor (3.879·(a + b) costs one multiplication, 3.879·a + 3.879·b one a
            // term: numeric inertial parameters, whose contents `primitive` does not extract)
            if small_rational(coeff)
                && let Node::Add(ts) = self.node(out[0])
            {
                let ts = ts.to_vec();
                let c = self.num(coeff);
                let scaled: Vec<ExprId> = ts.iter().map(|&t| self.mul(&[c, t])).collect();
                return self.add(&scaled);
            }
        }
        if !coeff.is_one() {
            let c = self.num(coeff);
            out.insert(0, c);
        }
        self.intern(Node::Mul(out.into()))
    }

    /// Splits a sum into `content · primitive`: the primitive sum has coefficients with no
    /// common rational factor and a positive first term (only the sign is taken out when a
    /// coefficient is a float, or when the rational content's numerator or denominator
    /// exceeds 1000). Products keep their sums primitive, so that `(−a − b)·z` and
    /// `−(a + b)·z` are one node.
    fn primitive(&mut self, e: ExprId) -> (Number, ExprId) {
        let Node::Add(ts) = self.node(e) else { return (Number::ONE, e) };
        let ts = ts.to_vec();
        let coeffs: Vec<Number> = ts
            .iter()
            .map(|&t| match self.node(t) {
                Node::Num(n) => *n,
                Node::Mul(fs) => match self.node(fs[0]) {
                    Node::Num(c) => *c,
                    _ => Number::ONE,
                },
                _ => Number::ONE,
            })
            .collect();
        let sign: i128 = if self.is_negative_form(e) { -1 } else { 1 };
        let mut content = Number::int(sign as i64);
        if coeffs.iter().all(|c| matches!(c, Number::Rat(..))) {
            let (mut g, mut l) = (0i128, 1i128);
            let mut ok = true;
            for c in &coeffs {
                if let Number::Rat(p, q) = *c {
                    g = gcd(g, p as i128);
                    let q = q as i128;
                    match (l / gcd(l, q)).checked_mul(q) {
                        Some(v) if i64::try_from(v).is_ok() => l = v,
                        _ => ok = false,
                    }
                }
            }
            // a small content only (`2a + 2b`, `a/2 + b/3`): the contents of decimal data
            // (0.030756 = 7689/250000) would cost a multiplication in every product that holds
            // the sum, and share nothing
            if ok
                && g.abs() <= SMALL as i128
                && l <= SMALL as i128
                && let Ok(g) = i64::try_from(sign * g)
            {
                content = Number::rat(g, l as i64);
            }
        }
        if content.is_one() {
            return (Number::ONE, e);
        }
        let inv = content.recip();
        let mut scaled = Vec::with_capacity(ts.len());
        for &t in &ts {
            let st = match self.node(t) {
                Node::Num(n) => self.num(*n * inv),
                _ => {
                    let (c, mono) = self.split_term(t).expect("not a constant");
                    self.make_term(c * inv, mono)
                }
            };
            scaled.push(st);
        }
        (content, self.add(&scaled))
    }

    /// `a · b`.
    pub fn mul2(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.mul(&[a, b])
    }

    /// `a / b` (as `a · b⁻¹`).
    pub fn div(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let ib = self.pow(b, -1);
        self.mul(&[a, ib])
    }

    /// `base^k`, simplified: `x⁰ = 1`, `x¹ = x`, constants folded, `(x^a)^b = x^(ab)`,
    /// `(x·y)^k = x^k·y^k`, and `sqrt(r)^k` of a rational `r ≥ 0` made exact.
    pub fn pow(&mut self, base: ExprId, k: i32) -> ExprId {
        if k == 0 {
            return self.num(Number::ONE);
        }
        if k == 1 {
            return base;
        }
        match self.node(base).clone() {
            Node::Num(n) => self.num(n.powi(k as i64)),
            Node::Pow(b, j) => match j.checked_mul(k) {
                Some(jk) => self.pow(b, jk),
                None => self.intern(Node::Pow(base, k)),
            },
            Node::Mul(fs) => {
                let ps: Vec<ExprId> = fs.iter().map(|&f| self.pow(f, k)).collect();
                self.mul(&ps)
            }
            Node::Add(_) => {
                let (c, prim) = self.primitive(base);
                if c.is_one() {
                    self.intern(Node::Pow(base, k))
                } else {
                    let ck = self.num(c.powi(k as i64));
                    let p = self.intern(Node::Pow(prim, k));
                    self.mul(&[ck, p])
                }
            }
            Node::Sqrt(a) if matches!(self.node(a), Node::Num(Number::Rat(p, _)) if *p >= 0) => {
                let q = k.div_euclid(2);
                let r = k.rem_euclid(2);
                let aq = self.pow(a, q);
                if r == 0 { aq } else { self.mul(&[aq, base]) }
            }
            _ => self.intern(Node::Pow(base, k)),
        }
    }

    // ---- functions -----------------------------------------------------------------------------

    /// Whether `e` is in "negative form" (a negative constant, a product with a negative
    /// coefficient, or a sum whose first term is): then `sin`, `sign` take the sign out.
    pub fn is_negative_form(&self, e: ExprId) -> bool {
        match self.node(e) {
            Node::Num(n) => n.is_negative(),
            Node::Mul(fs) => matches!(self.node(fs[0]), Node::Num(n) if n.is_negative()),
            Node::Add(ts) => self.is_negative_form(ts[0]),
            _ => false,
        }
    }

    fn pi_multiple(&self, e: ExprId) -> Option<PiMultiple> {
        match self.node(e) {
            Node::Pi => Some((1, 1)),
            Node::Mul(fs) if fs.len() == 2 => match (self.node(fs[0]), self.node(fs[1])) {
                (Node::Num(Number::Rat(p, q)), Node::Pi) => Some((*p, *q)),
                _ => None,
            },
            _ => None,
        }
    }

    /// `sin(n·π/12)` exactly when it is one of 0, ±1/2, ±√2/2, ±√3/2, ±1.
    fn sin_twelfths(&mut self, n: i64) -> Option<ExprId> {
        let n = n.rem_euclid(24);
        let (m, sign) = if n < 12 { (n, 1) } else { (n - 12, -1) };
        let m = if m > 6 { 12 - m } else { m };
        let v = match m {
            0 => self.int(0),
            2 => self.rat(1, 2),
            3 | 4 => {
                let r = self.int(if m == 3 { 2 } else { 3 });
                let s = self.sqrt(r);
                let h = self.rat(1, 2);
                self.mul(&[h, s])
            }
            6 => self.int(1),
            _ => return None,
        };
        Some(if sign < 0 { self.neg(v) } else { v })
    }

    /// If `arg = u + k·π/2` (a sum with such a constant term), returns `(u, k mod 4)`.
    fn quarter_shift(&mut self, arg: ExprId) -> Option<(ExprId, i64)> {
        let Node::Add(ts) = self.node(arg) else { return None };
        let ts = ts.to_vec();
        for (i, &t) in ts.iter().enumerate() {
            if let Some((p, q)) = self.pi_multiple(t)
                && (2 * p as i128) % q as i128 == 0
            {
                let k = ((2 * p as i128 / q as i128).rem_euclid(4)) as i64;
                let mut rest = ts.clone();
                rest.remove(i);
                let u = self.add(&rest);
                return Some((u, k));
            }
        }
        None
    }

    /// `sin(x)`, simplified: exact values at multiples of π/6 and π/4, `sin(u + kπ/2)` shifted to
    /// `±sin u` / `±cos u`, `sin(−x) = −sin(x)`, floats folded.
    pub fn sin(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_num(x) {
            if n.is_zero() {
                return self.int(0);
            }
            if let Number::Float(f) = n {
                return self.float(f.sin());
            }
        }
        if let Some((p, q)) = self.pi_multiple(x)
            && (12 * p as i128) % q as i128 == 0
            && let Some(v) = self.sin_twelfths((12 * p as i128 / q as i128 % 24) as i64)
        {
            return v;
        }
        if let Some((u, k)) = self.quarter_shift(x) {
            let v = if k % 2 == 0 { self.sin(u) } else { self.cos(u) };
            return if k >= 2 { self.neg(v) } else { v };
        }
        if self.is_negative_form(x) {
            let nx = self.neg(x);
            let s = self.sin(nx);
            return self.neg(s);
        }
        self.intern(Node::Sin(x))
    }

    /// `cos(x)`, simplified like [`Graph::sin`], with `cos(−x) = cos(x)`.
    pub fn cos(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_num(x) {
            if n.is_zero() {
                return self.int(1);
            }
            if let Number::Float(f) = n {
                return self.float(f.cos());
            }
        }
        if let Some((p, q)) = self.pi_multiple(x)
            && (12 * p as i128) % q as i128 == 0
            && let Some(v) = self.sin_twelfths((12 * p as i128 / q as i128 % 24) as i64 + 6)
        {
            return v;
        }
        if let Some((u, k)) = self.quarter_shift(x) {
            // cos(u + π/2) = −sin u, cos(u + π) = −cos u, cos(u + 3π/2) = sin u
            let v = if k % 2 == 0 { self.cos(u) } else { self.sin(u) };
            return if k == 1 || k == 2 { self.neg(v) } else { v };
        }
        if self.is_negative_form(x) {
            let nx = self.neg(x);
            return self.cos(nx);
        }
        self.intern(Node::Cos(x))
    }

    /// `sqrt(x)`, exact for rational squares, folded for floats.
    pub fn sqrt(&mut self, x: ExprId) -> ExprId {
        match self.as_num(x) {
            Some(n @ Number::Rat(..)) => match n.exact_sqrt() {
                Some(r) => self.num(r),
                None => self.intern(Node::Sqrt(x)),
            },
            Some(Number::Float(f)) => self.float(f.sqrt()),
            None => self.intern(Node::Sqrt(x)),
        }
    }

    /// `atan2(y, x)`, folded for constants.
    pub fn atan2(&mut self, y: ExprId, x: ExprId) -> ExprId {
        if let (Some(a), Some(b)) = (self.as_num(y), self.as_num(x)) {
            if a.is_zero() && b.to_f64() > 0.0 {
                return self.int(0);
            }
            return self.float(a.to_f64().atan2(b.to_f64()));
        }
        self.intern(Node::Atan2(y, x))
    }

    /// `sign(x)`, folded for constants, `sign(sign x) = sign x`, `sign(−x) = −sign(x)`.
    pub fn sign(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_num(x) {
            let v = n.to_f64();
            return if v > 0.0 {
                self.int(1)
            } else if v < 0.0 {
                self.int(-1)
            } else if v == 0.0 {
                self.int(0)
            } else {
                self.float(f64::NAN)
            };
        }
        if let Node::Sign(_) = self.node(x) {
            return x;
        }
        if self.is_negative_form(x) {
            let nx = self.neg(x);
            let s = self.sign(nx);
            return self.neg(s);
        }
        self.intern(Node::Sign(x))
    }

    /// Rebuilds `e`'s node through the smart constructors with each child mapped by `f`.
    pub fn rebuild_with(&mut self, e: ExprId, mut f: impl FnMut(ExprId) -> ExprId) -> ExprId {
        match self.node(e).clone() {
            Node::Num(_) | Node::Pi | Node::Sym(_) => e,
            Node::Add(ts) => {
                let ts: Vec<ExprId> = ts.iter().map(|&t| f(t)).collect();
                self.add(&ts)
            }
            Node::Mul(fs) => {
                let fs: Vec<ExprId> = fs.iter().map(|&t| f(t)).collect();
                self.mul(&fs)
            }
            Node::Pow(b, k) => {
                let b = f(b);
                self.pow(b, k)
            }
            Node::Sin(x) => {
                let x = f(x);
                self.sin(x)
            }
            Node::Cos(x) => {
                let x = f(x);
                self.cos(x)
            }
            Node::Sqrt(x) => {
                let x = f(x);
                self.sqrt(x)
            }
            Node::Sign(x) => {
                let x = f(x);
                self.sign(x)
            }
            Node::Atan2(y, x) => {
                let y = f(y);
                let x = f(x);
                self.atan2(y, x)
            }
        }
    }
}

/// The largest numerator or denominator of a "small" rational: the contents `primitive` takes
/// out of sums and the coefficients `mul` distributes over a sum.
const SMALL: i64 = 1000;

/// Whether `n` is a rational p/q with |p|, q ≤ [`SMALL`].
fn small_rational(n: Number) -> bool {
    matches!(n, Number::Rat(p, q) if p.abs() <= SMALL && q <= SMALL)
}
