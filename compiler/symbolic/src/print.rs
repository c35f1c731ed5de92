//! Plain infix printing with minimal parentheses: `S1*C2 - D3*S2`, `x^2/(2*y)`, `sin(t1 + t2)`.

use std::fmt;

use crate::graph::{ExprId, Graph, Node};
use crate::number::Number;

const ADD: u8 = 1;
const MUL: u8 = 2;
const POW: u8 = 3;
const ATOM: u8 = 4;

/// An expression ready to be printed (see [`Graph::display`]).
pub struct ExprDisplay<'a> {
    graph: &'a Graph,
    expr: ExprId,
}

impl fmt::Display for ExprDisplay<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&text(self.graph, self.expr, 0))
    }
}

impl Graph {
    /// The expression in plain infix with minimal parentheses. Symbols print as their names,
    /// π as `pi`, functions as `sin(x)`, `cos(x)`, `sqrt(x)`, `atan2(y, x)`, `sign(x)`.
    pub fn display(&self, expr: ExprId) -> ExprDisplay<'_> {
        ExprDisplay { graph: self, expr }
    }

    /// `self.display(expr).to_string()`.
    pub fn print(&self, expr: ExprId) -> String {
        text(self, expr, 0)
    }
}

fn wrap(s: String, prec: u8, ctx: u8) -> String {
    if prec < ctx { format!("({s})") } else { s }
}

/// The text of `e`, parenthesised if its precedence is below `ctx`.
fn text(g: &Graph, e: ExprId, ctx: u8) -> String {
    match g.node(e) {
        Node::Add(ts) => {
            let mut s = String::new();
            for (i, &t) in ts.iter().enumerate() {
                let (neg, body) = signed(g, t);
                match (i, neg) {
                    (0, true) => s.push('-'),
                    (0, false) => {}
                    (_, true) => s.push_str(" - "),
                    (_, false) => s.push_str(" + "),
                }
                s.push_str(&body);
            }
            wrap(s, ADD, ctx)
        }
        Node::Num(_) | Node::Mul(_) => {
            let (neg, body) = signed(g, e);
            if neg {
                wrap(format!("-{body}"), ADD, ctx)
            } else {
                let prec = match g.node(e) {
                    Node::Num(Number::Rat(_, 1)) => ATOM,
                    Node::Num(Number::Rat(..)) => MUL,
                    Node::Num(Number::Float(_)) => ATOM,
                    _ => MUL,
                };
                wrap(body, prec, ctx)
            }
        }
        Node::Pi => "pi".to_owned(),
        Node::Sym(s) => g.symbol_info(*s).name.clone(),
        Node::Pow(b, k) if *k > 0 => wrap(format!("{}^{k}", text(g, *b, ATOM)), POW, ctx),
        Node::Pow(b, k) => wrap(format!("1/{}", power(g, *b, k.unsigned_abs())), MUL, ctx),
        Node::Sin(x) => format!("sin({})", text(g, *x, 0)),
        Node::Cos(x) => format!("cos({})", text(g, *x, 0)),
        Node::Sqrt(x) => format!("sqrt({})", text(g, *x, 0)),
        Node::Sign(x) => format!("sign({})", text(g, *x, 0)),
        Node::Atan2(y, x) => format!("atan2({}, {})", text(g, *y, 0), text(g, *x, 0)),
    }
}

fn power(g: &Graph, b: ExprId, k: u32) -> String {
    if k == 1 { text(g, b, ATOM) } else { format!("{}^{k}", text(g, b, ATOM)) }
}

/// `(negative, text of the absolute value)` of a term (the text has precedence ≥ MUL).
fn signed(g: &Graph, e: ExprId) -> (bool, String) {
    match g.node(e) {
        Node::Num(n) => {
            let neg = n.is_negative();
            (neg, if neg { -*n } else { *n }.to_string())
        }
        Node::Mul(fs) => {
            let (coeff, factors) = match g.node(fs[0]) {
                Node::Num(c) => (*c, &fs[1..]),
                _ => (Number::ONE, &fs[..]),
            };
            let neg = coeff.is_negative();
            let c = if neg { -coeff } else { coeff };
            let mut num: Vec<String> = Vec::new();
            let mut den: Vec<String> = Vec::new();
            match c {
                Number::Rat(p, q) => {
                    if p != 1 {
                        num.push(p.to_string());
                    }
                    if q != 1 {
                        den.push(q.to_string());
                    }
                }
                Number::Float(x) => {
                    if x != 1.0 {
                        num.push(format!("{x:?}"));
                    }
                }
            }
            for &f in factors {
                match g.node(f) {
                    Node::Pow(b, k) if *k < 0 => den.push(power(g, *b, k.unsigned_abs())),
                    _ => num.push(text(g, f, MUL)),
                }
            }
            let mut s = if num.is_empty() { "1".to_owned() } else { num.join("*") };
            match den.len() {
                0 => {}
                1 => {
                    s.push('/');
                    s.push_str(&den[0]);
                }
                _ => {
                    s.push_str("/(");
                    s.push_str(&den.join("*"));
                    s.push(')');
                }
            }
            (neg, s)
        }
        _ => (false, text(g, e, MUL)),
    }
}
