//! The one guard every call with an instance goes through, of either version, and the calls
//! that are little more than it: instantiating, freeing, `SetDebugLogging`, FMI 3.0's `DoStep`
//! and the functions of what the FMU does not offer.
//!
//! The guard checks the instance pointer (null, alignment, the version's tag), checks the
//! call against its state-table entry and the instance's interface, runs the body under
//! `catch_unwind`, and turns a failure into a status with a log line naming the function. A hot
//! call's cheap accept test runs inside it, first ([`guard_or`]); `DoStep`'s is in
//! [`Instance::do_step`].

use super::api::{instance_tag, Api};
use super::instance::Instance;
use super::ptr::out;
use super::state::{Call, Interface, State};
use crate::logging::{Category, Logger};
use crate::model::Model;
use crate::status::{Fail, FmiResult, Status, ERROR, FATAL, OK};
use std::ffi::{c_void, CStr};
use std::os::raw::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The instance behind `c`, if `c` is non-null, aligned and starts with the tag of `M` and `V`.
#[inline(always)]
pub(crate) unsafe fn instance<'a, M: Model, V: Api>(
    c: *mut c_void,
) -> Option<&'a mut Instance<M, V>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Instance<M, V>>() != 0 {
        return None;
    }
    // SAFETY: non-null and aligned; the host promises it came from the instantiation. The tag
    // is the first field (`repr(C)`), read before anything else is trusted.
    if unsafe { *(c as *const u64) } != const { instance_tag::<M, V>() } {
        return None;
    }
    Some(unsafe { &mut *c.cast::<Instance<M, V>>() })
}

/// Runs `body` on the instance behind `c` if it is one of `M` and `V` and the function of the
/// state-table entry `call` is allowed in its state and interface (else refused), and turns the
/// outcome into a status (FMI 2.0's and FMI 3.0's have the same values): the one place where
/// statuses are made.
#[inline(always)]
pub(crate) unsafe fn guard<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, body: impl FnOnce(&mut Instance<M, V>) -> FmiResult,
) -> Status {
    unsafe { guard_or(c, call, |_| false, body) }
}

/// [`guard`] with a cheap accept test: `accept` runs first on an instance whose state and
/// interface allow the call, outside `catch_unwind` (it must not panic: no model code), and
/// answers `OK` if it did the call; anything it refuses takes `body`, with every check and
/// message.
///
/// The way to `accept` is the tag check, the state table's bit test, the interface's bit test
/// and one byte for the call trace; everything else (the body under `catch_unwind`, a refusal,
/// the trace, a failure, a panic) is out of line, the reports in the one `#[cold]` function
/// `report`, under its own `catch_unwind`, so that a panic while reporting is fatal.
#[inline(always)]
pub(crate) unsafe fn guard_or<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, accept: impl FnOnce(&mut Instance<M, V>) -> bool,
    body: impl FnOnce(&mut Instance<M, V>) -> FmiResult,
) -> Status {
    // SAFETY: see the module's pointer rules.
    let Some(inst) = (unsafe { instance::<M, V>(c) }) else {
        // Nothing to log with: a null or foreign `c` has no logger.
        return ERROR;
    };
    if !call.allows(inst.sim.state) || !call.serves(inst.interface) {
        return report(inst, call.name, |inst| refusal(inst, call));
    }
    if inst.logger.settings.traces_calls() {
        return traced(inst, call, body);
    }
    if accept(inst) {
        return OK;
    }
    run(inst, call, body)
}

/// The body under `catch_unwind`. Only the status crosses it (a `Result` with a `String`
/// inside would go through memory); `report` catches its own panics.
#[inline(never)]
fn run<M: Model, V: Api>(
    inst: &mut Instance<M, V>, call: &'static Call,
    body: impl FnOnce(&mut Instance<M, V>) -> FmiResult,
) -> Status {
    let this = &mut *inst;
    let run = move || match body(&mut *this) {
        Ok(res) => res.status(),
        Err(fail) => report(this, call.name, |_| fail),
    };
    // A panic is fatal where the instance may be half reset or half restored (`Reset`,
    // `SetFMUstate`), an error elsewhere.
    catch_unwind(AssertUnwindSafe(run)).unwrap_or_else(|payload| {
        report(inst, call.name, move |_| {
            let message = format!("internal error (panic: {})", panic_message(&*payload));
            drop(payload);
            if call.restores {
                Fail::Fatal(message)
            } else {
                Fail::Error(message)
            }
        })
    })
}

/// A call with the `logAll` trace: the trace, then the body.
#[cold]
#[inline(never)]
fn traced<M: Model, V: Api>(
    inst: &mut Instance<M, V>, call: &'static Call,
    body: impl FnOnce(&mut Instance<M, V>) -> FmiResult,
) -> Status {
    let trace = || inst.logger.log(Category::All, || format!("{} called", call.name));
    // A panic while tracing leaves nothing to report it with but the status.
    match catch_unwind(AssertUnwindSafe(trace)) {
        Ok(()) => run(inst, call, body),
        Err(_) => FATAL,
    }
}

/// Why the state table refuses a call, in the version's words: in fatal, of the other
/// interface, of what the FMU does not offer, or in a state the entry does not allow.
fn refusal<M: Model, V: Api>(inst: &Instance<M, V>, call: &Call) -> Fail {
    let (w, state) = (&V::WORDS, inst.sim.state);
    let why = call.absent.unwrap_or("not a function of this interface");
    if state == State::Fatal {
        let only = w.free_instance;
        Fail::Fatal(format!("not allowed in state fatal (only {only} is)"))
    } else if !call.serves(inst.interface) {
        let as_ = w.instance_of[inst.interface as usize];
        Fail::Error(w.not_served.replace("{as}", as_).replace("{why}", why))
    } else if call.allowed == 0 {
        Fail::Error(w.absent.replace("{state}", V::state_name(state)).replace("{why}", why))
    } else {
        Fail::Error(format!(
            "not allowed in state {} (expected one of: {})",
            V::state_name(state),
            V::state_names(call.allowed)
        ))
    }
}

/// Turns the failure `fail` makes of a call of `function` into its status, the same for FMI
/// 2.0 and FMI 3.0: logs `"<function>: <message>"` and moves to the error or fatal state (FMI
/// 2.0.5 section 2.1.3, FMI 3.0.2 section 2.2.3). A discard changes no state here; the step
/// functions move to their failed state themselves. A panic while reporting is fatal.
#[cold]
#[inline(never)]
fn report<M: Model, V: Api>(
    inst: &mut Instance<M, V>, function: &str, fail: impl FnOnce(&Instance<M, V>) -> Fail,
) -> Status {
    let reported = catch_unwind(AssertUnwindSafe(|| {
        let fail = fail(inst);
        let category = match fail {
            Fail::Discard(_) => Category::StatusDiscard,
            Fail::Error(_) => Category::StatusError,
            Fail::Fatal(_) => Category::StatusFatal,
        };
        inst.logger.log(category, || format!("{function}: {}", fail.message()));
        match fail {
            Fail::Discard(_) => {}
            Fail::Error(_) if inst.sim.state != State::Fatal => inst.sim.state = State::Error,
            Fail::Error(_) => {}
            Fail::Fatal(_) => inst.sim.state = State::Fatal,
        }
        fail.status()
    }));
    reported.unwrap_or(FATAL)
}

/// The text of a panic's payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    let text = payload.downcast_ref::<&str>().copied();
    let text = text.or_else(|| payload.downcast_ref::<String>().map(String::as_str));
    text.unwrap_or("unknown panic payload").to_owned()
}

/// A new instance of `interface` (or why the host's arguments ask for none), boxed for the host,
/// or NULL after logging why through the logger `logger` makes (with whether the host named the
/// instance): the name must be given, `interface` be one, `given` (the argument
/// [`Words::identity`](super::api::Words::identity)) be this model's and `option` refuse
/// nothing. The instance's first log line ends in `details`. No panic leaves it.
pub(crate) unsafe fn instantiate<M: Model, V: Api>(
    function: &str, logger: impl FnOnce() -> (Logger, bool), interface: Result<Interface, String>,
    given: *const c_char, option: Option<String>, details: impl FnOnce() -> String,
) -> *mut c_void {
    let make = || {
        let (logger, named) = logger();
        let refuse = |why: &str| {
            logger.log(Category::StatusError, || format!("{function}: {why}"));
            std::ptr::null_mut()
        };
        let created = catch_unwind(AssertUnwindSafe(|| {
            let interface = match (named, interface) {
                (false, _) => return refuse("instanceName is NULL"),
                (true, Err(why)) => return refuse(&why),
                (true, Ok(interface)) => interface,
            };
            let identity = V::identity::<M>();
            // SAFETY: non-null, NUL-terminated by the host.
            let given = (!given.is_null()).then(|| unsafe { CStr::from_ptr(given) });
            let (argument, what) = V::WORDS.identity;
            let mismatch = match given {
                None => Some(format!("{argument} is NULL")),
                Some(g) if g.to_bytes() != identity.as_bytes() => Some(format!(
                    "expected {what} {identity} but was {} (the modelDescription.xml does not belong to this binary)",
                    g.to_string_lossy()
                )),
                Some(_) => option,
            };
            if let Some(why) = mismatch {
                return refuse(&why);
            }
            let inst = Instance::<M, V>::new(logger.clone(), identity, interface);
            inst.logger.log(Category::Events, || {
                format!("instantiated {} {}", M::INFO.model_identifier, details())
            });
            Box::into_raw(Box::new(inst)).cast::<c_void>()
        }));
        created.unwrap_or_else(|payload| {
            refuse(&format!("internal error (panic: {})", panic_message(&*payload)))
        })
    };
    catch_unwind(AssertUnwindSafe(make)).unwrap_or(std::ptr::null_mut())
}

/// `FreeInstance`: allowed in every state, fatal included; NULL is ignored. Frees the FMU
/// states the host did not free (FMI 2.0.5 section 2.1.5: it frees everything the FMU's
/// functions allocated).
pub(crate) unsafe fn free_instance<M: Model, V: Api>(c: *mut c_void) {
    let _ = catch_unwind(|| {
        // SAFETY: see the module's pointer rules.
        if let Some(inst) = unsafe { instance::<M, V>(c) } {
            inst.logger.log(Category::Events, || "freed".into());
            // Untag first, so that a later call with the dangling pointer is more likely to
            // be refused than to use freed memory.
            inst.tag = 0;
            // SAFETY: the FMU states this instance made and that are not freed.
            unsafe { inst.free_fmu_states() };
            // SAFETY: `c` came from `Box::into_raw` in `instantiate` and is freed once.
            drop(unsafe { Box::from_raw(c.cast::<Instance<M, V>>()) });
        }
    });
}

/// `SetDebugLogging` with `categories[0..n]` (FMI 2.0.5 section 2.1.5, FMI 3.0.2 section
/// 2.3.2): `n == 0` means every category; an unknown category changes nothing.
pub(crate) unsafe fn set_debug_logging<M: Model, V: Api, B: Into<i32>>(
    c: *mut c_void, call: &'static Call, logging_on: B, n: usize, categories: *const *const c_char,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let categories = unsafe { super::ptr::slice(categories, n, V::WORDS.categories) }?;
        let mut names = Vec::with_capacity(categories.len());
        for (i, &p) in categories.iter().enumerate() {
            if p.is_null() {
                return crate::status::error!("categories[{i}] is NULL");
            }
            // SAFETY: non-null, NUL-terminated by the host; copied before returning.
            names.push(unsafe { CStr::from_ptr(p) }.to_bytes());
        }
        inst.set_debug_logging(logging_on.into() != 0, &names)
    };
    unsafe { guard(c, call, body) }
}

/// FMI 3.0's `DoStep`: the step of [`Instance::do_step`] and its out-arguments: never an event
/// or an early return; `terminateSimulation` with a discard (a model discards only when it
/// cannot go on past `lastSuccessfulTime`).
#[inline(always)]
pub(crate) unsafe fn do_step<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, tc: f64, h: f64, _no_set_prior: bool,
    event_handling_needed: *mut bool, terminate_simulation: *mut bool, early_return: *mut bool,
    last_successful_time: *mut f64,
) -> Status {
    let body = move |inst: &mut Instance<M, V>| {
        let event_handling_needed = unsafe { out(event_handling_needed, "eventHandlingNeeded") }?;
        let terminate_simulation = unsafe { out(terminate_simulation, "terminateSimulation") }?;
        let early_return = unsafe { out(early_return, "earlyReturn") }?;
        let last_successful_time = unsafe { out(last_successful_time, "lastSuccessfulTime") }?;
        let outcome = inst.do_step(tc, h);
        (*event_handling_needed, *early_return) = (false, false);
        *terminate_simulation = matches!(outcome, Err(Fail::Discard(_)));
        *last_successful_time = inst.sim.last_successful_time;
        outcome
    };
    unsafe { guard(c, call, body) }
}

/// A function of what the FMU does not offer: its state-table entry refuses it in every state.
pub(crate) unsafe fn absent<M: Model, V: Api>(c: *mut c_void, call: &'static Call) -> Status {
    unsafe { guard::<M, V>(c, call, |_| crate::status::error!("not offered by this FMU")) }
}
