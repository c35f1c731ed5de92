//! Loading files from disk into the database: the project root, module paths of `use`
//! declarations, and the rule that a path never leaves the project root.

use std::collections::BTreeMap;
use std::io;
use std::path::{Path, PathBuf};

use robotc_syntax::ast::{Item, UseDecl};
use salsa::Setter;

use crate::{ModuleEntry, RootDatabase, SourceFile, queries};

/// The module path a `use` names (`std::joints`).
pub fn module_path_of_use(decl: &UseDecl) -> String {
    decl.path.iter().map(|s| s.text.as_str()).collect::<Vec<_>>().join("::")
}

/// A database with the files of one project loaded from disk.
pub struct Workspace {
    pub db: RootDatabase,
    pub root: PathBuf,
    files: BTreeMap<PathBuf, SourceFile>,
    /// The text of the project manifest `ROOT/robotc.toml` (an editor's buffer, else the
    /// disk's), `None` when there is none. Not a source file: it is TOML, read by
    /// `robotc_project`.
    manifest: Option<String>,
}

/// The file name of the project manifest.
pub const MANIFEST_FILE: &str = "robotc.toml";

/// The nearest ancestor of `dir` holding a `robotc.toml`, else `dir` itself.
pub fn project_root(dir: &Path) -> PathBuf {
    let mut current = Some(dir);
    while let Some(d) = current {
        if d.join("robotc.toml").is_file() {
            return d.to_path_buf();
        }
        current = d.parent();
    }
    dir.to_path_buf()
}

impl Workspace {
    /// A workspace rooted at the project root of `file`.
    pub fn for_file(file: &Path) -> io::Result<Workspace> {
        let absolute = std::path::absolute(file)?;
        let dir = absolute.parent().unwrap_or(Path::new("/"));
        let root = project_root(dir).canonicalize()?;
        let manifest = read_text(&root.join(MANIFEST_FILE)).ok();
        Ok(Workspace { db: RootDatabase::new(), root, files: BTreeMap::new(), manifest })
    }

    /// An empty workspace rooted at `root` (a language server's workspace folder).
    pub fn with_root(root: &Path) -> Workspace {
        let root = root.canonicalize().unwrap_or_else(|_| root.to_path_buf());
        let manifest = read_text(&root.join(MANIFEST_FILE)).ok();
        Workspace { db: RootDatabase::new(), root, files: BTreeMap::new(), manifest }
    }

    /// The path of the project manifest (which may not exist).
    pub fn manifest_path(&self) -> PathBuf {
        self.root.join(MANIFEST_FILE)
    }

    /// Whether `path` is the project manifest.
    pub fn is_manifest(&self, path: &Path) -> bool {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        canonical == self.manifest_path()
    }

    /// The manifest's text, if there is one.
    pub fn manifest_text(&self) -> Option<&str> {
        self.manifest.as_deref()
    }

    /// Sets the manifest's text (an editor's buffer).
    pub fn set_manifest_text(&mut self, text: String) {
        self.manifest = Some(text);
    }

    /// Reads the manifest from the disk again (saved, closed, created or deleted).
    pub fn reload_manifest(&mut self) {
        self.manifest = read_text(&self.manifest_path()).ok();
    }

    /// Sets the text of `path` (an editor's buffer: it need not match the disk), creating the
    /// file if it is new, then loads the project modules it uses. A file whose text is
    /// unchanged is left alone, so nothing is recomputed.
    pub fn set_text(&mut self, path: &Path, text: String) -> SourceFile {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        let file = match self.files.get(&canonical) {
            Some(&file) => {
                if file.text(&self.db) != &text {
                    file.set_text(&mut self.db).to(text);
                }
                file
            }
            None => {
                let module = self.module_of(&canonical).unwrap_or_default();
                let display = canonical.display().to_string();
                self.insert(canonical, display, module, text)
            }
        };
        self.load_uses(file);
        file
    }

    /// Reloads `path` from the disk (an editor closed it, or it changed on disk); a file
    /// that no longer exists keeps its last text. `None` if the workspace does not know it.
    pub fn reload(&mut self, path: &Path) -> Option<SourceFile> {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        self.files.get(&canonical)?;
        match read_text(&canonical) {
            Ok(text) => Some(self.set_text(&canonical, text)),
            Err(_) => self.files.get(&canonical).copied(),
        }
    }

    /// The file loaded from `path`, if any.
    pub fn file(&self, path: &Path) -> Option<SourceFile> {
        let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
        self.files.get(&canonical).copied()
    }

    /// The files loaded with their canonical paths, user files only.
    pub fn paths(&self) -> impl Iterator<Item = (&Path, SourceFile)> + '_ {
        self.files.iter().map(|(p, f)| (p.as_path(), *f))
    }

    /// Loads a file given on the command line and every project module it uses.
    pub fn load(&mut self, path: &Path, display: &str) -> io::Result<SourceFile> {
        let text = read_text(path)?;
        let canonical = path.canonicalize()?;
        let module = self.module_of(&canonical).unwrap_or_default();
        let file = self.insert(canonical, display.to_string(), module, text);
        self.load_uses(file);
        Ok(file)
    }

    /// The files loaded, user files only.
    pub fn files(&self) -> impl Iterator<Item = SourceFile> + '_ {
        self.files.values().copied()
    }

    fn module_of(&self, canonical: &Path) -> Option<String> {
        let relative = canonical.strip_prefix(&self.root).ok()?;
        let stem = relative.with_extension("");
        let parts: Vec<String> = stem.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect();
        Some(parts.join("::"))
    }

    fn insert(&mut self, canonical: PathBuf, display: String, module: String, text: String) -> SourceFile {
        if let Some(&file) = self.files.get(&canonical) {
            return file;
        }
        let file = SourceFile::new(&self.db, display, module.clone(), text);
        self.files.insert(canonical, file);
        if !module.is_empty() {
            self.set_module(module, ModuleEntry::File(file));
        }
        file
    }

    fn set_module(&mut self, module: String, entry: ModuleEntry) {
        let project = crate::Db::project(&self.db);
        let mut modules = project.modules(&self.db).clone();
        if modules.get(&module) == Some(&entry) {
            return;
        }
        modules.insert(module, entry);
        project.set_modules(&mut self.db).to(modules);
    }

    /// Follows the `use` declarations of `file`, loading project modules transitively.
    fn load_uses(&mut self, file: SourceFile) {
        let mut pending = vec![file];
        while let Some(file) = pending.pop() {
            let paths: Vec<String> = queries::parse_file(&self.db, file)
                .file
                .items
                .iter()
                .filter_map(|item| match item {
                    Item::Use(decl) => Some(module_path_of_use(decl)),
                    _ => None,
                })
                .collect();
            for module in paths {
                // a module that was missing is looked for again: the user may have created it
                let known =
                    matches!(crate::Db::project(&self.db).modules(&self.db).get(&module), Some(ModuleEntry::File(_)));
                if module.starts_with("std") || known {
                    continue;
                }
                match self.resolve(&module) {
                    Ok(path) => match read_text(&path) {
                        Ok(text) => {
                            let display = path.strip_prefix(&self.root).unwrap_or(&path).display().to_string();
                            let loaded = self.insert(path, display, module, text);
                            pending.push(loaded);
                        }
                        Err(e) => self.set_module(module, ModuleEntry::Missing(format!("cannot read it: {e}"))),
                    },
                    Err(reason) => self.set_module(module, ModuleEntry::Missing(reason)),
                }
            }
        }
    }

    /// The file of a module path, inside the project root.
    fn resolve(&self, module: &str) -> Result<PathBuf, String> {
        let mut path = self.root.clone();
        for segment in module.split("::") {
            if segment == "super" || segment == "self" || segment.is_empty() {
                return Err(format!("`{segment}` is not allowed in a module path: paths start at the project root"));
            }
            path.push(segment);
        }
        path.set_extension("symo");
        if !path.is_file() {
            return Err(format!(
                "there is no file `{}` in the project root",
                path.strip_prefix(&self.root).unwrap_or(&path).display()
            ));
        }
        let canonical = path.canonicalize().map_err(|e| e.to_string())?;
        if !canonical.starts_with(&self.root) {
            return Err(format!(
                "`{}` resolves outside the project root `{}` (through a symbolic link)",
                path.display(),
                self.root.display()
            ));
        }
        Ok(canonical)
    }
}

/// Reads a source file (or the manifest) as text: UTF-8, with the bytes that are not UTF-8
/// replaced by U+FFFD, which `file_diagnostics` reports as E0003 (`crate::decode_source`).
pub fn read_text(path: &Path) -> io::Result<String> {
    Ok(crate::decode_source(&std::fs::read(path)?).0)
}
