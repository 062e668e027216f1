//! Co-simulation (FMI 2.0.5 chapter 4): the checked step (section 4.2.2; its fast path is in
//! `hot`), cancelling, and the status queries (section 4.2.3).

use super::c::*;
use super::guard::{guard, out};
use super::state::{self, State};
use crate::model::Model;
use crate::status::{error, Fail, FmiResult, Res};

/// `fmi2DoStep` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
pub(super) unsafe extern "C" fn do_step_guarded<M: Model>(
    c: fmi2Component,
    tc: f64,
    h: f64,
) -> fmi2Status {
    unsafe { guard::<M>(c, &state::DO_STEP, move |inst| inst.do_step(tc, h)) }
}

/// `fmi2CancelStep`: only allowed in stepInProgress, which this FMU never enters (it never
/// returns `fmi2Pending`), so the state table always refuses it.
pub(super) unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::CANCEL_STEP, |_| {
            error!("no asynchronous step to cancel (fmi2DoStep never returns fmi2Pending)")
        })
    }
}

#[allow(non_upper_case_globals)] // The C names of the kinds.
fn status_kind_name(kind: fmi2StatusKind) -> Option<&'static str> {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => Some("fmi2DoStepStatus"),
        fmi2StatusKind_fmi2PendingStatus => Some("fmi2PendingStatus"),
        fmi2StatusKind_fmi2LastSuccessfulTime => Some("fmi2LastSuccessfulTime"),
        fmi2StatusKind_fmi2Terminated => Some("fmi2Terminated"),
        _ => None,
    }
}

/// `fmi2Discard` for a status this FMU cannot give (section 2.1.3: "fmi2Discard is returned
/// also if the slave is not able to return the required status information"; section 4.2.3);
/// `fmi2Error` for a kind that does not exist.
fn no_status(kind: fmi2StatusKind, of_type: &str) -> FmiResult {
    match status_kind_name(kind) {
        Some(name) => Err(Fail::Discard(format!(
            "{name} has no {of_type} value for this FMU (fmi2DoStep never returns fmi2Pending)"
        ))),
        None => error!("unknown fmi2StatusKind {kind} (expected 0 to 3)"),
    }
}

/// `fmi2GetStatus`: no kind has a value, since no step is ever pending.
pub(super) unsafe fn get_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_STATUS, |_| {
            out(value, "value")?;
            no_status(s, "fmi2Status")
        })
    }
}

/// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last completed step.
pub(super) unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_REAL_STATUS, |inst| {
            let value = out(value, "value")?;
            if s == fmi2StatusKind_fmi2LastSuccessfulTime {
                *value = inst.sim.last_successful_time;
                return Ok(Res::Ok);
            }
            no_status(s, "Real")
        })
    }
}

pub(super) unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_INTEGER_STATUS, |_| {
            out(value, "value")?;
            no_status(s, "Integer")
        })
    }
}

/// `fmi2GetBooleanStatus(fmi2Terminated)`: true after a discarded step (section 4.2.3: the
/// slave wants to end the simulation at `fmi2LastSuccessfulTime`), since a model discards only
/// when it cannot go on from there; false otherwise.
pub(super) unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_BOOLEAN_STATUS, |inst| {
            let value = out(value, "value")?;
            if s == fmi2StatusKind_fmi2Terminated {
                *value = if inst.sim.state == State::StepFailed {
                    fmi2True
                } else {
                    fmi2False
                };
                return Ok(Res::Ok);
            }
            no_status(s, "Boolean")
        })
    }
}

pub(super) unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_STRING_STATUS, |_| {
            out(value, "value")?;
            no_status(s, "String")
        })
    }
}
