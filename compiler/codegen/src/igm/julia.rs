//! Julia: a function taking the inputs as positional arguments (the trailing ones with a
//! default are optional) and returning the `NamedTuple` `(q = Matrix MAX×N, count = Int, free =
//! Vector{UInt32}, failed = UInt64, reason)`: the solutions in `q[1:count, :]`, the masks of
//! their free joints in `free[1:count]` (module docs of [`super`]), the mask of the conditions
//! that failed on some path (bit k: entry k + 1 of `{robot}_{model}_robotc_conditions`) and the
//! reason of an empty answer as `robotc eval` words it (`nothing` when count > 0;
//! [`super::reasons`]). The wrapping and the real roots are functions of
//! the file, named after the model so that several files can be included together.

use super::plan::{Cond, Lit, Plan, Stmt, plan};
use super::reasons::quoted;
use super::{Program, SAME, TOLERANCE};
use crate::Source;
use crate::expr::{Lang, Printer};
use crate::names::{JULIA_RESERVED, Namer};

const WRAP: &str = "
\"x in (-π, π].\"
function PREFIX_wrap(x)
    -pi < x <= pi && return x
    y = rem(x + pi, 2.0 * pi)
    if y < 0.0
        y += 2.0 * pi
    end
    y -= pi
    return y <= -pi ? y + 2.0 * pi : y
end
";

const REASON: &str = "
\"The reason of an empty answer whose mask of failed conditions is `failed`, as `robotc eval` words it.\"
function PREFIX_reason(failed)
    texts = [t for (k, t) in enumerate(PREFIX_conditions) if (failed >> (k - 1)) & 1 == 1]
    return isempty(texts) ? \"no branch gives a solution\" : \"no solution: \" * join(texts, \"; \") * \" fails\"
end
";

const ROOTS: &str = "
\"p(x) and p'(x) of c[1] x^(m-1) + … + c[m] (Horner).\"
function PREFIX_horner(c, x)
    p = 0.0
    d = 0.0
    for a in c
        d = d * x + p
        p = p * x + a
    end
    return p, d
end

\"The root in (lo, hi) of the monic q, which changes sign there: Newton safeguarded by bisection.\"
function PREFIX_bracket(q, lo, hi, flo)
    x = 0.5 * (lo + hi)
    for _ in 1:200
        f, df = PREFIX_horner(q, x)
        f == 0.0 && return x
        if (f < 0.0) == (flo < 0.0)
            lo = x
        else
            hi = x
        end
        nxt = df != 0.0 ? x - f / df : lo
        if !(nxt > lo && nxt < hi)
            nxt = 0.5 * (lo + hi)
        end
        if abs(nxt - x) <= 1e-15 * abs(nxt) || !(hi - lo > 1e-15 * (abs(lo) + abs(hi)))
            return nxt
        end
        x = nxt
    end
    return x
end

\"\"\"
The real roots of c[1] x^(m-1) + … + c[m] (m ≤ 5), ascending, and 1 when leading coefficients
within TOLERANCE·max|cᵢ| of 0 lower the degree (a root at infinity), else 0. The roots of the
derivatives of the monic polynomial, from the linear one up, bracket those of the next; a local
extremum within the reach of a complex pair of imaginary part ≤ 1e-7 (1 + |x|) is a double root;
each root gets two Newton steps on c; roots within SAME (1 + |x|) are one.
\"\"\"
function PREFIX_real_roots(c)
    scale = 0.0
    for a in c
        if abs(a) > scale
            scale = abs(a)
        end
    end
    scale == 0.0 && return Float64[], 0
    start = 1
    while start <= length(c) && !(abs(c[start]) > TOL * scale)
        start += 1
    end
    infinity = start > 1 ? 1 : 0
    d = length(c) - start
    d <= 0 && return Float64[], infinity
    a = c[start:end] ./ c[start]
    crit = Float64[]
    found = Float64[]
    for j in 1:d
        q = zeros(j + 1)
        f = 1.0
        bound = 1.0
        for i in 0:j
            q[i + 1] = a[i + 1] * f
            if i < j
                f *= (j - i) / (d - i)
            end
            if i > 0 && abs(q[i + 1]) + 1.0 > bound
                bound = abs(q[i + 1]) + 1.0
            end
        end
        found = Float64[]
        lo = -bound
        flo = PREFIX_horner(q, lo)[1]
        for k in 1:length(crit) + 1
            if k <= length(crit) && !(crit[k] > lo && crit[k] < bound)
                continue
            end
            hi = k <= length(crit) ? crit[k] : bound
            fhi = PREFIX_horner(q, hi)[1]
            if flo == 0.0
                push!(found, lo)
            elseif fhi != 0.0 && (flo < 0.0) != (fhi < 0.0)
                push!(found, PREFIX_bracket(q, lo, hi, flo))
            end
            if j == d && k <= length(crit) && fhi != 0.0
                dd = 0.0
                for i in 0:d - 2
                    dd = dd * hi + q[i + 1] * ((d - i) * (d - i - 1))
                end
                reach = 1e-7 * (1.0 + abs(hi))
                if fhi * dd > 0.0 && 2.0 * fhi / dd <= reach * reach
                    push!(found, hi)
                end
            end
            lo = hi
            flo = fhi
        end
        if flo == 0.0
            push!(found, lo)
        end
        crit = found
    end
    roots = Float64[]
    for r in found
        x = r
        for _ in 1:2
            p, dp = PREFIX_horner(c[start:end], x)
            if dp != 0.0
                x -= p / dp
            end
        end
        if !any(y -> abs(y - x) <= SAME_ * (1.0 + abs(x)), roots)
            push!(roots, x)
        end
    end
    return sort(roots), infinity
end
";

fn cond(c: &Cond) -> String {
    let tol = format!("{TOLERANCE:e}");
    match c {
        Cond::GuardHolds(x) => format!("!({x} < -{tol})"),
        Cond::NotPositive(x) => format!("!({x} > 0.0)"),
        Cond::Small(x) => format!("abs({x}) <= {tol}"),
        Cond::NotSmall(x) => format!("!(abs({x}) <= {tol})"),
        Cond::Flag(x) => format!("{x} != 0"),
        Cond::Iteration(v, k) => format!("{v} == {}", k + 1),
        Cond::IterationBelow(v, n) => format!("{v} <= {n}"),
    }
}

fn block(s: &mut String, stmts: &[Stmt], depth: usize, p: &Printer<'_>, plan: &Plan, prefix: &str) {
    let ind = "    ".repeat(depth);
    for st in stmts {
        match st {
            Stmt::Comment(t) => s.push_str(&format!("{ind}# {t}\n")),
            Stmt::Let(x, e) => s.push_str(&format!("{ind}{x} = {}\n", p.print(*e))),
            Stmt::Real(x, l) => {
                let v = match l {
                    Lit::Zero => "0.0",
                    Lit::Pi => "Float64(pi)",
                    Lit::Infinity => "Inf",
                };
                s.push_str(&format!("{ind}{x} = {v}\n"));
            }
            Stmt::Int(x, k) => s.push_str(&format!("{ind}{x} = {k}\n")),
            Stmt::IntCopy(x, y) | Stmt::Copy(x, y) => s.push_str(&format!("{ind}{x} = {y}\n")),
            Stmt::IntInc(x) => s.push_str(&format!("{ind}{x} += 1\n")),
            Stmt::Wrap(x, y) => s.push_str(&format!("{ind}{x} = {prefix}_wrap({y})\n")),
            Stmt::RootAt(x, arr, v) => s.push_str(&format!("{ind}{x} = {arr}[{v}]\n")),
            Stmt::RealRoots { coefficients, roots, count, infinity } => {
                s.push_str(&format!("{ind}{roots}, {infinity} = {prefix}_real_roots([{}])\n", coefficients.join(", ")));
                s.push_str(&format!("{ind}{count} = length({roots})\n"));
            }
            Stmt::If(c, a, b) => {
                s.push_str(&format!("{ind}if {}\n", cond(c)));
                block(s, a, depth + 1, p, plan, prefix);
                if !b.is_empty() {
                    s.push_str(&format!("{ind}else\n"));
                    block(s, b, depth + 1, p, plan, prefix);
                }
                s.push_str(&format!("{ind}end\n"));
            }
            Stmt::For(v, n, body) => {
                s.push_str(&format!("{ind}for {v} in 1:{n}\n"));
                block(s, body, depth + 1, p, plan, prefix);
                s.push_str(&format!("{ind}end\n"));
            }
            Stmt::Continue => s.push_str(&format!("{ind}continue\n")),
            Stmt::Fail(bit) => s.push_str(&format!("{ind}failed |= UInt64({bit})\n")),
            Stmt::Leaf(masks) => {
                let u = &plan.unknowns;
                let finite: Vec<String> = u.iter().map(|x| format!("isfinite({x})")).collect();
                let finite = if finite.is_empty() { "true".to_string() } else { finite.join(" && ") };
                let same = plan.same(&|k, x, wrapped| {
                    if wrapped {
                        format!("abs({prefix}_wrap(q[robotc_j, {}] - {x})) <= {SAME:e}", k + 1)
                    } else {
                        format!("abs(q[robotc_j, {}] - {x}) <= {SAME:e}", k + 1)
                    }
                });
                let same = if same.is_empty() { "true".to_string() } else { same.join(" && ") };
                s.push_str(&format!("{ind}if {finite} && count < {}\n", plan.max));
                s.push_str(&format!("{ind}    if !any(robotc_j -> {same}, 1:count)\n"));
                s.push_str(&format!("{ind}        count += 1\n{ind}        q[count, :] = [{}]\n", u.join(", ")));
                let mask = if masks.is_empty() { "0".to_string() } else { masks.join(" | ") };
                s.push_str(&format!("{ind}        free[count] = UInt32({mask})\n{ind}    end\n{ind}end\n"));
            }
        }
    }
}

/// The function (`{robot}_{model}.jl`).
pub fn emit(prog: &Program<'_>) -> Source {
    let function = prog.base_name();
    let prefix = format!("{function}_robotc");
    let mut reserved: Vec<&str> = JULIA_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([
        function.as_str(),
        prefix.as_str(),
        "q",
        "count",
        "free",
        "abs",
        "rem",
        "isfinite",
        "length",
        "any",
        "zeros",
        "UInt32",
        "Float64",
        "UInt64",
        "failed",
        "reason",
        "nothing",
    ]);
    let mut namer = Namer::new(&reserved, false);
    let plan = plan(prog, &mut namer);
    let inputs = prog.inputs();
    let names = plan.names(&inputs, &|_, id| id.to_string());
    let p = Printer { lang: Lang::Julia, graph: &plan.graph, names: &names };
    let (n, max) = (prog.unknowns.len(), plan.max);
    let mut s = String::from("\"\"\"\n");
    for line in prog.describe(&|i| plan.inputs[i].clone()) {
        s.push_str(&format!("{}\n", line.replace('\\', "\\\\").replace('$', "\\$").replace("\"\"\"", "'''")));
    }
    s.push_str("\"\"\"\n");
    let params = crate::defaults::arguments(&inputs, &plan.inputs);
    s.push_str(&format!("function {function}({})\n", params.join(", ")));
    s.push_str(&format!(
        "    q = zeros({max}, {n})\n    free = zeros(UInt32, {max})\n    count = 0\n    failed = UInt64(0)\n"
    ));
    for x in &plan.reals {
        s.push_str(&format!("    {x} = 0.0\n"));
    }
    for x in &plan.ints {
        s.push_str(&format!("    {x} = 0\n"));
    }
    for (x, _) in &plan.arrays {
        s.push_str(&format!("    {x} = Float64[]\n"));
    }
    block(&mut s, &plan.body, 1, &p, &plan, &prefix);
    s.push_str(&format!(
        "    reason = count > 0 ? nothing : {prefix}_reason(failed)\n    return (q = q, count = count, free = free, failed = failed, reason = reason)\nend\n"
    ));
    let table: Vec<String> = prog.reason_table().iter().map(|t| quoted(t, true)).collect();
    s.push_str(&format!("\n\"The conditions that can fail: bit k of `failed` is entry k + 1.\"\nconst {prefix}_conditions = String[{}]\n", table.join(", ")));
    s.push_str(&REASON.replace("PREFIX", &prefix));
    s.push_str(&WRAP.replace("PREFIX", &prefix));
    if plan.has_roots {
        s.push_str(
            &ROOTS
                .replace("PREFIX", &prefix)
                .replace("TOL * scale", &format!("{TOLERANCE:e} * scale"))
                .replace("SAME_", &format!("{SAME:e}")),
        );
    }
    Source { file_name: format!("{function}.jl"), function, text: s }
}
