//! Value expressions: parsed from Mathematica (SYMORO+) or sympy (OpenSYMORO) text, printed in the
//! canonical `.symo` syntax or back in Mathematica.
//!
//! The parser accepts `Pi`/`pi`, `+ - * / ^` and `**`, Mathematica's implicit products (`2 Pi`),
//! calls `Sin[x]` and `sin(x)`, and parentheses. The tree keeps no parentheses: the printers
//! insert exactly those the tree needs, so that printing is a normal form (parsing a printed
//! expression and printing it again gives the same text).

use crate::ParError;
use crate::lexer::{Tok, Token, lex};
use crate::robot::Pos;

/// An expression tree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum Expr {
    /// A numeric literal as written (always unsigned).
    Num(String),
    /// A symbol; `pi` is π.
    Sym(String),
    Neg(Box<Expr>),
    Bin(Op, Box<Expr>, Box<Expr>),
    /// A function call, with the canonical (sympy) name: `sin`, `atan2`, …
    Call(String, Vec<Expr>),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Op {
    Add,
    Sub,
    Mul,
    Div,
    Pow,
}

/// Canonical function names and their Mathematica names (`atan2(y, x)` is `ArcTan[x, y]`).
const FUNCTIONS: &[(&str, &str)] = &[
    ("sin", "Sin"),
    ("cos", "Cos"),
    ("tan", "Tan"),
    ("cot", "Cot"),
    ("sqrt", "Sqrt"),
    ("exp", "Exp"),
    ("log", "Log"),
    ("abs", "Abs"),
    ("sign", "Sign"),
    ("asin", "ArcSin"),
    ("acos", "ArcCos"),
    ("atan", "ArcTan"),
    ("sinh", "Sinh"),
    ("cosh", "Cosh"),
    ("tanh", "Tanh"),
];

/// Deeper nesting is refused (it is never meant, and it would exhaust the stack).
const MAX_DEPTH: usize = 64;

/// How to print an expression.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Style {
    /// The `.symo` syntax: `pi`, `sin(x)`, `1.5e-3`.
    Symo,
    /// Mathematica, as SYMORO+ reads it: `Pi`, `Sin[x]`, `1.5*^-3`.
    Mathematica,
}

impl Expr {
    fn precedence(&self) -> u8 {
        match self {
            Expr::Num(_) | Expr::Sym(_) | Expr::Call(..) => 5,
            Expr::Bin(Op::Pow, ..) => 4,
            Expr::Neg(_) => 3,
            Expr::Bin(Op::Mul | Op::Div, ..) => 2,
            Expr::Bin(Op::Add | Op::Sub, ..) => 1,
        }
    }

    /// The expression printed in `style`, with symbols renamed by `rename` (`None`: unchanged).
    pub(crate) fn print(&self, style: Style, rename: &dyn Fn(&str) -> Option<String>) -> String {
        let mut out = String::new();
        self.write(&mut out, style, rename);
        out
    }

    /// The canonical text of the expression (the `.symo` syntax, no renaming).
    pub(crate) fn canonical(&self) -> String {
        self.print(Style::Symo, &|_| None)
    }

    fn write(&self, out: &mut String, style: Style, rename: &dyn Fn(&str) -> Option<String>) {
        let operand = |out: &mut String, e: &Expr, min: u8| {
            if e.precedence() < min {
                out.push('(');
                e.write(out, style, rename);
                out.push(')');
            } else {
                e.write(out, style, rename);
            }
        };
        match self {
            Expr::Num(text) => match (style, text.split_once('e')) {
                (Style::Mathematica, Some((mantissa, exponent))) => {
                    out.push_str(mantissa);
                    out.push_str("*^");
                    out.push_str(exponent);
                }
                _ => out.push_str(text),
            },
            Expr::Sym(name) if name == "pi" => out.push_str(if style == Style::Mathematica { "Pi" } else { "pi" }),
            Expr::Sym(name) => match rename(name) {
                Some(new) => out.push_str(&new),
                None => out.push_str(name),
            },
            Expr::Neg(x) => {
                out.push('-');
                // `--x` would be Mathematica's decrement: write `-(-x)`.
                operand(out, x, if matches!(**x, Expr::Neg(_)) { 4 } else { 3 });
            }
            Expr::Bin(op, l, r) => {
                let (symbol, left_min, right_min) = match op {
                    Op::Add => (" + ", 1, 2),
                    Op::Sub => (" - ", 1, 2),
                    Op::Mul => ("*", 2, 3),
                    Op::Div => ("/", 2, 3),
                    Op::Pow => ("^", 5, 3),
                };
                operand(out, l, left_min);
                out.push_str(symbol);
                operand(out, r, right_min);
            }
            Expr::Call(name, args) => {
                let (name, args, open, close) = match style {
                    Style::Symo => (name.clone(), args.iter().collect::<Vec<_>>(), '(', ')'),
                    Style::Mathematica => {
                        let mut args: Vec<&Expr> = args.iter().collect();
                        let name = if name == "atan2" {
                            args.reverse();
                            "ArcTan".to_string()
                        } else {
                            FUNCTIONS.iter().find(|(c, _)| c == name).map_or(name.clone(), |(_, m)| m.to_string())
                        };
                        (name, args, '[', ']')
                    }
                };
                out.push_str(&name);
                out.push(open);
                for (i, arg) in args.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    arg.write(out, style, rename);
                }
                out.push(close);
            }
        }
    }

    /// The symbols of the expression (not `pi`, not function names), in order, with repeats.
    pub(crate) fn symbols<'a>(&'a self, out: &mut Vec<&'a str>) {
        match self {
            Expr::Num(_) => {}
            Expr::Sym(name) if name == "pi" => {}
            Expr::Sym(name) => out.push(name),
            Expr::Neg(x) => x.symbols(out),
            Expr::Bin(_, l, r) => {
                l.symbols(out);
                r.symbols(out);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.symbols(out)),
        }
    }

    /// The value of a numeric literal, possibly negated.
    pub(crate) fn number(&self) -> Option<f64> {
        match self {
            Expr::Num(text) => text.parse().ok(),
            Expr::Neg(x) => x.number().map(|v| -v),
            _ => None,
        }
    }

    /// A numeric literal with its signs folded (`- -0.45` is `0.45`): its text and whether it
    /// is negated. The form a unit can follow in `.symo` (`0.45 m`, never `-(-0.45) m`).
    pub(crate) fn signed_literal(&self) -> Option<(bool, &str)> {
        match self {
            Expr::Num(text) => Some((false, text)),
            Expr::Neg(x) => x.signed_literal().map(|(negative, text)| (!negative, text)),
            _ => None,
        }
    }

    pub(crate) fn is_zero(&self) -> bool {
        self.number() == Some(0.0)
    }
}

/// Parses a value string (canonical or Mathematica) alone.
pub(crate) fn parse_value(text: &str) -> Result<Expr, ParError> {
    let lexed = lex(text);
    if let Some(error) = lexed.errors.into_iter().next() {
        return Err(error);
    }
    let mut parser = Parser::new(&lexed.tokens);
    let expr = parser.expr()?;
    match parser.peek() {
        None => Ok(expr),
        Some(t) => Err(ParError::new(t.pos, format!("unexpected {} after the value", t.tok.describe()))),
    }
}

/// A recursive-descent parser over a token slice.
pub(crate) struct Parser<'t> {
    tokens: &'t [Token],
    pos: usize,
    depth: usize,
    /// Open `(` and `[`: inside them a line break is white space, outside it ends the value.
    nesting: usize,
}

impl<'t> Parser<'t> {
    pub(crate) fn new(tokens: &'t [Token]) -> Parser<'t> {
        Parser { tokens, pos: 0, depth: 0, nesting: 0 }
    }

    pub(crate) fn peek(&self) -> Option<&'t Token> {
        self.tokens.get(self.pos)
    }

    pub(crate) fn at(&self, tok: &Tok) -> bool {
        self.peek().is_some_and(|t| &t.tok == tok)
    }

    pub(crate) fn bump(&mut self) -> Option<&'t Token> {
        let token = self.tokens.get(self.pos);
        self.pos += usize::from(token.is_some());
        token
    }

    /// The place of the next token, or of the last one at the end.
    pub(crate) fn here(&self) -> Pos {
        self.peek().or(self.tokens.last()).map_or(Pos::START, |t| t.pos)
    }

    fn unexpected(&self, what: &str) -> ParError {
        match self.peek() {
            Some(t) => ParError::new(t.pos, format!("expected {what}, found {}", t.tok.describe())),
            None => ParError::new(self.here(), format!("expected {what}, found the end of the value")),
        }
    }

    fn enter(&mut self) -> Result<(), ParError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(ParError::new(self.here(), "expression nested too deeply"));
        }
        Ok(())
    }

    /// `product (('+' | '-') product)*`. A `+` or `-` that starts a line (outside parentheses)
    /// starts the next value of the list: a line break between two values separates them.
    pub(crate) fn expr(&mut self) -> Result<Expr, ParError> {
        let mut left = self.product()?;
        loop {
            let op = match self.peek() {
                Some(Token { nl_before: true, .. }) if self.nesting == 0 => return Ok(left),
                Some(Token { tok: Tok::Plus, .. }) => Op::Add,
                Some(Token { tok: Tok::Minus, .. }) => Op::Sub,
                _ => return Ok(left),
            };
            self.bump();
            let right = self.product()?;
            left = Expr::Bin(op, Box::new(left), Box::new(right));
        }
    }

    /// `unary (('*' | '/') unary | power)*`: juxtaposition on one line is a product (`2 Pi`,
    /// `a (b + c)`) when the right factor is a symbol or parenthesised: two numbers side by side
    /// (`0.45 0.1`) are two values missing their `,`, never a product.
    fn product(&mut self) -> Result<Expr, ParError> {
        let mut left = self.unary()?;
        loop {
            let right = match self.peek() {
                Some(Token { tok: Tok::Star, .. }) => {
                    self.bump();
                    (Op::Mul, self.unary()?)
                }
                Some(Token { tok: Tok::Slash, .. }) => {
                    self.bump();
                    (Op::Div, self.unary()?)
                }
                Some(Token { tok: Tok::Ident(_) | Tok::LParen, nl_before: false, .. }) => (Op::Mul, self.power()?),
                _ => return Ok(left),
            };
            left = Expr::Bin(right.0, Box::new(left), Box::new(right.1));
        }
    }

    /// `'-' unary | '+' unary | power`
    fn unary(&mut self) -> Result<Expr, ParError> {
        self.enter()?;
        let result = match self.peek().map(|t| &t.tok) {
            Some(Tok::Minus) => {
                self.bump();
                self.unary().map(|x| Expr::Neg(Box::new(x)))
            }
            Some(Tok::Plus) => {
                self.bump();
                self.unary()
            }
            _ => self.power(),
        };
        self.depth -= 1;
        result
    }

    /// `atom ('^' unary)?`
    fn power(&mut self) -> Result<Expr, ParError> {
        let base = self.atom()?;
        if self.at(&Tok::Caret) {
            self.bump();
            let exponent = self.unary()?;
            return Ok(Expr::Bin(Op::Pow, Box::new(base), Box::new(exponent)));
        }
        Ok(base)
    }

    /// A number, a symbol, a call `f[x]` / `f(x)`, or `( expr )`.
    fn atom(&mut self) -> Result<Expr, ParError> {
        self.enter()?;
        let result = self.atom_inner();
        self.depth -= 1;
        result
    }

    fn atom_inner(&mut self) -> Result<Expr, ParError> {
        let Some(token) = self.peek() else { return Err(self.unexpected("a value")) };
        match &token.tok {
            Tok::Number(text) => {
                self.bump();
                Ok(Expr::Num(text.clone()))
            }
            Tok::Ident(name) => {
                self.bump();
                let call = match self.peek() {
                    Some(Token { tok: Tok::LBracket, .. }) => Some(Tok::RBracket),
                    Some(Token { tok: Tok::LParen, joined: true, .. }) => Some(Tok::RParen),
                    _ => None,
                };
                match call {
                    Some(close) => {
                        self.bump();
                        let args = self.arguments(&close)?;
                        Ok(call_expr(name, args))
                    }
                    None if name == "Pi" || name == "pi" => Ok(Expr::Sym("pi".to_string())),
                    None => Ok(Expr::Sym(name.clone())),
                }
            }
            Tok::LParen => {
                self.bump();
                self.nesting += 1;
                let inner = self.expr()?;
                self.nesting -= 1;
                if !self.at(&Tok::RParen) {
                    return Err(self.unexpected("`)`"));
                }
                self.bump();
                Ok(inner)
            }
            _ => Err(self.unexpected("a value")),
        }
    }

    fn arguments(&mut self, close: &Tok) -> Result<Vec<Expr>, ParError> {
        self.nesting += 1;
        let args = self.arguments_inner(close);
        self.nesting -= 1;
        args
    }

    fn arguments_inner(&mut self, close: &Tok) -> Result<Vec<Expr>, ParError> {
        let mut args = Vec::new();
        if self.at(close) {
            self.bump();
            return Ok(args);
        }
        loop {
            args.push(self.expr()?);
            if self.at(&Tok::Comma) {
                self.bump();
            } else if self.at(close) {
                self.bump();
                return Ok(args);
            } else {
                return Err(self.unexpected(&format!("`,` or {}", close.describe())));
            }
        }
    }
}

/// A call with its canonical name: Mathematica's names are mapped (`ArcTan[x, y]` is
/// `atan2(y, x)`), others are kept.
fn call_expr(name: &str, mut args: Vec<Expr>) -> Expr {
    if name == "ArcTan" && args.len() == 2 {
        args.reverse();
        return Expr::Call("atan2".to_string(), args);
    }
    let canonical = FUNCTIONS.iter().find(|(_, m)| *m == name).map_or(name, |(c, _)| *c);
    Expr::Call(canonical.to_string(), args)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn canon(text: &str) -> String {
        parse_value(text).unwrap().canonical()
    }

    fn mathematica(text: &str) -> String {
        parse_value(text).unwrap().print(Style::Mathematica, &|_| None)
    }

    #[test]
    fn normal_forms() {
        for (input, expected) in [
            ("-Pi/2", "-pi/2"),
            ("- Pi /2", "-pi/2"),
            ("th2-Pi/2", "th2 - pi/2"),
            ("2 Pi", "2*pi"),
            ("2Pi", "2*pi"),
            ("(a+b)*c", "(a + b)*c"),
            ("a-(b-c)", "a - (b - c)"),
            ("a-(b+c)", "a - (b + c)"),
            ("(a-b)-c", "a - b - c"),
            ("a/(b*c)", "a/(b*c)"),
            ("-(a*b)", "-(a*b)"),
            ("-a*b", "-a*b"),
            ("-x^2", "-x^2"),
            ("(-x)^2", "(-x)^2"),
            ("a^b^c", "a^b^c"),
            ("(a^b)^c", "(a^b)^c"),
            ("2^-3", "2^-3"),
            ("x**2", "x^2"),
            ("- -a", "-(-a)"),
            ("+a", "a"),
            ("Sin[t1] + Sqrt[2]", "sin(t1) + sqrt(2)"),
            ("ArcTan[x, y]", "atan2(y, x)"),
            ("atan2(a,b)", "atan2(a, b)"),
            ("a (b + c)", "a*(b + c)"),
            ("1.5*^-3", "1.5e-3"),
            ("((0.45))", "0.45"),
        ] {
            let once = canon(input);
            assert_eq!(once, expected, "{input}");
            assert_eq!(canon(&once), once, "not a normal form: {once}");
            assert_eq!(canon(&mathematica(input)), once, "Mathematica round trip of {input}");
        }
    }

    #[test]
    fn mathematica_output() {
        assert_eq!(mathematica("-pi/2"), "-Pi/2");
        assert_eq!(mathematica("atan2(y, x) + sin(t)"), "ArcTan[x, y] + Sin[t]");
        assert_eq!(mathematica("1.5e-3"), "1.5*^-3");
        assert_eq!(mathematica("a - -b"), "a - -b");
    }

    /// Implicit products never bridge two numbers, and a line break ends a value before a `+` or
    /// `-` (a list's next value), but not inside parentheses or brackets.
    #[test]
    fn juxtaposition_and_line_breaks() {
        assert_eq!(parse_value("0.45 0.1").unwrap_err().message, "unexpected `0.1` after the value");
        assert_eq!(parse_value("a 2").unwrap_err().message, "unexpected `2` after the value");
        assert!(parse_value("0.45\n- 0.1").unwrap_err().message.contains("unexpected `-`"));
        assert_eq!(canon("(0.45\n- 0.1)"), "0.45 - 0.1");
        assert_eq!(canon("Sin[a\n+ b]"), "sin(a + b)");
        assert_eq!(canon("a +\nb"), "a + b");
        assert_eq!(canon("a\n*b"), "a*b");
    }

    #[test]
    fn errors_and_depth() {
        assert!(parse_value("a + * b").is_err());
        assert!(parse_value("(a").is_err());
        assert!(parse_value("sin[a").is_err());
        let deep = format!("{}1{}", "(".repeat(500), ")".repeat(500));
        assert!(parse_value(&deep).unwrap_err().message.contains("too deeply"));
        let minus = "- ".repeat(500) + "1";
        assert!(parse_value(&minus).is_err());
    }

    #[test]
    fn numbers_and_symbols() {
        assert!(parse_value("-0.0").unwrap().is_zero());
        assert!(!parse_value("0*x").unwrap().is_zero());
        assert_eq!(parse_value("- -0.45").unwrap().signed_literal(), Some((false, "0.45")));
        assert_eq!(parse_value("-(-(-2))").unwrap().signed_literal(), Some((true, "2")));
        assert_eq!(parse_value("-a").unwrap().signed_literal(), None);
        let e = parse_value("d3 + 2*RL4 - pi*d3").unwrap();
        let mut syms = Vec::new();
        e.symbols(&mut syms);
        assert_eq!(syms, ["d3", "RL4", "d3"]);
    }
}
