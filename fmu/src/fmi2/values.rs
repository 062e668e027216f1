//! Getting and setting values (FMI 2.0.5 section 2.1.7). The fast paths of `fmi2GetReal` and
//! `fmi2SetReal` are in `hot`, which falls back to [`get_real_guarded`] and
//! [`set_real_guarded`] here.

use super::c::*;
use super::guard::{guard, slice, slice_mut};
use super::instance::Instance;
use super::state;
use crate::model::Model;

/// `fmi2GetReal` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
pub(super) unsafe extern "C" fn get_real_guarded<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_REAL, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            inst.get_real(vrs, out)
        })
    }
}

pub(super) unsafe fn get_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_INTEGER, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            inst.get_integer(vrs, out)
        })
    }
}

/// Booleans are `fmi2True` (1) or `fmi2False` (0).
pub(super) unsafe fn get_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_BOOLEAN, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            let mut flags = vec![false; vrs.len()];
            let res = inst.get_boolean(vrs, &mut flags)?;
            for (o, f) in out.iter_mut().zip(flags) {
                *o = if f { fmi2True } else { fmi2False };
            }
            Ok(res)
        })
    }
}

/// The layer's models have no String variables: any value reference is refused.
pub(super) unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_STRING, |_| {
            let vrs = slice(vr, nvr, "vr[]")?;
            slice_mut(value, nvr, "value[]")?;
            Instance::<M>::check_strings(vrs)
        })
    }
}

/// `fmi2SetReal` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
pub(super) unsafe extern "C" fn set_real_guarded<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_REAL, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let values = slice(value, nvr, "value[]")?;
            inst.set_real(vrs, values)
        })
    }
}

/// Sets integers and enumerations (an enumeration value must be one of its type's items).
pub(super) unsafe fn set_integer<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_INTEGER, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let values = slice(value, nvr, "value[]")?;
            inst.set_integer(vrs, values)
        })
    }
}

/// Any non-zero `fmi2Boolean` is true, as in C; it is stored as 1.
pub(super) unsafe fn set_boolean<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_BOOLEAN, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let values = slice(value, nvr, "value[]")?;
            let flags: Vec<bool> = values.iter().map(|&b| b != fmi2False).collect();
            inst.set_boolean(vrs, &flags)
        })
    }
}

pub(super) unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_STRING, |_| {
            let vrs = slice(vr, nvr, "vr[]")?;
            slice(value, nvr, "value[]")?;
            Instance::<M>::check_strings(vrs)
        })
    }
}
