//! Rust: a module with `INPUT_NAMES`, `UNKNOWN_NAMES`, `MAX_SOLUTIONS`, `DEFAULTS` and
//!
//! ```rust,ignore
//! pub struct Solutions { pub q: [[f64; N]; MAX], pub free: [u32; MAX], pub count: usize, pub failed: u64 }
//! pub fn pau(inp: &[f64; NIN]) -> Solutions
//! ```
//!
//! `q[..count]` are the solutions, `free[k]` the mask of solution k's free joints, `failed` the
//! mask of the conditions that failed on some path (bit k: `CONDITIONS[k]`; module docs of
//! [`super`] and [`super::reasons`]); `Solutions::failed_conditions` lists their texts and, on
//! `std`, `Solutions::reason` gives the reason of an empty answer as `robotc eval` words it. No allocation, no `unsafe`; with [`RustMath::Libm`] every function is a
//! `libm::` call, so the module compiles in a `#![no_std]` crate that depends on `libm`.

use super::braces::{Braces, block};
use super::plan::{Cond, Lit, Plan, plan};
use super::{Program, SAME, TOLERANCE};
use crate::Source;
use crate::expr::{Lang, Printer};
use crate::names::{Namer, RUST_RESERVED, sanitize};
use crate::rust::RustMath;

/// The real-root routine (module docs of [`super`]); `FMOD`… are the language's functions.
const ROOTS: &str = "/// p(x) and p'(x) of c[0] x^(m-1) + … + c[m-1] (Horner).
fn robotc_horner(c: &[f64], x: f64) -> (f64, f64) {
    let (mut p, mut d) = (0.0, 0.0);
    for &a in c {
        d = d * x + p;
        p = p * x + a;
    }
    (p, d)
}

/// The root in (lo, hi) of the monic q, which changes sign there (q(lo) = flo): Newton's method
/// safeguarded by bisection.
fn robotc_bracket(q: &[f64], mut lo: f64, mut hi: f64, flo: f64) -> f64 {
    let mut x = 0.5 * (lo + hi);
    for _ in 0..200 {
        let (f, df) = robotc_horner(q, x);
        if f == 0.0 {
            return x;
        }
        if (f < 0.0) == (flo < 0.0) {
            lo = x;
        } else {
            hi = x;
        }
        let mut next = if df != 0.0 { x - f / df } else { lo };
        if !(next > lo && next < hi) {
            next = 0.5 * (lo + hi);
        }
        if robotc_abs(next - x) <= 1e-15 * robotc_abs(next) || !(hi - lo > 1e-15 * (robotc_abs(lo) + robotc_abs(hi))) {
            return next;
        }
        x = next;
    }
    x
}

/// The real roots of c[0] x^(m-1) + … + c[m-1] (m ≤ 5) into `roots`, ascending; returns their
/// number, and sets `infinity` to 1 when leading coefficients within TOLERANCE·max|cᵢ| of 0
/// lower the degree. The roots of the derivatives of the monic polynomial, from the linear one
/// up, bracket those of the next; a local extremum within the reach of a complex pair of
/// imaginary part ≤ 1e-7·(1 + |x|) is a double root; each root gets two Newton steps on c;
/// roots within SAME·(1 + |x|) are one.
fn robotc_real_roots(c: &[f64], roots: &mut [f64], infinity: &mut usize) -> usize {
    let m = c.len();
    let mut scale = 0.0;
    for &a in c {
        if robotc_abs(a) > scale {
            scale = robotc_abs(a);
        }
    }
    *infinity = 0;
    if scale == 0.0 {
        return 0;
    }
    let mut start = 0;
    while start < m && !(robotc_abs(c[start]) > TOLERANCE * scale) {
        start += 1;
    }
    *infinity = usize::from(start > 0);
    if start + 1 >= m {
        return 0;
    }
    let d = m - 1 - start;
    let mut a = [0.0; 5];
    for i in 0..=d {
        a[i] = c[start + i] / c[start];
    }
    let (mut crit, mut found) = ([0.0; 4], [0.0; 4]);
    let (mut ncrit, mut nfound) = (0, 0);
    for j in 1..=d {
        let mut q = [0.0; 5];
        let (mut f, mut bound) = (1.0, 1.0);
        for i in 0..=j {
            q[i] = a[i] * f;
            if i < j {
                f *= (j - i) as f64 / (d - i) as f64;
            }
            if i > 0 && robotc_abs(q[i]) + 1.0 > bound {
                bound = robotc_abs(q[i]) + 1.0;
            }
        }
        let q = &q[..=j];
        nfound = 0;
        let mut lo = -bound;
        let mut flo = robotc_horner(q, lo).0;
        for k in 0..=ncrit {
            if k < ncrit && !(crit[k] > lo && crit[k] < bound) {
                continue;
            }
            let hi = if k < ncrit { crit[k] } else { bound };
            let fhi = robotc_horner(q, hi).0;
            if flo == 0.0 {
                found[nfound] = lo;
                nfound += 1;
            } else if fhi != 0.0 && (flo < 0.0) != (fhi < 0.0) {
                found[nfound] = robotc_bracket(q, lo, hi, flo);
                nfound += 1;
            }
            if j == d && k < ncrit && fhi != 0.0 {
                // p'' at the extremum hi
                let mut dd = 0.0;
                for i in 0..d.saturating_sub(1) {
                    dd = dd * hi + q[i] * ((d - i) * (d - i - 1)) as f64;
                }
                let reach = 1e-7 * (1.0 + robotc_abs(hi));
                if fhi * dd > 0.0 && 2.0 * fhi / dd <= reach * reach {
                    found[nfound] = hi;
                    nfound += 1;
                }
            }
            lo = hi;
            flo = fhi;
        }
        if flo == 0.0 {
            found[nfound] = lo;
            nfound += 1;
        }
        crit[..nfound].copy_from_slice(&found[..nfound]);
        ncrit = nfound;
    }
    let mut n = 0;
    for &root in &found[..nfound] {
        let mut x = root;
        for _ in 0..2 {
            let (p, dp) = robotc_horner(&c[start..], x);
            if dp != 0.0 {
                x -= p / dp;
            }
        }
        if roots[..n].iter().any(|&r| robotc_abs(r - x) <= SAME * (1.0 + robotc_abs(x))) {
            continue;
        }
        let mut k = n;
        while k > 0 && roots[k - 1] > x {
            roots[k] = roots[k - 1];
            k -= 1;
        }
        roots[k] = x;
        n += 1;
    }
    n
}

";

/// Rust's spelling of the statements.
struct R<'a> {
    p: Printer<'a>,
}

impl Braces for R<'_> {
    fn printer(&self) -> &Printer<'_> {
        &self.p
    }

    fn comment(&self, text: &str) -> String {
        format!("// {text}")
    }

    fn literal(&self, l: Lit) -> &'static str {
        match l {
            Lit::Zero => "0.0",
            Lit::Pi => "PI",
            Lit::Infinity => "f64::INFINITY",
        }
    }

    fn condition(&self, c: &Cond) -> String {
        match c {
            Cond::GuardHolds(x) => format!("!({x} < -TOLERANCE)"),
            Cond::NotPositive(x) => format!("!({x} > 0.0)"),
            Cond::Small(x) => format!("robotc_abs({x}) <= TOLERANCE"),
            Cond::NotSmall(x) => format!("!(robotc_abs({x}) <= TOLERANCE)"),
            Cond::Flag(x) => format!("{x} != 0"),
            Cond::Iteration(v, k) => format!("{v} == {k}"),
            Cond::IterationBelow(v, n) => format!("{v} < {n}"),
        }
    }

    fn for_head(&self, v: &str, n: &str) -> String {
        format!("for {v} in 0..{n}")
    }

    fn real_roots(&self, ind: &str, coefficients: &[String], roots: &str, count: &str, infinity: &str) -> String {
        format!("{ind}{count} = robotc_real_roots(&[{}], &mut {roots}, &mut {infinity});\n", coefficients.join(", "))
    }

    fn fail(&self, bit: u64) -> String {
        format!("robotc_out.failed |= {bit};")
    }

    fn leaf(&self, ind: &str, masks: &[String], plan: &Plan) -> String {
        let u = &plan.unknowns;
        let finite: Vec<String> = u.iter().map(|x| format!("{x}.is_finite()")).collect();
        let finite = if finite.is_empty() { "true".to_string() } else { finite.join(" && ") };
        let mut s = format!("{ind}if {finite} {{\n");
        let same = plan.same(&|k, x, wrapped| {
            if wrapped {
                format!("robotc_abs(robotc_wrap(s[{k}] - {x})) <= SAME")
            } else {
                format!("robotc_abs(s[{k}] - {x}) <= SAME")
            }
        });
        let same = if same.is_empty() { "true".to_string() } else { same.join(" && ") };
        s.push_str(&format!("{ind}    let robotc_new = !robotc_out.q[..robotc_out.count].iter().any(|s| {same});\n"));
        s.push_str(&format!("{ind}    if robotc_new && robotc_out.count < MAX_SOLUTIONS {{\n"));
        s.push_str(&format!("{ind}        robotc_out.q[robotc_out.count] = [{}];\n", u.join(", ")));
        let mask = if masks.is_empty() { "0".to_string() } else { masks.join(" | ") };
        s.push_str(&format!("{ind}        robotc_out.free[robotc_out.count] = ({mask}) as u32;\n"));
        s.push_str(&format!("{ind}        robotc_out.count += 1;\n{ind}    }}\n{ind}}}\n"));
        s
    }
}

/// The module (`{robot}_{model}.rs`) with the functions of `math`; `function` is the model
/// (`pau`).
pub fn emit(prog: &Program<'_>, math: RustMath) -> Source {
    let function = sanitize(&prog.model).to_ascii_lowercase();
    let mut reserved: Vec<&str> = RUST_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([function.as_str(), "PI", "robotc_bracket", "s"]);
    let mut namer = Namer::new(&reserved, false);
    let plan = plan(prog, &mut namer);
    let inputs = prog.inputs();
    let names = plan.names(&inputs, &|k, _| format!("inp[{k}]"));
    let lang = if math == RustMath::Libm { Lang::RustLibm } else { Lang::Rust };
    let r = R { p: Printer { lang, graph: &plan.graph, names: &names } };
    let (nin, n, max) = (inputs.len(), prog.unknowns.len(), plan.max);

    let mut s = String::new();
    for line in prog.describe(&|i| format!("inp[{i}]")) {
        s.push_str(&format!("//! {line}\n"));
    }
    if math == RustMath::Libm {
        s.push_str("//! Variant: no_std. Functions are `libm::` calls and nothing needs std or alloc; it needs\n");
        s.push_str("//! `libm = \"0.2\"` in the crate's Cargo.toml `[dependencies]`.\n");
    }
    s.push_str("\n#![allow(dead_code, non_snake_case, non_upper_case_globals, unused_parens, unused_assignments, unused_variables, unused_mut, clippy::all, clippy::pedantic)]\n\n");
    let quoted = |v: Vec<&str>| v.iter().map(|x| format!("{x:?}")).collect::<Vec<_>>().join(", ");
    s.push_str(&format!(
        "/// The input names, in input order.\npub const INPUT_NAMES: [&str; {nin}] = [{}];\n\n",
        quoted(inputs.iter().map(|i| i.name.as_str()).collect())
    ));
    s.push_str(&format!(
        "/// The unknowns, in the order of a solution.\npub const UNKNOWN_NAMES: [&str; {n}] = [{}];\n\n",
        quoted(prog.unknowns.iter().map(|u| u.name.as_str()).collect())
    ));
    s.push_str(&format!("/// The bound on the solutions (their number in general position).\npub const MAX_SOLUTIONS: usize = {max};\n\n"));
    let given = crate::defaults::with_values(&inputs);
    let pairs: Vec<String> = given.iter().map(|&(k, x)| format!("({k}, {})", crate::defaults::literal(x))).collect();
    s.push_str(&format!(
        "/// The inputs the spec gives a numeric value, `(index, value)`.\npub const DEFAULTS: [(usize, f64); {}] = [{}];\n\n",
        given.len(),
        pairs.join(", ")
    ));
    let table = prog.reason_table();
    let texts: Vec<String> = table.iter().map(|t| format!("{t:?}")).collect();
    s.push_str(&format!(
        "/// The conditions that can fail: bit k of `Solutions::failed` is entry k.\npub const CONDITIONS: [&str; {}] = [{}];\n\n",
        table.len(),
        texts.join(", ")
    ));
    s.push_str(&format!(
        "/// The solutions: `q[..count]`, and `free[k]`, the mask of the free joints of solution k (bit j:\n/// unknown j is free, reported at 0); `failed`, the mask of the conditions that failed on some\n/// path (bit k: `CONDITIONS[k]`).\n#[derive(Clone, Copy, Debug, PartialEq)]\npub struct Solutions {{\n    pub q: [[f64; {n}]; {max}],\n    pub free: [u32; {max}],\n    pub count: usize,\n    pub failed: u64,\n}}\n\n"
    ));
    s.push_str("impl Solutions {\n    /// The texts of the conditions that failed, in `CONDITIONS` order.\n    pub fn failed_conditions(&self) -> impl Iterator<Item = &'static str> + '_ {\n        CONDITIONS.iter().enumerate().filter(move |(k, _)| self.failed >> k & 1 == 1).map(|(_, t)| *t)\n    }\n");
    if math == RustMath::Std {
        s.push_str("\n    /// Why there is no solution, as `robotc eval` words it; `None` when there are some.\n    pub fn reason(&self) -> Option<String> {\n        if self.count > 0 {\n            return None;\n        }\n        let texts: Vec<&str> = self.failed_conditions().collect();\n        Some(if texts.is_empty() {\n            \"no branch gives a solution\".to_string()\n        } else {\n            format!(\"no solution: {} fails\", texts.join(\"; \"))\n        })\n    }\n");
    }
    s.push_str("}\n\n");
    s.push_str(&format!(
        "const PI: f64 = 3.141592653589793;\nconst TOLERANCE: f64 = {TOLERANCE:e};\nconst SAME: f64 = {SAME:e};\n\n"
    ));
    s.push_str("fn robotc_abs(x: f64) -> f64 {\n    if x < 0.0 { -x } else { x }\n}\n\n");
    let fmod = if math == RustMath::Libm { "libm::fmod(x + PI, 2.0 * PI)" } else { "(x + PI) % (2.0 * PI)" };
    s.push_str(&format!(
        "/// x in (−π, π].\nfn robotc_wrap(x: f64) -> f64 {{\n    if x > -PI && x <= PI {{\n        return x;\n    }}\n    let mut y = {fmod};\n    if y < 0.0 {{\n        y += 2.0 * PI;\n    }}\n    y -= PI;\n    if y <= -PI {{ y + 2.0 * PI }} else {{ y }}\n}}\n\n"
    ));
    if plan.has_roots {
        s.push_str(ROOTS);
    }
    s.push_str(&format!("/// Every solution at the inputs (`INPUT_NAMES` order).\npub fn {function}(inp: &[f64; {nin}]) -> Solutions {{\n"));
    s.push_str(&format!(
        "    let mut robotc_out = Solutions {{ q: [[0.0; {n}]; {max}], free: [0; {max}], count: 0, failed: 0 }};\n"
    ));
    for x in &plan.reals {
        s.push_str(&format!("    let mut {x}: f64 = 0.0;\n"));
    }
    for (x, len) in &plan.arrays {
        s.push_str(&format!("    let mut {x} = [0.0f64; {len}];\n"));
    }
    for x in &plan.ints {
        s.push_str(&format!("    let mut {x}: usize = 0;\n"));
    }
    block(&mut s, &plan.body, 1, &r, &plan);
    s.push_str("    robotc_out\n}\n");
    Source { file_name: format!("{}.rs", prog.base_name()), function, text: s }
}
