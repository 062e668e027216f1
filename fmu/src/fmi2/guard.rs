//! The one guard every call goes through, and the pointer helpers of the C functions.
//!
//! The guard checks the instance pointer (null, tag), checks the call against the state table
//! ([`super::state`]), runs the body under `catch_unwind`, and turns a failure into an
//! `fmi2Status` with a log line naming the function. (The fast paths of [`super::hot`] make
//! the same checks ahead of it; anything they refuse takes the guard's way, with its messages.)

use super::c::*;
use super::hot;
use super::instance::Instance;
use super::state::{self, Call, Interface, State};
use crate::logging::Category;
use crate::model::Model;
use crate::status::{error, Fail, FmiResult};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Runs `body` on a checked instance and turns the outcome into an `fmi2Status`: the one
/// place where statuses are made.
///
/// The success path is a tag check, the state table's bit test, one byte for the call trace and
/// the body under one `catch_unwind`; everything that reports (a refusal, a failure, a panic,
/// the trace) is in `#[cold]` functions, each under its own `catch_unwind`, so that a panic
/// while reporting is `fmi2Fatal` (nothing is left to report it with but the status).
#[inline(always)]
pub(super) unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    // SAFETY: see the module's pointer rules.
    let Some(inst) = (unsafe { hot::instance::<M>(c) }) else {
        // Nothing to log with: a null or foreign `c` has no logger.
        return fmi2Status_fmi2Error;
    };
    let status = if !call.allows(inst.sim.state) || !call.serves(inst.interface) {
        refused(inst, call)
    } else {
        // Only the status crosses the `catch_unwind` (a `Result` with a `String` inside would
        // go through memory on the success path); `failed` catches its own panics.
        let body = move |inst: &mut Instance<M>| match body(&mut *inst) {
            Ok(res) => res.status(),
            Err(fail) => failed(inst, call, fail),
        };
        if inst.logger.settings.traces_calls() && trace_panicked(inst, call) {
            // Nothing is left to report it with but the status.
            fmi2Status_fmi2Fatal
        } else {
            run(inst, call, body)
        }
    };
    inst.retag();
    status
}

/// The body under `catch_unwind`; a panic is reported by [`panicked`].
#[inline(always)]
fn run<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    let this = &mut *inst;
    match catch_unwind(AssertUnwindSafe(move || body(this))) {
        Ok(status) => status,
        Err(payload) => panicked(inst, call, payload),
    }
}

/// A call the state table refuses.
#[cold]
#[inline(never)]
fn refused<M: Model>(inst: &mut Instance<M>, call: &Call) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        let fail = refusal(inst.sim.state, inst.interface, call);
        report(inst, call.name, &fail)
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
}

/// Why `call` is refused in `state` of an instance of `interface` (the table does not allow
/// it there, or the function is of the other interface).
fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
    if state == State::Fatal {
        return Fail::Fatal("not allowed in state fatal (only fmi2FreeInstance is)".into());
    }
    if !call.serves(interface) {
        return Fail::Error(format!(
            "not a function of this instance's interface (it was instantiated as {})",
            interface.type_name()
        ));
    }
    Fail::Error(format!(
        "not allowed in state {} (expected one of: {})",
        state.name(),
        call.allowed_names()
    ))
}

/// The `logAll` trace of a call; true if logging it panicked.
#[cold]
#[inline(never)]
fn trace_panicked<M: Model>(inst: &Instance<M>, call: &Call) -> bool {
    catch_unwind(AssertUnwindSafe(|| {
        inst.log(Category::All, || format!("{} called", call.name));
    }))
    .is_err()
}

/// A body that returned a failure.
#[cold]
#[inline(never)]
pub(super) fn failed<M: Model>(inst: &mut Instance<M>, call: &Call, fail: Fail) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| report(inst, call.name, &fail)))
        .unwrap_or(fmi2Status_fmi2Fatal)
}

/// A body that panicked.
#[cold]
#[inline(never)]
pub(super) fn panicked<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    payload: Box<dyn std::any::Any + Send>,
) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        let fatal = *call == state::RESET || *call == state::SET_FMU_STATE;
        let fail = panic_fail(&*payload, fatal);
        drop(payload);
        report(inst, call.name, &fail)
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
}

/// The failure of a body that panicked: fatal where the instance may be half reset or half
/// restored, an error elsewhere.
pub(crate) fn panic_fail(payload: &(dyn std::any::Any + Send), fatal: bool) -> Fail {
    let message = format!("internal error (panic: {})", panic_message(payload));
    if fatal {
        Fail::Fatal(message)
    } else {
        Fail::Error(message)
    }
}

/// Turns a failed call of `function` into its status, the same for FMI 2.0 and FMI 3.0: logs
/// `"<function>: <message>"` and moves to the error or fatal state (FMI 2.0.5 section 2.1.3,
/// FMI 3.0.2 section 2.2.3). A discard changes no state here; the step functions move to
/// their failed state themselves.
pub(crate) fn report<M: Model>(inst: &mut Instance<M>, function: &str, fail: &Fail) -> fmi2Status {
    let category = match fail {
        Fail::Discard(_) => Category::StatusDiscard,
        Fail::Error(_) => Category::StatusError,
        Fail::Fatal(_) => Category::StatusFatal,
    };
    inst.log(category, || format!("{function}: {}", fail.message()));
    match fail {
        Fail::Discard(_) => {}
        Fail::Error(_) => {
            if inst.sim.state != State::Fatal {
                inst.sim.state = State::Error;
            }
        }
        Fail::Fatal(_) => inst.sim.state = State::Fatal,
    }
    fail.status()
}

/// The text of a panic's payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// The longest array of `T` and `V` elements that fits in memory.
pub(crate) const fn max_len<T, V>() -> usize {
    let (t, v) = (std::mem::size_of::<T>(), std::mem::size_of::<V>());
    let size = if t > v { t } else { v };
    isize::MAX as usize / if size == 0 { 1 } else { size }
}

/// The array `ptr[0..n]`; NULL is fine for `n == 0` and refused otherwise.
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return error!("{what} is NULL but its length is {n}");
    }
    if n > max_len::<T, T>() {
        return error!("{what} has an impossible length {n}");
    }
    // SAFETY: non-null; the host promises `n` valid elements (module pointer rules).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The writable array `ptr[0..n]`, with the rules of [`slice`].
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    // The checks of `slice`, whose empty slice is not the writable one.
    if n == 0 {
        return Ok(&mut []);
    }
    unsafe { slice(ptr, n, what) }?;
    // SAFETY: non-null; the host promises `n` valid, writable elements it does not alias.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The value behind an out-pointer, refused when NULL.
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> FmiResult<&'a mut T> {
    // SAFETY: the host promises a valid pointer when it is non-null.
    match unsafe { ptr.as_mut() } {
        Some(r) => Ok(r),
        None => error!("{what} is NULL"),
    }
}
