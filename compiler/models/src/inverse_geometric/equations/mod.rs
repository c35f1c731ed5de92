//! The equation types of table 2.1 (Paul's method) and their closed-form solutions with every
//! branch.
//!
//! An equation of (2.11) is read as a polynomial in the sines and cosines of the unknowns
//! ([`collect`]); [`Form`] is what the recogniser of [`super::paul`] found, with every
//! coefficient that vanishes already replaced by 0; [`Form::solve`] writes the step: named
//! intermediates, guards (existence conditions), the degenerate case, the branches.
//!
//! The types and their solutions (θ an unknown angle, r an unknown length, ε = ±1):
//! - type 1, X r = Y: r = Y/X (X ≠ 0).
//! - type 2, X Sθ + Y Cθ = Z: with D = X² + Y² − Z² ≥ 0,
//!   θ = atan2(X Z + ε Y √D, Y Z − ε X √D); when Z = 0, θ = atan2(−Y, X) and θ + π.
//!   X = Y = Z = 0: θ is free.
//! - type 3, X1 Sθ = Y1 and X2 Cθ = Y2: θ = atan2(Y1/X1, Y2/X2) (X1 X2 ≠ 0); more generally
//!   two independent equations linear in (Sθ, Cθ), a1 S + b1 C = z1, a2 S + b2 C = z2:
//!   θ = atan2((z1 b2 − z2 b1)/Δ, (a1 z2 − a2 z1)/Δ) with Δ = a1 b2 − a2 b1 ≠ 0.
//! - type 4, X1 r Sθ = Y1 and X2 r Cθ = Y2: with D = Y1² X2² + Y2² X1², r = ε √D/(X1 X2),
//!   θ = atan2(ε Y1 X2, ε Y2 X1). D = 0: r = 0 and θ is free.
//! - type 5, X1 Sθ = Y1 + Z1 r and X2 Cθ = Y2 + Z2 r: S² + C² = 1 gives A r² + 2B r + C = 0,
//!   r = (−B + ε √(B² − AC))/A, then θ = atan2((Y1 + Z1 r)/X1, (Y2 + Z2 r)/X2).
//! - types 6, 7 and 8, two equations in θi and θj, linear in (Sθj, Cθj) with a matrix of
//!   orthogonal rows of equal norm W (W Sθj, W Cθj for type 6; W1 Cθj + W2 Sθj,
//!   W1 Sθj − W2 Cθj for type 7; the rotation by θi of type 8, X C(i) + Y C(i+j) = Z1,
//!   X S(i) + Y S(i+j) = Z2): the sum of their squares eliminates θj and leaves an equation of
//!   type 2 (or 9, 10) in θi, solved as such; θj then follows from the same two equations, a
//!   type 3 pair.
//! - type 9, X Cθ = Y: with D = X² − Y² ≥ 0 (|Cθ| ≤ 1), θ = atan2(ε √D/X, Y/X). X = Y = 0:
//!   θ is free.
//! - type 10, X Sθ = Y: θ = atan2(Y/X, ε √D/X), D = X² − Y² ≥ 0.

pub mod collect;

use robotc_symbolic::{ExprId, Graph, Node, SymbolKind};

use super::{Branch, EquationType, Free, Guard, Named, StepSolve};

/// X Sθ + Y Cθ = Z.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linear {
    /// X, the coefficient of Sθ.
    pub sin: ExprId,
    /// Y, the coefficient of Cθ.
    pub cos: ExprId,
    /// Z.
    pub rhs: ExprId,
}

/// A recognised equation (or pair of equations), its vanishing coefficients replaced by 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Form {
    /// Type 1: X r = Y (`sin` unused: `Linear { sin: X, cos: 0, rhs: Y }`).
    Length(Linear),
    /// Types 2, 9, 10 in one angle.
    Angle(Linear),
    /// Type 3: two independent equations linear in the sine and cosine of one angle.
    Pair(Linear, Linear),
    /// Type 4: X1 r Sθ = Y1 (`Linear { sin: X1, rhs: Y1 }`), X2 r Cθ = Y2
    /// (`Linear { cos: X2, rhs: Y2 }`); solves (θ, r).
    Type4(Linear, Linear),
    /// Type 5: X1 Sθ = Y1 + Z1 r, X2 Cθ = Y2 + Z2 r as (X1, Y1, Z1), (X2, Y2, Z2); solves (θ, r).
    Type5([ExprId; 3], [ExprId; 3]),
    /// Types 6, 7, 8: the equation of type 2 in θi left by the elimination of θj.
    Eliminated(u8, Linear),
}

/// A step's parts as [`Form::solve`] writes them.
#[derive(Clone, Debug)]
pub struct Parts {
    /// The type of table 2.1.
    pub equation: EquationType,
    /// The named intermediates.
    pub intermediates: Vec<Named>,
    /// The existence conditions.
    pub guards: Vec<Guard>,
    /// The degenerate case.
    pub free: Option<Free>,
    /// The branches.
    pub solve: StepSolve,
}

/// Whether `e` is the number 0.
fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| n.is_zero())
}

/// Whether `e` is a nonzero number.
fn is_nonzero_number(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| !n.is_zero())
}

/// Writes the intermediates of one step: names `{letter}{step}` (then `_`, `__` … when the
/// robot already has the name), trivial values (a number, a symbol, a signed symbol) not named.
struct Namer<'a> {
    g: &'a mut Graph,
    step: usize,
    intermediates: Vec<Named>,
}

impl Namer<'_> {
    fn name(&mut self, letter: &str, e: ExprId) -> ExprId {
        if trivial(self.g, e) {
            return e;
        }
        let mut name = format!("{letter}{}", self.step);
        while self.g.symbol_by_name(&name).is_some() {
            name.push('_');
        }
        let symbol = self.g.symbol(&name, SymbolKind::GENERIC);
        self.intermediates.push(Named { name, symbol, expr: e });
        self.g.sym(symbol)
    }

    /// A named intermediate that is always named (a discriminant, read by a guard).
    fn guard(&mut self, letter: &str, e: ExprId, text: String, guards: &mut Vec<Guard>) -> ExprId {
        let mut name = format!("{letter}{}", self.step);
        while self.g.symbol_by_name(&name).is_some() {
            name.push('_');
        }
        let symbol = self.g.symbol(&name, SymbolKind::GENERIC);
        self.intermediates.push(Named { name, symbol, expr: e });
        guards.push(Guard { symbol, text });
        self.g.sym(symbol)
    }
}

/// A number, a symbol or a number times a symbol.
fn trivial(g: &Graph, e: ExprId) -> bool {
    match g.node(e) {
        Node::Num(_) | Node::Sym(_) => true,
        Node::Mul(fs) => fs.len() == 2 && g.as_num(fs[0]).is_some() && matches!(g.node(fs[1]), Node::Sym(_)),
        _ => false,
    }
}

/// The nonzero checks of `denominators` (a nonzero number needs none).
fn nonzero(g: &Graph, denominators: &[(ExprId, String)]) -> Vec<(ExprId, String)> {
    denominators.iter().filter(|(e, _)| !is_nonzero_number(g, *e)).cloned().collect()
}

const SIGNS: [(i64, &str); 2] = [(1, "+"), (-1, "-")];

/// What a step is about, for the texts of its conditions.
pub struct Context<'a> {
    /// The step number (1-based): the suffix of its intermediates.
    pub step: usize,
    /// The unknowns the step solves, by name, in the order of its values.
    pub names: &'a [String],
    /// The index in [`super::ClosedForm::unknowns`] of the unknown a degenerate case frees.
    pub free_index: usize,
    /// Where the equations come from: `U1(1,4)`.
    pub source: &'a str,
}

impl Form {
    /// The type of table 2.1.
    pub fn kind(&self, g: &Graph) -> u8 {
        match self {
            Form::Length(_) => 1,
            Form::Angle(l) => angle_kind(g, l),
            Form::Pair(..) => 3,
            Form::Type4(..) => 4,
            Form::Type5(..) => 5,
            Form::Eliminated(k, _) => *k,
        }
    }

    /// The step's parts.
    pub fn solve(&self, g: &mut Graph, cx: &Context) -> Parts {
        let equation = EquationType::Paul(self.kind(g));
        let mut n = Namer { g, step: cx.step, intermediates: Vec::new() };
        let mut guards = Vec::new();
        let (free, branches) = match *self {
            Form::Length(l) => (None, length(&mut n, l, cx)),
            Form::Angle(l) | Form::Eliminated(_, l) => angle(&mut n, l, cx, &mut guards),
            Form::Pair(a, b) => (None, pair(&mut n, a, b, cx)),
            Form::Type4(a, b) => type4(&mut n, a, b, cx),
            Form::Type5(a, b) => (None, type5(&mut n, a, b, cx, &mut guards)),
        };
        Parts { equation, intermediates: n.intermediates, guards, free, solve: StepSolve::Branches(branches) }
    }
}

/// Type 2, 9 or 10.
fn angle_kind(g: &Graph, l: &Linear) -> u8 {
    match (is_zero(g, l.sin), is_zero(g, l.cos)) {
        (true, _) => 9,
        (_, true) => 10,
        _ => 2,
    }
}

/// The degenerate case of an angle: every one of `zero` vanishes.
fn free_case(g: &Graph, zero: &[ExprId], cx: &Context, what: &str) -> Option<Free> {
    if zero.iter().any(|&e| is_nonzero_number(g, e)) {
        return None;
    }
    let zero: Vec<ExprId> = zero.iter().copied().filter(|&e| !is_zero(g, e)).collect();
    Some(Free {
        zero,
        unknown: cx.free_index,
        text: format!("{what}: {} is free ({} from {})", cx.names[0], cx.names[0], cx.source),
    })
}

/// Type 1: X r = Y.
fn length(n: &mut Namer, l: Linear, cx: &Context) -> Vec<Branch> {
    let x = n.name("X", l.sin);
    let y = n.name("Y", l.rhs);
    let value = n.g.div(y, x);
    vec![Branch {
        label: String::new(),
        nonzero: nonzero(n.g, &[(x, format!("X ≠ 0 (type 1 for {} from {})", cx.names[0], cx.source))]),
        values: vec![value],
    }]
}

/// Types 2, 9, 10.
fn angle(n: &mut Namer, l: Linear, cx: &Context, guards: &mut Vec<Guard>) -> (Option<Free>, Vec<Branch>) {
    let kind = angle_kind(n.g, &l);
    let x = n.name("X", l.sin);
    let y = n.name("Y", l.cos);
    let z = n.name("Z", l.rhs);
    let at = |what: &str| format!("{what} (type {kind} for {} from {})", cx.names[0], cx.source);
    let mut branches = Vec::new();
    let free;
    match kind {
        2 if is_zero(n.g, z) => {
            // X S + Y C = 0: θ = atan2(−Y, X), θ + π
            free = free_case(n.g, &[x, y], cx, "X = Y = 0");
            let my = n.g.neg(y);
            let mx = n.g.neg(x);
            let a = n.g.atan2(my, x);
            let b = n.g.atan2(y, mx);
            branches.push(Branch { label: "+".into(), nonzero: Vec::new(), values: vec![a] });
            branches.push(Branch { label: "-".into(), nonzero: Vec::new(), values: vec![b] });
        }
        2 => {
            free = free_case(n.g, &[x, y, z], cx, "X = Y = Z = 0");
            let (x2, y2, z2) = (n.g.pow(x, 2), n.g.pow(y, 2), n.g.pow(z, 2));
            let s = n.g.add2(x2, y2);
            let d = n.g.sub(s, z2);
            let d = n.guard("DS", d, at("X² + Y² ≥ Z²"), guards);
            let root = n.g.sqrt(d);
            for (e, label) in SIGNS {
                let er = {
                    let k = n.g.int(e);
                    n.g.mul2(k, root)
                };
                let xz = n.g.mul2(x, z);
                let yr = n.g.mul2(y, er);
                let sn = n.g.add2(xz, yr);
                let yz = n.g.mul2(y, z);
                let xr = n.g.mul2(x, er);
                let cs = n.g.sub(yz, xr);
                let v = n.g.atan2(sn, cs);
                branches.push(Branch { label: label.into(), nonzero: Vec::new(), values: vec![v] });
            }
        }
        _ => {
            // 9: Y C = Z; 10: X S = Z
            let c = if kind == 9 { y } else { x };
            free = free_case(n.g, &[c, z], cx, if kind == 9 { "Y = Z = 0" } else { "X = Z = 0" });
            let (c2, z2) = (n.g.pow(c, 2), n.g.pow(z, 2));
            let d = n.g.sub(c2, z2);
            let text = if kind == 9 { "|C| ≤ 1: Y² ≥ Z²" } else { "|S| ≤ 1: X² ≥ Z²" };
            let d = n.guard("DS", d, at(text), guards);
            let root = n.g.sqrt(d);
            let known = n.g.div(z, c);
            for (e, label) in SIGNS {
                let k = n.g.int(e);
                let er = n.g.mul2(k, root);
                let other = n.g.div(er, c);
                let v = if kind == 9 { n.g.atan2(other, known) } else { n.g.atan2(known, other) };
                let which = if kind == 9 { "Y ≠ 0" } else { "X ≠ 0" };
                branches.push(Branch {
                    label: label.into(),
                    nonzero: nonzero(n.g, &[(c, at(which))]),
                    values: vec![v],
                });
            }
        }
    }
    (free, branches)
}

/// Type 3: a1 S + b1 C = z1, a2 S + b2 C = z2.
fn pair(n: &mut Namer, a: Linear, b: Linear, cx: &Context) -> Vec<Branch> {
    let at = |what: &str| format!("{what} (type 3 for {} from {})", cx.names[0], cx.source);
    let g = &*n.g;
    let diagonal = if is_zero(g, a.cos) && is_zero(g, b.sin) {
        Some((a, b))
    } else if is_zero(g, a.sin) && is_zero(g, b.cos) {
        Some((b, a))
    } else {
        None
    };
    if let Some((s, c)) = diagonal {
        // X1 S = Y1, X2 C = Y2
        let x1 = n.name("X", s.sin);
        let y1 = n.name("Y", s.rhs);
        let x2 = n.name("XC", c.cos);
        let y2 = n.name("YC", c.rhs);
        let sn = n.g.div(y1, x1);
        let cs = n.g.div(y2, x2);
        let v = n.g.atan2(sn, cs);
        let checks = nonzero(n.g, &[(x1, at("X1 ≠ 0")), (x2, at("X2 ≠ 0"))]);
        return vec![Branch { label: String::new(), nonzero: checks, values: vec![v] }];
    }
    let (a1, b1, z1) = (n.name("X", a.sin), n.name("Y", a.cos), n.name("Z", a.rhs));
    let (a2, b2, z2) = (n.name("XC", b.sin), n.name("YC", b.cos), n.name("ZC", b.rhs));
    let p = n.g.mul2(a1, b2);
    let q = n.g.mul2(a2, b1);
    let det = n.g.sub(p, q);
    let det = n.name("DT", det);
    let p = n.g.mul2(z1, b2);
    let q = n.g.mul2(z2, b1);
    let sn = n.g.sub(p, q);
    let p = n.g.mul2(a1, z2);
    let q = n.g.mul2(a2, z1);
    let cs = n.g.sub(p, q);
    let (sn, cs) = (n.g.div(sn, det), n.g.div(cs, det));
    let v = n.g.atan2(sn, cs);
    let checks = nonzero(n.g, &[(det, at("X1 Y2 − X2 Y1 ≠ 0"))]);
    vec![Branch { label: String::new(), nonzero: checks, values: vec![v] }]
}

/// Type 4: X1 r S = Y1, X2 r C = Y2; values (θ, r).
fn type4(n: &mut Namer, a: Linear, b: Linear, cx: &Context) -> (Option<Free>, Vec<Branch>) {
    let at = |what: &str| format!("{what} (type 4 for {}, {} from {})", cx.names[0], cx.names[1], cx.source);
    let (x1, y1) = (n.name("X", a.sin), n.name("Y", a.rhs));
    let (x2, y2) = (n.name("XC", b.cos), n.name("YC", b.rhs));
    let p = n.g.mul(&[y1, y1, x2, x2]);
    let q = n.g.mul(&[y2, y2, x1, x1]);
    let d = n.g.add2(p, q);
    let d = n.name("DS", d);
    let root = n.g.sqrt(d);
    let x12 = n.g.mul2(x1, x2);
    let free = Some(Free {
        zero: vec![d],
        unknown: cx.free_index,
        text: format!("Y1 = Y2 = 0: {} = 0 and {} is free ({})", cx.names[1], cx.names[0], cx.source),
    });
    let mut branches = Vec::new();
    for (e, label) in SIGNS {
        let k = n.g.int(e);
        let er = n.g.mul2(k, root);
        let r = n.g.div(er, x12);
        let sn = n.g.mul(&[k, y1, x2]);
        let cs = n.g.mul(&[k, y2, x1]);
        let t = n.g.atan2(sn, cs);
        let checks = nonzero(n.g, &[(x12, at("X1 X2 ≠ 0"))]);
        branches.push(Branch { label: label.into(), nonzero: checks, values: vec![t, r] });
    }
    (free, branches)
}

/// Type 5: X1 S = Y1 + Z1 r, X2 C = Y2 + Z2 r; values (θ, r).
fn type5(n: &mut Namer, a: [ExprId; 3], b: [ExprId; 3], cx: &Context, guards: &mut Vec<Guard>) -> Vec<Branch> {
    let at = |what: &str| format!("{what} (type 5 for {}, {} from {})", cx.names[0], cx.names[1], cx.source);
    let (x1, y1, z1) = (n.name("X", a[0]), n.name("Y", a[1]), n.name("Z", a[2]));
    let (x2, y2, z2) = (n.name("XC", b[0]), n.name("YC", b[1]), n.name("ZC", b[2]));
    // X2²(Y1 + Z1 r)² + X1²(Y2 + Z2 r)² = X1² X2²
    let (x1s, x2s) = (n.g.pow(x1, 2), n.g.pow(x2, 2));
    let p = n.g.mul(&[x2s, z1, z1]);
    let q = n.g.mul(&[x1s, z2, z2]);
    let qa = n.g.add2(p, q);
    let qa = n.name("A", qa);
    let p = n.g.mul(&[x2s, y1, z1]);
    let q = n.g.mul(&[x1s, y2, z2]);
    let qb = n.g.add2(p, q);
    let qb = n.name("B", qb);
    let p = n.g.mul(&[x2s, y1, y1]);
    let q = n.g.mul(&[x1s, y2, y2]);
    let r = n.g.mul2(x1s, x2s);
    let s = n.g.add2(p, q);
    let qc = n.g.sub(s, r);
    let qc = n.name("C", qc);
    let b2 = n.g.pow(qb, 2);
    let ac = n.g.mul2(qa, qc);
    let d = n.g.sub(b2, ac);
    let d = n.guard("DS", d, at("B² ≥ A C"), guards);
    let root = n.g.sqrt(d);
    let mut branches = Vec::new();
    for (e, label) in SIGNS {
        let k = n.g.int(e);
        let er = n.g.mul2(k, root);
        let mb = n.g.neg(qb);
        let num = n.g.add2(mb, er);
        let r = n.g.div(num, qa);
        let zr = n.g.mul2(z1, r);
        let sn = n.g.add2(y1, zr);
        let sn = n.g.div(sn, x1);
        let zr = n.g.mul2(z2, r);
        let cs = n.g.add2(y2, zr);
        let cs = n.g.div(cs, x2);
        let t = n.g.atan2(sn, cs);
        let checks = nonzero(n.g, &[(qa, at("A ≠ 0")), (x1, at("X1 ≠ 0")), (x2, at("X2 ≠ 0"))]);
        branches.push(Branch { label: label.into(), nonzero: checks, values: vec![t, r] });
    }
    branches
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inverse_geometric::{ClosedForm, Method, Solutions, Step, Unknown};

    /// The solutions of `form` (over coefficient symbols `c0 …` set to `coefficients`) for
    /// the unknowns `names` (a name starting with `r` is a length).
    fn run(names: &[&str], coefficients: &[f64], form: impl Fn(&mut Graph, &[ExprId]) -> Form) -> Solutions {
        let mut g = Graph::new();
        let unknowns: Vec<Unknown> = names
            .iter()
            .enumerate()
            .map(|(k, n)| Unknown {
                name: n.to_string(),
                symbol: g.symbol(n, SymbolKind::JOINT_VAR),
                frame: k as i64 + 1,
                prismatic: n.starts_with('r'),
            })
            .collect();
        let cs: Vec<ExprId> = (0..coefficients.len()).map(|k| g.var(&format!("c{k}"), SymbolKind::CONSTANT)).collect();
        let f = form(&mut g, &cs);
        let owned: Vec<String> = names.iter().map(|n| n.to_string()).collect();
        let parts = f.solve(&mut g, &Context { step: 1, names: &owned, free_index: 0, source: "test" });
        let symbols: Vec<_> = (0..coefficients.len()).map(|k| g.symbol_by_name(&format!("c{k}")).unwrap()).collect();
        let step = Step {
            solves: (0..names.len()).collect(),
            equation: parts.equation,
            source: "test".into(),
            equations: Vec::new(),
            intermediates: parts.intermediates,
            guards: parts.guards,
            free: parts.free,
            solve: parts.solve,
        };
        let model = ClosedForm {
            robot: "test".into(),
            method: Method::Paul,
            graph: g,
            unknowns,
            preamble: Vec::new(),
            steps: vec![step],
            notes: Vec::new(),
        };
        model.solve(&|s| symbols.iter().position(|&x| x == s).map(|k| coefficients[k])).unwrap()
    }

    fn lin(sin: ExprId, cos: ExprId, rhs: ExprId) -> Linear {
        Linear { sin, cos, rhs }
    }

    /// Every solution satisfies `residual` and `truth` is among them.
    fn check(found: &Solutions, truth: &[f64], residual: impl Fn(&[f64]) -> Vec<f64>) {
        assert!(!found.solutions.is_empty(), "no solution: {:?}", found.failed);
        for s in &found.solutions {
            for r in residual(&s.values) {
                assert!(r.abs() < 1e-12, "residual {r} at {:?}", s.values);
            }
        }
        let hit = found.solutions.iter().any(|s| s.values.iter().zip(truth).all(|(a, b)| (a - b).abs() < 1e-12));
        assert!(hit, "{truth:?} not among {:?}", found.solutions);
    }

    #[test]
    fn every_type_gives_the_configuration_and_only_solutions() {
        let (t, r) = (0.9f64, 0.7f64);
        let (s, c) = (t.sin(), t.cos());
        // type 1: X r = Y
        let f = run(&["r1"], &[2.0, 2.0 * r], |g, k| {
            let z = g.int(0);
            Form::Length(lin(k[0], z, k[1]))
        });
        check(&f, &[r], |v| vec![2.0 * v[0] - 2.0 * r]);
        // type 2: X S + Y C = Z, and Z = 0
        let (x, y) = (0.3, -1.2);
        for z in [x * s + y * c, 0.0] {
            let t = if z == 0.0 { (-y).atan2(x) } else { t };
            let f = run(&["t1"], &[x, y, z], |g, k| {
                let rhs = if z == 0.0 { g.int(0) } else { k[2] };
                Form::Angle(lin(k[0], k[1], rhs))
            });
            assert_eq!(f.solutions.len(), 2);
            check(&f, &[t], |v| vec![x * v[0].sin() + y * v[0].cos() - z]);
        }
        // type 9: Y C = Z; type 10: X S = Z
        let f = run(&["t1"], &[-1.5, -1.5 * c], |g, k| {
            let zero = g.int(0);
            Form::Angle(lin(zero, k[0], k[1]))
        });
        check(&f, &[t], |v| vec![-1.5 * v[0].cos() + 1.5 * c]);
        let f = run(&["t1"], &[0.4, 0.4 * s], |g, k| {
            let zero = g.int(0);
            Form::Angle(lin(k[0], zero, k[1]))
        });
        check(&f, &[t], |v| vec![0.4 * v[0].sin() - 0.4 * s]);
        // type 3, diagonal and general
        let f = run(&["t1"], &[2.0, 2.0 * s, -3.0, -3.0 * c], |g, k| {
            let zero = g.int(0);
            Form::Pair(lin(k[0], zero, k[1]), lin(zero, k[2], k[3]))
        });
        assert_eq!(f.solutions.len(), 1);
        check(&f, &[t], |v| vec![2.0 * v[0].sin() - 2.0 * s]);
        let (a1, b1, a2, b2) = (0.5, 1.1, -0.7, 0.2);
        let f = run(&["t1"], &[a1, b1, a1 * s + b1 * c, a2, b2, a2 * s + b2 * c], |_, k| {
            Form::Pair(lin(k[0], k[1], k[2]), lin(k[3], k[4], k[5]))
        });
        check(&f, &[t], |v| vec![a2 * v[0].sin() + b2 * v[0].cos() - a2 * s - b2 * c]);
        // type 4: X1 r S = Y1, X2 r C = Y2
        let (x1, x2) = (0.5, -1.5);
        let f = run(&["t1", "r2"], &[x1, x1 * r * s, x2, x2 * r * c], |g, k| {
            let zero = g.int(0);
            Form::Type4(lin(k[0], zero, k[1]), lin(zero, k[2], k[3]))
        });
        assert_eq!(f.solutions.len(), 2);
        check(&f, &[t, r], |v| vec![x1 * v[1] * v[0].sin() - x1 * r * s, x2 * v[1] * v[0].cos() - x2 * r * c]);
        // type 5: X1 S = Y1 + Z1 r, X2 C = Y2 + Z2 r
        let (z1, z2) = (0.3, -0.8);
        let (y1, y2) = (x1 * s - z1 * r, x2 * c - z2 * r);
        let f =
            run(&["t1", "r2"], &[x1, y1, z1, x2, y2, z2], |_, k| Form::Type5([k[0], k[1], k[2]], [k[3], k[4], k[5]]));
        check(&f, &[t, r], |v| vec![x1 * v[0].sin() - y1 - z1 * v[1], x2 * v[0].cos() - y2 - z2 * v[1]]);
    }

    #[test]
    fn a_vanishing_equation_frees_its_joint_and_an_impossible_one_says_why() {
        let f = run(&["t1"], &[0.0, 0.0, 0.0], |_, k| Form::Angle(lin(k[0], k[1], k[2])));
        assert_eq!(f.solutions.len(), 1);
        assert_eq!(f.solutions[0].free, vec![0]);
        let f = run(&["t1"], &[0.3, 0.4, 0.6], |_, k| Form::Angle(lin(k[0], k[1], k[2])));
        assert!(f.solutions.is_empty());
        assert!(f.reason().unwrap().contains("X² + Y² ≥ Z²"), "{:?}", f.reason());
        let f = run(&["t1"], &[0.5, 0.7], |g, k| {
            let zero = g.int(0);
            Form::Angle(lin(zero, k[0], k[1]))
        });
        assert!(f.solutions.is_empty() && f.reason().unwrap().contains("|C| ≤ 1"));
    }
}
