//! JSON for tools: the model's names, inputs, outputs, operation counts, and every assignment
//! as an expression tree.
//!
//! ```json
//! { "model": "fgm", "robot": "rx90",
//!   "inputs": [{"index": 0, "name": "th1", "kind": "joint variable", "kind_code": 1, "default": null}],
//!   "outputs": ["T11"],
//!   "ops": {"before": {"add": 4, "mul": 10, "sin": 7, ...}, "after": {...}},
//!   "intermediates": [{"name": "S1", "expr": {"op": "sin", "args": [{"op": "sym", "name": "th1", "ref": "input"}]}}],
//!   "output_assignments": [{"name": "T11", "expr": ...}] }
//! ```
//!
//! With a [solve](crate::Listing::solve), `"outputs"` are the entries of X,
//! `"output_assignments"` the solve's inputs, and a `"solve"` key holds it:
//! `{"method": "lu" | "cholesky", "n": n, "m": m, "a": [[names]], "b": "identity" | [[names]],
//! "negate": bool, "x": [[names]], "ops": {...}}` (X = A⁻¹B, or −A⁻¹B when `negate`). A solve in
//! the middle ([`robotc_symbolic::LinearSolve::then`]) has `"then": {"intermediates": [...],
//! "output_assignments": [...]}`, the assignments after it, whose trees refer to the entries of
//! X with `"ref": "solve"`; `"outputs"` are then the names of its output assignments.
//!
//! Nodes: `{"op": "num", "value": f, "rat": [p, q]}` (`rat` only for exact rationals; a
//! non-finite value is the string `"nan"`, `"inf"` or `"-inf"`), `{"op": "pi"}`,
//! `{"op": "sym", "name": n, "ref": "input" | "intermediate"}`, `{"op": "add" | "mul",
//! "args": [...]}`, `{"op": "pow", "args": [base], "exp": k}`, `{"op": "sin" | "cos" | "sqrt" |
//! "sign", "args": [x]}`, `{"op": "atan2", "args": [y, x]}`. Shared subexpressions inside one
//! assignment are repeated (the intermediates are what is shared).

use robotc_symbolic::{ExprId, Graph, Node, Number, OpCount, SymbolId};
use serde_json::{Value, json};

use crate::{Listing, kind_name};

pub(crate) fn ops(c: &OpCount) -> Value {
    json!({"add": c.add, "mul": c.mul, "sin": c.sin, "cos": c.cos, "sqrt": c.sqrt, "atan2": c.atan2, "sign": c.sign})
}

fn float(x: f64) -> Value {
    if x.is_nan() {
        json!("nan")
    } else if x.is_infinite() {
        json!(if x > 0.0 { "inf" } else { "-inf" })
    } else {
        json!(x)
    }
}

fn tree(l: &Listing<'_>, own: &[SymbolId], e: ExprId) -> Value {
    let g = l.graph;
    expr_tree(g, e, &|s| {
        if own.contains(&s) {
            "intermediate"
        } else if l.solve_continues() && l.solve.as_ref().is_some_and(|x| x.results().contains(&g.symbol_info(s).name))
        {
            "solve"
        } else {
            "input"
        }
    })
}

/// The tree of `e` (the nodes of the module docs), a symbol's `"ref"` given by `kind`.
pub(crate) fn expr_tree(g: &Graph, e: ExprId, kind: &dyn Fn(SymbolId) -> &'static str) -> Value {
    let args = |xs: &[ExprId]| Value::Array(xs.iter().map(|&x| expr_tree(g, x, kind)).collect());
    match g.node(e) {
        Node::Num(n) => match n {
            Number::Rat(p, q) => json!({"op": "num", "value": float(n.to_f64()), "rat": [p, q]}),
            Number::Float(x) => json!({"op": "num", "value": float(*x)}),
        },
        Node::Pi => json!({"op": "pi"}),
        Node::Sym(s) => json!({"op": "sym", "name": g.symbol_info(*s).name, "ref": kind(*s)}),
        Node::Add(ts) => json!({"op": "add", "args": args(ts)}),
        Node::Mul(fs) => json!({"op": "mul", "args": args(fs)}),
        Node::Pow(b, k) => json!({"op": "pow", "args": args(&[*b]), "exp": k}),
        Node::Sin(x) => json!({"op": "sin", "args": args(&[*x])}),
        Node::Cos(x) => json!({"op": "cos", "args": args(&[*x])}),
        Node::Sqrt(x) => json!({"op": "sqrt", "args": args(&[*x])}),
        Node::Sign(x) => json!({"op": "sign", "args": args(&[*x])}),
        Node::Atan2(y, x) => json!({"op": "atan2", "args": args(&[*y, *x])}),
    }
}

/// The JSON value.
pub fn to_value(l: &Listing<'_>) -> Value {
    let own: Vec<SymbolId> =
        l.intermediate_assignments().iter().chain(l.then_intermediate_assignments()).filter_map(|a| a.symbol).collect();
    let inputs: Vec<Value> = l
        .inputs
        .iter()
        .enumerate()
        .map(|(i, inp)| {
            json!({"index": i, "name": inp.name, "kind": kind_name(inp.kind), "kind_code": inp.kind.0, "default": inp.value})
        })
        .collect();
    let assign = |a: &robotc_symbolic::Assignment| json!({"name": a.name, "expr": tree(l, &own, a.expr)});
    let mut v = json!({
        "model": l.model,
        "robot": l.robot,
        "inputs": inputs,
        "outputs": l.outputs,
        "ops": {"before": ops(&l.before), "after": ops(&l.after)},
        "intermediates": l.intermediate_assignments().iter().map(assign).collect::<Vec<_>>(),
        "output_assignments": l.output_assignments().iter().map(assign).collect::<Vec<_>>(),
    });
    if let Some(s) = &l.solve {
        let b = match &s.b {
            robotc_symbolic::Rhs::Identity => json!("identity"),
            robotc_symbolic::Rhs::Matrix(b) => json!(b),
        };
        v["solve"] = json!({
            "method": s.method.key(),
            "n": s.n(),
            "m": s.m(),
            "a": s.a,
            "b": b,
            "negate": s.negate,
            "x": s.x,
            "ops": ops(&s.ops()),
        });
        if s.then.is_some() {
            v["solve"]["then"] = json!({
                "intermediates": l.then_intermediate_assignments().iter().map(assign).collect::<Vec<_>>(),
                "output_assignments": l.then_output_assignments().iter().map(assign).collect::<Vec<_>>(),
            });
        }
    }
    v
}

/// The JSON text (pretty-printed, deterministic key order).
pub fn emit(l: &Listing<'_>) -> String {
    let mut s = serde_json::to_string_pretty(&to_value(l)).expect("JSON values always serialize");
    s.push('\n');
    s
}
