//! Malformed `.par` values, shared by `props.rs` and the workspace's `par_round_trip.rs`.

/// Malformed values, and well-formed ones close to them, spliced into valid files (`\xE4` is
/// Latin-1's `ä`, not UTF-8).
pub const MALFORMED: &[&[u8]] = &[
    b"0.1.5",
    b"0.45 0.1",
    b"0x10",
    b"1e",
    b"1E+",
    b"2e5x",
    b"--0.45",
    b"- -0.45",
    b"-(-0.45)",
    b"0.1\n-0.2",
    b"t1\n+ 0.2",
    b"(0.1\n- 0.2)",
    b"2Pi",
    b"2 Pi",
    b"1.5*^",
    b"1.5*^-3",
    b"St\xE4ubli",
    "Stäubli".as_bytes(),
];

/// `text` with `shape` spliced in after its `at`-th `=` or `,` (modulo their number): where a
/// value starts.
pub fn splice(text: &[u8], at: usize, shape: &[u8]) -> Vec<u8> {
    let sites: Vec<usize> =
        text.iter().enumerate().filter(|(_, b)| **b == b'=' || **b == b',').map(|(i, _)| i + 1).collect();
    let site = sites.get(at % sites.len().max(1)).copied().unwrap_or(text.len());
    [&text[..site], shape, &text[site..]].concat()
}
