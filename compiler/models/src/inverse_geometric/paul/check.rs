//! The numeric check of a model built by Paul's method at the probes of the search.

use std::collections::HashMap;

use robotc_symbolic::SymbolId;

use super::super::equations::collect::Probes;
use super::super::solve::wrap;
use super::super::{ClosedForm, Problem, Unknown};

/// Every solution at each probe reproduces its U0 (the vectors satisfied) and the probe's
/// configuration is among them.
pub(super) fn verify(problem: &Problem, probes: &Probes, model: &ClosedForm) -> Result<(), String> {
    let mut m = model.clone();
    m.preamble.clear(); // the probes give U0 itself
    let unknowns: Vec<SymbolId> = problem.unknowns.iter().map(|u| u.symbol).collect();
    for p in &probes.points {
        let values = |s: SymbolId| if unknowns.contains(&s) { None } else { p.values.get(&s).copied() };
        let found = m.solve(&values).map_err(|e| format!("evaluation: {e}"))?;
        let by_name: HashMap<String, f64> =
            p.values.iter().map(|(&s, &v)| (problem.graph.symbol_info(s).name.clone(), v)).collect();
        for s in &found.solutions {
            let u0 = problem.u0_at(&s.values, &|n| by_name.get(n).copied()).map_err(|e| format!("evaluation: {e}"))?;
            for (r, row) in u0.iter().enumerate() {
                for (c, &x) in row.iter().enumerate() {
                    if problem.satisfy.column(c) && (x - p.u0[r][c]).abs() > 1e-7 {
                        return Err(format!("a solution {:?} does not reproduce U0({},{})", s.values, r + 1, c + 1));
                    }
                }
            }
        }
        let hit = found.solutions.iter().any(|s| {
            s.values.iter().zip(&p.q).zip(&problem.unknowns).all(|((a, b), u): ((&f64, &f64), &Unknown)| {
                let d = if u.prismatic { a - b } else { wrap(a - b) };
                d.abs() <= 1e-6
            })
        });
        if !hit {
            return Err(format!("the configuration {:?} is not among the {} solutions", p.q, found.solutions.len()));
        }
    }
    Ok(())
}
