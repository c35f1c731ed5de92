//! Fortran 90: a module `{robot}_{model}_mod` with one public subroutine
//! `{robot}_{model}(inputs..., outputs...)`; `real(8)` arguments with `intent(in)` /
//! `intent(out)`, intermediates as `real(8)` locals, `implicit none`. Free form; lines longer
//! than 100 characters are continued with `&` (at the end and the start of the next line).
//!
//! Fortran is case-insensitive: names that differ only by case get distinct identifiers
//! (`s1` becomes `s1_1` when `S1` exists). Not checked: the 63-character name limit and the
//! limit on continuation lines (255 in Fortran 2003) for very long expressions.

use crate::expr::{Lang, Printer};
use crate::names::{FORTRAN_RESERVED, Namer, Names};
use crate::{Listing, Source, describe};

const WIDTH: usize = 100;

/// Splits a statement into free-form lines of at most [`WIDTH`] characters (plus `&`).
fn continued(indent: &str, stmt: &str) -> String {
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

    let mut body = String::new();
    for (i, a) in l.intermediate_assignments().iter().enumerate() {
        body.push_str(&continued("    ", &format!("{} = {}", names.intermediates[i], p.print(a.expr))));
    }
    for (i, a) in l.output_assignments().iter().enumerate() {
        body.push_str(&continued("    ", &format!("{} = {}", names.outputs[i], p.print(a.expr))));
    }

    let mut s = String::new();
    for line in describe(l, &|i| names.inputs[i].clone(), &|i| names.outputs[i].clone()) {
        s.push_str(&format!("! {line}\n"));
    }
    s.push_str(&format!("module {module}\n"));
    if body.contains("ieee_value(") {
        s.push_str("  use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan, ieee_positive_inf\n");
    }
    s.push_str(&format!("  implicit none\n  private\n  public :: {function}\ncontains\n\n"));
    let args: Vec<String> = names.inputs.iter().chain(&names.outputs).cloned().collect();
    s.push_str(&continued("  ", &format!("subroutine {function}({})", args.join(", "))));
    for id in &names.inputs {
        s.push_str(&format!("    real(8), intent(in) :: {id}\n"));
    }
    for id in &names.outputs {
        s.push_str(&format!("    real(8), intent(out) :: {id}\n"));
    }
    for id in &names.intermediates {
        s.push_str(&format!("    real(8) :: {id}\n"));
    }
    s.push_str(&body);
    s.push_str(&format!("  end subroutine {function}\n"));
    if l.uses_sign() {
        s.push_str("\n  ! sign(x): 1, -1, or 0 for +-0 (NaN stays NaN).\n");
        s.push_str("  pure function robotc_sign(x) result(s)\n    real(8), intent(in) :: x\n    real(8) :: s\n");
        s.push_str("    if (x > 0.0d0) then\n      s = 1.0d0\n    else if (x < 0.0d0) then\n      s = -1.0d0\n");
        s.push_str("    else\n      s = x * 0.0d0\n    end if\n  end function robotc_sign\n");
    }
    s.push_str(&format!("\nend module {module}\n"));
    Source { file_name: format!("{function}.f90"), function, text: s }
}
