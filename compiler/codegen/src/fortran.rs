//! Fortran 90: a module `{robot}_{model}_mod` with one public subroutine
//! `{robot}_{model}(inputs..., outputs...)`; `real(8)` arguments with `intent(in)` /
//! `intent(out)`, intermediates as `real(8)` locals, `implicit none`. Free form; lines longer
//! than 100 characters are continued with `&` (at the end and the start of the next line).
//!
//! Fortran is case-insensitive: names that differ only by case get distinct identifiers
//! (`s1` becomes `s1_1` when `S1` exists). Not checked: the 63-character name limit and the
//! limit on continuation lines (255 in Fortran 2003) for very long expressions.
//!
//! A [solve](crate::Listing::solve) is done by a `pure` module subroutine
//! `robotc_lu_solve(n, m, a, b, x, info)` (partial pivoting) or `robotc_cholesky_solve` on
//! local `real(8)` arrays; the model subroutine then takes a last, optional argument
//! `integer, intent(out), optional :: info` (0, or 1 when the matrix is singular or not
//! positive definite, the outputs being NaN). A listing that divides by a non-constant
//! expression takes `info` too: 1 (the outputs NaN) when a denominator is zero to working
//! precision (`regular_denominator`, tested before the first assignment that divides
//! by it into a local `robotc_division`).

use crate::expr::{Lang, Printer};
use crate::names::{FORTRAN_RESERVED, Namer, Names};
use robotc_symbolic::SolveMethod;

use crate::{CheckSyntax, Listing, Source, describe, divisions, regular_denominator, solve_code, then_assignments};

const LU_SOLVE: &str = "
  ! Solves a x = b by LU with partial pivoting (a, b overwritten); info = 1 when a pivot is
  ! singular, |p| <= n * eps * ||a||inf (x is then NaN).
  pure subroutine robotc_lu_solve(n, m, a, b, x, info)
    integer, intent(in) :: n, m
    real(8), intent(inout) :: a(n, n), b(n, m)
    real(8), intent(out) :: x(n, m)
    integer, intent(out) :: info
    integer :: i, j, k, p, c
    real(8) :: big, f, s, tol
    real(8) :: ta(n), tb(m)
    info = 0
    tol = n * epsilon(1.0d0) * maxval(sum(abs(a), dim=2))
    do k = 1, n
      p = k
      big = abs(a(k, k))
      do i = k + 1, n
        if (abs(a(i, k)) > big) then
          big = abs(a(i, k))
          p = i
        end if
      end do
      if (.not. (big > tol)) then
        x = ieee_value(0.0d0, ieee_quiet_nan)
        info = 1
        return
      end if
      if (p /= k) then
        ta = a(k, :)
        a(k, :) = a(p, :)
        a(p, :) = ta
        tb = b(k, :)
        b(k, :) = b(p, :)
        b(p, :) = tb
      end if
      do i = k + 1, n
        f = a(i, k) / a(k, k)
        do j = k + 1, n
          a(i, j) = a(i, j) - f * a(k, j)
        end do
        do j = 1, m
          b(i, j) = b(i, j) - f * b(k, j)
        end do
      end do
    end do
    do i = n, 1, -1
      do j = 1, m
        s = b(i, j)
        do c = i + 1, n
          s = s - a(i, c) * x(c, j)
        end do
        x(i, j) = s / a(i, i)
      end do
    end do
  end subroutine robotc_lu_solve
";

const CHOLESKY_SOLVE: &str = "
  ! Solves a x = b for a symmetric positive definite a (its lower triangle is read) by
  ! a = L L^T (a, b overwritten); info = 1 when a is not positive definite, a pivot
  ! p <= n * eps * ||a||inf of the symmetric a (x is then NaN).
  pure subroutine robotc_cholesky_solve(n, m, a, b, x, info)
    integer, intent(in) :: n, m
    real(8), intent(inout) :: a(n, n), b(n, m)
    real(8), intent(out) :: x(n, m)
    integer, intent(out) :: info
    integer :: i, j, k
    real(8) :: s, tol, r
    info = 0
    tol = 0.0d0
    do i = 1, n
      r = 0.0d0
      do j = 1, n
        r = r + abs(a(max(i, j), min(i, j)))
      end do
      tol = max(tol, r)
    end do
    tol = n * epsilon(1.0d0) * tol
    do j = 1, n
      s = a(j, j)
      do k = 1, j - 1
        s = s - a(j, k) * a(j, k)
      end do
      if (.not. (s > tol)) then
        x = ieee_value(0.0d0, ieee_quiet_nan)
        info = 1
        return
      end if
      a(j, j) = sqrt(s)
      do i = j + 1, n
        s = a(i, j)
        do k = 1, j - 1
          s = s - a(i, k) * a(j, k)
        end do
        a(i, j) = s / a(j, j)
      end do
    end do
    do j = 1, m
      do i = 1, n
        s = b(i, j)
        do k = 1, i - 1
          s = s - a(i, k) * b(k, j)
        end do
        b(i, j) = s / a(i, i)
      end do
      do i = n, 1, -1
        s = b(i, j)
        do k = i + 1, n
          s = s - a(k, i) * x(k, j)
        end do
        x(i, j) = s / a(i, i)
      end do
    end do
  end subroutine robotc_cholesky_solve
";

const WIDTH: usize = 100;

/// Splits a statement into free-form lines of at most [`WIDTH`] characters (plus `&`).
pub(crate) fn continued(indent: &str, stmt: &str) -> String {
    let mut out = String::new();
    let mut rest: &str = stmt;
    let mut first = true;
    loop {
        let lead = if first { indent.to_owned() } else { format!("{indent}  &") };
        let room = WIDTH.saturating_sub(lead.len()).max(20);
        if rest.len() <= room {
            out.push_str(&format!("{lead}{rest}\n"));
            return out;
        }
        // the last space within the room, else a hard split (legal with a leading `&`)
        let cut = rest[..room].rfind(' ').filter(|&i| i > 0).unwrap_or(room);
        out.push_str(&format!("{lead}{} &\n", &rest[..cut]));
        rest = &rest[cut..];
        first = false;
    }
}

/// The module (`{robot}_{model}.f90`); `function` is the subroutine.
pub fn emit(l: &Listing<'_>) -> Source {
    let function = l.base_name();
    let module = format!("{function}_mod");
    let mut reserved: Vec<&str> = FORTRAN_RESERVED.to_vec();
    reserved.push(&function);
    reserved.push(&module);
    let mut namer = Namer::new(&reserved, true);
    let names = Names::new(l, &mut namer);
    let p = Printer { lang: Lang::Fortran, graph: l.graph, names: &names.symbols };

    let plan = divisions(l);
    let divides = !plan.is_empty();
    // before an assignment: its divisions' checks (`robotc_division`, the outputs NaN at the end)
    let checks = |a: &robotc_symbolic::Assignment| -> String {
        let print = |e| p.print(e);
        let syntax = CheckSyntax { abs: "abs", times: "*", epsilon: "epsilon(1.0d0)", float: ".0d0" };
        plan.get(&a.expr)
            .into_iter()
            .flatten()
            .map(|d| {
                let test = regular_denominator(l.graph, d, &print, &syntax);
                continued("    ", &format!("if (.not. ({test})) robotc_division = 1"))
            })
            .collect()
    };
    let mut body = String::new();
    if divides {
        body.push_str("    robotc_division = 0\n");
    }
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        body.push_str(&checks(a));
        body.push_str(&continued("    ", &format!("{} = {}", names.intermediates[i], p.print(a.expr))));
    }
    let solve = solve_code(l, &names, "1.0d0", "0.0d0");
    let assigned = if solve.is_some() { &names.solve_inputs } else { &names.outputs };
    for (i, a) in l.output_assignments().iter().enumerate() {
        body.push_str(&checks(a));
        body.push_str(&continued("    ", &format!("{} = {}", assigned[i], p.print(a.expr))));
    }
    if let Some(c) = &solve {
        for (name, m) in [("robotc_a", &c.a), ("robotc_b", &c.b)] {
            for (i, row) in m.iter().enumerate() {
                for (j, e) in row.iter().enumerate() {
                    body.push_str(&format!("    {name}({}, {}) = {e}\n", i + 1, j + 1));
                }
            }
        }
        let routine = match c.method {
            SolveMethod::Lu => "robotc_lu_solve",
            SolveMethod::Cholesky => "robotc_cholesky_solve",
        };
        body.push_str(&format!("    call {routine}({}, {}, robotc_a, robotc_b, robotc_x, robotc_info)\n", c.n, c.m));
        if !divides {
            body.push_str("    if (present(info)) info = robotc_info\n");
        }
        for (k, id) in names.bound_results() {
            body.push_str(&format!("    {id} = robotc_x({}, {})\n", k / c.m + 1, k % c.m + 1));
        }
    }
    for (id, a) in then_assignments(l, &names) {
        body.push_str(&checks(a));
        body.push_str(&continued("    ", &format!("{id} = {}", p.print(a.expr))));
    }
    if divides {
        body.push_str("    if (robotc_division /= 0) then\n");
        for id in &names.outputs {
            body.push_str(&format!("      {id} = ieee_value(0.0d0, ieee_quiet_nan)\n"));
        }
        body.push_str("    end if\n");
        let info = if solve.is_some() { "max(robotc_info, robotc_division)" } else { "robotc_division" };
        body.push_str(&format!("    if (present(info)) info = {info}\n"));
    }
    let status = solve.is_some() || divides;

    let mut s = String::new();
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("! {line}\n"));
    }
    s.push_str(&format!("module {module}\n"));
    if body.contains("ieee_value(") || solve.is_some() {
        s.push_str("  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan, ieee_positive_inf\n");
    }
    s.push_str(&format!("  implicit none\n  private\n  public :: {function}\ncontains\n\n"));
    let mut args: Vec<String> = names.inputs.iter().chain(&names.outputs).cloned().collect();
    if status {
        args.push("info".into());
    }
    s.push_str(&continued("  ", &format!("subroutine {function}({})", args.join(", "))));
    for id in &names.inputs {
        s.push_str(&format!("    real(8), intent(in) :: {id}\n"));
    }
    for id in &names.outputs {
        s.push_str(&format!("    real(8), intent(out) :: {id}\n"));
    }
    if status {
        s.push_str("    integer, intent(out), optional :: info\n");
    }
    // the entries of X are locals when the solve is in the middle (else they are the outputs)
    let bound: Vec<&String> =
        if l.solve_continues() { names.bound_results().map(|(_, id)| id).collect() } else { vec![] };
    for id in names.intermediates.iter().chain(&names.solve_inputs).chain(bound).chain(&names.after) {
        s.push_str(&format!("    real(8) :: {id}\n"));
    }
    if let Some(c) = &solve {
        s.push_str(&format!(
            "    real(8) :: robotc_a({n}, {n}), robotc_b({n}, {m}), robotc_x({n}, {m})\n    integer :: robotc_info\n",
            n = c.n,
            m = c.m
        ));
    }
    if divides {
        s.push_str("    integer :: robotc_division\n");
    }
    s.push_str(&body);
    s.push_str(&format!("  end subroutine {function}\n"));
    match solve.as_ref().map(|c| c.method) {
        Some(SolveMethod::Lu) => s.push_str(LU_SOLVE),
        Some(SolveMethod::Cholesky) => s.push_str(CHOLESKY_SOLVE),
        None => {}
    }
    if l.uses_sign() {
        s.push_str("\n  ! sign(x): 1, -1, or 0 for +-0 (NaN stays NaN).\n");
        s.push_str("  pure function robotc_sign(x) result(s)\n    real(8), intent(in) :: x\n    real(8) :: s\n");
        s.push_str("    if (x > 0.0d0) then\n      s = 1.0d0\n    else if (x < 0.0d0) then\n      s = -1.0d0\n");
        s.push_str("    else\n      s = x * 0.0d0\n    end if\n  end function robotc_sign\n");
    }
    s.push_str(&format!("\nend module {module}\n"));
    Source { file_name: format!("{function}.f90"), function, text: s }
}
