//! Why an answer is empty: every generated function returns, with the count, the mask of the
//! conditions that failed on some path (bit k: entry k of [`Program::reason_table`]), and every
//! file carries the table. The text of an empty answer is then the one `robotc eval` prints
//! (`Solutions::reason` of the models): `no solution: A; B fails` with the failed conditions in
//! table order, or `no branch gives a solution` when none failed (no real root, say).
//!
//! The table is the models' `ClosedForm::conditions` (per step its guards, then the nonzero
//! denominators of its branches or roots, each text once), at most [`BITS`] entries: past
//! that, the last entry stands for every later condition (its text their texts joined by
//! `; `), which no closed form of `std/robots/` comes near.

use super::{Program, Solve};

/// The width of the mask of failed conditions (an unsigned 64-bit integer in every language).
pub const BITS: usize = 64;

impl Program<'_> {
    /// The conditions a path can fail on, each once, in the order of the model (that of the
    /// models' `ClosedForm::conditions`).
    pub fn conditions(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for s in &self.steps {
            let nonzero: Vec<&String> = match &s.solve {
                Solve::Branches(bs) => bs.iter().flat_map(|b| b.nonzero.iter().map(|(_, t)| t)).collect(),
                Solve::Roots(r) => r.nonzero.iter().map(|(_, t)| t).collect(),
            };
            for t in s.guards.iter().map(|g| &g.text).chain(nonzero) {
                if !out.contains(t) {
                    out.push(t.clone());
                }
            }
        }
        out
    }

    /// The texts of the bits of the mask of failed conditions: entry k is bit k.
    pub fn reason_table(&self) -> Vec<String> {
        let mut all = self.conditions();
        if all.len() > BITS {
            let rest = all.split_off(BITS - 1);
            all.push(rest.join("; "));
        }
        all
    }

    /// The bit of the condition `text` in the mask of failed conditions.
    pub(crate) fn reason_bit(&self, text: &str) -> u64 {
        let k = self.conditions().iter().position(|c| c == text).expect("a condition of the program");
        1u64 << k.min(BITS - 1)
    }
}

/// The reason of an answer of `count` solutions whose mask of failed conditions is `failed`,
/// in the words of `robotc eval`: `None` when there are solutions.
pub fn reason_text(table: &[String], count: usize, failed: u64) -> Option<String> {
    if count > 0 {
        return None;
    }
    let texts: Vec<&str> =
        table.iter().enumerate().filter(|(k, _)| failed >> k & 1 == 1).map(|(_, t)| t.as_str()).collect();
    Some(if texts.is_empty() {
        "no branch gives a solution".to_string()
    } else {
        format!("no solution: {} fails", texts.join("; "))
    })
}

/// `text` as a double-quoted literal of C, Python or Julia (`\` and `"` escaped; for Julia
/// `dollar`, `$` too).
pub(crate) fn quoted(text: &str, dollar: bool) -> String {
    let mut s = String::from("\"");
    for c in text.chars() {
        match c {
            '\\' | '"' => {
                s.push('\\');
                s.push(c);
            }
            '$' if dollar => s.push_str("\\$"),
            '\n' => s.push_str("\\n"),
            _ => s.push(c),
        }
    }
    s.push('"');
    s
}
