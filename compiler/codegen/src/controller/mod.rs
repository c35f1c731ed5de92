//! Controller modules: a control-law listing (`ctc`, `ctc-predictive`, `gravity`,
//! `feedforward`, `ctc-operational`) as a typed API instead of flat inputs.
//!
//! The inputs of the listing are [classified](classify) by name and kind into four structs:
//!
//! - **`State`**: `q`, `qp` (`[f64; N]`, N the robot's joints in frame order): the joint
//!   variables ([`SymbolKind::JOINT_VAR`]) and velocities ([`SymbolKind::VELOCITY`]) of the
//!   robot's joints ([`Listing::joints`]);
//! - **`Reference`**: the desired trajectory: `q`, `qp`, `qdp` (`QDj`, `QPDj`, `QDPDj`, by the
//!   joint of frame j) for the joint-space laws; `p`, `s`, `n`, `a` (`[f64; 3]`: `PXD`…, `SXD`…,
//!   `NXD`…, `AXD`…), `velocity` and `acceleration` (`[f64; 6]`: `VXD VYD VZD WXD WYD WZD`,
//!   `VPXD`… `WPZD`) for the operational-space law;
//! - **`Gains`**: `kp`, `kd`: `KPj`, `KDj` (`[f64; N]`, by joint) or `KPXk`, `KDXk`
//!   (`[f64; 6]`, over the rows of X);
//! - **`Params`**: every other input (the geometry, gravity, the dynamic table): one `f64` field
//!   each, named as in the spec, with the value the spec declares as its default (0.0 when it
//!   declares none).
//!
//! A field of `Reference` or `Gains` exists when the law uses one of its inputs (so the gravity
//! law has an empty `Reference` and empty `Gains`). `Controller { params, gains }` has
//! `torque(&self, &State, &Reference) -> [f64; M]`, M the outputs (the torques `GAMj` in the
//! order of `TORQUES`). The body is the listing's code, as the [`rust`](crate::rust) and
//! [`c`](crate::c) emitters print it, reading the struct fields directly.
//!
//! Rust ([`emit_rust`]): no allocation, no `unsafe`; with [`RustMath::Libm`] the module has no
//! `std` path and compiles in a `#![no_std]` crate that depends on `libm`; with
//! [`RustMath::Std`] it calls `f64::sin` and needs `std`. C ([`emit_c`]): a header with
//! `typedef struct`s and the functions `{base}_params_default`, `{base}_params_set`,
//! `{base}_torque` (and `{base}_gains_critically_damped`), a source with `<math.h>` and
//! `<string.h>` only, `-Wall -Wextra -Werror -pedantic` clean.
//!
//! Python ([`emit_python`]): `@dataclass`es of the same names (lists for the arrays, the
//! spec's values as the defaults of `Params`), `Controller(params, gains).torque(state,
//! reference)` returning a list; the body is printed as by [`python::emit`](crate::python::emit)
//! (on `math`).
//!
//! A law whose accelerations come from a numeric solve in its middle
//! ([`robotc_symbolic::LinearSolve::then`]: `ctc-operational` on an arm whose Jacobian has no
//! symbolic inverse) gets the solve in its body as the flat emitters print it; `torque` can
//! then fail: Rust returns `Result<[f64; M], SolveError>`, C returns `int` (0, or 1 when the
//! matrix is singular, `tau` being NaN), Python raises `ZeroDivisionError`. A listing whose
//! outputs are the results of a solve is not a control law: the emitters panic on it.
//!
//! [`SymbolKind::JOINT_VAR`]: robotc_symbolic::SymbolKind::JOINT_VAR
//! [`SymbolKind::VELOCITY`]: robotc_symbolic::SymbolKind::VELOCITY

mod layout;
mod limits;

use std::collections::HashMap;

use robotc_symbolic::SymbolId;

use crate::c::{CCode, CPP_CLOSE, CPP_OPEN, SIGN};
use crate::expr::{Lang, Printer};
use crate::names::{C_RESERVED, Namer, Names, PYTHON_RESERVED, RUST_RESERVED};
use crate::rust::RustMath;
use crate::{Listing, Source, defaults, describe, solve_code};
use layout::JOINT_REFERENCE;
pub use layout::{Class, Joint, Layout, Role, classify};
pub use limits::Limits;

/// The torques: the outputs, after the solve when there is one.
fn torques<'l>(l: &'l Listing<'_>) -> &'l [robotc_symbolic::Assignment] {
    if l.solve_continues() { l.then_output_assignments() } else { l.output_assignments() }
}

/// A parameter's default as a literal of Rust, C and Python: the spec's value, `0.0` without one.
fn literal(value: Option<f64>) -> String {
    defaults::literal(value.unwrap_or(0.0))
}

fn value_note(value: Option<f64>) -> String {
    match value {
        Some(x) => format!("declared {}", defaults::literal(x)),
        None => "no value in the spec: 0.0 by default, set it".into(),
    }
}

/// The parts shared by both languages.
struct Prepared {
    layout: Layout,
    names: Names,
    /// The parameter fields' identifiers, by position in `layout.params`.
    param_ids: Vec<String>,
    values: Vec<Option<f64>>,
    refs: HashMap<SymbolId, String>,
}

fn prepare(l: &Listing<'_>, reserved: &[&str], extra: &[&str], access: impl Fn(&Role, &str) -> String) -> Prepared {
    assert!(
        l.solve.as_ref().is_none_or(|s| s.then.is_some()),
        "a listing whose outputs are the results of a linear solve is not a control law: no controller module"
    );
    let layout = classify(l);
    let mut all: Vec<&str> = reserved.to_vec();
    all.extend_from_slice(extra);
    let mut param_namer = Namer::new(&all, false);
    let param_ids: Vec<String> = layout.params.iter().map(|&i| param_namer.fresh(&l.inputs[i].name)).collect();
    // the locals (intermediates) must not shadow the bindings of the body
    let mut namer = Namer::new(&all, false);
    let names = Names::new(l, &mut namer);
    let values = layout.params.iter().map(|&i| l.inputs[i].value).collect();
    let mut refs = names.symbols.clone();
    let mut param_k = 0;
    for (inp, role) in l.inputs.iter().zip(&layout.roles) {
        let id = if role.class == Class::Params {
            param_k += 1;
            param_ids[param_k - 1].clone()
        } else {
            String::new()
        };
        refs.insert(inp.symbol, access(role, &id));
    }
    Prepared { layout, names, param_ids, values, refs }
}

const RUST_EXTRA: &[&str] = &[
    "state",
    "reference",
    "params",
    "gains",
    "Params",
    "Gains",
    "State",
    "Reference",
    "Controller",
    "N",
    "TORQUES",
    "Limits",
    "LIMITS",
    "torque",
    "sign",
    "libm",
    "f64",
    "core",
    "std",
];

/// The Rust module (`{robot}_{model}_controller.rs`) of the control law `l`; `function` is
/// `torque`.
///
/// # Panics
///
/// If the outputs of `l` are the results of a [solve](Listing::solve).
pub fn emit_rust(l: &Listing<'_>, math: RustMath) -> Source {
    let access = |r: &Role, id: &str| match r.class {
        Class::Params => format!("params.{id}"),
        Class::State => format!("state.{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Reference => format!("reference.{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Gains => format!("gains.{}[{}]", r.field, r.index.unwrap_or(0)),
    };
    let pr = prepare(l, RUST_RESERVED, RUST_EXTRA, access);
    let lang = if math == RustMath::Libm { Lang::RustLibm } else { Lang::Rust };
    let p = Printer { lang, graph: l.graph, names: &pr.refs };
    let (n, m) = (pr.layout.joints.len(), l.outputs.len());
    let quoted = |v: &[&str]| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");

    let mut s = String::new();
    for line in describe(l, &|i| pr.refs[&l.inputs[i].symbol].clone(), &|i| format!("torque[{i}]")) {
        s.push_str(&format!("//! {line}\n"));
    }
    s.push_str(
        "//! Controller module: `Controller { params, gains }.torque(&state, &reference)`; nothing allocates.\n",
    );
    match math {
        RustMath::Libm => {
            s.push_str("//! Variant: no_std. Functions are `libm::` calls and nothing needs std or alloc, so this\n");
            s.push_str("//! module compiles in a `#![no_std]` crate; it needs `libm = \"0.2\"` in that crate's\n");
            s.push_str("//! Cargo.toml `[dependencies]`.\n");
        }
        RustMath::Std => {
            s.push_str(
                "//! Variant: std (`f64::sin`, …). For a `#![no_std]` crate generate `rust-controller-no-std`\n",
            );
            s.push_str("//! (math through the `libm` crate) instead.\n");
        }
    }
    s.push_str("\n#![allow(dead_code, non_snake_case, non_upper_case_globals, unused_parens, unused_variables, clippy::all, clippy::pedantic)]\n\n");
    s.push_str(&format!(
        "/// The number of joints: the length of the joint arrays of [`State`].\npub const N: usize = {n};\n\n"
    ));
    let outputs: Vec<&str> = l.outputs.iter().map(String::as_str).collect();
    s.push_str(&format!(
        "/// The outputs of [`Controller::torque`], in order.\npub const TORQUES: [&str; {m}] = [{}];\n\n",
        quoted(&outputs)
    ));
    s.push_str(&limits::rust(&pr.layout.joints));

    // Params
    s.push_str("/// The robot's parameters the law uses (geometry, gravity, dynamic table), named as in the spec.\n");
    s.push_str("/// [`Params::DEFAULT`] (and `Default`) holds the values the spec declares, 0.0 for the others.\n");
    s.push_str("#[derive(Clone, Copy, Debug, PartialEq)]\npub struct Params {\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        let name = &l.inputs[pr.layout.params[k]].name;
        s.push_str(&format!("    /// {name} ({})\n    pub {id}: f64,\n", value_note(pr.values[k])));
    }
    s.push_str("}\n\n");
    let pn = pr.param_ids.len();
    let param_names: Vec<&str> = pr.layout.params.iter().map(|&i| l.inputs[i].name.as_str()).collect();
    s.push_str("impl Params {\n");
    s.push_str("    /// The values the spec declares, 0.0 for the others.\n    pub const DEFAULT: Params = Params {\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        s.push_str(&format!("        {id}: {},\n", literal(pr.values[k])));
    }
    s.push_str("    };\n\n");
    s.push_str(&format!(
        "    /// The parameters' names in the spec, in the order of the fields.\n    pub const NAMES: [&str; {pn}] = [{}];\n\n",
        quoted(&param_names)
    ));
    s.push_str("    /// The parameter `name` (its name in the spec), if the law uses it.\n");
    s.push_str("    pub fn get(&self, name: &str) -> Option<f64> {\n        match name {\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        s.push_str(&format!("            {:?} => Some(self.{id}),\n", param_names[k]));
    }
    s.push_str("            _ => None,\n        }\n    }\n\n");
    s.push_str("    /// Sets the parameter `name`; false (and nothing set) if the law does not use it.\n");
    s.push_str("    pub fn set(&mut self, name: &str, value: f64) -> bool {\n        match name {\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        s.push_str(&format!("            {:?} => self.{id} = value,\n", param_names[k]));
    }
    s.push_str("            _ => return false,\n        }\n        true\n    }\n}\n\n");
    s.push_str("impl Default for Params {\n    fn default() -> Params {\n        Params::DEFAULT\n    }\n}\n\n");

    // Gains
    let gain_doc = |field: &str| match field {
        "kp" => "proportional gains Kp",
        _ => "derivative gains Kd",
    };
    let over = if pr.layout.gains.iter().any(|(_, len)| *len == 6) && l.inputs.iter().any(|i| i.name.starts_with("KPX"))
    {
        "over the rows of X (vx, vy, vz, ωx, ωy, ωz)"
    } else {
        "by joint"
    };
    s.push_str("/// The gains of the law.\n#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Gains {\n");
    for (field, len) in &pr.layout.gains {
        s.push_str(&format!("    /// The {}, {over}.\n    pub {field}: [f64; {len}],\n", gain_doc(field)));
    }
    s.push_str("}\n\n");
    let has = |f: &str| pr.layout.gains.iter().find(|(x, _)| x == f).map(|(_, len)| *len);
    if let (Some(a), Some(b)) = (has("kp"), has("kd"))
        && a == b
    {
        s.push_str("impl Gains {\n");
        s.push_str(
            "    /// Critically damped gains for the natural frequencies `omega` (rad/s): Kp = ω², Kd = 2ω, so that\n",
        );
        s.push_str("    /// with exact parameters the error obeys ë + 2ω ė + ω² e = 0.\n");
        s.push_str(&format!("    pub fn critically_damped(omega: [f64; {a}]) -> Gains {{\n"));
        s.push_str("        Gains { kp: omega.map(|w| w * w), kd: omega.map(|w| 2.0 * w) }\n    }\n}\n\n");
    }

    // State, Reference
    s.push_str("/// The measured state: joint positions q and velocities q̇, by joint.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct State {\n");
    s.push_str(&format!("    /// q: {}.\n    pub q: [f64; N],\n", joint_list(&pr.layout.joints, |j| &j.q)));
    s.push_str(&format!("    /// q̇: {}.\n    pub qp: [f64; N],\n}}\n\n", joint_list(&pr.layout.joints, |j| &j.qp)));
    s.push_str("/// The desired trajectory at one instant.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Reference {\n");
    for (field, len) in &pr.layout.reference {
        let len_text = if *len == n && JOINT_REFERENCE.iter().any(|(f, _)| f == field) {
            "N".to_string()
        } else {
            len.to_string()
        };
        s.push_str(&format!("    /// {}\n    pub {field}: [f64; {len_text}],\n", reference_doc(field)));
    }
    s.push_str("}\n\n");

    // sign helper
    if l.uses_sign() {
        s.push_str("/// sign(x): 1, -1, or 0 for ±0 (NaN stays NaN).\nfn sign(x: f64) -> f64 {\n");
        s.push_str("    if x > 0.0 {\n        1.0\n    } else if x < 0.0 {\n        -1.0\n    } else {\n        x * 0.0\n    }\n}\n\n");
    }

    let solve = solve_code(l, &pr.names, "1.0", "0.0");
    if let Some(c) = &solve {
        s.push_str(&crate::rust::solve_items(c.method, math));
    }

    // Controller
    s.push_str(&format!(
        "/// Model {} of robot {} as a controller: the robot's parameters and the gains.\n",
        l.model, l.robot
    ));
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Controller {\n");
    s.push_str("    pub params: Params,\n    pub gains: Gains,\n}\n\n");
    s.push_str("impl Controller {\n");
    s.push_str("    /// The controller of `params` with `gains`.\n");
    s.push_str("    pub const fn new(params: Params, gains: Gains) -> Controller {\n        Controller { params, gains }\n    }\n\n");
    s.push_str(
        "    /// The outputs of the law (the torques, in the order of [`TORQUES`]) at `state` for `reference`.\n",
    );
    let ret = if solve.is_some() {
        s.push_str("    /// `Err` when the matrix of the law's linear solve is singular.\n");
        format!("Result<[f64; {m}], SolveError>")
    } else {
        format!("[f64; {m}]")
    };
    s.push_str(&format!("    pub fn torque(&self, state: &State, reference: &Reference) -> {ret} {{\n"));
    s.push_str("        let params = &self.params;\n        let gains = &self.gains;\n");
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("        let {}: f64 = {};\n", pr.names.intermediates[i], p.print(a.expr)));
    }
    if let Some(c) = &solve {
        for (i, a) in l.output_assignments().iter().enumerate() {
            s.push_str(&format!("        let {}: f64 = {};\n", pr.names.solve_inputs[i], p.print(a.expr)));
        }
        s.push_str(&crate::rust::solve_statements(c, "        "));
        s.push_str(&crate::rust::then_locals(l, &pr.names, &p, c.m, "        ", &|_| String::new()));
    }
    s.push_str(if solve.is_some() { "        Ok([\n" } else { "        [\n" });
    for a in torques(l) {
        s.push_str(&format!("            {},\n", p.print(a.expr)));
    }
    s.push_str(if solve.is_some() { "        ])\n    }\n}\n" } else { "        ]\n    }\n}\n" });
    Source { file_name: format!("{}_controller.rs", l.base_name()), function: "torque".into(), text: s }
}

fn joint_list(joints: &[Joint], f: impl Fn(&Joint) -> &String) -> String {
    if joints.is_empty() {
        return "no joint".into();
    }
    joints.iter().map(|j| f(j).as_str()).collect::<Vec<_>>().join(", ")
}

fn reference_doc(field: &str) -> &'static str {
    match field {
        "q" => "qd: the desired positions (QDj), by joint.",
        "qp" => "q̇d: the desired velocities (QPDj), by joint.",
        "qdp" => "q̈d: the desired accelerations (QDPDj), by joint.",
        "p" => "0Pnd: the desired position (PXD, PYD, PZD).",
        "s" => "0snd: the first column of the desired 0And (SXD, SYD, SZD).",
        "n" => "0nnd: its second column (NXD, NYD, NZD).",
        "a" => "0and: its third column (AXD, AYD, AZD).",
        "velocity" => "[0Vnd; 0ωnd]: the desired velocity (VXD VYD VZD WXD WYD WZD).",
        _ => "the desired acceleration (VPXD VPYD VPZD WPXD WPYD WPZD).",
    }
}

const C_EXTRA: &[&str] = &["c", "s", "r", "p", "g", "tau", "name", "value", "omega", "k", "robotc_sign", "unused_"];

/// The C header and source (`{robot}_{model}_controller.{h,c}`) of the control law `l`;
/// `function` is `{robot}_{model}_torque`.
///
/// # Panics
///
/// If the outputs of `l` are the results of a [solve](Listing::solve).
pub fn emit_c(l: &Listing<'_>) -> CCode {
    let access = |r: &Role, id: &str| match r.class {
        Class::Params => format!("p->{id}"),
        Class::State => format!("s->{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Reference => format!("r->{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Gains => format!("g->{}[{}]", r.field, r.index.unwrap_or(0)),
    };
    let pr = prepare(l, C_RESERVED, C_EXTRA, access);
    let p = Printer { lang: Lang::C, graph: l.graph, names: &pr.refs };
    let base = l.base_name();
    let (n, m) = (pr.layout.joints.len(), l.outputs.len());
    let upper = base.to_ascii_uppercase();
    let guard = format!("ROBOTC_{upper}_CONTROLLER_H");
    let nn = format!("{upper}_N");
    let (tp, tg, ts, tr, tc) = (
        format!("{base}_params"),
        format!("{base}_gains"),
        format!("{base}_state"),
        format!("{base}_reference"),
        format!("{base}_controller"),
    );
    let header_name = format!("{base}_controller.h");

    let mut h = String::from("/*\n");
    for line in describe(l, &|i| pr.refs[&l.inputs[i].symbol].clone(), &|i| format!("tau[{i}]")) {
        h.push_str(&format!(" * {}\n", line.replace("*/", "* /")));
    }
    h.push_str(&format!(
        " * Controller module: {base}_torque(&controller, &state, &reference, tau); nothing allocates.\n */\n"
    ));
    h.push_str(&format!("#ifndef {guard}\n#define {guard}\n\n{CPP_OPEN}"));
    h.push_str(&format!("/* The number of joints: the length of the arrays of {ts}. */\n#define {nn} {}\n", n.max(1)));
    h.push_str(&format!("/* The number of outputs of {base}_torque. */\n#define {upper}_TORQUES {}\n\n", m.max(1)));
    h.push_str(&limits::c_header(&base, &upper, &nn));
    h.push_str("/* The robot's parameters the law uses, named as in the spec. */\ntypedef struct {\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        h.push_str(&format!("    double {id}; /* {} */\n", value_note(pr.values[k])));
    }
    if pr.param_ids.is_empty() {
        h.push_str("    double unused_; /* the law has no parameter (C forbids empty structs) */\n");
    }
    h.push_str(&format!("}} {tp};\n\n"));
    h.push_str("/* The gains of the law. */\ntypedef struct {\n");
    for (field, len) in &pr.layout.gains {
        h.push_str(&format!("    double {field}[{len}];\n"));
    }
    if pr.layout.gains.is_empty() {
        h.push_str("    double unused_; /* the law has no gain */\n");
    }
    h.push_str(&format!("}} {tg};\n\n"));
    h.push_str(&format!(
        "/* The measured state: q ({}) and their velocities, by joint. */\ntypedef struct {{\n    double q[{nn}];\n    double qp[{nn}];\n}} {ts};\n\n",
        joint_list(&pr.layout.joints, |j| &j.q)
    ));
    h.push_str("/* The desired trajectory at one instant. */\ntypedef struct {\n");
    for (field, len) in &pr.layout.reference {
        h.push_str(&format!("    double {field}[{len}]; /* {} */\n", reference_doc(field)));
    }
    if pr.layout.reference.is_empty() {
        h.push_str("    double unused_; /* the law has no reference */\n");
    }
    h.push_str(&format!("}} {tr};\n\n"));
    h.push_str(&format!("/* The controller: the robot's parameters and the gains. */\ntypedef struct {{\n    {tp} params;\n    {tg} gains;\n}} {tc};\n\n"));
    h.push_str(&format!(
        "/* Sets every parameter to the value the spec declares (0 for the others). */\nvoid {tp}_default({tp} *p);\n\n"
    ));
    h.push_str(&format!(
        "/* Sets the parameter `name` (its name in the spec): 0, or 1 when the law does not use it. */\nint {tp}_set({tp} *p, const char *name, double value);\n\n"
    ));
    let has = |f: &str| pr.layout.gains.iter().find(|(x, _)| x == f).map(|(_, len)| *len);
    let damped = match (has("kp"), has("kd")) {
        (Some(a), Some(b)) if a == b => Some(a),
        _ => None,
    };
    if let Some(len) = damped {
        h.push_str(&format!(
            "/* Critically damped gains for the natural frequencies omega (rad/s): Kp = omega^2, Kd = 2 omega. */\nvoid {tg}_critically_damped({tg} *g, const double omega[{len}]);\n\n"
        ));
    }
    let solve = solve_code(l, &pr.names, "1.0", "0.0");
    let ret = if solve.is_some() { "int" } else { "void" };
    let torque_sig =
        format!("{ret} {base}_torque(const {tc} *c, const {ts} *s, const {tr} *r, double tau[{}])", m.max(1));
    let status = if solve.is_some() {
        " Returns 0, or 1 when the matrix of\n   the law's linear solve is singular: tau is then NaN."
    } else {
        ""
    };
    h.push_str(&format!(
        "/* The outputs of the law (in the order of the list above) at s for r.{status} */\n{torque_sig};\n\n"
    ));
    h.push_str(&format!("{CPP_CLOSE}#endif /* {guard} */\n"));

    let mut src = format!(
        "/* Model {} of robot {} as a controller, generated by robotc (do not edit). See {header_name}. */\n",
        l.model, l.robot
    );
    src.push_str(&format!("#include <math.h>\n#include <string.h>\n#include \"{header_name}\"\n\n"));
    src.push_str(&limits::c_source(&base, &upper, &nn, &pr.layout.joints));
    if l.uses_sign() {
        src.push_str(SIGN);
    }
    src.push_str(&format!("void {tp}_default({tp} *p)\n{{\n"));
    for (k, id) in pr.param_ids.iter().enumerate() {
        src.push_str(&format!("    p->{id} = {};\n", literal(pr.values[k])));
    }
    if pr.param_ids.is_empty() {
        src.push_str("    p->unused_ = 0.0;\n");
    }
    src.push_str("}\n\n");
    src.push_str(&format!("int {tp}_set({tp} *p, const char *name, double value)\n{{\n"));
    for (k, id) in pr.param_ids.iter().enumerate() {
        let name = &l.inputs[pr.layout.params[k]].name;
        src.push_str(&format!(
            "    if (strcmp(name, {name:?}) == 0) {{\n        p->{id} = value;\n        return 0;\n    }}\n"
        ));
    }
    if pr.param_ids.is_empty() {
        src.push_str("    (void)p;\n    (void)name;\n    (void)value;\n");
    }
    src.push_str("    return 1;\n}\n\n");
    if let Some(len) = damped {
        src.push_str(&format!("void {tg}_critically_damped({tg} *g, const double omega[{len}])\n{{\n"));
        src.push_str(&format!(
            "    int k;\n    for (k = 0; k < {len}; k++) {{\n        g->kp[k] = omega[k] * omega[k];\n        g->kd[k] = 2.0 * omega[k];\n    }}\n}}\n\n"
        ));
    }
    if let Some(c) = &solve {
        src.push_str(&crate::c::solve_routine(c.method));
    }
    src.push_str(&format!("{torque_sig}\n{{\n"));
    src.push_str(&format!("    const {tp} *p = &c->params;\n    const {tg} *g = &c->gains;\n"));
    src.push_str("    (void)p;\n    (void)g;\n    (void)s;\n    (void)r;\n");
    if m == 0 {
        src.push_str("    (void)tau;\n");
    }
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        src.push_str(&format!("    const double {} = {};\n", pr.names.intermediates[i], p.print(a.expr)));
    }
    if let Some(c) = &solve {
        for (i, a) in l.output_assignments().iter().enumerate() {
            src.push_str(&format!("    const double {} = {};\n", pr.names.solve_inputs[i], p.print(a.expr)));
        }
        src.push_str(&crate::c::solve_statements(c));
        src.push_str(&crate::c::then_locals(l, &pr.names, &p, &|_| String::new()));
    }
    for (k, a) in torques(l).iter().enumerate() {
        src.push_str(&format!("    tau[{k}] = {};\n", p.print(a.expr)));
    }
    if solve.is_some() {
        src.push_str("    return robotc_status;\n");
    }
    src.push_str("}\n");
    CCode {
        header_name,
        header: h,
        source_name: format!("{base}_controller.c"),
        source: src,
        function: format!("{base}_torque"),
    }
}

const PYTHON_EXTRA: &[&str] = &[
    "self",
    "state",
    "reference",
    "params",
    "gains",
    "Params",
    "Gains",
    "State",
    "Reference",
    "Controller",
    "N",
    "TORQUES",
    "Limits",
    "LIMITS",
    "NAMES",
    "get",
    "set",
    "torque",
    "dataclass",
    "field",
    "float",
    "list",
    "_FIELDS",
];

/// The Python module (`{robot}_{model}_controller.py`) of the control law `l`, on `math`:
/// dataclasses `Params` (the spec's values as defaults), `Gains`, `State`, `Reference` and
/// `Controller(params, gains)` with `torque(state, reference)`, a list of floats; `function` is
/// `torque`.
///
/// # Panics
///
/// If the outputs of `l` are the results of a [solve](Listing::solve).
pub fn emit_python(l: &Listing<'_>) -> Source {
    let access = |r: &Role, id: &str| match r.class {
        Class::Params => format!("params.{id}"),
        Class::State => format!("state.{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Reference => format!("reference.{}[{}]", r.field, r.index.unwrap_or(0)),
        Class::Gains => format!("gains.{}[{}]", r.field, r.index.unwrap_or(0)),
    };
    let pr = prepare(l, PYTHON_RESERVED, PYTHON_EXTRA, access);
    let p = Printer { lang: Lang::Python, graph: l.graph, names: &pr.refs };
    let n = pr.layout.joints.len();
    let tuple = |v: &[&str]| {
        let mut q: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        if q.len() == 1 {
            q.push(String::new());
        }
        format!("({})", q.join(", "))
    };
    let zeros = |len: usize| format!("field(default_factory=lambda: [0.0] * {len})");

    let mut s = String::from("\"\"\"\n");
    for line in describe(l, &|i| pr.refs[&l.inputs[i].symbol].clone(), &|i| format!("torque[{i}]")) {
        s.push_str(&format!("{}\n", line.replace('\\', "/").replace("\"\"\"", "'''")));
    }
    s.push_str("Controller module: Controller(params, gains).torque(state, reference), a list of floats.\n\"\"\"\n\n");
    s.push_str("import math\nfrom dataclasses import dataclass, field\n\n");
    s.push_str(&format!("# The number of joints: the length of the joint lists of State.\nN = {n}\n"));
    let outputs: Vec<&str> = l.outputs.iter().map(String::as_str).collect();
    s.push_str(&format!("# The outputs of Controller.torque, in order.\nTORQUES = {}\n", tuple(&outputs)));
    s.push_str(&limits::python(&pr.layout.joints));

    // Params
    let param_names: Vec<&str> = pr.layout.params.iter().map(|&i| l.inputs[i].name.as_str()).collect();
    s.push_str("\n\n@dataclass\nclass Params:\n");
    s.push_str(
        "    \"\"\"The robot's parameters the law uses (geometry, gravity, dynamic table), named as in the spec.\n\n",
    );
    s.push_str("    The defaults are the values the spec declares, 0.0 for the others.\n    \"\"\"\n\n");
    for (k, id) in pr.param_ids.iter().enumerate() {
        s.push_str(&format!(
            "    {id}: float = {}  # {} ({})\n",
            literal(pr.values[k]),
            param_names[k],
            value_note(pr.values[k])
        ));
    }
    s.push_str("\n    # The parameters' names in the spec, in the order of the fields.\n");
    s.push_str(&format!("    NAMES = {}\n", tuple(&param_names)));
    let fields: Vec<String> =
        param_names.iter().zip(&pr.param_ids).map(|(name, id)| format!("{name:?}: {id:?}")).collect();
    s.push_str(&format!("    _FIELDS = {{{}}}\n", fields.join(", ")));
    s.push_str("\n    def get(self, name):\n        \"\"\"The parameter `name` (its name in the spec), None if the law does not use it.\"\"\"\n");
    s.push_str("        f = Params._FIELDS.get(name)\n        return None if f is None else getattr(self, f)\n");
    s.push_str("\n    def set(self, name, value):\n        \"\"\"Sets the parameter `name`; False (and nothing set) if the law does not use it.\"\"\"\n");
    s.push_str("        f = Params._FIELDS.get(name)\n        if f is None:\n            return False\n");
    s.push_str("        setattr(self, f, float(value))\n        return True\n");

    // Gains
    let over = if pr.layout.gains.iter().any(|(_, len)| *len == 6) && l.inputs.iter().any(|i| i.name.starts_with("KPX"))
    {
        "over the rows of X (vx, vy, vz, wx, wy, wz)"
    } else {
        "by joint"
    };
    s.push_str(&format!("\n\n@dataclass\nclass Gains:\n    \"\"\"The gains of the law, {over}.\"\"\"\n"));
    for (field, len) in &pr.layout.gains {
        let doc = if field == "kp" { "proportional gains Kp" } else { "derivative gains Kd" };
        s.push_str(&format!("\n    {field}: list[float] = {}  # the {doc}\n", zeros(*len)));
    }
    let has = |f: &str| pr.layout.gains.iter().find(|(x, _)| x == f).map(|(_, len)| *len);
    if let (Some(a), Some(b)) = (has("kp"), has("kd"))
        && a == b
    {
        s.push_str("\n    @staticmethod\n    def critically_damped(omega):\n");
        s.push_str(&format!(
            "        \"\"\"Critically damped gains for the {a} natural frequencies `omega` (rad/s): Kp = w^2, Kd = 2w.\"\"\"\n"
        ));
        s.push_str("        return Gains(kp=[w * w for w in omega], kd=[2.0 * w for w in omega])\n");
    }

    // State, Reference
    s.push_str("\n\n@dataclass\nclass State:\n    \"\"\"The measured state: joint positions q and velocities qp, by joint.\"\"\"\n\n");
    s.push_str(&format!("    q: list[float] = {}  # {}\n", zeros(n), joint_list(&pr.layout.joints, |j| &j.q)));
    s.push_str(&format!("    qp: list[float] = {}  # {}\n", zeros(n), joint_list(&pr.layout.joints, |j| &j.qp)));
    s.push_str("\n\n@dataclass\nclass Reference:\n    \"\"\"The desired trajectory at one instant.\"\"\"\n");
    for (field, len) in &pr.layout.reference {
        s.push_str(&format!("\n    {field}: list[float] = {}  # {}\n", zeros(*len), reference_doc(field)));
    }

    if l.uses_sign() {
        s.push_str("\n\ndef _sign(x):\n    \"\"\"1, -1, or 0 for +-0 (NaN stays NaN).\"\"\"\n");
        s.push_str("    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else x * 0.0)\n");
    }
    let solve = solve_code(l, &pr.names, "1.0", "0.0");
    if let Some(c) = &solve {
        s.push_str(&crate::python::solve_routine(c.method));
    }

    // Controller
    s.push_str("\n\n@dataclass\nclass Controller:\n");
    s.push_str(&format!(
        "    \"\"\"Model {} of robot {} as a controller: the robot's parameters and the gains.\"\"\"\n\n",
        l.model, l.robot
    ));
    s.push_str("    params: Params = field(default_factory=Params)\n    gains: Gains = field(default_factory=Gains)\n");
    s.push_str("\n    def torque(self, state, reference):\n");
    let raises = if solve.is_some() {
        "\n\n        Raises ZeroDivisionError when the matrix of the law's linear solve is singular.\n        "
    } else {
        ""
    };
    s.push_str(&format!(
        "        \"\"\"The outputs of the law (the torques, in the order of TORQUES) at `state` for `reference`.{raises}\"\"\"\n"
    ));
    s.push_str("        params = self.params\n        gains = self.gains\n");
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("        {} = {}\n", pr.names.intermediates[i], p.print(a.expr)));
    }
    if let Some(c) = &solve {
        for (i, a) in l.output_assignments().iter().enumerate() {
            s.push_str(&format!("        {} = {}\n", pr.names.solve_inputs[i], p.print(a.expr)));
        }
        s.push_str(&crate::python::solve_statement(c, "        "));
        for (k, id) in pr.names.bound_results() {
            s.push_str(&format!("        {id} = _x[{}][{}]\n", k / c.m, k % c.m));
        }
        for (id, a) in pr.names.after.iter().zip(l.then_intermediate_assignments()) {
            s.push_str(&format!("        {id} = {}\n", p.print(a.expr)));
        }
    }
    s.push_str("        return [\n");
    for a in torques(l) {
        s.push_str(&format!("            {},\n", p.print(a.expr)));
    }
    s.push_str("        ]\n");
    Source { file_name: format!("{}_controller.py", l.base_name()), function: "torque".into(), text: s }
}
