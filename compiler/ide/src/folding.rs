//! Folding ranges: every multi-line `{ … }` (robot, joint_type and loop bodies, blocks) and
//! `[ … ]`, runs of line comments and multi-line block comments, and runs of `use` lines.

use std::ops::Range;
use std::path::Path;

use robotc_db::queries;
use robotc_syntax::ast::Item;
use robotc_syntax::{Token, lex};

use crate::{Analysis, Cancellable};

/// What a fold is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FoldKind {
    Region,
    Comment,
    Imports,
}

/// A foldable range (it spans at least two lines).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fold {
    pub range: Range<usize>,
    pub kind: FoldKind,
}

impl Analysis {
    /// The folding ranges of the file.
    pub fn folding_ranges(&self, path: &Path) -> Cancellable<Vec<Fold>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        self.with_db(move |db| {
            let text = file.text(db).as_str();
            let uses: Vec<Range<usize>> = queries::parse_file(db, file)
                .file
                .items
                .iter()
                .filter_map(|i| match i {
                    Item::Use(u) => Some(u.span.clone()),
                    _ => None,
                })
                .collect();
            folds(text, &uses)
        })
    }
}

fn folds(text: &str, uses: &[Range<usize>]) -> Vec<Fold> {
    // line starts, for line numbers
    let starts: Vec<usize> =
        std::iter::once(0).chain(text.bytes().enumerate().filter(|(_, b)| *b == b'\n').map(|(i, _)| i + 1)).collect();
    let line = |offset: usize| starts.partition_point(|&s| s <= offset).saturating_sub(1);
    let mut out = Vec::new();
    let push = |range: Range<usize>, kind: FoldKind, out: &mut Vec<Fold>| {
        if line(range.start) < line(range.end.max(range.start + 1) - 1) {
            out.push(Fold { range, kind });
        }
    };

    let tokens = lex(text);
    let mut open: Vec<(Token<'_>, usize)> = Vec::new();
    // the current run of line comments that start their line: (start, end, last line)
    let mut run: Option<(usize, usize, usize, usize)> = None;
    let mut prev_end_line: Option<usize> = None;
    let flush = |run: &mut Option<(usize, usize, usize, usize)>, out: &mut Vec<Fold>| {
        if let Some((start, end, _, count)) = run.take()
            && count >= 2
        {
            out.push(Fold { range: start..end, kind: FoldKind::Comment });
        }
    };
    for (t, span) in &tokens {
        let first_on_line = prev_end_line.is_none_or(|l| l < line(span.start));
        match t {
            Token::Comment(s) | Token::DocComment(s) if s.starts_with("//") && first_on_line => {
                let l = line(span.start);
                match &mut run {
                    Some((_, end, last, count)) if *last + 1 == l => {
                        *end = span.end;
                        *last = l;
                        *count += 1;
                    }
                    _ => {
                        flush(&mut run, &mut out);
                        run = Some((span.start, span.end, l, 1));
                    }
                }
            }
            _ => {
                flush(&mut run, &mut out);
                match t {
                    Token::Comment(s) | Token::DocComment(s) if s.starts_with("/*") => {
                        push(span.clone(), FoldKind::Comment, &mut out);
                    }
                    Token::LBrace | Token::LBracket => open.push((*t, span.start)),
                    Token::RBrace | Token::RBracket => {
                        let want = if *t == Token::RBrace { Token::LBrace } else { Token::LBracket };
                        if let Some(pos) = open.iter().rposition(|(o, _)| *o == want) {
                            let (_, start) = open[pos];
                            open.truncate(pos);
                            push(start..span.end, FoldKind::Region, &mut out);
                        }
                    }
                    _ => {}
                }
            }
        }
        prev_end_line = Some(line(span.end.max(span.start + 1) - 1));
    }
    flush(&mut run, &mut out);

    // runs of `use` declarations on consecutive lines
    let mut i = 0;
    while i < uses.len() {
        let mut j = i;
        while j + 1 < uses.len() && line(uses[j + 1].start) <= line(uses[j].end) + 1 {
            j += 1;
        }
        if j > i {
            push(uses[i].start..uses[j].end, FoldKind::Imports, &mut out);
        }
        i = j + 1;
    }
    out.sort_by_key(|f| (f.range.start, std::cmp::Reverse(f.range.end)));
    out
}
