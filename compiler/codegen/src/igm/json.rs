//! The structure of a closed-form model as data, for tools:
//!
//! ```json
//! { "model": "pau", "robot": "RX90", "method": "Paul's method", "max_solutions": 8,
//!   "tolerance": 1e-10, "same": 1e-9,
//!   "inputs": [{"index": 0, "name": "SX", "kind": "generic", "default": null}, ...],
//!   "unknowns": [{"name": "t1", "prismatic": false}, ...],
//!   "preamble": [{"name": "U011", "expr": tree}],
//!   "steps": [{"solves": ["t1"], "equation": {"table": "2.1", "type": 2, "name": ..., "form": ...},
//!              "source": "...", "equations": [[tree, tree]],
//!              "intermediates": [{"name": "X1", "expr": tree}],
//!              "guards": [{"name": "D1", "text": "..."}],
//!              "free": {"zero": [tree], "unknown": "t4", "text": "..."} | null,
//!              "branches": [{"label": "+", "nonzero": [{"expr": tree, "text": "..."}], "values": [tree]}]
//!              | "roots": {"coefficients": [tree], "root": "x1", "half_angle": true, "nonzero": [...], "values": [tree]}}],
//!   "conditions": ["..."], "notes": ["..."], "ops": {"add": …, "mul": …, …} }
//! ```
//!
//! `conditions` is the table of the mask of failed conditions (bit k: entry k,
//! [`super::reasons`]); `ops` counts the operations of the generated code (the program with its
//! work shared, [`Program::operation_count`]).
//!
//! Trees are those of [`crate::json`]; a symbol's `"ref"` is `"input"`, `"computed"` (the
//! preamble, an intermediate, a root) or `"unknown"`.

use robotc_symbolic::{ExprId, SymbolId};
use serde_json::{Value, json};

use super::{Equation, Program, Solve};
use crate::json::{expr_tree, ops};

/// The JSON value.
pub fn to_value(p: &Program<'_>) -> Value {
    let g = p.graph;
    let unknowns: Vec<SymbolId> = p.unknowns.iter().map(|u| u.symbol).collect();
    let own = p.computed();
    let kind = |s: SymbolId| {
        if unknowns.contains(&s) {
            "unknown"
        } else if own.contains(&s) {
            "computed"
        } else {
            "input"
        }
    };
    let tree = |e: ExprId| expr_tree(g, e, &kind);
    let named = |n: &super::Named| json!({"name": n.name, "expr": tree(n.expr)});
    let checks = |v: &[(ExprId, String)]| -> Vec<Value> {
        v.iter().map(|(e, t)| json!({"expr": tree(*e), "text": t})).collect()
    };
    let name_of = |u: usize| p.unknowns[u].name.clone();
    let steps: Vec<Value> = p
        .steps
        .iter()
        .map(|s| {
            let (table, k) = match s.equation {
                Equation::Paul(k) => ("2.1", k),
                Equation::Pieper(k) => ("2.2", k),
            };
            let mut v = json!({
                "solves": s.solves.iter().map(|&u| name_of(u)).collect::<Vec<_>>(),
                "equation": {"table": table, "type": k, "name": s.equation.name(), "form": s.equation.form()},
                "source": s.source,
                "equations": s.equations.iter().map(|(l, r)| json!([tree(*l), tree(*r)])).collect::<Vec<_>>(),
                "intermediates": s.intermediates.iter().map(named).collect::<Vec<_>>(),
                "guards": s.guards.iter().map(|gd| json!({"name": g.symbol_info(gd.symbol).name, "text": gd.text})).collect::<Vec<_>>(),
                "free": s.free.as_ref().map(|f| json!({
                    "zero": f.zero.iter().map(|&z| tree(z)).collect::<Vec<_>>(),
                    "unknown": name_of(f.unknown),
                    "text": f.text,
                })),
            });
            match &s.solve {
                Solve::Branches(bs) => {
                    v["branches"] = bs
                        .iter()
                        .map(|b| {
                            json!({"label": b.label, "nonzero": checks(&b.nonzero), "values": b.values.iter().map(|&e| tree(e)).collect::<Vec<_>>()})
                        })
                        .collect();
                }
                Solve::Roots(r) => {
                    v["roots"] = json!({
                        "coefficients": r.coefficients.iter().map(|&e| tree(e)).collect::<Vec<_>>(),
                        "root": g.symbol_info(r.root).name,
                        "half_angle": r.half_angle,
                        "nonzero": checks(&r.nonzero),
                        "values": r.values.iter().map(|&e| tree(e)).collect::<Vec<_>>(),
                    });
                }
            }
            v
        })
        .collect();
    let inputs: Vec<Value> = p
        .inputs()
        .iter()
        .enumerate()
        .map(|(i, inp)| json!({"index": i, "name": inp.name, "kind": crate::kind_name(inp.kind), "default": inp.value}))
        .collect();
    json!({
        "model": p.model,
        "robot": p.robot,
        "method": p.method(),
        "max_solutions": p.max_solutions(),
        "tolerance": super::TOLERANCE,
        "same": super::SAME,
        "inputs": inputs,
        "unknowns": p.unknowns.iter().map(|u| json!({"name": u.name, "prismatic": u.prismatic})).collect::<Vec<_>>(),
        "preamble": p.preamble.iter().map(named).collect::<Vec<_>>(),
        "steps": steps,
        "conditions": p.reason_table(),
        "notes": p.notes,
        "ops": ops(&p.operation_count()),
    })
}

/// The JSON text (pretty-printed, deterministic).
pub fn emit(p: &Program<'_>) -> String {
    let mut s = serde_json::to_string_pretty(&to_value(p)).expect("JSON values always serialize");
    s.push('\n');
    s
}
