//! Rename: a declaration and every use of it, across files. std is read-only.

use std::ops::Range;
use std::path::Path;

use crate::index::DefKind;
use crate::{Analysis, Cancellable, SourceChange, TextEdit};

fn valid_name(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !robotc_syntax::KEYWORDS.contains(&name)
}

impl Analysis {
    /// The name that a rename at `offset` would change, or why nothing can be renamed there.
    pub fn prepare_rename(&self, path: &Path, offset: usize) -> Cancellable<Result<Range<usize>, String>> {
        let Some(file) = self.file(path) else { return Ok(Err("unknown file".into())) };
        let hit = self.with_db(|db| crate::index::index(db, file).at(offset))?;
        let Some((range, def)) = hit else { return Ok(Err("no name here".into())) };
        let Some(def) = def else { return Ok(Err("this name is not declared anywhere".into())) };
        if def.kind == DefKind::Module {
            return Ok(Err("modules are renamed by renaming their file".into()));
        }
        if Analysis::is_std(&self.path(def.file)) {
            return Ok(Err(format!("`{}` is declared in std, which cannot be edited", def.name)));
        }
        Ok(Ok(range))
    }

    /// Renames the declaration at `offset` and every use of it to `new_name`.
    pub fn rename(&self, path: &Path, offset: usize, new_name: &str) -> Cancellable<Result<SourceChange, String>> {
        if let Err(e) = self.prepare_rename(path, offset)? {
            return Ok(Err(e));
        }
        if !valid_name(new_name) {
            return Ok(Err(format!(
                "`{new_name}` is not a valid name (a letter or `_`, then letters, digits, `_`; not a keyword)"
            )));
        }
        let mut change = SourceChange::default();
        for r in self.references(path, offset, true)? {
            change.insert(r.file, TextEdit { range: r.range, new_text: new_name.to_string() });
        }
        Ok(Ok(change))
    }
}
