//! `robotc-lsp`: the language server of robotc, over the IDE layer ([`robotc_ide`]).
//!
//! - [`session`]: the analysis host and the open documents, behind a `std::sync::Mutex`;
//!   notifications mutate it synchronously before any `.await`, so edits apply in order.
//! - [`dispatch`]: every request reads a snapshot on a blocking thread, retried on
//!   cancellation, with panics turned into error responses.
//! - [`convert`]: byte offsets ⇄ LSP positions (UTF-8 when the client offers it, else
//!   UTF-16), paths ⇄ URIs (std modules materialised as read-only files).
//! - [`diagnostics`]: debounced publication for every open document, and for the project
//!   manifest `robotc.toml`.
//! - [`features`]: the IDE answers in LSP terms; [`server`]: the `LanguageServer`.
//! - [`build`]: the build code lens runs `robotc build --manifest PATH` as a process.
//! - [`framing`]: the `Content-Length` frames of stdin read by the server itself, so that a
//!   malformed message gets a JSON-RPC error response instead of ending the input;
//!   [`run_stdio`] serves tower-lsp-server behind it.

pub mod build;
pub mod convert;
pub mod diagnostics;
pub mod dispatch;
pub mod features;
pub mod framing;
pub mod server;
pub mod session;
mod stdio;

pub use server::Server;
pub use stdio::run_stdio;
use tower_lsp_server::{ClientSocket, LspService};

/// The service with its client socket (for in-process tests), with the custom request
/// `robotc/debugText` (`{ uri }` → the server's text of an open document).
pub fn service() -> (LspService<Server>, ClientSocket) {
    LspService::build(Server::new).custom_method("robotc/debugText", Server::debug_text).finish()
}
