//! The user's choices that shape every generated model.

/// How sines and cosines of sums of joint angles are written.
///
/// Where consecutive joint axes are parallel (α = 0, as joints 2 and 3 of the RX-90), products
/// such as C2·C3 − S2·S3 appear; the guide's customized form writes them C23 = cos(θ2 + θ3)
/// (one cosine instead of two products and a sum).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum AngleSums {
    /// `C2·C3 − S2·S3 → C23`, `S2·C3 + C2·S3 → S23` (and sums of three or more angles), as
    /// each product is built. Never changes a value.
    #[default]
    Contracted,
    /// The products of each joint's sine and cosine, as (1.3) multiplies them.
    Expanded,
}

/// The options of the model generators.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ModelOptions {
    /// Contract or expand sines and cosines of sums of angles.
    pub angle_sums: AngleSums,
}
