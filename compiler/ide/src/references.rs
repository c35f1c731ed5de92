//! Find references: every use of the declaration under the cursor, across the project files
//! and std.

use std::path::Path;

use crate::index::{Definition, index};
use crate::{Analysis, Cancellable, FileRange};

impl Analysis {
    /// The declaration under the cursor (on its name or on a use of it), if any.
    pub(crate) fn definition_at(&self, path: &Path, offset: usize) -> Cancellable<Option<Definition>> {
        let Some(file) = self.file(path) else { return Ok(None) };
        self.with_db(|db| index(db, file).at(offset).and_then(|(_, d)| d))
    }

    /// Every use of the declaration at `offset`, and the declaration itself when
    /// `include_declaration`. Sorted by file and position.
    pub fn references(&self, path: &Path, offset: usize, include_declaration: bool) -> Cancellable<Vec<FileRange>> {
        let Some(def) = self.definition_at(path, offset)? else { return Ok(Vec::new()) };
        let files = self.all_files();
        let uses = self.with_db(|db| {
            let mut out = Vec::new();
            for f in files {
                for r in index(db, f).refs {
                    if r.target.as_ref() == Some(&def) {
                        out.push((f, r.range));
                    }
                }
            }
            out
        })?;
        let mut out: Vec<FileRange> =
            uses.into_iter().map(|(f, range)| FileRange { file: self.path(f), range }).collect();
        if include_declaration && !def.name_range.is_empty() {
            out.push(FileRange { file: self.path(def.file), range: def.name_range.clone() });
        }
        out.sort_by(|a, b| (&a.file, a.range.start, a.range.end).cmp(&(&b.file, b.range.start, b.range.end)));
        out.dedup();
        Ok(out)
    }
}
