//! Bytes to text: `.par` files are UTF-8 (OpenSYMORO) or Windows Latin-1 (SYMORO+ on Windows).
//! The decision is made once per file, never per line: a file that is valid UTF-8 is UTF-8;
//! any other is Latin-1 throughout, unless it also holds UTF-8 text, which Latin-1 would turn
//! into mojibake (`Stäubli` into `StÃ¤ubli`): such a file mixes encodings, an error.

use std::borrow::Cow;

use crate::robot::{ParError, Pos};

/// How the bytes of a `.par` file were read, decided for the whole file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Valid UTF-8 (a byte-order mark is dropped).
    Utf8,
    /// Not valid UTF-8: Windows-1252, the superset of Latin-1 that Windows editors write, every
    /// byte one character.
    Latin1,
}

impl Encoding {
    /// The decision in words, for a note or a comment.
    pub fn describe(self) -> &'static str {
        match self {
            Encoding::Utf8 => "the .par file is UTF-8",
            Encoding::Latin1 => "the .par file is not valid UTF-8: read as Latin-1 (Windows-1252), the whole file",
        }
    }
}

/// Decodes a file's bytes (module docs).
pub(crate) fn decode(bytes: &[u8]) -> Result<(Cow<'_, str>, Encoding), ParError> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    if let Ok(text) = std::str::from_utf8(bytes) {
        return Ok((Cow::Borrowed(text), Encoding::Utf8));
    }
    if let Some(error) = mixed(bytes) {
        return Err(error);
    }
    let (text, _) = encoding_rs::WINDOWS_1252.decode_without_bom_handling(bytes);
    Ok((text, Encoding::Latin1))
}

/// The error of a file that is not valid UTF-8 but holds a multi-byte UTF-8 character, at its
/// first byte that is not UTF-8.
fn mixed(bytes: &[u8]) -> Option<ParError> {
    let utf8 = bytes.utf8_chunks().flat_map(|c| c.valid().chars()).find(|c| !c.is_ascii())?;
    let mut pos = Pos::START;
    let mut after_cr = false;
    for chunk in bytes.utf8_chunks() {
        // lines end as the lexer ends them: `\n`, `\r\n`, a lone `\r`
        for c in chunk.valid().chars() {
            match c {
                '\n' if after_cr => {}
                '\n' | '\r' => pos = Pos { line: pos.line + 1, column: 1 },
                _ => pos.column += 1,
            }
            after_cr = c == '\r';
        }
        if let Some(&byte) = chunk.invalid().first() {
            let message = format!(
                "the file mixes encodings: byte 0x{byte:02X} is not UTF-8, but the file also holds UTF-8 text \
                 (`{utf8}`), which reading it as Latin-1 would garble"
            );
            return Some(ParError::new(pos, message).with_hint(
                "save the file in one encoding: UTF-8 (re-type the character here), or Latin-1 throughout",
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text(bytes: &[u8]) -> (String, Encoding) {
        let (text, encoding) = decode(bytes).unwrap();
        (text.into_owned(), encoding)
    }

    #[test]
    fn one_encoding_per_file() {
        assert_eq!(text("Stäubli".as_bytes()), ("Stäubli".to_string(), Encoding::Utf8));
        assert_eq!(text(b"St\xE4ubli"), ("Stäubli".to_string(), Encoding::Latin1));
        assert_eq!(text(b"\xEF\xBB\xBFNL = 1"), ("NL = 1".to_string(), Encoding::Utf8));
        let error = decode(
            "(* Stäubli *)\nNL = 1 (* \u{e9}"
                .as_bytes()
                .iter()
                .chain(b"\xE9 *)")
                .copied()
                .collect::<Vec<_>>()
                .as_slice(),
        )
        .unwrap_err();
        assert_eq!((error.line, error.column, error.message.contains("`ä`")), (2, 12, true));
    }
}
