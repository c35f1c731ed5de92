//! Positions and paths: byte offsets ⇄ LSP positions (UTF-8 or UTF-16 columns), byte ranges ⇄
//! LSP ranges, file paths ⇄ `Uri`s (with std modules materialised as read-only files).

use std::ops::Range;
use std::path::{Path, PathBuf};

use robotc_syntax::{LineCol, LineIndex};
use tower_lsp_server::ls_types::{Position, PositionEncodingKind, Uri};

/// The negotiated position encoding: how LSP columns count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    /// Columns in UTF-8 bytes (what [`LineIndex`] gives directly).
    Utf8,
    /// Columns in UTF-16 code units (the LSP default).
    Utf16,
}

impl Encoding {
    /// UTF-8 if the client offers it, else UTF-16.
    pub fn negotiate(offered: Option<&[PositionEncodingKind]>) -> Encoding {
        match offered {
            Some(kinds) if kinds.contains(&PositionEncodingKind::UTF8) => Encoding::Utf8,
            _ => Encoding::Utf16,
        }
    }

    pub fn kind(self) -> PositionEncodingKind {
        match self {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
        }
    }

    /// The length of `s` in this encoding's units.
    pub fn len(self, s: &str) -> u32 {
        match self {
            Encoding::Utf8 => s.len() as u32,
            Encoding::Utf16 => s.encode_utf16().count() as u32,
        }
    }
}

/// A text with its line index.
#[derive(Debug)]
pub struct Text {
    pub text: String,
    pub index: LineIndex,
}

impl Text {
    pub fn new(text: String) -> Text {
        let index = LineIndex::new(&text);
        Text { text, index }
    }

    /// The byte range of line `line` without its `\n` (a `\r` before it is part of the line,
    /// as [`LineIndex`] counts columns); `None` past the last line.
    fn line_range(&self, line: u32) -> Option<Range<usize>> {
        if line as usize >= self.index.line_count() {
            return None;
        }
        let start = self.index.offset(LineCol { line, col: 0 });
        let next = if (line as usize + 1) < self.index.line_count() {
            self.index.offset(LineCol { line: line + 1, col: 0 })
        } else {
            self.text.len()
        };
        let mut end = next;
        let bytes = self.text.as_bytes();
        if end > start && bytes[end - 1] == b'\n' {
            end -= 1;
        }
        Some(start..end)
    }

    /// The byte offset of an LSP position, clamped: a line past the end gives the end of the
    /// text, a column past the end of its line gives the end of the line, a column inside a
    /// character gives its start.
    pub fn offset(&self, enc: Encoding, pos: Position) -> usize {
        let Some(line) = self.line_range(pos.line) else { return self.text.len() };
        let line_text = &self.text[line.clone()];
        match enc {
            Encoding::Utf8 => {
                let mut col = (pos.character as usize).min(line_text.len());
                while !line_text.is_char_boundary(col) {
                    col -= 1;
                }
                line.start + col
            }
            Encoding::Utf16 => {
                let mut units = 0u32;
                for (i, c) in line_text.char_indices() {
                    let next = units + c.len_utf16() as u32;
                    if next > pos.character {
                        return line.start + i;
                    }
                    units = next;
                }
                line.end
            }
        }
    }

    /// The LSP position of a byte offset (clamped to the text and to a character boundary).
    pub fn position(&self, enc: Encoding, offset: usize) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let lc = self.index.line_col(offset);
        let character = match enc {
            Encoding::Utf8 => lc.col,
            Encoding::Utf16 => {
                let start = offset - lc.col as usize;
                enc.len(&self.text[start..offset])
            }
        };
        Position { line: lc.line, character }
    }

    pub fn range(&self, enc: Encoding, range: Range<usize>) -> tower_lsp_server::ls_types::Range {
        tower_lsp_server::ls_types::Range { start: self.position(enc, range.start), end: self.position(enc, range.end) }
    }

    pub fn byte_range(&self, enc: Encoding, range: tower_lsp_server::ls_types::Range) -> Range<usize> {
        let start = self.offset(enc, range.start);
        let end = self.offset(enc, range.end);
        start.min(end)..end.max(start)
    }
}

/// Where std modules are materialised as files, so that a client can open them.
#[derive(Debug, Clone)]
pub struct StdFiles {
    pub dir: PathBuf,
}

impl Default for StdFiles {
    fn default() -> Self {
        let dir = std::env::temp_dir().join(format!("robotc-std-{}", env!("CARGO_PKG_VERSION")));
        StdFiles { dir: dir.canonicalize().unwrap_or(dir) }
    }
}

impl StdFiles {
    /// The file of a std module's virtual path (`<std>/joints.symo`), written with `text` if it
    /// does not exist yet (or differs), made read-only.
    pub fn materialise(&self, virtual_path: &Path, text: &str) -> Option<PathBuf> {
        let rel = virtual_path.to_str()?.strip_prefix("<std>/")?;
        let file = self.dir.join(rel);
        write_read_only(&file, text)?;
        Some(file)
    }

    /// The virtual path of a materialised std file, `None` for any other file.
    pub fn virtual_path(&self, file: &Path) -> Option<PathBuf> {
        let rel = file.strip_prefix(&self.dir).ok()?;
        Some(PathBuf::from(format!("<std>/{}", rel.to_str()?)))
    }
}

/// Writes `text` to `file` (creating its directory) unless it already holds it, and makes it
/// read-only: the materialised copies of embedded files (std modules, documentation pages).
pub fn write_read_only(file: &Path, text: &str) -> Option<()> {
    if std::fs::read_to_string(file).ok().as_deref() != Some(text) {
        std::fs::create_dir_all(file.parent()?).ok()?;
        if let Ok(meta) = std::fs::metadata(file) {
            let mut perm = meta.permissions();
            #[allow(clippy::permissions_set_readonly_false)]
            perm.set_readonly(false);
            let _ = std::fs::set_permissions(file, perm);
        }
        std::fs::write(file, text).ok()?;
        if let Ok(meta) = std::fs::metadata(file) {
            let mut perm = meta.permissions();
            perm.set_readonly(true);
            let _ = std::fs::set_permissions(file, perm);
        }
    }
    Some(())
}

/// The path of a file URI, canonical when the file exists; materialised std files map back to
/// their virtual path.
pub fn uri_to_path(std_files: &StdFiles, uri: &Uri) -> Option<PathBuf> {
    let path = uri.to_file_path()?.into_owned();
    if let Some(v) = std_files.virtual_path(&path) {
        return Some(v);
    }
    Some(path.canonicalize().unwrap_or(path))
}

/// The URI of a (non-std) path.
pub fn path_to_uri(path: &Path) -> Option<Uri> {
    Uri::from_file_path(path)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_round_trip_and_clamping() {
        let t = Text::new("ab\n// Stäubli 😀 x\r\nz".to_string());
        for enc in [Encoding::Utf8, Encoding::Utf16] {
            for (i, _) in t.text.char_indices() {
                assert_eq!(
                    t.offset(enc, t.position(enc, i)),
                    i.min(t.line_range(t.position(enc, i).line).unwrap().end)
                );
            }
        }
        let x = t.text.find('x').unwrap();
        assert_eq!(t.position(Encoding::Utf16, x), Position { line: 1, character: 14 });
        assert_eq!(t.offset(Encoding::Utf16, Position { line: 1, character: 14 }), x);
        // inside the surrogate pair: the start of the emoji
        let emoji = t.text.find('😀').unwrap();
        assert_eq!(t.offset(Encoding::Utf16, Position { line: 1, character: 12 }), emoji);
        // past the end of a line / the text
        assert_eq!(t.offset(Encoding::Utf16, Position { line: 1, character: 99 }), x + 2);
        assert_eq!(t.offset(Encoding::Utf8, Position { line: 9, character: 0 }), t.text.len());
        assert_eq!(t.offset(Encoding::Utf8, Position { line: 1, character: 6 }), 3 + 6 - 1);
    }
}
