use std::collections::BTreeMap;
use std::sync::{Arc, Mutex};

/// A source text. `path` is what diagnostics show; `module` is its module path
/// (`std::joints`, `lib::grippers`), empty for a file that is only a root.
#[salsa::input(debug)]
pub struct SourceFile {
    #[returns(ref)]
    pub path: String,
    #[returns(ref)]
    pub module: String,
    #[returns(ref)]
    pub text: String,
}

/// What a module path resolves to.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ModuleEntry {
    File(SourceFile),
    /// The module could not be loaded: the reason, for the diagnostic.
    Missing(String),
}

/// The module table of the project: every module path that a `use` may name.
#[salsa::input(debug)]
pub struct Project {
    #[returns(ref)]
    pub modules: BTreeMap<String, ModuleEntry>,
}

#[salsa::db]
pub trait Db: salsa::Database {
    fn project(&self) -> Project;
}

/// The database. Cloning it gives a handle for a reader thread.
#[salsa::db]
#[derive(Clone)]
pub struct RootDatabase {
    storage: salsa::Storage<Self>,
    project: Option<Project>,
    /// The names of the queries executed since the log was last taken (for tests).
    log: Arc<Mutex<Option<Vec<String>>>>,
}

#[salsa::db]
impl salsa::Database for RootDatabase {}

#[salsa::db]
impl Db for RootDatabase {
    fn project(&self) -> Project {
        self.project.expect("the project input is created with the database")
    }
}

impl Default for RootDatabase {
    fn default() -> Self {
        Self::new()
    }
}

impl RootDatabase {
    /// A database holding the standard library.
    pub fn new() -> Self {
        let log: Arc<Mutex<Option<Vec<String>>>> = Arc::default();
        let sink = log.clone();
        let storage = salsa::Storage::new(Some(Box::new(move |event: salsa::Event| {
            if let salsa::EventKind::WillExecute { database_key } = event.kind
                && let Some(log) = sink.lock().expect("log lock").as_mut()
            {
                log.push(format!("{database_key:?}"));
            }
        })));
        let mut db = RootDatabase { storage, project: None, log };
        let mut modules = BTreeMap::new();
        for (module, text) in crate::STD_MODULES {
            let path = format!("<std>/{}.symo", module.trim_start_matches("std::").replace("::", "/"));
            let file = SourceFile::builder(path, module.to_string(), text.to_string())
                .durability(salsa::Durability::HIGH)
                .new(&db);
            modules.insert(module.to_string(), ModuleEntry::File(file));
        }
        db.project = Some(Project::builder(modules).durability(salsa::Durability::LOW).new(&db));
        db
    }

    /// Starts recording the queries that execute.
    pub fn start_logging(&self) {
        *self.log.lock().expect("log lock") = Some(Vec::new());
    }

    /// The queries executed since [`start_logging`](Self::start_logging) or the last call.
    pub fn take_log(&self) -> Vec<String> {
        self.log.lock().expect("log lock").as_mut().map(std::mem::take).unwrap_or_default()
    }
}
