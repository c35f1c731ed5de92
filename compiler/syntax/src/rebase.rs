//! Moving the spans of a subtree: a robot taken out of its file gets spans relative to its
//! own start, so that an edit above it leaves it equal (see `robotc_db::queries::robot_ast`).

use crate::Span;
use crate::ast::*;

/// Subtracts `offset` from every span of a node (the node must start at or after `offset`).
pub trait Rebase {
    fn rebase(&mut self, offset: usize);
}

impl Rebase for Span {
    fn rebase(&mut self, offset: usize) {
        *self = self.start - offset..self.end - offset;
    }
}

impl<T: Rebase> Rebase for Option<T> {
    fn rebase(&mut self, offset: usize) {
        if let Some(x) = self {
            x.rebase(offset);
        }
    }
}

impl<T: Rebase> Rebase for Vec<T> {
    fn rebase(&mut self, offset: usize) {
        for x in self {
            x.rebase(offset);
        }
    }
}

impl<T: Rebase> Rebase for Box<T> {
    fn rebase(&mut self, offset: usize) {
        (**self).rebase(offset);
    }
}

impl<T> Rebase for Spanned<T> {
    fn rebase(&mut self, offset: usize) {
        self.span.rebase(offset);
    }
}

impl Rebase for Name {
    fn rebase(&mut self, offset: usize) {
        self.span.rebase(offset);
    }
}

impl Rebase for NameRef {
    fn rebase(&mut self, offset: usize) {
        self.span.rebase(offset);
    }
}

impl Rebase for Unit {
    fn rebase(&mut self, offset: usize) {
        self.span.rebase(offset);
    }
}

impl Rebase for Expr {
    fn rebase(&mut self, offset: usize) {
        self.span.rebase(offset);
        match &mut self.kind {
            ExprKind::Number { unit, .. } => unit.rebase(offset),
            ExprKind::Ident(_) => {}
            ExprKind::Neg(x) | ExprKind::Paren(x) => x.rebase(offset),
            ExprKind::Binary(_, a, b) => {
                a.rebase(offset);
                b.rebase(offset);
            }
            ExprKind::Call(f, args) => {
                f.rebase(offset);
                args.rebase(offset);
            }
        }
    }
}

impl Rebase for Value {
    fn rebase(&mut self, offset: usize) {
        match self {
            Value::Expr(e) => e.rebase(offset),
            Value::Vector(items, span) => {
                items.rebase(offset);
                span.rebase(offset);
            }
        }
    }
}

impl Rebase for Field {
    fn rebase(&mut self, offset: usize) {
        self.name.rebase(offset);
        self.value.rebase(offset);
        self.span.rebase(offset);
    }
}

impl Rebase for Block {
    fn rebase(&mut self, offset: usize) {
        self.fields.rebase(offset);
        self.span.rebase(offset);
    }
}

impl Rebase for CutDecl {
    fn rebase(&mut self, offset: usize) {
        self.name.rebase(offset);
        self.kind.rebase(offset);
        self.modifiers.rebase(offset);
        self.from.rebase(offset);
        self.to.rebase(offset);
        self.block.rebase(offset);
        self.span.rebase(offset);
    }
}

impl Rebase for Stmt {
    fn rebase(&mut self, offset: usize) {
        match self {
            Stmt::Param(p) => {
                p.name.rebase(offset);
                p.value.rebase(offset);
                p.span.rebase(offset);
            }
            Stmt::Joint(j) => {
                j.name.rebase(offset);
                j.kind.rebase(offset);
                j.modifiers.rebase(offset);
                j.antecedent.rebase(offset);
                j.block.rebase(offset);
                j.span.rebase(offset);
            }
            Stmt::Link(l) => {
                l.target.rebase(offset);
                match &mut l.body {
                    LinkBody::General(span) | LinkBody::Massless(span) => span.rebase(offset),
                    LinkBody::Block(block) => block.rebase(offset),
                }
                l.base.rebase(offset);
                l.span.rebase(offset);
            }
            Stmt::Wrench(w) => {
                w.target.rebase(offset);
                w.block.rebase(offset);
                w.span.rebase(offset);
            }
            Stmt::Loop(l) => {
                l.name.rebase(offset);
                l.cut.rebase(offset);
                l.closure.rebase(offset);
                l.span.rebase(offset);
            }
            Stmt::Gravity(g) => {
                g.value.rebase(offset);
                g.span.rebase(offset);
            }
            Stmt::Base(b) => {
                b.mobile.rebase(offset);
                b.block.rebase(offset);
                b.span.rebase(offset);
            }
        }
    }
}

impl Rebase for Robot {
    fn rebase(&mut self, offset: usize) {
        self.name.rebase(offset);
        self.stmts.rebase(offset);
        self.span.rebase(offset);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::parse;

    /// A robot taken out of a file and rebased equals the same robot parsed alone.
    #[test]
    fn rebasing_equals_parsing_alone() {
        let first = "robot A { joint a1 revolute on base }\n";
        let second = "robot B {\n  param D3 = 0.45 m\n  joint j1 revolute on base { alpha = -pi/2, d = 2 * D3 }\n  link j1 { mass = 2 kg, com = [0, 0, 0.1 m] }\n  wrench j1 { FZ = -5 N }\n  loop L { cut c revolute between j1 and base { d = D3 } closure { gamma = 90 deg } }\n  gravity [0, 0, -9.81 m/s^2]\n  base mobile\n}\n";
        let (file, _) = parse(&format!("{first}{second}"));
        let Item::Robot(mut b) = file.items[1].clone() else { panic!() };
        b.rebase(first.len());
        let (alone, _) = parse(second);
        let Item::Robot(expected) = &alone.items[0] else { panic!() };
        assert_eq!(&b, expected);
    }
}
