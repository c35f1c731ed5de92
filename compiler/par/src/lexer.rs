//! Tokens of a `.par` file. Mathematica comments `(* … *)` (nested) are dropped, except that the
//! robot's name is taken from `(* Robotname = 'name' *)`.

use crate::ParError;
use crate::robot::Pos;

/// A token's kind.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Tok {
    Ident(String),
    /// A numeric literal as written; Mathematica's `1.5*^-3` becomes `1.5e-3`, precision marks
    /// (`` 1.5`20 ``) are dropped.
    Number(String),
    Str(String),
    LBrace,
    RBrace,
    LParen,
    RParen,
    LBracket,
    RBracket,
    Comma,
    Eq,
    Plus,
    Minus,
    Star,
    Slash,
    /// `^`, or sympy's `**`.
    Caret,
    /// `;`: ends a constant's definition `D3 = 0.45;`.
    Semicolon,
}

impl Tok {
    /// How the token reads in a message.
    pub(crate) fn describe(&self) -> String {
        let text = match self {
            Tok::Ident(s) | Tok::Number(s) => s.as_str(),
            Tok::Str(s) => return format!("'{s}'"),
            Tok::LBrace => "{",
            Tok::RBrace => "}",
            Tok::LParen => "(",
            Tok::RParen => ")",
            Tok::LBracket => "[",
            Tok::RBracket => "]",
            Tok::Comma => ",",
            Tok::Eq => "=",
            Tok::Plus => "+",
            Tok::Minus => "-",
            Tok::Star => "*",
            Tok::Slash => "/",
            Tok::Caret => "^",
            Tok::Semicolon => ";",
        };
        format!("`{text}`")
    }
}

/// A token with its place (1-based line and column), whether a line break separates it from the token before it
/// (comments between them count as white space), and whether it touches the token before it
/// (`f(x)` is a call, `a (b + c)` a product).
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Token {
    pub tok: Tok,
    pub pos: Pos,
    pub nl_before: bool,
    pub joined: bool,
}

/// The tokens of a text, the robot's name from a `Robotname` comment (with its line), and the
/// lexical errors.
pub(crate) struct Lexed {
    pub tokens: Vec<Token>,
    pub name: Option<String>,
    pub errors: Vec<ParError>,
}

pub(crate) fn lex(text: &str) -> Lexed {
    let chars: Vec<char> = text.chars().collect();
    let mut lexer = Lexer {
        chars: &chars,
        pos: 0,
        line: 1,
        line_start: 0,
        nl_pending: true,
        joined: false,
        out: Vec::new(),
        name: None,
        errors: Vec::new(),
    };
    lexer.run();
    Lexed { tokens: lexer.out, name: lexer.name, errors: lexer.errors }
}

struct Lexer<'a> {
    chars: &'a [char],
    pos: usize,
    line: usize,
    /// The index in `chars` of the first character of the current line.
    line_start: usize,
    nl_pending: bool,
    /// No white space or comment since the last token.
    joined: bool,
    out: Vec<Token>,
    name: Option<String>,
    errors: Vec<ParError>,
}

impl Lexer<'_> {
    fn peek(&self, offset: usize) -> Option<char> {
        self.chars.get(self.pos + offset).copied()
    }

    /// The place of the next character.
    fn here(&self) -> Pos {
        Pos { line: self.line, column: self.pos - self.line_start + 1 }
    }

    fn push(&mut self, tok: Tok, pos: Pos) {
        self.out.push(Token { tok, pos, nl_before: self.nl_pending, joined: self.joined });
        self.nl_pending = false;
        self.joined = true;
    }

    /// Consumes one character, counting lines (`\n`, `\r\n` and a lone `\r` end a line).
    fn bump(&mut self) -> char {
        let c = self.chars[self.pos];
        self.pos += 1;
        if c == '\n' || (c == '\r' && self.peek(0) != Some('\n')) {
            self.line += 1;
            self.line_start = self.pos;
            self.nl_pending = true;
        }
        c
    }

    fn run(&mut self) {
        while let Some(c) = self.peek(0) {
            let at = self.here();
            if c.is_whitespace() {
                self.bump();
                self.joined = false;
            } else if c == '(' && self.peek(1) == Some('*') {
                self.comment();
                self.joined = false;
            } else if c.is_ascii_digit() || (c == '.' && self.peek(1).is_some_and(|d| d.is_ascii_digit())) {
                let number = self.number(at);
                self.push(Tok::Number(number), at);
            } else if c.is_alphabetic() || c == '_' {
                let start = self.pos;
                while self.peek(0).is_some_and(|c| c.is_alphabetic() || c.is_ascii_digit() || c == '_') {
                    self.pos += 1;
                }
                let ident: String = self.chars[start..self.pos].iter().collect();
                self.push(Tok::Ident(ident), at);
            } else if c == '\'' || c == '"' {
                self.string(c);
            } else {
                self.bump();
                let tok = match c {
                    '{' => Tok::LBrace,
                    '}' => Tok::RBrace,
                    '(' => Tok::LParen,
                    ')' => Tok::RParen,
                    '[' => Tok::LBracket,
                    ']' => Tok::RBracket,
                    ',' => Tok::Comma,
                    '=' => Tok::Eq,
                    '+' => Tok::Plus,
                    '-' if self.peek(0) == Some('-') => {
                        // Mathematica's decrement, never a value: `--0.45` is refused (a `.symo`
                        // reads `--0.45` as 0.45; write `0.45` or `-(-0.45)`)
                        self.pos += 1;
                        self.error(
                            ParError::new(at, "`--` is not a value (Mathematica reads it as a decrement)")
                                .with_hint("write the value with one sign, `0.45` for `--0.45`, or `-(-0.45)`"),
                        );
                        Tok::Plus
                    }
                    '-' => Tok::Minus,
                    '/' => Tok::Slash,
                    '^' => Tok::Caret,
                    ';' => Tok::Semicolon,
                    '*' if self.peek(0) == Some('*') => {
                        self.pos += 1;
                        Tok::Caret
                    }
                    '*' => Tok::Star,
                    _ => {
                        self.error(
                            ParError::new(at, format!("unexpected character `{}`", c.escape_debug()))
                                .with_hint("values are numbers, symbols and `+ - * / ^`; comments are `(* … *)`"),
                        );
                        continue;
                    }
                };
                self.push(tok, at);
            }
        }
    }

    fn error(&mut self, error: ParError) {
        self.errors.push(error);
    }

    /// `(* … *)`, possibly nested and spanning lines.
    fn comment(&mut self) {
        let at = self.here();
        self.pos += 2;
        let start = self.pos;
        let mut depth = 1;
        while depth > 0 {
            match (self.peek(0), self.peek(1)) {
                (None, _) => {
                    self.error(
                        ParError::new(at, "unterminated comment: `(*` without `*)`")
                            .with_hint("close the comment with `*)`"),
                    );
                    return;
                }
                (Some('('), Some('*')) => {
                    self.pos += 2;
                    depth += 1;
                }
                (Some('*'), Some(')')) => {
                    self.pos += 2;
                    depth -= 1;
                }
                _ => {
                    self.bump();
                }
            }
        }
        if self.name.is_none() {
            let body: String = self.chars[start..self.pos - 2].iter().collect();
            self.name = robot_name(&body);
        }
    }

    /// Digits with an optional fraction and exponent (`e-3`, or Mathematica's `*^-3`). A number
    /// must end there: a second `.` (`0.1.5`) or a letter touching it (`0x10`, `1e` without
    /// exponent digits) is a malformed number, an error at `at` (the token is kept, whole, so that
    /// no follow-on error counts values wrong). The one letter allowed is Mathematica's `Pi`
    /// (`2Pi`, the product 2π).
    fn number(&mut self, at: Pos) -> String {
        let start = self.pos;
        while self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
            self.pos += 1;
        }
        if self.peek(0) == Some('.') {
            self.pos += 1;
            while self.peek(0).is_some_and(|c| c.is_ascii_digit()) {
                self.pos += 1;
            }
        }
        let mut text: String = self.chars[start..self.pos].iter().collect();
        // Mathematica precision and accuracy marks: 1.5`20, 1.5``20.
        if self.peek(0) == Some('`') {
            while self.peek(0).is_some_and(|c| c == '`' || c == '.' || c.is_ascii_digit()) {
                self.pos += 1;
            }
        }
        let exponent_at = |offset: usize| {
            let mut i = offset;
            if matches!(self.peek(i), Some('+' | '-')) {
                i += 1;
            }
            self.peek(i).is_some_and(|c| c.is_ascii_digit()).then_some(i)
        };
        let exponent = match (self.peek(0), self.peek(1)) {
            (Some('e' | 'E'), _) => exponent_at(1).map(|i| (1, i)),
            (Some('*'), Some('^')) => exponent_at(2).map(|i| (2, i)),
            _ => None,
        };
        if let Some((marker, digits)) = exponent {
            text.push('e');
            if self.peek(marker) == Some('-') {
                text.push('-');
            }
            self.pos += digits;
            while let Some(c) = self.peek(0).filter(|c| c.is_ascii_digit()) {
                text.push(c);
                self.pos += 1;
            }
        }
        let word = |c: char| c.is_alphanumeric() || c == '_';
        let pi_follows = ["Pi", "pi"]
            .iter()
            .any(|pi| pi.chars().enumerate().all(|(i, p)| self.peek(i) == Some(p)) && !self.peek(2).is_some_and(word));
        if self.peek(0).is_some_and(|c| c == '.' || (word(c) && !pi_follows)) {
            let tail = self.pos;
            while self.peek(0).is_some_and(|c| c == '.' || word(c)) {
                self.pos += 1;
            }
            let written: String = self.chars[start..self.pos].iter().collect();
            let rest: String = self.chars[tail..self.pos].iter().collect();
            let (why, hint) = if rest.starts_with('.') {
                ("a number has one decimal point", "separate two values with `,`".to_string())
            } else if rest.eq_ignore_ascii_case("e") {
                ("the exponent has no digits", format!("write the exponent, `{written}3`, or drop the `{rest}`"))
            } else {
                (
                    "a letter touches the number",
                    format!(
                        "a number is digits, `.`, and an exponent `e-3`; a product is written `{}*{rest}`",
                        &written[..written.len() - rest.len()]
                    ),
                )
            };
            self.error(ParError::new(at, format!("malformed number `{written}`: {why}")).with_hint(hint));
            return written;
        }
        text
    }

    /// `'…'` or `"…"` on one line.
    fn string(&mut self, quote: char) {
        let at = self.here();
        self.pos += 1;
        let start = self.pos;
        while let Some(c) = self.peek(0) {
            if c == quote {
                let text: String = self.chars[start..self.pos].iter().collect();
                self.pos += 1;
                self.push(Tok::Str(text), at);
                return;
            }
            if c == '\n' || c == '\r' {
                break;
            }
            self.pos += 1;
        }
        self.error(ParError::new(at, format!("unterminated string: `{quote}` without its closing `{quote}`")));
    }
}

/// The name in a comment's text `Robotname = 'name'` (quotes optional).
fn robot_name(comment: &str) -> Option<String> {
    let at = comment.as_bytes().windows(9).position(|w| w.eq_ignore_ascii_case(b"robotname"))?;
    let rest = comment[at + "robotname".len()..].trim_start();
    let rest = rest.strip_prefix('=')?.trim_start();
    let name = match rest.chars().next()? {
        q @ ('\'' | '"') => rest[1..].split(q).next()?,
        _ => rest.split(|c: char| c.is_whitespace() || c == '*').next()?,
    };
    let name = name.trim();
    (!name.is_empty()).then(|| name.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<Tok> {
        let lexed = lex(text);
        assert!(lexed.errors.is_empty(), "{:?}", lexed.errors);
        lexed.tokens.into_iter().map(|t| t.tok).collect()
    }

    #[test]
    fn numbers() {
        let num = |s: &str| Tok::Number(s.to_string());
        assert_eq!(
            kinds("1.5*^-3 2e4 .5 1. 3`20 2E+1"),
            vec![num("1.5e-3"), num("2e4"), num(".5"), num("1."), num("3"), num("2e1")]
        );
        assert_eq!(kinds("2Pi"), vec![num("2"), Tok::Ident("Pi".into())]);
        assert_eq!(kinds("x**2"), vec![Tok::Ident("x".into()), Tok::Caret, num("2")]);
    }

    #[test]
    fn comments_lines_and_names() {
        let lexed = lex("(* Robotname = 'RX-90' *)\r\nNL = (* (* nested *) *) 6\r\n  Ant");
        assert_eq!(lexed.name.as_deref(), Some("RX-90"));
        let lines: Vec<(usize, bool)> = lexed.tokens.iter().map(|t| (t.pos.line, t.nl_before)).collect();
        assert_eq!(lines, vec![(2, true), (2, false), (2, false), (3, true)]);
        assert_eq!(robot_name(" Robotname = SR400 "), Some("SR400".to_string()));
        assert_eq!(robot_name(" General parameters "), None);
    }

    #[test]
    fn errors() {
        let lexed = lex("NL = 6 @\n(* open");
        let at: Vec<(usize, usize)> = lexed.errors.iter().map(|e| (e.line, e.column)).collect();
        assert_eq!(at, [(1, 8), (2, 1)]);
    }

    /// A number ends at its last digit: what touches it is a malformed number, an error at the
    /// number's first character; `2Pi` (the product 2π) is the one letter allowed.
    #[test]
    fn malformed_numbers() {
        for (text, message) in [
            ("0.1.5", "malformed number `0.1.5`: a number has one decimal point"),
            ("1..", "malformed number `1..`"),
            ("0x10", "malformed number `0x10`: a letter touches the number"),
            ("1e", "malformed number `1e`: the exponent has no digits"),
            ("1E+", "malformed number `1E`: the exponent has no digits"),
            ("2e5x", "malformed number `2e5x`"),
            ("2Pix", "malformed number `2Pix`"),
            ("--0.45", "`--` is not a value"),
        ] {
            let lexed = lex(&format!("d = {text}"));
            assert_eq!(lexed.errors.len(), 1, "{text}: {:?}", lexed.errors);
            let e = &lexed.errors[0];
            assert!(e.message.contains(message) && (e.line, e.column) == (1, 5), "{text}: {e:?}");
        }
        let num = |s: &str| Tok::Number(s.to_string());
        assert_eq!(kinds("2pi 1.5e3"), vec![num("2"), Tok::Ident("pi".into()), num("1.5e3")]);
    }
}
