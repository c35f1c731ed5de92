//! The project manifest `robotc.toml` (docs/build.md), without the build: its syntax (serde over
//! `toml`, spans kept with [`Spanned`]) and its validation, as plain data. `robotc build`
//! (compiler/robotc) and the IDE (compiler/ide) both read the manifest through this crate, so
//! that the editor reports the errors `robotc build` reports, at the same places.
//!
//! - [`parse_raw`]: the text to the [`raw`] tables (unknown keys, wrong types, bad TOML).
//! - [`check`]: the raw tables checked (names of models, languages, terms, controllers; paths
//!   that stay inside the project; globs and files that exist), as a [`Project`]: per robot
//!   file, its targets ([`Target`]: model, language, options, directory template, span), by
//!   name. `robotc build` converts them to its own types and nothing else.
//!
//! Invariants:
//! - Every error is a [`ManifestError`]: a message at a byte range of the manifest's text, and
//!   a help line when a fix is known. The first error stops the check, as in `robotc build`.
//! - Knows nothing of the CLI, salsa or LSP. The name lists ([`MODELS`], [`LANGUAGES`], …) are
//!   the `--model`, `--format`, `--without` and `--angle-sums` values of `robotc model`; the
//!   unit tests of compiler/robotc/src/manifest.rs keep them equal.
//! - Reads the disk only to expand `file = …` (a path that must exist, or a glob), relative to
//!   the manifest's directory, and to resolve the symbolic links of `file` and `output`: both
//!   stay inside the project root ([`check_inside`], the rule of `use`).

use std::ops::Range;
use std::path::{Component, Path, PathBuf};

pub use toml::Spanned;

/// The manifest's file name, at the project root.
pub const MANIFEST_FILE: &str = "robotc.toml";

/// The `--model` names of `robotc model`.
pub const MODELS: &[&str] = &[
    "trm",
    "fgm",
    "mpi",
    "mpi-backward",
    "pau",
    "pie",
    "rag",
    "ragn",
    "igm",
    "jac",
    "det",
    "inv",
    "vel",
    "acc",
    "jpqp",
    "cgel",
    "loop-solution",
    "ckel",
    "ickel",
    "dyn",
    "inm",
    "lag",
    "ccg",
    "loads",
    "ddm",
    "dyn-closed",
    "inm-closed",
    "ccg-closed",
    "ddm-closed",
    "ctc",
    "ctc-predictive",
    "gravity",
    "feedforward",
    "ctc-operational",
    "dim",
    "fdi",
    "eim",
    "pim",
];
/// The `--format` names of `robotc model`: the languages of a target.
pub const LANGUAGES: &[&str] = &[
    "listing",
    "c",
    "rust",
    "rust-no-std",
    "python",
    "numpy",
    "matlab",
    "fortran",
    "julia",
    "json",
    "rust-controller",
    "rust-controller-no-std",
    "c-controller",
    "python-controller",
];
/// The control laws: the models the controller formats emit.
pub const CONTROL_LAWS: &[&str] = &["ctc", "ctc-predictive", "gravity", "feedforward", "ctc-operational"];

/// The controller module format of a language (`rust` → `rust-controller`), itself for a
/// controller format, none for a language without one.
pub fn controller_format(language: &str) -> Option<&'static str> {
    match language {
        "rust" | "rust-controller" => Some("rust-controller"),
        "rust-no-std" | "rust-controller-no-std" => Some("rust-controller-no-std"),
        "c" | "c-controller" => Some("c-controller"),
        "python" | "python-controller" => Some("python-controller"),
        _ => None,
    }
}

/// The languages with a controller module (`c`, `rust`, …), the formats themselves left out.
pub fn controller_languages() -> Vec<&'static str> {
    LANGUAGES.iter().copied().filter(|l| controller_format(l).is_some_and(|f| f != *l)).collect()
}

/// An error unless `model` can be emitted in `language`: the controller formats take the
/// control laws only, and a model of [`EVALUATION_ONLY`] is emitted in none.
pub fn check_model_language(model: &str, language: &str, span: &Range<usize>) -> Result<(), ManifestError> {
    if EVALUATION_ONLY.contains(&model) {
        return Err(ManifestError {
            span: span.clone(),
            message: format!("`{model}` is numeric: it solves given poses, there is no code to build"),
            help: Some(format!("run `robotc eval --model {model} --values V.json`; the symbolic models build")),
        });
    }
    if controller_format(language) == Some(language) && !CONTROL_LAWS.contains(&model) {
        return Err(ManifestError {
            span: span.clone(),
            message: format!(
                "--format {language} is for the control laws ({}), not `{model}`",
                CONTROL_LAWS.join(", ")
            ),
            help: Some("list controllers in `[[robot.controller]]` tables".into()),
        });
    }
    Ok(())
}
/// The models `robotc eval` evaluates but nothing generates (the numeric general method of the
/// inverse geometric model, 5.5.4).
pub const EVALUATION_ONLY: &[&str] = &["ragn"];
/// The `--without` names: the terms a dynamic model can leave out.
pub const TERMS: &[&str] = &["friction", "rotor-inertia", "wrench"];
/// The `--angle-sums` names.
pub const ANGLE_SUMS: &[&str] = &["contracted", "expanded"];

/// The models a robot gets when its table names none.
pub const DEFAULT_MODELS: &[&str] = &["fgm", "dyn"];
/// The languages a model gets when nothing names them.
pub const DEFAULT_LANGUAGES: &[&str] = &["c"];
/// The output directory, relative to the manifest.
pub const DEFAULT_OUTPUT: &str = "generated";
/// The directory of a target inside the output directory.
pub const DEFAULT_DIR: &str = "{language}";

/// The controller modules (`[[robot.controller]]`) and the `--model` of the control law each
/// is generated as. A kind whose model does not exist (yet) is recognised, validated and
/// refused with an error that says so.
pub const CONTROLLER_KINDS: &[(&str, &str)] = &[
    ("computed-torque", "ctc"),
    ("predictive", "ctc-predictive"),
    ("gravity-compensation", "gravity"),
    ("feed-forward", "feedforward"),
    ("operational-space", "ctc-operational"),
];

/// An error of the manifest: a message at a byte range of its text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ManifestError {
    pub span: Range<usize>,
    pub message: String,
    pub help: Option<String>,
}

/// An error without a help line.
pub fn err(span: Range<usize>, message: impl Into<String>) -> ManifestError {
    ManifestError { span, message: message.into(), help: None }
}

/// The tables of the manifest as written (docs/build.md, "Every key"), with their spans.
pub mod raw {
    use serde::Deserialize;
    use toml::Spanned;

    /// A frame number (`robotc_models::geometric::FrameId`; −1 is the world).
    pub type FrameId = i64;

    /// A frame as `link`, `projection` and `via` take it: its number, or its name in the
    /// description (`link = "tool"`; `base` and `world` are 0 and −1), resolved by `robotc build`
    /// against the robot, as the command line's `--link tool`.
    #[derive(Deserialize, Clone, Debug, PartialEq, Eq)]
    #[serde(untagged)]
    pub enum Frame {
        Number(FrameId),
        Name(String),
    }

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    pub struct RawManifest {
        #[serde(default)]
        pub build: Option<RawBuild>,
        #[serde(default)]
        pub robot: Vec<Spanned<RawRobot>>,
    }

    #[derive(Deserialize, Default, Debug)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    pub struct RawBuild {
        pub output: Option<Spanned<String>>,
        pub models: Option<Vec<Spanned<String>>>,
        pub languages: Option<Vec<Spanned<String>>>,
        pub dir: Option<Spanned<String>>,
    }

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    pub struct RawRobot {
        pub file: Spanned<String>,
        pub name: Option<Spanned<String>>,
        pub models: Option<Vec<Spanned<String>>>,
        #[serde(default)]
        pub model: Vec<Spanned<RawModel>>,
        pub languages: Option<Vec<Spanned<String>>>,
        pub dir: Option<Spanned<String>>,
        #[serde(default)]
        pub controller: Vec<Spanned<RawController>>,
    }

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    pub struct RawModel {
        pub model: Spanned<String>,
        pub frames: Option<String>,
        pub outputs: Option<String>,
        pub link: Option<Frame>,
        pub projection: Option<Frame>,
        pub via: Option<Frame>,
        #[serde(default)]
        pub remove_rows: Vec<usize>,
        #[serde(default)]
        pub remove_cols: Vec<usize>,
        #[serde(default)]
        pub without: Vec<Spanned<String>>,
        /// The base inertial parameters in place of the standard ones (`--base`).
        #[serde(default)]
        pub base: bool,
        pub angle_sums: Option<Spanned<String>>,
        /// The inverse geometric models' joints held known (`--known`).
        #[serde(default)]
        pub known: Vec<String>,
        /// The inverse geometric models' vectors of U0 to satisfy (`--satisfy a,P`).
        pub satisfy: Option<String>,
        /// The symbolic general method's stop point (`--stop 13`).
        pub stop: Option<String>,
        pub languages: Option<Vec<Spanned<String>>>,
        pub dir: Option<Spanned<String>>,
    }

    #[derive(Deserialize, Debug)]
    #[serde(deny_unknown_fields, rename_all = "kebab-case")]
    pub struct RawController {
        pub kind: Spanned<String>,
        pub languages: Option<Vec<Spanned<String>>>,
        pub dir: Option<Spanned<String>>,
    }
}

use raw::RawManifest;

/// The manifest's text as tables: TOML syntax, key names and value types checked.
pub fn parse_raw(text: &str) -> Result<RawManifest, ManifestError> {
    toml::from_str(text).map_err(|e| ManifestError {
        span: e.span().unwrap_or(0..0),
        message: e.message().trim_end().to_string(),
        help: Some("the manifest's keys are described in docs/build.md".into()),
    })
}

/// One model of one robot in one language, by name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TargetName {
    pub model: String,
    pub language: String,
}

/// One model of one robot in one language, checked, with its options: what `robotc model
/// --format` would write. Names are those of the lists ([`MODELS`], [`LANGUAGES`], …).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Target {
    pub model: String,
    pub frames: Option<String>,
    pub outputs: Option<String>,
    pub link: Option<raw::Frame>,
    pub projection: Option<raw::Frame>,
    pub via: Option<raw::Frame>,
    pub remove_rows: Vec<usize>,
    pub remove_cols: Vec<usize>,
    /// [`TERMS`].
    pub without: Vec<String>,
    /// `base = true`: the base inertial parameters (`--base`).
    pub base: bool,
    /// One of [`ANGLE_SUMS`], none for the default.
    pub angle_sums: Option<String>,
    /// The inverse geometric models: joints held known (`--known`).
    pub known: Vec<String>,
    /// The inverse geometric models: `s,n,a,P` to satisfy (`--satisfy`).
    pub satisfy: Option<String>,
    /// The symbolic general method: where it stops (`--stop`).
    pub stop: Option<String>,
    pub language: String,
    /// The directory template inside the output directory (`{language}`, `{robot}`, `{model}`).
    pub dir: String,
    /// Where the target was asked for, for errors found later (a model that does not apply).
    pub span: Range<usize>,
}

impl Target {
    /// A target of `model` in `language` without options.
    fn plain(model: &str, language: &str, dir: &str, span: &Range<usize>) -> Target {
        Target {
            model: model.to_string(),
            frames: None,
            outputs: None,
            link: None,
            projection: None,
            via: None,
            remove_rows: Vec::new(),
            remove_cols: Vec::new(),
            without: Vec::new(),
            base: false,
            angle_sums: None,
            known: Vec::new(),
            satisfy: None,
            stop: None,
            language: language.to_string(),
            dir: dir.to_string(),
            span: span.clone(),
        }
    }

    pub fn name(&self) -> TargetName {
        TargetName { model: self.model.clone(), language: self.language.clone() }
    }
}

/// The robots of one spec file and what to build of them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ProjectRobot {
    /// The file, relative to the manifest's directory (`/`-separated), as the header names it.
    pub relative: String,
    pub path: PathBuf,
    /// The robot of the file to build (none: every robot of the file).
    pub name: Option<String>,
    pub targets: Vec<Target>,
    /// The span of `file = …`.
    pub span: Range<usize>,
}

/// A checked manifest.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Project {
    /// The directory of the manifest: relative paths start there.
    pub root: PathBuf,
    /// The output directory (absolute): nothing is written outside it.
    pub output: PathBuf,
    pub robots: Vec<ProjectRobot>,
}

impl Project {
    /// The targets of robot `robot` of the spec file at `path` (canonical): those of every
    /// `[[robot]]` table whose file is `path` and whose `name`, if any, is `robot`. Empty when
    /// the manifest does not list it.
    pub fn targets_of(&self, path: &Path, robot: &str) -> Vec<TargetName> {
        let mut out = Vec::new();
        for r in &self.robots {
            let same = r.path == path || r.path.canonicalize().is_ok_and(|p| p == path);
            if same && r.name.as_deref().is_none_or(|n| n == robot) {
                out.extend(r.targets.iter().map(Target::name));
            }
        }
        out
    }
}

/// Checks that every name of `list` is one of `names`.
pub fn check_names(list: &[Spanned<String>], what: &str, names: &[&str]) -> Result<Vec<String>, ManifestError> {
    list.iter()
        .map(|s| {
            if names.contains(&s.get_ref().as_str()) {
                Ok(s.get_ref().clone())
            } else {
                Err(ManifestError {
                    span: s.span(),
                    message: format!("unknown {what} `{}`", s.get_ref()),
                    help: Some(format!("the {what}s: {}", names.join(", "))),
                })
            }
        })
        .collect()
}

/// A language listed twice.
pub fn check_languages_once(list: &[Spanned<String>]) -> Result<(), ManifestError> {
    for (i, a) in list.iter().enumerate() {
        if list[..i].iter().any(|b| b.get_ref() == a.get_ref()) {
            return Err(err(a.span(), format!("language `{}` is listed twice", a.get_ref())));
        }
    }
    Ok(())
}

fn check_languages(list: &[Spanned<String>]) -> Result<Vec<String>, ManifestError> {
    check_languages_once(list)?;
    check_names(list, "language", LANGUAGES)
}

/// Checks a directory template: relative, no `..`, only known placeholders.
pub fn check_dir(dir: &Spanned<String>) -> Result<String, ManifestError> {
    let text = dir.get_ref();
    let mut rest = text.as_str();
    while let Some(open) = rest.find('{') {
        let close = rest[open..].find('}').ok_or_else(|| err(dir.span(), format!("`{text}`: an unclosed `{{`")))?;
        let name = &rest[open + 1..open + close];
        if !matches!(name, "language" | "robot" | "model") {
            return Err(ManifestError {
                span: dir.span(),
                message: format!("`{text}`: unknown placeholder `{{{name}}}`"),
                help: Some("the placeholders: {language}, {robot}, {model}".into()),
            });
        }
        rest = &rest[open + close + 1..];
    }
    check_relative(text, "directory").map_err(|m| err(dir.span(), m))?;
    Ok(text.clone())
}

/// A path that stays inside the directory it is relative to: no root, no prefix, no `..`.
pub fn check_relative(text: &str, what: &str) -> Result<(), String> {
    let path = Path::new(text);
    for c in path.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => {
                return Err(format!("{what} `{text}` leaves its directory (`..`): paths stay inside it"));
            }
            Component::RootDir | Component::Prefix(_) => {
                return Err(format!("{what} `{text}` is absolute: write it relative to the manifest's directory"));
            }
        }
    }
    if text.contains('\\') {
        return Err(format!("{what} `{text}`: write paths with `/`"));
    }
    Ok(())
}

/// Parses `frames = "i:j,k:l"` (the syntax of `--frames`: each frame a number, −1 the world
/// frame, or a name of the description, which `robotc build` resolves against the robot).
pub fn parse_frames(text: &str) -> Result<Vec<(raw::Frame, raw::Frame)>, String> {
    text.split(',')
        .map(|pair| {
            let (i, j) = pair.trim().split_once(':').ok_or_else(|| format!("`{pair}`: write frame pairs as `i:j`"))?;
            Ok((frame(i)?, frame(j)?))
        })
        .collect()
}

/// One frame of `frames`: a number, or a name (letters, digits, `_` and `.`, not starting with a
/// digit).
fn frame(text: &str) -> Result<raw::Frame, String> {
    let text = text.trim();
    if let Ok(j) = text.parse::<raw::FrameId>() {
        return Ok(raw::Frame::Number(j));
    }
    let name = text.chars().next().is_some_and(|c| c.is_alphabetic() || c == '_')
        && text.chars().all(|c| c.is_alphanumeric() || c == '_' || c == '.');
    if name { Ok(raw::Frame::Name(text.to_string())) } else { Err(format!("`{text}` is not a frame number or name")) }
}

/// An error unless `path` (`base` joined with a checked relative path, which may not exist yet)
/// stays inside `base` once its symbolic links are resolved: the deepest part of it that exists,
/// canonicalised, is under the canonicalised `base`. The rule `use` applies to modules (E0103).
/// `within` names `base` (`the project root`), `what` and `text` the path, in the message.
pub fn check_inside(base: &Path, within: &str, path: &Path, what: &str, text: &str) -> Result<(), String> {
    // no base on disk (a manifest not saved yet): nothing under it to lead out
    let Ok(base_real) = base.canonicalize() else { return Ok(()) };
    let mut existing = path;
    // a dangling symbolic link exists (`symlink_metadata`) and fails to canonicalise below
    while std::fs::symlink_metadata(existing).is_err() {
        match existing.parent() {
            Some(parent) => existing = parent,
            None => return Ok(()),
        }
    }
    let real = existing.canonicalize().map_err(|e| format!("{what} `{text}`: `{}`: {e}", existing.display()))?;
    if real.starts_with(&base_real) {
        Ok(())
    } else {
        Err(format!(
            "{what} `{text}` leads outside {within} `{}` (through a symbolic link, to `{}`): refused",
            base_real.display(),
            real.display()
        ))
    }
}

/// The output directory of `[build] output` (absolute, under `root`, symbolic links included).
pub fn check_output(root: &Path, output: Option<&Spanned<String>>) -> Result<PathBuf, ManifestError> {
    let (text, span) = match output {
        Some(o) => {
            check_relative(o.get_ref(), "output directory").map_err(|m| err(o.span(), m))?;
            if Path::new(o.get_ref()).components().all(|c| c == Component::CurDir) {
                return Err(err(o.span(), "the output directory cannot be the project root itself: name a directory"));
            }
            (o.get_ref().as_str(), o.span())
        }
        None => (DEFAULT_OUTPUT, 0..0),
    };
    let path = root.join(text);
    check_inside(root, "the project root", &path, "output directory", text).map_err(|m| ManifestError {
        span,
        message: m,
        help: Some("write the generated files inside the project: remove the link or set `[build] output`".into()),
    })?;
    Ok(path)
}

/// The directory of the manifest at `path`, absolute.
pub fn root_of(path: &Path) -> Result<PathBuf, ManifestError> {
    let root = std::path::absolute(path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| err(0..0, format!("{}: {e}", path.display())))?;
    Ok(if root.as_os_str().is_empty() { PathBuf::from(".") } else { root })
}

/// The error of a manifest without `[[robot]]`.
pub fn no_robot() -> ManifestError {
    ManifestError {
        span: 0..0,
        message: "the manifest lists no robot".into(),
        help: Some("add one: `[[robot]]` then `file = \"robots/arm.symo\"`".into()),
    }
}

/// The `--model` of a controller kind (its control law), or the error of an unknown kind.
pub fn controller_kind(kind: &Spanned<String>) -> Result<&'static str, ManifestError> {
    match CONTROLLER_KINDS.iter().find(|(k, _)| k == kind.get_ref()) {
        Some(&(_, model)) => Ok(model),
        None => Err(ManifestError {
            span: kind.span(),
            message: format!("unknown controller `{}`", kind.get_ref()),
            help: Some(format!(
                "the controllers: {}",
                CONTROLLER_KINDS.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
            )),
        }),
    }
}

/// The error of a controller kind whose model does not exist (yet), at its table.
pub fn controller_not_generated(kind: &Spanned<String>, table: Range<usize>, version: &str) -> ManifestError {
    ManifestError {
        span: table,
        message: format!("the controller `{}` is not generated by robotc {version} yet", kind.get_ref()),
        help: Some("controllers are coming (docs/build.md, \"Controllers\"): remove the table for now".into()),
    }
}

/// The names of `list` with their spans.
fn with_spans(names: Vec<String>, list: &[Spanned<String>]) -> Vec<(String, Range<usize>)> {
    names.into_iter().zip(list.iter().map(|s| s.span())).collect()
}

/// The directory template `dir`, checked, or `default`.
fn dir_or(dir: &Option<Spanned<String>>, default: &str) -> Result<String, ManifestError> {
    match dir {
        Some(d) => check_dir(d),
        None => Ok(default.to_string()),
    }
}

/// Reads and checks the manifest `text` of the file at `path`, in the order `robotc build`
/// does (`version` is robotc's, for the errors that name it).
pub fn check(path: &Path, text: &str, version: &str) -> Result<Project, ManifestError> {
    let raw = parse_raw(text)?;
    let root = root_of(path)?;
    let build = raw.build.unwrap_or_default();
    let output = check_output(&root, build.output.as_ref())?;
    // a default model's span: its place in `[build] models`, none (the robot's table) if implicit
    let default_models: Vec<(String, Option<Range<usize>>)> = match &build.models {
        Some(list) => {
            with_spans(check_names(list, "model", MODELS)?, list).into_iter().map(|(m, s)| (m, Some(s))).collect()
        }
        None => DEFAULT_MODELS.iter().map(|m| (m.to_string(), None)).collect(),
    };
    let default_languages: Vec<String> = match &build.languages {
        Some(list) => check_languages(list)?,
        None => DEFAULT_LANGUAGES.iter().map(|m| m.to_string()).collect(),
    };
    let default_dir = dir_or(&build.dir, DEFAULT_DIR)?;
    if raw.robot.is_empty() {
        return Err(no_robot());
    }
    let mut robots = Vec::new();
    for robot in &raw.robot {
        let table_span = robot.span();
        let robot = robot.get_ref();
        let languages = match &robot.languages {
            Some(list) => check_languages(list)?,
            None => default_languages.clone(),
        };
        let dir = dir_or(&robot.dir, &default_dir)?;
        let mut targets = Vec::new();
        let models = match &robot.models {
            Some(list) => with_spans(check_names(list, "model", MODELS)?, list),
            None if robot.model.is_empty() => default_models
                .iter()
                .map(|(m, s)| (m.clone(), s.clone().unwrap_or_else(|| table_span.clone())))
                .collect(),
            None => Vec::new(),
        };
        for (model, span) in &models {
            for language in &languages {
                check_model_language(model, language, span)?;
                targets.push(Target::plain(model, language, &dir, span));
            }
        }
        for table in &robot.model {
            let m = table.get_ref();
            let model = check_names(std::slice::from_ref(&m.model), "model", MODELS)?.remove(0);
            let without = check_names(&m.without, "term", TERMS)?;
            let angle_sums = match &m.angle_sums {
                Some(a) => Some(check_names(std::slice::from_ref(a), "angle-sums form", ANGLE_SUMS)?.remove(0)),
                None => None,
            };
            if let Some(frames) = &m.frames {
                parse_frames(frames).map_err(|e| err(table.span(), format!("frames: {e}")))?;
            }
            let model_languages = match &m.languages {
                Some(list) => check_languages(list)?,
                None => languages.clone(),
            };
            let model_dir = dir_or(&m.dir, &dir)?;
            let span = m.model.span();
            for language in &model_languages {
                check_model_language(&model, language, &span)?;
                targets.push(Target {
                    frames: m.frames.clone(),
                    outputs: m.outputs.clone(),
                    link: m.link.clone(),
                    projection: m.projection.clone(),
                    via: m.via.clone(),
                    remove_rows: m.remove_rows.clone(),
                    remove_cols: m.remove_cols.clone(),
                    without: without.clone(),
                    base: m.base,
                    angle_sums: angle_sums.clone(),
                    known: m.known.clone(),
                    satisfy: m.satisfy.clone(),
                    stop: m.stop.clone(),
                    ..Target::plain(&model, language, &model_dir, &span)
                });
            }
        }
        for table in &robot.controller {
            let c = table.get_ref();
            let model = controller_kind(&c.kind)?;
            let controller_languages = match &c.languages {
                Some(list) => check_languages(list)?,
                None => languages.clone(),
            };
            let controller_dir = dir_or(&c.dir, &dir)?;
            // a controller is generated as the model of its control law, once that model exists
            if !MODELS.contains(&model) {
                return Err(controller_not_generated(&c.kind, table.span(), version));
            }
            let mut formats = Vec::new();
            for language in &controller_languages {
                let Some(format) = controller_format(language) else {
                    let span = c.languages.as_ref().and_then(|l| l.iter().find(|s| s.get_ref() == language));
                    return Err(ManifestError {
                        span: span.map_or_else(|| table.span(), |s| s.span()),
                        message: format!("no controller module in `{language}`"),
                        help: Some(format!("the controller languages: {}", crate::controller_languages().join(", "))),
                    });
                };
                formats.push(format);
            }
            for format in formats {
                targets.push(Target::plain(model, format, &controller_dir, &c.kind.span()));
            }
        }
        for (relative, path) in expand_file(&root, &robot.file)? {
            robots.push(ProjectRobot {
                relative,
                path,
                name: robot.name.as_ref().map(|n| n.get_ref().clone()),
                targets: targets.clone(),
                span: robot.file.span(),
            });
        }
    }
    Ok(Project { root, output, robots })
}

fn is_glob(text: &str) -> bool {
    text.contains(['*', '?', '['])
}

/// The files `file = …` names: one path, or the matches of a glob, sorted; relative to `root`.
pub fn expand_file(root: &Path, file: &Spanned<String>) -> Result<Vec<(String, PathBuf)>, ManifestError> {
    let text = file.get_ref();
    check_relative(text, "robot file").map_err(|m| err(file.span(), m))?;
    let inside = |path: &Path, shown: &str| {
        check_inside(root, "the project root", path, "robot file", shown).map_err(|m| ManifestError {
            span: file.span(),
            message: m,
            help: Some("copy the file into the project: `use` refuses the same link (E0103)".into()),
        })
    };
    if !is_glob(text) {
        let path = root.join(text);
        if !path.is_file() {
            return Err(err(file.span(), format!("there is no file `{text}` (paths are relative to the manifest)")));
        }
        inside(&path, text)?;
        return Ok(vec![(text.trim_start_matches("./").to_string(), path)]);
    }
    let pattern = glob::Pattern::new(text).map_err(|e| err(file.span(), format!("bad glob `{text}`: {e}")))?;
    let full = format!("{}/{}", glob::Pattern::escape(&root.to_string_lossy()), pattern.as_str());
    let mut found: Vec<(String, PathBuf)> = glob::glob(&full)
        .map_err(|e| err(file.span(), format!("bad glob `{text}`: {e}")))?
        .filter_map(Result::ok)
        .filter(|p| p.is_file())
        .map(|p| {
            let relative = p.strip_prefix(root).unwrap_or(&p).to_string_lossy().replace('\\', "/");
            (relative, p)
        })
        .collect();
    found.sort();
    if found.is_empty() {
        return Err(err(file.span(), format!("the glob `{text}` matches no file")));
    }
    for (relative, path) in &found {
        inside(path, relative)?;
    }
    Ok(found)
}

/// The 1-based line and column (in characters) of a byte offset, for messages.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..text.floor_char_boundary(offset)];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn project(files: &[(&str, &str)]) -> (PathBuf, PathBuf) {
        static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        let dir = std::env::temp_dir().join(format!("robotc-project-{}-{n}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for (name, text) in files {
            let path = dir.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
        (dir.clone(), dir.join(MANIFEST_FILE))
    }

    #[test]
    fn short_manifest_defaults() {
        let (dir, manifest) = project(&[("robots/arm.symo", "robot A {}\n")]);
        let p = check(&manifest, "[[robot]]\nfile = \"robots/arm.symo\"\n", "0").unwrap();
        assert_eq!(p.robots.len(), 1);
        let names: Vec<_> = p.robots[0].targets.iter().map(|t| format!("{} {}", t.model, t.language)).collect();
        assert_eq!(names, ["fgm c", "dyn c"]);
        assert_eq!(p.targets_of(&dir.join("robots/arm.symo"), "A").len(), 2);
        assert!(p.targets_of(&dir.join("robots/other.symo"), "A").is_empty());
    }

    #[test]
    fn errors_carry_their_span() {
        let (_, manifest) = project(&[("a.symo", "robot A {}\n")]);
        let text = "[[robot]]\nfile = \"a.symo\"\nmodels = [\"fgm\", \"dyno\"]\n";
        let e = check(&manifest, text, "0").unwrap_err();
        assert_eq!(e.message, "unknown model `dyno`");
        assert_eq!(&text[e.span.clone()], "\"dyno\"");
        assert_eq!(line_column(text, e.span.start), (3, 18));
        let e = check(&manifest, "[[robot]]\nfile = \"a.symo\"\ncolour = 1\n", "0").unwrap_err();
        assert!(e.message.contains("unknown field `colour`"), "{}", e.message);
        assert_eq!(check(&manifest, "", "0").unwrap_err(), no_robot());
        let e = check(&manifest, "[[robot]]\nfile = \"../a.symo\"\n", "0").unwrap_err();
        assert!(e.message.contains("leaves its directory"), "{}", e.message);
        let e = check(&manifest, "[[robot]]\nfile = \"robots/*.symo\"\n", "0").unwrap_err();
        assert_eq!(e.message, "the glob `robots/*.symo` matches no file");
        let text =
            "[[robot]]\nfile = \"a.symo\"\n[[robot.controller]]\nkind = \"feed-forward\"\nlanguages = [\"julia\"]\n";
        let e = check(&manifest, text, "0").unwrap_err();
        assert_eq!(e.message, "no controller module in `julia`");
        let text = "[[robot]]\nfile = \"a.symo\"\n[[robot.controller]]\nkind = \"computed-torque\"\n";
        let p = check(&manifest, text, "0").unwrap();
        let ctc = TargetName { model: "ctc".into(), language: "c-controller".into() };
        assert_eq!(p.robots[0].targets.last().map(Target::name), Some(ctc));
    }

    /// `file` and `output` through symbolic links: refused when they lead out of the project
    /// (the rule of `use`, E0103), followed when they stay inside.
    #[cfg(unix)]
    #[test]
    fn links_out_of_the_project_are_refused() {
        use std::os::unix::fs::symlink;
        let (outside, _) = project(&[("arm.symo", "robot Outside {}\n")]);
        let (dir, manifest) = project(&[("robots/a.symo", "robot A {}\n")]);
        symlink(outside.join("arm.symo"), dir.join("robots/out.symo")).unwrap();
        symlink(dir.join("robots/a.symo"), dir.join("robots/in.symo")).unwrap();
        symlink(&outside, dir.join("gen")).unwrap();
        let text = "[[robot]]\nfile = \"robots/out.symo\"\n";
        let e = check(&manifest, text, "0").unwrap_err();
        assert_eq!(&text[e.span.clone()], "\"robots/out.symo\"");
        assert!(e.message.contains("leads outside the project root"), "{}", e.message);
        let e = check(&manifest, "[[robot]]\nfile = \"robots/*.symo\"\n", "0").unwrap_err();
        assert!(e.message.starts_with("robot file `robots/out.symo`"), "{}", e.message);
        assert!(check(&manifest, "[[robot]]\nfile = \"robots/in.symo\"\n", "0").is_ok());
        for output in ["gen", "gen/not/yet"] {
            let text = format!("[build]\noutput = \"{output}\"\n[[robot]]\nfile = \"robots/a.symo\"\n");
            let e = check(&manifest, &text, "0").unwrap_err();
            assert_eq!(&text[e.span.clone()], format!("\"{output}\""));
            assert!(e.message.contains("leads outside the project root"), "{}", e.message);
        }
        let text = "[build]\noutput = \"robots/new\"\n[[robot]]\nfile = \"robots/a.symo\"\n";
        assert!(check(&manifest, text, "0").is_ok(), "a directory not made yet, inside");
    }
}
