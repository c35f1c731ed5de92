//! The parser: chumsky combinators over the logos token stream, with error recovery at the
//! levels of items, statements and fields, so that one mistake does not hide the next.

use chumsky::error::{EmptyErr, LabelError};
use chumsky::extra::ParserExtra;
use chumsky::input::{Input, MappedInput, ValueInput};
use chumsky::prelude::*;
use chumsky::util::MaybeRef;

use crate::Diagnostic;
use crate::ast::Spanned;
use crate::ast::*;
use crate::depth::limit_depth;
use crate::lexer::{Token, lex};

type Tok<'src> = Token<'src>;
type RichErr<'t, 'src> = extra::Err<Rich<'t, Tok<'src>, SimpleSpan>>;

/// What the grammar needs of its parser extra: an error type that takes labels. [`parse`] runs
/// the grammar with [`EmptyErr`] first, which builds no error values, and again with [`Rich`]
/// errors only when that finds an error. Errors never steer a chumsky parser (alternatives,
/// repetition and recovery depend on success or failure only), so both runs build the same
/// tree and the fast run has errors exactly when the rich run has.
trait Extra<'t, I: Input<'t>>: ParserExtra<'t, I, Error: LabelError<'t, I, &'static str>> + 't {}

impl<'t, I, X> Extra<'t, I> for extra::Err<X>
where
    I: Input<'t>,
    X: chumsky::error::Error<'t, I> + LabelError<'t, I, &'static str> + 't,
{
}

/// Units that may follow a numeric literal (see `docs/language.md`, "Units").
/// The unit names a numeric literal may carry (combined with `*`, `/`, `^`).
pub const UNIT_NAMES: &[&str] = &["m", "mm", "cm", "rad", "deg", "kg", "g", "s", "N"];

/// Parses a whole file. Never fails: returns the tree of everything that could be read and
/// the syntax errors found, in source order.
pub fn parse(text: &str) -> (File, Vec<Diagnostic>) {
    if text.len() > MAX_FILE_BYTES {
        return (File::default(), vec![too_large(text.len())]);
    }
    let mut diagnostics = Vec::new();
    let tokens: Vec<(Tok<'_>, SimpleSpan)> = lex(text)
        .into_iter()
        .filter_map(|(token, span)| match token {
            Token::Error(s) => {
                diagnostics.push(
                    Diagnostic::error("E0001", span.clone(), format!("unexpected character `{s}`"))
                        .with_hint("remove it; comments start with `//`"),
                );
                None
            }
            t if t.is_trivia() => None,
            t => Some((t, SimpleSpan::from(span))),
        })
        .collect();
    let tokens = limit_depth(tokens, &mut diagnostics);
    let eoi = SimpleSpan::from(text.len()..text.len());
    let input: MappedInput<'_, Tok<'_>, SimpleSpan, &[(Tok<'_>, SimpleSpan)]> = tokens.as_slice().split_token_span(eoi);
    let fast = file_parser::<_, extra::Err<EmptyErr>>().parse(input);
    let file = if fast.has_errors() {
        let (file, errors) = file_parser::<_, RichErr<'_, '_>>().parse(input).into_output_errors();
        diagnostics.extend(errors.into_iter().map(rich_to_diagnostic));
        file
    } else {
        fast.into_output()
    };
    // An error at the end of the file points just after the last token, on its line.
    let last_end = tokens.last().map_or(0, |(_, span)| span.end);
    for d in &mut diagnostics {
        if d.span.start >= text.len() {
            d.span = last_end..last_end;
        }
    }
    diagnostics.sort_by_key(|d| d.span.start);
    (file.unwrap_or_default(), diagnostics)
}

/// The largest file read, in bytes (see `docs/language.md`, "Limits"): a description of
/// thousands of robots is far below it, and the memory of checking a file grows with its size.
pub const MAX_FILE_BYTES: usize = 8 << 20;

fn too_large(len: usize) -> Diagnostic {
    Diagnostic::error(
        "E0005",
        0..0,
        format!("the file is {len} bytes, more than the limit of {MAX_FILE_BYTES} bytes (8 MiB): nothing was checked"),
    )
    .with_hint("split it into several files (a robot per file, shared joint types in a module read with `use`)")
}

fn rich_to_diagnostic(error: Rich<'_, Tok<'_>, SimpleSpan>) -> Diagnostic {
    let span = error.span().into_range();
    let found = match error.found() {
        Some(token) => format!("`{token}`"),
        None => "end of file".to_string(),
    };
    let mut expected: Vec<String> = error
        .expected()
        .filter_map(|e| match e {
            chumsky::error::RichPattern::Token(t) => Some(format!("`{}`", &**t)),
            chumsky::error::RichPattern::Label(l) => Some(l.to_string()),
            chumsky::error::RichPattern::EndOfInput => Some("end of file".to_string()),
            chumsky::error::RichPattern::SomethingElse => None,
            other => Some(other.to_string()),
        })
        .collect();
    expected.sort();
    expected.dedup();
    let message = if expected.is_empty() {
        format!("syntax error: unexpected {found}")
    } else {
        format!("syntax error: unexpected {found}, expected {}", expected.join(", "))
    };
    Diagnostic::error("E0002", span, message)
}

fn range(span: SimpleSpan) -> std::ops::Range<usize> {
    span.into_range()
}

fn name<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Name, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    select! { Token::Ident(s) => s }
        .map_with(|s: &str, e| Name { text: s.to_string(), span: range(e.span()) })
        .labelled("a name")
}

/// `j3`, `base`, `wrist.1`, `wrist.pitch`
fn name_ref<'t, 'src: 't, I, E>() -> impl Parser<'t, I, NameRef, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let head = select! { Token::Ident(s) => s.to_string(), Token::Base => "base".to_string() };
    let element = choice((
        just(Token::Dot).ignore_then(select! { Token::Ident(s) => s.to_string() }),
        just(Token::Dot).ignore_then(select! { Token::Number(s) => s.to_string() }),
        select! { Token::Number(s) if s.starts_with('.') && s[1..].bytes().all(|b| b.is_ascii_digit()) => s[1..].to_string() },
    ));
    head.then(element.or_not())
        .map_with(|(head, element), e| NameRef {
            text: match element {
                Some(el) => format!("{head}.{el}"),
                None => head,
            },
            span: range(e.span()),
        })
        .labelled("a joint, frame or link name")
}

/// The unit of a numeric literal: factors joined by `*`, `/`, each with an optional exponent
/// (`kg*m^2`, `m/s²`), normalised to that text.
///
/// Any other word directly after a number, where nothing else could follow it (not a field
/// `name =`, not a call `f(`), is read as a unit too, so that sema reports the unknown unit at
/// the word (E0202) instead of a syntax error further on: `0.4 meter`, `3 inch`, and `0.4 mm m`
/// (factors not joined by `*`, kept as `mm m`).
fn unit<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Unit, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let unit_name = select! { Token::Ident(s) if UNIT_NAMES.contains(&s) => s }.boxed();
    let word =
        select! { Token::Ident(s) => s }.then_ignore(choice((just(Token::Eq), just(Token::LParen))).not()).boxed();
    let exponent = choice((
        just(Token::Squared).to("2".to_string()),
        just(Token::Caret)
            .ignore_then(select! { Token::Number(s) if s.bytes().all(|b| b.is_ascii_digit()) => s.to_string() }),
    ));
    let factor = |name: Boxed<'t, 't, I, &'src str, E>| {
        name.then(exponent.clone().or_not()).map(|(u, exp)| match exp {
            Some(exp) => format!("{u}^{exp}"),
            None => u.to_string(),
        })
    };
    let op = choice((just(Token::Star).to('*'), just(Token::MidDot).to('*'), just(Token::Slash).to('/')));
    let next = choice((op.then(factor(unit_name.clone())), factor(word.clone()).map(|f| (' ', f))));
    factor(unit_name.or(word).boxed())
        .foldl(next.repeated(), |acc, (op, f)| format!("{acc}{op}{f}"))
        .map_with(|text, e| Unit { text, span: range(e.span()) })
}

fn expr<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Expr, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    recursive(|expr| {
        let number = select! { Token::Number(s) => s }
            .then(unit().or_not())
            .map(|(text, unit)| ExprKind::Number { text: text.to_string(), unit });

        let args = expr
            .clone()
            .separated_by(just(Token::Comma))
            .allow_trailing()
            .collect::<Vec<_>>()
            .delimited_by(just(Token::LParen), just(Token::RParen));
        // A name, then its arguments if it is a call: one alternative, so that a plain name is
        // read once.
        let call_or_ident = name().then(args.or_not()).map(|(f, args)| match args {
            Some(args) => ExprKind::Call(f, args),
            None => ExprKind::Ident(f.text),
        });
        let paren =
            expr.clone().delimited_by(just(Token::LParen), just(Token::RParen)).map(|e| ExprKind::Paren(Box::new(e)));

        let atom = choice((number, call_or_ident, paren))
            .map_with(|kind, e| Expr { kind, span: range(e.span()) })
            .labelled("an expression")
            .boxed();

        let unary = recursive(|unary| {
            let power =
                atom.clone().then(just(Token::Caret).ignore_then(unary.clone()).or_not()).map_with(|(base, exp), e| {
                    match exp {
                        Some(exp) => Expr {
                            kind: ExprKind::Binary(BinOp::Pow, Box::new(base), Box::new(exp)),
                            span: range(e.span()),
                        },
                        None => base,
                    }
                });
            choice((
                just(Token::Minus)
                    .ignore_then(unary.clone())
                    .map_with(|x, e| Expr { kind: ExprKind::Neg(Box::new(x)), span: range(e.span()) }),
                just(Token::Plus).ignore_then(unary),
                power,
            ))
        })
        .boxed();

        let product_op = choice((
            just(Token::Star).to(BinOp::Mul),
            just(Token::MidDot).to(BinOp::Mul),
            just(Token::Slash).to(BinOp::Div),
        ));
        let product = unary.clone().foldl_with(product_op.then(unary).repeated(), |a, (op, b), e| Expr {
            kind: ExprKind::Binary(op, Box::new(a), Box::new(b)),
            span: range(e.span()),
        });
        let sum_op = choice((just(Token::Plus).to(BinOp::Add), just(Token::Minus).to(BinOp::Sub)));
        product
            .clone()
            .foldl_with(sum_op.then(product).repeated(), |a, (op, b), e| Expr {
                kind: ExprKind::Binary(op, Box::new(a), Box::new(b)),
                span: range(e.span()),
            })
            .boxed()
    })
}

fn value<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Value, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    recursive(|value| {
        let vector = value
            .separated_by(just(Token::Comma))
            .allow_trailing()
            .collect::<Vec<_>>()
            .delimited_by(just(Token::LBracket), just(Token::RBracket))
            .map_with(|items, e| Value::Vector(items, range(e.span())));
        choice((vector, expr().map(Value::Expr))).labelled("a value")
    })
}

/// Skips one token, or a whole balanced `{ ... }` group, for error recovery. Inside braces
/// (`top_level` false) a brace that does not open a balanced group is never skipped, so that
/// the enclosing block keeps its closing brace; at the top level any token is (a stray `}`, or
/// the `{` of a block that is never closed).
fn skip_one<'t, 'src: 't, I, E>(top_level: bool) -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let group = recursive(|group| {
        just(Token::LBrace)
            .then(choice((group, none_of([Token::LBrace, Token::RBrace]).ignored())).repeated())
            .then(just(Token::RBrace))
            .ignored()
    });
    let single =
        if top_level { any().ignored().boxed() } else { none_of([Token::LBrace, Token::RBrace]).ignored().boxed() };
    choice((group, single))
}

/// Recovery: the tokens of a broken construct, up to where the next one may start, the closing
/// brace of the enclosing block, or the end of the file. The first token is always skipped, so
/// that recovery makes progress; `{ ... }` groups are skipped whole. The next construct may
/// start at the second token where `second` sees one (the lookahead that tells a keyword
/// misused as a name, `param link = 0.3 m`, from a statement), and further on where `later`
/// does. Used through `via_parser`, it replaces the construct by `None` and reports its error
/// once; unlike a retry, it keeps the next construct's own errors.
fn junk<'t, 'src: 't, I, E, A, B>(
    second: impl Parser<'t, I, A, E> + Clone,
    later: impl Parser<'t, I, B, E> + Clone,
    top_level: bool,
) -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    skip_one(top_level)
        .then(second.not().ignore_then(skip_one(top_level)).or_not())
        .then(later.not().ignore_then(skip_one(top_level)).repeated())
        .ignored()
}

fn block<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Block, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let field = name()
        .then_ignore(just(Token::Eq))
        .then(value())
        .map_with(|(name, value), e| Some(Field { name, value, span: range(e.span()) }))
        .labelled("a field `name = value`");
    // A block never holds a statement or item keyword: there, its `}` was forgotten.
    let outside = choice((stmt_keyword(), item_keyword()));
    let next_field = name().then(just(Token::Eq)).ignored();
    // A broken field is skipped up to the next `name =` (not to a `,`, which may be inside its
    // vector).
    let field =
        field.recover_with(via_parser(junk(next_field.clone(), choice((next_field, outside.clone())), false).to(None)));
    just(Token::LBrace)
        .ignore_then(
            outside
                .clone()
                .not()
                .ignore_then(field)
                .then_ignore(just(Token::Comma).or_not())
                .repeated()
                .collect::<Vec<_>>(),
        )
        .then_ignore(assumed(Token::RBrace, "`}`", outside))
        .map_with(|fields, e| Block { fields: fields.into_iter().flatten().collect(), span: range(e.span()) })
        .boxed()
}

fn joint_kind<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Spanned<JointKind>, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    choice((
        elementary_kind().map(JointKind::Elementary),
        select! { Token::Ident(s) => JointKind::Named(s.to_string()) },
    ))
    .map_with(|value, e| Spanned { value, span: range(e.span()) })
    .labelled("a joint type (`revolute`, `prismatic`, `fixed` or a declared joint type)")
}

fn elementary_kind<'t, 'src: 't, I, E>() -> impl Parser<'t, I, ElementaryKind, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    select! {
        Token::Revolute => ElementaryKind::Revolute,
        Token::Prismatic => ElementaryKind::Prismatic,
        Token::Fixed => ElementaryKind::Fixed,
    }
}

fn modifiers<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Vec<Spanned<Modifier>>, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    select! {
        Token::Active => Modifier::Active,
        Token::Passive => Modifier::Passive,
        Token::Elastic => Modifier::Elastic,
    }
    .map_with(|value, e| Spanned { value, span: range(e.span()) })
    .repeated()
    .collect()
}

/// `token`, or, where it was forgotten before what `before` sees, an error that names it at the
/// next token, and the parse goes on as if it were written: a forgotten `on` before the
/// antecedent (`joint j2 revolute j1`), a forgotten `}` before the next statement or item.
fn assumed<'t, 'src: 't, I, E, T>(
    token: Tok<'src>,
    label: &'static str,
    before: impl Parser<'t, I, T, E> + Clone,
) -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let missing = before.rewind().ignore_then(any().map_with(|t, e| (t, e.span())).rewind()).validate(
        move |(t, span), _, emitter| {
            emitter.emit(LabelError::<'t, I, &'static str>::expected_found([label], Some(MaybeRef::Val(t)), span));
        },
    );
    just(token).ignored().or(missing)
}

/// A forgotten `on`, before the antecedent.
fn on<'t, 'src: 't, I, E>() -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    assumed(Token::On, "`on`", select! { Token::Ident(_) => (), Token::Base => () })
}

/// The keywords of items.
fn item_keyword<'t, 'src: 't, I, E>() -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    select! { Token::Use => (), Token::JointType => (), Token::Robot => () }
}

/// The keywords of the statements that take no name: `gravity`, and `base` before `mobile` or
/// `{` (else it is an antecedent).
fn unnamed_stmt_keyword<'t, 'src: 't, I, E>() -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    choice((
        just(Token::Gravity).ignored(),
        just(Token::Base).then(select! { Token::Mobile => (), Token::LBrace => () }).ignored(),
    ))
}

/// The keyword of a statement.
fn stmt_keyword<'t, 'src: 't, I, E>() -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let named = select! {
        Token::Param => (), Token::Joint => (), Token::Frame => (), Token::Link => (), Token::Wrench => (), Token::Loop => (),
    };
    choice((named, unnamed_stmt_keyword()))
}

/// Where a statement starts right after the keyword of a broken one: a keyword with the name it
/// takes, not a keyword misused as that name (`param link = 0.3 m`).
fn stmt_start<'t, 'src: 't, I, E>() -> impl Parser<'t, I, (), E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    choice((
        select! { Token::Param => (), Token::Joint => (), Token::Frame => (), Token::Loop => () }
            .then(name())
            .ignored(),
        select! { Token::Link => (), Token::Wrench => () }.then(name_ref()).ignored(),
        unnamed_stmt_keyword(),
    ))
}

fn stmt<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Stmt, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let semi = just(Token::Semi).or_not();

    let param = just(Token::Param)
        .ignore_then(name())
        .then(just(Token::Eq).ignore_then(expr()).or_not())
        .then_ignore(semi)
        .map_with(|(name, value), e| Stmt::Param(ParamDecl { name, value, span: range(e.span()) }));

    let joint = just(Token::Joint)
        .ignore_then(name())
        .then(joint_kind())
        .then(modifiers())
        .then_ignore(on())
        .then(name_ref())
        .then(block().or_not())
        .then_ignore(semi)
        .map_with(|((((name, kind), modifiers), antecedent), block), e| {
            Stmt::Joint(JointDecl {
                is_frame: false,
                name,
                kind: Some(kind),
                modifiers,
                antecedent,
                block,
                span: range(e.span()),
            })
        });

    let frame = just(Token::Frame)
        .ignore_then(name())
        .then_ignore(on())
        .then(name_ref())
        .then(block().or_not())
        .then_ignore(semi)
        .map_with(|((name, antecedent), block), e| {
            Stmt::Joint(JointDecl {
                is_frame: true,
                name,
                kind: None,
                modifiers: Vec::new(),
                antecedent,
                block,
                span: range(e.span()),
            })
        });

    let link_body = choice((
        just(Token::General).map_with(|_, e| (LinkBody::General(range(e.span())), None)),
        just(Token::Massless).map_with(|_, e| (LinkBody::Massless(range(e.span())), None)),
        just(Token::Base)
            .map_with(|_, e| range(e.span()))
            .or_not()
            .then(block())
            .map(|(base, block)| (LinkBody::Block(block), base)),
    ));
    let link = just(Token::Link)
        .ignore_then(name_ref())
        .then(link_body)
        .then_ignore(semi)
        .map_with(|(target, (body, base)), e| Stmt::Link(LinkDecl { target, body, base, span: range(e.span()) }));

    let wrench = just(Token::Wrench)
        .ignore_then(name_ref())
        .then(block().or_not())
        .then_ignore(semi)
        .map_with(|(target, block), e| Stmt::Wrench(WrenchDecl { target, block, span: range(e.span()) }));

    let cut = just(Token::Cut)
        .ignore_then(name())
        .then(joint_kind())
        .then(modifiers())
        .then_ignore(just(Token::Between))
        .then(name_ref())
        .then_ignore(just(Token::And))
        .then(name_ref())
        .then(block().or_not())
        .then_ignore(semi)
        .map_with(|(((((name, kind), modifiers), from), to), block), e| CutDecl {
            name,
            kind,
            modifiers,
            from,
            to,
            block,
            span: range(e.span()),
        });
    let closure = just(Token::Closure).ignore_then(block()).then_ignore(semi);
    let loop_ = just(Token::Loop)
        .ignore_then(name())
        .then(cut.or_not().then(closure.or_not()).delimited_by(just(Token::LBrace), just(Token::RBrace)))
        .then_ignore(semi)
        .map_with(|(name, (cut, closure)), e| Stmt::Loop(LoopDecl { name, cut, closure, span: range(e.span()) }));

    let gravity = just(Token::Gravity)
        .ignore_then(value())
        .then_ignore(semi)
        .map_with(|value, e| Stmt::Gravity(GravityDecl { value, span: range(e.span()) }));

    let base = just(Token::Base)
        .ignore_then(choice((
            just(Token::Mobile).map_with(|_, e| (Some(range(e.span())), None)),
            block().map(|b| (None, Some(b))),
        )))
        .then_ignore(semi)
        .map_with(|(mobile, block), e| Stmt::Base(BaseDecl { mobile, block, span: range(e.span()) }));

    choice((param, joint, frame, link, wrench, loop_, gravity, base))
        .labelled("a statement (`param`, `joint`, `frame`, `link`, `wrench`, `loop`, `gravity`, `base`)")
        .boxed()
}

fn item<'t, 'src: 't, I, E>() -> impl Parser<'t, I, Item, E> + Clone
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    // A module path segment may be any word, keywords included (`std::joints`, `lib::loop`).
    let segment = any()
        .filter(|t: &Tok<'src>| match t {
            Token::Ident(_) => true,
            t => t.to_string().bytes().all(|b| b.is_ascii_lowercase() || b == b'_'),
        })
        .map_with(|t: Tok<'src>, e| Name { text: t.to_string(), span: range(e.span()) })
        .labelled("a module name");
    let imports = choice((
        just(Token::Star).map_with(|_, e| UseImports::Glob(range(e.span()))),
        name()
            .separated_by(just(Token::Comma))
            .allow_trailing()
            .at_least(1)
            .collect::<Vec<_>>()
            .delimited_by(just(Token::LBrace), just(Token::RBrace))
            .map(UseImports::Names),
    ));
    let use_ = just(Token::Use)
        .ignore_then(segment.separated_by(just(Token::ColonColon)).at_least(1).collect::<Vec<_>>())
        .then(just(Token::ColonColon).ignore_then(imports).or_not())
        .then_ignore(just(Token::Semi))
        .map_with(|(mut path, imports), e| {
            let imports = match imports {
                Some(imports) => imports,
                None => UseImports::Names(vec![path.pop().expect("at least one segment")]),
            };
            Item::Use(UseDecl { path, imports, span: range(e.span()) })
        });

    let element = elementary_kind()
        .map_with(|value, e| Spanned { value, span: range(e.span()) })
        .then(name().or_not())
        .then(block().or_not())
        .then_ignore(just(Token::Semi).or_not())
        .map_with(|((kind, name), block), e| Element { kind, name, block, span: range(e.span()) })
        .map(Some)
        .labelled("an elementary joint (`revolute`, `prismatic` or `fixed`)")
        .recover_with(via_parser(junk(elementary_kind(), elementary_kind(), false).to(None)));
    let joint_type = just(Token::JointType)
        .ignore_then(name())
        .then(element.repeated().collect::<Vec<_>>().delimited_by(just(Token::LBrace), just(Token::RBrace)))
        .map_with(|(name, elements), e| {
            let elements = elements.into_iter().flatten().collect();
            Item::JointType(JointTypeDecl { name, elements, span: range(e.span()) })
        });

    let stmt = stmt()
        .map(Some)
        .recover_with(via_parser(junk(stmt_start(), choice((stmt_keyword(), item_keyword())), false).to(None)));
    // A robot never holds an item keyword: there, its `}` was forgotten.
    let stmts = item_keyword().not().ignore_then(stmt).repeated().collect::<Vec<_>>();
    let robot = just(Token::Robot)
        .ignore_then(name())
        .then(just(Token::LBrace).ignore_then(stmts).then_ignore(assumed(Token::RBrace, "`}`", item_keyword())))
        .map_with(|(name, stmts), e| {
            Item::Robot(Robot { name, stmts: stmts.into_iter().flatten().collect(), span: range(e.span()) })
        });

    choice((use_, joint_type, robot)).labelled("an item (`use`, `joint_type` or `robot`)").boxed()
}

fn file_parser<'t, 'src: 't, I, E>() -> impl Parser<'t, I, File, E>
where
    I: ValueInput<'t, Token = Tok<'src>, Span = SimpleSpan>,
    E: Extra<'t, I>,
{
    let item_start = choice((
        just(Token::Use).ignored(),
        select! { Token::JointType => (), Token::Robot => () }.then(name()).ignored(),
    ));
    item()
        .map(Some)
        .recover_with(via_parser(junk(item_start.clone(), item_start, true).to(None)))
        .repeated()
        .collect::<Vec<_>>()
        .map(|items| File { items: items.into_iter().flatten().collect() })
        .then_ignore(end())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_a_serial_robot() {
        let (file, errors) = parse(
            "use std::joints::spherical;\nrobot RX90 {\n  param D3 = 0.45 m\n  joint j1 revolute on base\n  joint j2 revolute on j1 { alpha = 90 deg }\n  joint j4 revolute on j3 { alpha = -pi/2, r = RL4 }\n  link j2 { M = 5 kg, XX = 0.1 kg*m^2 }\n}\n",
        );
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(file.items.len(), 2);
        let Item::Robot(robot) = &file.items[1] else { panic!() };
        assert_eq!(robot.stmts.len(), 5);
        let Stmt::Link(link) = &robot.stmts[4] else { panic!() };
        let LinkBody::Block(block) = &link.body else { panic!() };
        let Value::Expr(Expr { kind: ExprKind::Number { unit: Some(unit), .. }, .. }) = &block.fields[1].value else {
            panic!()
        };
        assert_eq!(unit.text, "kg*m^2");
    }

    #[test]
    fn reports_several_errors_and_keeps_going() {
        let (file, errors) = parse(
            "robot A {\n  joint j1 revolute base\n  joint j2 revolute on j1 { alpha = }\n  joint j3 revolute on j2\n}\nrobot B { joint k1 prismatic on base }\n",
        );
        assert_eq!(errors.len(), 2, "{errors:?}");
        assert_eq!(file.items.len(), 2);
        let Item::Robot(a) = &file.items[0] else { panic!() };
        // The joint without `on` is kept, and so is the one whose field is broken.
        assert_eq!(a.stmts.len(), 3, "{:?}", a.stmts);
    }

    #[test]
    fn element_references() {
        let (file, errors) = parse("robot A { joint j1 revolute on wrist.1 joint j2 revolute on wrist.pitch }");
        assert!(errors.is_empty(), "{errors:?}");
        let Item::Robot(a) = &file.items[0] else { panic!() };
        let Stmt::Joint(j) = &a.stmts[0] else { panic!() };
        assert_eq!(j.antecedent.text, "wrist.1");
        let Stmt::Joint(j) = &a.stmts[1] else { panic!() };
        assert_eq!(j.antecedent.text, "wrist.pitch");
    }
}
