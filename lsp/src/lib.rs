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

pub mod build;
pub mod convert;
pub mod diagnostics;
pub mod dispatch;
pub mod features;
pub mod server;
pub mod session;

pub use server::Server;
use tower_lsp_server::{ClientSocket, LspService};

/// The service with its client socket (for in-process tests), with the custom request
/// `robotc/debugText` (`{ uri }` → the server's text of an open document).
pub fn service() -> (LspService<Server>, ClientSocket) {
    LspService::build(Server::new).custom_method("robotc/debugText", Server::debug_text).finish()
}

/// Serves the language server on standard input and output until `exit`.
pub fn run_stdio() {
    let runtime =
        tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("a tokio runtime");
    runtime.block_on(async {
        let (service, socket) = service();
        tower_lsp_server::Server::new(tokio::io::stdin(), tokio::io::stdout(), socket).serve(service).await;
    });
    // the stdin reader may still block on a read: do not wait for it
    runtime.shutdown_background();
}
