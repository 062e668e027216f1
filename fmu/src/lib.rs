//! The FMI 2.0 co-simulation layer every model of this project shares.
//!
//! A model crate declares its variables once ([`variables!`]), implements [`Model`] in plain
//! safe Rust, and calls [`export_fmu!`] once; this crate owns every `extern "C"` function,
//! every `unsafe` block, the FMI state machine, logging, FMU state and the model description.

mod model;
mod var;

pub use model::{
    Capabilities, DefaultExperiment, InputDerivatives, Model, ModelError, ModelInfo, Step, Values,
};
pub use var::{Causality, Dependencies, EnumType, Initial, Kind, Variability, Variable};

pub mod docs;
pub mod ffi;
pub mod xml;

pub mod c;
pub mod fmu_state;
pub mod instance;
pub mod logging;
pub mod state;
pub mod status;

pub use logging::LOG_CATEGORIES;
