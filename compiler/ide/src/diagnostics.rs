//! Live diagnostics: everything `robotc check` reports for a file, with the related
//! locations ("antecedent declared here") and the code's anchor in the language reference.

use std::ops::Range;
use std::path::{Path, PathBuf};

use robotc_db::queries;
use robotc_syntax::Severity;

use crate::{Analysis, Cancellable};

/// A secondary location of a diagnostic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Related {
    pub file: PathBuf,
    pub range: Range<usize>,
    pub message: String,
}

/// One diagnostic of a file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DiagnosticItem {
    /// The stable code (`E0301`), listed in `docs/language.md#diagnostics`.
    pub code: &'static str,
    pub severity: Severity,
    pub range: Range<usize>,
    pub message: String,
    /// How to fix it, when a fix is known (shown after the message).
    pub hint: Option<String>,
    pub related: Vec<Related>,
}

/// The code of the project manifest's errors (`robotc.toml`, documented in `docs/build.md`).
pub const MANIFEST_CODE: &str = "manifest";

impl DiagnosticItem {
    /// The anchor of the code in the docs: `language.md#e0301`, `build.md#every-key` for the
    /// manifest's errors.
    pub fn doc_anchor(&self) -> String {
        if self.code == MANIFEST_CODE {
            return "build.md#every-key".to_string();
        }
        format!("language.md#{}", self.code.to_ascii_lowercase())
    }
}

impl Analysis {
    /// The diagnostics of the file at `path` (none for an unknown file), as `robotc check`
    /// reports them. For the project manifest (`robotc.toml`, see
    /// [`Analysis::manifest_path`]), its error as `robotc build` reports it.
    pub fn diagnostics(&self, path: &Path) -> Cancellable<Vec<DiagnosticItem>> {
        if let Some(manifest) = self.manifest_at(path) {
            let Err(e) = manifest.checked() else { return Ok(Vec::new()) };
            let range = e.span.start.min(manifest.text.len())..e.span.end.min(manifest.text.len());
            return Ok(vec![DiagnosticItem {
                code: MANIFEST_CODE,
                severity: Severity::Error,
                range,
                message: e.message.clone(),
                hint: e.help.clone(),
                related: Vec::new(),
            }]);
        }
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        let path = self.path(file);
        self.with_db(|db| {
            queries::file_diagnostics(db, file)
                .iter()
                .map(|d| DiagnosticItem {
                    code: d.code,
                    severity: d.severity,
                    range: d.span.clone(),
                    message: d.message.clone(),
                    hint: d.hint.clone(),
                    related: d
                        .labels
                        .iter()
                        .map(|l| Related { file: path.clone(), range: l.span.clone(), message: l.message.clone() })
                        .collect(),
                })
                .collect()
        })
    }
}
