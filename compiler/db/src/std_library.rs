//! The standard library, shipped inside the binary.

/// `(module path, text)` of every std module.
pub const STD_MODULES: &[(&str, &str)] = &[("std::joints", include_str!("../../../std/joints.symo"))];
