//! The `LanguageServer`: notifications mutate the session synchronously (before any
//! `.await`); requests read through [`crate::dispatch::read`].

use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use robotc_ide::GenerateCommand;
use serde::{Deserialize, Serialize};
use tower_lsp_server::jsonrpc::{Error, Result};
use tower_lsp_server::ls_types::*;
use tower_lsp_server::{Client, LanguageServer};

use crate::convert::{Encoding, uri_to_path};
use crate::diagnostics;
use crate::dispatch::{lock, read, request_failed};
use crate::features::{self, BUILD_COMMAND, GENERATE_COMMAND};
use crate::session::Session;

/// What every handler and background task shares.
pub struct State {
    pub client: Client,
    pub session: Arc<Mutex<Session>>,
    /// Bumped by every change to the documents or the files: a debounced publication that
    /// sees a newer generation is dropped (the newer change scheduled its own).
    pub generation: AtomicU64,
    /// Serialises publications, so that the last one a client sees is the newest.
    pub publish_lock: tokio::sync::Mutex<()>,
    watch_dynamic: std::sync::atomic::AtomicBool,
}

pub struct Server {
    state: Arc<State>,
}

/// `robotc/debugText`: the server's text of an open document (for tests).
#[derive(Debug, Serialize, Deserialize)]
pub struct DebugTextParams {
    pub uri: Uri,
}

impl Server {
    pub fn new(client: Client) -> Server {
        let root = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
        Server {
            state: Arc::new(State {
                client,
                session: Arc::new(Mutex::new(Session::new(&root))),
                generation: AtomicU64::new(0),
                publish_lock: tokio::sync::Mutex::new(()),
                watch_dynamic: std::sync::atomic::AtomicBool::new(false),
            }),
        }
    }

    /// Marks a change and schedules the publication of diagnostics.
    fn changed(&self) {
        self.state.generation.fetch_add(1, Ordering::SeqCst);
        diagnostics::schedule(self.state.clone());
    }

    fn path(&self, uri: &Uri) -> Option<PathBuf> {
        lock(&self.state.session).snapshot_path(uri)
    }

    /// Runs a per-file query: the path of `uri`, then `f` on a snapshot.
    async fn file_query<T, F>(&self, uri: &Uri, f: F) -> Result<Option<T>>
    where
        T: Send + 'static,
        F: Fn(&crate::session::Snapshot, &std::path::Path) -> robotc_ide::Cancellable<Option<T>>
            + Send
            + Sync
            + 'static,
    {
        let Some(path) = self.path(uri) else { return Ok(None) };
        read(&self.state.session, move |snap| f(snap, &path)).await
    }

    pub async fn debug_text(&self, params: DebugTextParams) -> Result<Option<String>> {
        let Some(path) = self.path(&params.uri) else { return Ok(None) };
        Ok(lock(&self.state.session).docs.get(&path).map(|d| d.text.text.clone()))
    }

    async fn generate(&self, args: &[serde_json::Value]) -> Result<Option<LSPAny>> {
        let arg = |i: usize| args.get(i).and_then(|v| v.as_str()).map(str::to_string);
        let (Some(uri), Some(robot), Some(model)) = (arg(0), arg(1), arg(2)) else {
            return Err(Error::invalid_params("robotc.generate takes [file_uri, robot, model]"));
        };
        let uri: Uri = uri.parse().map_err(|_| Error::invalid_params("not a URI"))?;
        let Some(file) = self.path(&uri) else { return Err(Error::invalid_params("not a file URI")) };
        let command = GenerateCommand { file, robot, model };
        let result = read(&self.state.session, move |snap| {
            Ok(snap.analysis.generate(&command)?.map(|files| (snap.output_dir.clone(), files)))
        })
        .await?;
        let (dir, files) = match result {
            Ok(v) => v,
            Err(e) => {
                self.state.client.show_message(MessageType::ERROR, format!("robotc: {e}")).await;
                return Err(request_failed(e));
            }
        };
        let written = tokio::task::spawn_blocking(move || -> std::io::Result<Vec<String>> {
            std::fs::create_dir_all(&dir)?;
            let mut out = Vec::new();
            for (name, text) in files {
                let path = dir.join(&name);
                if let Some(parent) = path.parent() {
                    std::fs::create_dir_all(parent)?;
                }
                std::fs::write(&path, text)?;
                out.push(path.display().to_string());
            }
            Ok(out)
        })
        .await
        .map_err(|e| crate::dispatch::internal_error(e.to_string()))?;
        match written {
            Ok(files) => {
                self.state.client.show_message(MessageType::INFO, format!("robotc: wrote {}", files.join(", "))).await;
                Ok(Some(serde_json::json!({ "files": files })))
            }
            Err(e) => {
                let msg = format!("robotc: cannot write the generated files: {e}");
                self.state.client.show_message(MessageType::ERROR, &msg).await;
                Err(request_failed(msg))
            }
        }
    }

    /// `robotc.build [manifest_uri, file_uri, robot]`: runs `robotc build --manifest PATH` (the
    /// build lens of a robot the manifest lists). The build is the CLI's, run as a process: the
    /// server does not link the CLI (which links the server). Incremental, so the targets of the
    /// other robots, when up to date, cost nothing.
    async fn build(&self, args: &[serde_json::Value]) -> Result<Option<LSPAny>> {
        let arg = |i: usize| args.get(i).and_then(|v| v.as_str()).map(str::to_string);
        let (Some(manifest), Some(robot)) = (arg(0), arg(2)) else {
            return Err(Error::invalid_params("robotc.build takes [manifest_uri, file_uri, robot]"));
        };
        let uri: Uri = manifest.parse().map_err(|_| Error::invalid_params("not a URI"))?;
        let Some(manifest) = self.path(&uri) else { return Err(Error::invalid_params("not a file URI")) };
        let Some(robotc) = crate::build::robotc_binary() else {
            let msg = "robotc: cannot build: no `robotc` next to the server or on PATH (set ROBOTC to its path)";
            self.state.client.show_message(MessageType::ERROR, msg).await;
            return Err(request_failed(msg.to_string()));
        };
        let outcome = tokio::task::spawn_blocking(move || crate::build::run(&robotc, &manifest))
            .await
            .map_err(|e| crate::dispatch::internal_error(e.to_string()))?;
        match outcome {
            Ok(out) => {
                let kind = if out.success { MessageType::INFO } else { MessageType::ERROR };
                let summary = out.summary();
                self.state.client.show_message(kind, format!("robotc build ({robot}): {summary}")).await;
                Ok(Some(serde_json::json!({
                    "success": out.success,
                    "code": out.code,
                    "stdout": out.stdout,
                    "stderr": out.stderr,
                })))
            }
            Err(e) => {
                let msg = format!("robotc: cannot run the build: {e}");
                self.state.client.show_message(MessageType::ERROR, &msg).await;
                Err(request_failed(msg))
            }
        }
    }
}

fn capabilities(encoding: Encoding) -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(encoding.kind()),
        text_document_sync: Some(TextDocumentSyncCapability::Options(TextDocumentSyncOptions {
            open_close: Some(true),
            change: Some(TextDocumentSyncKind::INCREMENTAL),
            will_save: None,
            will_save_wait_until: None,
            save: Some(TextDocumentSyncSaveOptions::SaveOptions(SaveOptions { include_text: Some(false) })),
        })),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions::default()),
        signature_help_provider: Some(SignatureHelpOptions {
            trigger_characters: Some(vec!["{".to_string(), ",".to_string()]),
            retrigger_characters: None,
            work_done_progress_options: Default::default(),
        }),
        definition_provider: Some(OneOf::Left(true)),
        references_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        code_action_provider: Some(CodeActionProviderCapability::Options(CodeActionOptions {
            code_action_kinds: Some(vec![CodeActionKind::QUICKFIX, CodeActionKind::REFACTOR]),
            ..Default::default()
        })),
        code_lens_provider: Some(CodeLensOptions { resolve_provider: Some(false) }),
        document_formatting_provider: Some(OneOf::Left(true)),
        rename_provider: Some(OneOf::Right(RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        folding_range_provider: Some(FoldingRangeProviderCapability::Simple(true)),
        execute_command_provider: Some(ExecuteCommandOptions {
            commands: vec![GENERATE_COMMAND.to_string(), BUILD_COMMAND.to_string()],
            work_done_progress_options: Default::default(),
        }),
        semantic_tokens_provider: Some(SemanticTokensServerCapabilities::SemanticTokensOptions(
            SemanticTokensOptions {
                legend: features::legend(),
                range: Some(false),
                full: Some(SemanticTokensFullOptions::Bool(true)),
                work_done_progress_options: Default::default(),
            },
        )),
        inlay_hint_provider: Some(OneOf::Left(true)),
        ..Default::default()
    }
}

impl LanguageServer for Server {
    async fn initialize(&self, params: InitializeParams) -> Result<InitializeResult> {
        let encoding =
            Encoding::negotiate(params.capabilities.general.as_ref().and_then(|g| g.position_encodings.as_deref()));
        #[allow(deprecated)]
        let root_uri =
            params.workspace_folders.as_ref().and_then(|f| f.first()).map(|f| f.uri.clone()).or(params.root_uri);
        let root = root_uri.and_then(|u| u.to_file_path().map(|p| p.into_owned()));
        let output = params
            .initialization_options
            .as_ref()
            .and_then(|o| o.get("outputDirectory"))
            .and_then(|v| v.as_str())
            .unwrap_or("gen")
            .to_string();
        let live_budget = params
            .initialization_options
            .as_ref()
            .and_then(|o| o.get("liveModelBudget"))
            .and_then(|v| v.as_u64())
            .unwrap_or(robotc_ide::LIVE_MODEL_BUDGET);
        let dynamic_watch = params
            .capabilities
            .workspace
            .as_ref()
            .and_then(|w| w.did_change_watched_files.as_ref())
            .and_then(|d| d.dynamic_registration)
            .unwrap_or(false);
        self.state.watch_dynamic.store(dynamic_watch, Ordering::SeqCst);
        {
            let mut session = lock(&self.state.session);
            let fallback = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("/"));
            let mut s = Session::new(root.as_deref().unwrap_or(&fallback));
            s.root_from_client = root.is_some();
            s.encoding = encoding;
            s.output_dir = s.host.root().join(&output);
            s.set_live_budget(live_budget);
            *session = s;
        }
        Ok(InitializeResult {
            capabilities: capabilities(encoding),
            server_info: Some(ServerInfo {
                name: "robotc-lsp".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
            ..Default::default()
        })
    }

    async fn initialized(&self, _: InitializedParams) {
        if self.state.watch_dynamic.load(Ordering::SeqCst) {
            let client = self.state.client.clone();
            // not awaited here: the client answers the registration when it likes
            tokio::spawn(async move {
                let watcher =
                    |glob: &str| FileSystemWatcher { glob_pattern: GlobPattern::String(glob.to_string()), kind: None };
                let options = DidChangeWatchedFilesRegistrationOptions {
                    watchers: vec![watcher("**/*.symo"), watcher("**/robotc.toml")],
                };
                let registration = Registration {
                    id: "robotc-watch-symo".to_string(),
                    method: "workspace/didChangeWatchedFiles".to_string(),
                    register_options: serde_json::to_value(options).ok(),
                };
                let _ = client.register_capability(vec![registration]).await;
            });
        }
    }

    async fn shutdown(&self) -> Result<()> {
        Ok(())
    }

    async fn did_open(&self, params: DidOpenTextDocumentParams) {
        let doc = params.text_document;
        {
            let mut session = lock(&self.state.session);
            let Some(path) = uri_to_path(&session.std_files, &doc.uri) else { return };
            session.open(path, doc.uri, doc.version, doc.text);
        }
        self.changed();
    }

    async fn did_change(&self, params: DidChangeTextDocumentParams) {
        {
            let mut session = lock(&self.state.session);
            let Some(path) = session.snapshot_path(&params.text_document.uri) else { return };
            if !session.change(&path, params.text_document.version, params.content_changes) {
                return;
            }
        }
        self.changed();
    }

    async fn did_save(&self, params: DidSaveTextDocumentParams) {
        {
            // the manifest saved (from a buffer the server may not have, if the client does not
            // send TOML documents): read it again
            let mut session = lock(&self.state.session);
            if let Some(path) = session.snapshot_path(&params.text_document.uri)
                && session.host.manifest_path().as_deref() == Some(path.as_path())
                && !session.docs.contains_key(&path)
            {
                session.host.reload_from_disk(&path);
            }
        }
        self.changed();
    }

    async fn did_close(&self, params: DidCloseTextDocumentParams) {
        let closed = {
            let mut session = lock(&self.state.session);
            session.snapshot_path(&params.text_document.uri).and_then(|p| session.close(&p))
        };
        if let Some(doc) = closed {
            self.changed();
            diagnostics::clear(&self.state, doc.uri).await;
        }
    }

    async fn did_change_watched_files(&self, params: DidChangeWatchedFilesParams) {
        {
            let mut session = lock(&self.state.session);
            for change in params.changes {
                let Some(path) = uri_to_path(&session.std_files, &change.uri) else { continue };
                if !session.docs.contains_key(&path) {
                    session.host.reload_from_disk(&path);
                }
            }
        }
        self.changed();
    }

    async fn hover(&self, params: HoverParams) -> Result<Option<Hover>> {
        let p = params.text_document_position_params;
        self.file_query(&p.text_document.uri, move |s, f| features::hover(s, f, p.position)).await
    }

    async fn completion(&self, params: CompletionParams) -> Result<Option<CompletionResponse>> {
        let p = params.text_document_position;
        self.file_query(&p.text_document.uri, move |s, f| features::completion(s, f, p.position)).await
    }

    async fn goto_definition(&self, params: GotoDefinitionParams) -> Result<Option<GotoDefinitionResponse>> {
        let p = params.text_document_position_params;
        self.file_query(&p.text_document.uri, move |s, f| features::definition(s, f, p.position)).await
    }

    async fn references(&self, params: ReferenceParams) -> Result<Option<Vec<Location>>> {
        let p = params.text_document_position;
        let decl = params.context.include_declaration;
        self.file_query(&p.text_document.uri, move |s, f| features::references(s, f, p.position, decl)).await
    }

    async fn prepare_rename(&self, params: TextDocumentPositionParams) -> Result<Option<PrepareRenameResponse>> {
        let Some(path) = self.path(&params.text_document.uri) else { return Ok(None) };
        let pos = params.position;
        read(&self.state.session, move |s| features::prepare_rename(s, &path, pos)).await?.map_err(request_failed)
    }

    async fn rename(&self, params: RenameParams) -> Result<Option<WorkspaceEdit>> {
        let p = params.text_document_position;
        let Some(path) = self.path(&p.text_document.uri) else { return Ok(None) };
        let name = params.new_name;
        read(&self.state.session, move |s| features::rename(s, &path, p.position, &name)).await?.map_err(request_failed)
    }

    async fn document_symbol(&self, params: DocumentSymbolParams) -> Result<Option<DocumentSymbolResponse>> {
        self.file_query(&params.text_document.uri, features::document_symbols).await
    }

    async fn semantic_tokens_full(&self, params: SemanticTokensParams) -> Result<Option<SemanticTokensResult>> {
        self.file_query(&params.text_document.uri, features::semantic_tokens).await
    }

    async fn folding_range(&self, params: FoldingRangeParams) -> Result<Option<Vec<FoldingRange>>> {
        self.file_query(&params.text_document.uri, features::folding).await
    }

    async fn formatting(&self, params: DocumentFormattingParams) -> Result<Option<Vec<TextEdit>>> {
        self.file_query(&params.text_document.uri, features::formatting).await
    }

    async fn signature_help(&self, params: SignatureHelpParams) -> Result<Option<SignatureHelp>> {
        let p = params.text_document_position_params;
        self.file_query(&p.text_document.uri, move |s, f| features::signature_help(s, f, p.position)).await
    }

    async fn code_lens(&self, params: CodeLensParams) -> Result<Option<Vec<CodeLens>>> {
        self.file_query(&params.text_document.uri, features::code_lenses).await
    }

    async fn inlay_hint(&self, params: InlayHintParams) -> Result<Option<Vec<InlayHint>>> {
        let range = params.range;
        self.file_query(&params.text_document.uri, move |s, f| features::inlay_hints(s, f, range)).await
    }

    async fn code_action(&self, params: CodeActionParams) -> Result<Option<CodeActionResponse>> {
        let range = params.range;
        let diags = params.context.diagnostics;
        self.file_query(&params.text_document.uri, move |s, f| features::code_actions(s, f, range, &diags)).await
    }

    async fn execute_command(&self, params: ExecuteCommandParams) -> Result<Option<LSPAny>> {
        if params.command == GENERATE_COMMAND {
            self.generate(&params.arguments).await
        } else if params.command == BUILD_COMMAND {
            self.build(&params.arguments).await
        } else {
            Err(Error::invalid_params(format!("unknown command `{}`", params.command)))
        }
    }
}
