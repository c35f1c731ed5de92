//! The equation types of table 2.2 and their solutions, as [`Step`]s:
//!
//! - type 1, a·r + b = 0: r = −b/a (a ≠ 0);
//! - type 2, a·r² + b·r + c = 0: r = (−b ± √(b² − 4ac))/(2a), guard b² − 4ac ≥ 0, a ≠ 0;
//! - type 3, a·Cθ + b·Sθ + c = 0: θ = atan2(b, a) + atan2(±√(a² + b² − c²), −c), guard
//!   a² + b² ≥ c², a² + b² ≠ 0; every coefficient zero: θ is free;
//! - type 4, the pair a·Cθ + b·Sθ + c = 0, a'·Cθ + b'·Sθ + c' = 0 written as Cθ ∝ x,
//!   Sθ ∝ y: θ = atan2(y, x), one solution; x = y = 0: θ is free;
//! - types 5 and 6, a polynomial of degree ≤ 4 in r, or in t = tan(θ/2) (type 6,
//!   a4·Sθ² + a3·CSθ + a2·Cθ + a1·Sθ + a0 = 0 is a quartic in t): every real root
//!   ([`StepSolve::Roots`]; θ = π when the degree drops).

use robotc_symbolic::{ExprId, Graph, Node, SymbolId, SymbolKind};

use super::super::{Branch, EquationType, Free, Guard, Named, Roots, Step, StepSolve};
use super::algebra::{Joint, Poly};

/// The steps of a model being built, in the problem's graph.
pub struct Builder {
    /// The graph (the problem's, extended).
    pub g: Graph,
    /// The steps so far.
    pub steps: Vec<Step>,
    /// The names of the unknowns, for the texts.
    pub names: Vec<String>,
}

impl Builder {
    /// A fresh symbol named `base` (or `base_2`, … when a symbol of that name exists).
    pub fn fresh(&mut self, base: &str) -> SymbolId {
        let mut name = base.to_string();
        let mut k = 1;
        while self.g.symbol_by_name(&name).is_some() {
            k += 1;
            name = format!("{base}_{k}");
        }
        self.g.symbol(&name, SymbolKind::INTERMEDIATE)
    }

    /// `name = e` as an intermediate of `into`; the expression that reads it. A constant or
    /// a symbol is not named.
    pub fn name(&mut self, into: &mut Vec<Named>, base: &str, e: ExprId) -> ExprId {
        if self.g.as_num(e).is_some() || matches!(self.g.node(e), Node::Sym(_)) {
            return e;
        }
        let symbol = self.fresh(base);
        into.push(Named { name: self.g.symbol_info(symbol).name.clone(), symbol, expr: e });
        self.g.sym(symbol)
    }

    /// The number the next step gets in its names (1-based).
    pub fn next_number(&self) -> usize {
        self.steps.len() + 1
    }

    fn value(&mut self, joint: Joint, phi: ExprId) -> ExprId {
        let s = self.g.int(joint.sign);
        self.g.mul2(s, phi)
    }

    /// The variable φ = sign·q of `joint` as the step's equation reads it.
    fn variable(&mut self, joint: Joint) -> (ExprId, ExprId) {
        let q = self.g.sym(joint.symbol);
        let s = self.g.int(joint.sign);
        if joint.prismatic {
            let v = self.g.mul2(s, q);
            return (v, v);
        }
        let (c, sn) = (self.g.cos(q), self.g.sin(q));
        (c, self.g.mul2(s, sn))
    }

    /// Type 3: a·Cφ + b·Sφ + c = 0 (`pre`: intermediates computed first).
    pub fn type3(&mut self, pre: Vec<Named>, joint: Joint, abc: [ExprId; 3], source: String) {
        self.type3_with(pre, joint, abc, None, source);
    }

    /// Type 3 with the discriminant a² + b² − c² written by the caller, over the step's X, Y,
    /// Z (`disc(builder, X, Y, Z)`), in a form that does not cancel near a double root.
    pub fn type3_with(
        &mut self,
        mut pre: Vec<Named>,
        joint: Joint,
        [a, b, c]: [ExprId; 3],
        disc: Option<ExprId>,
        source: String,
    ) {
        let k = self.next_number();
        let x = self.name(&mut pre, &format!("X{k}"), a);
        let y = self.name(&mut pre, &format!("Y{k}"), b);
        let z = self.name(&mut pre, &format!("Z{k}"), c);
        let (x2, y2, z2) = (self.g.pow(x, 2), self.g.pow(y, 2), self.g.pow(z, 2));
        let r2 = self.g.add2(x2, y2);
        let disc = disc.unwrap_or_else(|| self.g.sub(r2, z2));
        let dsym = self.fresh(&format!("D{k}"));
        pre.push(Named { name: self.g.symbol_info(dsym).name.clone(), symbol: dsym, expr: disc });
        let d = self.g.sym(dsym);
        let root = self.g.sqrt(d);
        let nz = self.g.neg(z);
        let base = self.g.atan2(y, x);
        let q = &self.names[joint.unknown].clone();
        let mut branches = Vec::new();
        for (label, eps) in [("+", 1), ("-", -1)] {
            let e = self.g.int(eps);
            let r = self.g.mul2(e, root);
            let second = self.g.atan2(r, nz);
            let phi = self.g.add2(base, second);
            let v = self.value(joint, phi);
            branches.push(Branch {
                label: label.to_string(),
                nonzero: vec![(r2, format!("X{k}² + Y{k}² ≠ 0 (type 3 for {q})"))],
                values: vec![v],
            });
        }
        let (cp, sp) = self.variable(joint);
        let terms = [self.g.mul2(x, cp), self.g.mul2(y, sp), z];
        let eq = self.g.add(&terms);
        let zero = self.g.int(0);
        self.steps.push(Step {
            solves: vec![joint.unknown],
            equation: EquationType::Pieper(3),
            source,
            equations: vec![(eq, zero)],
            intermediates: pre,
            guards: vec![Guard { symbol: dsym, text: format!("X{k}² + Y{k}² ≥ Z{k}² (type 3 for {q})") }],
            free: Some(Free {
                zero: vec![x, y, z],
                unknown: joint.unknown,
                text: format!("X{k} = Y{k} = Z{k} = 0: {q} is free"),
            }),
            solve: StepSolve::Branches(branches),
        });
    }

    /// Type 4: Cφ ∝ `x`, Sφ ∝ `y` (the pair of equations solved for Cφ and Sφ): φ = atan2(y, x),
    /// free when every expression of `free` vanishes (`why`: the case in words). The equation
    /// listed is X·Sφ − Y·Cφ = 0.
    pub fn type4(
        &mut self,
        mut pre: Vec<Named>,
        joint: Joint,
        [x, y]: [ExprId; 2],
        free: Vec<ExprId>,
        why: String,
        source: String,
    ) {
        let k = self.next_number();
        let xs = self.name(&mut pre, &format!("X{k}"), x);
        let ys = self.name(&mut pre, &format!("Y{k}"), y);
        let (cp, sp) = self.variable(joint);
        let xsp = self.g.mul2(xs, sp);
        let ycp = self.g.mul2(ys, cp);
        let eq = self.g.sub(xsp, ycp);
        let zero = self.g.int(0);
        let equations = vec![(eq, zero)];
        let phi = self.g.atan2(ys, xs);
        let v = self.value(joint, phi);
        let free = if free.is_empty() {
            None
        } else {
            let zero = free.iter().map(|&e| self.name(&mut pre, &format!("F{k}"), e)).collect();
            Some(Free { zero, unknown: joint.unknown, text: why })
        };
        self.steps.push(Step {
            solves: vec![joint.unknown],
            equation: EquationType::Pieper(4),
            source,
            equations,
            intermediates: pre,
            guards: vec![],
            free,
            solve: StepSolve::Branches(vec![Branch { label: String::new(), nonzero: vec![], values: vec![v] }]),
        });
    }

    /// Type 1: a·ρ + b = 0.
    pub fn type1(&mut self, mut pre: Vec<Named>, joint: Joint, [a, b]: [ExprId; 2], source: String) {
        let k = self.next_number();
        let x = self.name(&mut pre, &format!("X{k}"), a);
        let y = self.name(&mut pre, &format!("Y{k}"), b);
        let ny = self.g.neg(y);
        let rho = self.g.div(ny, x);
        let v = self.value(joint, rho);
        let (p, _) = self.variable(joint);
        let xp = self.g.mul2(x, p);
        let eq = self.g.add2(xp, y);
        let zero = self.g.int(0);
        let q = self.names[joint.unknown].clone();
        self.steps.push(Step {
            solves: vec![joint.unknown],
            equation: EquationType::Pieper(1),
            source,
            equations: vec![(eq, zero)],
            intermediates: pre,
            guards: vec![],
            free: None,
            solve: StepSolve::Branches(vec![Branch {
                label: String::new(),
                nonzero: vec![(x, format!("X{k} ≠ 0 (type 1 for {q})"))],
                values: vec![v],
            }]),
        });
    }

    /// Type 2: a·ρ² + b·ρ + c = 0.
    pub fn type2(&mut self, mut pre: Vec<Named>, joint: Joint, [a, b, c]: [ExprId; 3], source: String) {
        let k = self.next_number();
        let x = self.name(&mut pre, &format!("X{k}"), a);
        let y = self.name(&mut pre, &format!("Y{k}"), b);
        let z = self.name(&mut pre, &format!("Z{k}"), c);
        let y2 = self.g.pow(y, 2);
        let four = self.g.int(-4);
        let xz = self.g.mul(&[four, x, z]);
        let disc = self.g.add2(y2, xz);
        let dsym = self.fresh(&format!("D{k}"));
        pre.push(Named { name: self.g.symbol_info(dsym).name.clone(), symbol: dsym, expr: disc });
        let d = self.g.sym(dsym);
        let root = self.g.sqrt(d);
        let two = self.g.int(2);
        let den = self.g.mul2(two, x);
        let q = self.names[joint.unknown].clone();
        let mut branches = Vec::new();
        for (label, eps) in [("+", 1), ("-", -1)] {
            let e = self.g.int(eps);
            let r = self.g.mul2(e, root);
            let num = self.g.sub(r, y);
            let rho = self.g.div(num, den);
            let v = self.value(joint, rho);
            branches.push(Branch {
                label: label.to_string(),
                nonzero: vec![(x, format!("X{k} ≠ 0 (type 2 for {q})"))],
                values: vec![v],
            });
        }
        let (p, _) = self.variable(joint);
        let p2 = self.g.pow(p, 2);
        let terms = [self.g.mul2(x, p2), self.g.mul2(y, p), z];
        let eq = self.g.add(&terms);
        let zero = self.g.int(0);
        self.steps.push(Step {
            solves: vec![joint.unknown],
            equation: EquationType::Pieper(2),
            source,
            equations: vec![(eq, zero)],
            intermediates: pre,
            guards: vec![Guard { symbol: dsym, text: format!("Y{k}² ≥ 4·X{k}·Z{k} (type 2 for {q})") }],
            free: None,
            solve: StepSolve::Branches(branches),
        });
    }

    /// Types 5 and 6: the real roots of `poly` (t⁰ first, degree ≤ 4), t = tan(φ/2) for a
    /// revolute joint, t = φ for a prismatic one; `nonzero` checked for every root.
    pub fn roots(
        &mut self,
        mut pre: Vec<Named>,
        joint: Joint,
        poly: &Poly,
        nonzero: Vec<(ExprId, String)>,
        source: String,
    ) {
        let k = self.next_number();
        let mut coefficients: Vec<ExprId> = Vec::new();
        for (d, &c) in poly.c.iter().enumerate().rev() {
            coefficients.push(self.name(&mut pre, &format!("A{k}{d}"), c));
        }
        let root = self.fresh(&format!("T{k}"));
        let t = self.g.sym(root);
        let phi = if joint.prismatic {
            t
        } else {
            let one = self.g.int(1);
            let two = self.g.int(2);
            let a = self.g.atan2(t, one);
            self.g.mul2(two, a)
        };
        let v = self.value(joint, phi);
        let mut terms = Vec::new();
        for (d, &c) in coefficients.iter().rev().enumerate() {
            let p = self.g.pow(t, d as i32);
            terms.push(self.g.mul2(c, p));
        }
        let eq = self.g.add(&terms);
        let zero = self.g.int(0);
        let nonzero = nonzero.into_iter().map(|(e, text)| (self.name(&mut pre, &format!("N{k}"), e), text)).collect();
        self.steps.push(Step {
            solves: vec![joint.unknown],
            equation: EquationType::Pieper(if joint.prismatic { 5 } else { 6 }),
            source,
            equations: vec![(eq, zero)],
            intermediates: pre,
            guards: vec![],
            free: None,
            solve: StepSolve::Roots(Roots {
                coefficients,
                root,
                half_angle: !joint.prismatic,
                values: vec![v],
                nonzero,
            }),
        });
    }
}
