//! Go to definition: from a use of a name to its declaration, in the same file, another
//! project file or std.

use std::path::Path;

use crate::index::index;
use crate::{Analysis, Cancellable, NavTarget};

impl Analysis {
    /// The declaration of the name at `offset` (a declaration's own name gives itself).
    pub fn goto_definition(&self, path: &Path, offset: usize) -> Cancellable<Option<NavTarget>> {
        let Some(file) = self.file(path) else { return Ok(None) };
        let found = self.with_db(|db| index(db, file).at(offset).and_then(|(_, d)| d))?;
        Ok(found.map(|d| NavTarget {
            file: self.path(d.file),
            full_range: d.full_range.clone(),
            focus_range: d.name_range.clone(),
            name: d.name.clone(),
            kind: d.kind,
        }))
    }
}
