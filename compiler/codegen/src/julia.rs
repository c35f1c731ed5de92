//! Julia: one function taking the inputs as positional arguments and returning the outputs as
//! a `NamedTuple` (`(T11 = ..., T21 = ...)`). Scalars; broadcast with `f.(xs...)` for arrays.
//! Note that Julia's `sqrt` of a negative `Float64` throws a `DomainError` (C gives NaN).

use crate::expr::{Lang, Printer};
use crate::names::{JULIA_RESERVED, Namer, Names};
use crate::{Listing, Source, describe};

/// The function (`{robot}_{model}.jl`).
pub fn emit(l: &Listing<'_>) -> Source {
    let function = l.base_name();
    let mut reserved: Vec<&str> = JULIA_RESERVED.to_vec();
    reserved.push(&function);
    let mut namer = Namer::new(&reserved, false);
    let names = Names::new(l, &mut namer);
    let p = Printer { lang: Lang::Julia, graph: l.graph, names: &names.symbols };
    let mut s = String::from("\"\"\"\n");
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("{}\n", line.replace('\\', "\\\\").replace('$', "\\$").replace("\"\"\"", "'''")));
    }
    s.push_str("\"\"\"\n");
    s.push_str(&format!("function {function}({})\n", names.inputs.join(", ")));
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("    {} = {}\n", names.intermediates[i], p.print(a.expr)));
    }
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&format!("    {} = {}\n", names.outputs[i], p.print(a.expr)));
    }
    let fields: Vec<String> = names.outputs.iter().map(|o| format!("{o} = {o}")).collect();
    let tuple = if fields.len() == 1 { format!("({},)", fields[0]) } else { format!("({})", fields.join(", ")) };
    s.push_str(&format!("    return {tuple}\nend\n"));
    Source { file_name: format!("{function}.jl"), function, text: s }
}
