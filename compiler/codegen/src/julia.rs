//! Julia: one function taking the inputs as positional arguments and returning the outputs as
//! a `NamedTuple` (`(T11 = ..., T21 = ...)`). Scalars; broadcast with `f.(xs...)` for arrays.
//! The trailing inputs that the spec gives a numeric value are optional arguments with that
//! default (`RX90_fgm(t1, …, t6)` when `D3`, `RL4` have values).
//! Note that Julia's `sqrt` of a negative `Float64` throws a `DomainError` (C gives NaN).
//!
//! A [solve](crate::Listing::solve) ends the function with `LinearAlgebra.lu(robotc_a; check =
//! false)` (LU with partial pivoting) or `LinearAlgebra.cholesky(LinearAlgebra.Symmetric(robotc_a,
//! :L); check = false)`, the singularity rule of [`robotc_symbolic::solve::SINGULARITY_RULE`] on
//! the pivots (`error("robotc: … singular")` or `… not positive definite`), then `robotc_x =
//! robotc_f \ robotc_b`; the file then starts with `import LinearAlgebra`.
//!
//! A division by a non-constant expression is tested before the first assignment that divides
//! by it (`regular_denominator`): `error("robotc: … divides by a denominator that is
//! zero to working precision")`.

use crate::expr::{Lang, Printer};
use crate::names::{JULIA_RESERVED, Namer, Names};
use robotc_symbolic::SolveMethod;

use crate::{
    CheckSyntax, Listing, Source, defaults, describe, divisions, regular_denominator, solve_code, then_assignments,
};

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
    let solve = solve_code(l, &names, "1.0", "0.0");
    if solve.is_some() {
        s.insert_str(0, "import LinearAlgebra\n\n");
    }
    let params = defaults::arguments(&l.inputs, &names.inputs);
    s.push_str(&format!("function {function}({})\n", params.join(", ")));
    let plan = divisions(l);
    // before an assignment: its divisions' checks
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let epsilon = crate::epsilon_literal();
        plan.get(&a.expr)
            .into_iter()
            .flatten()
            .map(|d| {
                format!(
                    "    if !({})\n        error(\"robotc: {} divides by a denominator that is zero to working precision\")\n    end\n",
                    regular_denominator(l.graph, d, &print, &CheckSyntax::plain("abs", &epsilon)),
                    a.name.replace(['\\', '"', '$'], "_")
                )
            })
            .collect()
    };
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
        // `[a b; c d]` is a Matrix except for one entry (`[a]` is a Vector)
        let mat = |m: &[Vec<String>]| {
            if m.len() == 1 && m[0].len() == 1 {
                format!("reshape([{}], 1, 1)", m[0][0])
            } else if m.iter().all(|r| r.len() == 1) {
                format!("reshape([{}], {}, 1)", m.iter().map(|r| r[0].clone()).collect::<Vec<_>>().join(", "), m.len())
            } else {
                format!("[{}]", m.iter().map(|r| r.join(" ")).collect::<Vec<_>>().join("; "))
            }
        };
        s.push_str(&format!("    robotc_a = {}\n", mat(&c.a)));
        s.push_str(&format!("    robotc_b = {}\n", mat(&c.b)));
        match c.method {
            SolveMethod::Lu => {
                s.push_str("    robotc_f = LinearAlgebra.lu(robotc_a; check = false)\n");
                s.push_str(&format!(
                    "    if any(d -> !(abs(d) > {}), LinearAlgebra.diag(robotc_f.U))\n",
                    tolerance(c.n, "robotc_a")
                ));
                s.push_str("        error(\"robotc: the matrix of the linear solve is singular\")\n    end\n");
                s.push_str("    robotc_x = robotc_f \\ robotc_b\n");
            }
            SolveMethod::Cholesky => {
                s.push_str("    robotc_s = LinearAlgebra.Symmetric(robotc_a, :L)\n");
                s.push_str("    robotc_f = LinearAlgebra.cholesky(robotc_s; check = false)\n");
                s.push_str(&format!(
                    "    if !LinearAlgebra.issuccess(robotc_f) || any(d -> !(d^2 > {}), LinearAlgebra.diag(robotc_f.L))\n",
                    tolerance(c.n, "robotc_s")
                ));
                s.push_str(
                    "        error(\"robotc: the matrix of the linear solve is not positive definite\")\n    end\n",
                );
                s.push_str("    robotc_x = robotc_f \\ robotc_b\n");
            }
        }
        for (k, id) in names.bound_results() {
            s.push_str(&format!("    {id} = robotc_x[{}, {}]\n", k / c.m + 1, k % c.m + 1));
        }
    }
    for (id, a) in then_assignments(l, &names) {
        s.push_str(&checks(a));
        s.push_str(&format!("    {id} = {}\n", p.print(a.expr)));
    }
    let fields: Vec<String> = names.outputs.iter().map(|o| format!("{o} = {o}")).collect();
    let tuple = if fields.len() == 1 { format!("({},)", fields[0]) } else { format!("({})", fields.join(", ")) };
    s.push_str(&format!("    return {tuple}\nend\n"));
    Source { file_name: format!("{function}.jl"), function, text: s }
}

/// The tolerance of the singularity rule ([`robotc_symbolic::solve::SINGULARITY_RULE`]) for the
/// n×n matrix `a`: `n * eps(Float64) * opnorm(a, Inf)`.
fn tolerance(n: usize, a: &str) -> String {
    format!("{n} * eps(Float64) * LinearAlgebra.opnorm({a}, Inf)")
}
