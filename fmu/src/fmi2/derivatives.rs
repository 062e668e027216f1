//! Derivatives: directional derivatives (FMI 2.0.5 section 2.1.9), input and output
//! derivatives of co-simulation (section 4.2.1).

use super::c::*;
use super::guard::{guard, slice, slice_mut};
use super::state;
use crate::model::Model;

/// `fmi2GetDirectionalDerivative`: `dvUnknown = J dvKnown` from the model's partial
/// derivatives; `fmi2Error` unless the model provides directional derivatives.
pub(super) unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    v_unknown_ref: *const fmi2ValueReference,
    n_unknown: usize,
    v_known_ref: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_DIRECTIONAL_DERIVATIVE, |inst| {
            let unknowns = slice(v_unknown_ref, n_unknown, "vUnknown_ref[]")?;
            let knowns = slice(v_known_ref, n_known, "vKnown_ref[]")?;
            let dv_known = slice(dv_known, n_known, "dvKnown[]")?;
            let dv_unknown = slice_mut(dv_unknown, n_unknown, "dvUnknown[]")?;
            inst.get_directional_derivative(unknowns, knowns, dv_known, dv_unknown)
        })
    }
}

pub(super) unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_REAL_INPUT_DERIVATIVES, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let orders = slice(order, nvr, "order[]")?;
            let values = slice(value, nvr, "value[]")?;
            inst.set_input_derivatives(vrs, orders, values)
        })
    }
}

pub(super) unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_REAL_OUTPUT_DERIVATIVES, |inst| {
            let vrs = slice(vr, nvr, "vr[]")?;
            let orders = slice(order, nvr, "order[]")?;
            let out = slice_mut(value, nvr, "value[]")?;
            inst.get_output_derivatives(vrs, orders, out)
        })
    }
}
