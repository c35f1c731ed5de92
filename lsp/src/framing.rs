//! The JSON-RPC framing of standard input, in front of tower-lsp-server: its decoder ends the
//! input stream at the first malformed message (the server then exited 0 without a word), so
//! the server reads the `Content-Length` frames itself and forwards only well-formed ones.
//!
//! - A body that is not UTF-8 or not JSON: a `-32700` parse error response (`id: null`) and a
//!   line on stderr; if the body holds the start of the next frame (a `Content-Length` too
//!   long), reading resumes there.
//! - JSON that is no JSON-RPC message: a `-32600` invalid request response.
//! - A header block that cannot be parsed (no or a bad `Content-Length`, a line that is no
//!   header): a `-32700` response, and reading resumes at the next `Content-Length`.
//! - The stream ends inside a message, or garbage runs to its end: unrecoverable, reported as
//!   [`Frame::Fatal`] (the server exits non-zero).

use std::io::Read;

use serde_json::{Value, json};
use tower_lsp_server::jsonrpc::{Request, Response};

/// The name of the header every frame starts with.
const CONTENT_LENGTH: &[u8] = b"Content-Length";
/// The end of a header block.
const HEADER_END: &[u8] = b"\r\n\r\n";
/// The longest header block accepted: garbage without a blank line is not buffered forever.
const MAX_HEADER_BYTES: usize = 8 * 1024;

/// What the reader found next on the stream.
#[derive(Debug, PartialEq)]
pub enum Frame {
    /// A well-formed JSON-RPC message (its body).
    Message(Vec<u8>),
    /// A malformed message: the error response to send and the line for stderr.
    Malformed { response: Value, log: String },
    /// The stream ended between two messages.
    End,
    /// The stream cannot be read further (what happened).
    Fatal(String),
}

/// Reads frames from a byte stream.
pub struct FrameReader<R> {
    input: R,
    buf: Vec<u8>,
    eof: bool,
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

/// The error response of a malformed message (`id` null: the message had none that can be read).
pub fn error_response(code: i64, message: &str, id: Value) -> Value {
    json!({"jsonrpc": "2.0", "id": id, "error": {"code": code, "message": message}})
}

/// A message body framed for the wire.
pub fn frame(body: &[u8]) -> Vec<u8> {
    let mut out = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    out.extend_from_slice(body);
    out
}

/// The content length of a header block, or why it has none.
fn content_length(header: &[u8]) -> Result<usize, String> {
    let text = std::str::from_utf8(header).map_err(|_| "a header that is not UTF-8".to_string())?;
    let mut length = None;
    for line in text.split("\r\n") {
        let Some((name, value)) = line.split_once(':') else {
            return Err(format!("`{}` is not a header", line.chars().take(40).collect::<String>()));
        };
        if name.trim().eq_ignore_ascii_case("content-length") {
            let value = value.trim();
            length = Some(value.parse::<usize>().map_err(|_| format!("Content-Length `{value}` is not a length"))?);
        }
    }
    length.ok_or_else(|| "no Content-Length header".to_string())
}

/// Whether a JSON value is a message tower-lsp-server reads (a request, a notification or a
/// response), else the id to answer with.
fn check_message(value: &Value) -> Result<(), Value> {
    let id = match value.get("id") {
        Some(id @ (Value::Number(_) | Value::String(_))) => id.clone(),
        _ => Value::Null,
    };
    let ok = serde_json::from_value::<Request>(value.clone()).is_ok()
        || serde_json::from_value::<Response>(value.clone()).is_ok();
    if ok { Ok(()) } else { Err(id) }
}

impl<R: Read> FrameReader<R> {
    pub fn new(input: R) -> FrameReader<R> {
        FrameReader { input, buf: Vec::new(), eof: false }
    }

    /// Reads more input into the buffer; false at the end of the stream.
    fn fill(&mut self) -> std::io::Result<bool> {
        if self.eof {
            return Ok(false);
        }
        let mut chunk = [0u8; 64 * 1024];
        loop {
            match self.input.read(&mut chunk) {
                Ok(0) => {
                    self.eof = true;
                    return Ok(false);
                }
                Ok(n) => {
                    self.buf.extend_from_slice(&chunk[..n]);
                    return Ok(true);
                }
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        }
    }

    /// Drops input up to the next `Content-Length` after the first byte. False when the stream
    /// ends before one.
    fn resync(&mut self) -> std::io::Result<bool> {
        let mut from = 1.min(self.buf.len());
        loop {
            if let Some(p) = find(&self.buf[from..], CONTENT_LENGTH) {
                self.buf.drain(..from + p);
                return Ok(true);
            }
            // keep a tail that may be the start of the name
            let keep = self.buf.len().saturating_sub(CONTENT_LENGTH.len() - 1).max(from);
            self.buf.drain(..keep);
            from = 0;
            if !self.fill()? {
                return Ok(false);
            }
        }
    }

    fn malformed(code: i64, what: String) -> Frame {
        let message = if code == -32700 { format!("Parse error: {what}") } else { format!("Invalid request: {what}") };
        Frame::Malformed { response: error_response(code, &message, Value::Null), log: what }
    }

    /// The next frame.
    pub fn next_frame(&mut self) -> Frame {
        match self.read_frame() {
            Ok(frame) => frame,
            Err(e) => Frame::Fatal(format!("cannot read standard input: {e}")),
        }
    }

    fn read_frame(&mut self) -> std::io::Result<Frame> {
        // blank lines between messages are tolerated
        let header_end = loop {
            let start = self.buf.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(self.buf.len());
            self.buf.drain(..start);
            if let Some(p) = find(&self.buf, HEADER_END) {
                break p;
            }
            if self.buf.len() > MAX_HEADER_BYTES {
                return self.bad_header("a header block without an end".to_string());
            }
            if !self.fill()? {
                return Ok(if self.buf.is_empty() {
                    Frame::End
                } else {
                    Frame::Fatal("the stream ended inside a message header".to_string())
                });
            }
        };
        let length = match content_length(&self.buf[..header_end]) {
            Ok(n) => n,
            Err(what) => return self.bad_header(what),
        };
        let body_start = header_end + HEADER_END.len();
        while self.buf.len() < body_start + length {
            if !self.fill()? {
                let got = self.buf.len() - body_start;
                return Ok(Frame::Fatal(format!("the stream ended inside a message body ({got} of {length} bytes)")));
            }
        }
        let body: Vec<u8> = self.buf[body_start..body_start + length].to_vec();
        let problem = match std::str::from_utf8(&body) {
            Err(e) => Some(format!("the message body is not UTF-8 (byte {})", e.valid_up_to())),
            Ok(text) => match serde_json::from_str::<Value>(text) {
                Err(e) => Some(format!("the message body is not JSON ({e})")),
                Ok(value) => {
                    self.buf.drain(..body_start + length);
                    return Ok(match check_message(&value) {
                        Ok(()) => Frame::Message(body),
                        Err(id) => Frame::Malformed {
                            response: error_response(-32600, "Invalid request: not a JSON-RPC message", id),
                            log: "a JSON body that is not a JSON-RPC message".to_string(),
                        },
                    });
                }
            },
        };
        // a Content-Length too long swallowed the start of the next frame: resume there
        let consumed = find(&body, CONTENT_LENGTH).filter(|p| *p > 0).unwrap_or(length);
        self.buf.drain(..body_start + consumed);
        Ok(Self::malformed(-32700, problem.unwrap_or_default()))
    }

    /// A header block that cannot be read: a parse error, then reading resumes at the next
    /// `Content-Length` (a fatal frame if the stream ends first).
    fn bad_header(&mut self, what: String) -> std::io::Result<Frame> {
        if self.resync()? {
            Ok(Self::malformed(-32700, format!("malformed header: {what}")))
        } else {
            Ok(Frame::Fatal(format!("malformed header ({what}) and no further message before the end of the stream")))
        }
    }
}

/// Splits a stream of well-formed frames (the server's own output) into whole frames, so that
/// they can be written one at a time among the error responses of [`FrameReader`].
#[derive(Default)]
pub struct FrameSplitter {
    pending: Vec<u8>,
}

impl FrameSplitter {
    /// Adds output; returns the frames it completes.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Vec<u8>> {
        self.pending.extend_from_slice(bytes);
        let mut out = Vec::new();
        while let Some(p) = find(&self.pending, HEADER_END) {
            let Ok(length) = content_length(&self.pending[..p]) else {
                // not our framing: pass it on as is rather than hold it
                out.push(std::mem::take(&mut self.pending));
                break;
            };
            let end = p + HEADER_END.len() + length;
            if self.pending.len() < end {
                break;
            }
            out.push(self.pending.drain(..end).collect());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &[u8]) -> Vec<Frame> {
        let mut reader = FrameReader::new(input);
        let mut out = Vec::new();
        loop {
            let f = reader.next_frame();
            let last = matches!(f, Frame::End | Frame::Fatal(_));
            out.push(f);
            if last {
                return out;
            }
        }
    }

    const PING: &[u8] = br#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#;

    fn code(f: &Frame) -> Option<i64> {
        match f {
            Frame::Malformed { response, .. } => response["error"]["code"].as_i64(),
            _ => None,
        }
    }

    #[test]
    fn every_malformed_kind_is_answered_and_the_next_message_read() {
        let mut wrong_length = b"Content-Length: 70\r\n\r\n".to_vec();
        wrong_length.extend_from_slice(PING);
        let cases: Vec<(&str, Vec<u8>, i64)> = vec![
            ("not JSON", frame(b"{not json"), -32700),
            ("not UTF-8", frame(b"{\"a\":\"\xff\xfe\"}"), -32700),
            ("not JSON-RPC", frame(b"[1,2]"), -32600),
            ("no Content-Length", [b"Content-Type: x\r\n\r\n".as_slice(), PING].concat(), -32700),
            ("bad Content-Length", [b"Content-Length: ten\r\n\r\n".as_slice(), PING].concat(), -32700),
            ("garbage header", [b"hello\r\n\r\n".as_slice(), PING].concat(), -32700),
            ("Content-Length too long", wrong_length, -32700),
        ];
        for (what, bad, expected) in cases {
            let input = [bad, frame(PING)].concat();
            let got = frames(&input);
            assert_eq!(code(&got[0]), Some(expected), "{what}: {got:?}");
            assert_eq!(got[1], Frame::Message(PING.to_vec()), "{what}: {got:?}");
            assert_eq!(got[2], Frame::End, "{what}: {got:?}");
        }
    }

    #[test]
    fn a_stream_that_ends_inside_a_message_is_fatal() {
        for input in [&b"Content-Length: 10\r\n\r\n{}"[..], b"Content-Len", b"Content-Type: x\r\n\r\n{}"] {
            let got = frames(input);
            assert!(matches!(got.last(), Some(Frame::Fatal(_))), "{got:?}");
        }
        assert_eq!(frames(b""), vec![Frame::End]);
    }

    #[test]
    fn the_splitter_gives_whole_frames() {
        let out = [frame(PING), frame(b"{}")].concat();
        let mut splitter = FrameSplitter::default();
        let mut got = Vec::new();
        for chunk in out.chunks(7) {
            got.extend(splitter.push(chunk));
        }
        assert_eq!(got, vec![frame(PING), frame(b"{}")]);
    }
}
