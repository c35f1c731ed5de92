use logos::Logos;
use std::fmt;

use crate::Span;

/// The reserved words of `.symo`: the keyword tokens below, as written. A name cannot be one
/// of them (the importer renames such symbols, rename refuses them).
pub const KEYWORDS: &[&str] = &[
    "use",
    "robot",
    "joint_type",
    "joint",
    "frame",
    "link",
    "loop",
    "cut",
    "between",
    "and",
    "closure",
    "on",
    "param",
    "gravity",
    "base",
    "wrench",
    "revolute",
    "prismatic",
    "fixed",
    "active",
    "passive",
    "elastic",
    "general",
    "massless",
    "mobile",
];

/// A token of the `.symo` language. Lexing never fails: unknown characters become
/// [`Token::Error`], and comments are kept as tokens so that the formatter can preserve them.
#[derive(Logos, Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[logos(skip r"[ \t\r\n\f]+")]
pub enum Token<'src> {
    #[token("use")]
    Use,
    #[token("robot")]
    Robot,
    #[token("joint_type")]
    JointType,
    #[token("joint")]
    Joint,
    #[token("frame")]
    Frame,
    #[token("link")]
    Link,
    #[token("loop")]
    Loop,
    #[token("cut")]
    Cut,
    #[token("between")]
    Between,
    #[token("and")]
    And,
    #[token("closure")]
    Closure,
    #[token("on")]
    On,
    #[token("param")]
    Param,
    #[token("gravity")]
    Gravity,
    #[token("base")]
    Base,
    #[token("wrench")]
    Wrench,
    #[token("revolute")]
    Revolute,
    #[token("prismatic")]
    Prismatic,
    #[token("fixed")]
    Fixed,
    #[token("active")]
    Active,
    #[token("passive")]
    Passive,
    #[token("elastic")]
    Elastic,
    #[token("general")]
    General,
    #[token("massless")]
    Massless,
    #[token("mobile")]
    Mobile,

    #[regex(r"[\p{XID_Start}_][\p{XID_Continue}&&[^\u{B7}]]*")]
    Ident(&'src str),
    #[regex(r"[0-9]+(\.[0-9]*)?([eE][+-]?[0-9]+)?")]
    #[regex(r"\.[0-9]+([eE][+-]?[0-9]+)?")]
    Number(&'src str),
    #[regex(r#""([^"\\\n]|\\.)*""#)]
    Str(&'src str),

    #[regex(r"///[^\n]*", allow_greedy = true)]
    DocComment(&'src str),
    #[regex(r"//[^\n]*", allow_greedy = true)]
    #[regex(r"/\*([^*]|\*+[^*/])*\*+/")]
    Comment(&'src str),

    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token(",")]
    Comma,
    #[token(";")]
    Semi,
    #[token("::")]
    ColonColon,
    #[token(":")]
    Colon,
    #[token(".")]
    Dot,
    #[token("=")]
    Eq,
    #[token("+")]
    Plus,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("·")]
    MidDot,
    #[token("/")]
    Slash,
    #[token("^")]
    Caret,
    #[token("²")]
    Squared,

    /// A character that starts no token (or an unterminated string or comment).
    Error(&'src str),
}

impl Token<'_> {
    /// Comments are trivia: the parser skips them, the formatter keeps them.
    pub fn is_trivia(&self) -> bool {
        matches!(self, Token::Comment(_) | Token::DocComment(_))
    }
}

impl fmt::Display for Token<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            Token::Use => "use",
            Token::Robot => "robot",
            Token::JointType => "joint_type",
            Token::Joint => "joint",
            Token::Frame => "frame",
            Token::Link => "link",
            Token::Loop => "loop",
            Token::Cut => "cut",
            Token::Between => "between",
            Token::And => "and",
            Token::Closure => "closure",
            Token::On => "on",
            Token::Param => "param",
            Token::Gravity => "gravity",
            Token::Base => "base",
            Token::Wrench => "wrench",
            Token::Revolute => "revolute",
            Token::Prismatic => "prismatic",
            Token::Fixed => "fixed",
            Token::Active => "active",
            Token::Passive => "passive",
            Token::Elastic => "elastic",
            Token::General => "general",
            Token::Massless => "massless",
            Token::Mobile => "mobile",
            Token::Ident(s) | Token::Number(s) | Token::Str(s) | Token::Error(s) => s,
            Token::DocComment(_) | Token::Comment(_) => "comment",
            Token::LBrace => "{",
            Token::RBrace => "}",
            Token::LBracket => "[",
            Token::RBracket => "]",
            Token::LParen => "(",
            Token::RParen => ")",
            Token::Comma => ",",
            Token::Semi => ";",
            Token::ColonColon => "::",
            Token::Colon => ":",
            Token::Dot => ".",
            Token::Eq => "=",
            Token::Plus => "+",
            Token::Minus => "-",
            Token::Star => "*",
            Token::MidDot => "·",
            Token::Slash => "/",
            Token::Caret => "^",
            Token::Squared => "²",
        };
        f.write_str(s)
    }
}

/// Splits a text into tokens with their byte spans. Never fails.
pub fn lex(text: &str) -> Vec<(Token<'_>, Span)> {
    let mut lexer = Token::lexer(text);
    let mut tokens = Vec::new();
    while let Some(result) = lexer.next() {
        let span = lexer.span();
        let token = result.unwrap_or(Token::Error(&text[span.clone()]));
        tokens.push((token, span));
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `KEYWORDS` is exactly the set of words that lex as keyword tokens.
    #[test]
    fn keywords_are_the_keyword_tokens() {
        for k in KEYWORDS {
            let tokens = lex(k);
            assert_eq!(tokens.len(), 1, "{k}");
            assert!(!matches!(tokens[0].0, Token::Ident(_)), "{k} lexes as an identifier");
            assert_eq!(tokens[0].0.to_string(), *k);
        }
        // every other alphabetic token is a keyword of the list
        let words = "use robot joint_type joint frame link loop cut between and closure on param gravity base wrench \
                     revolute prismatic fixed active passive elastic general massless mobile j1 alpha deg";
        for (t, span) in lex(words) {
            let text = &words[span];
            assert_eq!(matches!(t, Token::Ident(_)), !KEYWORDS.contains(&text), "{text}");
        }
    }

    #[test]
    fn lexes_keywords_numbers_units_and_comments() {
        let tokens: Vec<_> =
            lex("joint j2 revolute on j1 { alpha = 90 deg } // Stäubli\n@").into_iter().map(|(t, _)| t).collect();
        assert_eq!(
            tokens,
            vec![
                Token::Joint,
                Token::Ident("j2"),
                Token::Revolute,
                Token::On,
                Token::Ident("j1"),
                Token::LBrace,
                Token::Ident("alpha"),
                Token::Eq,
                Token::Number("90"),
                Token::Ident("deg"),
                Token::RBrace,
                Token::Comment("// Stäubli"),
                Token::Error("@"),
            ]
        );
    }

    #[test]
    fn the_middle_dot_is_a_unit_operator_not_a_name_character() {
        let tokens: Vec<_> = lex("2 kg·m²").into_iter().map(|(t, _)| t).collect();
        assert_eq!(
            tokens,
            vec![Token::Number("2"), Token::Ident("kg"), Token::MidDot, Token::Ident("m"), Token::Squared]
        );
    }

    #[test]
    fn doc_comments_are_distinct() {
        let tokens: Vec<_> = lex("/// doc\n// plain\n/* block */").into_iter().map(|(t, _)| t).collect();
        assert_eq!(
            tokens,
            vec![Token::DocComment("/// doc"), Token::Comment("// plain"), Token::Comment("/* block */")]
        );
    }
}
