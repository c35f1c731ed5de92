//! Rust: a module file with `Inputs` and `Outputs` structs (`Copy`, one `f64` field per input
//! and output), `INPUT_NAMES`/`OUTPUT_NAMES`, a function `model(&Inputs) -> Outputs` (named
//! after the model) and an array wrapper `{model}_array(&[f64; N]) -> [f64; M]`.
//!
//! No allocation, no `unsafe`. Two variants, chosen by [`RustMath`]:
//!
//! - [`emit`] ([`RustMath::Std`]): functions are called as `f64::sin(x)`, `f64::powi(x, k)`,
//!   which need `std`.
//! - [`emit_with`]`(l, `[`RustMath::Libm`]`)`: for a `#![no_std]` crate that depends on the
//!   [`libm`](https://crates.io/crates/libm) crate (`libm = "0.2"`). Every call goes through it
//!   (`libm::sin`, `libm::cos`, `libm::sqrt`, `libm::atan2`); integer powers follow the C
//!   emitter: `x^2`, `x^3` of a plain variable are `(x*x)`, `(x*x*x)`, other powers
//!   `libm::pow(x, k.0)` (accurate to about 1 ulp, so it agrees with `f64::powi` and the
//!   evaluator far inside the 1e-12 the emitters are tested to). The file has no
//!   `std::`/`alloc` path, and its `//!` header says that it is this variant and needs `libm`.
//!
//! `DEFAULTS` lists the inputs the spec gives a numeric value (`param L = 0.45 m`) with that
//! value, and `Inputs::with_defaults(self)` (a `const fn`) sets them:
//! `Inputs { t1: q1, t2: q2, ..Inputs::default() }.with_defaults()`; the joint variables,
//! velocities, accelerations and the parameters without a value (marked `no default` in the
//! comment block) have none.
//!
//! With a [solve](crate::Listing::solve), the module also defines `SolveError` and a
//! `robotc_lu_solve` (partial pivoting) or `robotc_cholesky_solve` over fixed-size arrays
//! (const generics, plain loops, no allocation, also in the `no_std` variant); both entry points
//! then return `Result<_, SolveError>`, `Err` when the matrix is singular (a zero pivot) or not
//! positive definite. A listing that divides by a non-constant expression does the same
//! ([`crate::Listing::has_status`]): `Err(SolveError)` when a denominator is zero to working
//! precision, tested before the first assignment that divides by it. After a solve in the middle ([`robotc_symbolic::LinearSolve::then`]), the
//! entries of X that the rest reads are `let` bindings (`let QDPC1: f64 = robotc_x[0][0];`).
//!
//! The file starts with `#![allow(...)]` for the naming and style lints
//! that SYMORO+ names trigger, and for dead code (a user may call one entry point only), so it is an ordinary module file (`#[path] mod x;` or
//! `mod x;`) or a crate root, warning-free with `-D warnings`; it cannot be `include!`d
//! (inner attributes).

use crate::expr::{Lang, Printer};
use crate::names::{Namer, Names, RUST_RESERVED, sanitize};
use robotc_symbolic::SolveMethod;

use crate::{Listing, SolveCode, Source, defaults, describe, solve_code};

/// The doc of `SolveError` with a solve ([`DIVISION_DOC`] without), then [`ERROR`].
const SOLVE_DOC: &str = "/// The linear solve failed: its matrix is singular or, for Cholesky, not positive definite
/// (a pivot not above n·ε·‖a‖∞).
";

/// The doc of `SolveError` of a module whose only checks are its divisions.
const DIVISION_DOC: &str = "/// The configuration is singular: a denominator d is zero to working precision (|d| not
/// above t·ε·Σ|tᵢ|, t the number of terms of d, Σ|tᵢ| their magnitudes).
";

/// `SolveError` and the absolute value of the checks.
const ERROR: &str = "#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SolveError;

fn robotc_abs(x: f64) -> f64 {
    if x < 0.0 { -x } else { x }
}

";

const PIVOT_TOLERANCE: &str =
    "/// n·ε·‖a‖∞: a pivot not above it is singular (the largest row sum of |aij|; of the symmetric
/// a of its lower triangle when `lower`).
fn robotc_pivot_tolerance<const N: usize>(a: &[[f64; N]; N], lower: bool) -> f64 {
    let mut norm = 0.0;
    for i in 0..N {
        let mut r = 0.0;
        for j in 0..N {
            r += robotc_abs(if lower && j > i { a[j][i] } else { a[i][j] });
        }
        if r > norm {
            norm = r;
        }
    }
    N as f64 * f64::EPSILON * norm
}

";

const LU_SOLVE: &str = "/// Solves a·x = b by LU with partial pivoting.
fn robotc_lu_solve<const N: usize, const M: usize>(
    mut a: [[f64; N]; N],
    mut b: [[f64; M]; N],
) -> Result<[[f64; M]; N], SolveError> {
    let tol = robotc_pivot_tolerance(&a, false);
    for k in 0..N {
        let mut p = k;
        let mut big = robotc_abs(a[k][k]);
        for i in k + 1..N {
            if robotc_abs(a[i][k]) > big {
                big = robotc_abs(a[i][k]);
                p = i;
            }
        }
        if !(big > tol) {
            return Err(SolveError);
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..N {
            let f = a[i][k] / a[k][k];
            for j in k + 1..N {
                a[i][j] -= f * a[k][j];
            }
            for j in 0..M {
                b[i][j] -= f * b[k][j];
            }
        }
    }
    let mut x = [[0.0; M]; N];
    for i in (0..N).rev() {
        for j in 0..M {
            let mut s = b[i][j];
            for c in i + 1..N {
                s -= a[i][c] * x[c][j];
            }
            x[i][j] = s / a[i][i];
        }
    }
    Ok(x)
}

";

const CHOLESKY_SOLVE: &str =
    "/// Solves a·x = b for a symmetric positive definite a (its lower triangle is read) by a = L·Lᵀ.
fn robotc_cholesky_solve<const N: usize, const M: usize>(
    mut a: [[f64; N]; N],
    mut b: [[f64; M]; N],
) -> Result<[[f64; M]; N], SolveError> {
    let tol = robotc_pivot_tolerance(&a, true);
    for j in 0..N {
        let mut s = a[j][j];
        for k in 0..j {
            s -= a[j][k] * a[j][k];
        }
        if !(s > tol) {
            return Err(SolveError);
        }
        a[j][j] = SQRT(s);
        for i in j + 1..N {
            let mut t = a[i][j];
            for k in 0..j {
                t -= a[i][k] * a[j][k];
            }
            a[i][j] = t / a[j][j];
        }
    }
    let mut x = [[0.0; M]; N];
    for j in 0..M {
        for i in 0..N {
            let mut s = b[i][j];
            for k in 0..i {
                s -= a[i][k] * b[k][j];
            }
            b[i][j] = s / a[i][i];
        }
        for i in (0..N).rev() {
            let mut s = b[i][j];
            for k in i + 1..N {
                s -= a[k][i] * x[k][j];
            }
            x[i][j] = s / a[i][i];
        }
    }
    Ok(x)
}

";

/// `SolveError` and the routine of `method`, for `math`.
pub(crate) fn solve_items(method: SolveMethod, math: RustMath) -> String {
    let routine = match method {
        SolveMethod::Lu => LU_SOLVE.to_string(),
        SolveMethod::Cholesky => {
            CHOLESKY_SOLVE.replace("SQRT(", if math == RustMath::Libm { "libm::sqrt(" } else { "f64::sqrt(" })
        }
    };
    format!("{SOLVE_DOC}{ERROR}{PIVOT_TOLERANCE}{routine}")
}

/// The statements that build A and B and solve into `robotc_x` (`?` on the error), at `indent`.
pub(crate) fn solve_statements(c: &SolveCode, indent: &str) -> String {
    let rows = |m: &[Vec<String>]| m.iter().map(|r| format!("[{}]", r.join(", "))).collect::<Vec<_>>().join(", ");
    let routine = match c.method {
        SolveMethod::Lu => "robotc_lu_solve",
        SolveMethod::Cholesky => "robotc_cholesky_solve",
    };
    let mut s = format!("{indent}let robotc_a: [[f64; {n}]; {n}] = [{}];\n", rows(&c.a), n = c.n);
    s.push_str(&format!("{indent}let robotc_b: [[f64; {}]; {}] = [{}];\n", c.m, c.n, rows(&c.b)));
    s.push_str(&format!("{indent}let robotc_x = {routine}(robotc_a, robotc_b)?;\n"));
    s
}

/// After a solve in the middle: the entries of X the rest reads, then the intermediates after
/// it, as `let` bindings at `indent`, each after the `checks` of its divisions.
pub(crate) fn then_locals(
    l: &Listing<'_>,
    names: &Names,
    p: &Printer<'_>,
    m: usize,
    indent: &str,
    checks: &dyn Fn(&robotc_symbolic::Assignment) -> String,
) -> String {
    let mut s = String::new();
    for (k, id) in names.x.iter().enumerate() {
        if let Some(id) = id {
            s.push_str(&format!("{indent}let {id}: f64 = robotc_x[{}][{}];\n", k / m, k % m));
        }
    }
    for (i, a) in l.then_intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("{indent}let {}: f64 = {};\n", names.after[i], p.print(a.expr)));
    }
    s
}

/// Which functions the emitted Rust module calls.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum RustMath {
    /// `f64::sin(x)`, `f64::powi(x, k)`, …: inherent `f64` methods, which need `std`.
    #[default]
    Std,
    /// `libm::sin(x)`, `libm::pow(x, k.0)`, …: the module compiles in a `#![no_std]` crate
    /// that depends on the `libm` crate (`libm = "0.2"` in its `Cargo.toml`).
    Libm,
}

/// The module (`{robot}_{model}.rs`) calling `std`'s `f64` methods: `emit_with(l, RustMath::Std)`.
/// `function` is the struct function (`{function}_array` is the array one).
pub fn emit(l: &Listing<'_>) -> Source {
    emit_with(l, RustMath::Std)
}

/// The module (`{robot}_{model}.rs`) with the functions of `math`; `function` is the struct
/// function (`{function}_array` is the array one). Only the function calls, the
/// integer powers and, for [`RustMath::Libm`], a few `//!` header lines differ between the variants.
pub fn emit_with(l: &Listing<'_>, math: RustMath) -> Source {
    let name = sanitize(&l.model).to_ascii_lowercase();
    let array_fn = format!("{name}_array");
    let mut reserved: Vec<&str> = RUST_RESERVED.to_vec();
    reserved.push(&name);
    reserved.push(&array_fn);
    // `dyn` (the inverse dynamic model) is a keyword: the function is the raw identifier r#dyn
    let function = if RUST_RESERVED.contains(&name.as_str()) { format!("r#{name}") } else { name.clone() };
    let mut namer = Namer::new(&reserved, false);
    let names = Names::new(l, &mut namer);
    let mut refs = names.symbols.clone();
    for (i, inp) in l.inputs.iter().enumerate() {
        refs.insert(inp.symbol, format!("inp.{}", names.inputs[i]));
    }
    let lang = match math {
        RustMath::Std => Lang::Rust,
        RustMath::Libm => Lang::RustLibm,
    };
    let p = Printer { lang, graph: l.graph, names: &refs };
    let (n, m) = (l.inputs.len(), l.outputs.len());

    let mut s = String::new();
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("//! {line}\n"));
    }
    if math == RustMath::Libm {
        s.push_str("//! Variant: no_std. Functions are `libm::` calls and nothing needs std or alloc, so this\n");
        s.push_str("//! module compiles in a `#![no_std]` crate; it needs `libm = \"0.2\"` in that crate's\n");
        s.push_str("//! Cargo.toml `[dependencies]`.\n");
    }
    s.push_str("\n#![allow(dead_code, non_snake_case, non_upper_case_globals, unused_parens, clippy::all, clippy::pedantic)]\n\n");
    s.push_str("/// The inputs, in the order of the list above.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Inputs {\n");
    for (i, id) in names.inputs.iter().enumerate() {
        s.push_str(&format!("    /// [{i}] {}\n    pub {id}: f64,\n", l.inputs[i].name));
    }
    s.push_str("}\n\n/// The outputs, in the order of the list above.\n");
    s.push_str("#[derive(Clone, Copy, Debug, Default, PartialEq)]\npub struct Outputs {\n");
    for (i, id) in names.outputs.iter().enumerate() {
        s.push_str(&format!("    /// [{i}] {}\n    pub {id}: f64,\n", l.outputs[i]));
    }
    s.push_str("}\n\n");
    let quoted = |v: Vec<&str>| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
    s.push_str(&format!(
        "/// The input names.\npub const INPUT_NAMES: [&str; {n}] = [{}];\n\n",
        quoted(l.inputs.iter().map(|i| i.name.as_str()).collect())
    ));
    s.push_str(&format!(
        "/// The output names.\npub const OUTPUT_NAMES: [&str; {m}] = [{}];\n\n",
        quoted(l.outputs.iter().map(String::as_str).collect())
    ));
    let given = defaults::with_values(&l.inputs);
    let pairs: Vec<String> =
        given.iter().map(|&(k, x)| format!("({:?}, {})", l.inputs[k].name, defaults::literal(x))).collect();
    s.push_str("/// The inputs the spec gives a numeric value, `(name, value)` in input order: the defaults that\n");
    s.push_str("/// [`Inputs::with_defaults`] sets. The joint variables, velocities, accelerations and the inputs\n");
    s.push_str("/// marked `no default` above have none.\n");
    s.push_str(&format!("pub const DEFAULTS: [(&str, f64); {}] = [{}];\n\n", given.len(), pairs.join(", ")));
    s.push_str("impl Inputs {\n    /// These inputs with the fields that have a default ([`DEFAULTS`]) set to it, the others unchanged.\n");
    let fields: Vec<String> =
        given.iter().map(|&(k, x)| format!("{}: {}, ", names.inputs[k], defaults::literal(x))).collect();
    let body = if given.is_empty() { "self".to_string() } else { format!("Inputs {{ {}..self }}", fields.concat()) };
    s.push_str(&format!("    pub const fn with_defaults(self) -> Inputs {{\n        {body}\n    }}\n}}\n\n"));
    if l.uses_sign() {
        s.push_str("/// sign(x): 1, -1, or 0 for ±0 (NaN stays NaN).\nfn sign(x: f64) -> f64 {\n");
        s.push_str("    if x > 0.0 {\n        1.0\n    } else if x < 0.0 {\n        -1.0\n    } else {\n        x * 0.0\n    }\n}\n\n");
    }
    let solve = solve_code(l, &names, "1.0", "0.0");
    let plan = crate::divisions(l);
    let divides = !plan.is_empty();
    match &solve {
        Some(c) => s.push_str(&solve_items(c.method, math)),
        None if divides => s.push_str(&format!("{DIVISION_DOC}{ERROR}")),
        None => {}
    }
    let status = solve.is_some() || divides;
    // before an assignment: its divisions' checks (`Err(SolveError)`)
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let epsilon = crate::epsilon_literal();
        plan.get(&a.expr)
            .into_iter()
            .flatten()
            .map(|d| {
                let test =
                    crate::regular_denominator(l.graph, d, &print, &crate::CheckSyntax::plain("robotc_abs", &epsilon));
                format!("    if !({test}) {{\n        return Err(SolveError);\n    }}\n")
            })
            .collect()
    };
    s.push_str(&format!("/// Model {} of robot {}.\n", l.model, l.robot));
    let inp = if n == 0 { "_inp" } else { "inp" };
    let ret = if status { "Result<Outputs, SolveError>" } else { "Outputs" };
    s.push_str(&format!("pub fn {function}({inp}: &Inputs) -> {ret} {{\n"));
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("    let {}: f64 = {};\n", names.intermediates[i], p.print(a.expr)));
    }
    match &solve {
        None => {
            for a in l.output_assignments() {
                s.push_str(&checks(a));
            }
            s.push_str(if divides { "    Ok(Outputs {\n" } else { "    Outputs {\n" });
            for (i, a) in l.output_assignments().iter().enumerate() {
                s.push_str(&format!("        {}: {},\n", names.outputs[i], p.print(a.expr)));
            }
            s.push_str(if divides { "    })\n}\n\n" } else { "    }\n}\n\n" });
        }
        Some(c) => {
            for (i, a) in l.output_assignments().iter().enumerate() {
                s.push_str(&checks(a));
                s.push_str(&format!("    let {}: f64 = {};\n", names.solve_inputs[i], p.print(a.expr)));
            }
            s.push_str(&solve_statements(c, "    "));
            if l.solve_continues() {
                s.push_str(&then_locals(l, &names, &p, c.m, "    ", &checks));
                for a in l.then_output_assignments() {
                    s.push_str(&checks(a));
                }
                s.push_str("    Ok(Outputs {\n");
                for (i, a) in l.then_output_assignments().iter().enumerate() {
                    s.push_str(&format!("        {}: {},\n", names.outputs[i], p.print(a.expr)));
                }
            } else {
                s.push_str("    Ok(Outputs {\n");
                for (k, id) in names.outputs.iter().enumerate() {
                    s.push_str(&format!("        {id}: robotc_x[{}][{}],\n", k / c.m, k % c.m));
                }
            }
            s.push_str("    })\n}\n\n");
        }
    }
    s.push_str(&format!("/// [`{function}`] on arrays, in the order of [`INPUT_NAMES`] and [`OUTPUT_NAMES`].\n"));
    let (ret, q, ok) = if status {
        (format!("Result<[f64; {m}], SolveError>"), "?", ("Ok(", ")"))
    } else {
        (format!("[f64; {m}]"), "", ("", ""))
    };
    s.push_str(&format!("pub fn {array_fn}({inp}: &[f64; {n}]) -> {ret} {{\n"));
    let fields: Vec<String> = names.inputs.iter().enumerate().map(|(i, id)| format!("{id}: inp[{i}]")).collect();
    s.push_str(&format!("    let o = {function}(&Inputs {{ {} }}){q};\n", fields.join(", ")));
    let outs: Vec<String> = names.outputs.iter().map(|id| format!("o.{id}")).collect();
    if m == 0 {
        s.push_str("    let _ = o;\n");
    }
    s.push_str(&format!("    {}[{}]{}\n}}\n", ok.0, outs.join(", "), ok.1));
    Source { file_name: format!("{}.rs", l.base_name()), function, text: s }
}
