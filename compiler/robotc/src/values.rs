//! The keys of `--values` (read by [`crate::model::read_values`]) against the symbols of the
//! robot or the model: a key that is none of them is a typo until shown otherwise, and the
//! warning names the symbols it may have meant.

use std::collections::BTreeMap;
use std::path::Path;

use robotc_ir::{Expr, Robot};
use robotc_models::ModelListing;
use robotc_symbolic::SymbolKind;

use crate::report::Reporter;

/// Every symbol of `robot`, in table order: the joint variables q, q̇, q̈ and the declared
/// parameters (the inputs' order of generated code), then the other symbols of the tables
/// (geometric, dynamic, gravity, base) in the order they appear.
pub fn robot_symbols(robot: &Robot) -> Vec<String> {
    let joints: Vec<_> = robot.frames.iter().filter_map(|f| f.joint.as_ref()).collect();
    let mut names: Vec<String> = Vec::new();
    names.extend(joints.iter().map(|v| v.q.clone()));
    names.extend(joints.iter().map(|v| v.qp.clone()));
    names.extend(joints.iter().map(|v| v.qdp.clone()));
    names.extend(robot.params.iter().map(|p| p.name.clone()));
    let frames = robot.frames.iter().flat_map(|f| f.params().into_iter().chain(&f.stiffness));
    let links = robot.links.iter().flat_map(|l| l.params().into_iter().chain([&l.gr]).chain(&l.wrench));
    let base = &robot.base;
    let base = base.z.iter().flatten().chain(&base.w).chain(&base.wp).chain(&base.v).chain(&base.vp);
    let exprs: Vec<&Expr> = frames.chain(links).chain(&robot.gravity).chain(base).collect();
    for e in exprs {
        names.extend(e.symbols().into_iter().map(str::to_string));
    }
    dedup(names)
}

/// The symbols a model of `robot` takes values for: the robot's, then the model's own inputs
/// (the torques of `ddm`, the references and gains of a control law, …).
pub fn model_symbols(robot: &Robot, listing: &ModelListing) -> Vec<String> {
    let mut names = robot_symbols(robot);
    names.extend(listing.graph.symbols().iter().filter(|s| s.kind != SymbolKind::INTERMEDIATE).map(|s| s.name.clone()));
    dedup(names)
}

/// The names in order, each once.
fn dedup(names: Vec<String>) -> Vec<String> {
    let mut seen = std::collections::HashSet::new();
    names.into_iter().filter(|n| seen.insert(n.clone())).collect()
}

/// A key of `--values` that is no known symbol, and the symbols it may have meant.
#[derive(Debug, PartialEq, Eq)]
pub struct UnknownKey {
    pub key: String,
    pub suggestions: Vec<String>,
}

/// The keys of `values` that are not in `known`, each with [`suggestions`].
pub fn unknown_keys(values: &BTreeMap<String, f64>, known: &[String]) -> Vec<UnknownKey> {
    values
        .keys()
        .filter(|k| !known.contains(k))
        .map(|k| UnknownKey { key: k.clone(), suggestions: suggestions(k, known) })
        .collect()
}

/// The most suggestions a warning gives.
const MAX_SUGGESTIONS: usize = 3;

/// The symbols `key` may be a typo of. The rule: the names equal to it ignoring case, if any
/// (`d3` → `D3`); else the names at an edit distance (Levenshtein, ignoring case) of at most 1
/// for a key of up to 3 characters and at most 2 for a longer one, the closest first, and among
/// equally close those that start with the same letter (ignoring case), then table order; at
/// most [`MAX_SUGGESTIONS`]. `Q1` suggests `QP1`, then `t1`, `M1`.
pub fn suggestions(key: &str, known: &[String]) -> Vec<String> {
    let lower = key.to_lowercase();
    let same: Vec<String> = known.iter().filter(|n| n.to_lowercase() == lower).cloned().collect();
    if !same.is_empty() {
        return same;
    }
    let limit = if key.chars().count() <= 3 { 1 } else { 2 };
    let first = lower.chars().next();
    let mut close: Vec<(usize, bool, usize, &String)> = known
        .iter()
        .enumerate()
        .filter_map(|(order, name)| {
            let name_lower = name.to_lowercase();
            let d = edit_distance(&lower, &name_lower);
            (d <= limit).then(|| (d, name_lower.chars().next() != first, order, name))
        })
        .collect();
    close.sort();
    close.into_iter().take(MAX_SUGGESTIONS).map(|(.., name)| name.clone()).collect()
}

/// The Levenshtein distance between `a` and `b`, in characters.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

/// Warns of every key of `values` (read from `path`) that is no symbol of `known`: a typo such
/// as `Q1` would otherwise be ignored without a word.
pub fn warn_unknown(out: &Reporter, path: &Path, values: &BTreeMap<String, f64>, robot: &str, known: &[String]) {
    for unknown in unknown_keys(values, known) {
        let quoted: Vec<String> = unknown.suggestions.iter().map(|s| format!("`{s}`")).collect();
        let hint = match quoted.split_last() {
            None => None,
            Some((last, [])) => Some(format!("did you mean {last}?")),
            Some((last, rest)) => Some(format!("did you mean {} or {last}?", rest.join(", "))),
        };
        let message = format!("`{}` in {} is not a symbol of {robot}: it is ignored", unknown.key, path.display());
        out.warning(&message, hint.as_deref());
    }
}

/// [`warn_unknown`] for a command that reads `--values` itself, against the symbols of
/// the robot.
pub fn warn_unknown_of(out: &Reporter, robot: &Robot, path: Option<&Path>) -> Result<(), String> {
    if let Some(path) = path {
        let values = crate::model::read_values(path)?;
        warn_unknown(out, path, &values, &robot.name, &robot_symbols(robot));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn edit_distance_counts_insertions_deletions_and_substitutions() {
        for (a, b, d) in [("", "", 0), ("q1", "qp1", 1), ("qp1", "q1", 1), ("kitten", "sitting", 3), ("d3", "d3", 0)] {
            assert_eq!(edit_distance(a, b), d, "{a} / {b}");
        }
    }

    #[test]
    fn suggestions_follow_the_documented_rule() {
        let known = names(&["t1", "t2", "QP1", "QP2", "D3", "RL4", "M1", "XX1"]);
        // distance 1 for a short key; the same first letter before the others, then table order
        assert_eq!(suggestions("Q1", &known), names(&["QP1", "t1", "M1"]));
        // a name that differs in case only is the one suggestion
        assert_eq!(suggestions("d3", &known), names(&["D3"]));
        assert_eq!(suggestions("qp2", &known), names(&["QP2"]));
        // a longer key allows 2 edits
        assert_eq!(suggestions("RL44x", &known), names(&["RL4"]));
        // nothing close
        assert!(suggestions("gravity", &known).is_empty());
    }

    #[test]
    fn unknown_keys_are_the_keys_that_are_no_symbol() {
        let known = names(&["t1", "QP1"]);
        let values: BTreeMap<String, f64> = [("t1".to_string(), 0.1), ("Q1".to_string(), 0.2)].into();
        assert_eq!(
            unknown_keys(&values, &known),
            vec![UnknownKey { key: "Q1".into(), suggestions: names(&["QP1", "t1"]) }]
        );
    }
}
