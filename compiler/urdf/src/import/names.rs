//! URDF names as `.symo` names: valid (a letter or `_`, then letters, digits, `_`), not a
//! keyword, and unique among the robot's joints and frames. A name that had to change gets a
//! warning that names both.

use std::collections::HashSet;

use robotc_syntax::KEYWORDS;

use crate::model::{Pos, UrdfError};

/// What a name names, for the message and the keyword suffix.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Robot,
    Joint,
    Link,
}

impl Kind {
    fn word(self) -> &'static str {
        match self {
            Kind::Robot => "robot",
            Kind::Joint => "joint",
            Kind::Link => "link",
        }
    }
}

/// The names given so far in one robot.
#[derive(Default)]
pub struct Names {
    taken: HashSet<String>,
}

impl Names {
    /// A valid, unused `.symo` name for `name`; a warning at `pos` when it differs.
    pub fn give(&mut self, name: &str, kind: Kind, pos: Pos, warnings: &mut Vec<UrdfError>) -> String {
        let mut base: String = name.chars().map(|c| if c.is_alphanumeric() || c == '_' { c } else { '_' }).collect();
        if !base.starts_with(|c: char| c.is_alphabetic() || c == '_') {
            base.insert(0, '_');
        }
        let mut reason = (base != name).then(|| format!("`{name}` is not a valid .symo name"));
        if KEYWORDS.contains(&base.as_str()) {
            reason = Some(format!("`{base}` is a keyword of .symo"));
            base = format!("{base}_{}_", kind.word());
        }
        let mut candidate = base.clone();
        let mut k = 2;
        while self.taken.contains(&candidate) {
            if reason.is_none() {
                reason = Some(format!("`{base}` already names a joint or frame of the robot"));
            }
            candidate = format!("{base}_{k}");
            k += 1;
        }
        if let Some(reason) = reason {
            warnings.push(UrdfError {
                pos,
                message: format!("{} `{name}` is written `{candidate}`: {reason}", kind.word()),
                hint: None,
            });
        }
        self.taken.insert(candidate.clone());
        candidate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitising() {
        let mut names = Names::default();
        let mut w = Vec::new();
        assert_eq!(names.give("j1", Kind::Joint, Pos::default(), &mut w), "j1");
        assert!(w.is_empty());
        assert_eq!(names.give("base", Kind::Link, Pos::default(), &mut w), "base_link_");
        assert_eq!(names.give("a-b", Kind::Link, Pos::default(), &mut w), "a_b");
        assert_eq!(names.give("a_b", Kind::Link, Pos::default(), &mut w), "a_b_2");
        assert_eq!(names.give("j1", Kind::Link, Pos::default(), &mut w), "j1_2");
        assert_eq!(names.give("2nd", Kind::Link, Pos::default(), &mut w), "_2nd");
        assert_eq!(w.len(), 5);
        assert!(w[1].message.contains("`a-b`") && w[1].message.contains("`a_b`"), "{:?}", w[1]);
    }
}
