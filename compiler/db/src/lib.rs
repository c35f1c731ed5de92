//! The incremental database of robotc, on salsa.
//!
//! Inputs are source files ([`SourceFile`]) and the module table of the project
//! ([`Project`]): std with high durability, user files with low. Parsing, resolution,
//! lowering and validation are tracked queries that return their diagnostics in their
//! values (no accumulators).
//!
//! Invariants:
//! - Each robot is analysed from its own syntax tree ([`queries::robot_ast`]), rebased so that
//!   its spans are relative to the robot's start: an edit elsewhere in the file gives an equal
//!   tree, and the robot's lowering and validation are reused. Spans are made absolute only in
//!   [`queries::file_diagnostics`].
//! - Geometry and dynamics are separate queries: editing a link's mass does not re-run
//!   geometric validation.
//! - Source files are UTF-8: bytes that are not decode to U+FFFD and the file gets E0003 and
//!   nothing else ([`decode_source`], [`encoding_diagnostic`]), in every command and the editor.
//! - Only [`Workspace`] touches the file system. It also holds the text of the project
//!   manifest `robotc.toml` (not a salsa input: the IDE checks it with `robotc_project`).

mod database;
mod encoding;
pub mod queries;
mod std_library;
mod workspace;

pub use database::{Db, ModuleEntry, Project, RootDatabase, SourceFile};
pub use encoding::{decode_source, encoding_diagnostic};
pub use queries::RobotLoc;
pub use std_library::STD_MODULES;
pub use workspace::{MANIFEST_FILE, Workspace, module_path_of_use, project_root};
