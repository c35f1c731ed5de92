//! The one policy for the encoding of `.symo` files: they are UTF-8. Bytes that are not are
//! not guessed at (no silent Latin-1): they decode to U+FFFD, the replacement character, and a
//! text holding one gets the error E0003 at the first, in every command and in the editor
//! (which sends such a file's text with the same replacement characters).
//!
//! `.par` files are another matter: SYMORO+ writes them in Latin-1, and `robotc_par` reads both.

use robotc_syntax::Diagnostic;

/// The replacement character that stands for bytes that are not UTF-8.
const REPLACEMENT: char = char::REPLACEMENT_CHARACTER;

/// Decodes a source file's bytes: the text (invalid bytes replaced by U+FFFD) and, when the
/// bytes were not UTF-8, its E0003 diagnostic ([`encoding_diagnostic`]).
pub fn decode_source(bytes: &[u8]) -> (String, Option<Diagnostic>) {
    let text = String::from_utf8_lossy(bytes).into_owned();
    let diagnostic = encoding_diagnostic(&text);
    (text, diagnostic)
}

/// E0003 at the first replacement character of `text`, if it holds one.
pub fn encoding_diagnostic(text: &str) -> Option<Diagnostic> {
    let start = text.find(REPLACEMENT)?;
    let count = text.matches(REPLACEMENT).count();
    let message = if count == 1 {
        "the file is not valid UTF-8: this character could not be decoded".to_string()
    } else {
        format!("the file is not valid UTF-8: {count} characters could not be decoded, the first here")
    };
    Some(Diagnostic::error("E0003", start..start + REPLACEMENT.len_utf8(), message).with_hint(
        "save the file as UTF-8, e.g. `iconv -f latin1 -t utf-8 FILE > NEW_FILE` (SYMORO+ writes Latin-1); \
         a SYMORO+ `.par` file is read as it is by `robotc import par`",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf8_passes_and_latin1_is_an_error_at_the_first_bad_byte() {
        let (text, diagnostic) = decode_source("robot Stäubli {}".as_bytes());
        assert_eq!(text, "robot Stäubli {}");
        assert!(diagnostic.is_none());

        let (text, diagnostic) = decode_source(b"// caf\xE9\nrobot St\xE4ubli {}");
        let d = diagnostic.expect("E0003");
        assert_eq!(d.code, "E0003");
        assert_eq!(&text[d.span.clone()], "\u{FFFD}");
        assert_eq!(d.span.start, "// caf".len());
        assert!(d.message.contains("2 characters"), "{}", d.message);
        assert!(d.hint.as_deref().is_some_and(|h| h.contains("iconv")));
    }
}
