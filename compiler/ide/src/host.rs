//! The host (the only writer) and its snapshots.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use robotc_db::{ModuleEntry, RootDatabase, SourceFile, Workspace};

/// The result of a query on a snapshot: `Err` when a write to the host cancelled it.
pub type Cancellable<T> = Result<T, salsa::Cancelled>;

/// Owns the database and the files: editor buffers (set with [`AnalysisHost::set_file_text`])
/// over the project files on disk, which `use` declarations load.
pub struct AnalysisHost {
    workspace: Workspace,
    /// The manifest with its check, shared by the snapshots until it changes.
    manifest: Option<Arc<ManifestState>>,
    /// The budget of a model built live ([`crate::LIVE_MODEL_BUDGET`] unless set).
    live_budget: u64,
}

/// The project manifest of a snapshot: its path and text, and its check (done once, when
/// first asked for).
pub(crate) struct ManifestState {
    pub(crate) path: PathBuf,
    pub(crate) text: String,
    checked: OnceLock<Result<robotc_project::Project, robotc_project::ManifestError>>,
}

impl ManifestState {
    /// The manifest checked as `robotc build` checks it.
    pub(crate) fn checked(&self) -> &Result<robotc_project::Project, robotc_project::ManifestError> {
        self.checked.get_or_init(|| robotc_project::check(&self.path, &self.text, env!("CARGO_PKG_VERSION")))
    }
}

impl AnalysisHost {
    /// A host for the project at `root` (the workspace folder, or the directory of the first
    /// file opened).
    pub fn new(root: &Path) -> AnalysisHost {
        let mut host = AnalysisHost {
            workspace: Workspace::with_root(root),
            manifest: None,
            live_budget: crate::LIVE_MODEL_BUDGET,
        };
        host.manifest_changed();
        host
    }

    fn manifest_changed(&mut self) {
        self.manifest = self.workspace.manifest_text().map(|text| {
            Arc::new(ManifestState {
                path: self.workspace.manifest_path(),
                text: text.to_string(),
                checked: OnceLock::new(),
            })
        });
    }

    /// The path of the project manifest `robotc.toml`, if the project has one.
    pub fn manifest_path(&self) -> Option<PathBuf> {
        self.manifest.as_ref().map(|m| m.path.clone())
    }

    /// Sets the budget of operations of a model built live (hover, code lenses): over it, a
    /// model is reported as too large to build live.
    pub fn set_live_model_budget(&mut self, operations: u64) {
        self.live_budget = operations;
    }

    /// The project root.
    pub fn root(&self) -> &Path {
        &self.workspace.root
    }

    /// Sets the text of a file (opened or edited in the editor). Project modules it uses are
    /// loaded from disk.
    /// The project manifest (`ROOT/robotc.toml`) is not a source file: its text is kept for
    /// [`Analysis::diagnostics`] and the code lenses.
    pub fn set_file_text(&mut self, path: &Path, text: String) {
        if self.workspace.is_manifest(path) {
            self.workspace.set_manifest_text(text);
            self.manifest_changed();
            return;
        }
        self.workspace.set_text(path, text);
    }

    /// The file's text is the disk's again (closed in the editor, or changed on disk).
    /// Any change on disk also checks the manifest again (a robot file it names may have been
    /// created or deleted).
    pub fn reload_from_disk(&mut self, path: &Path) {
        if self.workspace.is_manifest(path) {
            self.workspace.reload_manifest();
        } else {
            self.workspace.reload(path);
        }
        self.manifest_changed();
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
        Analysis {
            db: self.workspace.db.clone(),
            files: Arc::new(files),
            paths: Arc::new(paths),
            manifest: self.manifest.clone(),
            live_budget: self.live_budget,
        }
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
    pub(crate) manifest: Option<Arc<ManifestState>>,
    /// The budget of a model built live.
    pub(crate) live_budget: u64,
}

impl Analysis {
    /// Runs `f` on the database, turning a cancellation into `Err`. The symbolic graph polls
    /// salsa's cancellation meanwhile ([`crate::live`]): a model build, which no query boundary
    /// interrupts, unwinds soon after a write to the host too.
    pub(crate) fn with_db<T>(&self, f: impl FnOnce(&RootDatabase) -> T + std::panic::UnwindSafe) -> Cancellable<T> {
        use salsa::Database as _;
        // the handle's own token (a local cancellation), and a clone that sees a pending write
        let token = self.db.cancellation_token();
        let db = self.db.clone();
        let poll: std::rc::Rc<dyn Fn()> = std::rc::Rc::new(move || {
            if token.is_cancelled() {
                std::panic::resume_unwind(Box::new(salsa::Cancelled::Local));
            }
            db.unwind_if_revision_cancelled();
        });
        // the poll only reads a token and a handle: nothing a caught unwind leaves half-done
        let poll = std::panic::AssertUnwindSafe(poll);
        salsa::Cancelled::catch(move || {
            let poll = poll; // the whole wrapper moves in, not its field
            robotc_symbolic::budget::polling(poll.0, || f(&self.db))
        })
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
        if let Some(m) = self.manifest_at(path) {
            return Ok(Some(m.text.clone()));
        }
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

    /// The path of the project manifest `robotc.toml`, if the project has one: its
    /// diagnostics are those of [`Analysis::diagnostics`] on this path.
    pub fn manifest_path(&self) -> Option<PathBuf> {
        self.manifest.as_ref().map(|m| m.path.clone())
    }

    /// The manifest, if `path` is it.
    pub(crate) fn manifest_at(&self, path: &Path) -> Option<&ManifestState> {
        let m = self.manifest.as_deref()?;
        (m.path == path || path.canonicalize().is_ok_and(|p| p == m.path)).then_some(m)
    }

    /// Whether `path` is a std module (read-only).
    pub fn is_std(path: &Path) -> bool {
        path.to_str().is_some_and(|p| p.starts_with("<std>/"))
    }
}
