//! The one guard every call of either version goes through, and the pointer helpers of the C
//! functions.
//!
//! The guard checks the instance pointer (null, alignment, the version's tag), checks the
//! call against the state table ([`super::state`]) and the instance's interface, runs the
//! body under `catch_unwind`, and turns a failure into a status with a log line naming the
//! function. A hot call's cheap accept test runs inside it, first ([`checked_or`]), and
//! `fmi2DoStep`'s in [`Instance::do_step`].

use super::c::*;
use super::fmu_state::fnv1a;
use super::instance::Instance;
use super::state::{Call, Interface, State};
use crate::logging::Category;
use crate::model::Model;
use crate::status::{Fail, FmiResult};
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

/// A version's words for why a call is refused in a state of an instance of an interface.
pub(crate) type Refusal = fn(State, Interface, &Call) -> Fail;

/// Runs `body` on a checked FMI 2.0 instance (see [`checked`]).
#[inline(always)]
pub(super) unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { checked(c, const { instance_tag::<M>() }, call, refusal, body) }
}

/// [`guard`] with a cheap accept test (see [`checked_or`]).
#[inline(always)]
pub(super) unsafe fn guard_or<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    accept: impl FnOnce(&mut Instance<M>) -> bool,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe {
        checked_or(
            c,
            const { instance_tag::<M>() },
            (call, refusal),
            accept,
            body,
        )
    }
}

/// Runs `body` on the instance behind `c` if it has `tag` and `call` is allowed in its state
/// and interface (else the report of `refusal`), and turns the outcome into a status (FMI 2.0's
/// and FMI 3.0's have the same values): the one place where statuses are made.
#[inline(always)]
pub(crate) unsafe fn checked<M: Model>(
    c: *mut c_void,
    tag: u64,
    call: &'static Call,
    refusal: Refusal,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { checked_or(c, tag, (call, refusal), |_| false, body) }
}

/// [`checked`] with a cheap accept test: `accept` runs first on an instance whose state and
/// interface allow the call, outside `catch_unwind` (it must not panic: no model code), and
/// answers `OK` if it did the call; anything it refuses takes `body`, with every check and
/// message.
///
/// The way to `accept` is the tag check, the state table's bit test, the interface's bit test
/// and one byte for the call trace; everything else (the body under `catch_unwind`, a refusal,
/// the trace, a failure, a panic) is out of line, the reports in `#[cold]` functions, each
/// under its own `catch_unwind`, so that a panic while reporting is fatal.
#[inline(always)]
pub(crate) unsafe fn checked_or<M: Model>(
    c: *mut c_void,
    tag: u64,
    (call, refusal): (&'static Call, Refusal),
    accept: impl FnOnce(&mut Instance<M>) -> bool,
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
    if inst.logger.settings.traces_calls() {
        return traced(inst, call, body);
    }
    if accept(inst) {
        return fmi2Status_fmi2OK;
    }
    run(inst, call, body)
}

/// The body under `catch_unwind`. Only the status crosses it (a `Result` with a `String`
/// inside would go through memory); `failed` catches its own panics.
#[inline(never)]
fn run<M: Model>(
    inst: &mut Instance<M>,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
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

/// A call with the `logAll` trace: the trace, then the body.
#[cold]
#[inline(never)]
fn traced<M: Model>(
    inst: &mut Instance<M>,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    let logged = catch_unwind(AssertUnwindSafe(|| {
        inst.log(Category::All, || format!("{} called", call.name));
    }));
    match logged {
        Ok(()) => run(inst, call, body),
        // Nothing is left to report it with but the status.
        Err(_) => fmi2Status_fmi2Fatal,
    }
}

/// A call the state table refuses, with the version's words for why.
#[cold]
#[inline(never)]
fn refused<M: Model>(inst: &mut Instance<M>, call: &Call, refusal: Refusal) -> fmi2Status {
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

/// The array `ptr[0..n]`; NULL is fine for `n == 0` and refused otherwise. The cheap accept
/// test first, the message only for a refused array.
#[inline(always)]
pub(crate) unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n != 0 && !ptr.is_null() && n <= max_len::<T, T>() {
        // SAFETY: non-null; the host promises `n` valid elements (module pointer rules).
        return Ok(unsafe { std::slice::from_raw_parts(ptr, n) });
    }
    if n == 0 {
        return Ok(&[]);
    }
    Err(bad_array(what, n, ptr.is_null()))
}

/// The writable array `ptr[0..n]`, with the rules of [`slice`].
#[inline(always)]
pub(crate) unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n != 0 && !ptr.is_null() && n <= max_len::<T, T>() {
        // SAFETY: non-null; the host promises `n` valid, writable elements it does not alias.
        return Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) });
    }
    if n == 0 {
        return Ok(&mut []);
    }
    Err(bad_array(what, n, ptr.is_null()))
}

/// Why the array `what` of length `n > 0` is refused.
#[cold]
#[inline(never)]
fn bad_array(what: &str, n: usize, null: bool) -> Fail {
    Fail::Error(if null {
        format!("{what} is NULL but its length is {n}")
    } else {
        format!("{what} has an impossible length {n}")
    })
}

/// The value behind an out-pointer, refused when NULL.
#[inline(always)]
pub(crate) unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> FmiResult<&'a mut T> {
    // SAFETY: the host promises a valid pointer when it is non-null.
    match unsafe { ptr.as_mut() } {
        Some(r) => Ok(r),
        None => Err(null_pointer(what)),
    }
}

#[cold]
#[inline(never)]
fn null_pointer(what: &str) -> Fail {
    Fail::Error(format!("{what} is NULL"))
}
