/// A zero-based line and a zero-based column counted in UTF-8 bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LineCol {
    pub line: u32,
    pub col: u32,
}

/// Maps byte offsets of a text to lines and columns, and back.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LineIndex {
    line_starts: Vec<usize>,
    len: usize,
}

impl LineIndex {
    pub fn new(text: &str) -> Self {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { line_starts, len: text.len() }
    }

    /// The line and column of a byte offset (clamped to the text).
    pub fn line_col(&self, offset: usize) -> LineCol {
        let offset = offset.min(self.len);
        let line = self.line_starts.partition_point(|&start| start <= offset) - 1;
        LineCol { line: line as u32, col: (offset - self.line_starts[line]) as u32 }
    }

    /// The byte offset of a line and column (clamped to the text).
    pub fn offset(&self, lc: LineCol) -> usize {
        let Some(&start) = self.line_starts.get(lc.line as usize) else {
            return self.len;
        };
        (start + lc.col as usize).min(self.len)
    }

    pub fn line_count(&self) -> usize {
        self.line_starts.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips_offsets() {
        let text = "ab\nStäubli\n\nx";
        let index = LineIndex::new(text);
        for offset in 0..=text.len() {
            let lc = index.line_col(offset);
            assert_eq!(index.offset(lc), offset);
        }
        assert_eq!(index.line_col(3), LineCol { line: 1, col: 0 });
        assert_eq!(index.line_col(text.len()), LineCol { line: 3, col: 1 });
    }
}
