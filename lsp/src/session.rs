//! The server's state: the analysis host and the open documents. Lives behind a
//! `std::sync::Mutex`; notifications mutate it synchronously, before any `.await`, so that
//! edits apply in the order they arrive.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use robotc_ide::{Analysis, AnalysisHost, Cancellable};
use tower_lsp_server::ls_types::{TextDocumentContentChangeEvent, Uri};

use crate::convert::{Encoding, StdFiles, Text};

/// An open document.
#[derive(Debug, Clone)]
pub struct Document {
    pub uri: Uri,
    pub version: i32,
    pub text: Arc<Text>,
}

/// The state shared by every handler.
pub struct Session {
    pub host: AnalysisHost,
    /// Open documents, by canonical path.
    pub docs: HashMap<PathBuf, Document>,
    pub encoding: Encoding,
    /// Whether the root came from the client (else the first opened file's directory is used).
    pub root_from_client: bool,
    /// Where `robotc.generate` writes (absolute).
    pub output_dir: PathBuf,
    pub std_files: Arc<StdFiles>,
    /// The budget of operations of a model built live (the `liveModelBudget` initialization
    /// option, else [`robotc_ide::LIVE_MODEL_BUDGET`]), kept when the host is re-created.
    pub live_budget: u64,
}

/// A consistent view for one request: the analysis snapshot and the texts of the open
/// documents taken under the same lock.
#[derive(Clone)]
pub struct Snapshot {
    pub analysis: Analysis,
    pub encoding: Encoding,
    pub docs: Arc<HashMap<PathBuf, Document>>,
    pub std_files: Arc<StdFiles>,
    pub root: PathBuf,
    pub output_dir: PathBuf,
}

impl Session {
    pub fn new(root: &Path) -> Session {
        Session {
            host: AnalysisHost::new(root),
            docs: HashMap::new(),
            encoding: Encoding::Utf16,
            root_from_client: false,
            output_dir: root.join("gen"),
            std_files: Arc::new(StdFiles::default()),
            live_budget: robotc_ide::LIVE_MODEL_BUDGET,
        }
    }

    /// Sets the budget of a model built live.
    pub fn set_live_budget(&mut self, operations: u64) {
        self.live_budget = operations;
        self.host.set_live_model_budget(operations);
    }

    /// Opens (or re-opens) a document.
    pub fn open(&mut self, path: PathBuf, uri: Uri, version: i32, text: String) {
        // without a root from the client, the project of the first file opened: the nearest
        // directory holding a `robotc.toml`, else the file's directory
        if !self.root_from_client
            && self.docs.is_empty()
            && let Some(dir) = path.parent()
            && robotc_ide::project_root(dir) != self.host.root()
        {
            self.host = AnalysisHost::new(&robotc_ide::project_root(dir));
            self.host.set_live_model_budget(self.live_budget);
            self.output_dir = self.host.root().join("gen");
        }
        self.host.set_file_text(&path, text.clone());
        self.docs.insert(path, Document { uri, version, text: Arc::new(Text::new(text)) });
    }

    /// Applies content changes in order; a change without a range replaces the whole text.
    /// Returns false for a document that is not open.
    pub fn change(&mut self, path: &Path, version: i32, changes: Vec<TextDocumentContentChangeEvent>) -> bool {
        let encoding = self.encoding;
        let Some(doc) = self.docs.get_mut(path) else { return false };
        let mut current = Text { text: doc.text.text.clone(), index: doc.text.index.clone() };
        for change in changes {
            match change.range {
                None => current = Text::new(change.text),
                Some(range) => {
                    let r = current.byte_range(encoding, range);
                    let mut text = current.text;
                    text.replace_range(r, &change.text);
                    current = Text::new(text);
                }
            }
        }
        doc.version = version;
        self.host.set_file_text(path, current.text.clone());
        doc.text = Arc::new(current);
        true
    }

    /// Closes a document: its text is the disk's again.
    pub fn close(&mut self, path: &Path) -> Option<Document> {
        let doc = self.docs.remove(path)?;
        self.host.reload_from_disk(path);
        Some(doc)
    }

    /// The path of a document's URI: the open document's, else the file's.
    pub fn snapshot_path(&self, uri: &Uri) -> Option<PathBuf> {
        if let Some((p, _)) = self.docs.iter().find(|(_, d)| d.uri == *uri) {
            return Some(p.clone());
        }
        crate::convert::uri_to_path(&self.std_files, uri)
    }

    pub fn snapshot(&self) -> Snapshot {
        Snapshot {
            analysis: self.host.analysis(),
            encoding: self.encoding,
            docs: Arc::new(self.docs.clone()),
            std_files: self.std_files.clone(),
            root: self.host.root().to_path_buf(),
            output_dir: self.output_dir.clone(),
        }
    }
}

impl Snapshot {
    /// The text of a file with its line index: the open document, else the snapshot's text
    /// (a project module loaded from disk, a std module).
    pub fn text(&self, path: &Path) -> Cancellable<Option<Arc<Text>>> {
        if let Some(doc) = self.docs.get(path) {
            return Ok(Some(doc.text.clone()));
        }
        if Analysis::is_std(path) {
            return Ok(self.analysis.std_text(path).map(|t| Arc::new(Text::new(t))));
        }
        Ok(self.analysis.file_text(path)?.map(|t| Arc::new(Text::new(t))))
    }

    /// The URI of a path: the client's URI for an open document, a materialised file for a
    /// std module.
    pub fn uri(&self, path: &Path) -> Option<Uri> {
        if let Some(doc) = self.docs.get(path) {
            return Some(doc.uri.clone());
        }
        if Analysis::is_std(path) {
            let text = self.analysis.std_text(path)?;
            let file = self.std_files.materialise(path, &text)?;
            return crate::convert::path_to_uri(&file);
        }
        crate::convert::path_to_uri(path)
    }

    pub fn path(&self, uri: &Uri) -> Option<PathBuf> {
        if let Some((p, _)) = self.docs.iter().find(|(_, d)| d.uri == *uri) {
            return Some(p.clone());
        }
        crate::convert::uri_to_path(&self.std_files, uri)
    }
}
