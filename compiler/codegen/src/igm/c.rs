//! C99: a header and a source defining
//!
//! ```c
//! #define RX90_pau_MAX 8      /* the bound on the solutions */
//! #define RX90_pau_N 6        /* the unknowns */
//! #define RX90_pau_INPUTS 14  /* SX … PZ, then the known joints and parameters */
//! #define RX90_pau_CONDITIONS 9 /* the conditions that can fail */
//! extern const char *const RX90_pau_conditions[RX90_pau_CONDITIONS + 1];
//! int RX90_pau(const double in[14], double q[8][6], unsigned free_mask[8], unsigned long long *failed);
//! int RX90_pau_reason(int count, unsigned long long failed, char *text, size_t size);
//! void RX90_pau_defaults(double in[14]);
//! ```
//!
//! The function returns the number of solutions, stored in `q[0..count)`, with the mask of
//! their free joints, and sets `*failed` (unless `failed` is NULL) to the mask of the
//! conditions that failed on some path; `_reason` writes the reason of an empty answer
//! (module docs of [`super::reasons`]) as `snprintf` would. No globals, no allocation, `<math.h>` only;
//! the real roots, the wrapping to (−π, π] and the tests are `static` routines of the source.
//! Compiles with `-std=c99 -Wall -Wextra -Werror -pedantic`; the header has `extern "C"` for
//! C++.

use super::braces::{Braces, block};
use super::plan::{Cond, Lit, Plan, plan};
use super::reasons::quoted;
use super::{Program, SAME, TOLERANCE};
use crate::c::{CPP_CLOSE, CPP_OPEN};
use crate::expr::{Lang, Printer};
use crate::names::{C_RESERVED, Namer};

/// The real-root routine (module docs of [`super`]).
const ROOTS: &str = "/* p(x) and p'(x) of c[0] x^(m-1) + ... + c[m-1] (Horner). */
static double robotc_horner(int m, const double *c, double x, double *dp)
{
    double p = 0.0, d = 0.0;
    int i;
    for (i = 0; i < m; i++) {
        d = d * x + p;
        p = p * x + c[i];
    }
    *dp = d;
    return p;
}

/* The root in (lo, hi) of the monic q of degree j, which changes sign there (f(lo) = flo):
   Newton's method safeguarded by bisection. */
static double robotc_bracket(int j, const double *q, double lo, double hi, double flo)
{
    double x = 0.5 * (lo + hi), f, df, next;
    int it;
    for (it = 0; it < 200; it++) {
        f = robotc_horner(j + 1, q, x, &df);
        if (f == 0.0) return x;
        if ((f < 0.0) == (flo < 0.0)) lo = x;
        else hi = x;
        next = df != 0.0 ? x - f / df : lo;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (fabs(next - x) <= 1e-15 * fabs(next) || !(hi - lo > 1e-15 * (fabs(lo) + fabs(hi)))) return next;
        x = next;
    }
    return x;
}

/* The real roots of c[0] x^(m-1) + ... + c[m-1] (m <= 5) into roots, ascending; returns their
   number. Leading coefficients within TOL * max|ci| of 0 lower the degree, and *infinity is
   then 1 (a root at infinity). The roots of the derivatives of the monic polynomial, from the
   linear one up, bracket those of the next; a local extremum within the reach of a complex pair
   of imaginary part <= 1e-7 (1 + |x|) is a double root; each root gets two Newton steps on c;
   roots within SAME (1 + |x|) are one. */
static int robotc_real_roots(int m, const double *c, double *roots, int *infinity)
{
    double scale = 0.0, a[5], q[5], crit[4], found[4], lo, hi, flo, fhi, f, bound, x, p, dp, dd;
    int start = 0, d, i, j, k, t, ncrit = 0, nfound = 0, n = 0;
    for (i = 0; i < m; i++)
        if (fabs(c[i]) > scale) scale = fabs(c[i]);
    *infinity = 0;
    if (scale == 0.0) return 0;
    while (start < m && !(fabs(c[start]) > TOL * scale)) start++;
    *infinity = start > 0;
    d = m - 1 - start;
    if (d <= 0) return 0;
    for (i = 0; i <= d; i++) a[i] = c[start + i] / c[start];
    for (j = 1; j <= d; j++) {
        f = 1.0;
        bound = 1.0;
        for (i = 0; i <= j; i++) {
            q[i] = a[i] * f;
            if (i < j) f *= (double)(j - i) / (double)(d - i);
            if (i > 0 && fabs(q[i]) + 1.0 > bound) bound = fabs(q[i]) + 1.0;
        }
        nfound = 0;
        lo = -bound;
        flo = robotc_horner(j + 1, q, lo, &dp);
        for (k = 0; k <= ncrit; k++) {
            if (k < ncrit && !(crit[k] > lo && crit[k] < bound)) continue;
            hi = k < ncrit ? crit[k] : bound;
            fhi = robotc_horner(j + 1, q, hi, &dp);
            if (flo == 0.0) found[nfound++] = lo;
            else if (fhi != 0.0 && (flo < 0.0) != (fhi < 0.0)) found[nfound++] = robotc_bracket(j, q, lo, hi, flo);
            if (j == d && k < ncrit && fhi != 0.0) {
                /* p'' at the extremum hi */
                dd = 0.0;
                for (i = 0; i + 2 <= d; i++) dd = dd * hi + q[i] * (double)((d - i) * (d - i - 1));
                x = 1e-7 * (1.0 + fabs(hi));
                if (fhi * dd > 0.0 && 2.0 * fhi / dd <= x * x) found[nfound++] = hi;
            }
            lo = hi;
            flo = fhi;
        }
        if (flo == 0.0) found[nfound++] = lo;
        for (i = 0; i < nfound; i++) crit[i] = found[i];
        ncrit = nfound;
    }
    for (i = 0; i < nfound; i++) {
        x = found[i];
        for (t = 0; t < 2; t++) {
            p = robotc_horner(d + 1, c + start, x, &dp);
            if (dp != 0.0) x -= p / dp;
        }
        for (k = 0; k < n; k++)
            if (fabs(roots[k] - x) <= SAME * (1.0 + fabs(x))) break;
        if (k < n) continue;
        for (k = n; k > 0 && roots[k - 1] > x; k--) roots[k] = roots[k - 1];
        roots[k] = x;
        n++;
    }
    return n;
}

";

/// `x` into (−π, π], as the models' `wrap`.
const WRAP: &str = "/* x in (-pi, pi]. */
static double robotc_wrap(double x)
{
    double y;
    if (x > -PI && x <= PI) return x;
    y = fmod(x + PI, 2.0 * PI);
    if (y < 0.0) y += 2.0 * PI;
    y -= PI;
    return y <= -PI ? y + 2.0 * PI : y;
}

";

/// Appending to the reason's text.
const REASON: &str = "/* Appends s to text (size bytes, kept terminated); *n counts the bytes the whole text needs. */
static void robotc_put(char *text, size_t size, size_t *n, const char *s)
{
    for (; *s != '\\0'; s++) {
        if (*n + 1 < size) text[*n] = *s;
        (*n)++;
    }
    if (size > 0) text[*n < size ? *n : size - 1] = '\\0';
}

";

/// The header and source (`RX90_pau.h`, `RX90_pau.c`; `{function}_defaults` sets the defaults).
pub use crate::c::CCode;

/// C's spelling of the statements.
struct C<'a> {
    p: Printer<'a>,
}

impl Braces for C<'_> {
    fn printer(&self) -> &Printer<'_> {
        &self.p
    }

    fn comment(&self, text: &str) -> String {
        format!("/* {} */", text.replace("*/", "* /"))
    }

    fn literal(&self, l: Lit) -> &'static str {
        match l {
            Lit::Zero => "0.0",
            Lit::Pi => "PI",
            Lit::Infinity => "INFINITY",
        }
    }

    fn condition(&self, c: &Cond) -> String {
        let tol = format!("{TOLERANCE:e}");
        let c = match c {
            Cond::GuardHolds(x) => format!("!({x} < -{tol})"),
            Cond::NotPositive(x) => format!("!({x} > 0.0)"),
            Cond::Small(x) => format!("fabs({x}) <= {tol}"),
            Cond::NotSmall(x) => format!("!(fabs({x}) <= {tol})"),
            Cond::Flag(x) => format!("{x} != 0"),
            Cond::Iteration(v, k) => format!("{v} == {k}"),
            Cond::IterationBelow(v, n) => format!("{v} < {n}"),
        };
        format!("({c})")
    }

    fn for_head(&self, v: &str, n: &str) -> String {
        format!("for ({v} = 0; {v} < {n}; {v}++)")
    }

    fn real_roots(&self, ind: &str, coefficients: &[String], roots: &str, count: &str, infinity: &str) -> String {
        let m = coefficients.len();
        format!(
            "{ind}{{\n{ind}    const double robotc_c[{m}] = {{{}}};\n{ind}    {count} = robotc_real_roots({m}, robotc_c, {roots}, &{infinity});\n{ind}}}\n",
            coefficients.join(", ")
        )
    }

    fn fail(&self, bit: u64) -> String {
        format!("robotc_failed |= {bit}ULL;")
    }

    fn leaf(&self, ind: &str, masks: &[String], plan: &Plan) -> String {
        let u = &plan.unknowns;
        let finite: Vec<String> = u.iter().map(|x| format!("isfinite({x})")).collect();
        let finite = if finite.is_empty() { "1".to_string() } else { finite.join(" && ") };
        let mut s = format!("{ind}if ({finite}) {{\n");
        s.push_str(&format!("{ind}    int robotc_j, robotc_new = 1;\n"));
        s.push_str(&format!("{ind}    for (robotc_j = 0; robotc_j < robotc_count; robotc_j++) {{\n"));
        let same = plan.same(&|k, x, wrapped| {
            if wrapped {
                format!("fabs(robotc_wrap(q[robotc_j][{k}] - {x})) <= SAME")
            } else {
                format!("fabs(q[robotc_j][{k}] - {x}) <= SAME")
            }
        });
        s.push_str(&format!("{ind}        if ({}) {{\n", same.join(" && ")));
        s.push_str(&format!(
            "{ind}            robotc_new = 0;\n{ind}            break;\n{ind}        }}\n{ind}    }}\n"
        ));
        s.push_str(&format!("{ind}    if (robotc_new && robotc_count < {}) {{\n", plan.max));
        for (k, x) in u.iter().enumerate() {
            s.push_str(&format!("{ind}        q[robotc_count][{k}] = {x};\n"));
        }
        let mask = if masks.is_empty() { "0".to_string() } else { masks.join(" | ") };
        s.push_str(&format!("{ind}        free_mask[robotc_count] = (unsigned)({mask});\n"));
        s.push_str(&format!("{ind}        robotc_count++;\n{ind}    }}\n{ind}}}\n"));
        s
    }
}

/// The table of conditions and the `_reason` function ([`super::reasons`]).
fn reason_function(function: &str, table: &[String]) -> String {
    let mut s = format!("const char *const {function}_conditions[{function}_CONDITIONS + 1] = {{\n");
    for t in table {
        s.push_str(&format!("    {},\n", quoted(t, false)));
    }
    s.push_str("    NULL\n};\n\n");
    s.push_str(REASON);
    s.push_str(&format!(
        "int {function}_reason(int count, unsigned long long failed, char *text, size_t size)\n{{\n    size_t n = 0;\n    int k, first = 1;\n    if (size > 0) text[0] = '\\0';\n    if (count > 0) return 0;\n    for (k = 0; k < {function}_CONDITIONS; k++) {{\n        if (!((failed >> k) & 1ULL)) continue;\n        robotc_put(text, size, &n, first ? \"no solution: \" : \"; \");\n        robotc_put(text, size, &n, {function}_conditions[k]);\n        first = 0;\n    }}\n    robotc_put(text, size, &n, first ? \"no branch gives a solution\" : \" fails\");\n    return (int)n;\n}}\n\n"
    ));
    s
}

/// The C header and source of `p`.
pub fn emit(p: &Program<'_>) -> CCode {
    let function = p.base_name();
    let mut reserved: Vec<&str> = C_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([
        "in",
        "q",
        "free_mask",
        "free",
        "PI",
        "TOL",
        "SAME",
        "INFINITY",
        "isfinite",
        "fmod",
        "pow",
        "robotc_c",
        "robotc_bracket",
        "robotc_put",
        "failed",
    ]);
    let mut namer = Namer::new(&reserved, false);
    let plan = plan(p, &mut namer);
    let inputs = p.inputs();
    let names = plan.names(&inputs, &|k, _| format!("in[{k}]"));
    let lang = C { p: Printer { lang: Lang::C, graph: &plan.graph, names: &names } };
    let (nin, n, max) = (inputs.len().max(1), p.unknowns.len().max(1), plan.max);
    let upper = function.to_ascii_uppercase();

    let mut h = String::from("/*\n");
    for line in p.describe(&|i| format!("in[{i}]")) {
        h.push_str(&format!(" * {}\n", line.replace("*/", "* /")));
    }
    h.push_str(" */\n");
    let guard = format!("ROBOTC_{upper}_H");
    h.push_str(&format!("#ifndef {guard}\n#define {guard}\n\n#include <stddef.h>\n\n{CPP_OPEN}"));
    h.push_str(&format!("/* The bound on the solutions, the unknowns, the inputs. */\n#define {function}_MAX {max}\n#define {function}_N {n}\n#define {function}_INPUTS {nin}\n\n"));
    let table = p.reason_table();
    h.push_str(&format!(
        "/* The conditions that can fail (bit k of the mask `failed`: entry k); NULL-terminated. */\n#define {function}_CONDITIONS {}\nextern const char *const {function}_conditions[{function}_CONDITIONS + 1];\n\n",
        table.len()
    ));
    h.push_str(&format!(
        "/* Every solution at the inputs `in` (the list above): the unknowns of solution k in q[k], the\n   mask of its free joints in free_mask[k]; *failed (unless NULL) the mask of the conditions that\n   failed on some path; returns the number of solutions (0: out of reach). */\nint {function}(const double in[{nin}], double q[{max}][{n}], unsigned free_mask[{max}], unsigned long long *failed);\n\n"
    ));
    h.push_str(&format!(
        "/* The reason of an answer of `count` solutions and mask `failed`, as `robotc eval` words it\n   (empty when count > 0), into text (size bytes, always terminated); returns its length. */\nint {function}_reason(int count, unsigned long long failed, char *text, size_t size);\n\n"
    ));
    let given = crate::defaults::with_values(&inputs);
    h.push_str(&format!(
        "/* Sets the inputs the spec gives a numeric value to that value ({} of them); leaves the others. */\nvoid {function}_defaults(double in[{nin}]);\n\n",
        given.len()
    ));
    h.push_str(&format!("{CPP_CLOSE}#endif /* {guard} */\n"));

    let header_name = format!("{function}.h");
    let mut s = format!(
        "/* Model {} of robot {}, generated by robotc (do not edit). See {header_name}. */\n#include <math.h>\n#include \"{header_name}\"\n\n",
        p.model, p.robot
    );
    s.push_str(&format!("#define PI 3.141592653589793\n#define TOL {TOLERANCE:e}\n#define SAME {SAME:e}\n\n"));
    if plan.prismatic.iter().any(|&p| !p) {
        s.push_str(WRAP);
    }
    if plan.has_roots {
        s.push_str(ROOTS);
    }
    s.push_str(&format!("void {function}_defaults(double in[{nin}])\n{{\n"));
    if given.is_empty() {
        s.push_str("    (void)in;\n");
    }
    for &(k, x) in &given {
        s.push_str(&format!("    in[{k}] = {}; /* {} */\n", crate::defaults::literal(x), inputs[k].name));
    }
    s.push_str("}\n\n");
    s.push_str(&reason_function(&function, &table));
    s.push_str(&format!(
        "int {function}(const double in[{nin}], double q[{max}][{n}], unsigned free_mask[{max}], unsigned long long *failed)\n{{\n"
    ));
    s.push_str("    int robotc_count = 0;\n    unsigned long long robotc_failed = 0;\n");
    for x in &plan.reals {
        s.push_str(&format!("    double {x} = 0.0;\n"));
    }
    for (x, len) in &plan.arrays {
        s.push_str(&format!("    double {x}[{len}] = {{0.0}};\n"));
    }
    for x in &plan.ints {
        s.push_str(&format!("    int {x} = 0;\n"));
    }
    for x in &plan.loops {
        s.push_str(&format!("    int {x};\n"));
    }
    if inputs.is_empty() {
        s.push_str("    (void)in;\n");
    }
    block(&mut s, &plan.body, 1, &lang, &plan);
    for x in &plan.unread {
        s.push_str(&format!("    (void){x};\n"));
    }
    s.push_str("    if (failed) *failed = robotc_failed;\n    return robotc_count;\n}\n");
    CCode { header_name, header: h, source_name: format!("{function}.c"), source: s, function }
}
