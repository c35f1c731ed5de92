//! MATLAB / Octave: a function file `{robot}_{model}.m` with one output variable per model
//! output and one argument per input (in the order of the help text). Operators are
//! element-wise (`.*`, `./`, `.^`), so the inputs may be arrays of one size; `.*` and `./` are
//! written with spaces around them so that a literal before them (`2.0 .* x`) cannot be read as
//! `2.` followed by a matrix operator.

use crate::expr::{Lang, Printer};
use crate::names::{MATLAB_RESERVED, Namer, Names};
use crate::{Listing, Source, describe};

/// The function file (`{robot}_{model}.m`).
pub fn emit(l: &Listing<'_>) -> Source {
    let function = l.base_name();
    let mut reserved: Vec<&str> = MATLAB_RESERVED.to_vec();
    reserved.push(&function);
    let mut namer = Namer::new(&reserved, false);
    let names = Names::new(l, &mut namer);
    let p = Printer { lang: Lang::Matlab, graph: l.graph, names: &names.symbols };
    let mut s = format!("function [{}] = {function}({})\n", names.outputs.join(", "), names.inputs.join(", "));
    s.push_str(&format!("%{}  Model {} of robot {}.\n", function.to_ascii_uppercase(), l.model, l.robot));
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("%   {line}\n"));
    }
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("  {} = {};\n", names.intermediates[i], p.print(a.expr)));
    }
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&format!("  {} = {};\n", names.outputs[i], p.print(a.expr)));
    }
    s.push_str("end\n");
    Source { file_name: format!("{function}.m"), function, text: s }
}
