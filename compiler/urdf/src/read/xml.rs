//! Errors of XML that is not well formed, as roxmltree reports them, placed at its position.

use crate::model::{Pos, UrdfError};

use super::xacro;

/// The error for a document roxmltree could not parse.
pub(super) fn xml_error(text: &str, error: &roxmltree::Error) -> UrdfError {
    use roxmltree::Error as E;
    let at = error.pos();
    let pos = Pos { line: at.row, col: at.col };
    let end = end_of(text);
    let (pos, message, hint): (Pos, String, Option<String>) = match error {
        E::UnknownNamespace(prefix, _) if prefix == "xacro" => (
            pos,
            xacro::MESSAGE.into(),
            Some("the `xacro:` elements are xacro macros, which only xacro expands".into()),
        ),
        E::UnknownNamespace(prefix, _) => (
            pos,
            format!("the namespace prefix `{prefix}` is not declared"),
            Some(format!("declare it (`xmlns:{prefix}=\"…\"`) on the `<robot>` element, or remove the prefix")),
        ),
        E::UnexpectedCloseTag(expected, found, _) => (
            pos,
            format!("`</{found}>` closes `<{expected}>`"),
            Some(format!("close `<{expected}>` with `</{expected}>` first")),
        ),
        E::UnclosedRootNode | E::UnexpectedEndOfStream => (
            end,
            "the file ends before its elements are closed".into(),
            Some("the file looks truncated: every element needs its closing tag, down to `</robot>`".into()),
        ),
        E::NoRootNode => {
            (pos, "the file holds no XML element".into(), Some("a URDF file is a `<robot name=\"…\">` element".into()))
        }
        E::DtdDetected => (
            text.find("<!DOCTYPE").map_or(pos, |byte| pos_of(text, byte)),
            "a DTD (`<!DOCTYPE …>`) is not allowed in a URDF file".into(),
            Some("remove the `<!DOCTYPE …>` declaration".into()),
        ),
        other => (pos, described(other), None),
    };
    UrdfError { pos, message: format!("the XML is not well formed: {message}"), hint }
}

/// roxmltree's description, without the position it appends (the error carries it).
fn described(error: &roxmltree::Error) -> String {
    let text = error.to_string();
    let suffix = format!(" at {}", error.pos());
    match text.strip_suffix(&suffix) {
        Some(stripped) => stripped.to_string(),
        None => text.replacen(&suffix, "", 1),
    }
}

/// The position just after the last character of `text`.
fn end_of(text: &str) -> Pos {
    pos_of(text, text.len())
}

/// The 1-based line and column (in characters) of a byte offset.
fn pos_of(text: &str, byte: usize) -> Pos {
    let before = text.get(..byte).unwrap_or(text);
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count() + 1;
    let col = before[line_start..].chars().count() + 1;
    Pos { line: u32::try_from(line).unwrap_or(u32::MAX), col: u32::try_from(col).unwrap_or(u32::MAX) }
}
