//! An in-process client of the server: requests through the tower service, notifications
//! from the server through the client socket.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::time::Duration;

use futures_util::StreamExt;
use serde_json::{Value, json};
use tokio::sync::mpsc;
use tower::{Service, ServiceExt};
use tower_lsp_server::LspService;
use tower_lsp_server::jsonrpc::{Request, Response};

pub mod stdio;

pub struct Client {
    pub service: LspService<robotc_lsp::Server>,
    pub notifications: mpsc::UnboundedReceiver<Value>,
    next_id: i64,
}

/// A fresh temporary directory.
pub fn temp_dir(name: &str) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
    let dir = std::env::temp_dir().join(format!("robotc-lsp-test-{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.canonicalize().unwrap()
}

pub fn file_uri(path: &Path) -> String {
    tower_lsp_server::ls_types::Uri::from_file_path(path).unwrap().as_str().to_string()
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// UTF-16 position of a byte offset.
pub fn utf16_pos(text: &str, offset: usize) -> (u32, u32) {
    let before = &text[..offset];
    let line = before.matches('\n').count() as u32;
    let start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
    (line, before[start..].encode_utf16().count() as u32)
}

pub fn range_json(text: &str, r: std::ops::Range<usize>, utf16: bool) -> Value {
    let pos = |o: usize| {
        if utf16 {
            let (l, c) = utf16_pos(text, o);
            json!({"line": l, "character": c})
        } else {
            let before = &text[..o];
            let line = before.matches('\n').count();
            let start = before.rfind('\n').map(|i| i + 1).unwrap_or(0);
            json!({"line": line, "character": o - start})
        }
    };
    json!({"start": pos(r.start), "end": pos(r.end)})
}

impl Client {
    /// A server initialised with `root` and the position encodings offered.
    pub async fn start(root: &Path, encodings: &[&str], init_options: Value) -> (Client, Value) {
        let (service, socket) = robotc_lsp::service();
        let (tx, rx) = mpsc::unbounded_channel();
        tokio::spawn(async move {
            let mut socket = socket;
            while let Some(req) = socket.next().await {
                let v = serde_json::to_value(&req).unwrap();
                if tx.send(v).is_err() {
                    break;
                }
            }
        });
        let mut client = Client { service, notifications: rx, next_id: 1 };
        let result = client
            .request(
                "initialize",
                json!({
                    "processId": null,
                    "rootUri": file_uri(root),
                    "capabilities": {"general": {"positionEncodings": encodings}},
                    "initializationOptions": init_options,
                }),
            )
            .await
            .expect("initialize");
        client.notify("initialized", json!({})).await;
        (client, result)
    }

    pub fn request_future(
        &mut self,
        method: &str,
        params: Value,
    ) -> impl std::future::Future<Output = Result<Value, Value>> + use<> {
        let id = self.next_id;
        self.next_id += 1;
        let req = Request::build(method.to_string()).id(id).params(params).finish();
        let fut = self.service.call(req);
        async move {
            let resp: Option<Response> = tokio::time::timeout(Duration::from_secs(30), fut)
                .await
                .expect("request timed out")
                .expect("service exited");
            let v = serde_json::to_value(resp.expect("a response")).unwrap();
            match v.get("error") {
                Some(e) => Err(e.clone()),
                None => Ok(v.get("result").cloned().unwrap_or(Value::Null)),
            }
        }
    }

    pub async fn request(&mut self, method: &str, params: Value) -> Result<Value, Value> {
        self.service.ready().await.expect("ready");
        self.request_future(method, params).await
    }

    /// A notification future, not yet polled (its handler runs when polled).
    pub fn notify_future(&mut self, method: &str, params: Value) -> impl std::future::Future<Output = ()> + use<> {
        let req = Request::build(method.to_string()).params(params).finish();
        let fut = self.service.call(req);
        async move {
            let resp = fut.await.expect("service exited");
            assert!(resp.is_none());
        }
    }

    pub async fn notify(&mut self, method: &str, params: Value) {
        self.service.ready().await.expect("ready");
        self.notify_future(method, params).await
    }

    /// The next `publishDiagnostics` for `uri` with `version` (others are skipped).
    pub async fn diagnostics_for(&mut self, uri: &str, version: i64) -> Vec<Value> {
        let deadline = tokio::time::Instant::now() + Duration::from_secs(30);
        loop {
            let n = tokio::time::timeout_at(deadline, self.notifications.recv())
                .await
                .expect("no diagnostics in time")
                .expect("socket closed");
            if n["method"] == "textDocument/publishDiagnostics"
                && n["params"]["uri"] == uri
                && n["params"]["version"] == version
            {
                return n["params"]["diagnostics"].as_array().cloned().unwrap_or_default();
            }
        }
    }
}
