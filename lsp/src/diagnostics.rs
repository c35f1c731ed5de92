//! Pushing diagnostics: debounced after each change, for every open document, with the
//! version they were computed on.

use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::atomic::Ordering;
use std::sync::{Arc, OnceLock};
use std::time::Duration;

use robotc_ide::{Cancellable, DiagnosticItem};
use robotc_syntax::Severity;
use tower_lsp_server::ls_types::{
    CodeDescription, Diagnostic, DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString, Uri,
};

use crate::dispatch::read;
use crate::server::State;
use crate::session::Snapshot;

/// How long a change waits for the next one before diagnostics are computed. Short: the work
/// itself takes 0.1–2 ms (`cargo bench -p robotc_lsp`), so this only coalesces bursts (a paste,
/// a multi-cursor edit, a client sending several changes at once) while keeping the
/// edit-to-diagnostics latency under 15 ms.
pub const DEBOUNCE: Duration = Duration::from_millis(10);

/// The documentation pages diagnostics link to, embedded in the server so that the links work
/// wherever it runs (not only on the machine it was built on): (page, text).
const DOC_PAGES: &[(&str, &str)] =
    &[("language.md", include_str!("../../docs/language.md")), ("build.md", include_str!("../../docs/build.md"))];

/// The directory the documentation pages of this version are materialised in (read-only copies,
/// written once), so that a client can open a diagnostic's `codeDescription.href`.
fn docs_dir() -> Option<&'static Path> {
    static DOCS: OnceLock<Option<PathBuf>> = OnceLock::new();
    DOCS.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("robotc-docs-{}", env!("CARGO_PKG_VERSION")));
        for (page, text) in DOC_PAGES {
            crate::convert::write_read_only(&dir.join(page), text)?;
        }
        Some(dir.canonicalize().unwrap_or(dir))
    })
    .as_deref()
}

/// The link of a documentation anchor (`language.md#e0301`): the materialised page, with the
/// fragment only if the page has that anchor (an explicit `id`, or a heading's slug).
pub fn doc_link(anchor: &str) -> Option<Uri> {
    let (page, fragment) = anchor.split_once('#')?;
    let (_, text) = DOC_PAGES.iter().find(|(p, _)| *p == page)?;
    let file = docs_dir()?.join(page);
    let doc = Uri::from_file_path(&file)?;
    if has_anchor(text, fragment) { Uri::from_str(&format!("{}#{fragment}", doc.as_str())).ok() } else { Some(doc) }
}

/// Whether a Markdown page has the anchor `fragment`: an element `id="fragment"`, or a heading
/// whose slug (lowercase, spaces to `-`, punctuation dropped, as Markdown renderers make it) it is.
pub fn has_anchor(text: &str, fragment: &str) -> bool {
    text.contains(&format!("id=\"{fragment}\""))
        || text.lines().filter_map(|l| l.trim_start().strip_prefix('#')).any(|heading| {
            let title = heading.trim_start_matches('#').trim();
            let slug: String = title
                .chars()
                .filter_map(|c| match c {
                    ' ' => Some('-'),
                    c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c.to_ascii_lowercase()),
                    _ => None,
                })
                .collect();
            slug == fragment
        })
}

/// One diagnostic in LSP terms.
pub fn to_lsp(snap: &Snapshot, text: &crate::convert::Text, d: &DiagnosticItem) -> Cancellable<Diagnostic> {
    let enc = snap.encoding;
    let severity = match d.severity {
        Severity::Error => DiagnosticSeverity::ERROR,
        Severity::Warning => DiagnosticSeverity::WARNING,
        Severity::Hint => DiagnosticSeverity::HINT,
    };
    // `language.md#e0301`, `build.md#every-key`
    let code_description = doc_link(&d.doc_anchor()).map(|href| CodeDescription { href });
    let mut message = d.message.clone();
    if let Some(hint) = &d.hint {
        message.push_str("\nhelp: ");
        message.push_str(hint);
    }
    let mut related = Vec::new();
    for r in &d.related {
        let (Some(uri), Some(rtext)) = (snap.uri(&r.file), snap.text(&r.file)?) else { continue };
        related.push(DiagnosticRelatedInformation {
            location: Location { uri, range: rtext.range(enc, r.range.clone()) },
            message: r.message.clone(),
        });
    }
    Ok(Diagnostic {
        range: text.range(enc, d.range.clone()),
        severity: Some(severity),
        code: Some(NumberOrString::String(d.code.to_string())),
        code_description,
        source: Some("robotc".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: None,
    })
}

/// The diagnostics of one file: (uri, version, diagnostics).
pub type Publication = (Uri, Option<i32>, Vec<Diagnostic>);

/// The diagnostics of every open document: (uri, version, diagnostics); and those of the
/// project manifest `robotc.toml` when the project has one, open or not (without a version
/// when it is not open), so that a broken manifest shows in the problems panel.
pub fn all_open(snap: &Snapshot) -> Cancellable<Vec<Publication>> {
    let mut docs: Vec<(&PathBuf, &crate::session::Document)> = snap.docs.iter().collect();
    docs.sort_by(|a, b| a.0.cmp(b.0));
    let mut out = Vec::new();
    for (path, doc) in docs {
        let items = snap.analysis.diagnostics(path)?;
        let mut diags = Vec::with_capacity(items.len());
        for d in &items {
            diags.push(to_lsp(snap, &doc.text, d)?);
        }
        out.push((doc.uri.clone(), Some(doc.version), diags));
    }
    if let Some(manifest) = snap.analysis.manifest_path()
        && !snap.docs.contains_key(&manifest)
        && let (Some(uri), Some(text)) = (snap.uri(&manifest), snap.text(&manifest)?)
    {
        let mut diags = Vec::new();
        for d in &snap.analysis.diagnostics(&manifest)? {
            diags.push(to_lsp(snap, &text, d)?);
        }
        out.push((uri, None, diags));
    }
    Ok(out)
}

/// Schedules a publication after [`DEBOUNCE`]; dropped if anything changes meanwhile (the
/// change that did schedules its own).
pub fn schedule(state: Arc<State>) {
    let generation = state.generation.load(Ordering::SeqCst);
    tokio::spawn(async move {
        tokio::time::sleep(DEBOUNCE).await;
        if state.generation.load(Ordering::SeqCst) != generation {
            return;
        }
        let Ok(all) = read(&state.session, all_open).await else { return };
        // publications are serialised, and a stale one is dropped under the lock: the last
        // diagnostics a client sees are those of the latest version
        let _guard = state.publish_lock.lock().await;
        if state.generation.load(Ordering::SeqCst) != generation {
            return;
        }
        for (uri, version, diags) in all {
            state.client.publish_diagnostics(uri, diags, version).await;
        }
    });
}

/// Clears the diagnostics of a closed document.
pub async fn clear(state: &State, uri: Uri) {
    let _guard = state.publish_lock.lock().await;
    state.client.publish_diagnostics(uri, Vec::new(), None).await;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn links_keep_only_anchors_the_pages_have() {
        assert!(doc_link("build.md#every-key").unwrap().as_str().ends_with("build.md#every-key"));
        assert!(doc_link("language.md#e0301").unwrap().as_str().ends_with("language.md#e0301"));
        // an anchor the page lacks links to the page itself
        assert!(doc_link("language.md#e9999").unwrap().as_str().ends_with("language.md"));
        let (_, build) = DOC_PAGES[1];
        assert!(has_anchor(build, "every-key") && !has_anchor(build, "every"));
    }
}
