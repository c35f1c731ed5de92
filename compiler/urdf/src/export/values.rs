//! The numbers of a robot for URDF, which holds numbers only: every table cell evaluated with
//! the values given, then the parameters' own values; the joint variables at 0 (a URDF origin is
//! the joint's placement at q = 0).

use std::collections::{BTreeMap, HashMap, HashSet};

use robotc_ir::{Expr, Robot};

use super::ExportMessage;

/// The symbols' values for one robot.
pub struct Values<'a> {
    given: &'a BTreeMap<String, f64>,
    params: HashMap<&'a str, f64>,
    joints: HashSet<&'a str>,
    /// The symbols met without a value, in the order they were met, each once.
    missing: std::cell::RefCell<Vec<String>>,
}

impl<'a> Values<'a> {
    pub fn new(robot: &'a Robot, given: &'a BTreeMap<String, f64>) -> Values<'a> {
        Values {
            given,
            params: robotc_ir::param_values(&robot.params),
            joints: robot.frames.iter().filter_map(|f| f.joint.as_ref()).map(|v| v.q.as_str()).collect(),
            missing: Default::default(),
        }
    }

    /// Whether `symbol` is a joint variable.
    pub fn is_joint(&self, symbol: &str) -> bool {
        self.joints.contains(symbol)
    }

    fn lookup(&self, symbol: &str, joint: Option<(&str, f64)>) -> Option<f64> {
        if let Some((q, value)) = joint
            && q == symbol
        {
            return Some(value);
        }
        if self.joints.contains(symbol) {
            return Some(0.0);
        }
        self.given.get(symbol).or_else(|| self.params.get(symbol)).copied()
    }

    /// The value of `symbol`, not recorded as missing when it has none.
    pub fn peek(&self, symbol: &str) -> Option<f64> {
        self.lookup(symbol, None)
    }

    /// The value of `e`, the joint variables at 0; a symbol without a value is recorded and
    /// the result is `None`.
    pub fn eval(&self, e: &Expr) -> Option<f64> {
        self.eval_with(e, None)
    }

    /// The value of `e` with the joint variable `joint.0` at `joint.1`, the others at 0.
    pub fn eval_with(&self, e: &Expr, joint: Option<(&str, f64)>) -> Option<f64> {
        let value = e.eval(&|s| self.lookup(s, joint));
        if value.is_none() {
            let mut missing = self.missing.borrow_mut();
            for s in e.symbols() {
                if self.lookup(s, joint).is_none() && !missing.iter().any(|m| m == s) {
                    missing.push(s.to_string());
                }
            }
        }
        value
    }

    /// The value of `e` (the cell `what`), which must be finite: `errors` gets why not.
    pub fn number(&self, e: &Expr, what: &str, errors: &mut Vec<ExportMessage>) -> f64 {
        match self.eval(e) {
            Some(v) if v.is_finite() => v,
            Some(v) => {
                errors.push(ExportMessage::new(format!("{what} = {} is {v} at the values given", e.symo()), None));
                0.0
            }
            // recorded as missing: reported once for all
            None => 0.0,
        }
    }

    /// The error naming every symbol that had no value, if any.
    pub fn missing_error(&self) -> Option<ExportMessage> {
        let missing = self.missing.borrow();
        let first = missing.first()?;
        Some(ExportMessage::new(
            format!("URDF holds numbers only: no value for {} symbol(s): {}", missing.len(), missing.join(", ")),
            Some(format!("give their values in a JSON object with --values (`{{\"{first}\": 0.1, …}}`)")),
        ))
    }
}
