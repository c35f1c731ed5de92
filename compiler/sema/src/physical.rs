//! The physical checks of the numeric dynamic parameters of a `link` block: a negative mass
//! (E0505), an inertia that no body has (E0506) and negative friction or rotor inertia
//! (W0501). The mathematics is `robotc_ir::physical` (the pseudo-inertia matrix), which
//! `robotc identify` applies to its estimates too; this module finds the numbers and the spans.
//!
//! A field is numeric when its value evaluates with the values of the parameters
//! (`param M3 = 2 kg` then `M = M3`); symbolic fields are not checked, and the inertia is
//! checked only when all the entries the check needs are numeric.

use std::collections::HashMap;

use robotc_ir::physical::{self, show};
use robotc_ir::{Expr, Link};
use robotc_syntax::{Diagnostic, Span, ast};

const INERTIA_HINT: &str = "the inertia of a body about its centre of mass is positive semi-definite and its \
    principal moments satisfy the triangle inequality (XX + YY ≥ ZZ, …); check the values, their units and the \
    signs of the products of inertia (XY = −∫xy dm)";

/// The diagnostics of the numeric values of one lowered `link` block. `inertia_com` is the
/// lowered `inertia_com` of the mass form (`None` for the inertia form).
pub(crate) fn check_link(
    block: &ast::Block,
    link: &Link,
    inertia_com: Option<&[Expr; 6]>,
    values: &HashMap<&str, f64>,
) -> Vec<Diagnostic> {
    let number = |e: &Expr| e.eval(&|s| values.get(s).copied());
    let span_of = |name: &str| block.get(name).map(|f| f.value.span());
    let mut out = Vec::new();
    let mass_field = if inertia_com.is_some() { "mass" } else { "M" };
    let mass = number(&link.mass);
    if let (Some(m), Some(span)) = (mass, span_of(mass_field))
        && m < 0.0
    {
        out.push(
            Diagnostic::error("E0505", span, format!("the mass of link `{}` is negative: {} kg", link.name, show(m)))
                .with_hint("a mass is positive or zero (a massless link is `link NAME massless`)"),
        );
    }
    for (field, value, what) in
        [("FV", &link.fv, "viscous friction"), ("FS", &link.fs, "Coulomb friction"), ("IA", &link.ia, "rotor inertia")]
    {
        if let (Some(x), Some(span)) = (number(value), span_of(field))
            && x < 0.0
        {
            out.push(
                Diagnostic::warning(
                    "W0501",
                    span,
                    format!("the {what} `{field}` of link `{}` is negative: {}", link.name, show(x)),
                )
                .with_hint(format!("{what} is positive or zero in a physical model; check the sign")),
            );
        }
    }
    let numbers = |es: &[Expr]| es.iter().map(number).collect::<Option<Vec<f64>>>();
    match inertia_com {
        // the mass form: the inertia about the centre of mass is given
        Some(com) => {
            let (Some(i), Some(span)) = (numbers(com), span_of("inertia_com")) else { return out };
            let i: [f64; 6] = std::array::from_fn(|k| i[k]);
            if let Some(defect) = physical::inertia_defect(&i) {
                out.push(e0506(
                    span,
                    format!("the inertia about the centre of mass of link `{}`: {}", link.name, defect.describe()),
                ));
            }
        }
        // the inertia form: J about the origin, MS, M
        None => {
            let Some(j) = numbers(&link.inertia) else { return out };
            let j: [f64; 6] = std::array::from_fn(|k| j[k]);
            let ms = numbers(&link.ms);
            match (ms, mass) {
                // the negative mass is E0505
                (Some(_), Some(m)) if m < 0.0 => {}
                (Some(ms), Some(m)) => {
                    let ms = [ms[0], ms[1], ms[2]];
                    if let Some(defect) = physical::pseudo_inertia_defect(&j, &ms, m) {
                        let span = covering(block, &Link::PARAM_NAMES[..10]);
                        out.push(e0506(
                            span,
                            format!(
                                "the pseudo-inertia matrix [[½tr(J)·1 − J, MS], [MSᵀ, M]] of link `{}` is not \
                                 positive semi-definite: {}",
                                link.name,
                                defect.describe()
                            ),
                        ));
                    }
                }
                // M or MS symbolic: the inertia about the origin must still be that of a body
                // (the upper-left block of the pseudo-inertia matrix is positive semi-definite)
                _ => {
                    if let Some(defect) = physical::inertia_defect(&j) {
                        let span = covering(block, &Link::PARAM_NAMES[..6]);
                        out.push(e0506(
                            span,
                            format!(
                                "the inertia about the origin of frame {} (link `{}`): {}",
                                link.j,
                                link.name,
                                defect.describe()
                            ),
                        ));
                    }
                }
            }
        }
    }
    out
}

fn e0506(span: Span, what: String) -> Diagnostic {
    Diagnostic::error("E0506", span, format!("{what}; no rigid body has these inertial parameters"))
        .with_hint(INERTIA_HINT)
}

/// From the first to the last value of the fields `names` written in the block.
fn covering(block: &ast::Block, names: &[&str]) -> Span {
    let spans: Vec<Span> =
        block.fields.iter().filter(|f| names.contains(&f.name.text.as_str())).map(|f| f.value.span()).collect();
    match (spans.iter().map(|s| s.start).min(), spans.iter().map(|s| s.end).max()) {
        (Some(start), Some(end)) => start..end,
        _ => block.span.clone(),
    }
}
