//! The reader's context: the parsed document (to turn byte offsets into lines and columns) and
//! the errors found so far.

use roxmltree::{Document, Node};

use crate::model::{Pos, UrdfError};

pub(super) struct Ctx<'a, 'input> {
    doc: &'a Document<'input>,
    pub errors: Vec<UrdfError>,
}

impl<'a, 'input> Ctx<'a, 'input> {
    pub fn new(doc: &'a Document<'input>) -> Self {
        Ctx { doc, errors: Vec::new() }
    }

    pub fn text(&self) -> &'input str {
        self.doc.input_text()
    }

    /// The line and column of a byte offset of the text (of the character that holds it, if
    /// the offset falls inside one, or of the end of the text past it).
    pub fn pos_at(&self, byte: usize) -> Pos {
        let text = self.text();
        let mut byte = byte.min(text.len());
        while !text.is_char_boundary(byte) {
            byte -= 1;
        }
        let p = self.doc.text_pos_at(byte);
        Pos { line: p.row, col: p.col }
    }

    /// Where an element starts (its `<`).
    pub fn node_pos(&self, node: Node) -> Pos {
        self.pos_at(node.range().start)
    }

    pub fn error(&mut self, pos: Pos, message: impl Into<String>, hint: Option<String>) {
        self.errors.push(UrdfError { pos, message: message.into(), hint });
    }

    /// The errors in document order (stable: errors at one place keep the order they were
    /// found in), each once.
    pub fn finish(mut self) -> Vec<UrdfError> {
        self.errors.sort_by_key(|e| e.pos);
        self.errors.dedup();
        self.errors
    }
}
