//! Joint limits: the fields `lower`, `upper`, `velocity` and `effort` of a joint block, lowered
//! into `robotc_ir::JointLimits` (SI) and checked.
//!
//! Limits belong to an elementary joint that moves (revolute or prismatic, of the tree or a cut
//! joint). A fixed frame, a `frame`, a closure frame and the use site of a composite joint have
//! none: the field is E0307 there. The numeric checks (E0308): lower < upper, velocity > 0,
//! effort > 0, and no limit that depends on a joint variable. A limit is numeric when it
//! evaluates with the values of the parameters; a symbolic one is not checked.

use std::collections::HashMap;

use robotc_ir::physical::show;
use robotc_ir::{Expr, JointLimits, Sigma};
use robotc_syntax::{Diagnostic, Span, ast};

use crate::expr::ExprLowerer;
use crate::fields::{LIMIT_FIELDS, limit_slot};

/// What carries a block that a limit field was written in.
#[derive(Clone, Copy)]
pub(crate) enum Carrier<'a> {
    /// An elementary revolute or prismatic joint (of the tree, or a cut joint).
    Joint(Sigma),
    /// `joint NAME fixed`.
    Fixed,
    /// `frame NAME on …`.
    Frame,
    /// The closure frame of a loop.
    Closure,
    /// The use site of a composite joint of this type.
    Composite(&'a str),
}

/// The limits of one joint as its fields are lowered, with the spans of their values.
#[derive(Default)]
pub(crate) struct LimitFields {
    limits: JointLimits,
    spans: [Option<Span>; 4],
}

impl LimitFields {
    /// Lowers the limit field `field` (its name is one of [`LIMIT_FIELDS`]) of a block on
    /// `carrier`, or reports why it does not apply.
    pub(crate) fn lower(
        &mut self,
        field: &ast::Field,
        carrier: Carrier<'_>,
        lowerer: &mut ExprLowerer<'_>,
        diagnostics: &mut Vec<Diagnostic>,
    ) {
        let name = field.name.text.as_str();
        let Some(index) = LIMIT_FIELDS.iter().position(|f| *f == name) else { return };
        let sigma = match moving_sigma(name, &carrier) {
            Ok(sigma) => sigma,
            Err((message, hint)) => {
                diagnostics.push(Diagnostic::error("E0307", field.name.span.clone(), message).with_hint(hint));
                return;
            }
        };
        let ast::Value::Expr(e) = &field.value else {
            diagnostics.push(Diagnostic::error(
                "E0105",
                field.value.span(),
                format!("`{name}` takes a number, not a vector"),
            ));
            return;
        };
        let value = lowerer.slot(e, limit_slot(LIMIT_FIELDS[index], sigma));
        if let Some(slot) = self.limits.slot_mut(name) {
            *slot = Some(value);
        }
        self.spans[index] = Some(e.span.clone());
    }

    /// The checks of E0308 on the limits of joint `joint`, then the limits.
    /// `joint_vars` are the joint variables of the robot; `values` the parameters' values.
    pub(crate) fn finish(
        self,
        joint: &str,
        sigma: Sigma,
        is_joint_var: &dyn Fn(&str) -> bool,
        values: &HashMap<String, f64>,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> JointLimits {
        let LimitFields { limits, spans } = self;
        let mut numbers: [Option<f64>; 4] = [None; 4];
        for (index, (value, span)) in limits.values().into_iter().zip(&spans).enumerate() {
            let (Some(value), Some(span)) = (value, span) else { continue };
            let variables: Vec<&str> = value.symbols().into_iter().filter(|s| is_joint_var(s)).collect();
            if !variables.is_empty() {
                diagnostics.push(
                    Diagnostic::error(
                        "E0308",
                        span.clone(),
                        format!(
                            "the limit `{}` of joint `{joint}` uses the joint variable `{}`: a limit is a constant",
                            LIMIT_FIELDS[index], variables[0]
                        ),
                    )
                    .with_hint("write a number or a parameter"),
                );
                continue;
            }
            numbers[index] = number(value, values);
        }
        let [lower, upper, velocity, effort] = numbers;
        let [position, speed, force] = units(sigma);
        if let (Some(l), Some(u), Some(lower_span), Some(upper_span)) = (lower, upper, &spans[0], &spans[1])
            && l >= u
        {
            diagnostics.push(
                Diagnostic::error(
                    "E0308",
                    lower_span.clone(),
                    format!(
                        "the lower limit of joint `{joint}` is not below its upper limit: {} {position} ≥ {} {position}",
                        show(l),
                        show(u)
                    ),
                )
                .with_label(upper_span.clone(), "the upper limit")
                .with_hint("lower < upper: check the signs and the order of the two limits"),
            );
        }
        for (index, value, unit, what) in [(2, velocity, speed, "velocity"), (3, effort, force, "effort")] {
            if let (Some(x), Some(span)) = (value, &spans[index])
                && x <= 0.0
            {
                diagnostics.push(
                    Diagnostic::error(
                        "E0308",
                        span.clone(),
                        format!("the {what} limit of joint `{joint}` is not positive: {} {unit}", show(x)),
                    )
                    .with_hint(format!(
                        "the {what} limit bounds |{}|: a positive number; leave the field out for no limit",
                        if index == 2 { "q̇" } else { "Γ" }
                    )),
                );
            }
        }
        limits
    }
}

/// The SI units of a joint's position, speed and effort, for messages.
fn units(sigma: Sigma) -> [&'static str; 3] {
    if sigma == Sigma::Prismatic { ["m", "m/s", "N"] } else { ["rad", "rad/s", "N·m"] }
}

/// The value of a limit with the parameters' values, if it has one.
fn number(e: &Expr, values: &HashMap<String, f64>) -> Option<f64> {
    e.eval(&|s| values.get(s).copied()).filter(|x| x.is_finite())
}

/// The σ of the joint a limit field limits, or the message and hint of a limit field where
/// no joint moves.
fn moving_sigma(name: &str, carrier: &Carrier<'_>) -> Result<Sigma, (String, String)> {
    Err(match carrier {
        Carrier::Joint(sigma @ (Sigma::Revolute | Sigma::Prismatic)) => return Ok(*sigma),
        Carrier::Composite(type_name) => (
            format!("`{name}` on a composite joint (`{type_name}`): limits apply to one elementary joint"),
            "declare the elements as revolute or prismatic joints, each with its own limits".to_string(),
        ),
        Carrier::Closure => (
            format!("`{name}` on the closure frame: the closure frame k+B is fixed (σ = 2)"),
            "the closure frame takes gamma, b, alpha, d only; put the limits on the cut joint".to_string(),
        ),
        Carrier::Frame => (
            format!("`{name}` on a `frame`: a frame is fixed (σ = 2) and has no joint to limit"),
            "remove the field; limits belong to the revolute or prismatic joint that moves it".to_string(),
        ),
        Carrier::Fixed | Carrier::Joint(Sigma::Fixed) => (
            format!("`{name}` on a fixed joint: a fixed frame (σ = 2) has no joint variable to limit"),
            "remove the field, or make the joint revolute or prismatic".to_string(),
        ),
    })
}
