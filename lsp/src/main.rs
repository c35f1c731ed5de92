fn main() {
    robotc_lsp::run_stdio()
}
