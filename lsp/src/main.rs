fn main() -> std::process::ExitCode {
    robotc_lsp::run_stdio()
}
