//! Pieper's method (2.3.6, 5.5.3). (Owned by the Pieper helper.)

use super::{ClosedForm, Problem, Refusal};

/// The inverse geometric model of `problem` by Pieper's method.
pub fn pieper(problem: &Problem) -> Result<ClosedForm, Refusal> {
    Err(Refusal { obstacle: format!("Pieper's method is not built yet for {}", problem.robot), hint: None })
}
