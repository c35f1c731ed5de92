//! Fortran 90: a module `{robot}_{model}_mod` with one public subroutine
//! `{robot}_{model}(inp, q, nsol, free, failed)`: `real(8), intent(in) :: inp(NIN)` (the inputs
//! in the order of the comment block), `real(8), intent(out) :: q(MAX, N)`, `integer,
//! intent(out) :: nsol, free(MAX)` (the masks of the free joints; module docs of [`super`]),
//! `integer(8), intent(out) :: failed`, the mask of the conditions that failed on some path
//! (bit k: entry k + 1 of the public parameter `{robot}_{model}_conditions`, the texts padded
//! with blanks; [`super::reasons`]). The wrapping and
//! the real roots are module procedures.

use super::plan::{Cond, Lit, Plan, Stmt, plan};
use super::{Program, SAME, TOLERANCE};
use crate::Source;
use crate::expr::{Lang, Printer};
use crate::fortran::continued;
use crate::names::{FORTRAN_RESERVED, Namer};

const WRAP: &str = "
  ! x in (-pi, pi].
  pure function robotc_wrap(x) result(y)
    real(8), intent(in) :: x
    real(8) :: y
    if (x > -robotc_pi .and. x <= robotc_pi) then
      y = x
      return
    end if
    y = mod(x + robotc_pi, 2.0d0 * robotc_pi)
    if (y < 0.0d0) y = y + 2.0d0 * robotc_pi
    y = y - robotc_pi
    if (y <= -robotc_pi) y = y + 2.0d0 * robotc_pi
  end function robotc_wrap
";

const ROOTS: &str = "
  ! p(x) and p'(x) of c(1) x^(m-1) + ... + c(m) (Horner).
  pure subroutine robotc_horner(m, c, x, p, d)
    integer, intent(in) :: m
    real(8), intent(in) :: c(m), x
    real(8), intent(out) :: p, d
    integer :: i
    p = 0.0d0
    d = 0.0d0
    do i = 1, m
      d = d * x + p
      p = p * x + c(i)
    end do
  end subroutine robotc_horner

  ! The root in (lo, hi) of the monic q of degree j, which changes sign there (q(lo) = flo):
  ! Newton's method safeguarded by bisection.
  pure function robotc_bracket(j, q, lo0, hi0, flo) result(x)
    integer, intent(in) :: j
    real(8), intent(in) :: q(j + 1), lo0, hi0, flo
    real(8) :: x, lo, hi, f, df, nxt
    integer :: it
    lo = lo0
    hi = hi0
    x = 0.5d0 * (lo + hi)
    do it = 1, 200
      call robotc_horner(j + 1, q, x, f, df)
      if (f == 0.0d0) return
      if ((f < 0.0d0) .eqv. (flo < 0.0d0)) then
        lo = x
      else
        hi = x
      end if
      if (df /= 0.0d0) then
        nxt = x - f / df
      else
        nxt = lo
      end if
      if (.not. (nxt > lo .and. nxt < hi)) nxt = 0.5d0 * (lo + hi)
      if (abs(nxt - x) <= 1.0d-15 * abs(nxt) .or. .not. (hi - lo > 1.0d-15 * (abs(lo) + abs(hi)))) then
        x = nxt
        return
      end if
      x = nxt
    end do
  end function robotc_bracket

  ! The real roots of c(1) x^(m-1) + ... + c(m) (m <= 5) into roots(1:n), ascending; infinity = 1
  ! when leading coefficients within TOLERANCE * max|ci| of 0 lower the degree (a root at
  ! infinity). The roots of the derivatives of the monic polynomial, from the linear one up,
  ! bracket those of the next; a local extremum within the reach of a complex pair of imaginary
  ! part <= 1e-7 (1 + |x|) is a double root; each root gets two Newton steps on c; roots within
  ! SAME (1 + |x|) are one.
  pure subroutine robotc_real_roots(m, c, roots, n, infinity)
    integer, intent(in) :: m
    real(8), intent(in) :: c(m)
    real(8), intent(out) :: roots(max(m - 1, 1))
    integer, intent(out) :: n, infinity
    real(8) :: scale, a(5), q(5), crit(4), found(4), lo, hi, flo, fhi, f, bound, x, p, dp, dd, reach
    integer :: start, d, i, j, k, t, ncrit, nfound
    n = 0
    infinity = 0
    roots = 0.0d0
    ncrit = 0
    nfound = 0
    scale = 0.0d0
    do i = 1, m
      if (abs(c(i)) > scale) scale = abs(c(i))
    end do
    if (scale == 0.0d0) return
    start = 1
    do while (start <= m)
      if (abs(c(start)) > TOLERANCE * scale) exit
      start = start + 1
    end do
    if (start > 1) infinity = 1
    d = m - start
    if (d <= 0) return
    do i = 0, d
      a(i + 1) = c(start + i) / c(start)
    end do
    do j = 1, d
      f = 1.0d0
      bound = 1.0d0
      do i = 0, j
        q(i + 1) = a(i + 1) * f
        if (i < j) f = f * real(j - i, 8) / real(d - i, 8)
        if (i > 0 .and. abs(q(i + 1)) + 1.0d0 > bound) bound = abs(q(i + 1)) + 1.0d0
      end do
      nfound = 0
      lo = -bound
      call robotc_horner(j + 1, q, lo, flo, dp)
      do k = 1, ncrit + 1
        if (k <= ncrit) then
          if (.not. (crit(k) > lo .and. crit(k) < bound)) cycle
          hi = crit(k)
        else
          hi = bound
        end if
        call robotc_horner(j + 1, q, hi, fhi, dp)
        if (flo == 0.0d0) then
          nfound = nfound + 1
          found(nfound) = lo
        else if (fhi /= 0.0d0 .and. ((flo < 0.0d0) .neqv. (fhi < 0.0d0))) then
          nfound = nfound + 1
          found(nfound) = robotc_bracket(j, q(1:j + 1), lo, hi, flo)
        end if
        if (j == d .and. k <= ncrit .and. fhi /= 0.0d0) then
          dd = 0.0d0
          do i = 0, d - 2
            dd = dd * hi + q(i + 1) * real((d - i) * (d - i - 1), 8)
          end do
          reach = 1.0d-7 * (1.0d0 + abs(hi))
          if (fhi * dd > 0.0d0 .and. 2.0d0 * fhi / dd <= reach * reach) then
            nfound = nfound + 1
            found(nfound) = hi
          end if
        end if
        lo = hi
        flo = fhi
      end do
      if (flo == 0.0d0) then
        nfound = nfound + 1
        found(nfound) = lo
      end if
      crit(1:nfound) = found(1:nfound)
      ncrit = nfound
    end do
    do i = 1, nfound
      x = found(i)
      do t = 1, 2
        call robotc_horner(d + 1, c(start:m), x, p, dp)
        if (dp /= 0.0d0) x = x - p / dp
      end do
      do k = 1, n
        if (abs(roots(k) - x) <= SAME * (1.0d0 + abs(x))) exit
      end do
      if (k <= n) cycle
      k = n + 1
      do while (k > 1)
        if (.not. (roots(k - 1) > x)) exit
        roots(k) = roots(k - 1)
        k = k - 1
      end do
      roots(k) = x
      n = n + 1
    end do
  end subroutine robotc_real_roots
";

struct Ctx<'a> {
    p: Printer<'a>,
    plan: &'a Plan,
    tol: String,
    same: String,
}

fn cond(c: &Cond, tol: &str) -> String {
    match c {
        Cond::GuardHolds(x) => format!(".not. ({x} < -{tol})"),
        Cond::NotPositive(x) => format!(".not. ({x} > 0.0d0)"),
        Cond::Small(x) => format!("abs({x}) <= {tol}"),
        Cond::NotSmall(x) => format!(".not. (abs({x}) <= {tol})"),
        Cond::Flag(x) => format!("{x} /= 0"),
        Cond::Iteration(v, k) => format!("{v} == {}", k + 1),
        Cond::IterationBelow(v, n) => format!("{v} <= {n}"),
    }
}

fn block(s: &mut String, stmts: &[Stmt], depth: usize, cx: &Ctx<'_>) {
    let ind = "  ".repeat(depth);
    for st in stmts {
        match st {
            Stmt::Comment(t) => s.push_str(&format!("{ind}! {t}\n")),
            Stmt::Let(x, e) => s.push_str(&continued(&ind, &format!("{x} = {}", cx.p.print(*e)))),
            Stmt::Real(x, l) => {
                let v = match l {
                    Lit::Zero => "0.0d0",
                    Lit::Pi => "robotc_pi",
                    Lit::Infinity => "ieee_value(0.0d0, ieee_positive_inf)",
                };
                s.push_str(&format!("{ind}{x} = {v}\n"));
            }
            Stmt::Int(x, k) => s.push_str(&format!("{ind}{x} = {k}\n")),
            Stmt::IntCopy(x, y) | Stmt::Copy(x, y) => s.push_str(&format!("{ind}{x} = {y}\n")),
            Stmt::IntInc(x) => s.push_str(&format!("{ind}{x} = {x} + 1\n")),
            Stmt::Wrap(x, y) => s.push_str(&format!("{ind}{x} = robotc_wrap({y})\n")),
            Stmt::RootAt(x, arr, v) => s.push_str(&format!("{ind}{x} = {arr}({v})\n")),
            Stmt::RealRoots { coefficients, roots, count, infinity } => s.push_str(&continued(
                &ind,
                &format!(
                    "call robotc_real_roots({}, [{}], {roots}, {count}, {infinity})",
                    coefficients.len(),
                    coefficients.join(", ")
                ),
            )),
            Stmt::If(c, a, b) => {
                s.push_str(&format!("{ind}if ({}) then\n", cond(c, &cx.tol)));
                block(s, a, depth + 1, cx);
                if !b.is_empty() {
                    s.push_str(&format!("{ind}else\n"));
                    block(s, b, depth + 1, cx);
                }
                s.push_str(&format!("{ind}end if\n"));
            }
            Stmt::For(v, n, body) => {
                s.push_str(&format!("{ind}do {v} = 1, {n}\n"));
                block(s, body, depth + 1, cx);
                s.push_str(&format!("{ind}end do\n"));
            }
            Stmt::Continue => s.push_str(&format!("{ind}cycle\n")),
            Stmt::Fail(bit) => s.push_str(&format!("{ind}failed = ibset(failed, {})\n", bit.trailing_zeros())),
            Stmt::Leaf(masks) => leaf(s, masks, &ind, cx),
        }
    }
}

fn leaf(s: &mut String, masks: &[String], ind: &str, cx: &Ctx<'_>) {
    let u = &cx.plan.unknowns;
    let finite: Vec<String> = u.iter().map(|x| format!("ieee_is_finite({x})")).collect();
    let finite = if finite.is_empty() { ".true.".to_string() } else { finite.join(" .and. ") };
    s.push_str(&continued(ind, &format!("if ({finite}) then")));
    s.push_str(&format!("{ind}  robotc_new = .true.\n{ind}  do robotc_j = 1, nsol\n"));
    let same = cx.plan.same(&|k, x, wrapped| {
        if wrapped {
            format!("abs(robotc_wrap(q(robotc_j, {}) - {x})) <= {}", k + 1, cx.same)
        } else {
            format!("abs(q(robotc_j, {}) - {x}) <= {}", k + 1, cx.same)
        }
    });
    let same = if same.is_empty() { ".true.".to_string() } else { same.join(" .and. ") };
    s.push_str(&continued(&format!("{ind}    "), &format!("if ({same}) then")));
    s.push_str(&format!("{ind}      robotc_new = .false.\n{ind}      exit\n{ind}    end if\n{ind}  end do\n"));
    s.push_str(&format!("{ind}  if (robotc_new .and. nsol < {}) then\n{ind}    nsol = nsol + 1\n", cx.plan.max));
    for (k, x) in u.iter().enumerate() {
        s.push_str(&format!("{ind}    q(nsol, {}) = {x}\n", k + 1));
    }
    let mask = masks.iter().fold("0".to_string(), |acc, m| format!("ior({acc}, {m})"));
    s.push_str(&format!("{ind}    free(nsol) = {mask}\n{ind}  end if\n{ind}end if\n"));
}

/// The parameter `name`: the table of conditions, each text padded to the longest (in bytes),
/// a long one split into concatenated pieces.
fn conditions(name: &str, table: &[String]) -> String {
    let len = table.iter().map(String::len).max().unwrap_or(0).max(1);
    let piece = |t: &str| {
        let mut parts: Vec<String> = Vec::new();
        let mut cur = String::new();
        for c in t.chars() {
            if cur.len() + c.len_utf8() > 80 {
                parts.push(std::mem::take(&mut cur));
            }
            cur.push(c);
        }
        parts.push(cur);
        let parts: Vec<String> = parts.iter().map(|p| format!("\"{}\"", p.replace('"', "\"\""))).collect();
        parts.join(" // &\n      ")
    };
    let items: Vec<String> = table.iter().map(|t| format!("    {}", piece(t))).collect();
    let body = if items.is_empty() { String::new() } else { format!(" &\n{} &\n   ", items.join(", &\n")) };
    format!("  character(len={len}), parameter :: {name}({}) = [character(len={len}) ::{body}]\n", table.len())
}

/// The module (`{robot}_{model}.f90`); `function` is the subroutine.
pub fn emit(prog: &Program<'_>) -> Source {
    let function = prog.base_name();
    let module = format!("{function}_mod");
    let mut reserved: Vec<&str> = FORTRAN_RESERVED.to_vec();
    reserved.extend(super::plan::HELPERS);
    reserved.extend([
        function.as_str(),
        module.as_str(),
        "inp",
        "q",
        "nsol",
        "free",
        "failed",
        "ibset",
        "robotc_horner",
        "robotc_bracket",
    ]);
    reserved.extend([
        "abs",
        "mod",
        "ior",
        "max",
        "real",
        "ieee_is_finite",
        "ieee_positive_inf",
        "count",
        "exit",
        "cycle",
    ]);
    let mut namer = Namer::new(&reserved, true);
    let plan = plan(prog, &mut namer);
    let inputs = prog.inputs();
    let names = plan.names(&inputs, &|k, _| format!("inp({})", k + 1));
    let cx = Ctx {
        p: Printer { lang: Lang::Fortran, graph: &plan.graph, names: &names },
        plan: &plan,
        tol: Printer { lang: Lang::Fortran, graph: &plan.graph, names: &names }.float(TOLERANCE),
        same: Printer { lang: Lang::Fortran, graph: &plan.graph, names: &names }.float(SAME),
    };
    let (nin, n, max) = (inputs.len().max(1), prog.unknowns.len().max(1), plan.max);
    let mut s = String::new();
    for line in prog.describe(&|i| format!("inp({})", i + 1)) {
        s.push_str(&format!("! {line}\n"));
    }
    s.push_str(&format!("module {module}\n"));
    s.push_str("  use, intrinsic :: ieee_arithmetic, only: ieee_is_finite, ieee_value, ieee_positive_inf\n");
    s.push_str("  implicit none\n  private\n");
    s.push_str(&format!("  public :: {function}, {function}_conditions\n"));
    s.push_str(&conditions(&format!("{function}_conditions"), &prog.reason_table()));
    s.push_str("  real(8), parameter :: robotc_pi = 3.141592653589793d0\n");
    s.push_str(&format!("  real(8), parameter :: TOLERANCE = {}, SAME = {}\ncontains\n\n", cx.tol, cx.same));
    s.push_str(&format!("  subroutine {function}(inp, q, nsol, free, failed)\n"));
    s.push_str(&format!("    real(8), intent(in) :: inp({nin})\n    real(8), intent(out) :: q({max}, {n})\n"));
    s.push_str(&format!("    integer, intent(out) :: nsol, free({max})\n    integer(8), intent(out) :: failed\n"));
    for x in &plan.reals {
        s.push_str(&format!("    real(8) :: {x}\n"));
    }
    for (x, len) in &plan.arrays {
        s.push_str(&format!("    real(8) :: {x}({len})\n"));
    }
    for x in plan.ints.iter().chain(&plan.loops) {
        s.push_str(&format!("    integer :: {x}\n"));
    }
    s.push_str("    integer :: robotc_j\n    logical :: robotc_new\n");
    s.push_str("    q = 0.0d0\n    free = 0\n    nsol = 0\n    failed = 0_8\n");
    for x in &plan.reals {
        s.push_str(&format!("    {x} = 0.0d0\n"));
    }
    for (x, _) in &plan.arrays {
        s.push_str(&format!("    {x} = 0.0d0\n"));
    }
    for x in &plan.ints {
        s.push_str(&format!("    {x} = 0\n"));
    }
    if inputs.is_empty() {
        s.push_str("    if (.false.) q(1, 1) = inp(1)\n");
    }
    block(&mut s, &plan.body, 2, &cx);
    s.push_str(&format!("  end subroutine {function}\n"));
    if plan.prismatic.iter().any(|&p| !p) {
        s.push_str(WRAP);
    }
    if plan.has_roots {
        s.push_str(ROOTS);
    }
    s.push_str(&format!("\nend module {module}\n"));
    Source { file_name: format!("{function}.f90"), function, text: s }
}
