fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(path).unwrap();
    let (_, errors) = robotc_syntax::parse(&text);
    for e in &errors { let lc = robotc_syntax::LineIndex::new(&text).line_col(e.span.start); println!("{}:{} {} {}", lc.line+1, lc.col+1, e.code, e.message); }
    if let Some(out) = robotc_syntax::fmt::format(&text) { print!("{out}"); }
}
