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

pub mod xml;
pub mod docs;
pub mod ffi;
