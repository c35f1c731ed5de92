//! Rust: a module file with `Inputs` and `Outputs` structs (`Copy`, one `f64` field per input
//! and output), `INPUT_NAMES`/`OUTPUT_NAMES`, a function `model(&Inputs) -> Outputs` (named
//! after the model) and an array wrapper `{model}_array(&[f64; N]) -> [f64; M]`.
//!
//! No allocation, no `unsafe`. Two variants, chosen by [`RustMath`]:
//!
//! - [`emit`] ([`RustMath::Std`]): functions are called as `f64::sin(x)`, `f64::powi(x, k)`,
//!   which need `std`.
//! - [`emit_with`]`(l, `[`RustMath::Libm`]`)`: for a `#![no_std]` crate that depends on the
//!   [`libm`](https://crates.io/crates/libm) crate (`libm = "0.2"`). Every call goes through it
//!   (`libm::sin`, `libm::cos`, `libm::sqrt`, `libm::atan2`); integer powers follow the C
//!   emitter: `x^2`, `x^3` of a plain variable are `(x*x)`, `(x*x*x)`, other powers
//!   `libm::pow(x, k.0)` (accurate to about 1 ulp, so it agrees with `f64::powi` and the
//!   evaluator far inside the 1e-12 the emitters are tested to). The file has no
//!   `std::`/`alloc` path, and its `//!` header says that it is this variant and needs `libm`.
//!
//! The file starts with `#![allow(...)]` for the naming and style lints
//! that SYMORO+ names trigger, and for dead code (a user may call one entry point only), so it is an ordinary module file (`#[path] mod x;` or
//! `mod x;`) or a crate root, warning-free with `-D warnings`; it cannot be `include!`d
//! (inner attributes).

use crate::expr::{Lang, Printer};
use crate::names::{Namer, Names, RUST_RESERVED, sanitize};
use crate::{Listing, Source, describe};

/// Which functions the emitted Rust module calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RustMath {
    /// `f64::sin(x)`, `f64::powi(x, k)`, …: inherent `f64` methods, which need `std`.
    #[default]
    Std,
    /// `libm::sin(x)`, `libm::pow(x, k.0)`, …: the module compiles in a `#![no_std]` crate
    /// that depends on the `libm` crate (`libm = "0.2"` in its `Cargo.toml`).
    Libm,
}

/// The module (`{robot}_{model}.rs`) calling `std`'s `f64` methods: `emit_with(l, RustMath::Std)`.
/// `function` is the struct function (`{function}_array` is the array one).
pub fn emit(l: &Listing<'_>) -> Source {
    emit_with(l, RustMath::Std)
}

/// The module (`{robot}_{model}.rs`) with the functions of `math`; `function` is the struct
/// function (`{function}_array` is the array one). Only the function calls, the
/// integer powers and, for [`RustMath::Libm`], a few `//!` header lines differ between the variants.
pub fn emit_with(l: &Listing<'_>, math: RustMath) -> Source {
    let function = sanitize(&l.model).to_ascii_lowercase();
    let mut reserved: Vec<&str> = RUST_RESERVED.to_vec();
    let array_fn = format!("{function}_array");
    reserved.push(&function);
    reserved.push(&array_fn);
    let mut namer = Namer::new(&reserved, false);
    let names = Names::new(l, &mut namer);
    let mut refs = names.symbols.clone();
    for (i, inp) in l.inputs.iter().enumerate() {
        refs.insert(inp.symbol, format!("inp.{}", names.inputs[i]));
    }
    let lang = match math {
        RustMath::Std => Lang::Rust,
        RustMath::Libm => Lang::RustLibm,
    };
    let p = Printer { lang, graph: l.graph, names: &refs };
    let (n, m) = (l.inputs.len(), l.outputs.len());

    let mut s = String::new();
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("//! {line}\n"));
    }
    if math == RustMath::Libm {
        s.push_str("//! Variant: no_std. Functions are `libm::` calls and nothing needs std or alloc, so this\n");
        s.push_str("//! module compiles in a `#![no_std]` crate; it needs `libm = \"0.2\"` in that crate's\n");
        s.push_str("//! Cargo.toml `[dependencies]`.\n");
    }
    s.push_str("\n#![allow(dead_code, non_snake_case, non_upper_case_globals, unused_parens, clippy::all, clippy::pedantic)]\n\n");
    s.push_str("/// The inputs, in the order of the list above.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Inputs {\n");
    for (i, id) in names.inputs.iter().enumerate() {
        s.push_str(&format!("    /// [{i}] {}\n    pub {id}: f64,\n", l.inputs[i].name));
    }
    s.push_str("}\n\n/// The outputs, in the order of the list above.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Outputs {\n");
    for (i, id) in names.outputs.iter().enumerate() {
        s.push_str(&format!("    /// [{i}] {}\n    pub {id}: f64,\n", l.outputs[i]));
    }
    s.push_str("}\n\n");
    let quoted = |v: Vec<&str>| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
    s.push_str(&format!(
        "/// The input names.\npub const INPUT_NAMES: [&str; {n}] = [{}];\n\n",
        quoted(l.inputs.iter().map(|i| i.name.as_str()).collect())
    ));
    s.push_str(&format!(
        "/// The output names.\npub const OUTPUT_NAMES: [&str; {m}] = [{}];\n\n",
        quoted(l.outputs.iter().map(String::as_str).collect())
    ));
    if l.uses_sign() {
        s.push_str("/// sign(x): 1, -1, or 0 for ±0 (NaN stays NaN).\nfn sign(x: f64) -> f64 {\n");
        s.push_str("    if x > 0.0 {\n        1.0\n    } else if x < 0.0 {\n        -1.0\n    } else {\n        x * 0.0\n    }\n}\n\n");
    }
    s.push_str(&format!("/// Model {} of robot {}.\n", l.model, l.robot));
    let inp = if n == 0 { "_inp" } else { "inp" };
    s.push_str(&format!("pub fn {function}({inp}: &Inputs) -> Outputs {{\n"));
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("    let {}: f64 = {};\n", names.intermediates[i], p.print(a.expr)));
    }
    s.push_str("    Outputs {\n");
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&format!("        {}: {},\n", names.outputs[i], p.print(a.expr)));
    }
    s.push_str("    }\n}\n\n");
    s.push_str(&format!("/// [`{function}`] on arrays, in the order of [`INPUT_NAMES`] and [`OUTPUT_NAMES`].\n"));
    s.push_str(&format!("pub fn {array_fn}({inp}: &[f64; {n}]) -> [f64; {m}] {{\n"));
    let fields: Vec<String> = names.inputs.iter().enumerate().map(|(i, id)| format!("{id}: inp[{i}]")).collect();
    s.push_str(&format!("    let o = {function}(&Inputs {{ {} }});\n", fields.join(", ")));
    let outs: Vec<String> = names.outputs.iter().map(|id| format!("o.{id}")).collect();
    if m == 0 {
        s.push_str("    let _ = o;\n");
    }
    s.push_str(&format!("    [{}]\n}}\n", outs.join(", ")));
    Source { file_name: format!("{}.rs", l.base_name()), function, text: s }
}
