//! The FMI 2.0 and FMI 3.0 layer every model of this project shares: co-simulation for every
//! model, Model Exchange beside it, in both versions, for a model that offers it
//! (`Capabilities::model_exchange`, [`Model::evaluate`]).
//!
//! A model crate declares its variables once ([`variables!`]) and implements [`Model`] in plain
//! safe Rust; a one-line FMU crate calls [`export_fmu!`] for it. This crate owns every
//! `extern "C"` function, every `unsafe` block, the FMI state machine, logging, FMU state and
//! the model description.
//!
//! # Where things are
//! - [`core`]: what both versions share, named by meaning and generic over the version's
//!   [`core::Api`]: the instance and its semantics, the states, the one guard, FMU states and
//!   Model Exchange; [`state`] and [`fmu_state`] are re-exported here.
//! - [`fmi2`], [`fmi3`]: the adapters, each with its C types, its state table, its C functions
//!   (plain generic functions, `fmu::fmi2::fmi2DoStep::<M>`) and its words for the core;
//!   `fmi2`'s C types are [`c`]. Neither imports the other; the core imports neither.
//! - [`export_fmu!`]: the `#[no_mangle]` one-line forwards of both versions, which the
//!   attribute `#[fmu_macros::exports]` writes from the C functions' own signatures.
//! - [`description`] (also [`xml`]): `modelDescription.xml` from a declaration, the checks of
//!   the declaration, the rules of section 2.2.7, units, the GUID and the one XML writer.
//! - [`docs`]: the HTML documentation and the README's variable tables.
//! - [`logging`]: the host's logger, [`LOG_CATEGORIES`] and the logging policy.
//! - [`status`]: `Result<Res, Fail>` inside, the C status only at the boundary.
//!
//! # Policies
//! - Every `fmi2Error` moves the instance to the error state, every `fmi2Fatal` to fatal
//!   (section 2.1.3); a call the state table refuses is `fmi2Error` (`fmi2Fatal` in fatal) with
//!   "`<function>`: not allowed in state `<state>`". `fmi2Terminate` is refused after an error.
//! - `fmi2Discard` comes only from `fmi2DoStep` (then stepFailed) and from status queries that
//!   have no value (nothing is ever pending); it changes no state otherwise.
//! - A panic is caught and reported as `fmi2Error` (the instance alone is affected, and every
//!   way out of the error state replaces all of its data); as `fmi2Fatal` during `fmi2Reset` or
//!   `fmi2SetFMUstate`; as NULL from `fmi2Instantiate`.
//! - Stricter than the standard, on purpose: outputs are never settable; a set outside a
//!   variable's `min`/`max`, a non-finite Real or a non-item enumeration value is refused
//!   (`fmi2Error`, nothing of that call stored).
//! - Logging: error and fatal messages always reach the host's logger; everything else only
//!   with debug logging on and the category enabled (see [`logging`]).
//! - `fmi2Reset`: start values, a new model, no experiment, and the logging settings that
//!   `fmi2Instantiate` was given.
//! - No global mutable state in this layer: instances are independent and `Send`.

mod model;
mod var;

pub use model::{
    Capabilities, DefaultExperiment, InputDerivatives, Model, ModelError, ModelInfo, ModelResult,
    Step, Values,
};
pub use var::{Causality, Dependencies, EnumType, Initial, Kind, Variability, Variable};

pub mod core;
pub mod description;
pub mod docs;
pub mod fmi2;
pub mod fmi3;
pub mod logging;
pub mod status;
pub mod version;

pub use core::{fmu_state, state};
pub use description as xml;
pub use fmi2::c;

pub use logging::LOG_CATEGORIES;
pub use version::Fmi;

/// Exports every FMI 2.0 function (co-simulation and Model Exchange: `fmi2Instantiate` refuses
/// `fmi2ModelExchange` unless the model offers it) and every FMI 3.0 function for model type
/// `$model`, with the standards' C names and signatures: the `#[no_mangle]` one-line forwards
/// that `#[fmu_macros::exports]` writes from the functions of [`fmi2`] and [`fmi3`]. Call it
/// once, at the root of the model's one-line FMU crate (`crate-type = ["cdylib"]`):
/// `fmu::export_fmu!(my_model::MyModel);`. Only that crate calls it, so the model crate stays
/// a plain library that any binary can link beside other models.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::__fmi2_exports!($model);
        $crate::__fmi3_exports!($model);
    };
}
