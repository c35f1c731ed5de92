//! Serving over standard input and output: a reader thread frames stdin ([`crate::framing`])
//! and forwards well-formed messages to tower-lsp-server through a channel; one writer thread
//! writes to stdout both the server's frames and the error responses of malformed messages,
//! whole frames at a time.

use std::io::Write;
use std::pin::Pin;
use std::process::ExitCode;
use std::sync::mpsc;
use std::task::{Context, Poll};
use std::time::Duration;

use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};

use crate::framing::{Frame, FrameReader, FrameSplitter, frame};

/// What the writer thread is sent.
enum Out {
    Frame(Vec<u8>),
    /// Everything before has been written: acknowledge.
    Flush(mpsc::Sender<()>),
}

/// How many frames the reader thread may queue before the server takes them.
const INPUT_QUEUE: usize = 64;

/// The server's input: the frames the reader thread forwards, then the end of the stream.
struct ServerInput {
    rx: tokio::sync::mpsc::Receiver<Vec<u8>>,
    chunk: Vec<u8>,
    pos: usize,
}

impl AsyncRead for ServerInput {
    fn poll_read(mut self: Pin<&mut Self>, cx: &mut Context<'_>, buf: &mut ReadBuf<'_>) -> Poll<std::io::Result<()>> {
        let this = &mut *self;
        if this.pos == this.chunk.len() {
            match this.rx.poll_recv(cx) {
                Poll::Pending => return Poll::Pending,
                Poll::Ready(None) => return Poll::Ready(Ok(())), // the end
                Poll::Ready(Some(chunk)) => (this.chunk, this.pos) = (chunk, 0),
            }
        }
        let n = buf.remaining().min(this.chunk.len() - this.pos);
        buf.put_slice(&this.chunk[this.pos..this.pos + n]);
        this.pos += n;
        Poll::Ready(Ok(()))
    }
}

/// The server's output: split into whole frames, each sent to the writer thread.
struct ServerOutput {
    splitter: FrameSplitter,
    tx: mpsc::Sender<Out>,
}

impl AsyncWrite for ServerOutput {
    fn poll_write(mut self: Pin<&mut Self>, _: &mut Context<'_>, buf: &[u8]) -> Poll<std::io::Result<usize>> {
        let this = &mut *self;
        for f in this.splitter.push(buf) {
            if this.tx.send(Out::Frame(f)).is_err() {
                return Poll::Ready(Err(std::io::ErrorKind::BrokenPipe.into()));
            }
        }
        Poll::Ready(Ok(buf.len()))
    }

    fn poll_flush(self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Poll::Ready(Ok(()))
    }

    fn poll_shutdown(self: Pin<&mut Self>, _: &mut Context<'_>) -> Poll<std::io::Result<()>> {
        Poll::Ready(Ok(()))
    }
}

fn write_loop(rx: mpsc::Receiver<Out>) {
    let mut stdout = std::io::stdout().lock();
    for out in rx {
        match out {
            Out::Frame(f) => {
                if stdout.write_all(&f).and_then(|()| stdout.flush()).is_err() {
                    return; // the client is gone
                }
            }
            Out::Flush(ack) => {
                let _ = ack.send(());
            }
        }
    }
}

/// How many messages are handled at once (tower-lsp-server's default is 4): requests waiting
/// on snapshots (a lens over thousands of robots) must not hold back the edits behind them.
const CONCURRENCY: usize = 32;

/// How long the end of the server waits for its last frames to be written.
const FINAL_FLUSH: Duration = Duration::from_secs(5);

/// Serves the language server on standard input and output until `exit` or the end of the
/// input. Fails (after a message on stderr) when the input stream cannot be read further.
pub fn run_stdio() -> ExitCode {
    let runtime =
        tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().expect("a tokio runtime");
    let (out_tx, out_rx) = mpsc::channel::<Out>();
    std::thread::spawn(move || write_loop(out_rx));
    let (input_tx, input_rx) = tokio::sync::mpsc::channel::<Vec<u8>>(INPUT_QUEUE);
    let server_input = ServerInput { rx: input_rx, chunk: Vec::new(), pos: 0 };
    let (fatal_tx, fatal_rx) = mpsc::channel::<String>();
    let errors = out_tx.clone();
    std::thread::spawn(move || {
        let mut reader = FrameReader::new(std::io::stdin().lock());
        loop {
            match reader.next_frame() {
                Frame::Message(body) => {
                    if input_tx.blocking_send(frame(&body)).is_err() {
                        return; // the server has stopped reading
                    }
                }
                Frame::Malformed { response, log } => {
                    eprintln!("robotc-lsp: malformed message: {log}");
                    let _ = errors.send(Out::Frame(frame(response.to_string().as_bytes())));
                }
                Frame::End => return,
                Frame::Fatal(what) => {
                    eprintln!("robotc-lsp: {what}: stopping");
                    let _ = fatal_tx.send(what);
                    return;
                }
            }
        }
        // `input_tx` drops here: the server sees the end of its input
    });
    runtime.block_on(async {
        let (service, socket) = crate::service();
        let output = ServerOutput { splitter: FrameSplitter::default(), tx: out_tx.clone() };
        tower_lsp_server::Server::new(server_input, output, socket).concurrency_level(CONCURRENCY).serve(service).await;
    });
    // the stdin reader may still block on a read: do not wait for it
    runtime.shutdown_background();
    let (ack_tx, ack_rx) = mpsc::channel();
    if out_tx.send(Out::Flush(ack_tx)).is_ok() {
        let _ = ack_rx.recv_timeout(FINAL_FLUSH);
    }
    if fatal_rx.try_recv().is_ok() { ExitCode::FAILURE } else { ExitCode::SUCCESS }
}
