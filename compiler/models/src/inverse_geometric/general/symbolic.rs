//! `rag`: the symbolic general method.

/// Where the symbolic computation stops (Appendix 1, "Symbolic versus numerical calculations").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stop {
    /// A X1 = B Y (A1-4).
    A4,
    /// E X2 = 0 (A1-8).
    A8,
    /// Σ (A1-13).
    A13,
    /// det Σ = 0 (A1-15).
    A15,
}

/// Not yet.
pub fn general_listing() {}
