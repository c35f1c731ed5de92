//! MATLAB / Octave: a function file `{robot}_{model}.m`,
//! `function [q, count, free, failed, reason] = RX90_pau(SX, SY, …, D3)`: `q` is MAX×N (the
//! rows after `count` zero), `free` MAX×1, the masks of the free joints (module docs of
//! [`super`]); `failed` (`uint64`) the mask of the conditions that failed on some path, and
//! `reason` the reason of an empty answer as `robotc eval` words it (`''` when count > 0;
//! [`super::reasons`]). The wrapping
//! and the real roots are subfunctions of the file. Scalar inputs.

use super::plan::{Cond, Lit, Plan, Stmt, plan};
use super::{Program, SAME, TOLERANCE};
use crate::Source;
use crate::expr::{Lang, Printer};
use crate::names::{MATLAB_RESERVED, Namer};

const HELPERS: &str = "
function y = robotc_wrap(x)
  % x in (-pi, pi].
  if x > -pi && x <= pi
    y = x;
    return;
  end
  y = rem(x + pi, 2 * pi);
  if y < 0
    y = y + 2 * pi;
  end
  y = y - pi;
  if y <= -pi
    y = y + 2 * pi;
  end
end
";

const ROOTS: &str = "
function [p, d] = robotc_horner(c, x)
  % p(x) and p'(x) of c(1) x^(m-1) + ... + c(m).
  p = 0;
  d = 0;
  for i = 1:numel(c)
    d = d * x + p;
    p = p * x + c(i);
  end
end

function x = robotc_bracket(q, lo, hi, flo)
  % The root in (lo, hi) of the monic q, which changes sign there: Newton safeguarded by bisection.
  x = 0.5 * (lo + hi);
  for it = 1:200
    [f, df] = robotc_horner(q, x);
    if f == 0
      return;
    end
    if (f < 0) == (flo < 0)
      lo = x;
    else
      hi = x;
    end
    if df ~= 0
      nxt = x - f / df;
    else
      nxt = lo;
    end
    if ~(nxt > lo && nxt < hi)
      nxt = 0.5 * (lo + hi);
    end
    if abs(nxt - x) <= 1e-15 * abs(nxt) || ~(hi - lo > 1e-15 * (abs(lo) + abs(hi)))
      x = nxt;
      return;
    end
    x = nxt;
  end
end

function [roots, infinity] = robotc_real_roots(c)
  % The real roots of c(1) x^(m-1) + ... + c(m) (m <= 5), ascending, and 1 when leading
  % coefficients within TOLERANCE * max|ci| of 0 lower the degree (a root at infinity). The roots
  % of the derivatives of the monic polynomial, from the linear one up, bracket those of the
  % next; a local extremum within the reach of a complex pair of imaginary part <= 1e-7 (1 + |x|)
  % is a double root; each root gets two Newton steps on c; roots within SAME (1 + |x|) are one.
  roots = zeros(1, 0);
  infinity = 0;
  scale = 0;
  for i = 1:numel(c)
    if abs(c(i)) > scale
      scale = abs(c(i));
    end
  end
  if scale == 0
    return;
  end
  start = 1;
  while start <= numel(c) && ~(abs(c(start)) > TOLERANCE * scale)
    start = start + 1;
  end
  infinity = double(start > 1);
  d = numel(c) - start;
  if d <= 0
    return;
  end
  a = c(start:end) / c(start);
  crit = zeros(1, 0);
  found = zeros(1, 0);
  for j = 1:d
    q = zeros(1, j + 1);
    f = 1;
    bound = 1;
    for i = 0:j
      q(i + 1) = a(i + 1) * f;
      if i < j
        f = f * (j - i) / (d - i);
      end
      if i > 0 && abs(q(i + 1)) + 1 > bound
        bound = abs(q(i + 1)) + 1;
      end
    end
    found = zeros(1, 0);
    lo = -bound;
    flo = robotc_horner(q, lo);
    for k = 1:numel(crit) + 1
      if k <= numel(crit) && ~(crit(k) > lo && crit(k) < bound)
        continue;
      end
      if k <= numel(crit)
        hi = crit(k);
      else
        hi = bound;
      end
      fhi = robotc_horner(q, hi);
      if flo == 0
        found(end + 1) = lo;
      elseif fhi ~= 0 && (flo < 0) ~= (fhi < 0)
        found(end + 1) = robotc_bracket(q, lo, hi, flo);
      end
      if j == d && k <= numel(crit) && fhi ~= 0
        dd = 0;
        for i = 0:d - 2
          dd = dd * hi + q(i + 1) * (d - i) * (d - i - 1);
        end
        reach = 1e-7 * (1 + abs(hi));
        if fhi * dd > 0 && 2 * fhi / dd <= reach * reach
          found(end + 1) = hi;
        end
      end
      lo = hi;
      flo = fhi;
    end
    if flo == 0
      found(end + 1) = lo;
    end
    crit = found;
  end
  for i = 1:numel(found)
    x = found(i);
    for t = 1:2
      [p, dp] = robotc_horner(c(start:end), x);
      if dp ~= 0
        x = x - p / dp;
      end
    end
    if ~any(abs(roots - x) <= SAME * (1 + abs(x)))
      roots(end + 1) = x;
    end
  end
  roots = sort(roots);
end
";

/// The reason of an empty answer from `failed` and the table `robotc_conditions`.
const REASON: &str = "  reason = '';
  if count == 0
    robotc_texts = {};
    for robotc_k = 1:numel(robotc_conditions)
      if bitand(failed, bitshift(uint64(1), robotc_k - 1)) ~= 0
        robotc_texts{end + 1} = robotc_conditions{robotc_k};
      end
    end
    if isempty(robotc_texts)
      reason = 'no branch gives a solution';
    else
      reason = ['no solution: ', strjoin(robotc_texts, '; '), ' fails'];
    end
  end
";

fn cond(c: &Cond) -> String {
    match c {
        Cond::GuardHolds(x) => format!("~({x} < -TOLERANCE)"),
        Cond::NotPositive(x) => format!("~({x} > 0)"),
        Cond::Small(x) => format!("abs({x}) <= TOLERANCE"),
        Cond::NotSmall(x) => format!("~(abs({x}) <= TOLERANCE)"),
        Cond::Flag(x) => format!("{x} ~= 0"),
        Cond::Iteration(v, k) => format!("{v} == {}", k + 1),
        Cond::IterationBelow(v, n) => format!("{v} <= {n}"),
    }
}

fn block(s: &mut String, stmts: &[Stmt], depth: usize, p: &Printer<'_>, plan: &Plan) {
    let ind = "  ".repeat(depth);
    for st in stmts {
        match st {
            Stmt::Comment(t) => s.push_str(&format!("{ind}% {t}\n")),
            Stmt::Let(x, e) => s.push_str(&format!("{ind}{x} = {};\n", p.print(*e))),
            Stmt::Real(x, l) => {
                let v = match l {
                    Lit::Zero => "0",
                    Lit::Pi => "pi",
                    Lit::Infinity => "Inf",
                };
                s.push_str(&format!("{ind}{x} = {v};\n"));
            }
            Stmt::Int(x, k) => s.push_str(&format!("{ind}{x} = {k};\n")),
            Stmt::IntCopy(x, y) | Stmt::Copy(x, y) => s.push_str(&format!("{ind}{x} = {y};\n")),
            Stmt::IntInc(x) => s.push_str(&format!("{ind}{x} = {x} + 1;\n")),
            Stmt::Wrap(x, y) => s.push_str(&format!("{ind}{x} = robotc_wrap({y});\n")),
            Stmt::RootAt(x, arr, v) => s.push_str(&format!("{ind}{x} = {arr}({v});\n")),
            Stmt::RealRoots { coefficients, roots, count, infinity } => {
                s.push_str(&format!(
                    "{ind}[{roots}, {infinity}] = robotc_real_roots([{}]);\n",
                    coefficients.join(", ")
                ));
                s.push_str(&format!("{ind}{count} = numel({roots});\n"));
            }
            Stmt::If(c, a, b) => {
                s.push_str(&format!("{ind}if {}\n", cond(c)));
                block(s, a, depth + 1, p, plan);
                if !b.is_empty() {
                    s.push_str(&format!("{ind}else\n"));
                    block(s, b, depth + 1, p, plan);
                }
                s.push_str(&format!("{ind}end\n"));
            }
            Stmt::For(v, n, body) => {
                s.push_str(&format!("{ind}for {v} = 1:{n}\n"));
                block(s, body, depth + 1, p, plan);
                s.push_str(&format!("{ind}end\n"));
            }
            Stmt::Continue => s.push_str(&format!("{ind}continue;\n")),
            Stmt::Fail(bit) => s.push_str(&format!("{ind}failed = bitor(failed, uint64({bit}));\n")),
            Stmt::Leaf(masks) => {
                let u = &plan.unknowns;
                let finite: Vec<String> = u.iter().map(|x| format!("isfinite({x})")).collect();
                let finite = if finite.is_empty() { "true".to_string() } else { finite.join(" && ") };
                s.push_str(&format!("{ind}if {finite}\n{ind}  robotc_new = true;\n{ind}  for robotc_j = 1:count\n"));
                let same = plan.same(&|k, x, wrapped| {
                    if wrapped {
                        format!("abs(robotc_wrap(q(robotc_j, {}) - {x})) <= SAME", k + 1)
                    } else {
                        format!("abs(q(robotc_j, {}) - {x}) <= SAME", k + 1)
                    }
                });
                let same = if same.is_empty() { "true".to_string() } else { same.join(" && ") };
                s.push_str(&format!(
                    "{ind}    if {same}\n{ind}      robotc_new = false;\n{ind}      break;\n{ind}    end\n{ind}  end\n"
                ));
                s.push_str(&format!("{ind}  if robotc_new && count < {}\n{ind}    count = count + 1;\n", plan.max));
                s.push_str(&format!("{ind}    q(count, :) = [{}];\n", u.join(", ")));
                let mask = masks.iter().fold("0".to_string(), |acc, m| format!("bitor({acc}, {m})"));
                s.push_str(&format!("{ind}    free(count) = {mask};\n{ind}  end\n{ind}end\n"));
            }
        }
    }
}

/// The function file (`{robot}_{model}.m`).
pub fn emit(prog: &Program<'_>) -> Source {
    let function = prog.base_name();
    let mut reserved: Vec<&str> = MATLAB_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([
        function.as_str(),
        "q",
        "count",
        "free",
        "robotc_bracket",
        "robotc_horner",
        "abs",
        "rem",
        "isfinite",
        "numel",
        "bitor",
        "zeros",
        "failed",
        "reason",
        "robotc_conditions",
        "robotc_texts",
        "bitand",
        "bitshift",
        "uint64",
        "strjoin",
        "isempty",
    ]);
    let mut namer = Namer::new(&reserved, false);
    let plan = plan(prog, &mut namer);
    let inputs = prog.inputs();
    let names = plan.names(&inputs, &|_, id| id.to_string());
    let p = Printer { lang: Lang::Matlab, graph: &plan.graph, names: &names };
    let (n, max) = (prog.unknowns.len(), plan.max);
    let mut s = format!("function [q, count, free, failed, reason] = {function}({})\n", plan.inputs.join(", "));
    s.push_str(&format!("%{}  Model {} of robot {}.\n", function.to_ascii_uppercase(), prog.model, prog.robot));
    for line in prog.describe(&|i| plan.inputs[i].clone()) {
        s.push_str(&format!("%   {line}\n"));
    }
    s.push_str(&format!("  TOLERANCE = {TOLERANCE:e};\n  SAME = {SAME:e};\n"));
    s.push_str(&format!("  q = zeros({max}, {n});\n  free = zeros({max}, 1);\n  count = 0;\n  failed = uint64(0);\n"));
    for x in &plan.reals {
        s.push_str(&format!("  {x} = 0;\n"));
    }
    block(&mut s, &plan.body, 1, &p, &plan);
    let table: Vec<String> = prog.reason_table().iter().map(|t| format!("'{}'", t.replace('\'', "''"))).collect();
    s.push_str(&format!("  robotc_conditions = {{{}}};\n", table.join(", ")));
    s.push_str(REASON);
    s.push_str("end\n");
    s.push_str(HELPERS);
    if plan.has_roots {
        s.push_str(&ROOTS.replace("TOLERANCE", &format!("{TOLERANCE:e}")).replace("SAME", &format!("{SAME:e}")));
    }
    Source { file_name: format!("{function}.m"), function, text: s }
}
