//! C99: a header declaring an input struct, an output struct and two functions, and a source
//! file defining them. No globals, no allocation; `<math.h>` only (link with `-lm`).
//!
//! ```c
//! struct rx90_fgm_in { double th1; double L; };
//! struct rx90_fgm_out { double Px; };
//! void rx90_fgm(const struct rx90_fgm_in *in, struct rx90_fgm_out *out);
//! void rx90_fgm_array(const double in[2], double out[1]);
//! ```
//!
//! The structs hold exactly the inputs the model uses, so no input is unused. Intermediates
//! are `const double` locals. The array wrapper takes the inputs and outputs in the order of
//! the comment block. Compiles with `gcc -std=c99 -Wall -Wextra -Werror -pedantic`.
//!
//! The header declares its functions inside `extern "C"` when read by a C++ compiler, and no
//! identifier is a C++ keyword, so a C++ program (a ROS node, a ros2_control plugin) includes
//! it as it is and links the object compiled from the C source.
//!
//! `void rx90_fgm_defaults(struct rx90_fgm_in *in)` sets the inputs that the spec gives a
//! numeric value (`param L = 0.45 m`) to that value and leaves the others (the joint variables,
//! velocities and accelerations, and the parameters without a value, which the comment block
//! marks `no default`) as they are: fill those, then call the model.
//!
//! A listing with a [solve](crate::Listing::solve) computes its inputs as `const double`
//! locals, copies A and B into local arrays and calls a `static` routine of the source
//! (`robotc_lu_solve`: Gaussian elimination with partial pivoting, or
//! `robotc_cholesky_solve`), row-major over flat arrays; both functions then return `int`:
//! 0, or 1 when the matrix is singular or not positive definite by the rule of
//! [`robotc_symbolic::solve::SINGULARITY_RULE`] (a pivot not above n·ε·‖A‖∞), the outputs
//! being NaN. A solve in the middle ([`robotc_symbolic::LinearSolve::then`]) is followed by
//! `const double` locals for the entries of X that the rest reads (`const double QDPC1 =
//! robotc_x[0];`), the intermediates after it, and the outputs.
//!
//! A listing that divides by a non-constant expression ([`crate::Listing::has_status`]) also
//! returns `int`: before the first assignment that divides by d, `if (!(fabs(d) > t*eps*m))
//! robotc_division = 1;` (the evaluator's rule, `regular_denominator`); at the end the
//! outputs are NaN when it is set, and the status is 1.

use crate::expr::{Lang, Printer};
use crate::names::{C_RESERVED, Namer, Names};
use robotc_symbolic::SolveMethod;

use crate::{CheckSyntax, Listing, SolveCode, defaults, describe, divisions, regular_denominator, solve_code};

/// What opens the declarations of a header for C++ (`extern "C" {`); [`CPP_CLOSE`] closes it.
pub(crate) const CPP_OPEN: &str = "#ifdef __cplusplus\nextern \"C\" {\n#endif\n\n";

/// The `sign` of the friction terms, a `static` routine of every C source that uses it.
pub(crate) const SIGN: &str = "/* sign(x): 1, -1, or 0 for +-0 (NaN stays NaN). */
static double robotc_sign(double x)
{
    return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x * 0.0);
}

";

/// What closes the `extern "C"` block of [`CPP_OPEN`].
pub(crate) const CPP_CLOSE: &str = "#ifdef __cplusplus\n}\n#endif\n\n";

/// The tolerance of the singularity rule ([`robotc_symbolic::solve::SINGULARITY_RULE`]), a
/// `static` routine before the solve (`EPS` is replaced by ε).
const NORM: &str = "/* n * eps * ||a||inf: a pivot not above it is singular (the largest row sum of |aij|; of
   the symmetric a of its lower triangle when lower is 1). */
static double robotc_pivot_tolerance(int n, const double *a, int lower)
{
    int i, j;
    double norm = 0.0;
    for (i = 0; i < n; i++) {
        double r = 0.0;
        for (j = 0; j < n; j++) r += fabs(lower && j > i ? a[j * n + i] : a[i * n + j]);
        if (r > norm) norm = r;
    }
    return n * EPS * norm;
}

";

const LU_SOLVE: &str = "/* Solves a x = b by LU with partial pivoting, in place (a n*n, b and x n*m, row-major).
   Returns 0, or 1 when a pivot is singular, |p| <= n * eps * ||a||inf (x is then NaN). */
static int robotc_lu_solve(int n, int m, double *a, double *b, double *x)
{
    int i, j, k, c;
    const double tol = robotc_pivot_tolerance(n, a, 0);
    for (k = 0; k < n; k++) {
        int p = k;
        double big = fabs(a[k * n + k]);
        for (i = k + 1; i < n; i++) {
            if (fabs(a[i * n + k]) > big) {
                big = fabs(a[i * n + k]);
                p = i;
            }
        }
        if (!(big > tol)) {
            for (i = 0; i < n * m; i++) x[i] = NAN;
            return 1;
        }
        if (p != k) {
            for (j = 0; j < n; j++) {
                const double t = a[k * n + j];
                a[k * n + j] = a[p * n + j];
                a[p * n + j] = t;
            }
            for (j = 0; j < m; j++) {
                const double t = b[k * m + j];
                b[k * m + j] = b[p * m + j];
                b[p * m + j] = t;
            }
        }
        for (i = k + 1; i < n; i++) {
            const double f = a[i * n + k] / a[k * n + k];
            for (j = k + 1; j < n; j++) a[i * n + j] -= f * a[k * n + j];
            for (j = 0; j < m; j++) b[i * m + j] -= f * b[k * m + j];
        }
    }
    for (i = n - 1; i >= 0; i--) {
        for (j = 0; j < m; j++) {
            double s = b[i * m + j];
            for (c = i + 1; c < n; c++) s -= a[i * n + c] * x[c * m + j];
            x[i * m + j] = s / a[i * n + i];
        }
    }
    return 0;
}

";

const CHOLESKY_SOLVE: &str = "/* Solves a x = b for a symmetric positive definite a (its lower triangle is read) by
   a = L L^T, in place (a n*n, b and x n*m, row-major). Returns 0, or 1 when a is not
   positive definite, a pivot p <= n * eps * ||a||inf (x is then NaN). */
static int robotc_cholesky_solve(int n, int m, double *a, double *b, double *x)
{
    int i, j, k;
    const double tol = robotc_pivot_tolerance(n, a, 1);
    for (j = 0; j < n; j++) {
        double s = a[j * n + j];
        for (k = 0; k < j; k++) s -= a[j * n + k] * a[j * n + k];
        if (!(s > tol)) {
            for (i = 0; i < n * m; i++) x[i] = NAN;
            return 1;
        }
        a[j * n + j] = sqrt(s);
        for (i = j + 1; i < n; i++) {
            double t = a[i * n + j];
            for (k = 0; k < j; k++) t -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = t / a[j * n + j];
        }
    }
    for (j = 0; j < m; j++) {
        for (i = 0; i < n; i++) {
            double s = b[i * m + j];
            for (k = 0; k < i; k++) s -= a[i * n + k] * b[k * m + j];
            b[i * m + j] = s / a[i * n + i];
        }
        for (i = n - 1; i >= 0; i--) {
            double s = b[i * m + j];
            for (k = i + 1; k < n; k++) s -= a[k * n + i] * x[k * m + j];
            x[i * m + j] = s / a[i * n + i];
        }
    }
    return 0;
}

";

/// The `static` routines of `method`: the tolerance, then the solve.
pub(crate) fn solve_routine(method: SolveMethod) -> String {
    let routine = match method {
        SolveMethod::Lu => LU_SOLVE,
        SolveMethod::Cholesky => CHOLESKY_SOLVE,
    };
    format!("{}{routine}", NORM.replace("EPS", &crate::epsilon_literal()))
}

/// The statements that copy A and B into local arrays and solve into `robotc_x`, setting
/// `robotc_status`.
pub(crate) fn solve_statements(c: &SolveCode) -> String {
    let flat = |m: &[Vec<String>]| m.iter().flatten().cloned().collect::<Vec<_>>().join(", ");
    let (nn, mm) = (c.n, c.m);
    let routine = match c.method {
        SolveMethod::Lu => "robotc_lu_solve",
        SolveMethod::Cholesky => "robotc_cholesky_solve",
    };
    let mut s = format!("    double robotc_a[{}] = {{{}}};\n", nn * nn, flat(&c.a));
    s.push_str(&format!("    double robotc_b[{}] = {{{}}};\n", nn * mm, flat(&c.b)));
    s.push_str(&format!("    double robotc_x[{}];\n", nn * mm));
    s.push_str(&format!("    const int robotc_status = {routine}({nn}, {mm}, robotc_a, robotc_b, robotc_x);\n"));
    s
}

/// After a solve in the middle: the entries of X the rest reads, then the intermediates after
/// it, as `const double` locals, each after the `checks` of its divisions.
pub(crate) fn then_locals(
    l: &Listing<'_>,
    names: &Names,
    p: &Printer<'_>,
    checks: &dyn Fn(&robotc_symbolic::Assignment) -> String,
) -> String {
    let mut s = String::new();
    for (k, id) in names.x.iter().enumerate() {
        if let Some(id) = id {
            s.push_str(&format!("    const double {id} = robotc_x[{k}];\n"));
        }
    }
    for (i, a) in l.then_intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("    const double {} = {};\n", names.after[i], p.print(a.expr)));
    }
    s
}

/// A generated header and source.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CCode {
    /// The file name of the header (`rx90_fgm.h`); the source includes it by this name.
    pub header_name: String,
    /// The header text.
    pub header: String,
    /// The file name of the source (`rx90_fgm.c`).
    pub source_name: String,
    /// The source text.
    pub source: String,
    /// The function (`rx90_fgm`); `{function}_array` is the array wrapper.
    pub function: String,
}

/// The C header and source of `l`.
pub fn emit(l: &Listing<'_>) -> CCode {
    let function = l.base_name();
    let mut namer = Namer::new(C_RESERVED, false);
    let names = Names::new(l, &mut namer);
    let p = Printer { lang: Lang::C, graph: l.graph, names: &Default::default() };
    let mut refs = names.symbols.clone();
    for (i, inp) in l.inputs.iter().enumerate() {
        refs.insert(inp.symbol, format!("in->{}", names.inputs[i]));
    }
    let p = Printer { names: &refs, ..p };
    let (sin, sout) = (format!("{function}_in"), format!("{function}_out"));
    let (n, m) = (l.inputs.len(), l.outputs.len());
    let guard = format!("ROBOTC_{}_H", function.to_ascii_uppercase());
    let solve = solve_code(l, &names, "1.0", "0.0");
    let plan = divisions(l);
    let divides = !plan.is_empty();
    let status = solve.is_some() || divides;
    let ret = if status { "int" } else { "void" };
    // before an assignment: its divisions' checks (`robotc_division`, the outputs NaN at the end)
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let epsilon = crate::epsilon_literal();
        plan.get(&a.expr)
            .into_iter()
            .flatten()
            .map(|d| {
                format!(
                    "    if (!({})) robotc_division = 1;\n",
                    regular_denominator(l.graph, d, &print, &CheckSyntax::plain("fabs", &epsilon))
                )
            })
            .collect()
    };

    let mut h = String::new();
    h.push_str("/*\n");
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        h.push_str(&format!(" * {}\n", line.replace("*/", "* /")));
    }
    h.push_str(" */\n");
    h.push_str(&format!("#ifndef {guard}\n#define {guard}\n\n{CPP_OPEN}"));
    h.push_str(&format!("/* The inputs of {function}. */\nstruct {sin} {{\n"));
    for (i, id) in names.inputs.iter().enumerate() {
        h.push_str(&format!("    double {id}; /* [{i}] */\n"));
    }
    if n == 0 {
        h.push_str("    double unused_; /* the model has no input (C forbids empty structs) */\n");
    }
    h.push_str("};\n\n");
    h.push_str(&format!("/* The outputs of {function}. */\nstruct {sout} {{\n"));
    for (i, id) in names.outputs.iter().enumerate() {
        h.push_str(&format!("    double {id}; /* [{i}] */\n"));
    }
    if m == 0 {
        h.push_str("    double unused_; /* the model has no output */\n");
    }
    h.push_str("};\n\n");
    let returns = match (solve.is_some(), divides) {
        (true, false) => {
            " Returns 0, or 1 when the\n   matrix of the linear solve is singular (or not positive definite): the outputs are then NaN."
        }
        (true, true) => {
            " Returns 0, or 1 when the\n   matrix of the linear solve is singular (or not positive definite) or a denominator is zero to\n   working precision: the outputs are then NaN."
        }
        (false, true) => {
            " Returns 0, or 1 when a\n   denominator is zero to working precision (a singular configuration): the outputs are then NaN."
        }
        (false, false) => "",
    };
    h.push_str(&format!("/* Computes the outputs from the inputs (`in` and `out` must not overlap).{returns} */\n{ret} {function}(const struct {sin} *in, struct {sout} *out);\n\n"));
    h.push_str(&format!(
        "/* The same on arrays, in the order of the list above. */\n{ret} {function}_array(const double in[{}], double out[{}]);\n\n",
        n.max(1),
        m.max(1)
    ));
    let given = defaults::with_values(&l.inputs);
    let listed: Vec<String> =
        given.iter().map(|&(k, x)| format!("{} = {}", names.inputs[k], defaults::literal(x))).collect();
    let listed = match listed.len() {
        0 => "none has one".to_string(),
        1..=6 => listed.join(", "),
        n => format!("the {n} inputs with a default in the list above"),
    };
    h.push_str(&format!(
        "/* Sets the inputs the spec gives a numeric value to that value ({listed}); leaves the\n   others (the joint variables, velocities, accelerations and the inputs marked `no default`) as they are. */\nvoid {function}_defaults(struct {sin} *in);\n\n"
    ));
    h.push_str(&format!("{CPP_CLOSE}#endif /* {guard} */\n"));

    let header_name = format!("{function}.h");
    let mut s = String::new();
    s.push_str(&format!(
        "/* Model {} of robot {}, generated by robotc (do not edit). See {header_name}. */\n",
        l.model, l.robot
    ));
    s.push_str(&format!("#include <math.h>\n#include \"{header_name}\"\n\n"));
    if l.uses_sign() {
        s.push_str(SIGN);
    }
    if let Some(c) = &solve {
        s.push_str(&solve_routine(c.method));
    }
    s.push_str(&format!("void {function}_defaults(struct {sin} *in)\n{{\n"));
    if given.is_empty() {
        s.push_str("    (void)in;\n");
    }
    for &(k, x) in &given {
        s.push_str(&format!("    in->{} = {};\n", names.inputs[k], defaults::literal(x)));
    }
    s.push_str("}\n\n");
    s.push_str(&format!("{ret} {function}(const struct {sin} *in, struct {sout} *out)\n{{\n"));
    if n == 0 {
        s.push_str("    (void)in;\n");
    }
    if m == 0 {
        s.push_str("    (void)out;\n");
    }
    if divides {
        s.push_str("    int robotc_division = 0;\n");
    }
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        s.push_str(&checks(a));
        s.push_str(&format!("    const double {} = {};\n", names.intermediates[i], p.print(a.expr)));
    }
    match &solve {
        None => {
            for (i, a) in l.output_assignments().iter().enumerate() {
                s.push_str(&checks(a));
                s.push_str(&format!("    out->{} = {};\n", names.outputs[i], p.print(a.expr)));
            }
        }
        Some(c) => {
            for (i, a) in l.output_assignments().iter().enumerate() {
                s.push_str(&checks(a));
                s.push_str(&format!("    const double {} = {};\n", names.solve_inputs[i], p.print(a.expr)));
            }
            s.push_str(&solve_statements(c));
            if l.solve_continues() {
                s.push_str(&then_locals(l, &names, &p, &checks));
                for (i, a) in l.then_output_assignments().iter().enumerate() {
                    s.push_str(&checks(a));
                    s.push_str(&format!("    out->{} = {};\n", names.outputs[i], p.print(a.expr)));
                }
            } else {
                for (k, id) in names.outputs.iter().enumerate() {
                    s.push_str(&format!("    out->{id} = robotc_x[{k}];\n"));
                }
            }
        }
    }
    if divides {
        s.push_str("    if (robotc_division) {\n");
        for id in &names.outputs {
            s.push_str(&format!("        out->{id} = NAN;\n"));
        }
        s.push_str("    }\n");
    }
    match (solve.is_some(), divides) {
        (true, true) => s.push_str("    return robotc_status | robotc_division;\n"),
        (true, false) => s.push_str("    return robotc_status;\n"),
        (false, true) => s.push_str("    return robotc_division;\n"),
        (false, false) => {}
    }
    s.push_str("}\n\n");
    s.push_str(&format!("{ret} {function}_array(const double in[{}], double out[{}])\n{{\n", n.max(1), m.max(1)));
    s.push_str(&format!("    struct {sin} i;\n    struct {sout} o;\n"));
    if n == 0 {
        s.push_str("    (void)in;\n    i.unused_ = 0.0;\n");
    }
    for (k, id) in names.inputs.iter().enumerate() {
        s.push_str(&format!("    i.{id} = in[{k}];\n"));
    }
    if status {
        s.push_str(&format!("    const int robotc_status = {function}(&i, &o);\n"));
    } else {
        s.push_str(&format!("    {function}(&i, &o);\n"));
    }
    if m == 0 {
        s.push_str("    (void)out;\n    (void)o;\n");
    }
    for (k, id) in names.outputs.iter().enumerate() {
        s.push_str(&format!("    out[{k}] = o.{id};\n"));
    }
    if status {
        s.push_str("    return robotc_status;\n");
    }
    s.push_str("}\n");
    CCode { source_name: format!("{function}.c"), header_name, header: h, source: s, function }
}
