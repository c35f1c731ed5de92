//! Paul's method (2.3.3–2.3.5, 5.5.6). (Owned by the Paul helper.)

use super::{ClosedForm, Problem, Refusal};

/// The inverse geometric model of `problem` by Paul's method.
pub fn paul(problem: &Problem) -> Result<ClosedForm, Refusal> {
    Err(Refusal { obstacle: format!("Paul's method is not built yet for {}", problem.robot), hint: None })
}
