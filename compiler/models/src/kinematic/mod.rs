//! The kinematic models (guide 2.3–2.6, 5.6): Jacobians, their determinants and inverses,
//! link velocities and accelerations, and JpQp.

pub mod accelerations;
pub mod determinant;
pub mod inverse;
pub mod jacobian;
pub mod jpqp;
pub mod velocities;
