//! The library half of `robotc`: the rendering of diagnostics, shared by the binary and the
//! workspace tests.

pub mod render;
