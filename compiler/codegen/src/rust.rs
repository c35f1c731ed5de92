//! Rust: a module file with `Inputs` and `Outputs` structs (`Copy`, one `f64` field per input
//! and output), `INPUT_NAMES`/`OUTPUT_NAMES`, a function `model(&Inputs) -> Outputs` (named
//! after the model) and an array wrapper `{model}_array(&[f64; N]) -> [f64; M]`.
//!
//! No allocation, no `unsafe`. Functions are called as `f64::sin(x)`, `f64::powi(x, k)`, which
//! need `std`; a `no_std` user substitutes `libm` (e.g. `use libm::Libm; type F = Libm<f64>`)
//! or edits the calls. The file starts with `#![allow(...)]` for the naming and style lints
//! that SYMORO+ names trigger, and for dead code (a user may call one entry point only), so it is an ordinary module file (`#[path] mod x;` or
//! `mod x;`) or a crate root, warning-free with `-D warnings`; it cannot be `include!`d
//! (inner attributes).

use crate::expr::{Lang, Printer};
use crate::names::{Namer, Names, RUST_RESERVED, sanitize};
use crate::{Listing, Source, describe};

/// The module (`{robot}_{model}.rs`); `function` is the struct function (`{function}_array`
/// is the array one).
pub fn emit(l: &Listing<'_>) -> Source {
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
    let p = Printer { lang: Lang::Rust, graph: l.graph, names: &refs };
    let (n, m) = (l.inputs.len(), l.outputs.len());

    let mut s = String::new();
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("//! {line}\n"));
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
