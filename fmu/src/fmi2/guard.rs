//! The one guard every call of either version goes through, and the pointer helpers of the C
//! functions.
//!
//! The guard checks the instance pointer (null, alignment, the version's tag), checks the
//! call against the state table ([`super::state`]) and the instance's interface, runs the
//! body under `catch_unwind`, and turns a failure into a status with a log line naming the
//! function. The cheap accept tests of the hot calls are inside their bodies
//! ([`Instance::do_step`], [`Instance::get_real`], [`Instance::set_real`]).

use super::c::*;
use super::fmu_state::fnv1a;
use super::instance::Instance;
use super::state::{Call, Interface, State};
use crate::logging::Category;
use crate::model::Model;
use crate::status::{error, Fail, FmiResult};
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// Tag at the start of every FMI 2.0 instance of `M`, checked on every call so that a stale or
/// foreign pointer is refused rather than used (a cheap check, not a proof): "FMI2INST" mixed
/// with the model identifier and version, so that an instance of another FMU of this layer in
/// the same process (whose functions have the same names) is refused too.
#[must_use]
pub const fn instance_tag<M: Model>() -> u64 {
    0x464d_4932_494e_5354 // "FMI2INST"
        ^ fnv1a(M::INFO.model_identifier.as_bytes())
        ^ fnv1a(M::INFO.version.as_bytes()).rotate_left(32)
}

/// The instance behind `c`, if `c` is non-null, aligned and starts with `tag` (a version's
/// instance tag).
#[inline(always)]
pub(crate) unsafe fn instance<'a, M: Model>(
    c: *mut c_void,
    tag: u64,
) -> Option<&'a mut Instance<M>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Instance<M>>() != 0 {
        return None;
    }
    // SAFETY: non-null and aligned; the host promises it came from the instantiation. The tag
    // is the first field (`repr(C)`), read before anything else is trusted.
    if unsafe { *(c as *const u64) } != tag {
        return None;
    }
    Some(unsafe { &mut *c.cast::<Instance<M>>() })
}

/// Runs `body` on a checked FMI 2.0 instance (see [`checked`]).
#[inline(always)]
pub(super) unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { checked(c, const { instance_tag::<M>() }, call, refusal, body) }
}

/// Runs `body` on the instance behind `c` if it has `tag` and `call` is allowed in its state
/// and interface (else the report of `refusal`), and turns the outcome into a status (FMI 2.0's
/// and FMI 3.0's have the same values): the one place where statuses are made.
///
/// The success path is the tag check, the state table's bit test, the interface's bit test,
/// one byte for the call trace and the body under one `catch_unwind`; everything that reports
/// (a refusal, a failure, a panic, the trace) is in `#[cold]` functions, each under its own
/// `catch_unwind`, so that a panic while reporting is fatal.
#[inline(always)]
pub(crate) unsafe fn checked<M: Model>(
    c: *mut c_void,
    tag: u64,
    call: &'static Call,
    refusal: fn(State, Interface, &Call) -> Fail,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    // SAFETY: see the module's pointer rules.
    let Some(inst) = (unsafe { instance::<M>(c, tag) }) else {
        // Nothing to log with: a null or foreign `c` has no logger.
        return fmi2Status_fmi2Error;
    };
    if !call.allows(inst.sim.state) || !call.serves(inst.interface) {
        return refused(inst, call, refusal);
    }
    if inst.logger.settings.traces_calls() && trace_panicked(inst, call) {
        return fmi2Status_fmi2Fatal;
    }
    // Only the status crosses the `catch_unwind` (a `Result` with a `String` inside would go
    // through memory on the success path); `failed` catches its own panics.
    let this = &mut *inst;
    let run = move || match body(&mut *this) {
        Ok(res) => res.status(),
        Err(fail) => failed(this, call, fail),
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(status) => status,
        Err(payload) => panicked(inst, call, payload),
    }
}

/// A call the state table refuses, with the version's words for why.
#[cold]
#[inline(never)]
fn refused<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    refusal: fn(State, Interface, &Call) -> Fail,
) -> fmi2Status {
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
fn failed<M: Model>(inst: &mut Instance<M>, call: &Call, fail: Fail) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| report(inst, call.name, &fail)))
        .unwrap_or(fmi2Status_fmi2Fatal)
}

/// A body that panicked: fatal where the instance may be half reset or half restored
/// (`Reset`, `SetFMUstate`), an error elsewhere.
#[cold]
#[inline(never)]
fn panicked<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    payload: Box<dyn std::any::Any + Send>,
) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        let fatal = call.restores;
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
