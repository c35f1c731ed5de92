//! The host (the only writer) and its snapshots.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use robotc_db::{ModuleEntry, RootDatabase, SourceFile, Workspace};

/// The result of a query on a snapshot: `Err` when a write to the host cancelled it.
pub type Cancellable<T> = Result<T, salsa::Cancelled>;

/// Owns the database and the files: editor buffers (set with [`AnalysisHost::set_file_text`])
/// over the project files on disk, which `use` declarations load.
pub struct AnalysisHost {
    workspace: Workspace,
}

impl AnalysisHost {
    /// A host for the project at `root` (the workspace folder, or the directory of the first
    /// file opened).
    pub fn new(root: &Path) -> AnalysisHost {
        AnalysisHost { workspace: Workspace::with_root(root) }
    }

    /// The project root.
    pub fn root(&self) -> &Path {
        &self.workspace.root
    }

    /// Sets the text of a file (opened or edited in the editor). Project modules it uses are
    /// loaded from disk.
    pub fn set_file_text(&mut self, path: &Path, text: String) {
        self.workspace.set_text(path, text);
    }

    /// The file's text is the disk's again (closed in the editor, or changed on disk).
    pub fn reload_from_disk(&mut self, path: &Path) {
        self.workspace.reload(path);
    }

    /// A snapshot for queries.
    pub fn analysis(&self) -> Analysis {
        let mut files: HashMap<PathBuf, SourceFile> =
            self.workspace.paths().map(|(p, f)| (p.to_path_buf(), f)).collect();
        for entry in robotc_db::Db::project(&self.workspace.db).modules(&self.workspace.db).values() {
            if let ModuleEntry::File(f) = entry
                && f.path(&self.workspace.db).starts_with("<std>")
            {
                files.insert(PathBuf::from(f.path(&self.workspace.db)), *f);
            }
        }
        let paths = files.iter().map(|(p, f)| (*f, p.clone())).collect();
        Analysis { db: self.workspace.db.clone(), files: Arc::new(files), paths: Arc::new(paths) }
    }

    /// The database (for tests that count query executions).
    pub fn db(&self) -> &RootDatabase {
        &self.workspace.db
    }
}

/// A snapshot of the host: answers queries, on any thread.
#[derive(Clone)]
pub struct Analysis {
    pub(crate) db: RootDatabase,
    files: Arc<HashMap<PathBuf, SourceFile>>,
    paths: Arc<HashMap<SourceFile, PathBuf>>,
}

impl Analysis {
    /// Runs `f` on the database, turning a cancellation into `Err`.
    pub(crate) fn with_db<T>(&self, f: impl FnOnce(&RootDatabase) -> T + std::panic::UnwindSafe) -> Cancellable<T> {
        salsa::Cancelled::catch(|| f(&self.db))
    }

    /// The file at `path` (canonical project path, or `<std>/…`).
    pub(crate) fn file(&self, path: &Path) -> Option<SourceFile> {
        if let Some(f) = self.files.get(path) {
            return Some(*f);
        }
        let canonical = path.canonicalize().ok()?;
        self.files.get(&canonical).copied()
    }

    /// The path under which a file is known.
    pub(crate) fn path(&self, file: SourceFile) -> PathBuf {
        self.paths.get(&file).cloned().unwrap_or_else(|| PathBuf::from(file.path(&self.db)))
    }

    /// Every file known: project files and std modules.
    pub(crate) fn all_files(&self) -> Vec<SourceFile> {
        let mut v: Vec<(PathBuf, SourceFile)> = self.files.iter().map(|(p, f)| (p.clone(), *f)).collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v.into_iter().map(|(_, f)| f).collect()
    }

    /// The text of a file, `None` if unknown.
    pub fn file_text(&self, path: &Path) -> Cancellable<Option<String>> {
        let file = self.file(path);
        self.with_db(|db| file.map(|f| f.text(db).clone()))
    }

    /// The text of a std module by its virtual path (`<std>/joints.symo`), so that a client
    /// can show it (go to definition into std).
    pub fn std_text(&self, path: &Path) -> Option<String> {
        let name = path.to_str()?.strip_prefix("<std>/")?.strip_suffix(".symo")?;
        let module = format!("std::{}", name.replace('/', "::"));
        robotc_db::STD_MODULES.iter().find(|(m, _)| *m == module).map(|(_, t)| t.to_string())
    }

    /// Whether `path` is a std module (read-only).
    pub fn is_std(path: &Path) -> bool {
        path.to_str().is_some_and(|p| p.starts_with("<std>/"))
    }
}
