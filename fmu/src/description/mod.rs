//! `modelDescription.xml`, generated from a model's declaration (FMI 2.0.5, chapters 2.2 and 4.3).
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
//! checks), `structure` (`ModelStructure`), `units`, `guid`, `model_description` and `fmi3`
//! (the renderings of FMI 2.0 and FMI 3.0), `sections` (what both renderings write alike) and
//! `writer` (the one XML writer, which the documentation and the packager's SSP files use
//! too). Everything is re-exported here.

mod check;
mod fmi3;
mod guid;
mod model_description;
mod rules;
mod sections;
mod structure;
mod units;
mod writer;

pub use check::DeclarationError;
pub use fmi3::{describe_fmi3, instantiation_token, model_description_fmi3, GENERATION_TOOL_FMI3};
pub use model_description::{describe, model_description, try_model_description};
pub use model_description::{describe_guid, guid};
pub use rules::{
    allowed_initials, causality_name, combination_allowed, default_initial, effective_initial,
    has_start, initial_name, start_text, type_name, variability_name, written_initial,
};
pub use structure::{model_structure, ModelStructure, Unknown};
pub use units::{base_unit, BaseUnit, UNITS};
pub use writer::{attr, attr_opt, escape, real};

/// The `generationTool` attribute. It carries no version on purpose: the GUID hashes the whole
/// description, and a new release of the tool alone must not change a model's GUID.
pub const GENERATION_TOOL: &str = "fmu (the FMI 2.0 layer of this workspace)";

/// The log categories every FMU of this layer declares, as `(name, description)`: the ones
/// the C functions log with.
pub use crate::logging::LOG_CATEGORIES;
