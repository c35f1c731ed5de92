//! Running `robotc build` for the build code lens: the `robotc` binary as a process (the CLI
//! links this crate, so this crate cannot link the CLI).

use std::path::{Path, PathBuf};
use std::process::Command;

/// The environment variable that names the `robotc` binary to run.
pub const ROBOTC_ENV: &str = "ROBOTC";

fn executable_name() -> String {
    format!("robotc{}", std::env::consts::EXE_SUFFIX)
}

/// The `robotc` binary: `$ROBOTC`, else the server itself when it is `robotc lsp`, else a
/// `robotc` next to the server's executable, else the first on `PATH`.
pub fn robotc_binary() -> Option<PathBuf> {
    if let Some(path) = std::env::var_os(ROBOTC_ENV).map(PathBuf::from)
        && path.is_file()
    {
        return Some(path);
    }
    let name = executable_name();
    if let Ok(exe) = std::env::current_exe() {
        if exe.file_name().is_some_and(|n| n == name.as_str()) {
            return Some(exe);
        }
        if let Some(sibling) = exe.parent().map(|d| d.join(&name))
            && sibling.is_file()
        {
            return Some(sibling);
        }
    }
    std::env::split_paths(&std::env::var_os("PATH")?).map(|d| d.join(&name)).find(|p| p.is_file())
}

/// What a build printed, and how it ended.
#[derive(Debug, Clone)]
pub struct BuildOutput {
    pub success: bool,
    /// The exit code: 0 built, 2 an error (docs/build.md).
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl BuildOutput {
    /// One line for the editor: the build's summary line (`build: 2 target(s), …`), else the
    /// first line of its errors.
    pub fn summary(&self) -> String {
        let last = |t: &str| t.lines().rev().find(|l| !l.trim().is_empty()).map(str::to_string);
        let first_error = self.stderr.lines().find(|l| !l.trim().is_empty()).map(str::to_string);
        let line = if self.success { last(&self.stdout) } else { first_error.or_else(|| last(&self.stdout)) };
        line.unwrap_or_else(|| format!("exit code {}", self.code.map_or("?".to_string(), |c| c.to_string())))
    }
}

/// Runs `robotc build --manifest MANIFEST` in the manifest's directory, without colours or a
/// progress bar.
pub fn run(robotc: &Path, manifest: &Path) -> std::io::Result<BuildOutput> {
    let dir = manifest.parent().unwrap_or(Path::new("."));
    let out = Command::new(robotc)
        .arg("build")
        .arg("--manifest")
        .arg(manifest)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .env("CI", "1")
        .stdin(std::process::Stdio::null())
        .output()?;
    Ok(BuildOutput {
        success: out.status.success(),
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    })
}
