//! Python on `math`: a module with `INPUTS`, `UNKNOWNS`, `MAX_SOLUTIONS`, `DEFAULTS`,
//! `CONDITIONS` and one function taking the inputs as arguments (the trailing ones with a
//! default are default arguments) and returning the list of solutions, each `(q, free)`: the
//! tuple of the unknowns and the mask of the free joints (module docs of [`super`]). The list
//! is a `Solutions` (a `list`) with `failed`, the mask of the conditions that failed on some
//! path (bit k: `CONDITIONS[k]`), and `reason()`, the reason of an empty answer as `robotc
//! eval` words it ([`super::reasons`]).
//!
//! [`emit_numpy`] adds the function over arrays of poses (`--format numpy`).
//!
//! An expression that could raise (a power that overflows, the square root of a negative
//! number, the sine of an infinite root) is evaluated by `robotc_safe`, which gives NaN
//! instead: the function never raises, and a NaN is never a solution. Python has no IEEE
//! division: x/0 is NaN here where the other languages (and `ClosedForm::solve`) have ±∞, so
//! at inputs where an intermediate divides a nonzero number by 0, the count and the solutions
//! are the same but the failed condition reported may be a later check (a NaN passes a guard
//! that −∞ fails).

use robotc_symbolic::{ExprId, Graph, Node};

use super::plan::{Cond, Lit, Plan, Stmt, plan};
use super::{Program, SAME, TOLERANCE};
use crate::Source;
use crate::expr::{Lang, Printer};
use crate::names::{Namer, PYTHON_RESERVED, sanitize};

/// The helpers: NaN for an expression that raises, the wrapping, the real roots (module docs of
/// [`super`]).
const HELPERS: &str = "

def robotc_safe(f):
    \"\"\"f(), or NaN when it raises (overflow, a domain error).\"\"\"
    try:
        return f()
    except (ArithmeticError, ValueError):
        return math.nan


def robotc_wrap(x):
    \"\"\"x in (-pi, pi] (NaN when x is not finite).\"\"\"
    if not math.isfinite(x):
        return math.nan
    if -math.pi < x <= math.pi:
        return x
    y = math.fmod(x + math.pi, 2.0 * math.pi)
    if y < 0.0:
        y += 2.0 * math.pi
    y -= math.pi
    return y + 2.0 * math.pi if y <= -math.pi else y
";

const ROOTS: &str = "

def robotc_horner(c, x):
    \"\"\"p(x) and p'(x) of c[0] x^(m-1) + ... + c[m-1].\"\"\"
    p = d = 0.0
    for a in c:
        d = d * x + p
        p = p * x + a
    return p, d


def robotc_bracket(q, lo, hi, flo):
    \"\"\"The root in (lo, hi) of the monic q, which changes sign there: Newton safeguarded by bisection.\"\"\"
    x = 0.5 * (lo + hi)
    for _ in range(200):
        f, df = robotc_horner(q, x)
        if f == 0.0:
            return x
        if (f < 0.0) == (flo < 0.0):
            lo = x
        else:
            hi = x
        nxt = x - f / df if df != 0.0 else lo
        if not (lo < nxt < hi):
            nxt = 0.5 * (lo + hi)
        if abs(nxt - x) <= 1e-15 * abs(nxt) or not (hi - lo > 1e-15 * (abs(lo) + abs(hi))):
            return nxt
        x = nxt
    return x


def robotc_real_roots(c):
    \"\"\"The real roots of c[0] x^(m-1) + ... + c[m-1] (m <= 5), ascending, and 1 when leading
    coefficients within TOLERANCE * max|ci| of 0 lower the degree (a root at infinity), else 0.
    The roots of the derivatives of the monic polynomial, from the linear one up, bracket those
    of the next; a local extremum within the reach of a complex pair of imaginary part
    <= 1e-7 (1 + |x|) is a double root; each root gets two Newton steps on c; roots within
    SAME (1 + |x|) are one.\"\"\"
    scale = 0.0
    for a in c:
        if abs(a) > scale:
            scale = abs(a)
    if scale == 0.0:
        return [], 0
    start = 0
    while start < len(c) and not abs(c[start]) > TOLERANCE * scale:
        start += 1
    infinity = 1 if start > 0 else 0
    d = len(c) - 1 - start
    if d <= 0:
        return [], infinity
    a = [x / c[start] for x in c[start:]]
    crit = []
    found = []
    for j in range(1, d + 1):
        q = []
        f = bound = 1.0
        for i in range(j + 1):
            q.append(a[i] * f)
            if i < j:
                f *= (j - i) / (d - i)
            if i > 0 and abs(q[i]) + 1.0 > bound:
                bound = abs(q[i]) + 1.0
        found = []
        lo = -bound
        flo = robotc_horner(q, lo)[0]
        for k in range(len(crit) + 1):
            if k < len(crit) and not (lo < crit[k] < bound):
                continue
            hi = crit[k] if k < len(crit) else bound
            fhi = robotc_horner(q, hi)[0]
            if flo == 0.0:
                found.append(lo)
            elif fhi != 0.0 and (flo < 0.0) != (fhi < 0.0):
                found.append(robotc_bracket(q, lo, hi, flo))
            if j == d and k < len(crit) and fhi != 0.0:
                dd = 0.0
                for i in range(d - 1):
                    dd = dd * hi + q[i] * float((d - i) * (d - i - 1))
                reach = 1e-7 * (1.0 + abs(hi))
                if fhi * dd > 0.0 and 2.0 * fhi / dd <= reach * reach:
                    found.append(hi)
            lo, flo = hi, fhi
        if flo == 0.0:
            found.append(lo)
        crit = found
    roots = []
    for x in found:
        for _ in range(2):
            p, dp = robotc_horner(c[start:], x)
            if dp != 0.0:
                x -= p / dp
        if not any(abs(r - x) <= SAME * (1.0 + abs(x)) for r in roots):
            roots.append(x)
    roots.sort()
    return roots, infinity
";

/// The list of solutions with the mask of failed conditions and the reason.
const SOLUTIONS: &str = "

class Solutions(list):
    \"\"\"The solutions, each (q, free), and `failed`: the mask of the conditions that failed on
    some path (bit k: CONDITIONS[k]).\"\"\"

    def __init__(self, solutions=(), failed=0):
        super().__init__(solutions)
        self.failed = failed

    def reason(self):
        \"\"\"Why there is no solution, as `robotc eval` words it; None when there are some.\"\"\"
        if self:
            return None
        texts = [t for k, t in enumerate(CONDITIONS) if self.failed >> k & 1]
        return \"no solution: \" + \"; \".join(texts) + \" fails\" if texts else \"no branch gives a solution\"
";

/// The items of a Python tuple display (a trailing comma for one).
fn tuple(mut items: Vec<String>) -> String {
    if items.len() == 1 {
        items.push(String::new());
    }
    items.join(", ")
}

/// Whether evaluating `e` with `math` could raise: it has a power, a square root, a sine or a
/// cosine.
fn may_raise(g: &Graph, e: ExprId) -> bool {
    match g.node(e) {
        Node::Pow(..) | Node::Sqrt(_) | Node::Sin(_) | Node::Cos(_) => true,
        _ => g.children(e).into_iter().any(|c| may_raise(g, c)),
    }
}

fn cond(c: &Cond) -> String {
    match c {
        Cond::GuardHolds(x) => format!("not {x} < -TOLERANCE"),
        Cond::NotPositive(x) => format!("not {x} > 0.0"),
        Cond::Small(x) => format!("abs({x}) <= TOLERANCE"),
        Cond::NotSmall(x) => format!("not abs({x}) <= TOLERANCE"),
        Cond::Flag(x) => format!("{x} != 0"),
        Cond::Iteration(v, k) => format!("{v} == {k}"),
        Cond::IterationBelow(v, n) => format!("{v} < {n}"),
    }
}

fn block(s: &mut String, stmts: &[Stmt], depth: usize, p: &Printer<'_>, plan: &Plan) {
    let ind = "    ".repeat(depth);
    if stmts.iter().all(|st| matches!(st, Stmt::Comment(_))) {
        s.push_str(&format!("{ind}pass\n"));
    }
    for st in stmts {
        match st {
            Stmt::Comment(t) => s.push_str(&format!("{ind}# {t}\n")),
            Stmt::Let(x, e) => {
                let v = p.print(*e);
                if may_raise(p.graph, *e) {
                    s.push_str(&format!("{ind}{x} = robotc_safe(lambda: {v})\n"));
                } else {
                    s.push_str(&format!("{ind}{x} = {v}\n"));
                }
            }
            Stmt::Real(x, l) => {
                let v = match l {
                    Lit::Zero => "0.0",
                    Lit::Pi => "math.pi",
                    Lit::Infinity => "math.inf",
                };
                s.push_str(&format!("{ind}{x} = {v}\n"));
            }
            Stmt::Int(x, k) => s.push_str(&format!("{ind}{x} = {k}\n")),
            Stmt::IntCopy(x, y) | Stmt::Copy(x, y) => s.push_str(&format!("{ind}{x} = {y}\n")),
            Stmt::IntInc(x) => s.push_str(&format!("{ind}{x} += 1\n")),
            Stmt::Wrap(x, y) => s.push_str(&format!("{ind}{x} = robotc_wrap({y})\n")),
            Stmt::RootAt(x, arr, v) => s.push_str(&format!("{ind}{x} = {arr}[{v}]\n")),
            Stmt::RealRoots { coefficients, roots, count, infinity } => {
                s.push_str(&format!("{ind}{roots}, {infinity} = robotc_real_roots([{}])\n", coefficients.join(", ")));
                s.push_str(&format!("{ind}{count} = len({roots})\n"));
            }
            Stmt::If(c, a, b) => {
                s.push_str(&format!("{ind}if {}:\n", cond(c)));
                block(s, a, depth + 1, p, plan);
                if !b.is_empty() {
                    s.push_str(&format!("{ind}else:\n"));
                    block(s, b, depth + 1, p, plan);
                }
            }
            Stmt::For(v, n, body) => {
                s.push_str(&format!("{ind}for {v} in range({n}):\n"));
                block(s, body, depth + 1, p, plan);
            }
            Stmt::Continue => s.push_str(&format!("{ind}continue\n")),
            Stmt::Fail(bit) => s.push_str(&format!("{ind}robotc_failed |= {bit}\n")),
            Stmt::Leaf(masks) => {
                let u = &plan.unknowns;
                let finite: Vec<String> = u.iter().map(|x| format!("math.isfinite({x})")).collect();
                let finite = if finite.is_empty() { "True".to_string() } else { finite.join(" and ") };
                let same = plan.same(&|k, x, wrapped| {
                    if wrapped {
                        format!("abs(robotc_wrap(robotc_s[{k}] - {x})) <= SAME")
                    } else {
                        format!("abs(robotc_s[{k}] - {x}) <= SAME")
                    }
                });
                let same = if same.is_empty() { "True".to_string() } else { same.join(" and ") };
                s.push_str(&format!("{ind}if {finite} and len(robotc_q) < MAX_SOLUTIONS:\n"));
                s.push_str(&format!("{ind}    if not any({same} for robotc_s, _ in robotc_q):\n"));
                let mask = if masks.is_empty() { "0".to_string() } else { masks.join(" | ") };
                let tuple = if u.len() == 1 { format!("({},)", u[0]) } else { format!("({})", u.join(", ")) };
                s.push_str(&format!("{ind}        robotc_q.append(({tuple}, {mask}))\n"));
            }
        }
    }
}

/// The module (`{robot}_{model}.py`); `function` is the model (`pau`).
pub fn emit(prog: &Program<'_>) -> Source {
    let function = sanitize(&prog.model).to_ascii_lowercase();
    let mut reserved: Vec<&str> = PYTHON_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([function.as_str(), "UNKNOWNS", "robotc_bracket", "robotc_s", "abs", "len", "range", "any"]);
    let mut namer = Namer::new(&reserved, false);
    let plan = plan(prog, &mut namer);
    let inputs = prog.inputs();
    let names = plan.names(&inputs, &|_, id| id.to_string());
    let p = Printer { lang: Lang::Python, graph: &plan.graph, names: &names };

    let mut s = String::from("\"\"\"\n");
    for line in prog.describe(&|i| plan.inputs[i].clone()) {
        s.push_str(&format!("{}\n", line.replace('\\', "/").replace("\"\"\"", "'''")));
    }
    s.push_str("\"\"\"\n\nimport math\n\n");
    let quoted = |v: Vec<&str>| tuple(v.iter().map(|x| format!("{x:?}")).collect());
    s.push_str(&format!("INPUTS = ({})\n", quoted(inputs.iter().map(|i| i.name.as_str()).collect())));
    s.push_str(&format!("UNKNOWNS = ({})\n", quoted(prog.unknowns.iter().map(|u| u.name.as_str()).collect())));
    s.push_str(&format!("MAX_SOLUTIONS = {}\n", plan.max));
    let given: Vec<String> = crate::defaults::with_values(&inputs)
        .iter()
        .map(|&(k, x)| format!("{:?}: {}", inputs[k].name, crate::defaults::literal(x)))
        .collect();
    s.push_str(&format!("DEFAULTS = {{{}}}\n", given.join(", ")));
    let table: Vec<String> = prog.reason_table().iter().map(|t| super::reasons::quoted(t, false)).collect();
    s.push_str(&format!("CONDITIONS = ({})\n", tuple(table)));
    s.push_str(&format!("TOLERANCE = {TOLERANCE:e}\nSAME = {SAME:e}\n"));
    s.push_str(HELPERS);
    s.push_str(SOLUTIONS);
    if plan.has_roots {
        s.push_str(ROOTS);
    }
    let params = crate::defaults::arguments(&inputs, &plan.inputs);
    s.push_str(&format!("\n\ndef {function}({}):\n", params.join(", ")));
    s.push_str(&format!(
        "    \"\"\"Model {} of robot {}: the list of solutions, each (q in UNKNOWNS order, mask of the free joints).\"\"\"\n",
        prog.model, prog.robot
    ));
    s.push_str("    robotc_q = []\n    robotc_failed = 0\n");
    for x in &plan.reals {
        s.push_str(&format!("    {x} = 0.0\n"));
    }
    block(&mut s, &plan.body, 1, &p, &plan);
    s.push_str("    return Solutions(robotc_q, robotc_failed)\n");
    Source { file_name: format!("{}.py", prog.base_name()), function, text: s }
}

/// The module with, besides the function of [`emit`], `{function}_numpy` over arrays of poses
/// (`{robot}_{model}_np.py`): the inputs are broadcast together (scalars and arrays of one
/// shape S), the function of [`emit`] runs at each pose — an inverse geometric model branches
/// per pose, so the loop is Python's — and the answers are arrays: `q` of shape S + (MAX, N),
/// `count` S, `free` S + (MAX,), `failed` S (the slots after `count` are 0, never NaN).
pub fn emit_numpy(prog: &Program<'_>) -> Source {
    let scalar = emit(prog);
    let function = &scalar.function;
    let numpy = format!("{function}_numpy");
    let own = [function.as_str(), numpy.as_str(), "np", "math", "q", "count", "free", "failed", "UNKNOWNS"];
    let own = [own.as_slice(), &["len", "range", "enumerate", "float", "Solutions", "CONDITIONS"]].concat();
    let mut namer = Namer::new(&[PYTHON_RESERVED, super::plan::HELPERS, &own].concat(), false);
    let names: Vec<String> = prog.inputs().iter().map(|i| namer.fresh(&i.name)).collect();
    let params = crate::defaults::arguments(&prog.inputs(), &names);
    let mut s = scalar.text.replacen("\nimport math\n", "\nimport math\n\nimport numpy as np\n", 1);
    s.push_str(&format!("\n\ndef {numpy}({}):\n", params.join(", ")));
    s.push_str(&format!(
        "    \"\"\"{function} at every pose of the inputs broadcast together (shape S): q (S + (MAX_SOLUTIONS,\n    len(UNKNOWNS))), count (S), free (S + (MAX_SOLUTIONS,)), failed (S); the slots after count are 0.\"\"\"\n"
    ));
    s.push_str(&format!(
        "    robotc_in = np.broadcast_arrays(*[np.asarray(robotc_a, dtype=float) for robotc_a in ({},)])\n",
        names.join(", ")
    ));
    s.push_str("    robotc_shape = robotc_in[0].shape\n");
    s.push_str("    robotc_flat = [robotc_a.ravel() for robotc_a in robotc_in]\n");
    s.push_str("    robotc_m = robotc_flat[0].size if robotc_flat else 1\n");
    s.push_str("    q = np.zeros((robotc_m, MAX_SOLUTIONS, len(UNKNOWNS)))\n");
    s.push_str("    count = np.zeros(robotc_m, dtype=np.int64)\n");
    s.push_str("    free = np.zeros((robotc_m, MAX_SOLUTIONS), dtype=np.uint32)\n");
    s.push_str("    failed = np.zeros(robotc_m, dtype=np.uint64)\n");
    s.push_str("    for robotc_i in range(robotc_m):\n");
    s.push_str(&format!("        robotc_s = {function}(*[float(robotc_a[robotc_i]) for robotc_a in robotc_flat])\n"));
    s.push_str("        count[robotc_i] = len(robotc_s)\n        failed[robotc_i] = robotc_s.failed\n");
    s.push_str("        for robotc_k, (robotc_q, robotc_f) in enumerate(robotc_s):\n");
    s.push_str("            q[robotc_i, robotc_k] = robotc_q\n            free[robotc_i, robotc_k] = robotc_f\n");
    s.push_str("    return (\n        q.reshape(robotc_shape + q.shape[1:]),\n        count.reshape(robotc_shape),\n        free.reshape(robotc_shape + free.shape[1:]),\n        failed.reshape(robotc_shape),\n    )\n");
    Source { file_name: format!("{}_np.py", prog.base_name()), function: numpy, text: s }
}
