//! The one way a request reads: a snapshot taken under the session lock, the query run on a
//! blocking thread under `catch_unwind`, retried on cancellation.

use std::panic::AssertUnwindSafe;
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use robotc_ide::Cancellable;
use tower_lsp_server::jsonrpc::{Error, ErrorCode};

use crate::session::{Session, Snapshot};

/// How many times a cancelled query is retried on a fresh snapshot before the request fails
/// with `ContentModified`.
pub const MAX_RETRIES: usize = 3;

/// Locks the session; a poisoned lock (a panic while holding it) is taken over: every
/// mutation leaves the session consistent before it can panic.
pub fn lock(session: &Mutex<Session>) -> MutexGuard<'_, Session> {
    session.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Runs `f` on a fresh snapshot, on a blocking thread. A cancellation retries (up to
/// [`MAX_RETRIES`] times, then `ContentModified`); a panic becomes an `InternalError` response.
pub async fn read<T, F>(session: &Arc<Mutex<Session>>, f: F) -> Result<T, Error>
where
    T: Send + 'static,
    F: Fn(&Snapshot) -> Cancellable<T> + Send + Sync + 'static,
{
    let f = Arc::new(f);
    for _ in 0..=MAX_RETRIES {
        let snap = lock(session).snapshot();
        let f = f.clone();
        let joined =
            tokio::task::spawn_blocking(move || std::panic::catch_unwind(AssertUnwindSafe(move || f(&snap)))).await;
        match joined {
            Ok(Ok(Ok(v))) => return Ok(v),
            Ok(Ok(Err(_cancelled))) => continue,
            Ok(Err(panic)) => return Err(internal_error(panic_message(panic.as_ref()))),
            Err(join) => return Err(internal_error(join.to_string())),
        }
    }
    Err(Error::content_modified())
}

pub fn internal_error(message: String) -> Error {
    Error {
        code: ErrorCode::InternalError,
        message: format!("robotc-lsp internal error: {message}").into(),
        data: None,
    }
}

/// An error shown to the user (`RequestFailed`).
pub fn request_failed(message: String) -> Error {
    Error { code: ErrorCode::ServerError(-32803), message: message.into(), data: None }
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn a_panic_is_an_error_response_and_the_session_lives_on() {
        let session = Arc::new(Mutex::new(Session::new(&std::env::temp_dir())));
        let err = read(&session, |_snap| -> Cancellable<()> { panic!("boom") }).await.unwrap_err();
        assert_eq!(err.code, ErrorCode::InternalError);
        assert!(err.message.contains("boom"));
        let ok = read(&session, |snap| Ok(snap.docs.len())).await.unwrap();
        assert_eq!(ok, 0);
        // the lock is usable
        lock(&session).encoding = crate::convert::Encoding::Utf8;
    }
}
