//! Translating a [`ParRobot`] into `.symo` text (`docs/language.md`).
//!
//! Frames 1..NL become `joint`s in numbering order, cut joints NL+1..NJ become `loop`s (in order,
//! so that the language's numbering reproduces the file's), and only what differs from the
//! language's defaults is written: nonzero geometric fields, `var` when the joint variable is not
//! `t<j>` / `r<j>`, `link` blocks with the parameters that are not the general symbols, and so
//! on. Every symbol that is neither a joint variable nor the default symbol of its field becomes
//! a `param`; the file's constants (`D3 = 0.45;`) give their values, with the SI unit of the
//! fields they are used in (`param D3 = 0.45 m`) when those agree.

use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;

use crate::ParRobot;
use crate::decode::Encoding;
use crate::expr::{Expr, Op, Style, parse_value};
use crate::robot::{DYNAMIC_KEYS, INERTIAL_KEYS, WRENCH_KEYS, identity};

/// Translates a robot into an equivalent `.symo` robot. The text follows `docs/language.md` and
/// parses without errors; its numbers have no units (lengths and masses as in the file, angles
/// in radians), so the semantic layer will warn about missing units.
pub fn to_symo(robot: &ParRobot) -> String {
    translate(robot, None)
}

/// [`to_symo`], with a comment stating the encoding the `.par` was read in, when known.
pub(crate) fn translate(robot: &ParRobot, encoding: Option<Encoding>) -> String {
    Translator::new(robot).run(encoding)
}

/// A joint's kind from σ.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    Revolute,
    Prismatic,
    Fixed,
}

impl Kind {
    fn keyword(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        }
    }
}

struct Translator<'r> {
    robot: &'r ParRobot,
    /// The joint variable of each joint 1..=NJ (index j − 1), when θ (or r) holds one.
    vars: Vec<Option<String>>,
    /// New names of the symbols spelled like keywords.
    renames: BTreeMap<String, String>,
    joint_prefix: String,
    loop_prefix: String,
}

/// A value string parsed (a string that does not parse is kept as a single symbol).
fn value(text: &str) -> Expr {
    parse_value(text).unwrap_or_else(|_| Expr::Sym(text.trim().to_string()))
}

fn get(list: &[String], j: usize) -> Expr {
    list.get(j - 1).map_or(Expr::Num("0".to_string()), |v| value(v))
}

fn symbols(e: &Expr) -> Vec<&str> {
    let mut out = Vec::new();
    e.symbols(&mut out);
    out
}

/// `e` is exactly the symbol `name`.
fn is_symbol(e: &Expr, name: &str) -> bool {
    matches!(e, Expr::Sym(s) if s == name)
}

impl<'r> Translator<'r> {
    fn new(robot: &'r ParRobot) -> Translator<'r> {
        let mut t = Translator {
            robot,
            vars: Vec::new(),
            renames: BTreeMap::new(),
            joint_prefix: String::new(),
            loop_prefix: String::new(),
        };
        t.vars = (1..=robot.nj).map(|j| t.variable(j)).collect();

        // Every name the text will contain, to rename keywords and avoid clashes.
        let mut names: BTreeSet<String> = BTreeSet::new();
        for list in t.value_lists() {
            for v in list {
                names.extend(symbols(&value(v)).into_iter().map(str::to_string));
            }
        }
        names.extend(robot.qp.iter().chain(&robot.qdp).map(|v| v.trim().to_string()));
        for (name, v) in &robot.constants {
            names.insert(name.clone());
            names.extend(symbols(&value(v)).into_iter().map(str::to_string));
        }
        for name in &names {
            if robotc_syntax::KEYWORDS.contains(&name.as_str()) {
                let mut new = format!("{name}_");
                while names.contains(&new) {
                    new.push('_');
                }
                t.renames.insert(name.clone(), new);
            }
        }
        names.extend(t.renames.values().cloned());
        let clashes = |prefix: &str, count: usize| (1..=count).any(|n| names.contains(&format!("{prefix}{n}")));
        t.joint_prefix =
            ["j", "J", "jnt", "joint_"].into_iter().find(|p| !clashes(p, robot.nf)).unwrap_or("joint_").to_string();
        t.loop_prefix =
            ["L", "loop_", "cut_loop_"].into_iter().find(|p| !clashes(p, robot.nf)).unwrap_or("cut_loop_").to_string();
        t
    }

    /// Every list of value strings of the robot.
    fn value_lists(&self) -> Vec<&'r [String]> {
        let r = self.robot;
        let mut lists: Vec<&[String]> =
            vec![&r.gamma, &r.b, &r.alpha, &r.d, &r.theta, &r.r, &r.k, &r.w0, &r.wp0, &r.v0, &r.vp0, &r.z, &r.g];
        lists.extend(r.dynamic.values().map(Vec::as_slice));
        lists
    }

    fn sigma(&self, j: usize) -> u8 {
        self.robot.sigma.get(j - 1).copied().unwrap_or(0)
    }

    fn kind(&self, j: usize) -> Kind {
        match self.sigma(j) {
            0 => Kind::Revolute,
            1 => Kind::Prismatic,
            _ => Kind::Fixed,
        }
    }

    fn is_elastic(&self, j: usize) -> bool {
        self.robot.eta.get(j - 1) == Some(&1)
    }

    fn is_passive(&self, j: usize) -> bool {
        self.robot.mu.get(j - 1) == Some(&0)
    }

    /// The joint variable of joint j: the symbol of θj (revolute) or rj (prismatic); among
    /// several, the one named like a variable of joint j (`t2`, `th2`, `q2`, …).
    fn variable(&self, j: usize) -> Option<String> {
        let field = match self.kind(j) {
            Kind::Revolute => get(&self.robot.theta, j),
            Kind::Prismatic => get(&self.robot.r, j),
            Kind::Fixed => return None,
        };
        let mut candidates = symbols(&field);
        candidates.dedup();
        let number = j.to_string();
        let like_variable = |s: &&&str| {
            let lower = s.to_ascii_lowercase();
            ["t", "th", "theta", "q", "r"].iter().any(|p| lower == format!("{p}{number}"))
        };
        let numbered = |s: &&&str| {
            s.strip_suffix(number.as_str())
                .is_some_and(|head| !head.is_empty() && !head.ends_with(|c: char| c.is_ascii_digit()))
        };
        let chosen =
            candidates.iter().find(like_variable).or_else(|| candidates.iter().find(numbered)).or(candidates.first())?;
        Some(chosen.to_string())
    }

    fn is_variable(&self, name: &str) -> bool {
        self.vars.iter().flatten().any(|v| v == name)
    }

    fn print(&self, e: &Expr) -> String {
        e.print(Style::Symo, &|s| self.renames.get(s).cloned())
    }

    /// A value printed with the SI unit of its field when it is a plain number: `.par`
    /// values are in SI, and `.symo` wants the unit said (no missing-unit warnings).
    fn print_in(&self, e: &Expr, field: &str) -> String {
        match unit_of(field) {
            Some(unit) => self.with_unit(e, unit),
            None => self.print(e),
        }
    }

    /// A value with a unit when it is a nonzero number, its signs folded (`- -0.45` gives
    /// `0.45 m`: `.symo` puts a unit after a literal, not after `-(-0.45)`).
    fn with_unit(&self, e: &Expr, unit: &str) -> String {
        match e.signed_literal() {
            Some((negative, text)) if e.number() != Some(0.0) => {
                format!("{}{text} {unit}", if negative { "-" } else { "" })
            }
            _ => self.print(e),
        }
    }

    fn name(&self, s: &str) -> String {
        self.renames.get(s).cloned().unwrap_or_else(|| s.to_string())
    }

    fn frame_name(&self, j: usize) -> String {
        if j == 0 { "base".to_string() } else { format!("{}{j}", self.joint_prefix) }
    }

    /// The default value of a dynamic parameter of link j in `.symo`.
    fn dynamic_default(&self, key: &str, j: usize) -> String {
        let fixed = self.kind(j) == Kind::Fixed;
        if (fixed && matches!(key, "IA" | "FV" | "FS")) || (!fixed && self.is_passive(j) && key == "IA") {
            "0".to_string()
        } else {
            format!("{key}{j}")
        }
    }

    fn dynamic(&self, key: &str, j: usize) -> Expr {
        match self.robot.dynamic.get(key) {
            Some(list) => get(list, j),
            None => Expr::Sym(format!("{key}{j}")),
        }
    }

    /// The symbols that need a `param`: the constants (but joint variables) in their order,
    /// then the others in order of first appearance.
    fn params(&self) -> Vec<String> {
        let r = self.robot;
        let mut uses: Vec<(Expr, Option<String>)> = Vec::new();
        for (_, v) in &r.constants {
            uses.push((value(v), None));
        }
        for j in 1..=r.nf {
            for list in [&r.gamma, &r.b, &r.alpha, &r.d, &r.theta, &r.r] {
                uses.push((get(list, j), None));
            }
        }
        for j in 1..=r.nj {
            if self.is_elastic(j) && j <= r.k.len() {
                uses.push((get(&r.k, j), Some(format!("K{j}"))));
            }
        }
        for j in 1..=r.nl {
            for key in INERTIAL_KEYS.iter().chain(&WRENCH_KEYS) {
                uses.push((self.dynamic(key, j), Some(format!("{key}{j}"))));
            }
        }
        for (prefix, list) in [("G", &r.g), ("W", &r.w0), ("WP", &r.wp0), ("V", &r.v0), ("VP", &r.vp0)] {
            for (i, v) in list.iter().enumerate() {
                uses.push((value(v), Some(format!("{prefix}{}", i + 1))));
            }
        }
        for v in &r.z {
            uses.push((value(v), None));
        }
        let mut params: Vec<String> =
            r.constants.iter().map(|(name, _)| name.clone()).filter(|name| !self.is_variable(name)).collect();
        for (e, default) in &uses {
            for s in symbols(e) {
                let s = s.to_string();
                if Some(&s) != default.as_ref() && !self.is_variable(&s) && !params.contains(&s) {
                    params.push(s);
                }
            }
        }
        params
    }

    fn run(&self, encoding: Option<Encoding>) -> String {
        let r = self.robot;
        let mut out = String::new();
        out.push_str("// Translated from a SYMORO+ robot file (.par) by robotc.\n");
        if let Some(encoding) = encoding {
            let _ = writeln!(out, "// Encoding: {}.", encoding.describe());
        }
        out.push_str("// A .par file has no units: lengths and masses are the file's numbers, angles are radians.\n");
        let _ = writeln!(out, "robot {} {{", robot_name(&r.name));
        let params = self.params();
        for p in &params {
            match r.constants.iter().find(|(name, _)| name == p) {
                Some((_, v)) => {
                    let e = value(v);
                    let text = match self.unit_of_constant(p) {
                        Some(unit) => self.with_unit(&e, unit),
                        None => self.print(&e),
                    };
                    let _ = writeln!(out, "    param {} = {text}", self.name(p));
                }
                None => {
                    let _ = writeln!(out, "    param {}", self.name(p));
                }
            }
        }
        for (name, v) in r.constants.iter().filter(|(name, _)| self.is_variable(name)) {
            let _ = writeln!(out, "    // the constant {name} = {v} of the .par names a joint variable: left out");
        }
        if !params.is_empty() {
            out.push('\n');
        }
        let g: Vec<String> = r.g.iter().map(|v| self.print_in(&value(v), "gravity")).collect();
        let _ = writeln!(out, "    gravity [{}]", g.join(", "));
        self.base(&mut out);
        if !self.renames.is_empty() {
            let list: Vec<String> = self.renames.iter().map(|(a, b)| format!("{a} → {b}")).collect();
            let _ = writeln!(out, "    // renamed symbols spelled like keywords: {}", list.join(", "));
        }
        out.push('\n');

        for j in 1..=r.nl {
            self.joint(&mut out, j);
        }
        for k in r.nl + 1..=r.nj {
            self.cut(&mut out, k);
        }
        let mut dynamics = String::new();
        for j in 1..=r.nl {
            self.link(&mut dynamics, j);
        }
        for j in 1..=r.nl {
            self.wrench(&mut dynamics, j);
        }
        if !dynamics.is_empty() {
            out.push('\n');
            out.push_str(&dynamics);
        }
        out.push_str("}\n");
        out
    }

    fn base(&self, out: &mut String) {
        let r = self.robot;
        if r.is_mobile || r.is_floating {
            let which = if r.is_mobile { "is_mobile" } else { "is_floating" };
            let _ = writeln!(out, "    // OpenSYMORO: {which} = True (the base link 0 moves with W0, WP0, V0, VP0)");
        }
        if !r.base_dynamic.is_empty() && (r.is_mobile || r.is_floating) {
            let values: Vec<(&str, Expr)> =
                DYNAMIC_KEYS.iter().filter_map(|k| r.base_dynamic.get(*k).map(|v| (*k, value(v)))).collect();
            let fields = if values.iter().all(|(_, e)| e.is_zero()) {
                "all 0".to_string()
            } else {
                values.iter().map(|(k, e)| format!("{k} = {}", self.print(e))).collect::<Vec<_>>().join(", ")
            };
            let _ = writeln!(out, "    // dynamic parameters of the base link 0 (no .symo form): {fields}");
        }
        let z: Vec<Expr> = r.z.iter().map(|v| value(v)).collect();
        let z_identity = z.iter().zip(identity()).all(|(e, id)| e.number() == id.parse().ok());
        let exactly = |list: &[String; 3], prefix: &str| {
            list.iter().enumerate().all(|(i, v)| is_symbol(&value(v), &format!("{prefix}{}", i + 1)))
        };
        if z_identity && exactly(&r.w0, "W") && exactly(&r.wp0, "WP") && exactly(&r.v0, "V") && exactly(&r.vp0, "VP") {
            out.push_str("    base mobile\n");
            return;
        }
        let mut fields = Vec::new();
        if !z_identity {
            let rows =
                if z[12..].iter().zip(["0", "0", "0", "1"]).all(|(e, v)| e.number() == v.parse().ok()) { 3 } else { 4 };
            let rows: Vec<String> = z
                .chunks(4)
                .take(rows)
                .map(|row| {
                    let cells: Vec<String> = row
                        .iter()
                        .enumerate()
                        .map(|(c, e)| if c == 3 { self.print_in(e, "d") } else { self.print(e) })
                        .collect();
                    format!("[{}]", cells.join(", "))
                })
                .collect();
            fields.push(format!("Z = [{}]", rows.join(", ")));
        }
        for (name, list) in [("W", &r.w0), ("WP", &r.wp0), ("V", &r.v0), ("VP", &r.vp0)] {
            let list: Vec<Expr> = list.iter().map(|v| value(v)).collect();
            if !list.iter().all(Expr::is_zero) {
                fields
                    .push(format!("{name} = [{}]", list.iter().map(|e| self.print(e)).collect::<Vec<_>>().join(", ")));
            }
        }
        if !fields.is_empty() {
            let _ = writeln!(out, "    base {{ {} }}", fields.join(", "));
        }
    }

    /// The fields of joint (or cut joint) j.
    fn joint_fields(&self, j: usize) -> Vec<String> {
        let r = self.robot;
        let kind = self.kind(j);
        let var = self.vars.get(j - 1).cloned().flatten();
        let mut fields = Vec::new();
        let default_var = match kind {
            Kind::Revolute => format!("t{j}"),
            Kind::Prismatic => format!("r{j}"),
            Kind::Fixed => String::new(),
        };
        if let Some(var) = var.as_ref().filter(|v| **v != default_var) {
            fields.push(format!("var = {}", self.name(var)));
        }
        for (name, list) in
            [("gamma", &r.gamma), ("b", &r.b), ("alpha", &r.alpha), ("d", &r.d), ("theta", &r.theta), ("r", &r.r)]
        {
            let e = get(list, j);
            let carries_variable = matches!((name, kind), ("theta", Kind::Revolute) | ("r", Kind::Prismatic));
            let write = if carries_variable {
                // The variable's field is written unless it is exactly the variable.
                !var.as_ref().is_some_and(|v| is_symbol(&e, v))
            } else {
                !e.is_zero()
            };
            if write {
                fields.push(format!("{name} = {}", self.print_in(&e, name)));
            }
        }
        if kind != Kind::Fixed {
            for (name, default, list) in [("qp", "QP", &r.qp), ("qdp", "QDP", &r.qdp)] {
                if let Some(v) = list.get(j - 1) {
                    let e = value(v);
                    if !is_symbol(&e, &format!("{default}{j}")) {
                        fields.push(format!("{name} = {}", self.print(&e)));
                    }
                }
            }
        }
        if self.is_elastic(j)
            && let Some(k) = r.k.get(j - 1)
        {
            let e = value(k);
            if !is_symbol(&e, &format!("K{j}")) {
                fields.push(format!("k = {}", self.print(&e)));
            }
        }
        fields
    }

    fn joint(&self, out: &mut String, j: usize) {
        let kind = self.kind(j);
        let mut head = format!("    joint {} {}", self.frame_name(j), kind.keyword());
        if kind != Kind::Fixed && self.is_passive(j) {
            head.push_str(" passive");
        }
        if self.is_elastic(j) {
            head.push_str(" elastic");
        }
        let a = self.robot.ant.get(j - 1).copied().unwrap_or(0);
        let _ = write!(head, " on {}", self.frame_name(a));
        out.push_str(&head);
        push_block(out, &self.joint_fields(j));
        out.push('\n');
    }

    fn cut(&self, out: &mut String, k: usize) {
        let r = self.robot;
        let closure = k + r.loops();
        let kind = self.kind(k);
        let mut head = format!("        cut {} {}", self.frame_name(k), kind.keyword());
        if !self.is_passive(k) {
            head.push_str(" active");
        }
        if self.is_elastic(k) {
            head.push_str(" elastic");
        }
        let from = r.ant.get(k - 1).copied().unwrap_or(0);
        let to = r.ant.get(closure - 1).copied().unwrap_or(0);
        let _ = write!(head, " between {} and {}", self.frame_name(from), self.frame_name(to));
        let _ = writeln!(out, "    loop {}{k} {{", self.loop_prefix);
        out.push_str(&head);
        push_block(out, &self.joint_fields(k));
        out.push('\n');
        let mut fields = Vec::new();
        for (name, list) in
            [("gamma", &r.gamma), ("b", &r.b), ("alpha", &r.alpha), ("d", &r.d), ("theta", &r.theta), ("r", &r.r)]
        {
            let e = get(list, closure);
            if !e.is_zero() {
                fields.push(format!("{name} = {}", self.print_in(&e, name)));
            }
        }
        if !fields.is_empty() {
            out.push_str("        closure");
            push_block(out, &fields);
            out.push('\n');
        }
        out.push_str("    }\n");
    }

    fn link(&self, out: &mut String, j: usize) {
        let values: Vec<Expr> = INERTIAL_KEYS.iter().map(|key| self.dynamic(key, j)).collect();
        let name = self.frame_name(j);
        if values.iter().all(Expr::is_zero) {
            let _ = writeln!(out, "    link {name} massless");
            return;
        }
        let mut fields = Vec::new();
        for (key, e) in INERTIAL_KEYS.iter().zip(&values) {
            let default = value(&self.dynamic_default(key, j));
            let same = *e == default || (e.is_zero() && default.is_zero());
            if !same {
                fields.push(format!("{key} = {}", self.print_in(e, key)));
            }
        }
        if !fields.is_empty() {
            out.push_str(&format!("    link {name}"));
            push_block(out, &fields);
            out.push('\n');
        }
    }

    fn wrench(&self, out: &mut String, j: usize) {
        let values: Vec<Expr> = WRENCH_KEYS.iter().map(|key| self.dynamic(key, j)).collect();
        let name = self.frame_name(j);
        if values.iter().all(Expr::is_zero) {
            return;
        }
        if WRENCH_KEYS.iter().zip(&values).all(|(key, e)| is_symbol(e, &format!("{key}{j}"))) {
            let _ = writeln!(out, "    wrench {name}");
            return;
        }
        let fields: Vec<String> = WRENCH_KEYS
            .iter()
            .zip(&values)
            .filter(|(_, e)| !e.is_zero())
            .map(|(key, e)| format!("{key} = {}", self.print_in(e, key)))
            .collect();
        out.push_str(&format!("    wrench {name}"));
        push_block(out, &fields);
        out.push('\n');
    }
}

/// The top-level terms of a sum (through negations).
fn terms<'e>(e: &'e Expr, out: &mut Vec<&'e Expr>) {
    match e {
        Expr::Bin(Op::Add | Op::Sub, a, b) => {
            terms(a, out);
            terms(b, out);
        }
        Expr::Neg(x) => terms(x, out),
        _ => out.push(e),
    }
}

impl Translator<'_> {
    /// Every value of the robot with the field it is in, for [`unit_of`].
    fn slots(&self) -> Vec<(Expr, &'static str)> {
        let r = self.robot;
        let mut slots = Vec::new();
        for j in 1..=r.nf {
            for (field, list) in
                [("gamma", &r.gamma), ("b", &r.b), ("alpha", &r.alpha), ("d", &r.d), ("theta", &r.theta), ("r", &r.r)]
            {
                slots.push((get(list, j), field));
            }
        }
        for v in &r.k {
            slots.push((value(v), "k"));
        }
        for j in 1..=r.nl {
            for key in INERTIAL_KEYS.iter().chain(&WRENCH_KEYS) {
                slots.push((self.dynamic(key, j), *key));
            }
        }
        for (field, list) in [("gravity", &r.g), ("W", &r.w0), ("WP", &r.wp0), ("V", &r.v0), ("VP", &r.vp0)] {
            slots.extend(list.iter().map(|v| (value(v), field)));
        }
        // the translation column of Z is a length, its rotation part a number
        slots.extend(r.z.iter().enumerate().map(|(i, v)| (value(v), if i % 4 == 3 && i < 12 { "d" } else { "Z" })));
        slots
    }

    /// The SI unit of a constant: that of the fields it is used in, when it is only ever a term
    /// of their sums (`d = D3`, `r = -RL4 + 0.1`) and they agree; else none (a number without
    /// a unit is SI, and inside a product or another constant's value a unit could be wrong).
    fn unit_of_constant(&self, name: &str) -> Option<&'static str> {
        let mut unit: Option<&'static str> = None;
        for (_, v) in &self.robot.constants {
            if symbols(&value(v)).contains(&name) {
                return None;
            }
        }
        for (e, field) in self.slots() {
            let all = symbols(&e).iter().filter(|s| **s == name).count();
            if all == 0 {
                continue;
            }
            let mut top = Vec::new();
            terms(&e, &mut top);
            let whole = top.iter().filter(|t| is_symbol(t, name)).count();
            let field_unit = unit_of(field)?;
            if whole != all || unit.is_some_and(|u| u != field_unit) {
                return None;
            }
            unit = Some(field_unit);
        }
        unit
    }
}

/// The SI unit of a numeric value in a field of the `.par` (`b d r`, `XX … CZ`, `gravity`), the
/// unit a `.symo` writer gives it; none for angles (radians) and where the unit depends on the
/// joint type (IA, FV, FS).
pub fn unit_of(field: &str) -> Option<&'static str> {
    Some(match field {
        "b" | "d" | "r" => "m",
        "XX" | "XY" | "XZ" | "YY" | "YZ" | "ZZ" => "kg*m^2",
        "MX" | "MY" | "MZ" => "kg*m",
        "M" => "kg",
        "FX" | "FY" | "FZ" => "N",
        "CX" | "CY" | "CZ" => "N*m",
        "gravity" => "m/s^2",
        _ => return None,
    })
}

/// ` { a = 1, b = 2 }`, or nothing for no fields.
fn push_block(out: &mut String, fields: &[String]) {
    if !fields.is_empty() {
        let _ = write!(out, " {{ {} }}", fields.join(", "));
    }
}

/// The robot's name as an identifier: other characters become `_`; a keyword gets a `_`.
fn robot_name(name: &str) -> String {
    let mut id: String = name
        .trim()
        .chars()
        .map(|c| if c.is_alphabetic() || c.is_ascii_digit() || c == '_' { c } else { '_' })
        .collect();
    if id.is_empty() {
        return "Robot".to_string();
    }
    if id.starts_with(|c: char| c.is_ascii_digit()) {
        id.insert_str(0, "robot_");
    }
    if robotc_syntax::KEYWORDS.contains(&id.as_str()) {
        id.push('_');
    }
    id
}

#[cfg(test)]
mod tests {
    use super::{robot_name, to_symo};
    use crate::ParRobot;

    /// A unit follows a literal with its signs folded: `-(-0.45) m` does not parse as `.symo`.
    #[test]
    fn units_follow_folded_literals() {
        let mut robot = ParRobot::new("R", 1, 1);
        robot.d[0] = "-(-0.45)".to_string();
        robot.b[0] = "-(-(-0.2))".to_string();
        robot.constants.push(("L".to_string(), "-(-0.3)".to_string()));
        robot.r[0] = "L".to_string();
        let symo = to_symo(&robot);
        assert!(symo.contains("d = 0.45 m") && symo.contains("b = -0.2 m"), "{symo}");
        assert!(symo.contains("param L = 0.3 m"), "{symo}");
        assert!(robotc_syntax::parse(&symo).1.is_empty(), "{symo}");
    }

    #[test]
    fn names() {
        assert_eq!(robot_name("RX-90"), "RX_90");
        assert_eq!(robot_name("3R"), "robot_3R");
        assert_eq!(robot_name(""), "Robot");
        assert_eq!(robot_name("base"), "base_");
        assert_eq!(robot_name("Stäubli TX"), "Stäubli_TX");
    }
}
