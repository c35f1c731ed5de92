//! Validation of a lowered geometry: the frame errors that need the whole numbered tree.
//! (Errors found while lowering one frame are reported by `geometry`.)
//!
//! Loop compatibility (the rank of Wp) and mobility need the kinematic models; they will be
//! added here as further checks over the same `Geometry`.

use std::collections::HashMap;

use robotc_ir::{FrameRole, Sigma};
use robotc_syntax::Diagnostic;

use crate::geometry::Geometry;

/// Every check over the numbered geometry.
pub fn validate_geometry(g: &Geometry) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    single_successor_offsets(g, &mut out);
    active_count(g, &mut out);
    if g.tree_valid {
        for index in 0..g.loops.len() {
            loop_checks(g, index, &mut out);
        }
    }
    out
}

/// γj and bj are needed only when link a(j) has several successors (guide 1.4, 5.4.1.1:
/// "in serial robots γj and bj are equal to zero").
fn single_successor_offsets(g: &Geometry, out: &mut Vec<Diagnostic>) {
    // The successors of every link, counted once (counting them per frame is quadratic).
    let mut successors_of: HashMap<usize, usize> = HashMap::new();
    for f in &g.frames {
        *successors_of.entry(f.ant).or_default() += 1;
    }
    for (frame, source) in g.frames.iter().zip(&g.sources) {
        if frame.role != FrameRole::Tree || frame.composite.as_ref().is_some_and(|(_, e)| *e > 1) {
            continue;
        }
        let successors = successors_of[&frame.ant];
        if successors != 1 {
            continue;
        }
        for (field, value) in [("gamma", &frame.gamma), ("b", &frame.b)] {
            // Offsets that come from a joint type are the type's business, not the user's.
            let Some(span) = source.field(field).cloned() else { continue };
            if value.is_zero() {
                continue;
            }
            out.push(
                Diagnostic::warning(
                    "W0301",
                    span,
                    format!(
                        "{field} is not 0 on `{}`, but its antecedent has a single successor: γ and b are only needed where a link carries several joints (guide 1.4)",
                        frame.name
                    ),
                )
                .with_hint(format!(
                    "place x of the antecedent frame along the common normal to z{} (then γ = b = 0), or move the offset into alpha, d, theta, r of the antecedent",
                    frame.j
                )),
            );
        }
    }
}

/// N active joints cannot exceed the joints of the tree (guide 1.5).
fn active_count(g: &Geometry, out: &mut Vec<Diagnostic>) {
    let active = g.frames.iter().filter(|f| f.mu).count();
    let tree_joints = g.frames[..g.n_tree].iter().filter(|f| f.sigma != Sigma::Fixed).count();
    if active > tree_joints {
        let span = g
            .frames
            .iter()
            .zip(&g.sources)
            .find(|(f, _)| f.mu && f.role != FrameRole::Tree)
            .map(|(_, s)| s.name.clone());
        out.push(
            Diagnostic::error(
                "E0404",
                span.unwrap_or(0..0),
                format!("{active} active joints, but the equivalent tree has only {tree_joints} joints"),
            )
            .with_hint("the actuated joints are joints of the tree; cut joints are passive"),
        );
    }
}

/// The links of the branch from the root of a loop (exclusive) to `link` (inclusive).
fn branch(g: &Geometry, link: usize, root: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut k = link;
    while k != root && k != 0 {
        out.push(k);
        k = g.frames[k - 1].ant;
    }
    out
}

fn loop_checks(g: &Geometry, index: usize, out: &mut Vec<Diagnostic>) {
    let lp = &g.loops[index];
    let Some(source) = g.loop_sources.iter().find(|s| s.cut_name.as_ref() == Some(&g.sources[lp.cut - 1].name)) else {
        return;
    };
    // the inner elements of a composite cut joint are not links of the branch
    let side_i: Vec<usize> = branch(g, lp.i, lp.root).into_iter().filter(|k| !lp.cut_elements.contains(k)).collect();
    let side_j = branch(g, lp.j, lp.root);

    // A loop has at least 3 independent constraint equations (a planar loop has 3; guide
    // 1.5): it needs that many passive joints, the cut joint included.
    let passive: Vec<usize> = side_i
        .iter()
        .chain(&side_j)
        .copied()
        .filter(|&k| g.frames[k - 1].sigma != Sigma::Fixed && !g.frames[k - 1].mu)
        .collect();
    if passive.len() + 1 < 3 {
        out.push(
            Diagnostic::warning(
                "W0401",
                source.name.clone(),
                format!(
                    "loop `{}` has {} passive joint(s), the cut joint included; a planar loop has 3 constraint equations and a spatial one up to 6",
                    lp.name,
                    passive.len() + 1
                ),
            )
            .with_hint("make joints of the loop passive: the active joints must stay independent"),
        );
    }

    // Section 1.5a: cut so that the two branches from the root have lengths as equal as
    // possible (it lowers the cost of the dynamic model).
    let (li, lj) = (side_i.len() as i64, side_j.len() as i64);
    let current = (li - lj).abs();
    let total = li + lj;
    // Cutting at the joint of link k of side A (position m from the root, 1-based) leaves
    // m − 1 links on that side and total − m + 1 on the other.
    let mut best: Option<(i64, usize)> = None;
    for (side, len) in [(&side_i, li), (&side_j, lj)] {
        for (pos_from_link, &k) in side.iter().enumerate() {
            let f = &g.frames[k - 1];
            // (not at an element of a composite joint: its virtual links count in the lengths)
            if f.sigma == Sigma::Fixed || f.mu || f.composite.is_some() {
                continue;
            }
            let m = len - pos_from_link as i64;
            let diff = ((m - 1) - (total - m + 1)).abs();
            if best.is_none_or(|(d, _)| diff < d) {
                best = Some((diff, k));
            }
        }
    }
    if let Some((diff, k)) = best
        && current - diff >= 2
    {
        out.push(
            Diagnostic::hint_only(
                "H0401",
                source.name.clone(),
                format!(
                    "the cut of loop `{}` leaves branches of {li} and {lj} links from the root; cutting at `{}` would balance them ({} links apart), which lowers the cost of the dynamic model (guide 1.5a)",
                    lp.name, g.frames[k - 1].name, diff
                ),
            )
            .with_hint(format!("cut the loop at the passive joint `{}`", g.frames[k - 1].name)),
        );
    }
}
