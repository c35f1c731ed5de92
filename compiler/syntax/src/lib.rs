//! The syntax of `.symo` files: tokens, the syntax tree, the parser and the formatter.
//!
//! Invariants:
//! - **Parsing never fails.** [`parse`] always returns a [`ast::File`] and a list of
//!   [`Diagnostic`]s; several errors are reported per file.
//! - Spans are UTF-8 byte ranges into the text that was parsed. [`LineIndex`] maps them to
//!   lines and columns.
//! - **No later stage sees an expression deeper than [`MAX_EXPR_DEPTH`]**: deeper ones are
//!   reported (E0004) and left out of the tree, so that every recursive walk of an
//!   expression is bounded. A file larger than [`MAX_FILE_BYTES`] is not parsed (E0005).
//! - This crate knows nothing of robots' semantics, of salsa or of LSP.

pub mod ast;
mod depth;
mod diagnostic;
pub mod fmt;
mod lexer;
mod line_index;
mod parser;
mod rebase;

pub use depth::MAX_EXPR_DEPTH;
pub use diagnostic::{Diagnostic, Label, MAX_DIAGNOSTICS, Severity, cap_diagnostics};
pub use lexer::{KEYWORDS, Token, lex};
pub use line_index::{LineCol, LineIndex};
pub use parser::{MAX_FILE_BYTES, UNIT_NAMES, parse};
pub use rebase::Rebase;

/// A byte range in a source text.
pub type Span = std::ops::Range<usize>;
