//! The keys of a `.par` file: SYMORO+'s (guide 5.4.1.3) and OpenSYMORO's, matched without regard
//! to case (`Alpha` and `alpha`, `R` and `r`).

use crate::robot::DYNAMIC_KEYS;

/// The geometric parameters, one value per frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum FrameKey {
    Ant,
    Sigma,
    Mu,
    Gamma,
    B,
    Alpha,
    D,
    Theta,
    R,
}

/// What a key holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Key {
    Nf,
    Nl,
    Nj,
    Type,
    IsMobile,
    IsFloating,
    /// `Robotname = 'name'` written outside a comment.
    Name,
    Frame(FrameKey),
    /// A dynamic parameter per link: the index into [`DYNAMIC_KEYS`].
    Link(usize),
    Qp,
    Qdp,
    Eta,
    K,
    W0,
    Wp0,
    V0,
    Vp0,
    G,
    Z,
    /// A SYMORO key this crate does not use (`GAM`, the joint torques; `Dimension`).
    Ignored,
}

impl Key {
    /// The key named `name`, in any case.
    pub(crate) fn lookup(name: &str) -> Option<Key> {
        let lower = name.to_ascii_lowercase();
        let key = match lower.as_str() {
            "nf" => Key::Nf,
            "nl" => Key::Nl,
            "nj" => Key::Nj,
            "type" => Key::Type,
            "is_mobile" => Key::IsMobile,
            "is_floating" => Key::IsFloating,
            "robotname" => Key::Name,
            "ant" => Key::Frame(FrameKey::Ant),
            "sigma" => Key::Frame(FrameKey::Sigma),
            "mu" => Key::Frame(FrameKey::Mu),
            "gamma" => Key::Frame(FrameKey::Gamma),
            "b" => Key::Frame(FrameKey::B),
            "alpha" => Key::Frame(FrameKey::Alpha),
            "d" => Key::Frame(FrameKey::D),
            "theta" => Key::Frame(FrameKey::Theta),
            "r" => Key::Frame(FrameKey::R),
            "qp" => Key::Qp,
            "qdp" => Key::Qdp,
            "eta" => Key::Eta,
            "k" => Key::K,
            "w0" => Key::W0,
            "wp0" => Key::Wp0,
            "v0" => Key::V0,
            "vp0" => Key::Vp0,
            "g" => Key::G,
            "z" => Key::Z,
            "gam" | "dimension" => Key::Ignored,
            _ => return DYNAMIC_KEYS.iter().position(|k| k.eq_ignore_ascii_case(name)).map(Key::Link),
        };
        Some(key)
    }
}

/// The list of keys, for hints.
pub(crate) const KNOWN_KEYS: &str = "NF, NL, NJ, Type, Ant, Sigma, Mu, gamma, B, Alpha, d, Theta, R, \
XX … CZ, QP, QDP, W0, WP0, V0, VP0, Z, G, and OpenSYMORO's is_mobile, is_floating, eta, k";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_insensitive() {
        assert_eq!(Key::lookup("Alpha"), Key::lookup("alpha"));
        assert_eq!(Key::lookup("R"), Some(Key::Frame(FrameKey::R)));
        assert_eq!(Key::lookup("fv"), Some(Key::Link(11)));
        assert_eq!(Key::lookup("M"), Some(Key::Link(9)));
        assert_eq!(Key::lookup("Mu"), Some(Key::Frame(FrameKey::Mu)));
        assert_eq!(Key::lookup("GAM"), Some(Key::Ignored));
        assert_eq!(Key::lookup("foo"), None);
    }
}
