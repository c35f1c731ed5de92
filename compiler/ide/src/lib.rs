//! The IDE layer of robotc: what an editor asks about `.symo` files, answered as plain data
//! (byte offsets, strings, small structs) over the salsa database of [`robotc_db`].
//!
//! - [`AnalysisHost`] owns the database and the files (editor buffers over the disk); it is
//!   the only writer. [`AnalysisHost::analysis`] gives an [`Analysis`]: a snapshot (a clone of
//!   the database) that answers queries on any thread. A write to the host cancels the
//!   snapshots still running: their queries return `Err(Cancelled)` and the caller retries on
//!   a fresh snapshot.
//! - One module per feature, each adding its methods to [`Analysis`]: diagnostics, hover,
//!   go to definition, references, rename, document symbols, completion, semantic tokens,
//!   folding, formatting, signature help, code lenses, inlay hints, code actions.
//! - Positions are byte offsets into the file's text; ranges are byte ranges. Converting to
//!   the editor's encoding (UTF-16 for LSP by default) is the client layer's job.
//! - Knows nothing of LSP: `lsp/` converts.
//!
//! Invariants: every public query of [`Analysis`] returns [`Cancellable`] and never panics on
//! any text a user can type (the fixture and random-edit tests check it).

mod host;
mod index;
mod live;
pub mod models;
mod types;

mod code_actions;
mod code_lens;
mod completion;
mod diagnostics;
mod document_symbols;
mod folding;
mod formatting;
mod goto_definition;
mod hover;
mod inlay_hints;
mod references;
mod rename;
mod semantic_tokens;
mod signature_help;

pub use host::{Analysis, AnalysisHost, Cancellable};
pub use index::{DefKind, Definition};
/// The project root of a directory: the nearest ancestor holding a `robotc.toml`.
pub use robotc_db::project_root;
pub use types::{FileRange, NavTarget, SourceChange, TextEdit};

pub use code_actions::{ActionKind, CodeAction};
pub use code_lens::{BuildCommand, CodeLens, GenerateCommand, LensCommand};
pub use completion::{CompletionItem, CompletionKind};
pub use diagnostics::{DiagnosticItem, MANIFEST_CODE, Related};
pub use document_symbols::DocumentSymbol;
pub use folding::{Fold, FoldKind};
pub use hover::Hover;
pub use inlay_hints::{InlayHint, InlayKind};
pub use live::{LIVE_MODEL_BUDGET, TOO_LARGE};
pub use semantic_tokens::{SemanticToken, TokenKind, modifiers};
pub use signature_help::SignatureHelp;
