//! Formatting through the compiler's formatter (`robotc fmt`).

use std::path::Path;

use crate::{Analysis, Cancellable, TextEdit};

impl Analysis {
    /// The edit that formats the whole file, `None` when it has syntax errors (the formatter
    /// never reorders broken text) or is already formatted.
    pub fn format(&self, path: &Path) -> Cancellable<Option<TextEdit>> {
        let Some(file) = self.file(path) else { return Ok(None) };
        self.with_db(|db| {
            let text = file.text(db);
            let formatted = robotc_syntax::fmt::format(text)?;
            (formatted != *text).then_some(TextEdit { range: 0..text.len(), new_text: formatted })
        })
    }
}
