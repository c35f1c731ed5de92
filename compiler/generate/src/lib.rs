//! Where a model's result meets the emitters: the one conversion of each kind of
//! `robotc_models` result into what `robotc_codegen` emits, shared by the command line
//! (`robotc model`, `robotc build`), the IDE's code lenses and the tests.
//!
//! - [`listing`]: a [`robotc_models::ModelListing`] (every model but the closed-form inverse
//!   geometric ones) as a [`robotc_codegen::Listing`], with the robot's joints for the
//!   controller formats, and its files;
//! - [`igm`]: the inverse geometric models (guide 2.3): the method's choice, a
//!   [`robotc_models::inverse_geometric::ClosedForm`] as a [`robotc_codegen::igm::Program`], and
//!   its files.
//!
//! Invariants:
//! - it knows no files, no LSP, no salsa, no command line: inputs are a robot's IR and model
//!   results, outputs are `(file name, text)` pairs and operation counts, errors are messages;
//! - it decides nothing about the models nor the emitted text: it carries fields across, field
//!   by field, so that whoever generates a model writes the same bytes.

pub mod igm;
pub mod listing;
