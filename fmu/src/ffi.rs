//! The FMI 2.0 co-simulation C functions.
//!
//! Each function here is generic over the [`Model`] and has exactly the C signature of the
//! standard (`fmi2Functions.h`); [`export_fmu!`](crate::export_fmu) exports one-line forwards
//! to them, with the standard's names, from a model's `cdylib`. Rust tests call these generic
//! functions directly.
//!
//! Every function goes through one guard: the instance pointer is checked (null, tag), the
//! call is checked against the state table ([`crate::state`]), the body runs under
//! `catch_unwind`, and a failure becomes an `fmi2Status` with a log line naming the function.
//! (The hot paths are ahead of the guard: `fmi2GetReal` and `fmi2SetReal` make the same checks
//! and then their work in code that cannot panic, without `catch_unwind`; `fmi2DoStep` makes
//! them, and a stricter test of its arguments, before its `catch_unwind`. Anything they refuse
//! takes the guard's full way, with its messages.)
//!
//! A panic (a bug of the layer or the model) is reported as `fmi2Error`: it concerns this
//! instance only (there is no shared state), and every way out of the error state (`fmi2Reset`,
//! `fmi2SetFMUstate`, `fmi2FreeInstance`) replaces all of the instance's data. A panic while
//! resetting or restoring is `fmi2Fatal`. (No panic hook is installed: that would change
//! process-wide state.)
//!
//! Pointer rules for every function (FMI 2.0.5 section 2.1): `c` is a pointer this FMU's
//! `fmi2Instantiate` returned and that was not freed; an array argument with a length `n`
//! points to `n` valid elements, may be NULL when `n == 0`, and is refused when NULL with
//! `n > 0`; strings are NUL-terminated; the FMU keeps no pointer the host passed beyond the call
//! (it copies the instance name), except `componentEnvironment` and the logger, which the host
//! guarantees for the instance's lifetime.
// The C names stay; the pointer rules above are every function's `# Safety` section.
#![allow(non_snake_case, non_upper_case_globals, clippy::missing_safety_doc)]

use crate::c::*;
use crate::fmu_state::{self, state_tag, FmuState};
use crate::instance::{hot_tag, Instance};
use crate::logging::{Category, Logger};
use crate::model::Model;
use crate::state::{self, Call, State};
use crate::status::{error, Fail, FmiResult, Res};
use std::ffi::CStr;
use std::os::raw::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

// ---- the guard and pointer helpers ----------------------------------------------------------

/// The instance behind `c`, if `c` is non-null and tagged as an instance of this model.
#[inline(always)]
unsafe fn instance<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    // Either tag: they differ in bit 0 only.
    unsafe { tagged(c, |tag| tag | 1 == const { hot_tag::<M>() }) }
}

/// The instance behind `c` if it may take the hot paths of `fmi2DoStep`, `fmi2GetReal` and
/// `fmi2SetReal` (its tag is [`hot_tag`]: stepComplete, where the standard allows all three,
/// no call trace, no tunable parameter to validate).
#[inline(always)]
unsafe fn hot<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Instance<M>> {
    unsafe { tagged(c, |tag| tag == const { hot_tag::<M>() }) }
}

// The hot paths do not test the state: the standard allows all three calls in stepComplete.
const _: () = assert!(
    state::DO_STEP.allows(State::StepComplete)
        && state::GET_REAL.allows(State::StepComplete)
        && state::SET_REAL.allows(State::StepComplete)
);

/// The instance behind `c`, if `c` is non-null, aligned, and its tag passes `test`.
#[inline(always)]
unsafe fn tagged<'a, M: Model>(
    c: fmi2Component,
    test: impl FnOnce(u64) -> bool,
) -> Option<&'a mut Instance<M>> {
    if c.is_null() || (c as usize) % std::mem::align_of::<Instance<M>>() != 0 {
        return None;
    }
    // SAFETY: `c` is non-null and aligned; the host promises it came from fmi2Instantiate.
    // The tag is the first field (`repr(C)`), read before anything else is trusted.
    if !test(unsafe { *(c as *const u64) }) {
        return None;
    }
    Some(unsafe { &mut *(c as *mut Instance<M>) })
}

/// The text of a panic's payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".into()
    }
}

/// Runs `body` on a checked instance and turns the outcome into an `fmi2Status`: the one
/// place where statuses are made.
///
/// The success path is a tag check, the state table's bit test, one byte for the call trace and
/// the body under one `catch_unwind`; everything that reports (a refusal, a failure, a panic,
/// the trace) is in `#[cold]` functions, each under its own `catch_unwind`, so that a panic
/// while reporting is `fmi2Fatal` as before (nothing is left to report it with but the status).
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    // SAFETY: see the module's pointer rules.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        // Nothing to log with: a null or foreign `c` has no logger.
        return fmi2Status_fmi2Error;
    };
    let status = if !call.allows(inst.sim.state) {
        refused(inst, call)
    } else {
        // Only the status crosses the `catch_unwind` (a `Result` with a `String` inside would
        // go through memory on the success path); `failed` catches its own panics.
        let body = move |inst: &mut Instance<M>| match body(&mut *inst) {
            Ok(res) => res.status(),
            Err(fail) => failed(inst, call, fail),
        };
        if inst.logger.settings.traces_calls() {
            traced(inst, call, body)
        } else {
            run(inst, call, body)
        }
    };
    inst.retag();
    status
}

/// Whether `fmi2GetReal`'s or `fmi2SetReal`'s arrays `vr[0..n]` and `value[0..n]` can be
/// taken as they are: non-null and of a possible length (anything else, such as NULL arrays
/// of length 0, is for the full checks and their messages).
#[inline(always)]
fn plain_arrays<V>(vr: *const fmi2ValueReference, n: usize, value: *const V) -> bool {
    n <= max_len::<fmi2ValueReference, V>() && !vr.is_null() && !value.is_null()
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

/// [`run`] after the `logAll` trace of the call.
#[cold]
#[inline(never)]
fn traced<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    body: impl FnOnce(&mut Instance<M>) -> fmi2Status,
) -> fmi2Status {
    if let Some(status) = trace(inst, call) {
        return status;
    }
    run(inst, call, body)
}

/// A call the state table refuses.
#[cold]
#[inline(never)]
fn refused<M: Model>(inst: &mut Instance<M>, call: &Call) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        let fail = inst.refusal(call);
        inst.fail(call, &fail)
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
}

/// The `logAll` trace of a call; `Some(fmi2Fatal)` if logging it panicked.
#[cold]
#[inline(never)]
fn trace<M: Model>(inst: &Instance<M>, call: &Call) -> Option<fmi2Status> {
    catch_unwind(AssertUnwindSafe(|| {
        inst.log(Category::All, || format!("{} called", call.name));
    }))
    .err()
    .map(|_| fmi2Status_fmi2Fatal)
}

/// A body that returned a failure.
#[cold]
#[inline(never)]
fn failed<M: Model>(inst: &mut Instance<M>, call: &Call, fail: Fail) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| inst.fail(call, &fail))).unwrap_or(fmi2Status_fmi2Fatal)
}

/// A body that panicked.
#[cold]
#[inline(never)]
fn panicked<M: Model>(
    inst: &mut Instance<M>,
    call: &Call,
    payload: Box<dyn std::any::Any + Send>,
) -> fmi2Status {
    catch_unwind(AssertUnwindSafe(|| {
        let message = format!("internal error (panic: {})", panic_message(&*payload));
        drop(payload);
        let fail = if *call == state::RESET || *call == state::SET_FMU_STATE {
            Fail::Fatal(message)
        } else {
            Fail::Error(message)
        };
        inst.fail(call, &fail)
    }))
    .unwrap_or(fmi2Status_fmi2Fatal)
}

/// The longest array of `T` and `V` elements that fits in memory.
const fn max_len<T, V>() -> usize {
    let (t, v) = (std::mem::size_of::<T>(), std::mem::size_of::<V>());
    isize::MAX as usize / if t > v { t } else { v }
}

/// The array `ptr[0..n]`; NULL is fine for `n == 0` and refused otherwise.
unsafe fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> FmiResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return error!("{what} is NULL but its length is {n}");
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return error!("{what} has an impossible length {n}");
    }
    // SAFETY: non-null; the host promises `n` valid elements (module pointer rules).
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// The writable array `ptr[0..n]`, with the rules of [`slice`].
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> FmiResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return error!("{what} is NULL but its length is {n}");
    }
    if n > isize::MAX as usize / std::mem::size_of::<T>().max(1) {
        return error!("{what} has an impossible length {n}");
    }
    // SAFETY: non-null; the host promises `n` valid, writable elements it does not alias.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

/// The value behind an out-pointer, refused when NULL.
unsafe fn out<'a, T>(ptr: *mut T, what: &str) -> FmiResult<&'a mut T> {
    // SAFETY: the host promises a valid pointer when it is non-null.
    match unsafe { ptr.as_mut() } {
        Some(r) => Ok(r),
        None => error!("{what} is NULL"),
    }
}

/// The FMU state behind `p`, if it is tagged as one of this model's.
unsafe fn fmu_state_mut<'a, M: Model>(p: fmi2FMUstate, tag: u64) -> FmiResult<&'a mut FmuState<M>> {
    if p.is_null() {
        return error!("FMUstate is NULL");
    }
    if (p as usize) % std::mem::align_of::<FmuState<M>>() != 0
        // SAFETY: non-null and aligned; the host promises a state this FMU made. The tag is
        // the first field (`repr(C)`).
        || unsafe { *(p as *const u64) } != tag
    {
        return error!(
            "FMUstate was not made by this FMU's fmi2GetFMUstate or fmi2DeSerializeFMUstate, or was freed"
        );
    }
    // SAFETY: tagged as a live `FmuState<M>` of this model.
    Ok(unsafe { &mut *(p as *mut FmuState<M>) })
}

fn boxed_state<M: Model>(tag: u64, snapshot: crate::instance::Snapshot<M>) -> fmi2FMUstate {
    Box::into_raw(Box::new(FmuState { tag, snapshot })).cast::<c_void>()
}

// ---- common functions (FMI 2.0.5 section 2.1) -----------------------------------------------

/// `fmi2GetTypesPlatform`: `"default"`. The returned string is static.
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`. The returned string is static.
pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging` (section 2.1.5): `nCategories == 0` means every category; an
/// unknown category is `fmi2Error` and changes nothing.
pub unsafe extern "C" fn fmi2SetDebugLogging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_DEBUG_LOGGING, |inst| {
            let pointers = slice(categories, n_categories, "categories")?;
            let mut names = Vec::with_capacity(pointers.len());
            for (i, &p) in pointers.iter().enumerate() {
                if p.is_null() {
                    return error!("categories[{i}] is NULL");
                }
                // SAFETY: non-null, NUL-terminated by the host; copied before returning.
                names.push(CStr::from_ptr(p).to_bytes());
            }
            inst.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

/// Logs a refusal of `fmi2Instantiate`, if there is a logger.
fn refuse_instantiate(logger: &Logger, message: &str) -> fmi2Component {
    logger.log(Category::StatusError, || {
        format!("fmi2Instantiate: {message}")
    });
    std::ptr::null_mut()
}

/// `fmi2Instantiate` (section 2.1.5): NULL, after logging why, unless `fmuType` is
/// `fmi2CoSimulation`, the GUID is this model's and `instanceName` and `functions` are given.
/// `functions` is copied; `functions->logger` may be NULL (no logging). The instance name is
/// copied, and the logger always receives the copy. `visible` has no effect (the FMU has no
/// user interface); `loggingOn` switches debug logging (every category).
pub unsafe extern "C" fn fmi2Instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let _ = fmu_resource_location; // The layer's models need no resources.
    catch_unwind(|| {
        // SAFETY: the host promises a valid pointer when non-null; it is copied at once.
        let Some(&callbacks) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: non-null, NUL-terminated by the host; copied here.
            Some(unsafe { CStr::from_ptr(instance_name) }.to_owned())
        };
        let logger = Logger::new(
            callbacks.logger,
            callbacks.componentEnvironment,
            name.clone().unwrap_or_else(|| c"(null)".to_owned()),
            logging_on != fmi2False,
        );
        // The model's parts (its GUID, `M::new`) may panic: that is reported, then NULL.
        let created = catch_unwind(AssertUnwindSafe(|| {
            if name.is_none() {
                return refuse_instantiate(&logger, "instanceName is NULL");
            }
            if fmu_type != fmi2Type_fmi2CoSimulation {
                return refuse_instantiate(
                    &logger,
                    &format!(
                        "expected fmuType fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type} (this FMU supports co-simulation only)"
                    ),
                );
            }
            if fmu_guid.is_null() {
                return refuse_instantiate(&logger, "fmuGUID is NULL");
            }
            let guid = crate::xml::guid::<M>();
            // SAFETY: non-null, NUL-terminated by the host.
            let given = unsafe { CStr::from_ptr(fmu_guid) };
            if given.to_bytes() != guid.as_bytes() {
                return refuse_instantiate(
                    &logger,
                    &format!(
                        "expected GUID {guid} but was {} (the modelDescription.xml does not belong to this binary)",
                        given.to_string_lossy()
                    ),
                );
            }
            let inst = Instance::<M>::new(logger.clone(), guid);
            inst.log(Category::Events, || {
                format!(
                    "instantiated {} (visible = {}, loggingOn = {})",
                    M::INFO.model_identifier,
                    visible != fmi2False,
                    logging_on != fmi2False
                )
            });
            Box::into_raw(Box::new(inst)).cast::<c_void>()
        }));
        created.unwrap_or_else(|payload| {
            refuse_instantiate(
                &logger,
                &format!("internal error (panic: {})", panic_message(&*payload)),
            )
        })
    })
    .unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance` (section 2.1.5): allowed in every state, fatal included; NULL is
/// ignored. Frees the FMU states of this instance that the host did not free.
pub unsafe extern "C" fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
    let _ = catch_unwind(|| {
        // SAFETY: see the module's pointer rules.
        if let Some(inst) = unsafe { instance::<M>(c) } {
            inst.log(Category::Events, || "freed".into());
            // Untag first, so that a later call with the dangling pointer is more likely to
            // be refused than to use freed memory.
            inst.tag = 0;
            for &address in &inst.fmu_states {
                let p = address as *mut FmuState<M>;
                // SAFETY: registered by fmi2GetFMUstate/fmi2DeSerializeFMUstate from
                // `Box::into_raw`, and removed from the list when fmi2FreeFMUstate frees it.
                unsafe {
                    (*p).tag = 0;
                    drop(Box::from_raw(p));
                }
            }
            // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate and is freed once.
            drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
        }
    });
}

/// `fmi2SetupExperiment` (section 2.1.6): the tolerance is stored, the stop time optional.
pub unsafe extern "C" fn fmi2SetupExperiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SETUP_EXPERIMENT, |inst| {
            inst.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

pub unsafe extern "C" fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::ENTER_INITIALIZATION_MODE, |inst| {
            inst.enter_initialization_mode()
        })
    }
}

pub unsafe extern "C" fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::EXIT_INITIALIZATION_MODE, |inst| {
            inst.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`: allowed in stepComplete and stepFailed only, so refused after an error.
pub unsafe extern "C" fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, &state::TERMINATE, |inst| inst.terminate()) }
}

/// `fmi2Reset`: back to freshly instantiated (see [`Instance::reset`]).
pub unsafe extern "C" fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, &state::RESET, |inst| inst.reset()) }
}

// ---- getting and setting values (section 2.1.7) ---------------------------------------------

/// The hot path of `fmi2GetReal` and `fmi2SetReal`, before and without `catch_unwind` since
/// nothing in it can panic: a [`hot`] instance (stepComplete, so no initial unknowns to compute
/// first), plain arrays, and `fast` true for the value references; anything else is `guarded`,
/// the call with every check and message (an `extern "C"` function, so that this is a tail
/// call).
///
/// # Safety
/// The module's pointer rules; `fast` may take `value[0..nvr]` as a slice (non-null, of a
/// possible length when it runs).
#[inline(always)]
unsafe fn hot_or_guarded<M: Model, V>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const V,
    fast: impl FnOnce(&mut Instance<M>, &[fmi2ValueReference]) -> bool,
    guarded: impl FnOnce() -> fmi2Status,
) -> fmi2Status {
    // SAFETY: see the module's pointer rules; `vr` is non-null, of a possible length, and the
    // host promises `nvr` valid elements.
    if let Some(inst) = unsafe { hot::<M>(c) } {
        if plain_arrays(vr, nvr, value)
            && fast(inst, unsafe { std::slice::from_raw_parts(vr, nvr) })
        {
            return fmi2Status_fmi2OK;
        }
    }
    guarded()
}

pub unsafe extern "C" fn fmi2GetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: the module's pointer rules: `value` has `nvr` writable elements that do not
    // alias `vr`.
    unsafe {
        hot_or_guarded::<M, _>(
            c,
            vr,
            nvr,
            value,
            |inst, vrs| inst.get_real_fast(vrs, std::slice::from_raw_parts_mut(value, nvr)),
            || get_real_guarded::<M>(c, vr, nvr, value),
        )
    }
}

/// `fmi2GetReal` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
unsafe extern "C" fn get_real_guarded<M: Model>(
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

pub unsafe extern "C" fn fmi2GetInteger<M: Model>(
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
pub unsafe extern "C" fn fmi2GetBoolean<M: Model>(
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
pub unsafe extern "C" fn fmi2GetString<M: Model>(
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

/// Sets reals, all or none: a non-finite or out-of-range value, or a variable that may not be
/// set in this state, refuses the whole call (`fmi2Error`) and stores nothing.
pub unsafe extern "C" fn fmi2SetReal<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // The hot path takes Real inputs within their ranges.
    // SAFETY: the module's pointer rules: `value` has `nvr` elements.
    unsafe {
        hot_or_guarded::<M, _>(
            c,
            vr,
            nvr,
            value,
            |inst, vrs| inst.set_real_fast(vrs, std::slice::from_raw_parts(value, nvr)),
            || set_real_guarded::<M>(c, vr, nvr, value),
        )
    }
}

/// `fmi2SetReal` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
unsafe extern "C" fn set_real_guarded<M: Model>(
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
pub unsafe extern "C" fn fmi2SetInteger<M: Model>(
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
pub unsafe extern "C" fn fmi2SetBoolean<M: Model>(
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

pub unsafe extern "C" fn fmi2SetString<M: Model>(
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

// ---- FMU state (section 2.1.8) --------------------------------------------------------------

/// `fmi2GetFMUstate`: a new snapshot if `*FMUstate` is NULL, else overwrites the one there.
pub unsafe extern "C" fn fmi2GetFMUstate<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::GET_FMU_STATE, |inst| {
            let slot = out(fmu_state, "FMUstate")?;
            let tag = state_tag(&inst.guid);
            if slot.is_null() {
                *slot = boxed_state(tag, inst.sim.clone());
                inst.fmu_states.push(*slot as usize);
            } else {
                fmu_state_mut::<M>(*slot, tag)?.snapshot = inst.sim.clone();
            }
            inst.log(Category::Events, || "FMU state stored".into());
            Ok(Res::Ok)
        })
    }
}

/// `fmi2SetFMUstate`: the instance becomes exactly what it was when the state was taken
/// (values, model, time, state-machine state, input derivatives, last successful time).
pub unsafe extern "C" fn fmi2SetFMUstate<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_FMU_STATE, |inst| {
            let stored = fmu_state_mut::<M>(fmu_state, state_tag(&inst.guid))?;
            inst.sim = stored.snapshot.clone();
            inst.log(Category::Events, || {
                format!(
                    "FMU state restored (state {}, time {})",
                    inst.sim.state.name(),
                    inst.sim.time
                )
            });
            Ok(Res::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; a NULL `*FMUstate` is fine.
pub unsafe extern "C" fn fmi2FreeFMUstate<M: Model>(
    c: fmi2Component,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::FREE_FMU_STATE, |inst| {
            let slot = out(fmu_state, "FMUstate")?;
            if slot.is_null() {
                return Ok(Res::Ok);
            }
            // Only the instance that made a state frees it: its fmi2FreeInstance would free it
            // again otherwise.
            let Some(i) = inst.fmu_states.iter().position(|&a| a == *slot as usize) else {
                return error!("the FMUstate was not made by this instance (or is already freed)");
            };
            let stored = fmu_state_mut::<M>(*slot, state_tag(&inst.guid))?;
            stored.tag = 0;
            // SAFETY: tagged as a live `FmuState<M>` made by `Box::into_raw` here.
            drop(Box::from_raw((*slot).cast::<FmuState<M>>()));
            inst.fmu_states.swap_remove(i);
            *slot = std::ptr::null_mut();
            Ok(Res::Ok)
        })
    }
}

pub unsafe extern "C" fn fmi2SerializedFMUstateSize<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SERIALIZED_FMU_STATE_SIZE, |inst| {
            let size = out(size, "size")?;
            let stored = fmu_state_mut::<M>(fmu_state, state_tag(&inst.guid))?;
            *size = fmu_state::serialize(&stored.snapshot, &inst.guid)?.len();
            Ok(Res::Ok)
        })
    }
}

/// Writes the serialized state to `serializedState[0..size]`; `size` must be at least what
/// `fmi2SerializedFMUstateSize` answered (bytes past it are zeroed).
pub unsafe extern "C" fn fmi2SerializeFMUstate<M: Model>(
    c: fmi2Component,
    fmu_state: fmi2FMUstate,
    serialized_state: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SERIALIZE_FMU_STATE, |inst| {
            let stored = fmu_state_mut::<M>(fmu_state, state_tag(&inst.guid))?;
            let bytes = fmu_state::serialize(&stored.snapshot, &inst.guid)?;
            if size < bytes.len() {
                return error!(
                    "expected a size >= {} (fmi2SerializedFMUstateSize) but was {size}",
                    bytes.len()
                );
            }
            let buffer = slice_mut(serialized_state.cast::<u8>(), size, "serializedState")?;
            let (head, tail) = buffer.split_at_mut(bytes.len());
            head.copy_from_slice(&bytes);
            tail.fill(0);
            Ok(Res::Ok)
        })
    }
}

/// Reads a serialized state into `*FMUstate` (a new one if NULL, else overwritten). A
/// truncated, corrupt or foreign blob is `fmi2Error` and leaves `*FMUstate` unchanged.
pub unsafe extern "C" fn fmi2DeSerializeFMUstate<M: Model>(
    c: fmi2Component,
    serialized_state: *const fmi2Byte,
    size: usize,
    fmu_state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::DESERIALIZE_FMU_STATE, |inst| {
            let slot = out(fmu_state, "FMUstate")?;
            let bytes = slice(serialized_state.cast::<u8>(), size, "serializedState")?;
            let tag = state_tag(&inst.guid);
            // Check an existing target before decoding, so that nothing changes on error.
            let target = if slot.is_null() {
                None
            } else {
                Some(fmu_state_mut::<M>(*slot, tag)?)
            };
            let snapshot = fmu_state::deserialize::<M>(bytes, &inst.guid)?;
            match target {
                Some(existing) => existing.snapshot = snapshot,
                None => {
                    *slot = boxed_state(tag, snapshot);
                    inst.fmu_states.push(*slot as usize);
                }
            }
            Ok(Res::Ok)
        })
    }
}

// ---- derivatives (sections 2.1.9, 4.2.1) ----------------------------------------------------

/// `fmi2GetDirectionalDerivative`: `dvUnknown = J dvKnown` from the model's partial
/// derivatives; `fmi2Error` unless the model provides directional derivatives.
pub unsafe extern "C" fn fmi2GetDirectionalDerivative<M: Model>(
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

pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: Model>(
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

pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: Model>(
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

// ---- stepping (section 4.2.2) ---------------------------------------------------------------

/// `fmi2DoStep`: see [`Instance::do_step`]. `noSetFMUStatePriorToCurrentPoint` is ignored
/// (FMU states are full copies, nothing is saved by knowing it). `fmi2Discard` moves to
/// stepFailed; the step never returns `fmi2Pending`.
pub unsafe extern "C" fn fmi2DoStep<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    let _ = no_set_fmu_state_prior_to_current_point;
    let (tc, h) = (current_communication_point, communication_step_size);
    // The state, trace and argument tests (comparisons, no side effects, no panic) before the
    // `catch_unwind`, in a function of their own that needs no stack; anything they refuse
    // goes the guarded way, with its message.
    // SAFETY: see the module's pointer rules.
    if let Some(inst) = unsafe { hot::<M>(c) } {
        if inst.steps_at_once(tc, h) {
            return step_at_once(inst, tc, h);
        }
    }
    unsafe { do_step_guarded::<M>(c, tc, h) }
}

/// `fmi2DoStep` after its checks passed: the model's step under `catch_unwind`, then the
/// bookkeeping, which cannot panic. `extern "C"`, as the guarded ways below, so that the calls
/// of them are tail calls.
#[inline(never)]
#[allow(improper_ctypes_definitions)] // Called from Rust only.
extern "C" fn step_at_once<M: Model>(inst: &mut Instance<M>, tc: f64, h: f64) -> fmi2Status {
    let this = &mut *inst;
    // `Ok(Ok(()))` first: tested where `catch_unwind` left it, not moved out (32 bytes).
    let status = match catch_unwind(AssertUnwindSafe(move || this.step_model(tc, h))) {
        Ok(Ok(())) => match inst.stepped(tc + h, Ok(())) {
            Ok(res) => return res.status(),
            Err(fail) => failed(inst, &state::DO_STEP, fail),
        },
        Ok(Err(e)) => step_not_completed(inst, tc + h, e),
        Err(payload) => panicked(inst, &state::DO_STEP, payload),
    };
    // A step that failed moved to stepFailed, error or fatal.
    inst.retag();
    status
}

/// [`step_at_once`] after a step the model did not complete.
#[cold]
#[inline(never)]
fn step_not_completed<M: Model>(
    inst: &mut Instance<M>,
    end: f64,
    e: crate::model::ModelError,
) -> fmi2Status {
    match inst.stepped(end, Err(e)) {
        Ok(res) => res.status(),
        Err(fail) => failed(inst, &state::DO_STEP, fail),
    }
}

/// `fmi2DoStep` with every check and message.
// `extern "C"` (cannot unwind: the guard catches every panic), so that the hot path's
// call of it can be a tail call.
#[cold]
#[inline(never)]
unsafe extern "C" fn do_step_guarded<M: Model>(c: fmi2Component, tc: f64, h: f64) -> fmi2Status {
    unsafe { guard::<M>(c, &state::DO_STEP, move |inst| inst.do_step(tc, h)) }
}

/// `fmi2CancelStep`: only allowed in stepInProgress, which this FMU never enters (it never
/// returns `fmi2Pending`), so the state table always refuses it.
pub unsafe extern "C" fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::CANCEL_STEP, |_| {
            error!("no asynchronous step to cancel (fmi2DoStep never returns fmi2Pending)")
        })
    }
}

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
pub unsafe extern "C" fn fmi2GetStatus<M: Model>(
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
pub unsafe extern "C" fn fmi2GetRealStatus<M: Model>(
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

pub unsafe extern "C" fn fmi2GetIntegerStatus<M: Model>(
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
pub unsafe extern "C" fn fmi2GetBooleanStatus<M: Model>(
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

pub unsafe extern "C" fn fmi2GetStringStatus<M: Model>(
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

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { instance::<M>(c) }.map(|inst| inst.sim.state)
}

/// Whether the instance's tag says what [`Instance::takes_hot_paths`] says, for tests of the
/// boundary's bookkeeping; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn tag_is_current<M: Model>(c: fmi2Component) -> Option<bool> {
    unsafe { instance::<M>(c) }.map(|inst| (inst.tag == hot_tag::<M>()) == inst.takes_hot_paths())
}

/// Exports every FMI 2.0 co-simulation function for model type `$model` from the calling
/// `cdylib` crate, with the standard's C names and signatures, each a one-line forward to the
/// generic function of the same name in [`fmu::ffi`](crate::ffi). Call it once, at the root
/// of the model's one-line FMU crate (`crate-type = ["cdylib"]`):
/// `fmu::export_fmu!(my_model::MyModel);`. The symbols are `#[no_mangle]`, so only that crate
/// calls it: the model crate itself stays a plain library that any binary can link beside
/// other models.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        // A block, so that the C type names are in scope for the signatures without being
        // imported into the caller's crate root.
        const _: () = {
        #[allow(unused_imports)]
        use $crate::c::*;
        $crate::__export_fmu_functions! { $model;
            fmi2GetTypesPlatform() -> *const ::std::os::raw::c_char;
            fmi2GetVersion() -> *const ::std::os::raw::c_char;
        }
        $crate::__export_fmu_generic! { $model;
            fmi2SetDebugLogging(c: fmi2Component, logging_on: fmi2Boolean, n: usize, categories: *const fmi2String) -> fmi2Status;
            fmi2Instantiate(name: fmi2String, fmu_type: fmi2Type, guid: fmi2String, location: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component;
            fmi2FreeInstance(c: fmi2Component) -> ();
            fmi2SetupExperiment(c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status;
            fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
            fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
            fmi2Terminate(c: fmi2Component) -> fmi2Status;
            fmi2Reset(c: fmi2Component) -> fmi2Status;
            fmi2GetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
            fmi2GetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
            fmi2SetReal(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
            fmi2SetInteger(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
            fmi2SetBoolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
            fmi2SetString(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
            fmi2GetFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SetFMUstate(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status;
            fmi2FreeFMUstate(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2SerializedFMUstateSize(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
            fmi2SerializeFMUstate(c: fmi2Component, state: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize) -> fmi2Status;
            fmi2DeSerializeFMUstate(c: fmi2Component, bytes: *const fmi2Byte, size: usize, state: *mut fmi2FMUstate) -> fmi2Status;
            fmi2GetDirectionalDerivative(c: fmi2Component, unknowns: *const fmi2ValueReference, n_unknown: usize, knowns: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
            fmi2SetRealInputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
            fmi2GetRealOutputDerivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
            fmi2DoStep(c: fmi2Component, t: fmi2Real, h: fmi2Real, no_set_prior: fmi2Boolean) -> fmi2Status;
            fmi2CancelStep(c: fmi2Component) -> fmi2Status;
            fmi2GetStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
            fmi2GetRealStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
            fmi2GetIntegerStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
            fmi2GetBooleanStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
            fmi2GetStringStatus(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
        }
        };
    };
}

/// The two model-independent exports (used by [`export_fmu!`](crate::export_fmu)).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmu_functions {
    ($model:ty; $( $name:ident () -> $ret:ty; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "` of FMI 2.0, exported by `fmu::export_fmu!`.")]
            #[doc = ""]
            #[doc = "# Safety"]
            #[doc = "Callable from C at any time; returns a static string."]
            #[no_mangle]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn $name() -> $ret {
                unsafe { $crate::ffi::$name() }
            }
        )*
    };
}

/// The exports generic over the model (used by [`export_fmu!`](crate::export_fmu)).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmu_generic {
    ($model:ty; $( $name:ident ( $($arg:ident : $t:ty),* ) -> $ret:ty; )*) => {
        $(
            #[doc = concat!("`", stringify!($name), "` of FMI 2.0, exported by `fmu::export_fmu!`.")]
            #[doc = ""]
            #[doc = "# Safety"]
            #[doc = "The pointer rules of the FMI 2.0 standard; see `fmu::ffi`."]
            #[no_mangle]
            #[allow(non_snake_case, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $name( $($arg : $t),* ) -> $ret {
                // A block, so that callers that deny `unsafe_op_in_unsafe_fn` compile too.
                unsafe { $crate::ffi::$name::<$model>( $($arg),* ) }
            }
        )*
    };
}
