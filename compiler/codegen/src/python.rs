//! Python: a module with `INPUTS`, `OUTPUTS` (name tuples) and one function taking the inputs
//! as positional arguments (in `INPUTS` order) and returning the outputs as a tuple.
//!
//! [`emit`] uses `math` (floats only). [`emit_numpy`] uses `numpy` functions (`np.sin`,
//! `np.arctan2`, `np.sign`, …) and element-wise operators, so the inputs may be arrays of one
//! broadcastable shape; an output that depends on no input is returned as a Python float.
//! `sqrt` of a negative number raises `ValueError` with `math` and gives NaN with numpy.

use crate::expr::{Lang, Printer};
use crate::names::{Namer, Names, PYTHON_RESERVED, sanitize};
use crate::{Listing, Source, describe};

/// The `math` module (`{robot}_{model}.py`).
pub fn emit(l: &Listing<'_>) -> Source {
    module(l, Lang::Python)
}

/// The `numpy` module (`{robot}_{model}_np.py`).
pub fn emit_numpy(l: &Listing<'_>) -> Source {
    module(l, Lang::Numpy)
}

fn module(l: &Listing<'_>, lang: Lang) -> Source {
    let function = sanitize(&l.model).to_ascii_lowercase();
    let mut reserved: Vec<&str> = PYTHON_RESERVED.to_vec();
    reserved.push(&function);
    let mut namer = Namer::new(&reserved, false);
    let names = Names::new(l, &mut namer);
    let p = Printer { lang, graph: l.graph, names: &names.symbols };

    let mut s = String::from("\"\"\"\n");
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("{}\n", line.replace('\\', "/").replace("\"\"\"", "'''")));
    }
    s.push_str("\"\"\"\n\n");
    s.push_str(if lang == Lang::Numpy { "import numpy as np\n" } else { "import math\n" });
    let quoted = |v: Vec<&str>| {
        let mut q: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
        if q.len() == 1 {
            q.push(String::new());
        }
        q.join(", ")
    };
    s.push_str(&format!("\nINPUTS = ({})\n", quoted(l.inputs.iter().map(|i| i.name.as_str()).collect())));
    s.push_str(&format!("OUTPUTS = ({})\n", quoted(l.outputs.iter().map(String::as_str).collect())));
    if lang == Lang::Python && l.uses_sign() {
        s.push_str("\n\ndef _sign(x):\n    \"\"\"1, -1, or 0 for +-0 (NaN stays NaN).\"\"\"\n");
        s.push_str("    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else x * 0.0)\n");
    }
    s.push_str(&format!("\n\ndef {function}({}):\n", names.inputs.join(", ")));
    s.push_str(&format!("    \"\"\"Model {} of robot {}: returns {}.\"\"\"\n", l.model, l.robot, "OUTPUTS"));
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&format!("    {} = {}\n", names.intermediates[i], p.print(a.expr)));
    }
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&format!("    {} = {}\n", names.outputs[i], p.print(a.expr)));
    }
    let mut outs = names.outputs.clone();
    if outs.len() == 1 {
        outs.push(String::new());
    }
    s.push_str(&format!("    return ({})\n", outs.join(", ")));
    let suffix = if lang == Lang::Numpy { "_np" } else { "" };
    Source { file_name: format!("{}{suffix}.py", l.base_name()), function, text: s }
}
