//! The FMI 3.0 C types (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`), with the names of the
//! standard's headers, written out for the reason of `fmi2::c`; `tests/abi.rs`
//! proves them and every exported function's type equal to `fmi-sys`'s.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use crate::core::c::{c_enums, c_types};
pub use std::os::raw::c_char;
use std::os::raw::{c_uint, c_void};

c_types! {
    fmi3Instance = *mut c_void, fmi3InstanceEnvironment = *mut c_void, fmi3FMUState = *mut c_void,
    fmi3ValueReference = u32, fmi3Float32 = f32, fmi3Float64 = f64, fmi3Int8 = i8, fmi3UInt8 = u8,
    fmi3Int16 = i16, fmi3UInt16 = u16, fmi3Int32 = i32, fmi3UInt32 = u32, fmi3Int64 = i64,
    fmi3UInt64 = u64, fmi3Boolean = bool, fmi3Char = c_char, fmi3String = *const fmi3Char,
    fmi3Byte = u8, fmi3Binary = *const fmi3Byte, fmi3Clock = bool,
}

/// The value-reference arrays of the functions (a shorthand of this layer, not of the headers).
pub type Vr = *const fmi3ValueReference;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;

c_enums! {
    fmi3Status {
        fmi3Status_fmi3OK
        fmi3Status_fmi3Warning
        fmi3Status_fmi3Discard
        fmi3Status_fmi3Error
        fmi3Status_fmi3Fatal
    }
    fmi3DependencyKind {
        fmi3DependencyKind_fmi3Independent
        fmi3DependencyKind_fmi3Constant
        fmi3DependencyKind_fmi3Fixed
        fmi3DependencyKind_fmi3Tunable
        fmi3DependencyKind_fmi3Discrete
        fmi3DependencyKind_fmi3Dependent
    }
    fmi3IntervalQualifier {}
}

// The callbacks.
pub type fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        status: fmi3Status,
        category: fmi3String,
        message: fmi3String,
    ),
>;
pub type fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment)>;
pub type fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instanceEnvironment: fmi3InstanceEnvironment,
        intermediateUpdateTime: fmi3Float64,
        intermediateVariableSetRequested: fmi3Boolean,
        intermediateVariableGetAllowed: fmi3Boolean,
        intermediateStepFinished: fmi3Boolean,
        canReturnEarly: fmi3Boolean,
        earlyReturnRequested: *mut fmi3Boolean,
        earlyReturnTime: *mut fmi3Float64,
    ),
>;
pub type fmi3LockPreemptionCallback = Option<unsafe extern "C" fn()>;
pub type fmi3UnlockPreemptionCallback = Option<unsafe extern "C" fn()>;

// The core's statuses are these.
const _: () =
    assert!(fmi3Status_fmi3OK == crate::status::OK && fmi3Status_fmi3Fatal == crate::status::FATAL);
