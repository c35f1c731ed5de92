//! The numeric values of a robot's parameters.

use std::collections::HashMap;

use crate::{Expr, Param};

/// The numeric value of every parameter whose value evaluates to a number, through the
/// parameters its value uses (`param B = 2*A`). A parameter in a cycle of definitions (E0107),
/// or that uses one, a symbolic parameter or an unknown name has no value. A value may be
/// infinite or NaN (an overflow, a division by zero): the front end reports it (E0203–E0207).
///
/// Each value is evaluated once, after the values it uses (an iterative depth-first walk of
/// the definitions): linear in the parameters and the size of their values, whatever their
/// sharing (`p1 = p0 + p0`, `p2 = p1 + p1`, … costs one evaluation a parameter) or their depth
/// (a chain of 100,000 definitions does not recurse).
pub fn param_values(params: &[Param]) -> HashMap<&str, f64> {
    let defs: HashMap<&str, &Expr> =
        params.iter().filter_map(|p| p.value.as_ref().map(|v| (p.name.as_str(), v))).collect();
    // `None` while a parameter is being evaluated (its dependencies are on the stack), then
    // its value, if it has one.
    let mut state: HashMap<&str, Option<f64>> = HashMap::with_capacity(defs.len());
    let mut stack: Vec<(&str, bool)> = Vec::new();
    for p in params {
        stack.push((p.name.as_str(), false));
        while let Some((name, ready)) = stack.pop() {
            let Some(&value) = defs.get(name) else { continue };
            if ready {
                let v = value.eval(&|s| state.get(s).copied().flatten());
                state.insert(name, v);
                continue;
            }
            if state.contains_key(name) {
                continue;
            }
            // a dependency met again before its value is known is on the stack: a cycle,
            // whose members keep no value
            state.insert(name, None);
            stack.push((name, true));
            for dep in value.symbols() {
                if defs.contains_key(dep) && !state.contains_key(dep) {
                    stack.push((dep, false));
                }
            }
        }
    }
    state.into_iter().filter_map(|(name, v)| Some((name, v?))).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Number;

    fn param(name: &str, value: Option<Expr>) -> Param {
        Param { name: name.into(), value }
    }

    fn sum(a: &str, b: Expr) -> Expr {
        Expr::Add(Box::new(Expr::sym(a)), Box::new(b))
    }

    #[test]
    fn values_go_through_other_parameters_and_stop_at_cycles() {
        let one = || Expr::Num(Number::int(1));
        let params = vec![
            param("B", Some(Expr::Mul(Box::new(Expr::sym("A")), Box::new(Expr::Num(Number::int(2)))))),
            param("A", Some(Expr::Num(Number::rational(1, 4)))),
            param("S", None),
            param("C", Some(sum("S", one()))),
            param("X", Some(sum("Y", one()))),
            param("Y", Some(sum("X", one()))),
            param("Z", Some(sum("X", one()))),
            param("L", Some(Expr::sym("L"))),
            param("U", Some(sum("undeclared", one()))),
        ];
        let values = param_values(&params);
        assert_eq!(values.get("A"), Some(&0.25));
        assert_eq!(values.get("B"), Some(&0.5), "declared before the parameter it uses");
        for name in ["S", "C", "X", "Y", "Z", "L", "U"] {
            assert_eq!(values.get(name), None, "{name}");
        }
    }

    /// `p_i = p_(i-1) + p_(i-1)`: 2^i, each parameter evaluated once (naively, p_k costs 2^k
    /// evaluations: this does not finish); from 1024 doublings on, the value overflows.
    #[test]
    fn a_doubling_chain_is_evaluated_once_per_parameter() {
        let mut params = vec![param("p0", Some(Expr::Num(Number::int(1))))];
        for i in 1..=1100 {
            let prev = Expr::sym(format!("p{}", i - 1));
            params.push(param(&format!("p{i}"), Some(Expr::Add(Box::new(prev.clone()), Box::new(prev)))));
        }
        let values = param_values(&params);
        assert_eq!(values.get("p64"), Some(&2f64.powi(64)));
        assert_eq!(values.get("p1023"), Some(&2f64.powi(1023)));
        assert_eq!(values.get("p1024"), Some(&f64::INFINITY), "2^1024 is beyond f64");
        assert_eq!(values.get("p1100"), Some(&f64::INFINITY));
    }

    /// A chain of 50,000 definitions, declared from the last to the first: no recursion (a
    /// recursive evaluation overflows the stack of a test thread), and p_i = i + 1.
    #[test]
    fn a_long_chain_does_not_recurse() {
        let n = 50_000;
        let mut params: Vec<Param> = (1..n)
            .map(|i| param(&format!("p{i}"), Some(sum(&format!("p{}", i - 1), Expr::Num(Number::int(1))))))
            .collect();
        params.reverse();
        params.push(param("p0", Some(Expr::Num(Number::int(1)))));
        let values = param_values(&params);
        assert_eq!(values.len(), n);
        assert_eq!(values.get(format!("p{}", n - 1).as_str()), Some(&(n as f64)));
    }
}
