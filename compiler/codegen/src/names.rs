//! Identifiers: sanitising names and keeping them distinct from keywords and each other.

use std::collections::{HashMap, HashSet};

use robotc_symbolic::{LinearSolve, Rhs, SymbolId};

use crate::Listing;

/// `[A-Za-z0-9_]` only, not starting with a digit or `_` (Fortran forbids a leading `_`).
pub(crate) fn sanitize(raw: &str) -> String {
    let mut s: String = raw.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if s.is_empty() || !s.starts_with(|c: char| c.is_ascii_alphabetic()) {
        s.insert(0, 'v');
    }
    s
}

/// The identifiers of one generated unit.
pub(crate) struct Namer {
    case_insensitive: bool,
    taken: HashSet<String>,
}

impl Namer {
    pub(crate) fn new(reserved: &[&str], case_insensitive: bool) -> Namer {
        let mut n = Namer { case_insensitive, taken: HashSet::new() };
        for r in reserved {
            let k = n.key(r);
            n.taken.insert(k);
        }
        n
    }

    fn key(&self, s: &str) -> String {
        if self.case_insensitive { s.to_ascii_lowercase() } else { s.to_owned() }
    }

    /// Marks the identifiers the solve helpers and arrays of the emitters use as taken.
    pub(crate) fn reserve_solve(&mut self) {
        for r in SOLVE_RESERVED {
            let k = self.key(r);
            self.taken.insert(k);
        }
    }

    /// A fresh identifier for `raw`.
    pub(crate) fn fresh(&mut self, raw: &str) -> String {
        let base = sanitize(raw);
        let mut name = base.clone();
        let mut i = 1;
        while self.taken.contains(&self.key(&name)) {
            name = format!("{base}_{i}");
            i += 1;
        }
        let k = self.key(&name);
        self.taken.insert(k);
        name
    }
}

/// The identifiers of a listing's inputs, intermediates and outputs in one language.
pub(crate) struct Names {
    /// By input position.
    pub inputs: Vec<String>,
    /// By intermediate position.
    pub intermediates: Vec<String>,
    /// By output position (with a solve: the entries of X).
    pub outputs: Vec<String>,
    /// With a solve, the assignments after the intermediates (the solve's inputs), by
    /// position; empty otherwise.
    pub solve_inputs: Vec<String>,
    /// With a solve, the identifier each entry of X (row-major) is bound to after it: the
    /// outputs, or for a solve in the middle, the locals of the entries the assignments after
    /// it read (`None`: not read); empty without a solve.
    pub x: Vec<Option<String>>,
    /// The intermediates after a solve in the middle, by position; empty otherwise.
    pub after: Vec<String>,
    /// Symbol → identifier (inputs and intermediates).
    pub symbols: HashMap<SymbolId, String>,
    /// Assignment name → identifier (intermediates and solve inputs).
    pub assigned: HashMap<String, String>,
}

/// The names of the solve epilogue (helpers, arrays, the status and error type).
const SOLVE_RESERVED: &[&str] = &[
    "robotc_a",
    "robotc_b",
    "robotc_x",
    "robotc_r",
    "robotc_p",
    "robotc_info",
    "robotc_status",
    "robotc_lu_solve",
    "robotc_cholesky_solve",
    "robotc_abs",
    "SolveError",
    "info",
    "LinearAlgebra",
];

impl Names {
    pub(crate) fn new(l: &Listing<'_>, namer: &mut Namer) -> Names {
        if l.solve.is_some() {
            namer.reserve_solve();
        }
        let mut symbols = HashMap::new();
        let inputs: Vec<String> = l
            .inputs
            .iter()
            .map(|i| {
                let n = namer.fresh(&i.name);
                symbols.insert(i.symbol, n.clone());
                n
            })
            .collect();
        let intermediates: Vec<String> = l
            .intermediate_assignments()
            .iter()
            .map(|a| {
                let n = namer.fresh(&a.name);
                if let Some(s) = a.symbol {
                    symbols.insert(s, n.clone());
                }
                n
            })
            .collect();
        let (solve_inputs, outputs): (Vec<String>, Vec<String>) = match &l.solve {
            None => (Vec::new(), l.output_assignments().iter().map(|a| namer.fresh(&a.name)).collect()),
            Some(s) if s.then.is_some() => {
                (l.output_assignments().iter().map(|a| namer.fresh(&a.name)).collect(), vec![])
            }
            Some(_) => (
                l.output_assignments().iter().map(|a| namer.fresh(&a.name)).collect(),
                l.outputs.iter().map(|o| namer.fresh(o)).collect(),
            ),
        };
        let (mut x, mut after, mut outputs) = (Vec::new(), Vec::new(), outputs);
        match &l.solve {
            Some(s) if s.then.is_some() => {
                let tail: Vec<_> =
                    l.then_intermediate_assignments().iter().chain(l.then_output_assignments()).cloned().collect();
                let read = crate::symbols_read(l.graph, &tail);
                for name in s.results() {
                    let sym = l.graph.symbol_by_name(&name).filter(|sym| read.contains(sym));
                    x.push(sym.map(|sym| {
                        let id = namer.fresh(&name);
                        symbols.insert(sym, id.clone());
                        id
                    }));
                }
                for a in l.then_intermediate_assignments() {
                    let id = namer.fresh(&a.name);
                    if let Some(sym) = a.symbol {
                        symbols.insert(sym, id.clone());
                    }
                    after.push(id);
                }
                outputs = l.then_output_assignments().iter().map(|a| namer.fresh(&a.name)).collect();
            }
            Some(_) => x = outputs.iter().cloned().map(Some).collect(),
            None => {}
        }
        let mut assigned = HashMap::new();
        for (a, id) in l.intermediate_assignments().iter().zip(&intermediates) {
            assigned.insert(a.name.clone(), id.clone());
        }
        for (a, id) in l.output_assignments().iter().zip(&solve_inputs) {
            assigned.insert(a.name.clone(), id.clone());
        }
        Names { inputs, intermediates, outputs, solve_inputs, x, after, symbols, assigned }
    }

    /// The entries of X bound after the solve: (row-major position, identifier).
    pub(crate) fn bound_results(&self) -> impl Iterator<Item = (usize, &String)> {
        self.x.iter().enumerate().filter_map(|(k, id)| Some((k, id.as_ref()?)))
    }

    /// The identifiers of the solve's A (row-major rows).
    pub(crate) fn solve_a(&self, s: &LinearSolve) -> Vec<Vec<String>> {
        s.a.iter().map(|r| r.iter().map(|n| self.assigned[n].clone()).collect()).collect()
    }

    /// The identifiers of the solve's B (`None`: identity).
    pub(crate) fn solve_b(&self, s: &LinearSolve) -> Option<Vec<Vec<String>>> {
        match &s.b {
            Rhs::Identity => None,
            Rhs::Matrix(b) => Some(b.iter().map(|r| r.iter().map(|n| self.assigned[n].clone()).collect()).collect()),
        }
    }
}

/// C keywords (C99/C11) and the `<math.h>` names the code uses.
pub(crate) const C_RESERVED: &[&str] = &[
    "auto",
    "break",
    "case",
    "char",
    "const",
    "continue",
    "default",
    "do",
    "double",
    "else",
    "enum",
    "extern",
    "float",
    "for",
    "goto",
    "if",
    "inline",
    "int",
    "long",
    "register",
    "restrict",
    "return",
    "short",
    "signed",
    "sizeof",
    "static",
    "struct",
    "switch",
    "typedef",
    "union",
    "unsigned",
    "void",
    "volatile",
    "while",
    "_Bool",
    "_Complex",
    "_Imaginary",
    "bool",
    "true",
    "false",
    "sin",
    "cos",
    "sqrt",
    "atan2",
    "pow",
    "in",
    "out",
    "robotc_sign",
    "NAN",
    "INFINITY",
    "main",
    // C++ keywords: the header is included by C++ programs too (`extern "C"`)
    "alignas",
    "alignof",
    "and",
    "and_eq",
    "asm",
    "bitand",
    "bitor",
    "catch",
    "char8_t",
    "char16_t",
    "char32_t",
    "class",
    "co_await",
    "co_return",
    "co_yield",
    "compl",
    "concept",
    "consteval",
    "constexpr",
    "constinit",
    "const_cast",
    "decltype",
    "delete",
    "dynamic_cast",
    "explicit",
    "export",
    "friend",
    "mutable",
    "namespace",
    "new",
    "noexcept",
    "not",
    "not_eq",
    "nullptr",
    "operator",
    "or",
    "or_eq",
    "private",
    "protected",
    "public",
    "reinterpret_cast",
    "requires",
    "static_assert",
    "static_cast",
    "template",
    "this",
    "thread_local",
    "throw",
    "try",
    "typeid",
    "typename",
    "using",
    "virtual",
    "wchar_t",
    "xor",
    "xor_eq",
];

/// Rust keywords (strict and reserved) and names the module defines.
pub(crate) const RUST_RESERVED: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for", "if", "impl", "in",
    "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct", "super",
    "trait", "true", "type", "unsafe", "use", "where", "while", "async", "await", "dyn", "abstract", "become", "box",
    "do", "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen", "union", "f64",
    "sign", "inp", "Inputs", "Outputs",
];

/// Python keywords and the module's own names.
pub(crate) const PYTHON_RESERVED: &[&str] = &[
    "False", "None", "True", "and", "as", "assert", "async", "await", "break", "class", "continue", "def", "del",
    "elif", "else", "except", "finally", "for", "from", "global", "if", "import", "in", "is", "lambda", "nonlocal",
    "not", "or", "pass", "raise", "return", "try", "while", "with", "yield", "math", "np", "numpy", "_sign", "INPUTS",
    "OUTPUTS",
];

/// MATLAB/Octave keywords and the functions used.
pub(crate) const MATLAB_RESERVED: &[&str] = &[
    "break",
    "case",
    "catch",
    "classdef",
    "continue",
    "else",
    "elseif",
    "end",
    "for",
    "function",
    "global",
    "if",
    "otherwise",
    "parfor",
    "persistent",
    "return",
    "spmd",
    "switch",
    "try",
    "while",
    "endfunction",
    "endif",
    "endfor",
    "endwhile",
    "unwind_protect",
    "do",
    "until",
    "sin",
    "cos",
    "sqrt",
    "atan2",
    "sign",
    "pi",
    "i",
    "j",
    "e",
    "Inf",
    "NaN",
    "ans",
];

/// Fortran keywords that would confuse a reader or the parser, and the intrinsics used.
pub(crate) const FORTRAN_RESERVED: &[&str] = &[
    "end",
    "module",
    "subroutine",
    "function",
    "contains",
    "implicit",
    "none",
    "real",
    "intent",
    "in",
    "out",
    "inout",
    "result",
    "pure",
    "elemental",
    "private",
    "public",
    "use",
    "program",
    "if",
    "then",
    "else",
    "do",
    "call",
    "return",
    "sin",
    "cos",
    "sqrt",
    "atan2",
    "sign",
    "merge",
    "ieee_value",
    "robotc_sign",
    "dp",
];

/// Julia keywords and the functions used.
pub(crate) const JULIA_RESERVED: &[&str] = &[
    "baremodule",
    "begin",
    "break",
    "catch",
    "const",
    "continue",
    "do",
    "else",
    "elseif",
    "end",
    "export",
    "false",
    "finally",
    "for",
    "function",
    "global",
    "if",
    "import",
    "let",
    "local",
    "macro",
    "module",
    "quote",
    "return",
    "struct",
    "true",
    "try",
    "using",
    "while",
    "abstract",
    "mutable",
    "primitive",
    "type",
    "where",
    "in",
    "isa",
    "outer",
    "sin",
    "cos",
    "sqrt",
    "atan",
    "sign",
    "pi",
    "Inf",
    "NaN",
];
