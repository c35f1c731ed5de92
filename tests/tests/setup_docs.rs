//! What a new user runs first stays true: the toolchain the README states is the one
//! `rust-toolchain.toml` pins and `Cargo.toml` declares, every `cargo install` in the docs keeps
//! the lock file (`--locked`), and every editor setup starts the server the way the one install
//! command provides it (`robotc lsp`).

use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

fn read(path: &str) -> String {
    let path = repo().join(path);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The quoted value of `key = "…"` in a TOML text.
fn toml_value<'t>(text: &'t str, key: &str) -> &'t str {
    text.lines()
        .find_map(|l| {
            l.trim().strip_prefix(key)?.trim_start().strip_prefix('=')?.trim().strip_prefix('"')?.split('"').next()
        })
        .unwrap_or_else(|| panic!("no `{key} = \"…\"`"))
}

#[test]
fn the_readme_states_the_pinned_toolchain() {
    let cargo = read("Cargo.toml");
    let (rust_version, edition) = (toml_value(&cargo, "rust-version"), toml_value(&cargo, "edition"));
    let channel = toml_value(&read("rust-toolchain.toml"), "channel").to_string();
    assert!(
        channel == rust_version || channel.starts_with(&format!("{rust_version}.")),
        "rust-toolchain.toml pins {channel}, Cargo.toml declares rust-version {rust_version}"
    );
    let readme = read("README.md");
    assert!(readme.contains(&format!("Rust {rust_version}")), "the README names the toolchain Rust {rust_version}");
    assert!(readme.contains(&format!("edition {edition}")), "the README names the edition {edition}");
}

#[test]
fn every_cargo_install_in_the_docs_is_locked() {
    let mut docs = vec![PathBuf::from("README.md")];
    for dir in ["docs", "docs/models", "editors", "editors/vscode", "editors/nvim", "editors/helix", "fuzz"] {
        for entry in std::fs::read_dir(repo().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "md") {
                docs.push(path.strip_prefix(repo()).unwrap().to_path_buf());
            }
        }
    }
    let mut unlocked = Vec::new();
    let mut installs = 0;
    for doc in &docs {
        for (i, line) in read(doc.to_str().unwrap()).lines().enumerate() {
            for (at, _) in line.match_indices("cargo install") {
                installs += 1;
                let command = line[at..].split(['`', '#', ')']).next().unwrap();
                if !command.contains("--locked") {
                    unlocked.push(format!("{}:{}: {}", doc.display(), i + 1, command.trim()));
                }
            }
        }
    }
    assert!(installs >= 4, "found only {installs} `cargo install` commands in {docs:?}");
    assert!(
        unlocked.is_empty(),
        "without --locked, cargo resolves newer crates than Cargo.lock:\n{}",
        unlocked.join("\n")
    );
}

#[test]
fn every_editor_setup_starts_robotc_lsp() {
    // the one install command installs `robotc`, whose `lsp` subcommand is the server
    let readme = read("README.md");
    assert!(readme.contains("cargo install --locked --path compiler/robotc"), "the README's install command");

    let vscode: serde_json::Value = serde_json::from_str(&read("editors/vscode/package.json")).unwrap();
    let settings = &vscode["contributes"]["configuration"]["properties"];
    assert_eq!(settings["robotc.serverPath"]["default"], "robotc");
    assert_eq!(settings["robotc.serverArgs"]["default"], serde_json::json!(["lsp"]));
    let client = read("editors/vscode/src/extension.js");
    assert!(client.contains("|| 'robotc'") && client.contains("|| ['lsp']"), "the client's fallbacks");

    let helix = read("editors/helix/languages.toml");
    assert_eq!(toml_value(&helix, "command"), "robotc");
    assert!(helix.contains("args = [\"lsp\"]"), "{helix}");

    let nvim = read("editors/nvim/lua/robotc/init.lua");
    assert!(nvim.contains("  cmd = { 'robotc', 'lsp' },"), "the Neovim default");
}
