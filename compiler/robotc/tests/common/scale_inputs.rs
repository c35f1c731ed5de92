//! The generators of pathological but legal inputs, shared by `tests/scale.rs` and
//! `benches/process.rs` (included by `#[path]`): nothing big is checked in.

use std::fmt::Write as _;

/// `p0 = 1 m`, `p_i = p_(i-1) + 1 m`; the last one is the d of joint 2.
pub fn chain(n: usize) -> String {
    let mut s = String::from("robot Chain {\n    param p0 = 1 m\n");
    for i in 1..n {
        let _ = writeln!(s, "    param p{i} = p{} + 1 m", i - 1);
    }
    let _ = write!(s, "    joint j1 revolute on base\n    joint j2 revolute on j1 {{ d = p{} }}\n}}\n", n - 1);
    s
}

/// `p_i = p_(i-1) + p_(i-1)`, `n` times, from a numeric or a symbolic p0.
pub fn doubling(n: usize, numeric: bool) -> String {
    let mut s = format!("robot Doubling {{\n    param p0{}\n", if numeric { " = 1 m" } else { "" });
    for i in 1..=n {
        let _ = writeln!(s, "    param p{i} = p{0} + p{0}", i - 1);
    }
    let _ = write!(s, "    joint j1 revolute on base\n    joint j2 revolute on j1 {{ d = p{n} }}\n}}\n");
    s
}

/// A cycle of `n` definitions: p0 = p_(n-1) + 1 m, p_i = p_(i-1) + 1 m.
pub fn cycle(n: usize) -> String {
    let mut s = format!("robot Cycle {{\n    param p0 = p{} + 1 m\n", n - 1);
    for i in 1..n {
        let _ = writeln!(s, "    param p{i} = p{} + 1 m", i - 1);
    }
    s.push_str("    joint j1 revolute on base\n    joint j2 revolute on j1 { d = p0 }\n}\n");
    s
}

/// `n` joints, each on an antecedent that is never declared (`joint j7 revolute on x7`).
pub fn orphans(n: usize) -> String {
    let mut s = String::from("robot Orphans {\n");
    for k in 1..=n {
        let _ = writeln!(s, "    joint j{k} revolute on x{k}");
    }
    s.push_str("}\n");
    s
}

/// `n` robots, all named `A`.
pub fn robots_named_a(n: usize) -> String {
    "robot A {\n    joint j1 revolute on base\n}\n".repeat(n)
}
