//! The general method of Raghavan and Roth (2.3.7, Appendix 1, 5.5.4). (Owned by the general
//! method helper.)

use super::{Problem, Refusal};

/// Whether the general method applies to `problem` (six unknowns).
pub fn applies(problem: &Problem) -> Result<(), Refusal> {
    if problem.unknowns.len() == 6 {
        Ok(())
    } else {
        Err(Refusal {
            obstacle: format!("{} unknowns, the general method takes 6", problem.unknowns.len()),
            hint: None,
        })
    }
}
