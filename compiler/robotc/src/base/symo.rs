//! The base robot as `.symo` text (SYMORO+'s `*base.par`, guide 5.8.1), written from the IR so
//! that it keeps what the description said: the joint, frame and loop names, the parameters and
//! their values, the transmission ratios; lengths in `m`, masses in `kg`, inertias in `kg*m^2`,
//! angles that are multiples of π in `deg`. The frames are written in the IR's order, so the
//! written robot numbers them as the original (its default symbols `XX3`, `QP2` stay valid).
//!
//! Composite joints are written as their elementary joints (`j4.1` as `j4_1`): the base
//! parameters may land on their inner links, which a composite joint keeps massless.

use std::collections::BTreeSet;
use std::fmt::Write as _;

use robotc_ir::{Expr, FrameRole, Link, Number, Robot, Sigma};

/// What the value of a field measures.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// γ, α, θ: radians, multiples of π written in degrees.
    Angle,
    /// A length, mass, inertia, … with its SI unit.
    Unit(&'static str),
    /// A field without a unit (IA, FV, FS, GR, k, the base's velocities, Z's rotation).
    Plain,
}

fn kind(field: &str) -> Kind {
    match field {
        "gamma" | "alpha" | "theta" => Kind::Angle,
        field => robotc_par::unit_of(field).map_or(Kind::Plain, Kind::Unit),
    }
}

/// A value with the unit of its kind when it is a constant.
fn print(e: &Expr, kind: Kind) -> String {
    match (e, kind) {
        (Expr::Pi(n), Kind::Angle) => format!("{} deg", *n * Number::int(180)),
        (Expr::Num(n), Kind::Unit(unit)) if !n.is_zero() => format!("{n} {unit}"),
        _ => e.symo(),
    }
}

/// The top-level terms of a sum (through negations).
fn terms<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match e {
        Expr::Add(a, b) | Expr::Sub(a, b) => {
            terms(a, out);
            terms(b, out);
        }
        Expr::Neg(x) => terms(x, out),
        _ => out.push(e),
    }
}

/// How many times `name` occurs in `e`.
fn occurrences(e: &Expr, name: &str) -> usize {
    match e {
        Expr::Num(_) | Expr::Pi(_) => 0,
        Expr::Sym(s) => usize::from(s == name),
        Expr::Neg(x) | Expr::Pow(x, _) | Expr::Call(_, x) => occurrences(x, name),
        Expr::Add(a, b) | Expr::Sub(a, b) | Expr::Mul(a, b) | Expr::Div(a, b) => {
            occurrences(a, name) + occurrences(b, name)
        }
    }
}

/// One value of the robot: the field it is in and the symbol that field may use undeclared.
struct Slot<'r> {
    value: &'r Expr,
    field: &'static str,
    default: Option<String>,
}

/// Every value of the robot with its field.
fn slots(robot: &Robot) -> Vec<Slot<'_>> {
    let slot = |value, field, default: Option<String>| Slot { value, field, default };
    let mut out = Vec::new();
    for f in &robot.frames {
        for (field, value) in ["gamma", "b", "alpha", "d", "theta", "r"].into_iter().zip(f.params()) {
            out.push(slot(value, field, None));
        }
        if let Some(k) = &f.stiffness {
            out.push(slot(k, "k", Some(format!("K{}", f.j))));
        }
    }
    for l in &robot.links {
        for (field, value) in Link::PARAM_NAMES.into_iter().zip(l.params()) {
            out.push(slot(value, field, Some(format!("{field}{}", l.j))));
        }
        out.push(slot(&l.gr, "GR", Some(format!("GR{}", l.j))));
        for (field, value) in Link::WRENCH_NAMES.into_iter().zip(&l.wrench) {
            out.push(slot(value, field, Some(format!("{field}{}", l.j))));
        }
    }
    let b = &robot.base;
    for (prefix, list) in [("G", &robot.gravity), ("W", &b.w), ("WP", &b.wp), ("V", &b.v), ("VP", &b.vp)] {
        let field = if prefix == "G" { "gravity" } else { "W" };
        out.extend(list.iter().enumerate().map(|(i, v)| slot(v, field, Some(format!("{prefix}{}", i + 1)))));
    }
    for row in &b.z {
        out.extend(row.iter().enumerate().map(|(c, v)| slot(v, if c == 3 { "d" } else { "Z" }, None)));
    }
    out
}

struct Writer<'r> {
    robot: &'r Robot,
    /// The written name of frame j at index j − 1.
    names: Vec<String>,
    slots: Vec<Slot<'r>>,
}

/// The `.symo` text of `robot` (the header comments are the caller's).
pub fn write(robot: &Robot) -> String {
    let writer = Writer { robot, names: identifiers(robot), slots: slots(robot) };
    writer.run()
}

/// The frames' names as identifiers (`j4.1` → `j4_1`), unique and not keywords.
fn identifiers(robot: &Robot) -> Vec<String> {
    let mut used: BTreeSet<String> = BTreeSet::new();
    let mut out = Vec::new();
    for f in &robot.frames {
        let mut name: String = f.name.chars().map(|c| if c.is_alphanumeric() || c == '_' { c } else { '_' }).collect();
        if name.is_empty() || name.starts_with(|c: char| c.is_ascii_digit()) {
            name.insert(0, 'f');
        }
        while robotc_syntax::KEYWORDS.contains(&name.as_str()) || name == "base" || used.contains(&name) {
            name.push('_');
        }
        used.insert(name.clone());
        out.push(name);
    }
    out
}

impl Writer<'_> {
    fn name(&self, j: usize) -> &str {
        if j == 0 { "base" } else { &self.names[j - 1] }
    }

    /// The unit of a parameter's value: that of the fields it is used in, when it is only ever
    /// a whole term of their sums (`d = D3`) and they agree.
    fn param_kind(&self, name: &str) -> Kind {
        if self.robot.params.iter().filter_map(|p| p.value.as_ref()).any(|v| occurrences(v, name) > 0) {
            return Kind::Plain;
        }
        let mut found: Option<Kind> = None;
        for slot in &self.slots {
            let all = occurrences(slot.value, name);
            if all == 0 {
                continue;
            }
            let mut top = Vec::new();
            terms(slot.value, &mut top);
            let whole = top.iter().filter(|t| matches!(t, Expr::Sym(s) if s == name)).count();
            let k = kind(slot.field);
            if whole != all || found.is_some_and(|f| f != k) {
                return Kind::Plain;
            }
            found = Some(k);
        }
        found.unwrap_or(Kind::Plain)
    }

    /// The symbols that need a `param`: the robot's parameters, then those of the values that
    /// are neither joint variables nor the default symbol of their field (the base parameters).
    fn params(&self, out: &mut String) {
        let r = self.robot;
        let mut declared: BTreeSet<&str> = r.params.iter().map(|p| p.name.as_str()).collect();
        let variables: BTreeSet<&str> = r
            .frames
            .iter()
            .filter_map(|f| f.joint.as_ref())
            .flat_map(|v| [&v.q, &v.qp, &v.qdp])
            .map(String::as_str)
            .collect();
        for p in &r.params {
            match &p.value {
                Some(v) => {
                    let _ = writeln!(out, "    param {} = {}", p.name, print(v, self.param_kind(&p.name)));
                }
                None => {
                    let _ = writeln!(out, "    param {}", p.name);
                }
            }
        }
        for slot in &self.slots {
            for s in slot.value.symbols() {
                if !declared.contains(s) && !variables.contains(s) && slot.default.as_deref() != Some(s) {
                    declared.insert(s);
                    let _ = writeln!(out, "    param {s}");
                }
            }
        }
    }

    fn run(&self) -> String {
        let r = self.robot;
        let mut out = format!("robot {} {{\n", r.name);
        self.params(&mut out);
        let g: Vec<String> = r.gravity.iter().map(|v| print(v, kind("gravity"))).collect();
        let _ = writeln!(out, "\n    gravity [{}]", g.join(", "));
        self.base(&mut out);
        out.push('\n');
        for f in r.frames.iter().filter(|f| f.role == FrameRole::Tree) {
            self.joint(&mut out, f.j);
        }
        for l in &r.loops {
            self.cut(&mut out, l);
        }
        let mut dynamics = String::new();
        for l in &r.links {
            self.link(&mut dynamics, l);
        }
        for l in &r.links {
            self.wrench(&mut dynamics, l);
        }
        if !dynamics.is_empty() {
            out.push('\n');
            out.push_str(&dynamics);
        }
        out.push_str("}\n");
        out
    }

    fn base(&self, out: &mut String) {
        let b = &self.robot.base;
        let identity =
            b.z.iter().enumerate().all(|(i, row)| {
                row.iter().enumerate().all(|(c, e)| e.as_number() == Some(Number::int(i64::from(c == i))))
            });
        let symbols = |list: &[Expr; 3], prefix: &str| {
            list.iter().enumerate().all(|(i, e)| matches!(e, Expr::Sym(s) if *s == format!("{prefix}{}", i + 1)))
        };
        if identity && symbols(&b.w, "W") && symbols(&b.wp, "WP") && symbols(&b.v, "V") && symbols(&b.vp, "VP") {
            out.push_str("    base mobile\n");
            return;
        }
        let mut fields = Vec::new();
        if !identity {
            let rows: Vec<String> = b
                .z
                .iter()
                .map(|row| {
                    let cells: Vec<String> =
                        row.iter().enumerate().map(|(c, e)| print(e, kind(if c == 3 { "d" } else { "Z" }))).collect();
                    format!("[{}]", cells.join(", "))
                })
                .collect();
            fields.push(format!("Z = [{}]", rows.join(", ")));
        }
        for (name, list) in [("W", &b.w), ("WP", &b.wp), ("V", &b.v), ("VP", &b.vp)] {
            if !list.iter().all(Expr::is_zero) {
                let cells: Vec<String> = list.iter().map(Expr::symo).collect();
                fields.push(format!("{name} = [{}]", cells.join(", ")));
            }
        }
        if !fields.is_empty() {
            let _ = writeln!(out, "    base {{ {} }}", fields.join(", "));
        }
    }

    /// The fields of frame j: its variable's name, geometry, q̇ and q̈ names, stiffness.
    fn frame_fields(&self, j: usize) -> Vec<String> {
        let f = &self.robot.frames[j - 1];
        let mut fields = Vec::new();
        let var = f.joint.as_ref();
        let default_var = if f.sigma == Sigma::Prismatic { format!("r{j}") } else { format!("t{j}") };
        if let Some(v) = var.filter(|v| v.q != default_var) {
            fields.push(format!("var = {}", v.q));
        }
        for (field, e) in ["gamma", "b", "alpha", "d", "theta", "r"].into_iter().zip(f.params()) {
            let carries = matches!((field, f.sigma), ("theta", Sigma::Revolute) | ("r", Sigma::Prismatic));
            let write = if carries && var.is_some() {
                !var.is_some_and(|v| matches!(e, Expr::Sym(s) if *s == v.q))
            } else {
                !e.is_zero()
            };
            if write {
                fields.push(format!("{field} = {}", print(e, kind(field))));
            }
        }
        if let Some(v) = var {
            if v.qp != format!("QP{j}") {
                fields.push(format!("qp = {}", v.qp));
            }
            if v.qdp != format!("QDP{j}") {
                fields.push(format!("qdp = {}", v.qdp));
            }
        }
        if let Some(k) = f.stiffness.as_ref().filter(|k| !matches!(k, Expr::Sym(s) if *s == format!("K{j}"))) {
            fields.push(format!("k = {}", k.symo()));
        }
        fields
    }

    fn joint(&self, out: &mut String, j: usize) {
        let f = &self.robot.frames[j - 1];
        let massless = self.robot.links.get(j - 1).is_some_and(massless);
        let head = if f.sigma == Sigma::Fixed && massless {
            format!("    frame {} on {}", self.name(j), self.name(f.ant))
        } else {
            let mut head = format!("    joint {} {}", self.name(j), keyword(f.sigma));
            if f.sigma != Sigma::Fixed && !f.mu {
                head.push_str(" passive");
            }
            if f.stiffness.is_some() {
                head.push_str(" elastic");
            }
            let _ = write!(head, " on {}", self.name(f.ant));
            head
        };
        out.push_str(&head);
        block(out, &self.frame_fields(j));
        out.push('\n');
    }

    fn cut(&self, out: &mut String, l: &robotc_ir::Loop) {
        let (k, closure) = (&self.robot.frames[l.cut - 1], &self.robot.frames[l.closure - 1]);
        let _ = writeln!(out, "    loop {} {{", l.name);
        let mut head = format!("        cut {} {}", self.name(l.cut), keyword(k.sigma));
        if k.mu {
            head.push_str(" active");
        }
        if k.stiffness.is_some() {
            head.push_str(" elastic");
        }
        let _ = write!(head, " between {} and {}", self.name(k.ant), self.name(closure.ant));
        out.push_str(&head);
        block(out, &self.frame_fields(l.cut));
        out.push('\n');
        let fields: Vec<String> = ["gamma", "b", "alpha", "d", "theta", "r"]
            .into_iter()
            .zip(closure.params())
            .filter(|(_, e)| !e.is_zero())
            .map(|(field, e)| format!("{field} = {}", print(e, kind(field))))
            .collect();
        if !fields.is_empty() {
            out.push_str("        closure");
            block(out, &fields);
            out.push('\n');
        }
        out.push_str("    }\n");
    }

    fn link(&self, out: &mut String, l: &Link) {
        let f = &self.robot.frames[l.j - 1];
        if massless(l) {
            // a `frame` is massless already
            if f.sigma != Sigma::Fixed {
                let _ = writeln!(out, "    link {} massless", self.name(l.j));
            }
            return;
        }
        let fixed = f.sigma == Sigma::Fixed;
        let mut fields = Vec::new();
        for (field, e) in Link::PARAM_NAMES.into_iter().zip(l.params()) {
            let zero_by_default = match field {
                "IA" => fixed || !f.mu,
                "FV" | "FS" => fixed,
                _ => false,
            };
            let default = if zero_by_default {
                e.is_zero()
            } else {
                matches!(e, Expr::Sym(s) if *s == format!("{field}{}", l.j))
            };
            if !default {
                fields.push(format!("{field} = {}", print(e, kind(field))));
            }
        }
        if l.gr != Expr::one() {
            fields.push(format!("GR = {}", l.gr.symo()));
        }
        if !fields.is_empty() {
            // base parameters are not a body's: `base` exempts them from the physical checks
            // (E0505, E0506, W0501; docs/language.md)
            let _ = write!(out, "    link {} base", self.name(l.j));
            block(out, &fields);
            out.push('\n');
        }
    }

    fn wrench(&self, out: &mut String, l: &Link) {
        if l.wrench.iter().all(Expr::is_zero) {
            return;
        }
        let general = Link::WRENCH_NAMES
            .iter()
            .zip(&l.wrench)
            .all(|(field, e)| matches!(e, Expr::Sym(s) if *s == format!("{field}{}", l.j)));
        let _ = write!(out, "    wrench {}", self.name(l.j));
        if !general {
            let fields: Vec<String> = Link::WRENCH_NAMES
                .iter()
                .zip(&l.wrench)
                .filter(|(_, e)| !e.is_zero())
                .map(|(field, e)| format!("{field} = {}", print(e, kind(field))))
                .collect();
            block(out, &fields);
        }
        out.push('\n');
    }
}

/// A link with no inertia (declared so, or every parameter of the base robot's 0).
fn massless(l: &Link) -> bool {
    l.massless || (l.params().iter().all(|e| e.is_zero()) && l.gr == Expr::one())
}

fn keyword(sigma: Sigma) -> &'static str {
    match sigma {
        Sigma::Revolute => "revolute",
        Sigma::Prismatic => "prismatic",
        Sigma::Fixed => "fixed",
    }
}

/// ` { a = 1, b = 2 }`, or nothing for no fields.
fn block(out: &mut String, fields: &[String]) {
    if !fields.is_empty() {
        let _ = write!(out, " {{ {} }}", fields.join(", "));
    }
}
