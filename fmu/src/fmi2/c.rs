//! The FMI 2.0 C types (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), with the names of the
//! standard's headers.
//!
//! These are the definitions `fmi-sys` generates with bindgen from the same headers, written out
//! here instead of re-exported because linking `fmi-sys` into an FMU would also export its
//! `#[no_mangle] callback_log` (part of its importer-side logger), and an FMU must export the
//! `fmi2*` functions only. `tests/abi.rs` proves at compile time that every exported function
//! has exactly `fmi-sys`'s function type, and that [`fmi2CallbackFunctions`] has its layout.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use crate::core::c::{c_enums, c_types};
pub use std::os::raw::c_char;
use std::os::raw::{c_int, c_uint, c_void};

c_types! {
    fmi2Component = *mut c_void, fmi2ComponentEnvironment = *mut c_void, fmi2FMUstate = *mut c_void,
    fmi2ValueReference = c_uint, fmi2Real = f64, fmi2Integer = c_int, fmi2Boolean = c_int,
    fmi2Char = c_char, fmi2String = *const fmi2Char, fmi2Byte = c_char,
}

/// The value-reference arrays of the functions (a shorthand of this layer, not of the headers).
pub type Vr = *const fmi2ValueReference;

pub const fmi2True: fmi2Boolean = 1;
pub const fmi2False: fmi2Boolean = 0;

c_enums! {
    fmi2Status {
        fmi2Status_fmi2OK
        fmi2Status_fmi2Warning
        fmi2Status_fmi2Discard
        fmi2Status_fmi2Error
        fmi2Status_fmi2Fatal
        fmi2Status_fmi2Pending
    }
    fmi2Type { fmi2Type_fmi2ModelExchange fmi2Type_fmi2CoSimulation }
    fmi2StatusKind {
        fmi2StatusKind_fmi2DoStepStatus
        fmi2StatusKind_fmi2PendingStatus
        fmi2StatusKind_fmi2LastSuccessfulTime
        fmi2StatusKind_fmi2Terminated
    }
}

// The callbacks.
/// The host's logger: variadic, `message` is a printf format.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        componentEnvironment: fmi2ComponentEnvironment,
        instanceName: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    ),
>;
pub type fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
pub type fmi2StepFinished = Option<
    unsafe extern "C" fn(componentEnvironment: fmi2ComponentEnvironment, status: fmi2Status),
>;

/// `fmi2CallbackFunctions` (FMI 2.0.5 section 2.1.5).
#[repr(C)]
#[derive(Debug, Copy, Clone)]
pub struct fmi2CallbackFunctions {
    pub logger: fmi2CallbackLogger,
    pub allocateMemory: fmi2CallbackAllocateMemory,
    pub freeMemory: fmi2CallbackFreeMemory,
    pub stepFinished: fmi2StepFinished,
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (FMI 2.0.5 section 3.2.2), filled by `fmi2NewDiscreteStates`.
#[repr(C)]
#[derive(Debug, Copy, Clone, Default, PartialEq)]
pub struct fmi2EventInfo {
    pub newDiscreteStatesNeeded: fmi2Boolean,
    pub terminateSimulation: fmi2Boolean,
    pub nominalsOfContinuousStatesChanged: fmi2Boolean,
    pub valuesOfContinuousStatesChanged: fmi2Boolean,
    pub nextEventTimeDefined: fmi2Boolean,
    pub nextEventTime: fmi2Real,
}

// The core's statuses are these.
const _: () =
    assert!(fmi2Status_fmi2OK == crate::status::OK && fmi2Status_fmi2Fatal == crate::status::FATAL);
