//! The defaults of a model's inputs: the numeric values the spec gives its parameters
//! (`param D3 = 0.45 m`), carried by the graph's symbols and read once, into
//! [`Input::value`](crate::Input::value). Every emitter that offers defaults (the plain
//! models' C, Rust, Python, Julia and JSON; the controller modules' `Params`) takes them from
//! there and prints them with [`literal`].

use robotc_symbolic::SymbolKind;

use crate::Input;

/// A default as a literal of C, Rust, Python and Julia: `0.45`, `-9.81`, `1e-5`, `2.0` (the
/// shortest text that reads back as the same `f64`).
pub(crate) fn literal(x: f64) -> String {
    format!("{x:?}")
}

/// Whether the input is a joint quantity (a variable, velocity or acceleration): the state the
/// caller gives, which has no default.
pub(crate) fn is_state(inp: &Input) -> bool {
    matches!(inp.kind, SymbolKind::JOINT_VAR | SymbolKind::VELOCITY | SymbolKind::ACCELERATION)
}

/// What the comment block says of an input's default: `, default 0.45`; for an input that is
/// not a joint quantity and has no value, `, no value in the spec: no default`; nothing for a
/// joint quantity.
pub(crate) fn note(inp: &Input) -> String {
    match inp.value {
        Some(x) => format!(", default {}", literal(x)),
        None if is_state(inp) => String::new(),
        None => ", no value in the spec: no default".into(),
    }
}

/// The arguments of a function in a language with default arguments (Python, Julia): the
/// identifiers `ids` of `inputs`, the trailing ones that all have a default written `id=value`
/// (the caller may leave them out; an earlier input with a default must be passed).
pub(crate) fn arguments(inputs: &[Input], ids: &[String]) -> Vec<String> {
    let trailing = inputs.iter().rposition(|i| i.value.is_none()).map_or(0, |k| k + 1);
    ids.iter()
        .zip(inputs)
        .enumerate()
        .map(|(k, (id, inp))| match inp.value {
            Some(x) if k >= trailing => format!("{id}={}", literal(x)),
            _ => id.clone(),
        })
        .collect()
}

/// The inputs that have a default, `(position, value)`, in input order.
pub(crate) fn with_values(inputs: &[Input]) -> Vec<(usize, f64)> {
    inputs.iter().enumerate().filter_map(|(k, i)| i.value.map(|x| (k, x))).collect()
}
