//! Completion: context-aware, from the tokens before the cursor (the text may be broken while
//! typing, so the syntax tree is not trusted for the context).
//!
//! The contexts: item level (keywords, a robot snippet), a robot's statement start (statement
//! keywords, snippets), a joint's kind, a joint or link name (`on`, `link`, `wrench`,
//! `between`, `and`), the fields of a block, an expression (params, functions), a unit after a
//! number, and the paths and names of a `use`.

use std::ops::Range;
use std::path::Path;

use robotc_db::{Db, ModuleEntry, SourceFile, queries};
use robotc_syntax::{Token, lex};

use crate::index::module_file;
use crate::{Analysis, Cancellable};

/// What a completion item is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CompletionKind {
    Keyword,
    Field,
    Robot,
    Joint,
    Param,
    JointType,
    Unit,
    Module,
    Snippet,
}

/// One completion item.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompletionItem {
    pub label: String,
    pub kind: CompletionKind,
    pub detail: Option<String>,
    pub documentation: Option<String>,
    /// The text inserted (the label when `None`); a snippet (`$1`, `${2:name}`) when
    /// `is_snippet`.
    pub insert_text: Option<String>,
    pub is_snippet: bool,
    /// The range the item replaces (the word being typed), `None` for an insertion at the
    /// cursor.
    pub replace: Option<Range<usize>>,
}

/// The geometric fields with their meaning, described as in `docs/language.md`. The names are
/// `robotc_sema::fields`'s (a test checks every list of this file against the compiler's).
pub(crate) const GEOMETRIC_FIELDS: [(&str, &str); 6] = [
    ("gamma", "γ(j) — angle between x(i) and u(j) about z(i) (angle)"),
    ("b", "b(j) — distance between x(i) and u(j) along z(i) (length)"),
    ("alpha", "α(j) — twist angle between z(i) and z(j) about u(j) (angle)"),
    ("d", "d(j) — distance between z(i) and z(j) along u(j) (length)"),
    ("theta", "θ(j) — angle between u(j) and x(j) about z(j) (angle; the variable of a revolute joint)"),
    ("r", "r(j) — distance between u(j) and x(j) along z(j) (length; the variable of a prismatic joint)"),
];

/// The other fields of a joint block (`robotc_sema::fields::JOINT_EXTRA_FIELDS`).
const JOINT_EXTRA_FIELDS: [(&str, &str); 5] = [
    ("var", "the joint variable's name (default t<j> revolute, r<j> prismatic)"),
    ("qp", "the name of the joint velocity q̇j (default QP<j>)"),
    ("qdp", "the name of the joint acceleration q̈j (default QDP<j>)"),
    ("k", "stiffness Kj of an elastic joint (default symbol K<j>)"),
    ("vars", "[a, b, …]: the variables of a composite joint's elements"),
];

/// The limit fields of a revolute or prismatic joint (`robotc_sema::fields::LIMIT_FIELDS`).
const LIMIT_FIELDS: [(&str, &str); 4] = [
    ("lower", "the lower position limit of qj (angle, or length for a prismatic joint)"),
    ("upper", "the upper position limit of qj (angle, or length for a prismatic joint)"),
    ("velocity", "the velocity limit: the largest |q̇j| (rad/s, or m/s for a prismatic joint)"),
    ("effort", "the effort limit: the largest |Γj| (N*m, or N for a prismatic joint)"),
];

/// The link fields (`robotc_sema::fields::LINK_FIELDS` and `MASS_FORM_FIELDS`).
const LINK_FIELDS: [(&str, &str); 17] = [
    ("XX", "inertia XXj about the origin of frame j, in frame j (kg·m²)"),
    ("XY", "inertia XYj about the origin of frame j, in frame j (kg·m²)"),
    ("XZ", "inertia XZj about the origin of frame j, in frame j (kg·m²)"),
    ("YY", "inertia YYj about the origin of frame j, in frame j (kg·m²)"),
    ("YZ", "inertia YZj about the origin of frame j, in frame j (kg·m²)"),
    ("ZZ", "inertia ZZj about the origin of frame j, in frame j (kg·m²)"),
    ("MX", "first moment MXj (kg·m)"),
    ("MY", "first moment MYj (kg·m)"),
    ("MZ", "first moment MZj (kg·m)"),
    ("M", "mass Mj (kg)"),
    ("IA", "rotor inertia IAj of the actuator"),
    ("FV", "viscous friction FVj"),
    ("FS", "Coulomb friction FSj"),
    ("GR", "transmission ratio GRj: motor speed / joint speed (default 1; the `loads` model)"),
    ("mass", "mass form: the mass (kg)"),
    ("com", "mass form: [cx, cy, cz], the centre of mass in frame j (m)"),
    ("inertia_com", "mass form: [XX, XY, XZ, YY, YZ, ZZ] about the centre of mass (kg·m²)"),
];

/// The wrench components (`robotc_sema::fields::WRENCH_FIELDS`).
const WRENCH_FIELDS: [(&str, &str); 6] = [
    ("FX", "force along x exerted on the environment (N)"),
    ("FY", "force along y exerted on the environment (N)"),
    ("FZ", "force along z exerted on the environment (N)"),
    ("CX", "torque about x exerted on the environment (N·m)"),
    ("CY", "torque about y exerted on the environment (N·m)"),
    ("CZ", "torque about z exerted on the environment (N·m)"),
];

/// The base fields (`robotc_sema::fields::BASE_FIELDS`).
const BASE_FIELDS: [(&str, &str); 5] = [
    ("Z", "fT0, the placement of the base: 3×4 or 4×4 rows (default identity)"),
    ("W", "[wx, wy, wz], angular velocity of the base (default 0)"),
    ("WP", "[.., .., ..], angular acceleration of the base (default 0)"),
    ("V", "[vx, vy, vz], linear velocity of the base (default 0)"),
    ("VP", "[.., .., ..], linear acceleration of the base (default 0)"),
];

/// The functions of expressions (`robotc_ir::Func::from_name`).
const FUNCTIONS: [(&str, &str); 4] = [
    ("sin", "sine (argument in radians)"),
    ("cos", "cosine (argument in radians)"),
    ("tan", "tangent (argument in radians)"),
    ("sqrt", "square root"),
];

/// The units (`robotc_syntax::UNIT_NAMES`), then common compounds.
pub(crate) const UNITS: [(&str, &str); 13] = [
    ("m", "metre (length)"),
    ("mm", "millimetre (length)"),
    ("cm", "centimetre (length)"),
    ("rad", "radian (angle)"),
    ("deg", "degree (angle, π/180 rad)"),
    ("kg", "kilogram (mass)"),
    ("g", "gram (mass)"),
    ("s", "second (time)"),
    ("N", "newton (force)"),
    ("kg*m^2", "inertia"),
    ("kg*m", "first moment"),
    ("m/s^2", "acceleration"),
    ("N*m", "torque"),
];

const STATEMENT_KEYWORDS: [(&str, &str); 8] = [
    ("joint", "joint NAME KIND MODIFIER* on ANTECEDENT { FIELDS }"),
    ("frame", "frame NAME on ANTECEDENT { FIELDS }: a fixed, massless frame"),
    ("link", "link NAME general | massless | { FIELDS }: dynamic parameters"),
    ("wrench", "wrench NAME { FX FY FZ CX CY CZ }: external forces"),
    ("loop", "loop NAME { cut … closure { … } }: a closed loop"),
    ("param", "param NAME = VALUE: a parameter"),
    ("gravity", "gravity [gx, gy, gz]: the acceleration of gravity in frame 0"),
    ("base", "base mobile | { Z W WP V VP }: placement and motion of the base"),
];

/// What a `{` opened.
#[derive(Clone, Debug, PartialEq)]
enum Level {
    Top,
    /// A robot body, with the index (in `toks`) of its `{`.
    Robot(usize),
    JointType,
    Loop,
    Block(BlockKind),
    /// The `{ … }` of a use list.
    UseList,
    /// `[ … ]` or `( … )`.
    Group,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BlockKind {
    Joint,
    Frame,
    Cut,
    Closure,
    Element,
    Link,
    Wrench,
    Base,
    Other,
}

struct Frame {
    level: Level,
    /// The tokens (indices in `toks`) of the current statement or field at this level.
    stmt: Vec<usize>,
    /// The fields already given (blocks).
    seen: Vec<String>,
}

/// Whether a token is a word (an identifier or a keyword).
pub(crate) fn is_word(t: &Token<'_>) -> bool {
    match t {
        Token::Ident(_) => true,
        Token::Number(_)
        | Token::Str(_)
        | Token::DocComment(_)
        | Token::Comment(_)
        | Token::Error(_)
        | Token::LBrace
        | Token::RBrace
        | Token::LBracket
        | Token::RBracket
        | Token::LParen
        | Token::RParen
        | Token::Comma
        | Token::Semi
        | Token::ColonColon
        | Token::Colon
        | Token::Dot
        | Token::Eq
        | Token::Plus
        | Token::Minus
        | Token::Star
        | Token::MidDot
        | Token::Slash
        | Token::Caret
        | Token::Squared => false,
        _ => true,
    }
}

fn is_operator(t: &Token<'_>) -> bool {
    matches!(
        t,
        Token::Eq
            | Token::Plus
            | Token::Minus
            | Token::Star
            | Token::MidDot
            | Token::Slash
            | Token::Caret
            | Token::Comma
    )
}

/// The tokens after which a statement or field continues on the next line.
fn expects_more(t: &Token<'_>) -> bool {
    is_operator(t)
        || matches!(
            t,
            Token::LParen
                | Token::LBracket
                | Token::On
                | Token::Between
                | Token::And
                | Token::Joint
                | Token::Frame
                | Token::Link
                | Token::Wrench
                | Token::Loop
                | Token::Param
                | Token::Cut
                | Token::Use
                | Token::Robot
                | Token::JointType
                | Token::Gravity
                | Token::ColonColon
                | Token::Dot
        )
}

/// Whether `offset` is inside a comment (or after an unterminated `/*`).
pub(crate) fn in_comment(text: &str, tokens: &[(Token<'_>, Range<usize>)], offset: usize) -> bool {
    for (i, (t, span)) in tokens.iter().enumerate() {
        if span.start >= offset {
            break;
        }
        match t {
            Token::Comment(s) | Token::DocComment(s) => {
                let line_comment = s.starts_with("//");
                if offset < span.end || (line_comment && offset == span.end) {
                    return true;
                }
            }
            Token::Slash => {
                if let Some((Token::Star, star)) = tokens.get(i + 1)
                    && star.start == span.end
                    && text[span.start..].find("*/").is_none()
                {
                    return true;
                }
            }
            Token::Str(_) if offset < span.end => return true,
            _ => {}
        }
    }
    false
}

impl Analysis {
    /// The completions at `offset`.
    pub fn completions(&self, path: &Path, offset: usize) -> Cancellable<Vec<CompletionItem>> {
        let Some(file) = self.file(path) else { return Ok(Vec::new()) };
        self.with_db(move |db| complete(db, file, offset))
    }
}

struct Ctx<'a> {
    text: &'a str,
    toks: Vec<(Token<'a>, Range<usize>)>,
    replace: Option<Range<usize>>,
    out: Vec<CompletionItem>,
}

impl Ctx<'_> {
    fn push(&mut self, label: &str, kind: CompletionKind, detail: Option<String>) {
        if self.out.iter().any(|i| i.label == label && i.kind == kind) {
            return;
        }
        self.out.push(CompletionItem {
            label: label.to_string(),
            kind,
            detail,
            documentation: None,
            insert_text: None,
            is_snippet: false,
            replace: self.replace.clone(),
        });
    }

    fn snippet(&mut self, label: &str, detail: &str, body: &str) {
        self.out.push(CompletionItem {
            label: label.to_string(),
            kind: CompletionKind::Snippet,
            detail: Some(detail.to_string()),
            documentation: None,
            insert_text: Some(body.to_string()),
            is_snippet: true,
            replace: self.replace.clone(),
        });
    }

    fn keywords(&mut self, list: &[(&str, &str)]) {
        for (k, d) in list {
            self.push(k, CompletionKind::Keyword, Some(d.to_string()));
        }
    }

    fn tok(&self, i: usize) -> Token<'_> {
        self.toks[i].0
    }

    fn word_text(&self, i: usize) -> String {
        self.text[self.toks[i].1.clone()].to_string()
    }

    /// The line of a byte offset (counted by newlines).
    fn line(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())].bytes().filter(|b| *b == b'\n').count()
    }
}

fn complete(db: &dyn Db, file: SourceFile, offset: usize) -> Vec<CompletionItem> {
    let text = file.text(db).as_str();
    if offset > text.len() || !text.is_char_boundary(offset) {
        return Vec::new();
    }
    let all = lex(text);
    if in_comment(text, &all, offset) {
        return Vec::new();
    }
    let toks: Vec<(Token<'_>, Range<usize>)> = all.into_iter().filter(|(t, _)| !t.is_trivia()).collect();
    // the word being typed
    let word = toks.iter().position(|(t, s)| s.start < offset && offset <= s.end && is_word(t));
    if toks.iter().any(|(t, s)| s.start < offset && offset < s.end && !is_word(t)) {
        // inside a number or an operator
        return Vec::new();
    }
    let word_start = word.map_or(offset, |i| toks[i].1.start);
    let before = toks.iter().take_while(|(_, s)| s.end <= word_start).count();
    let mut ctx = Ctx { text, replace: word.map(|i| toks[i].1.clone()), toks, out: Vec::new() };

    // walk the tokens before the cursor
    let mut stack: Vec<Frame> = vec![Frame { level: Level::Top, stmt: Vec::new(), seen: Vec::new() }];
    for i in 0..before {
        let t = ctx.tok(i);
        let new_line = i > 0 && ctx.line(ctx.toks[i - 1].1.end) < ctx.line(ctx.toks[i].1.start);
        let top = stack.last_mut().expect("never empty");
        let last = top.stmt.last().map(|&j| ctx.toks[j].0);
        match t {
            Token::LBrace => {
                let first = top.stmt.first().map(|&j| ctx.toks[j].0);
                let level = match (&top.level, first) {
                    (Level::Top, Some(Token::Robot)) => Level::Robot(i),
                    (Level::Top, Some(Token::JointType)) => Level::JointType,
                    (Level::Top, Some(Token::Use)) => Level::UseList,
                    (Level::Robot(_), Some(Token::Joint)) => Level::Block(BlockKind::Joint),
                    (Level::Robot(_), Some(Token::Frame)) => Level::Block(BlockKind::Frame),
                    (Level::Robot(_), Some(Token::Link)) => Level::Block(BlockKind::Link),
                    (Level::Robot(_), Some(Token::Wrench)) => Level::Block(BlockKind::Wrench),
                    (Level::Robot(_), Some(Token::Base)) => Level::Block(BlockKind::Base),
                    (Level::Robot(_), Some(Token::Loop)) => Level::Loop,
                    (Level::Loop, Some(Token::Cut)) => Level::Block(BlockKind::Cut),
                    (Level::Loop, Some(Token::Closure)) => Level::Block(BlockKind::Closure),
                    (Level::JointType, _) => Level::Block(BlockKind::Element),
                    (Level::Block(_) | Level::Group, _) => Level::Group,
                    _ => Level::Block(BlockKind::Other),
                };
                top.stmt.push(i);
                stack.push(Frame { level, stmt: Vec::new(), seen: Vec::new() });
            }
            Token::LBracket | Token::LParen => {
                top.stmt.push(i);
                stack.push(Frame { level: Level::Group, stmt: Vec::new(), seen: Vec::new() });
            }
            Token::RBrace | Token::RBracket | Token::RParen => {
                if stack.len() > 1 {
                    let closed = stack.pop().expect("len > 1");
                    let parent = stack.last_mut().expect("never empty");
                    if t == Token::RBrace && closed.level != Level::Group {
                        parent.stmt.clear();
                    } else {
                        parent.stmt.push(i);
                    }
                }
            }
            Token::Semi => top.stmt.clear(),
            Token::Comma if matches!(top.level, Level::Block(_) | Level::UseList) => top.stmt.clear(),
            Token::Eq => {
                if let (Level::Block(_), [j]) = (&top.level, top.stmt.as_slice()) {
                    let name = ctx.text[ctx.toks[*j].1.clone()].to_string();
                    top.seen.push(name);
                }
                top.stmt.push(i);
            }
            _ => {
                let starts = match top.level {
                    Level::Top => matches!(t, Token::Use | Token::Robot | Token::JointType),
                    Level::Robot(_) => match t {
                        Token::Joint
                        | Token::Frame
                        | Token::Link
                        | Token::Wrench
                        | Token::Loop
                        | Token::Param
                        | Token::Gravity => true,
                        Token::Base => !matches!(last, Some(Token::On | Token::Between | Token::And)),
                        _ => false,
                    },
                    Level::Loop => matches!(t, Token::Cut | Token::Closure),
                    Level::JointType => matches!(t, Token::Revolute | Token::Prismatic | Token::Fixed),
                    Level::Block(_) => {
                        matches!(t, Token::Ident(_)) && new_line && !last.is_some_and(|l| expects_more(&l))
                    }
                    Level::UseList | Level::Group => false,
                };
                if starts {
                    top.stmt.clear();
                }
                top.stmt.push(i);
            }
        }
    }

    let at_line_start = before == 0 || ctx.line(ctx.toks[before - 1].1.end) < ctx.line(word_start);
    let frame = stack.last().expect("never empty");
    let stmt: Vec<Token<'_>> = frame.stmt.iter().map(|&j| ctx.toks[j].0).collect();
    let last = stmt.last().copied();
    let fresh = stmt.is_empty() || (at_line_start && !last.is_some_and(|l| expects_more(&l)));
    let robot_brace = stack.iter().rev().find_map(|f| match f.level {
        Level::Robot(b) => Some(b),
        _ => None,
    });
    // the statement of the enclosing level (for a use list: the `use` path)
    let parent_stmt: Vec<usize> = if stack.len() >= 2 { stack[stack.len() - 2].stmt.clone() } else { Vec::new() };

    match frame.level.clone() {
        Level::Top => {
            if fresh {
                ctx.keywords(&[
                    ("robot", "robot NAME { statement* }"),
                    ("use", "use std::joints::NAME;: import joint types"),
                    ("joint_type", "joint_type NAME { elements }: a composite joint"),
                ]);
                ctx.snippet(
                    "robot",
                    "a robot",
                    "robot ${1:Name} {\n    joint ${2:j1} ${3|revolute,prismatic|} on base\n    $0\n}",
                );
                ctx.snippet(
                    "joint_type",
                    "a composite joint type",
                    "joint_type ${1:name} {\n    revolute\n    revolute { alpha = ${2:90 deg} }\n}",
                );
            } else if stmt[0] == Token::Use {
                use_path(db, file, &mut ctx, &frame.stmt[1..]);
            }
        }
        Level::UseList => {
            if let Some(&first) = parent_stmt.first()
                && ctx.tok(first) == Token::Use
            {
                let segs: Vec<String> = parent_stmt[1..]
                    .iter()
                    .filter(|&&j| ctx.tok(j) != Token::ColonColon && ctx.tok(j) != Token::LBrace)
                    .map(|&j| ctx.word_text(j))
                    .collect();
                // the names already listed, before and after the cursor
                let open = parent_stmt.last().copied().unwrap_or(0);
                let listed: Vec<String> = ctx.toks[open + 1..]
                    .iter()
                    .take_while(|(t, _)| !matches!(t, Token::RBrace | Token::Semi))
                    .filter(|(t, span)| matches!(t, Token::Ident(_)) && ctx.replace.as_ref() != Some(span))
                    .map(|(_, span)| ctx.text[span.clone()].to_string())
                    .collect();
                let start = ctx.out.len();
                module_types(db, &mut ctx, &segs.join("::"));
                let mut k = start;
                while k < ctx.out.len() {
                    if listed.contains(&ctx.out[k].label) {
                        ctx.out.remove(k);
                    } else {
                        k += 1;
                    }
                }
            }
        }
        Level::JointType => {
            if fresh {
                ctx.keywords(&[
                    ("revolute", "an elementary revolute joint (σ = 0)"),
                    ("prismatic", "an elementary prismatic joint (σ = 1)"),
                    ("fixed", "an elementary fixed frame (σ = 2)"),
                ]);
            }
        }
        Level::Robot(brace) => {
            if fresh {
                ctx.keywords(&STATEMENT_KEYWORDS);
                ctx.snippet(
                    "joint",
                    "a joint",
                    "joint ${1:name} ${2|revolute,prismatic|} on ${3:antecedent} {\n    ${0}\n}",
                );
                ctx.snippet("frame", "a fixed frame", "frame ${1:name} on ${2:antecedent} {\n    ${0}\n}");
                ctx.snippet(
                    "loop",
                    "a closed loop",
                    "loop ${1:name} {\n    cut ${2:name} revolute between ${3:link} and ${4:link} {\n        $5\n    }\n    closure {\n        $0\n    }\n}",
                );
                ctx.snippet(
                    "link",
                    "a link with its inertia",
                    "link ${1:name} {\n    XX = ${2:0 kg*m^2}, XY = ${3:0 kg*m^2}, XZ = ${4:0 kg*m^2},\n    YY = ${5:0 kg*m^2}, YZ = ${6:0 kg*m^2}, ZZ = ${7:0 kg*m^2},\n    MX = ${8:0 kg*m}, MY = ${9:0 kg*m}, MZ = ${10:0 kg*m},\n    M = ${11:0 kg}\n}",
                );
                return ctx.out;
            }
            match stmt[0] {
                Token::Joint | Token::Frame => {
                    let is_frame = stmt[0] == Token::Frame;
                    match (stmt.len(), last) {
                        (_, Some(Token::On)) => links(&mut ctx, brace, true, frame.stmt.first().copied()),
                        (2, _) if !is_frame => joint_kinds(db, file, &mut ctx),
                        (2, _) => ctx.keywords(&[("on", "on ANTECEDENT")]),
                        (
                            n,
                            Some(
                                Token::Revolute
                                | Token::Prismatic
                                | Token::Fixed
                                | Token::Ident(_)
                                | Token::Active
                                | Token::Passive
                                | Token::Elastic,
                            ),
                        ) if n >= 3 && !stmt.contains(&Token::On) => {
                            modifiers(&mut ctx);
                            ctx.keywords(&[("on", "on ANTECEDENT")]);
                        }
                        _ => {}
                    }
                }
                Token::Link | Token::Wrench => match (stmt.len(), last) {
                    (1, _) => links(&mut ctx, brace, false, None),
                    (2, _) if stmt[0] == Token::Link => ctx.keywords(&[
                        ("general", "every dynamic parameter symbolic (the default)"),
                        ("massless", "every inertial, rotor and friction parameter 0"),
                    ]),
                    _ => {}
                },
                Token::Base if stmt.len() == 1 => {
                    ctx.keywords(&[("mobile", "a mobile base: W, WP, V, VP symbolic")]);
                }
                Token::Param if stmt.len() >= 3 => expression(&mut ctx, &frame.stmt, Some(brace)),
                Token::Gravity => expression(&mut ctx, &frame.stmt, Some(brace)),
                _ => {}
            }
        }
        Level::Loop => {
            if fresh {
                ctx.keywords(&[
                    ("cut", "cut NAME KIND between LINK and LINK { FIELDS }: the cut joint"),
                    ("closure", "closure { gamma b alpha d }: the closure frame"),
                ]);
                return ctx.out;
            }
            let brace = robot_brace.unwrap_or(0);
            if stmt[0] == Token::Cut {
                match (stmt.len(), last) {
                    (_, Some(Token::Between)) => links(&mut ctx, brace, true, None),
                    (_, Some(Token::And)) => links(&mut ctx, brace, false, None),
                    (2, _) => joint_kinds(db, file, &mut ctx),
                    (_, Some(Token::Ident(_) | Token::Base))
                        if stmt.contains(&Token::Between) && !stmt.contains(&Token::And) =>
                    {
                        ctx.keywords(&[("and", "and LINK")]);
                    }
                    (n, _) if n >= 3 && !stmt.contains(&Token::Between) => {
                        ctx.keywords(&[("passive", "μ = 0: a cut joint is passive")]);
                        ctx.keywords(&[("between", "between LINK and LINK")]);
                    }
                    _ => {}
                }
            }
        }
        Level::Block(kind) => {
            if fresh {
                let fields: Vec<(&str, &str)> = match kind {
                    BlockKind::Joint => GEOMETRIC_FIELDS
                        .iter()
                        .chain(JOINT_EXTRA_FIELDS.iter())
                        .chain(LIMIT_FIELDS.iter())
                        .copied()
                        .collect(),
                    BlockKind::Frame | BlockKind::Element | BlockKind::Closure => {
                        let n = if kind == BlockKind::Closure { 4 } else { 6 };
                        GEOMETRIC_FIELDS[..n].to_vec()
                    }
                    BlockKind::Cut => GEOMETRIC_FIELDS
                        .iter()
                        .chain(JOINT_EXTRA_FIELDS[..3].iter())
                        .chain(LIMIT_FIELDS.iter())
                        .copied()
                        .collect(),
                    BlockKind::Link => LINK_FIELDS.to_vec(),
                    BlockKind::Wrench => WRENCH_FIELDS.to_vec(),
                    BlockKind::Base => BASE_FIELDS.to_vec(),
                    BlockKind::Other => Vec::new(),
                };
                for (name, detail) in fields {
                    if !frame.seen.iter().any(|s| s == name) {
                        ctx.push(name, CompletionKind::Field, Some(format!("{name} — {detail}")));
                    }
                }
            } else if stmt.len() >= 2 && stmt[1] == Token::Eq {
                expression(&mut ctx, &frame.stmt, robot_brace);
            }
        }
        Level::Group => {
            // inside `[ … ]` or `( … )`: an expression of the enclosing field or statement
            expression(&mut ctx, &frame.stmt, robot_brace);
        }
    }
    ctx.out
}

/// The completions of an expression whose tokens so far are `stmt` (indices).
fn expression(ctx: &mut Ctx<'_>, stmt: &[usize], robot_brace: Option<usize>) {
    let last = stmt.last().map(|&j| ctx.tok(j));
    let before_last = stmt.len().checked_sub(2).map(|k| ctx.tok(stmt[k]));
    let is_unit = |t: Option<Token<'_>>| matches!(t, Some(Token::Ident(u)) if UNITS.iter().any(|(n, _)| *n == u));
    match last {
        Some(Token::Number(_)) => units(ctx),
        Some(Token::Star | Token::MidDot | Token::Slash) if is_unit(before_last) => {
            // `2 kg*m`: the unit continues
            for (u, d) in &UNITS[..9] {
                ctx.push(u, CompletionKind::Unit, Some(d.to_string()));
            }
        }
        None
        | Some(
            Token::Eq
            | Token::Plus
            | Token::Minus
            | Token::Star
            | Token::MidDot
            | Token::Slash
            | Token::Caret
            | Token::Comma
            | Token::LParen
            | Token::LBracket,
        ) => {
            if let Some(brace) = robot_brace {
                let names = robot_names(ctx, brace);
                // a param's own name is not visible in its value
                let own = match stmt.first().map(|&j| ctx.tok(j)) {
                    Some(Token::Param) => stmt.get(1).map(|&j| ctx.word_text(j)),
                    _ => None,
                };
                for (name, kind, _) in names {
                    if kind == NameKind::Param && own.as_deref() != Some(name.as_str()) {
                        ctx.push(&name, CompletionKind::Param, Some("param".to_string()));
                    }
                }
            }
            ctx.push("pi", CompletionKind::Keyword, Some("π".to_string()));
            for (f, d) in FUNCTIONS {
                ctx.out.push(CompletionItem {
                    label: f.to_string(),
                    kind: CompletionKind::Keyword,
                    detail: Some(format!("{f}(x) — {d}")),
                    documentation: None,
                    insert_text: Some(format!("{f}($0)")),
                    is_snippet: true,
                    replace: ctx.replace.clone(),
                });
            }
        }
        _ => {}
    }
}

fn units(ctx: &mut Ctx<'_>) {
    for (u, d) in UNITS {
        ctx.push(u, CompletionKind::Unit, Some(d.to_string()));
    }
}

fn modifiers(ctx: &mut Ctx<'_>) {
    ctx.keywords(&[
        ("active", "μ = 1: motorized (the default)"),
        ("passive", "μ = 0: not motorized"),
        ("elastic", "a joint with a stiffness: its torque is −Kj qj"),
    ]);
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum NameKind {
    Joint,
    Frame,
    Cut,
    Param,
}

/// The names a robot declares, from its tokens (works on broken text).
fn robot_names(ctx: &Ctx<'_>, brace: usize) -> Vec<(String, NameKind, usize)> {
    let mut out = Vec::new();
    let mut depth = 0usize;
    let mut loop_depth = None;
    let mut i = brace;
    while i < ctx.toks.len() {
        let t = ctx.tok(i);
        match t {
            Token::LBrace | Token::LBracket | Token::LParen => depth += 1,
            Token::RBrace | Token::RBracket | Token::RParen => {
                depth = depth.saturating_sub(1);
                if depth == 0 {
                    break;
                }
                if loop_depth.is_some_and(|d| depth < d) {
                    loop_depth = None;
                }
            }
            Token::Loop if depth == 1 => loop_depth = Some(2),
            Token::Joint | Token::Frame | Token::Param | Token::Cut => {
                let kind = match t {
                    Token::Joint => NameKind::Joint,
                    Token::Frame => NameKind::Frame,
                    Token::Param => NameKind::Param,
                    _ => NameKind::Cut,
                };
                let ok = if kind == NameKind::Cut { loop_depth == Some(depth) } else { depth == 1 };
                if ok
                    && let Some((Token::Ident(name), span)) = ctx.toks.get(i + 1)
                    && ctx.replace.as_ref() != Some(span)
                    && !out.iter().any(|(n, _, _)| n == name)
                {
                    out.push((name.to_string(), kind, i));
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}

/// The joints and frames of the robot (and `base`); only those declared before the token
/// `before` when given (an antecedent is declared first).
fn links(ctx: &mut Ctx<'_>, brace: usize, with_base: bool, before: Option<usize>) {
    for (name, kind, at) in robot_names(ctx, brace) {
        if before.is_some_and(|b| at >= b) {
            continue;
        }
        match kind {
            NameKind::Joint => ctx.push(&name, CompletionKind::Joint, Some("joint".to_string())),
            NameKind::Frame => ctx.push(&name, CompletionKind::Joint, Some("frame".to_string())),
            _ => {}
        }
    }
    if with_base {
        ctx.push("base", CompletionKind::Keyword, Some("link 0, the base".to_string()));
    }
}

/// The kinds of a joint: elementary, then the visible joint types, then std's.
fn joint_kinds(db: &dyn Db, file: SourceFile, ctx: &mut Ctx<'_>) {
    ctx.keywords(&[
        ("revolute", "σ = 0: a rotation about z"),
        ("prismatic", "σ = 1: a translation along z"),
        ("fixed", "σ = 2: a fixed frame with a general link"),
    ]);
    let visible = &queries::visible_joint_types(db, file).types;
    let mut names: Vec<(&String, usize)> = visible.iter().map(|(n, t)| (n, t.dof())).collect();
    names.sort();
    for (name, dof) in names {
        ctx.push(name, CompletionKind::JointType, Some(format!("joint type ({dof} DOF)")));
    }
    if let Some(std) = module_file(db, "std::joints") {
        for t in &queries::module_joint_types(db, std).types {
            if !visible.contains_key(&t.name) {
                ctx.push(&t.name, CompletionKind::JointType, Some("std::joints — add `use`".to_string()));
            }
        }
    }
}

/// The joint types a module declares.
fn module_types(db: &dyn Db, ctx: &mut Ctx<'_>, module: &str) {
    if let Some(f) = module_file(db, module) {
        for t in &queries::module_joint_types(db, f).types {
            ctx.push(&t.name, CompletionKind::JointType, Some(format!("{module} — joint type ({} DOF)", t.dof())));
        }
    }
}

/// After `use` and `seg::seg::`: the next segments of the known modules, and the joint types
/// of the module named so far.
fn use_path(db: &dyn Db, file: SourceFile, ctx: &mut Ctx<'_>, rest: &[usize]) {
    let toks: Vec<Token<'_>> = rest.iter().map(|&j| ctx.tok(j)).collect();
    // segments must alternate word, `::`
    let mut segs = Vec::new();
    for (k, t) in toks.iter().enumerate() {
        let ok = if k % 2 == 0 { is_word(t) } else { *t == Token::ColonColon };
        if !ok {
            return;
        }
        if k % 2 == 0 {
            segs.push(ctx.word_text(rest[k]));
        }
    }
    if toks.len() % 2 == 1 {
        // `use std|`: the word after a segment, nothing to complete
        return;
    }
    let prefix = segs.join("::");
    let modules: Vec<String> = db
        .project()
        .modules(db)
        .iter()
        .filter(|(_, e)| matches!(e, ModuleEntry::File(f) if *f != file))
        .map(|(m, _)| m.clone())
        .collect();
    let mut next: Vec<String> = Vec::new();
    for m in &modules {
        let tail = if prefix.is_empty() {
            Some(m.as_str())
        } else {
            m.strip_prefix(prefix.as_str()).and_then(|t| t.strip_prefix("::"))
        };
        if let Some(tail) = tail
            && let Some(seg) = tail.split("::").next()
            && !seg.is_empty()
            && !next.iter().any(|n| n == seg)
        {
            next.push(seg.to_string());
        }
    }
    for seg in next {
        let detail = if prefix.is_empty() { seg.clone() } else { format!("{prefix}::{seg}") };
        ctx.push(&seg, CompletionKind::Module, Some(format!("module {detail}")));
    }
    if !prefix.is_empty() {
        module_types(db, ctx, &prefix);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use robotc_sema::fields;

    fn names<const N: usize>(list: &[(&'static str, &'static str); N]) -> Vec<&'static str> {
        list.iter().map(|(n, _)| *n).collect()
    }

    /// The described lists complete exactly what the compiler accepts: the names come from
    /// sema, the parser and the IR; only the descriptions live here.
    #[test]
    fn completion_lists_are_the_compilers_lists() {
        assert_eq!(names(&GEOMETRIC_FIELDS), fields::GEOMETRIC_FIELDS.to_vec());
        assert_eq!(names(&JOINT_EXTRA_FIELDS), fields::JOINT_EXTRA_FIELDS.to_vec());
        assert_eq!(names(&LIMIT_FIELDS), fields::LIMIT_FIELDS.to_vec());
        let link: Vec<&str> = fields::LINK_FIELDS.iter().map(|(n, _)| *n).chain(fields::MASS_FORM_FIELDS).collect();
        assert_eq!(names(&LINK_FIELDS), link);
        assert_eq!(names(&WRENCH_FIELDS), fields::WRENCH_FIELDS.iter().map(|(n, _)| *n).collect::<Vec<_>>());
        assert_eq!(names(&BASE_FIELDS), fields::BASE_FIELDS.to_vec());
        assert_eq!(names(&UNITS)[..robotc_syntax::UNIT_NAMES.len()], *robotc_syntax::UNIT_NAMES);
        for (name, _) in FUNCTIONS {
            assert!(robotc_ir::Func::from_name(name).is_some(), "{name}");
        }
        for name in ["sin", "cos", "tan", "sqrt", "atan2", "exp", "log", "abs"] {
            let listed = FUNCTIONS.iter().any(|(n, _)| *n == name);
            assert_eq!(listed, robotc_ir::Func::from_name(name).is_some(), "{name}");
        }
    }
}
