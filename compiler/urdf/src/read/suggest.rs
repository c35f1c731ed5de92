//! "Did you mean …?": the closest of some names to a misspelt one.

/// The candidate nearest to `written` by edit distance, ignoring case, if it is near enough
/// to be a typo: at most two characters differ, and at most a quarter of the longer name's.
/// An exact match is no suggestion; of equally near candidates, the first.
pub(super) fn closest<'c>(written: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<&'c str> {
    candidates
        .into_iter()
        .map(|c| (distance(&written.to_lowercase(), &c.to_lowercase()), c))
        .filter(|&(d, c)| d > 0 || written != c)
        .filter(|&(d, c)| d <= 2 && 4 * d <= written.chars().count().max(c.chars().count()))
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// Levenshtein distance, in characters.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != *cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::closest;

    #[test]
    fn a_typo_finds_its_name_and_a_stranger_finds_none() {
        let links = ["panda_link0", "panda_link1", "panda_hand"];
        assert_eq!(closest("panda_lnk1", links), Some("panda_link1"));
        assert_eq!(closest("Revolute", ["revolute", "fixed"]), Some("revolute"));
        assert_eq!(closest("gripper", links), None);
        assert_eq!(closest("ee_link", ["base_link", "tool0"]), None);
        assert_eq!(closest("panda_link", links), Some("panda_link0"));
        assert_eq!(closest("panda_hand", links), None);
    }
}
