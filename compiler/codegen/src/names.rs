//! Identifiers: sanitising names and keeping them distinct from keywords and each other.

use std::collections::{HashMap, HashSet};

use robotc_symbolic::SymbolId;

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
    /// By output position.
    pub outputs: Vec<String>,
    /// Symbol → identifier (inputs and intermediates).
    pub symbols: HashMap<SymbolId, String>,
}

impl Names {
    pub(crate) fn new(l: &Listing<'_>, namer: &mut Namer) -> Names {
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
        let outputs = l.output_assignments().iter().map(|a| namer.fresh(&a.name)).collect();
        Names { inputs, intermediates, outputs, symbols }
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
