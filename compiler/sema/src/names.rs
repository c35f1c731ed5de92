//! "Did you mean" suggestions.
//!
//! A suggestion is searched among every name in scope, once per unknown name, so a robot with
//! thousands of unknown names compares thousands of pairs each: the query is prepared once
//! (lowercased, its length and its set of characters), and a candidate is first filtered
//! without allocating (by its length, then by the characters it has and the query has not:
//! each edit changes at most two), so that only the near ones reach the edit distance.

/// The characters of a name as a set of 64 classes (a character's code modulo 64): one edit
/// changes the set by at most two classes (a substitution), so names whose sets differ by more
/// than 2k classes are more than k edits apart.
fn classes(chars: impl Iterator<Item = char>) -> (u64, usize) {
    chars.fold((0, 0), |(set, len), c| (set | 1 << (u32::from(c) % 64), len + 1))
}

fn lowercase(name: &str) -> impl Iterator<Item = char> + '_ {
    name.chars().flat_map(char::to_lowercase)
}

/// The edit distance between two short names, a transposition of two adjacent characters
/// counting as one edit (`alpah` is one edit from `alpha`: the commonest typo), if it is at
/// most `limit`.
fn distance(a: &[char], b: &[char], limit: usize) -> Option<usize> {
    // three rows of the table: i - 2, i - 1, i (row 0 first, shifted up as each row starts)
    let width = b.len() + 1;
    let mut rows = vec![0usize; 3 * width];
    for (j, cell) in rows[2 * width..].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        rows.copy_within(width..3 * width, 0);
        let (before, current) = rows.split_at_mut(2 * width);
        let (two_up, up) = before.split_at(width);
        current[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (up[j] + 1).min(current[j - 1] + 1).min(up[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(two_up[j - 2] + 1);
            }
            current[j] = d;
        }
        // every later cell is at least the least of this row or the one above, plus nothing
        if current.iter().min() > Some(&limit) && up.iter().min() > Some(&limit) {
            return None;
        }
    }
    let d = rows[3 * width - 1];
    (d <= limit).then_some(d)
}

/// The closest candidate to `name`, if it is close enough to be a likely typo: at most a third
/// of its characters (one at least) edited, case ignored; the shortest among the closest, the
/// first among those.
pub fn suggest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let query: Vec<char> = lowercase(name).collect();
    let query_ascii = name.is_ascii();
    let (query_set, _) = classes(query.iter().copied());
    let limit = (name.chars().count() / 3).max(1);
    let mut best: Option<(usize, usize, &str)> = None;
    let mut chars = Vec::new();
    for c in candidates {
        if c == name {
            continue;
        }
        // ASCII names (nearly all): the length first, and no Unicode case mapping
        let ascii = c.is_ascii();
        if ascii && query_ascii && c.len().abs_diff(query.len()) > limit {
            continue;
        }
        let (set, len) =
            if ascii { classes(c.bytes().map(|b| char::from(b.to_ascii_lowercase()))) } else { classes(lowercase(c)) };
        if len.abs_diff(query.len()) > limit || (set ^ query_set).count_ones() as usize > 2 * limit {
            continue;
        }
        chars.clear();
        chars.extend(lowercase(c));
        let Some(d) = distance(&query, &chars, limit) else { continue };
        if best.is_none_or(|(bd, blen, _)| (d, c.len()) < (bd, blen)) {
            best = Some((d, c.len(), c));
        }
    }
    best.map(|(_, _, c)| c)
}

/// A hint sentence for an unknown name.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    suggest(name, candidates).map(|s| format!("did you mean `{s}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names() {
        assert_eq!(suggest("D33", ["D3", "RL4"]), Some("D3"));
        assert_eq!(suggest("alpah", ["alpha", "theta"]), Some("alpha"));
        assert_eq!(suggest("zzz", ["alpha", "theta"]), None);
    }

    /// The plain table of the edit distance (with adjacent transpositions), for checking the
    /// filtered one.
    fn full_distance(a: &str, b: &str) -> usize {
        let (a, b): (Vec<char>, Vec<char>) = (lowercase(a).collect(), lowercase(b).collect());
        let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
        for (i, row) in d.iter_mut().enumerate() {
            row[0] = i;
        }
        for (j, cell) in d[0].iter_mut().enumerate() {
            *cell = j;
        }
        for i in 1..=a.len() {
            for j in 1..=b.len() {
                let cost = usize::from(a[i - 1] != b[j - 1]);
                d[i][j] = (d[i - 1][j] + 1).min(d[i][j - 1] + 1).min(d[i - 1][j - 1] + cost);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    d[i][j] = d[i][j].min(d[i - 2][j - 2] + 1);
                }
            }
        }
        d[a.len()][b.len()]
    }

    /// The filters and the early exit change no answer: every pair of a set of names (typos,
    /// transpositions, case, non-ASCII, empty) against the plain table, at every limit.
    #[test]
    fn the_filtered_distance_is_the_edit_distance() {
        let names = [
            "", "a", "D3", "D33", "d3", "RL4", "alpha", "alpah", "ALPHA", "theta", "j11", "j1", "base", "bsae",
            "joint_12", "joint_21", "jöint", "joint", "ω1", "w1", "abcdef", "badcfe", "xyz",
        ];
        for a in names {
            for b in names {
                let full = full_distance(a, b);
                let (a_chars, b_chars): (Vec<char>, Vec<char>) = (lowercase(a).collect(), lowercase(b).collect());
                for limit in 0..=6 {
                    let expected = (full <= limit).then_some(full);
                    assert_eq!(distance(&a_chars, &b_chars, limit), expected, "{a:?} {b:?} limit {limit}");
                }
                let (sa, la) = classes(a_chars.iter().copied());
                let (sb, lb) = classes(b_chars.iter().copied());
                assert!(la.abs_diff(lb) <= full && (sa ^ sb).count_ones() as usize <= 2 * full, "{a:?} {b:?}");
            }
        }
    }
}
