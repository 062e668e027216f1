//! `modelDescription.xml` of FMI 2.0 (FMI 2.0.5 chapters 2.2 and 4.3) and FMI 3.0, generated from
//! a model's declaration.
//!
//! The declaration is checked while it is described: every rule of the standard that a
//! declaration can break (section 2.2.7's table of causality, variability and initial, which
//! variables need a start value, dependencies on knowns only, enumeration starts that are items,
//! units this layer knows) is a [`DeclarationError`] that names the variable. This runs when the
//! model description is written or packaged, and in tests, never silently.
//!
//! Dependencies come from the declaration: a variable's `output_dependencies` are its entry in
//! `Outputs` (and, for a state derivative, in `Derivatives`); its `initial_dependencies` its
//! entry in `InitialUnknowns`. Which variables are listed is not declared but follows from the
//! standard's rules; giving dependencies to a variable that is not listed is an error.
//!
//! The output is byte-deterministic (no date, no random GUID), so the committed
//! `modelDescription/*.xml` can be compared with what the declaration generates.
//!
//! By concern: `rules` (section 2.2.7 and the standard's names), `check` (the declaration's
//! checks), `structure` (`ModelStructure`), `units`, `render` (FMI 2.0's and FMI 3.0's
//! `modelDescription.xml`, GUID and instantiation token) and `writer` (the one XML writer, which
//! the documentation and the packager's SSP files use too). What the layer, the
//! documentation, the tools and the tests use is re-exported here.

mod check;
mod render;
mod rules;
mod structure;
mod units;
mod writer;

pub use check::DeclarationError;
pub use render::{describe, guid, identity, instantiation_token, model_description};
pub use rules::{bound_text, causality_name, effective_initial, initial_name, start_text};
pub use rules::{type_name, variability_name};
pub use structure::{model_structure, ModelStructure, Unknown};
pub use units::{base_unit, BaseUnit, UNITS};
pub use writer::{attr, escape, real};
