//! IR parameter expressions → symbolic graph.

use std::collections::{BTreeSet, HashMap};

use robotc_ir::{Expr, Func, Robot};
use robotc_symbolic::{ExprId, Graph, SymbolKind};

/// What the symbols of a robot are: their [`SymbolKind`] and, for parameters, their numeric
/// value.
///
/// - qj, q̇j, q̈j of every frame: [`SymbolKind::JOINT_VAR`], [`SymbolKind::VELOCITY`],
///   [`SymbolKind::ACCELERATION`], no value;
/// - declared parameters: [`SymbolKind::CONSTANT`], with the value of their value expression
///   when it evaluates to a number (recursively through other parameters: `param B = 2*A`);
/// - any other name (an undeclared constant such as `G3`): [`SymbolKind::CONSTANT`], no value.
#[derive(Clone, Debug, Default)]
pub struct SymbolMap {
    entries: HashMap<String, (SymbolKind, Option<f64>)>,
    joint_frames: HashMap<String, usize>,
    /// The joint positions, velocities and accelerations in frame order, then the declared
    /// parameters in declaration order: the order of [`SymbolMap::declare`].
    order: Vec<String>,
}

impl SymbolMap {
    /// The symbols of `robot`.
    pub fn new(robot: &Robot) -> SymbolMap {
        let mut map = SymbolMap::default();
        for f in &robot.frames {
            if let Some(v) = &f.joint {
                map.entries.insert(v.q.clone(), (SymbolKind::JOINT_VAR, None));
                map.entries.insert(v.qp.clone(), (SymbolKind::VELOCITY, None));
                map.entries.insert(v.qdp.clone(), (SymbolKind::ACCELERATION, None));
                map.joint_frames.insert(v.q.clone(), f.j);
            }
        }
        let joints: Vec<_> = robot.frames.iter().filter_map(|f| f.joint.as_ref()).collect();
        map.order.extend(joints.iter().map(|v| v.q.clone()));
        map.order.extend(joints.iter().map(|v| v.qp.clone()));
        map.order.extend(joints.iter().map(|v| v.qdp.clone()));
        let defs: HashMap<&str, &Expr> =
            robot.params.iter().filter_map(|p| p.value.as_ref().map(|v| (p.name.as_str(), v))).collect();
        for p in &robot.params {
            if map.entries.contains_key(&p.name) {
                continue;
            }
            let value = param_value(&p.name, &defs, &mut BTreeSet::new());
            map.entries.insert(p.name.clone(), (SymbolKind::CONSTANT, value));
            map.order.push(p.name.clone());
        }
        map
    }

    /// The symbols of `robot` and a fresh graph with them declared ([`SymbolMap::declare`]):
    /// how every model generator starts.
    pub fn with_graph(robot: &Robot) -> (SymbolMap, Graph) {
        let symbols = SymbolMap::new(robot);
        let mut g = Graph::new();
        symbols.declare(&mut g);
        (symbols, g)
    }

    /// Enters the robot's symbols in `g`'s symbol table (no nodes): joint positions q1 … qn,
    /// velocities, accelerations, then the declared parameters. Generated code lists its
    /// inputs in symbol-table order, so a model that starts with this lists t1 … t6 then D3,
    /// RL4 whatever order its computation first uses them in.
    pub fn declare(&self, g: &mut Graph) {
        for name in &self.order {
            if g.symbol_by_name(name).is_none() {
                let (kind, value) = self.get(name);
                let s = g.symbol(name, kind);
                if value.is_some() {
                    g.set_value(s, value);
                }
            }
        }
    }

    /// The kind and value of a symbol; `(CONSTANT, None)` for a name the robot does not declare.
    pub fn get(&self, name: &str) -> (SymbolKind, Option<f64>) {
        self.entries.get(name).copied().unwrap_or((SymbolKind::CONSTANT, None))
    }

    /// The frame whose joint variable is `name`.
    pub fn joint_frame(&self, name: &str) -> Option<usize> {
        self.joint_frames.get(name).copied()
    }
}

/// The numeric value of parameter `name`, through the parameters its value uses (cycles give
/// `None`).
fn param_value(name: &str, defs: &HashMap<&str, &Expr>, visiting: &mut BTreeSet<String>) -> Option<f64> {
    robotc_symbolic::budget::charge();
    let e = defs.get(name)?;
    if !visiting.insert(name.to_string()) {
        return None;
    }
    let lookup = |s: &str| -> Option<f64> {
        let mut v = visiting.clone();
        param_value(s, defs, &mut v)
    };
    let value = e.eval(&lookup);
    visiting.remove(name);
    value
}

/// An IR number: an exact rational stays exact, a float stays a float.
fn lower_number(g: &mut Graph, n: robotc_ir::Number) -> ExprId {
    match n {
        robotc_ir::Number::Rational(p, q) => g.rat(p, q),
        robotc_ir::Number::Float(x) => g.float(x),
    }
}

/// Converts an IR parameter expression into `g`: rationals stay exact, `Pi(r)` becomes the
/// exact multiple `r·π` ([`Graph::pi_times`]), symbols are created with the kind and value
/// that `symbols` gives them (a symbol already in the graph keeps its entry).
pub fn lower_expr(g: &mut Graph, e: &Expr, symbols: &SymbolMap) -> ExprId {
    match e {
        Expr::Num(n) => lower_number(g, *n),
        Expr::Pi(n) => match n {
            robotc_ir::Number::Rational(p, q) => g.pi_times(*p, *q),
            robotc_ir::Number::Float(x) => {
                let c = g.float(*x);
                let pi = g.pi();
                g.mul2(c, pi)
            }
        },
        Expr::Sym(name) => {
            if let Some(s) = g.symbol_by_name(name) {
                return g.sym(s);
            }
            let (kind, value) = symbols.get(name);
            let s = g.symbol(name, kind);
            if value.is_some() {
                g.set_value(s, value);
            }
            g.sym(s)
        }
        Expr::Neg(x) => {
            let x = lower_expr(g, x, symbols);
            g.neg(x)
        }
        Expr::Add(a, b) => {
            let (a, b) = (lower_expr(g, a, symbols), lower_expr(g, b, symbols));
            g.add2(a, b)
        }
        Expr::Sub(a, b) => {
            let (a, b) = (lower_expr(g, a, symbols), lower_expr(g, b, symbols));
            g.sub(a, b)
        }
        Expr::Mul(a, b) => {
            let (a, b) = (lower_expr(g, a, symbols), lower_expr(g, b, symbols));
            g.mul2(a, b)
        }
        Expr::Div(a, b) => {
            let (a, b) = (lower_expr(g, a, symbols), lower_expr(g, b, symbols));
            g.div(a, b)
        }
        Expr::Pow(a, k) => {
            let a = lower_expr(g, a, symbols);
            g.pow(a, *k)
        }
        Expr::Call(f, x) => {
            let x = lower_expr(g, x, symbols);
            match f {
                Func::Sin => g.sin(x),
                Func::Cos => g.cos(x),
                Func::Tan => {
                    let (s, c) = (g.sin(x), g.cos(x));
                    g.div(s, c)
                }
                Func::Sqrt => g.sqrt(x),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robotc_symbolic::{Node, Number};

    #[test]
    fn pi_multiples_and_rationals_stay_exact() {
        let mut g = Graph::new();
        let m = SymbolMap::default();
        let e = lower_expr(&mut g, &Expr::Pi(robotc_ir::Number::rational(-1, 2)), &m);
        assert_eq!(e, g.pi_times(-1, 2));
        let s = g.sin(e);
        assert_eq!(g.as_num(s), Some(Number::int(-1)));
        let r = lower_expr(&mut g, &Expr::Num(robotc_ir::Number::rational(9, 20)), &m);
        assert_eq!(g.as_num(r), Some(Number::rat(9, 20)));
    }

    #[test]
    fn symbols_get_kinds_and_values() {
        let mut robot = robotc_ir::Robot {
            name: "R".into(),
            structure: robotc_ir::Structure::Serial,
            frames: vec![],
            links: vec![],
            loops: vec![],
            params: vec![
                robotc_ir::Param { name: "A".into(), value: Some(Expr::Num(robotc_ir::Number::rational(1, 4))) },
                robotc_ir::Param {
                    name: "B".into(),
                    value: Some(Expr::Mul(Box::new(Expr::sym("A")), Box::new(Expr::Num(robotc_ir::Number::int(2))))),
                },
                robotc_ir::Param { name: "C".into(), value: None },
            ],
            gravity: Default::default(),
            base: Default::default(),
        };
        robot.params.push(robotc_ir::Param { name: "L".into(), value: Some(Expr::sym("L")) });
        let m = SymbolMap::new(&robot);
        assert_eq!(m.get("A"), (SymbolKind::CONSTANT, Some(0.25)));
        assert_eq!(m.get("B"), (SymbolKind::CONSTANT, Some(0.5)));
        assert_eq!(m.get("C"), (SymbolKind::CONSTANT, None));
        assert_eq!(m.get("L"), (SymbolKind::CONSTANT, None));
        let mut g = Graph::new();
        let b = lower_expr(&mut g, &Expr::sym("B"), &m);
        let Node::Sym(s) = g.node(b) else { panic!() };
        assert_eq!(g.symbol_info(*s).value, Some(0.5));
    }
}
