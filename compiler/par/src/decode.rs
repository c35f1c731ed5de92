//! Bytes to text: `.par` files are UTF-8 (OpenSYMORO) or Windows Latin-1 (SYMORO+ on Windows).

use std::borrow::Cow;

/// Decodes a file's bytes: UTF-8 when they are valid UTF-8 (a byte-order mark is dropped),
/// otherwise Windows-1252, the superset of Latin-1 that Windows editors write.
pub(crate) fn decode(bytes: &[u8]) -> Cow<'_, str> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    match std::str::from_utf8(bytes) {
        Ok(text) => Cow::Borrowed(text),
        Err(_) => {
            let (text, _) = encoding_rs::WINDOWS_1252.decode_without_bom_handling(bytes);
            text
        }
    }
}

#[cfg(test)]
mod tests {
    use super::decode;

    #[test]
    fn utf8_and_latin1() {
        assert_eq!(decode("Stäubli".as_bytes()), "Stäubli");
        assert_eq!(decode(b"St\xE4ubli"), "Stäubli");
        assert_eq!(decode(b"\xEF\xBB\xBFNL = 1"), "NL = 1");
    }
}
