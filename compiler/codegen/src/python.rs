//! Python: a module with `INPUTS`, `OUTPUTS` (name tuples) and one function taking the inputs
//! as positional arguments (in `INPUTS` order) and returning the outputs as a tuple.
//!
//! `DEFAULTS` maps the inputs the spec gives a numeric value (`param L = 0.45 m`) to it, by
//! name; the inputs from the last one without a default on are default arguments of the
//! function (`fgm(t1, t2)` when only `L1`, `L2` follow), the others are passed (`DEFAULTS["L"]`).
//!
//! [`emit`] uses `math` (floats only). [`emit_numpy`] uses `numpy` functions (`np.sin`,
//! `np.arctan2`, `np.sign`, …) and element-wise operators, so the inputs may be arrays of one
//! broadcastable shape; an output that depends on no input is returned as a Python float.
//! `sqrt` of a negative number raises `ValueError` with `math` and gives NaN with numpy.
//!
//! A [solve](crate::Listing::solve) is done by a module-level `_robotc_lu_solve` (partial
//! pivoting) or `_robotc_cholesky_solve` over lists with `math`, which raise
//! `ZeroDivisionError` for a singular (or not positive definite) matrix by the rule of
//! [`robotc_symbolic::solve::SINGULARITY_RULE`]; with numpy by `numpy.linalg.solve` (and
//! `cholesky` then two solves) over the broadcast shape of the solve's inputs, `A` of shape
//! `shape + (n, n)`, so the batch works. numpy exposes no LU pivots: its LU check is the rule's
//! equivalent on the condition number, κ∞(A) ≥ 1/(n·ε), and raises `ZeroDivisionError` when
//! a matrix of the batch is singular so (Cholesky: the rule on the squared diagonal of L, and
//! numpy's own `LinAlgError` turned into the same `ZeroDivisionError`).
//!
//! A division by a non-constant expression ([`crate::Listing::has_status`]) is tested before
//! the first assignment that divides by it, by the evaluator's rule
//! (`regular_denominator`): `ZeroDivisionError` naming the assignment when the
//! denominator is zero to working precision (numpy: for some element of the batch).

use crate::expr::{Lang, Printer};
use crate::names::{Namer, Names, PYTHON_RESERVED, sanitize};
use robotc_symbolic::SolveMethod;

use crate::{Listing, SolveCode, Source, defaults, describe, solve_code, then_assignments};

const NORM: &str = "

def _robotc_pivot_tolerance(a, lower):
    \"\"\"n * eps * ||a||inf: a pivot not above it is singular (of the symmetric a of its lower
    triangle when lower is set).\"\"\"
    n = len(a)
    at = (lambda i, j: a[j][i] if j > i else a[i][j]) if lower else (lambda i, j: a[i][j])
    return n * EPS * max(sum(abs(at(i, j)) for j in range(n)) for i in range(n))
";

const LU_SOLVE: &str = "

def _robotc_lu_solve(a, b):
    \"\"\"Solves a x = b (lists of rows, modified) by LU with partial pivoting.\"\"\"
    n, m = len(a), len(b[0])
    tol = _robotc_pivot_tolerance(a, False)
    for k in range(n):
        p = k
        big = abs(a[k][k])
        for i in range(k + 1, n):
            if abs(a[i][k]) > big:
                big = abs(a[i][k])
                p = i
        if not big > tol:
            raise ZeroDivisionError(\"the matrix of the linear solve is singular\")
        a[k], a[p] = a[p], a[k]
        b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            f = a[i][k] / a[k][k]
            for j in range(k + 1, n):
                a[i][j] -= f * a[k][j]
            for j in range(m):
                b[i][j] -= f * b[k][j]
    x = [[0.0] * m for _ in range(n)]
    for i in range(n - 1, -1, -1):
        for j in range(m):
            s = b[i][j]
            for c in range(i + 1, n):
                s -= a[i][c] * x[c][j]
            x[i][j] = s / a[i][i]
    return x
";

const CHOLESKY_SOLVE: &str = "

def _robotc_cholesky_solve(a, b):
    \"\"\"Solves a x = b for a symmetric positive definite a (lower triangle read) by a = L L^T.\"\"\"
    n, m = len(a), len(b[0])
    tol = _robotc_pivot_tolerance(a, True)
    for j in range(n):
        s = a[j][j]
        for k in range(j):
            s -= a[j][k] * a[j][k]
        if not s > tol:
            raise ZeroDivisionError(\"the matrix of the linear solve is not positive definite\")
        a[j][j] = math.sqrt(s)
        for i in range(j + 1, n):
            t = a[i][j]
            for k in range(j):
                t -= a[i][k] * a[j][k]
            a[i][j] = t / a[j][j]
    x = [[0.0] * m for _ in range(n)]
    for j in range(m):
        for i in range(n):
            s = b[i][j]
            for k in range(i):
                s -= a[i][k] * b[k][j]
            b[i][j] = s / a[i][i]
        for i in range(n - 1, -1, -1):
            s = b[i][j]
            for k in range(i + 1, n):
                s -= a[k][i] * x[k][j]
            x[i][j] = s / a[i][i]
    return x
";

/// The module-level routines of `method` (on lists, `math`): the tolerance, then the solve.
pub(crate) fn solve_routine(method: SolveMethod) -> String {
    let routine = match method {
        SolveMethod::Lu => LU_SOLVE,
        SolveMethod::Cholesky => CHOLESKY_SOLVE,
    };
    format!("{}{routine}", NORM.replace("EPS", &crate::epsilon_literal()))
}

/// The statement that solves into `_x` (lists of rows) at `indent`.
pub(crate) fn solve_statement(c: &SolveCode, indent: &str) -> String {
    let rows = |m: &[Vec<String>]| m.iter().map(|r| format!("[{}]", r.join(", "))).collect::<Vec<_>>().join(", ");
    let routine = match c.method {
        SolveMethod::Lu => "_robotc_lu_solve",
        SolveMethod::Cholesky => "_robotc_cholesky_solve",
    };
    format!("{indent}_x = {routine}([{}], [{}])\n", rows(&c.a), rows(&c.b))
}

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
    let given: Vec<String> = defaults::with_values(&l.inputs)
        .iter()
        .map(|&(k, x)| format!("{:?}: {}", l.inputs[k].name, defaults::literal(x)))
        .collect();
    s.push_str("# The inputs the spec gives a numeric value, by name: their defaults (the trailing ones are\n");
    s.push_str("# default arguments of the function too).\n");
    s.push_str(&format!("DEFAULTS = {{{}}}\n", given.join(", ")));
    if lang == Lang::Python && l.uses_sign() {
        s.push_str("\n\ndef _sign(x):\n    \"\"\"1, -1, or 0 for +-0 (NaN stays NaN).\"\"\"\n");
        s.push_str("    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else x * 0.0)\n");
    }
    let solve = solve_code(l, &names, "1.0", "0.0");
    if lang == Lang::Python
        && let Some(c) = &solve
    {
        s.push_str(&solve_routine(c.method));
    }
    let plan = crate::divisions(l);
    // before an assignment: its divisions' checks
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let epsilon = crate::epsilon_literal();
        let (abs, open, close) =
            if lang == Lang::Numpy { ("np.abs", "np.any(~(", "))") } else { ("abs", "not (", ")") };
        plan.get(&a.expr).into_iter().flatten()
            .map(|d| {
                format!(
                    "    if {open}{}{close}:\n        raise ZeroDivisionError(\"{} divides by a denominator that is zero to working precision\")\n",
                    crate::regular_denominator(l.graph, d, &print, &crate::CheckSyntax::plain(abs, &epsilon)),
                    a.name.replace(['\\', '"'], "_")
                )
            })
            .collect()
    };
    let params = defaults::arguments(&l.inputs, &names.inputs);
    s.push_str(&format!("\n\ndef {function}({}):\n", params.join(", ")));
    s.push_str(&format!("    \"\"\"Model {} of robot {}: returns {}.\"\"\"\n", l.model, l.robot, "OUTPUTS"));
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("    {} = {}\n", names.intermediates[i], p.print(a.expr)));
    }
    let assigned = if solve.is_some() { &names.solve_inputs } else { &names.outputs };
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("    {} = {}\n", assigned[i], p.print(a.expr)));
    }
    if let Some(c) = &solve {
        if lang == Lang::Python {
            s.push_str(&solve_statement(c, "    "));
            for (k, id) in names.bound_results() {
                s.push_str(&format!("    {id} = _x[{}][{}]\n", k / c.m, k % c.m));
            }
        } else {
            let entries: Vec<&String> = c.a.iter().chain(&c.b).flatten().collect();
            let shapes: Vec<String> = entries.iter().map(|e| format!("np.shape({e})")).collect();
            s.push_str(&format!("    _shape = np.broadcast_shapes({})\n", shapes.join(", ")));
            for (name, m, cols) in [("_a", &c.a, c.n), ("_b", &c.b, c.m)] {
                s.push_str(&format!("    {name} = np.empty(_shape + ({}, {cols}))\n", c.n));
                for (i, row) in m.iter().enumerate() {
                    for (j, e) in row.iter().enumerate() {
                        s.push_str(&format!("    {name}[..., {i}, {j}] = {e}\n"));
                    }
                }
            }
            match c.method {
                SolveMethod::Lu => {
                    // numpy exposes no LU pivots: the rule's equivalent on the condition number
                    s.push_str(&format!(
                        "    if np.any(~(np.linalg.cond(_a, np.inf) < 1.0 / ({} * {}))):\n",
                        c.n,
                        crate::epsilon_literal()
                    ));
                    s.push_str("        raise ZeroDivisionError(\"the matrix of the linear solve is singular\")\n");
                    s.push_str("    _x = np.linalg.solve(_a, _b)\n");
                }
                SolveMethod::Cholesky => {
                    s.push_str("    try:\n        _l = np.linalg.cholesky(_a)\n    except np.linalg.LinAlgError:\n");
                    s.push_str("        raise ZeroDivisionError(\"the matrix of the linear solve is not positive definite\") from None\n");
                    s.push_str("    _s = np.tril(_a) + np.swapaxes(np.tril(_a, -1), -1, -2)\n");
                    s.push_str(&format!(
                        "    if np.any(~(np.diagonal(_l, axis1=-2, axis2=-1) ** 2 > {} * {} * np.max(np.sum(np.abs(_s), axis=-1), axis=-1)[..., None])):\n",
                        c.n,
                        crate::epsilon_literal()
                    ));
                    s.push_str("        raise ZeroDivisionError(\"the matrix of the linear solve is not positive definite\")\n");
                    s.push_str("    _x = np.linalg.solve(np.swapaxes(_l, -1, -2), np.linalg.solve(_l, _b))\n");
                }
            }
            for (k, id) in names.bound_results() {
                s.push_str(&format!("    {id} = _x[..., {}, {}]\n", k / c.m, k % c.m));
            }
        }
    }
    for (id, a) in then_assignments(l, &names) {
        s.push_str(&checks(a));
        s.push_str(&format!("    {id} = {}\n", p.print(a.expr)));
    }
    let mut outs = names.outputs.clone();
    if outs.len() == 1 {
        outs.push(String::new());
    }
    s.push_str(&format!("    return ({})\n", outs.join(", ")));
    let suffix = if lang == Lang::Numpy { "_np" } else { "" };
    Source { file_name: format!("{}{suffix}.py", l.base_name()), function, text: s }
}
