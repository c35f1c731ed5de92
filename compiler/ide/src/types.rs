//! The plain data the queries return.

use std::ops::Range;
use std::path::PathBuf;

use crate::index::DefKind;

/// A byte range in a file. `file` is the canonical path of a project file, or the virtual
/// path of a std module (`<std>/joints.symo`, see [`crate::Analysis::std_text`]).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FileRange {
    pub file: PathBuf,
    pub range: Range<usize>,
}

/// Where a name is declared: the whole declaration and the name in it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NavTarget {
    pub file: PathBuf,
    pub full_range: Range<usize>,
    pub focus_range: Range<usize>,
    pub name: String,
    pub kind: DefKind,
}

/// Replace `range` (bytes) by `new_text`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TextEdit {
    pub range: Range<usize>,
    pub new_text: String,
}

/// Edits to one or more files; the edits of a file do not overlap and are sorted.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SourceChange {
    pub edits: Vec<(PathBuf, Vec<TextEdit>)>,
}

impl SourceChange {
    /// Adds an edit, keeping files and edits sorted.
    pub fn insert(&mut self, file: PathBuf, edit: TextEdit) {
        match self.edits.iter_mut().find(|(f, _)| *f == file) {
            Some((_, edits)) => {
                if !edits.contains(&edit) {
                    edits.push(edit);
                    edits.sort_by_key(|e| (e.range.start, e.range.end));
                }
            }
            None => {
                self.edits.push((file, vec![edit]));
                self.edits.sort_by(|a, b| a.0.cmp(&b.0));
            }
        }
    }

    /// Applies the edits of `file` to `text` (for tests and for clients without edits).
    pub fn apply(&self, file: &std::path::Path, text: &str) -> String {
        let mut out = text.to_string();
        if let Some((_, edits)) = self.edits.iter().find(|(f, _)| f == file) {
            for e in edits.iter().rev() {
                out.replace_range(e.range.clone(), &e.new_text);
            }
        }
        out
    }
}
