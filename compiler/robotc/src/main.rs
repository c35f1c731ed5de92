//! `robotc`: the command-line driver.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};
mod base;
mod build;
mod check;
mod draw;
mod export_urdf;
mod identify;
mod igm;
mod import_urdf;
mod init;
mod loads;
mod manifest;
mod model;
mod pose;
mod report;
mod values;

use report::{ColorChoice, Reporter};
use robotc_db::{RobotLoc, RootDatabase, SourceFile, Workspace, queries};
use robotc_ir::Robot;
use robotc_models::ModelListing;
use robotc_syntax::Severity;

#[derive(Parser)]
#[command(name = "robotc", version, about = "Robot descriptions in, verified models out")]
struct Cli {
    /// Colour the diagnostics and messages on standard error: `auto` (when it is a terminal and
    /// NO_COLOR is unset or empty), `always`, `never`.
    #[arg(long, value_enum, global = true, default_value_t = ColorChoice::Auto, hide_possible_values = true)]
    color: ColorChoice,
    #[command(subcommand)]
    command: Command,
}

/// `--format` of the commands that print data: text for people, JSON for tools. With `json`,
/// errors, warnings and notes on standard error are JSON too, one object a line.
#[derive(Clone, Copy, ValueEnum, PartialEq, Eq)]
enum Format {
    Text,
    Json,
}

/// The help of `--model`: the models in one line, from [`model::Model`] (one source of truth).
fn model_help() -> String {
    let names: Vec<String> = model::Model::value_variants()
        .iter()
        .filter_map(|m| Some(m.to_possible_value()?.get_name().to_string()))
        .collect();
    format!("The model, named as the guide's file extensions (docs/models/): {}", names.join(", "))
}

#[derive(Subcommand)]
enum Command {
    /// Check robot descriptions: syntax, names, units and frame errors.
    ///
    /// A clean file prints `ok: FILE: robot NAME, N joints` on standard output; diagnostics go
    /// to standard error (with `--format json`: a JSON list on standard output).
    Check {
        /// The robot descriptions (`.symo`) to check.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// `text`: reports on standard error and a summary line per clean file; `json`: the list
        /// of diagnostics on standard output.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Print a robot's parameter tables as the SYMORO+ guide prints them.
    Table {
        /// The robot description (`.symo`).
        file: PathBuf,
        /// The robot to print, when the file declares several.
        #[arg(long)]
        robot: Option<String>,
        /// `text`: the guide's tables; `json`: every column as data.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// Translate a SYMORO+ or OpenSYMORO robot file (`.par`) or a URDF file to `.symo`.
    Import {
        #[command(subcommand)]
        from: ImportFrom,
    },
    /// Write a robot as a SYMORO+ robot file (`.par`).
    Export {
        #[command(subcommand)]
        to: ExportTo,
    },
    /// Generate a model of a robot (guide chapter 5 names: trm, fgm, mpi) in a language.
    Model {
        #[command(flatten)]
        model: ModelArgs,
        /// The language or format of the output (docs/optimizer-and-emitters.md).
        #[arg(long, value_enum, default_value_t = model::Emit::Listing)]
        format: model::Emit,
        /// A directory to write the files into (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Evaluate a model numerically: values from a flat JSON object, outputs as a flat JSON object.
    Eval {
        #[command(flatten)]
        model: ModelArgs,
        /// `{"t1": 0.1, "t2": …}`: symbol names as in the spec.
        #[arg(long)]
        values: PathBuf,
    },
    /// Format files in the canonical style (comments are kept).
    Fmt {
        /// The `.symo` files to format in place.
        #[arg(required = true)]
        files: Vec<PathBuf>,
        /// Do not write: exit 1 if a file is not formatted.
        #[arg(long)]
        check: bool,
    },
    /// Identify the dynamic parameters from measurements (guide 3.6.3, 5.8.3, 5.8.4): a CSV of
    /// t, q, q̇, q̈ (or q only with `--model fdi`) and GAMj; weighted least squares on the
    /// identifiable parameters (docs/models/identification.md).
    Identify {
        /// The robot description (`.symo`).
        file: PathBuf,
        /// The robot to identify, when the file declares several.
        #[arg(long)]
        robot: Option<String>,
        /// The CSV: header `t,<q names>,<q̇ names>,<q̈ names>,GAM<j>…` (description's names).
        #[arg(long)]
        data: PathBuf,
        /// The identification model: `dim` (q, q̇, q̈ measured) or `fdi` (q only, filtered).
        #[arg(long, value_enum, default_value_t = identify::IdModel::Dim)]
        model: identify::IdModel,
        /// Start from the base parameters (`robotc base`) instead of the standard ones.
        #[arg(long)]
        base: bool,
        /// `{"G3": -9.81, …}`: values of constants the description leaves symbolic (gravity is
        /// the acceleration of gravity in frame 0: -9.81 along z0 pointing up).
        #[arg(long)]
        values: Option<PathBuf>,
        /// Terms not to identify: `friction`, `rotor-inertia`.
        #[arg(long, value_enum, value_delimiter = ',')]
        without: Vec<model::TermArg>,
        /// `fdi`: the filter's a, in rad/s (F(s) = a²/(s+a)²).
        #[arg(long, default_value_t = 30.0)]
        cutoff: f64,
        /// Warn that the data do not excite the parameters when the condition number of the
        /// weighted observation matrix (SI units) is above this.
        #[arg(long, default_value_t = identify::DEFAULT_MAX_CONDITION)]
        max_condition: f64,
        /// Exit with code 1 when there is a warning (poor excitation, physically inconsistent
        /// estimates); the report is still printed.
        #[arg(long)]
        strict: bool,
        /// `text`: a table of the estimates; `json`: the estimates as data.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// The base inertial parameters (guide 3.5.2, 4.5, 5.8.1): symbolic, checked numerically
    /// with `--numeric` (appendix 3).
    Base {
        /// The robot description (`.symo`).
        file: PathBuf,
        /// The robot, when the file declares several.
        #[arg(long)]
        robot: Option<String>,
        /// Also run the numerical method and report what the symbolic rules left.
        #[arg(long)]
        numeric: bool,
        /// `{"D3": 0.45, …}`: values of constants the description leaves symbolic (the
        /// numerical method needs the geometry and gravity numeric).
        #[arg(long)]
        values: Option<PathBuf>,
        /// Write the regrouping relations (SYMORO+'s `*.regp`).
        #[arg(long)]
        regp: Option<PathBuf>,
        /// Write the robot with its base parameters as `.symo` (SYMORO+'s `*base.par`).
        #[arg(long)]
        symo: Option<PathBuf>,
        /// `text`: the relations as the guide writes them; `json`: the same as data.
        #[arg(long, value_enum, default_value_t = Format::Text)]
        format: Format,
    },
    /// The load decomposition along a trajectory (docs/models/loads.md): total, resultant and
    /// partial torques on the motor shafts, energies, and plots.
    Loads(LoadsArgs),
    /// Draw a robot at a configuration as SVG (docs/draw.md): frames, links along the common
    /// normals, joint axes, loop closures.
    Draw(draw::DrawArgs),
    /// Run the language server on standard input and output.
    Lsp,
    /// Generate every model `robotc.toml` asks for (docs/build.md): deterministic,
    /// incremental, atomic; files robotc did not write are left alone.
    Build {
        /// The manifest (default: `robotc.toml` here or in a parent directory).
        #[arg(long)]
        manifest: Option<PathBuf>,
        /// Write nothing: exit 1, listing them, if generated files are stale or missing.
        #[arg(long)]
        check: bool,
        /// No progress bar, no summary table (errors and out-of-date files are still printed).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Write a starter project: a `robotc.toml`, one example robot, a README line.
    Init {
        /// The project directory (default: the current one).
        #[arg(default_value = ".")]
        dir: PathBuf,
    },
}

/// `robotc loads FILE (--trajectory T.csv | --waypoints W.csv) [--values V.json] [--out DIR]`.
#[derive(clap::Args)]
struct LoadsArgs {
    /// The robot description (`.symo`).
    file: PathBuf,
    /// The robot, when the file declares several.
    #[arg(long)]
    robot: Option<String>,
    /// A CSV `t,<q…>,<qp…>,<qdp…>` with the robot's joint symbols (t1, QP1, QDP1, …).
    #[arg(long, conflicts_with = "waypoints", required_unless_present = "waypoints")]
    trajectory: Option<PathBuf>,
    /// A CSV `duration,accel,decel,<q…>`: via points joined by trapezoidal velocity profiles.
    #[arg(long)]
    waypoints: Option<PathBuf>,
    /// The sampling step of `--waypoints`, in seconds.
    #[arg(long, default_value_t = 0.005)]
    dt: f64,
    /// `{"M2": 10.5, …}`: values of the parameters the description leaves symbolic.
    #[arg(long)]
    values: Option<PathBuf>,
    /// The directory to write into.
    #[arg(long, default_value = "loads")]
    out: PathBuf,
    /// The format of the files written in `--out`.
    #[arg(long, value_enum, default_value_t = loads::DataFormat::Csv)]
    format: loads::DataFormat,
    /// Also draw the SVG plots (loads.svg, loads-gravity.svg, loads-coriolis.svg, loads-inertial.svg).
    #[arg(long)]
    plot: bool,
    /// `friction`, `rotor-inertia`, `wrench`: terms left out.
    #[arg(long, value_enum, value_delimiter = ',')]
    without: Vec<model::TermArg>,
}

/// Which model of which robot: shared by `model` and `eval`.
#[derive(clap::Args)]
struct ModelArgs {
    /// The robot description (`.symo`).
    file: PathBuf,
    /// The robot, when the file declares several.
    #[arg(long)]
    robot: Option<String>,
    #[arg(long, value_enum, hide_possible_values = true, help = model_help())]
    model: model::Model,
    /// Frame pairs `i:j,…`, each frame a number or a name of the description (`0:tool`, `j2:j6`;
    /// -1 or `world` is the world frame through Z, 0 or `base` the base). Default: 0:n.
    #[arg(long)]
    frames: Option<String>,
    /// Outputs to keep, by name or prefix: `T0T6*`, `T0T614,T0T624`, `*` (default).
    #[arg(long)]
    outputs: Option<String>,
    /// Jacobian models: the link r whose Jacobian is taken, a number or a name (default: the last
    /// frame of the tree). Inverse geometric models: the terminal frame of the chain (default:
    /// the last frame of the tree; on a closed-loop robot the last link outside the loops).
    #[arg(long)]
    link: Option<model::FrameRef>,
    /// Inverse geometric models: joint variables of the chain held known, inputs of the model
    /// (`t3,t7`; a chain of more than six joints, 2.3.4).
    #[arg(long, value_delimiter = ',')]
    known: Vec<String>,
    /// Inverse geometric models: the vectors of the pose U0 = [s n a P] to satisfy (`a,P`; a
    /// chain of fewer than six joints, 2.3.5; default: all for six joints, a and P for five, P
    /// for fewer).
    #[arg(long)]
    satisfy: Option<String>,
    /// `rag` (and `igm` when it chooses the general method): where the symbolic general method
    /// stops, an equation of Appendix 1: 4 (X, Y, A, B), 8 (E), 13 (Σ, the default); 15: det C(x1)
    /// of the (A1-18) case as a listing, and with `robotc eval` the characteristic polynomial in
    /// x1 at the pose of `--values`.
    #[arg(long)]
    stop: Option<String>,
    /// Jacobian models: the frame i the Jacobian is projected in, a number or a name (default 0).
    #[arg(long)]
    projection: Option<model::FrameRef>,
    /// Jacobian models: the intermediate frame j, a number or a name (default: the projection
    /// frame).
    #[arg(long)]
    via: Option<model::FrameRef>,
    /// `det`, `inv`: 1-based rows of the Jacobian to remove (`4,5,6`: the position part).
    #[arg(long, value_delimiter = ',')]
    remove_rows: Vec<usize>,
    /// `det`, `inv`: 1-based columns to remove.
    #[arg(long, value_delimiter = ',')]
    remove_cols: Vec<usize>,
    /// Sines and cosines of sums of angles across parallel axes: `contracted` (C23 =
    /// cos(t2 + t3), the guide's customized form) or `expanded` (C2·C3 − S2·S3).
    #[arg(long, value_enum, default_value_t = model::AngleSumsArg::Contracted)]
    angle_sums: model::AngleSumsArg,
    /// Dynamic models: optional terms of the dynamic table to leave out (taken as 0):
    /// `friction`, `rotor-inertia`, `wrench`.
    #[arg(long, value_enum, value_delimiter = ',')]
    without: Vec<model::TermArg>,
    /// Dynamic models: use the base inertial parameters (`robotc base`) in place of the
    /// standard ones: same torques, fewer operations.
    #[arg(long)]
    base: bool,
}

#[derive(Subcommand)]
enum ImportFrom {
    /// A `.par` file (SYMORO+ native or OpenSYMORO), UTF-8 or Latin-1.
    Par {
        /// The `.par` file to read.
        file: PathBuf,
        /// The `.symo` file to write (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// A URDF file: every link a frame, KK parameters of every joint (docs/urdf.md).
    Urdf(import_urdf::Args),
}

#[derive(Subcommand)]
enum ExportTo {
    /// A SYMORO+ `.par` file.
    Par {
        /// The robot description (`.symo`).
        file: PathBuf,
        /// The robot to write, when the file declares several.
        #[arg(long)]
        robot: Option<String>,
        /// The `.par` file to write (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// A URDF file: the tree of the robot, with numbers only (docs/urdf.md, "Export").
    Urdf {
        /// The robot description (`.symo`).
        file: PathBuf,
        /// The robot to write, when the file declares several.
        #[arg(long)]
        robot: Option<String>,
        /// `{"D3": 0.45, "M1": 2.1, …}`: the values of the symbols that have none in the spec.
        #[arg(long)]
        values: Option<PathBuf>,
        /// The `.urdf` file to write (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

fn main() -> ExitCode {
    // `robotc model … | head` closes standard output early: end quietly, as Unix tools do,
    // instead of panicking on the failed write
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE before any thread starts.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let json = match &cli.command {
        Command::Check { format, .. }
        | Command::Table { format, .. }
        | Command::Base { format, .. }
        | Command::Identify { format, .. } => *format == Format::Json,
        Command::Model { format, .. } => *format == model::Emit::Json,
        _ => false,
    };
    let out = Reporter::new(cli.color, json);
    let result = match cli.command {
        Command::Check { files, .. } => check::run(&files, &out),
        Command::Table { file, robot, format } => table(&file, robot.as_deref(), format, &out),
        Command::Fmt { files, check } => fmt(&files, check, &out),
        Command::Base { file, robot, numeric, values, regp, symo, format } => {
            let options = base::Options {
                numeric,
                values: values.as_deref(),
                regp: regp.as_deref(),
                symo: symo.as_deref(),
                json: format == Format::Json,
            };
            load(&file).and_then(|(ws, source)| {
                let ir = checked_ir(&ws.db, source, &file, robot.as_deref(), &out)?;
                values::warn_unknown_of(&out, ir, options.values)?;
                base::run(ir, &options)
            })
        }
        Command::Loads(args) => loads_command(&args, &out),
        Command::Identify {
            file,
            robot,
            data,
            model,
            base,
            values,
            without,
            cutoff,
            max_condition,
            strict,
            format,
        } => {
            let options = identify::Options {
                data: &data,
                model,
                base,
                values: values.as_deref(),
                terms: robotc_models::dynamic::Terms { wrench: false, ..model::terms_without(&without) },
                cutoff,
                json: format == Format::Json,
                max_condition,
                strict,
            };
            load(&file).and_then(|(ws, source)| {
                let ir = checked_ir(&ws.db, source, &file, robot.as_deref(), &out)?;
                values::warn_unknown_of(&out, ir, options.values)?;
                identify::run(ir, &options)
            })
        }
        Command::Draw(args) => draw::run(&args, &out),
        Command::Lsp => Ok(robotc_lsp::run_stdio()),
        Command::Model { model, format, output } => generate(&model, format, output.as_deref(), &out),
        Command::Eval { model, values } => eval(&model, &values, &out),
        Command::Build { manifest, check, quiet } => {
            build::run(&build::Options { manifest, check, quiet, report: out })
        }
        Command::Init { dir } => init::run(&dir),
        Command::Import { from: ImportFrom::Par { file, output } } => import_par(&file, output.as_deref(), &out),
        Command::Import { from: ImportFrom::Urdf(args) } => import_urdf::run(&args, &out),
        Command::Export { to: ExportTo::Par { file, robot, output } } => {
            export_par(&file, robot.as_deref(), output.as_deref(), &out)
        }
        Command::Export { to: ExportTo::Urdf { file, robot, values, output } } => {
            load(&file).and_then(|(ws, source)| {
                let ir = checked_ir(&ws.db, source, &file, robot.as_deref(), &out)?;
                export_urdf::run(ir, &file, values.as_deref(), output.as_deref(), &out)
            })
        }
    };
    match result {
        Ok(code) => code,
        Err(message) => {
            out.error(&message);
            ExitCode::from(2)
        }
    }
}

fn load(path: &Path) -> Result<(Workspace, SourceFile), String> {
    let mut ws = Workspace::for_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let file = ws.load(path, &path.display().to_string()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((ws, file))
}

/// The robot of a file to act on: the one named, or the only one.
fn select_robot<'db>(
    db: &'db RootDatabase,
    file: SourceFile,
    path: &Path,
    robot: Option<&str>,
) -> Result<RobotLoc<'db>, String> {
    let robots = queries::robots(db, file);
    let names = || robots.iter().map(|l| l.name(db).as_str()).collect::<Vec<_>>().join(", ");
    match robot {
        Some(name) => robots
            .iter()
            .find(|l| l.name(db) == name)
            .copied()
            .ok_or_else(|| format!("no robot `{name}` in {} (robots: {})", path.display(), names())),
        None => match robots.as_slice() {
            [one] => Ok(*one),
            [] => Err(format!("{} declares no robot", path.display())),
            _ => Err(format!("{} declares several robots: choose one with --robot ({})", path.display(), names())),
        },
    }
}

/// The IR of a robot that checks without errors; the errors are reported otherwise.
fn checked_ir<'db>(
    db: &'db RootDatabase,
    file: SourceFile,
    path: &Path,
    robot: Option<&str>,
    out: &Reporter,
) -> Result<&'db Robot, String> {
    let loc = select_robot(db, file, path, robot)?;
    let errors: Vec<_> = queries::file_diagnostics(db, file).iter().filter(|d| d.severity == Severity::Error).collect();
    if !errors.is_empty() {
        let rendered = robotc::render::FileText::new(file.path(db), file.text(db));
        for d in &errors {
            out.diagnostic_in(&rendered, d);
        }
        return Err(format!("{} has errors: fix them first", path.display()));
    }
    queries::robot_ir(db, loc).as_ref().ok_or_else(|| "the robot could not be lowered".to_string())
}

fn table(path: &Path, robot: Option<&str>, format: Format, out: &Reporter) -> Result<ExitCode, String> {
    let (ws, file) = load(path)?;
    let ir = checked_ir(&ws.db, file, path, robot, out)?;
    match format {
        Format::Text => print!("{}", robotc_ir::table::render_text(ir)),
        Format::Json => {
            println!("{}", serde_json::to_string_pretty(&robotc_ir::table::render_json(ir)).expect("serializable"))
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn write_output(output: Option<&Path>, text: &str) -> Result<(), String> {
    match output {
        Some(path) => std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

fn import_par(path: &Path, output: Option<&Path>, out: &Reporter) -> Result<ExitCode, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    match robotc_par::import(&bytes) {
        Ok(imported) => {
            if imported.encoding == robotc_par::Encoding::Latin1 {
                eprintln!("note: {}: {}", path.display(), imported.encoding.describe());
            }
            write_output(output, &imported.symo())?;
            Ok(ExitCode::SUCCESS)
        }
        Err(errors) => {
            for e in &errors {
                let at = format!("{}:{}:{}", path.display(), e.line, e.column);
                out.error_with_hint(&format!("{at}: {}", e.message), e.hint.as_deref());
            }
            eprintln!("{} error(s)", errors.len());
            Ok(ExitCode::FAILURE)
        }
    }
}

fn export_par(path: &Path, robot: Option<&str>, output: Option<&Path>, out: &Reporter) -> Result<ExitCode, String> {
    let (ws, file) = load(path)?;
    let ir = checked_ir(&ws.db, file, path, robot, out)?;
    // the parameters' values are the .par's constants (`D3 = 0.45;`), read back by `import par`
    let mut text = robotc_par::write_par(&robotc_par::from_robot(ir));
    // a .par has no column for the transmission ratios of the load decomposition
    let ratios: Vec<String> = ir
        .links
        .iter()
        .filter(|l| l.gr != robotc_ir::Expr::one())
        .map(|l| format!("{} = {}", l.name, l.gr.guide()))
        .collect();
    if !ratios.is_empty() {
        text.push_str(&format!("(* Gear ratios GR (not a SYMORO+ column): {} *)\n", ratios.join(", ")));
    }
    write_output(output, &text)?;
    Ok(ExitCode::SUCCESS)
}

/// Loads, checks and lowers the robot, builds the model, and hands both to `then`.
fn with_model<T>(
    args: &ModelArgs,
    out: &Reporter,
    then: impl FnOnce(&Robot, &ModelListing) -> Result<T, String>,
) -> Result<T, String> {
    let (ws, file) = load(&args.file)?;
    let ir = checked_ir(&ws.db, file, &args.file, args.robot.as_deref(), out)?;
    let options = robotc_models::ModelOptions { angle_sums: args.angle_sums.into() };
    let request = model::Request {
        frames: args.frames.as_deref(),
        outputs: args.outputs.as_deref(),
        link: args.link.clone(),
        projection: args.projection.clone(),
        via: args.via.clone(),
        remove_rows: args.remove_rows.clone(),
        remove_cols: args.remove_cols.clone(),
        terms: model::terms_without(&args.without),
        base: args.base,
    };
    let listing = model::build(ir, args.model, &request, &options)?;
    if let Some(note) = model::note(ir, args.model, &request, &options) {
        out.note(&note);
    }
    then(ir, &listing)
}

/// The robot of `args`, loaded and checked, handed to `then`.
fn with_robot<T>(
    args: &ModelArgs,
    out: &Reporter,
    then: impl FnOnce(&Robot) -> Result<T, String>,
) -> Result<T, String> {
    let (ws, file) = load(&args.file)?;
    then(checked_ir(&ws.db, file, &args.file, args.robot.as_deref(), out)?)
}

/// The inverse geometric models' options of `args`.
fn igm_options(args: &ModelArgs) -> igm::Options {
    igm::Options {
        link: args.link.clone(),
        known: args.known.clone(),
        satisfy: args.satisfy.clone(),
        stop: args.stop.clone(),
    }
}

fn generate(args: &ModelArgs, format: model::Emit, output: Option<&Path>, out: &Reporter) -> Result<ExitCode, String> {
    model::check_format(args.model, format)?;
    let files = if igm::is_inverse_geometric(args.model) {
        with_robot(args, out, |ir| {
            let generated = igm::generate(ir, args.model, &igm_options(args), format)?;
            if let Some(note) = &generated.note {
                out.note(note);
            }
            Ok(generated.files)
        })?
    } else {
        with_model(args, out, |ir, listing| {
            model::refuse_non_finite(listing)?;
            Ok(model::emit(ir, args.model, listing, format))
        })?
    };
    match output {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            for (name, text) in &files {
                let target = dir.join(name);
                std::fs::write(&target, text).map_err(|e| format!("{}: {e}", target.display()))?;
                out.info(&format!("wrote {}", target.display()));
            }
        }
        None => {
            for (_, text) in &files {
                print!("{text}");
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn loads_command(args: &LoadsArgs, out: &Reporter) -> Result<ExitCode, String> {
    let (ws, file) = load(&args.file)?;
    let ir = checked_ir(&ws.db, file, &args.file, args.robot.as_deref(), out)?;
    values::warn_unknown_of(out, ir, args.values.as_deref())?;
    let options = loads::Options {
        trajectory: args.trajectory.as_deref(),
        waypoints: args.waypoints.as_deref(),
        values: args.values.as_deref(),
        out: &args.out,
        format: args.format,
        plot: args.plot,
        dt: args.dt,
        terms: model::terms_without(&args.without),
    };
    print!("{}", loads::run(ir, &options)?);
    Ok(ExitCode::SUCCESS)
}

fn eval(args: &ModelArgs, path: &Path, out: &Reporter) -> Result<ExitCode, String> {
    if igm::is_inverse_geometric(args.model) {
        let text = with_robot(args, out, |ir| match args.model {
            model::Model::Rag => igm::eval_listing(ir, &igm_options(args), path, out),
            _ => igm::eval(ir, args.model, &igm_options(args), path, out),
        })?;
        println!("{text}");
        return Ok(ExitCode::SUCCESS);
    }
    let result = with_model(args, out, |ir, listing| {
        let values = model::read_values(path)?;
        values::warn_unknown(out, path, &values, &ir.name, &values::model_symbols(ir, listing));
        model::evaluate(listing, &values, path)
    })?;
    let (result, condition) = result;
    if let Some(c) = condition.filter(robotc_models::Condition::is_ill) {
        out.warning(
            &format!(
                "{} is ill-conditioned: condition estimate {:.3e} (||A||1 * ||inv(A)||1), above {:.1e}; the outputs may have lost about {:.0} of their 16 significant digits",
                c.solve,
                c.estimate,
                robotc_symbolic::solve::ill_conditioned(),
                c.estimate.log10().min(16.0)
            ),
            Some("the configuration is close to a singularity of the model"),
        );
    }
    println!("{}", serde_json::to_string_pretty(&result).expect("serializable"));
    Ok(ExitCode::SUCCESS)
}

fn fmt(files: &[PathBuf], check: bool, out: &Reporter) -> Result<ExitCode, String> {
    let mut unformatted = false;
    let mut undecodable = false;
    for path in files {
        let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
        // the encoding policy of every command (E0003): a file that is not UTF-8 is left alone
        let (text, encoding) = robotc_db::decode_source(&bytes);
        if let Some(d) = encoding {
            out.diagnostic(&path.display().to_string(), &text, &d);
            undecodable = true;
            continue;
        }
        let Some(formatted) = robotc_syntax::fmt::format(&text) else {
            return Err(format!("{} has syntax errors: run `robotc check` first", path.display()));
        };
        if formatted != text {
            unformatted = true;
            if check {
                println!("{} is not formatted", path.display());
            } else {
                std::fs::write(path, formatted).map_err(|e| format!("{}: {e}", path.display()))?;
            }
        }
    }
    Ok(if undecodable || (check && unformatted) { ExitCode::FAILURE } else { ExitCode::SUCCESS })
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::Cli;

    /// The arguments (positional and options) and subcommands of `cmd` and its subcommands that
    /// `--help` shows without a description, as `robotc model --link`.
    fn undocumented(cmd: &clap::Command, path: &str, out: &mut Vec<String>) {
        for arg in cmd.get_arguments().filter(|a| !a.is_hide_set()) {
            let described = arg.get_help().is_some_and(|h| !h.to_string().trim().is_empty());
            if !described {
                let name = arg.get_long().map_or_else(|| format!("<{}>", arg.get_id()), |l| format!("--{l}"));
                out.push(format!("{path} {name}"));
            }
        }
        for sub in cmd.get_subcommands() {
            let path = format!("{path} {}", sub.get_name());
            if sub.get_about().is_none_or(|a| a.to_string().trim().is_empty()) {
                out.push(format!("{path} (the subcommand)"));
            }
            undocumented(sub, &path, out);
        }
    }

    #[test]
    fn every_subcommand_and_argument_has_a_description() {
        let mut cmd = Cli::command();
        cmd.build();
        let mut missing = Vec::new();
        undocumented(&cmd, "robotc", &mut missing);
        assert!(missing.is_empty(), "without a description in --help:\n{}", missing.join("\n"));
        // the walk reaches the arguments it checks: the global --color in every subcommand
        let model = cmd.find_subcommand("model").expect("robotc model");
        assert!(model.get_arguments().any(|a| a.get_long() == Some("color")));
    }
}
