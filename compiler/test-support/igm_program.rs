//! The conversion of a closed-form inverse geometric model of `robotc_models` into the
//! emitters' [`robotc_codegen::igm::Program`], field by field (test support, included by
//! `#[path]` from the tests of `robotc_codegen` and the benchmarks of `robotc`; the CLI has its
//! own).

use robotc_codegen::igm::{self, Program};
use robotc_models::inverse_geometric::{ClosedForm, EquationType, Named, StepSolve};

/// The program of `cf`, borrowing its graph.
pub fn program(cf: &ClosedForm) -> Program<'_> {
    let named = |n: &Named| igm::Named { name: n.name.clone(), symbol: n.symbol, expr: n.expr };
    let steps = cf
        .steps
        .iter()
        .map(|s| igm::Step {
            solves: s.solves.clone(),
            equation: match s.equation {
                EquationType::Paul(k) => igm::Equation::Paul(k),
                EquationType::Pieper(k) => igm::Equation::Pieper(k),
                EquationType::Loop => igm::Equation::Loop,
            },
            source: s.source.clone(),
            equations: s.equations.clone(),
            intermediates: s.intermediates.iter().map(named).collect(),
            guards: s.guards.iter().map(|g| igm::Guard { symbol: g.symbol, text: g.text.clone() }).collect(),
            free: s.free.as_ref().map(|f| igm::Free { zero: f.zero.clone(), unknown: f.unknown, text: f.text.clone() }),
            solve: match &s.solve {
                StepSolve::Branches(bs) => igm::Solve::Branches(
                    bs.iter()
                        .map(|b| igm::Branch {
                            label: b.label.clone(),
                            nonzero: b.nonzero.clone(),
                            values: b.values.clone(),
                        })
                        .collect(),
                ),
                StepSolve::Roots(r) => igm::Solve::Roots(igm::Roots {
                    coefficients: r.coefficients.clone(),
                    root: r.root,
                    half_angle: r.half_angle,
                    values: r.values.clone(),
                    nonzero: r.nonzero.clone(),
                }),
            },
        })
        .collect();
    Program {
        model: cf.method.id().to_string(),
        robot: cf.robot.clone(),
        graph: &cf.graph,
        unknowns: cf
            .unknowns
            .iter()
            .map(|u| igm::Unknown { name: u.name.clone(), symbol: u.symbol, prismatic: u.prismatic })
            .collect(),
        preamble: cf.preamble.iter().map(named).collect(),
        steps,
        notes: cf.notes.clone(),
    }
}
