//! Reliability checks of the project's FMUs.
//!
//! - [`harness`]: the FMI call-sequence interpreter that the `cargo fuzz` targets (`fuzz/`) and
//!   the stable corpus replay (`tests/corpus.rs`) share: `run::<M>(bytes)` drives a model
//!   through the generic C functions of [`fmu::fmi2`] and checks invariants after every call.
//! - [`sink`]: a host-side logger (a small C variadic function, `src/logger.c`) that records
//!   what an instance logs, or only counts it.
//!
//! This crate is generic over [`fmu::Model`] and links no model: the two model crates export
//! the same `fmi2*` symbols, so each test binary (and each fuzz target) links one of them.
#![allow(clippy::missing_safety_doc)]

pub mod harness;
pub mod host;
pub mod load;
pub mod sink;

use fmu::c::{fmi2CallbackFunctions, fmi2ComponentEnvironment};
use fmu::Model;
use std::ffi::CString;

/// The GUID the model description of `M` carries, as the host passes it to `fmi2Instantiate`.
#[must_use]
pub fn guid<M: Model>() -> CString {
    CString::new(fmu::xml::guid::<M>()).unwrap_or_default()
}

/// Callbacks with the recording logger and `env` as `componentEnvironment` (no memory
/// functions: the FMUs declare `canNotUseMemoryManagementFunctions`).
#[must_use]
pub fn callbacks(env: fmi2ComponentEnvironment, logger: bool) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: if logger {
            Some(sink::reliability_logger)
        } else {
            None
        },
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env,
    }
}
