//! `robotc init [DIR]`: a starter project (a manifest, one example robot, a README line) that
//! `robotc build` builds as it is.

use std::path::Path;
use std::process::ExitCode;

/// The starter manifest: the short form, with the defaults spelled out in comments.
pub const MANIFEST: &str = r#"# What `robotc build` generates: see docs/build.md of robotc.
# Defaults: the models fgm and dyn, in C, written to generated/c/.
[[robot]]
file = "robots/rx90.symo"
# models = ["fgm", "dyn"]
# languages = ["c"]
"#;

/// The example robot: the Staubli RX-90 of the standard library.
pub const ROBOT: &str = include_str!("../../../std/robots/rx90.symo");

/// The line the README gets.
pub const README_LINE: &str = "Robot models are generated from `robots/*.symo` by `robotc build` (see `robotc.toml`); CI runs `robotc build --check`.\n";

/// `robotc init`.
pub fn run(dir: &Path) -> Result<ExitCode, String> {
    let files = [("robotc.toml", MANIFEST), ("robots/rx90.symo", ROBOT)];
    let existing: Vec<String> = files
        .iter()
        .filter(|(name, _)| dir.join(name).exists())
        .map(|(name, _)| dir.join(name).display().to_string())
        .collect();
    if !existing.is_empty() {
        return Err(format!("{} already exist(s): `robotc init` overwrites nothing", existing.join(", ")));
    }
    for (name, text) in files {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        // create_new: a file that appeared meanwhile is not overwritten either
        let mut f = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        std::io::Write::write_all(&mut f, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    let readme = dir.join("README.md");
    if readme.exists() {
        eprintln!(
            "{} exists: left alone; you may add this line to it:\n  {}",
            readme.display(),
            README_LINE.trim_end()
        );
    } else {
        let text = format!("# Robot models\n\n{README_LINE}");
        std::fs::write(&readme, text).map_err(|e| format!("{}: {e}", readme.display()))?;
        eprintln!("wrote {}", readme.display());
    }
    eprintln!("next: `robotc build` (in {})", dir.display());
    Ok(ExitCode::SUCCESS)
}
