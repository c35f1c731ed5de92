//! Identification (guide 3.5.2, 3.6.3, 4.5, appendices 3 and 5, 5.8): the standard
//! parameters ([`parameters`]), the base inertial parameters, and the identification models.

pub mod base_numeric;
pub mod base_symbolic;
pub mod dynamic_model;
pub mod energy;
pub mod filtered_model;
pub mod parameters;
