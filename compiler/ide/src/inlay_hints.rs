//! Inlay hints: the frame numbers and σ, μ after every joint's name (from the robot IR, so
//! they are what `robotc table` prints), and degrees after the radian literals of angle fields.

use std::ops::Range;
use std::path::Path;

use robotc_db::{Db, SourceFile, queries};
use robotc_ir::{Frame, Robot};
use robotc_syntax::ast::{self, Item, Stmt};

use crate::hover::{block_exprs, degrees, joint_frames, robot_ir};
use crate::{Analysis, Cancellable};

/// What an inlay hint shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum InlayKind {
    /// Frame numbers after a joint's name: `j = 2, a(j) = 1`.
    Frame,
    /// σ and μ.
    Type,
    /// A value in other units (degrees for a radian literal).
    Value,
}

/// An inlay hint shown at `offset` (after the text before it).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InlayHint {
    pub offset: usize,
    pub label: String,
    pub kind: InlayKind,
    pub tooltip: Option<String>,
}

impl Analysis {
    /// The inlay hints of the file (within `range` when given).
    pub fn inlay_hints(&self, path: &Path, range: Option<Range<usize>>) -> Cancellable<Vec<InlayHint>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        let mut hints = self.with_db(|db| file_hints(db, file))?;
        if let Some(range) = range {
            hints.retain(|h| range.start <= h.offset && h.offset <= range.end);
        }
        hints.sort_by_key(|h| h.offset);
        Ok(hints)
    }
}

fn file_hints(db: &dyn Db, file: SourceFile) -> Vec<InlayHint> {
    let tree = &queries::parse_file(db, file).file;
    let mut out = Vec::new();
    for item in &tree.items {
        match item {
            Item::Robot(r) => {
                if let Some((robot, _)) = robot_ir(db, file, &r.name.text) {
                    robot_hints(&robot, r, &mut out);
                }
                for b in robot_geometric_blocks(r) {
                    angle_hints(b, &mut out);
                }
            }
            Item::JointType(t) => {
                for e in &t.elements {
                    if let Some(b) = &e.block {
                        angle_hints(b, &mut out);
                    }
                }
            }
            Item::Use(_) => {}
        }
    }
    out
}

/// The blocks of a robot whose fields are geometric: joints, frames, cut joints, closures.
fn robot_geometric_blocks(r: &ast::Robot) -> Vec<&ast::Block> {
    let mut out = Vec::new();
    for s in &r.stmts {
        match s {
            Stmt::Joint(j) => out.extend(j.block.iter()),
            Stmt::Loop(l) => {
                if let Some(c) = &l.cut {
                    out.extend(c.block.iter());
                }
                out.extend(l.closure.iter());
            }
            _ => {}
        }
    }
    out
}

fn frame_hints(robot: &Robot, frames: &[&Frame], offset: usize, numbers: bool, out: &mut Vec<InlayHint>) {
    let (Some(first), Some(last)) = (frames.first(), frames.last()) else { return };
    let ant = first.ant;
    let ant_name =
        if ant == 0 { "base".to_string() } else { robot.frame(ant).map(|f| f.name.clone()).unwrap_or_default() };
    let label = if frames.len() == 1 {
        format!("j = {}, a(j) = {ant}", first.j)
    } else {
        format!("j = {}…{}, a(j) = {ant}", first.j, last.j)
    };
    let tooltip = if frames.len() == 1 {
        format!("frame {} ({}), antecedent {ant} ({ant_name})", first.j, first.name)
    } else {
        let names: Vec<String> = frames.iter().map(|f| format!("{} {}", f.j, f.name)).collect();
        format!("frames {}; antecedent of the first: {ant} ({ant_name})", names.join(", "))
    };
    if numbers {
        out.push(InlayHint { offset, label, kind: InlayKind::Frame, tooltip: Some(tooltip) });
    }
    let sigmas: Vec<String> = frames.iter().map(|f| f.sigma.code().to_string()).collect();
    let sigma =
        if sigmas.iter().all(|s| *s == sigmas[0]) { sigmas[0].clone() } else { format!("({})", sigmas.join(" ")) };
    let mu = if frames.iter().all(|f| f.mu) {
        "1".to_string()
    } else if frames.iter().all(|f| !f.mu) {
        "0".to_string()
    } else {
        let mus: Vec<String> = frames.iter().map(|f| u8::from(f.mu).to_string()).collect();
        format!("({})", mus.join(" "))
    };
    out.push(InlayHint {
        offset,
        label: format!("σ = {sigma}, μ = {mu}"),
        kind: InlayKind::Type,
        tooltip: Some("σ: 0 revolute, 1 prismatic, 2 fixed; μ: 1 active, 0 passive".to_string()),
    });
}

fn robot_hints(robot: &Robot, r: &ast::Robot, out: &mut Vec<InlayHint>) {
    for s in &r.stmts {
        match s {
            Stmt::Joint(j) => {
                let frames = joint_frames(robot, &j.name.text);
                // an antecedent that did not resolve lowers to a placeholder 0: no numbers then
                let resolved = frames.first().is_none_or(|f| f.ant != 0) || j.antecedent.text == "base";
                frame_hints(robot, &frames, j.name.span.end, resolved, out);
            }
            Stmt::Loop(l) => {
                if let Some(c) = &l.cut {
                    let frames = joint_frames(robot, &c.name.text);
                    frame_hints(robot, &frames, c.name.span.end, true, out);
                }
                if let (Some(b), Some(lp)) = (&l.closure, robot.loops.iter().find(|x| x.name == l.name.text))
                    && let Some(f) = robot.frame(lp.closure)
                {
                    out.push(InlayHint {
                        offset: b.span.start,
                        label: format!("j = {}, a(j) = {}", f.j, f.ant),
                        kind: InlayKind::Frame,
                        tooltip: Some(format!("closure frame k+B = {}, fixed on link {}", f.j, f.ant)),
                    });
                }
            }
            _ => {}
        }
    }
}

fn angle_hints(b: &ast::Block, out: &mut Vec<InlayHint>) {
    let mut exprs = Vec::new();
    block_exprs(b, &mut exprs);
    for (field, e) in exprs {
        if matches!(field, "gamma" | "alpha" | "theta") {
            literals(e, false, out);
        }
    }
}

/// The radian literals of an angle: the value itself or terms of sums, not factors (`2 * pi`);
/// `negative` when the literal is negated (`-1.57`, `x - 0.1`).
fn literals(e: &ast::Expr, negative: bool, out: &mut Vec<InlayHint>) {
    match &e.kind {
        ast::ExprKind::Number { text, unit } => {
            if unit.as_ref().is_some_and(|u| u.text != "rad") {
                return;
            }
            let Ok(value) = text.parse::<f64>() else { return };
            let value = if negative { -value } else { value };
            if value == 0.0 || !value.is_finite() {
                return;
            }
            out.push(InlayHint {
                offset: e.span.end,
                label: format!("≈ {}°", degrees(value)),
                kind: InlayKind::Value,
                tooltip: Some(format!("{}{text} rad = {}°", if negative { "-" } else { "" }, degrees(value))),
            });
        }
        ast::ExprKind::Neg(x) => literals(x, !negative, out),
        ast::ExprKind::Paren(x) => literals(x, negative, out),
        ast::ExprKind::Binary(op @ (ast::BinOp::Add | ast::BinOp::Sub), a, b) => {
            literals(a, negative, out);
            literals(b, negative != (*op == ast::BinOp::Sub), out);
        }
        _ => {}
    }
}
