//! `robotc.toml`: the project manifest `robotc build` reads (docs/build.md).
//!
//! Parsing is serde over `toml` with spans kept ([`Spanned`]), so that every error, from an
//! unknown key to a glob that matches nothing, points at its place in the manifest. The result
//! is a [`Plan`]: the robot files and, per file, the targets (model, options, language,
//! directory) to build, in manifest order.

use std::ops::Range;
use std::path::{Component, Path, PathBuf};

use clap::ValueEnum;
use serde::Deserialize;
use toml::Spanned;

use crate::model::{AngleSumsArg, Emit, Model, TermArg};

/// The models a robot gets when its table names none.
pub const DEFAULT_MODELS: &[Model] = &[Model::Fgm, Model::Dyn];
/// The languages a model gets when nothing names them.
pub const DEFAULT_LANGUAGES: &[Emit] = &[Emit::C];
/// The output directory, relative to the manifest.
pub const DEFAULT_OUTPUT: &str = "generated";
/// The directory of a target inside the output directory.
pub const DEFAULT_DIR: &str = "{language}";

/// The controller modules of issue 7 (`[[robot.controller]]`) and the `--model` of the control
/// law each is generated as. A kind whose model does not exist (yet) is recognised, validated
/// and refused with an error that says so.
pub const CONTROLLER_KINDS: &[(&str, &str)] = &[
    ("computed-torque", "ctc"),
    ("predictive", "ctc-predictive"),
    ("gravity-compensation", "gravity"),
    ("feed-forward", "feedforward"),
    ("operational-space", "ctc-operational"),
];

/// An error of the manifest: a message at a byte range of its text.
#[derive(Debug)]
pub struct ManifestError {
    pub span: Range<usize>,
    pub message: String,
    pub help: Option<String>,
}

fn err(span: Range<usize>, message: impl Into<String>) -> ManifestError {
    ManifestError { span, message: message.into(), help: None }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawManifest {
    #[serde(default)]
    build: Option<RawBuild>,
    #[serde(default)]
    robot: Vec<Spanned<RawRobot>>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawBuild {
    output: Option<Spanned<String>>,
    models: Option<Vec<Spanned<String>>>,
    languages: Option<Vec<Spanned<String>>>,
    dir: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawRobot {
    file: Spanned<String>,
    name: Option<Spanned<String>>,
    models: Option<Vec<Spanned<String>>>,
    #[serde(default)]
    model: Vec<Spanned<RawModel>>,
    languages: Option<Vec<Spanned<String>>>,
    dir: Option<Spanned<String>>,
    #[serde(default)]
    controller: Vec<Spanned<RawController>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawModel {
    model: Spanned<String>,
    frames: Option<String>,
    outputs: Option<String>,
    link: Option<robotc_models::geometric::FrameId>,
    projection: Option<robotc_models::geometric::FrameId>,
    via: Option<robotc_models::geometric::FrameId>,
    #[serde(default)]
    remove_rows: Vec<usize>,
    #[serde(default)]
    remove_cols: Vec<usize>,
    #[serde(default)]
    without: Vec<Spanned<String>>,
    angle_sums: Option<Spanned<String>>,
    languages: Option<Vec<Spanned<String>>>,
    dir: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
struct RawController {
    kind: Spanned<String>,
    languages: Option<Vec<Spanned<String>>>,
    dir: Option<Spanned<String>>,
}

/// One model of one robot in one language: what `robotc model --format` would write.
#[derive(Clone, Debug)]
pub struct Target {
    pub model: Model,
    pub frames: Option<String>,
    pub outputs: Option<String>,
    pub link: Option<robotc_models::geometric::FrameId>,
    pub projection: Option<robotc_models::geometric::FrameId>,
    pub via: Option<robotc_models::geometric::FrameId>,
    pub remove_rows: Vec<usize>,
    pub remove_cols: Vec<usize>,
    pub without: Vec<TermArg>,
    pub angle_sums: AngleSumsArg,
    pub language: Emit,
    /// The directory template inside the output directory (`{language}`, `{robot}`, `{model}`).
    pub dir: String,
    /// Where the target was asked for, for errors found later (a model that does not apply).
    pub span: Range<usize>,
}

impl Target {
    /// The options, as a stable text for the content hash and the index key.
    pub fn options_key(&self) -> String {
        format!(
            "frames={:?};outputs={:?};link={:?};projection={:?};via={:?};remove-rows={:?};remove-cols={:?};\
             without={:?};angle-sums={:?}",
            self.frames,
            self.outputs,
            self.link,
            self.projection,
            self.via,
            self.remove_rows,
            self.remove_cols,
            self.without,
            self.angle_sums,
        )
    }
}

/// The robots of one spec file and what to build of them.
#[derive(Debug)]
pub struct RobotFile {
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
#[derive(Debug)]
pub struct Plan {
    /// The directory of the manifest: relative paths start there.
    pub root: PathBuf,
    /// The output directory (absolute): nothing is written outside it.
    pub output: PathBuf,
    pub robots: Vec<RobotFile>,
}

fn parse_list<T>(
    list: &[Spanned<String>],
    what: &str,
    parse: impl Fn(&str) -> Option<T>,
    names: &str,
) -> Result<Vec<T>, ManifestError> {
    list.iter()
        .map(|s| {
            parse(s.get_ref()).ok_or_else(|| ManifestError {
                span: s.span(),
                message: format!("unknown {what} `{}`", s.get_ref()),
                help: Some(format!("the {what}s: {names}")),
            })
        })
        .collect()
}

fn value_names<T: ValueEnum>() -> String {
    T::value_variants()
        .iter()
        .filter_map(|v| v.to_possible_value())
        .map(|p| p.get_name().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

fn parse_models(list: &[Spanned<String>]) -> Result<Vec<(Model, Range<usize>)>, ManifestError> {
    let models = parse_list(list, "model", |s| Model::from_str(s, false).ok(), &value_names::<Model>())?;
    Ok(models.into_iter().zip(list.iter().map(|s| s.span())).collect())
}

fn parse_languages(list: &[Spanned<String>]) -> Result<Vec<Emit>, ManifestError> {
    for (i, a) in list.iter().enumerate() {
        if list[..i].iter().any(|b| b.get_ref() == a.get_ref()) {
            return Err(err(a.span(), format!("language `{}` is listed twice", a.get_ref())));
        }
    }
    parse_list(list, "language", |s| Emit::from_str(s, false).ok(), &value_names::<Emit>())
}

/// Checks a directory template: relative, no `..`, only known placeholders.
fn check_dir(dir: &Spanned<String>) -> Result<String, ManifestError> {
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

/// Reads and checks the manifest `text` of the file at `path`.
pub fn parse(path: &Path, text: &str) -> Result<Plan, ManifestError> {
    let raw: RawManifest = toml::from_str(text).map_err(|e| ManifestError {
        span: e.span().unwrap_or(0..0),
        message: e.message().trim_end().to_string(),
        help: Some("the manifest's keys are described in docs/build.md".into()),
    })?;
    let root = std::path::absolute(path.parent().unwrap_or(Path::new(".")))
        .map_err(|e| err(0..0, format!("{}: {e}", path.display())))?;
    let root = if root.as_os_str().is_empty() { PathBuf::from(".") } else { root };
    let build = raw.build.unwrap_or_default();
    let output = match &build.output {
        Some(o) => {
            check_relative(o.get_ref(), "output directory").map_err(|m| err(o.span(), m))?;
            if Path::new(o.get_ref()).components().all(|c| c == Component::CurDir) {
                return Err(err(o.span(), "the output directory cannot be the project root itself: name a directory"));
            }
            root.join(o.get_ref())
        }
        None => root.join(DEFAULT_OUTPUT),
    };
    let default_models = match &build.models {
        Some(list) => parse_models(list)?,
        None => DEFAULT_MODELS.iter().map(|&m| (m, 0..0)).collect(),
    };
    let default_languages = match &build.languages {
        Some(list) => parse_languages(list)?,
        None => DEFAULT_LANGUAGES.to_vec(),
    };
    let default_dir = match &build.dir {
        Some(d) => check_dir(d)?,
        None => DEFAULT_DIR.to_string(),
    };
    if raw.robot.is_empty() {
        return Err(ManifestError {
            span: 0..0,
            message: "the manifest lists no robot".into(),
            help: Some("add one: `[[robot]]` then `file = \"robots/arm.symo\"`".into()),
        });
    }
    let mut robots = Vec::new();
    for robot in &raw.robot {
        let robot_span = robot.span();
        let robot = robot.get_ref();
        let languages = match &robot.languages {
            Some(list) => parse_languages(list)?,
            None => default_languages.clone(),
        };
        let dir = match &robot.dir {
            Some(d) => check_dir(d)?,
            None => default_dir.clone(),
        };
        let mut targets = Vec::new();
        let models = match &robot.models {
            Some(list) => parse_models(list)?,
            None if robot.model.is_empty() => default_models
                .iter()
                .map(|(m, s)| (*m, if s.is_empty() { robot_span.clone() } else { s.clone() }))
                .collect(),
            None => Vec::new(),
        };
        for (model, span) in models {
            for &language in &languages {
                check_model_language(model, language, &span)?;
                targets.push(Target {
                    model,
                    frames: None,
                    outputs: None,
                    link: None,
                    projection: None,
                    via: None,
                    remove_rows: Vec::new(),
                    remove_cols: Vec::new(),
                    without: Vec::new(),
                    angle_sums: AngleSumsArg::Contracted,
                    language,
                    dir: dir.clone(),
                    span: span.clone(),
                });
            }
        }
        for table in &robot.model {
            let m = table.get_ref();
            let [(model, _)] = parse_models(std::slice::from_ref(&m.model))?[..] else { unreachable!() };
            let without =
                parse_list(&m.without, "term", |s| TermArg::from_str(s, false).ok(), &value_names::<TermArg>())?;
            let angle_sums = match &m.angle_sums {
                Some(a) => parse_list(
                    std::slice::from_ref(a),
                    "angle-sums form",
                    |s| AngleSumsArg::from_str(s, false).ok(),
                    &value_names::<AngleSumsArg>(),
                )?[0],
                None => AngleSumsArg::Contracted,
            };
            if let Some(frames) = &m.frames {
                crate::model::parse_frames(frames).map_err(|e| err(table.span(), format!("frames: {e}")))?;
            }
            let model_languages = match &m.languages {
                Some(list) => parse_languages(list)?,
                None => languages.clone(),
            };
            let model_dir = match &m.dir {
                Some(d) => check_dir(d)?,
                None => dir.clone(),
            };
            for &language in &model_languages {
                check_model_language(model, language, &m.model.span())?;
                targets.push(Target {
                    model,
                    frames: m.frames.clone(),
                    outputs: m.outputs.clone(),
                    link: m.link,
                    projection: m.projection,
                    via: m.via,
                    remove_rows: m.remove_rows.clone(),
                    remove_cols: m.remove_cols.clone(),
                    without: without.clone(),
                    angle_sums,
                    language,
                    dir: model_dir.clone(),
                    span: m.model.span(),
                });
            }
        }
        for table in &robot.controller {
            let c = table.get_ref();
            let Some(&(_, model_name)) = CONTROLLER_KINDS.iter().find(|(k, _)| k == c.kind.get_ref()) else {
                return Err(ManifestError {
                    span: c.kind.span(),
                    message: format!("unknown controller `{}`", c.kind.get_ref()),
                    help: Some(format!(
                        "the controllers: {}",
                        CONTROLLER_KINDS.iter().map(|(k, _)| *k).collect::<Vec<_>>().join(", ")
                    )),
                });
            };
            let controller_languages = match &c.languages {
                Some(list) => parse_languages(list)?,
                None => languages.clone(),
            };
            let controller_dir = match &c.dir {
                Some(d) => check_dir(d)?,
                None => dir.clone(),
            };
            // a controller is generated as the model of its control law, once that model exists
            let Ok(model) = Model::from_str(model_name, false) else {
                return Err(ManifestError {
                    span: table.span(),
                    message: format!(
                        "the controller `{}` is not generated by robotc {} yet",
                        c.kind.get_ref(),
                        env!("CARGO_PKG_VERSION")
                    ),
                    help: Some(
                        "controllers are coming (docs/build.md, \"Controllers\"): remove the table for now".into(),
                    ),
                });
            };
            let mut formats = Vec::new();
            for &language in &controller_languages {
                let Some(format) = language.controller() else {
                    let span = c.languages.as_ref().and_then(|l| l.iter().find(|s| s.get_ref() == &name_of(language)));
                    return Err(ManifestError {
                        span: span.map_or_else(|| table.span(), |s| s.span()),
                        message: format!("no controller module in `{}`", name_of(language)),
                        help: Some("the controller languages: c, rust, rust-no-std".into()),
                    });
                };
                formats.push(format);
            }
            for language in formats {
                targets.push(Target {
                    model,
                    frames: None,
                    outputs: None,
                    link: None,
                    projection: None,
                    via: None,
                    remove_rows: Vec::new(),
                    remove_cols: Vec::new(),
                    without: Vec::new(),
                    angle_sums: AngleSumsArg::Contracted,
                    language,
                    dir: controller_dir.clone(),
                    span: c.kind.span(),
                });
            }
        }
        for file in expand_file(&root, &robot.file)? {
            robots.push(RobotFile {
                relative: file.0,
                path: file.1,
                name: robot.name.as_ref().map(|n| n.get_ref().clone()),
                targets: targets.clone(),
                span: robot.file.span(),
            });
        }
    }
    Ok(Plan { root, output, robots })
}

fn name_of(language: Emit) -> String {
    language.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default()
}

/// A controller format is for the control laws only.
fn check_model_language(model: Model, language: Emit, span: &Range<usize>) -> Result<(), ManifestError> {
    crate::model::check_format(model, language).map_err(|message| ManifestError {
        span: span.clone(),
        message,
        help: Some("list controllers in `[[robot.controller]]` tables".into()),
    })
}

fn is_glob(text: &str) -> bool {
    text.contains(['*', '?', '['])
}

/// The files `file = …` names: one path, or the matches of a glob, sorted.
fn expand_file(root: &Path, file: &Spanned<String>) -> Result<Vec<(String, PathBuf)>, ManifestError> {
    let text = file.get_ref();
    check_relative(text, "robot file").map_err(|m| err(file.span(), m))?;
    if !is_glob(text) {
        let path = root.join(text);
        if !path.is_file() {
            return Err(err(file.span(), format!("there is no file `{text}` (paths are relative to the manifest)")));
        }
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
    Ok(found)
}

/// The directory of a target: its template with the placeholders filled in.
/// A controller module's `{language}` is its language (`rust-controller` → `rust`).
pub fn fill_dir(template: &str, language: Emit, robot: &str, model: Model) -> String {
    let language = match language {
        Emit::RustController => Emit::Rust,
        Emit::RustControllerNoStd => Emit::RustNoStd,
        Emit::CController => Emit::C,
        other => other,
    };
    let language = language.to_possible_value().map(|p| p.get_name().to_string()).unwrap_or_default();
    template
        .replace("{language}", &language)
        .replace("{robot}", &robot.to_lowercase())
        .replace("{model}", model.extension())
}
