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
        E::UnknownNamespace(prefix, _) if prefix == "xacro" => {
            let hint = "the `xacro:` elements are xacro macros, which only xacro expands";
            return UrdfError { pos, message: xacro::MESSAGE.into(), hint: Some(hint.into()) };
        }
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
        E::UnknownEntityReference(name, _) => (
            pos,
            format!("unknown entity `&{name};`"),
            Some(
                "XML knows only `&lt;`, `&gt;`, `&amp;`, `&quot;`, `&apos;` and character references (`&#160;`)".into(),
            ),
        ),
        E::NoRootNode => {
            (pos, "the file holds no XML element".into(), Some("a URDF file is a `<robot name=\"…\">` element".into()))
        }
        E::DtdDetected => (
            doctype(text).map_or(pos, |byte| pos_of(text, byte)),
            "a DTD (`<!DOCTYPE …>`) is not read: its entities could expand without bound".into(),
            Some("remove the `<!DOCTYPE …>` declaration and write its entities' values in their place".into()),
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

/// Where `<!DOCTYPE` starts: in the prolog, after comments and processing instructions.
fn doctype(text: &str) -> Option<usize> {
    let mut rest = text.trim_start_matches('\u{feff}');
    loop {
        rest = rest.trim_start();
        let skip = if rest.starts_with("<!--") {
            rest.find("-->")? + 3
        } else if rest.starts_with("<?") {
            rest.find("?>")? + 2
        } else {
            return rest.starts_with("<!DOCTYPE").then(|| text.len() - rest.len());
        };
        rest = &rest[skip..];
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
