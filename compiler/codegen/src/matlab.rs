//! MATLAB / Octave: a function file `{robot}_{model}.m` with one output variable per model
//! output and one argument per input (in the order of the help text). Operators are
//! element-wise (`.*`, `./`, `.^`), so the inputs may be arrays of one size; `.*` and `./` are
//! written with spaces around them so that a literal before them (`2.0 .* x`) cannot be read as
//! `2.` followed by a matrix operator.
//!
//! A [solve](crate::Listing::solve) ends the function with `[robotc_l, robotc_u, robotc_p] =
//! lu(robotc_a)` and the triangular solves, after the singularity rule of
//! [`robotc_symbolic::solve::SINGULARITY_RULE`] on `diag(robotc_u)` (`robotc:singular`), or for
//! Cholesky `[robotc_r, robotc_p] = chol(robotc_a, 'lower')` and two triangular solves
//! (`robotc:notpd` when `robotc_p ~= 0` or the rule holds for `diag(robotc_r).^2`). The matrices are built from the entries, so a model with a solve
//! takes scalar inputs only (no element-wise batch).
//!
//! A division by a non-constant expression is tested before the first assignment that divides
//! by it (`regular_denominator`, element-wise into `robotc_ok`):
//! `error('robotc:division', …)` when the denominator is zero to working precision.

use crate::expr::{Lang, Printer};
use crate::names::{MATLAB_RESERVED, Namer, Names};
use robotc_symbolic::SolveMethod;

use crate::{CheckSyntax, Listing, Source, describe, divisions, regular_denominator, solve_code, then_assignments};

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
    let plan = divisions(l);
    // before an assignment: its divisions' checks (`robotc:division`)
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let syntax = CheckSyntax { abs: "abs", times: " .* ", epsilon: "eps", float: ".0" };
        plan.get(&a.expr)
            .into_iter()
            .flatten()
            .map(|d| {
                format!(
                    "  robotc_ok = {};\n  if ~all(robotc_ok(:))\n    error('robotc:division', '{} divides by a denominator that is zero to working precision');\n  end\n",
                    regular_denominator(l.graph, d, &print, &syntax),
                    a.name.replace('\'', "''")
                )
            })
            .collect()
    };
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("  {} = {};\n", names.intermediates[i], p.print(a.expr)));
    }
    let solve = solve_code(l, &names, "1.0", "0.0");
    let assigned = if solve.is_some() { &names.solve_inputs } else { &names.outputs };
    for (i, a) in l.output_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("  {} = {};\n", assigned[i], p.print(a.expr)));
    }
    if let Some(c) = &solve {
        let mat = |m: &[Vec<String>]| m.iter().map(|r| r.join(", ")).collect::<Vec<_>>().join("; ");
        s.push_str(&format!("  robotc_a = [{}];\n", mat(&c.a)));
        s.push_str(&format!("  robotc_b = [{}];\n", mat(&c.b)));
        match c.method {
            SolveMethod::Lu => {
                s.push_str("  [robotc_l, robotc_u, robotc_p] = lu(robotc_a);\n");
                s.push_str(&format!("  if any(~(abs(diag(robotc_u)) > {}))\n", tolerance(c.n, "robotc_a")));
                s.push_str("    error('robotc:singular', 'the matrix of the linear solve is singular');\n  end\n");
                s.push_str("  robotc_x = robotc_u \\ (robotc_l \\ (robotc_p * robotc_b));\n");
            }
            SolveMethod::Cholesky => {
                s.push_str("  robotc_s = tril(robotc_a) + tril(robotc_a, -1)';\n");
                s.push_str("  [robotc_r, robotc_p] = chol(robotc_a, 'lower');\n");
                s.push_str(&format!(
                    "  if robotc_p ~= 0 || any(~(diag(robotc_r).^2 > {}))\n",
                    tolerance(c.n, "robotc_s")
                ));
                s.push_str(
                    "    error('robotc:notpd', 'the matrix of the linear solve is not positive definite');\n  end\n",
                );
                s.push_str("  robotc_x = robotc_r' \\ (robotc_r \\ robotc_b);\n");
            }
        }
        for (k, id) in names.bound_results() {
            s.push_str(&format!("  {id} = robotc_x({}, {});\n", k / c.m + 1, k % c.m + 1));
        }
    }
    for (id, a) in then_assignments(l, &names) {
        s.push_str(&checks(a));
        s.push_str(&format!("  {id} = {};\n", p.print(a.expr)));
    }
    s.push_str("end\n");
    Source { file_name: format!("{function}.m"), function, text: s }
}

/// The tolerance of the singularity rule ([`robotc_symbolic::solve::SINGULARITY_RULE`]) for the
/// n×n matrix `a`: `n * eps * norm(a, inf)`.
fn tolerance(n: usize, a: &str) -> String {
    format!("{n} * eps * norm({a}, inf)")
}
