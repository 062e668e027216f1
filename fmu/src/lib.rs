//! The FMI 2.0 co-simulation layer every model of this project shares.
//!
//! A model crate declares its variables once ([`variables!`]) and implements [`Model`] in plain
//! safe Rust; a one-line FMU crate calls [`export_fmu!`] for it. This crate owns every `extern "C"` function,
//! every `unsafe` block, the FMI state machine, logging, FMU state and the model description.
//!
//! # Where things are
//! - [`ffi`]: the generic C functions, the one guard every call goes through, `export_fmu!`.
//! - [`state`]: the state table of FMI 2.0.5 section 4.2.4 and the "settable in state" rules.
//! - [`instance`]: one instance in safe Rust (values, model, time, state machine).
//! - [`logging`]: the host's logger, [`LOG_CATEGORIES`] and the logging policy.
//! - [`fmu_state`]: FMU-state snapshots and their checked serialized form.
//! - [`status`]: `Result<Res, Fail>` inside, `fmi2Status` only at the boundary.
//! - [`c`]: the FMI 2.0 C types (the same as `fmi-sys`'s, proven by `tests/abi.rs`).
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
    Capabilities, DefaultExperiment, InputDerivatives, Model, ModelError, ModelInfo, Step, Values,
};
pub use var::{Causality, Dependencies, EnumType, Initial, Kind, Variability, Variable};

pub mod docs;
pub mod ffi;
pub use ffi as fmi2;
pub mod xml;

pub mod c;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod state;
pub mod status;

pub use logging::LOG_CATEGORIES;
