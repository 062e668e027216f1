//! The C functions with good and bad arguments: instantiation, values, stepping, derivatives,
//! logging, panics.
mod common;

use common::vr;
use common::*;
use fmu::c::*;
use fmu::state::State;
use fmu::Model;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

// ---- fmi2Instantiate ------------------------------------------------------------------------

fn instantiate(
    name: Option<&CStr>,
    fmu_type: fmi2Type,
    guid: Option<&CStr>,
    cb: Option<&fmi2CallbackFunctions>,
) -> fmi2Component {
    unsafe {
        (Functions::in_process::<Osc>().fmi2Instantiate)(
            name.map_or(null(), |n| n.as_ptr()),
            fmu_type,
            guid.map_or(null(), |g| g.as_ptr()),
            null(),
            cb.map_or(null(), |c| c as *const _),
            fmi2False,
            fmi2False,
        )
    }
}

/// `fmi2Instantiate` of a co-simulation instance.
fn co_simulation(name: &CStr, guid: &CStr, cb: &fmi2CallbackFunctions) -> fmi2Component {
    instantiate(Some(name), fmi2Type_fmi2CoSimulation, Some(guid), Some(cb))
}

/// The one-variable integer and boolean calls of this test, each value read as the status and
/// the value (a sentinel where not written).
trait OneValue {
    fn get_integer(&self, vr: u32) -> (fmi2Status, i32);
    fn get_boolean(&self, vr: u32) -> (fmi2Status, fmi2Boolean);
    fn set_boolean(&self, vr: u32, value: fmi2Boolean) -> fmi2Status;
}

impl OneValue for Instance<'_> {
    fn get_integer(&self, vr: u32) -> (fmi2Status, i32) {
        let mut v = [i32::MIN];
        (self.fmi2GetInteger(Some(&[vr]), 1, Some(&mut v)), v[0])
    }

    fn get_boolean(&self, vr: u32) -> (fmi2Status, fmi2Boolean) {
        let mut v = [-7];
        (self.fmi2GetBoolean(Some(&[vr]), 1, Some(&mut v)), v[0])
    }

    fn set_boolean(&self, vr: u32, value: fmi2Boolean) -> fmi2Status {
        self.fmi2SetBoolean(Some(&[vr]), 1, Some(&[value]))
    }
}

/// The first message `f` logged with `status`.
fn first_record(f: &Instance<'static>, status: fmi2Status) -> fmu_host::Record {
    f.records()
        .into_iter()
        .find(|r| r.status == status)
        .unwrap_or_else(|| panic!("no message of status {status}: {:?}", f.records()))
}

fn messages(log: &Sink) -> Vec<String> {
    log.records().into_iter().map(|r| r.message).collect()
}

/// `fmi2SetDebugLogging(on, categories)` (NULL for no categories).
fn set_debug_logging(f: &Instance, on: bool, categories: &[&CStr]) -> fmi2Status {
    let names: Vec<Option<&CStr>> = categories.iter().map(|&c| Some(c)).collect();
    let some = (!names.is_empty()).then_some(&names[..]);
    f.fmi2SetDebugLogging(fmi2Boolean::from(on), names.len(), some)
}

#[test]
fn instantiate_refuses_bad_arguments() {
    let good = guid::<Osc>();
    let good = good.as_c_str();
    let log = Sink::recording();
    let cb = callbacks(&log);

    let wrong = c"{00000000-0000-0000-0000-000000000000}";
    let wrong_guid = format!(
        "fmi2Instantiate: expected GUID {} but was {{00000000",
        good.to_str().unwrap()
    );
    // (instanceName, fmuType, fmuGUID, the message)
    #[rustfmt::skip]
    let cases = [
        (Some(c"bad"), fmi2Type_fmi2CoSimulation, Some(wrong), wrong_guid.as_str()),
        (Some(c"bad"), fmi2Type_fmi2ModelExchange, Some(good),
         "fmi2Instantiate: expected fmuType fmi2CoSimulation (1) but was 0"),
        (None, fmi2Type_fmi2CoSimulation, Some(good), "fmi2Instantiate: instanceName is NULL"),
        (Some(c"bad"), fmi2Type_fmi2CoSimulation, None, "fmi2Instantiate: fmuGUID is NULL"),
    ];
    for (name, fmu_type, guid, message) in cases {
        assert!(
            instantiate(name, fmu_type, guid, Some(&cb)).is_null(),
            "{message}"
        );
        assert!(has(&messages(&log), message), "{:?}", messages(&log));
    }

    // Errors are reported although loggingOn is false, with the FMU's copy of the name.
    let records = log.records();
    assert!(records
        .iter()
        .all(|r| r.status == ERROR && r.category == "logStatusError"));
    assert!(records
        .iter()
        .filter(|r| !r.message.contains("instanceName is NULL"))
        .all(|r| r.instance == "bad"));

    // No callbacks at all: NULL, nothing to log with.
    assert!(instantiate(Some(c"bad"), fmi2Type_fmi2CoSimulation, Some(good), None).is_null());
}

#[test]
fn a_null_logger_means_no_logging() {
    let good = guid::<Osc>();
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let c = co_simulation(c"quiet", &good, &cb);
    assert!(!c.is_null());
    // An error with nobody to tell: still the right status, no crash.
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2DoStep)(c, 0.0, 0.1, 0) },
        ERROR
    );
    unsafe { (Functions::in_process::<Osc>().fmi2FreeInstance)(c) };
    // A wrong GUID without a logger: NULL, no crash.
    let wrong = c"x";
    assert!(co_simulation(c"quiet", wrong, &cb).is_null());
}

/// A panic while creating the model is reported, and the answer is NULL.
#[test]
fn a_panic_in_instantiate_is_reported() {
    let good = guid::<Osc>();
    let log = Sink::recording();
    let cb = callbacks(&log);
    PANIC_IN_NEW.with(|p| p.set(true));
    let c = co_simulation(c"panicky", &good, &cb);
    PANIC_IN_NEW.with(|p| p.set(false));
    assert!(c.is_null());
    assert!(has(
        &messages(&log),
        "fmi2Instantiate: internal error (panic: Osc::new asked to panic)"
    ));
}

/// The logger receives the FMU's own copy of the instance name, not the caller's pointer.
#[test]
fn the_instance_name_is_copied() {
    let log = Sink::recording();
    let cb = callbacks(&log);
    let good = guid::<Osc>();
    let mut name = *b"original\0";
    let c = unsafe {
        (Functions::in_process::<Osc>().fmi2Instantiate)(
            name.as_ptr().cast(),
            fmi2Type_fmi2CoSimulation,
            good.as_ptr(),
            null(),
            &cb,
            fmi2False,
            fmi2True,
        )
    };
    assert!(!c.is_null());
    name.copy_from_slice(b"changed!\0");
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2DoStep)(c, 0.0, 0.1, 0) },
        ERROR
    );
    let records = log.records();
    assert!(!records.is_empty());
    assert!(
        records.iter().all(|r| r.instance == "original"),
        "{records:?}"
    );
    unsafe { (Functions::in_process::<Osc>().fmi2FreeInstance)(c) };
}

// ---- values ---------------------------------------------------------------------------------

/// Sets up the experiment from `start` to `stop` and enters Initialization Mode.
fn enter_initialization(f: &Instance<'static>, start: f64, stop: Option<f64>) {
    assert_eq!(f.setup(start, stop), OK);
    assert_eq!(f.fmi2EnterInitializationMode(), OK);
}

/// A new instance of `Osc` through Initialization Mode of the experiment from `start` to `stop`.
fn started(name: &str, start: f64, stop: Option<f64>) -> Instance<'static> {
    let f = Instance::of::<Osc>(name);
    enter_initialization(&f, start, stop);
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    f
}

/// How the instance of a refused call starts: as `fmi2Instantiate` left it, or initialized
/// (set up at time 0, through Initialization Mode).
#[derive(Clone, Copy)]
enum Fresh {
    Instantiated,
    Initialized,
}

/// A call on an instance.
type Call = fn(&Instance<'static>) -> fmi2Status;

/// Each call, on a new instance of `M` started as `fresh`, is refused with a message that
/// contains its text.
#[track_caller]
fn refused_on_fresh<M: Model>(fresh: Fresh, cases: &[(Call, &str)]) {
    for (call, message) in cases {
        let f = Instance::of::<M>("fresh");
        if let Fresh::Initialized = fresh {
            f.initialize();
        }
        refused(&f, call(&f), message);
    }
}

#[test]
fn unknown_value_references_are_named() {
    let f = Instance::of::<Osc>("unknown");
    f.initialize();
    let message = "fmi2GetReal: unknown value reference 99 (expected 0 to 15)";
    refused(&f, f.get_reals(&[vr::x, 99]).0, message);
    assert_eq!(f.state(), Some(State::Error));

    let g = Instance::of::<Osc>("unknown-set");
    refused(
        &g,
        g.set_real(1000, 1.0),
        "fmi2SetReal: unknown value reference 1000",
    );
}

#[test]
fn types_must_match() {
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Initialized, &[
        (|f| f.get_integer(vr::x).0,
         "fmi2GetInteger: 'x' (value reference 1) is of type Real, expected Integer or Enumeration"),
        (|f| unsafe { (f.functions().fmi2GetReal)(f.component(), &vr::substeps, 1, [0.0].as_mut_ptr()) },
         "is of type Integer, expected Real"),
        // No String variables: a string get of any variable is refused.
        (|f| unsafe { (f.functions().fmi2GetString)(f.component(), &vr::x, 1, [null()].as_mut_ptr()) },
         "fmi2GetString: 'x' (value reference 1) is of type Real, expected String"),
    ]);
}

#[test]
fn null_arrays() {
    let f = Instance::of::<Osc>("null");
    f.initialize();
    // NULL with nvr = 0 is fine.
    assert_eq!(
        unsafe { (f.functions().fmi2GetReal)(f.component(), null(), 0, null_mut()) },
        OK
    );
    assert_eq!(
        unsafe { (f.functions().fmi2SetReal)(f.component(), null(), 0, null()) },
        OK
    );
    // NULL with nvr > 0 is refused.
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Initialized, &[
        (|f| unsafe { (f.functions().fmi2GetReal)(f.component(), null(), 1, [0.0].as_mut_ptr()) },
         "fmi2GetReal: vr[] is NULL but its length is 1"),
        (|f| unsafe { (f.functions().fmi2GetReal)(f.component(), &vr::x, 1, null_mut()) },
         "fmi2GetReal: value[] is NULL but its length is 1"),
    ]);
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Instantiated, &[
        (|f| unsafe { (f.functions().fmi2SetInteger)(f.component(), &vr::substeps, 1, null()) },
         "fmi2SetInteger: value[] is NULL"),
        (|f| unsafe { (f.functions().fmi2SetDebugLogging)(f.component(), 1, 2, null()) },
         "fmi2SetDebugLogging: categories is NULL but its length is 2"),
        (|f| unsafe { (f.functions().fmi2SetDebugLogging)(f.component(), 1, 1, [null()].as_ptr()) },
         "fmi2SetDebugLogging: categories[0] is NULL"),
    ]);
}

#[test]
fn non_finite_reals_are_refused_and_not_stored() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let f = Instance::of::<Osc>("nan");
        f.initialize();
        assert_eq!(f.set_real(vr::u, 2.0), OK);
        assert_eq!(f.set_reals(&[vr::k, vr::u], &[5.0, bad]), ERROR);
        assert!(
            has(
                &f.messages(),
                &format!("fmi2SetReal: cannot set 'u': expected a finite value but was {bad}")
            ),
            "{:?}",
            f.messages()
        );
        // Nothing of the refused call was stored (gets are allowed in the error state).
        assert_eq!(f.get_real(vr::u), 2.0);
        assert_eq!(f.get_real(vr::k), 4.0);
    }
}

#[test]
fn min_and_max_are_enforced() {
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Instantiated, &[
        (|f| f.set_real(vr::k, -1.0),
         "fmi2SetReal: cannot set 'k': expected a value in [0, inf] but was -1"),
        (|f| f.set_integer(vr::substeps, 0),
         "fmi2SetInteger: cannot set 'substeps': expected a value in [1, 1000] but was 0"),
    ]);
}

#[test]
fn enumerations_must_be_items() {
    let f = Instance::of::<Osc>("enum");
    assert_eq!(f.set_integer(vr::method, 2), OK);
    refused(
        &f,
        f.set_integer(vr::method, 3),
        "fmi2SetInteger: cannot set 'method': expected one of 1 (euler), 2 (midpoint) but was 3",
    );
    assert_eq!(f.get_integer(vr::method), (OK, 2));
}

#[test]
fn booleans_are_zero_or_one() {
    let f = Instance::of::<Osc>("bool");
    assert_eq!(f.set_boolean(vr::hold, 7), OK);
    f.initialize();
    assert_eq!(f.get_boolean(vr::hold), (OK, fmi2True));
    assert_eq!(f.set_boolean(vr::hold, fmi2False), OK);
    assert_eq!(f.get_boolean(vr::hold), (OK, fmi2False));
    assert_eq!(f.get_boolean(vr::x).0, ERROR);
}

/// Settable in state, FMI 2.0.5 section 4.2.4 (notes to the table), with messages naming the
/// function, the variable and the reason.
#[test]
fn who_may_be_set_when() {
    let refuse = |f: &Instance<'static>, vr: u32, expected: &str| {
        assert_eq!(f.set_real(vr, 0.5), ERROR, "{expected}");
        assert!(
            has(&f.messages(), expected),
            "{expected}: {:?}",
            f.messages()
        );
        assert_eq!(f.fmi2Reset(), OK);
    };
    let f = Instance::of::<Osc>("settable");
    // Never: outputs, calculated parameters, constants.
    refuse(&f, vr::x, "fmi2SetReal: cannot set 'x' (causality output)");
    refuse(
        &f,
        vr::omega,
        "fmi2SetReal: cannot set 'omega' (causality calculatedParameter)",
    );
    refuse(
        &f,
        vr::g,
        "fmi2SetReal: cannot set 'g' (variability constant)",
    );
    // Instantiated: parameters, inputs, exact and approx locals.
    for vr in [vr::u, vr::x0, vr::k, vr::guess] {
        assert_eq!(f.set_real(vr, 0.5), OK);
    }
    // Initialization Mode: no longer the approx local.
    enter_initialization(&f, 0.0, None);
    for vr in [vr::u, vr::x0, vr::k] {
        assert_eq!(f.set_real(vr, 0.5), OK);
    }
    refused(
        &f,
        f.set_real(vr::guess, 0.5),
        "fmi2SetReal: cannot set 'guess' in state initializationMode",
    );
    assert_eq!(f.fmi2Reset(), OK);
    // stepComplete: inputs and tunable parameters only.
    f.initialize();
    assert_eq!(f.set_real(vr::u, 0.5), OK);
    assert_eq!(f.set_real(vr::k, 0.5), OK);
    refused(&f, f.set_real(vr::x0, 0.5), "fmi2SetReal: cannot set 'x0' in state stepComplete (causality parameter, variability fixed: settable in instantiated, initializationMode)");
    assert_eq!(f.fmi2Reset(), OK);
    f.initialize();
    refused(
        &f,
        f.set_integer(vr::substeps, 5),
        "fmi2SetInteger: cannot set 'substeps' in state stepComplete",
    );
}

/// In Initialization Mode a get after a set recomputes the initial unknowns.
#[test]
fn initialization_mode_recomputes_after_a_set() {
    let f = Instance::of::<Osc>("dirty");
    assert_eq!(f.set_real(vr::k, 9.0), OK);
    enter_initialization(&f, 0.0, None);
    assert_eq!(f.get_real(vr::omega), 3.0);
    assert_eq!(f.set_real(vr::k, 16.0), OK);
    assert_eq!(f.get_real(vr::omega), 4.0);
    assert_eq!(f.set_real(vr::x0, 2.0), OK);
    assert_eq!(f.get_real(vr::x), 2.0);
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    assert_eq!(f.get_real(vr::omega), 4.0);
}

/// exitInitializationMode validates; a tunable set in stepComplete validates before the step.
#[test]
fn validation() {
    let f = Instance::of::<Osc>("validate");
    assert_eq!(f.set_real(vr::d, -1.0), OK);
    enter_initialization(&f, 0.0, None);
    refused(
        &f,
        f.fmi2ExitInitializationMode(),
        "fmi2ExitInitializationMode: d = -1: expected d >= 0",
    );

    let g = Instance::of::<Osc>("validate2");
    g.initialize();
    assert_eq!(g.set_real(vr::d, -1.0), OK);
    refused(
        &g,
        g.do_step(0.0, 0.1),
        "fmi2DoStep: d = -1: expected d >= 0",
    );
}

// ---- stepping -------------------------------------------------------------------------------

#[test]
fn step_sizes_must_be_finite_and_positive() {
    for (h, text) in [
        (0.0, "0"),
        (-0.1, "-0.1"),
        (f64::NAN, "NaN"),
        (f64::INFINITY, "inf"),
    ] {
        let f = Instance::of::<Osc>("h");
        f.initialize();
        assert_eq!(f.do_step(0.0, h), ERROR);
        assert!(
            has(
                &f.messages(),
                &format!("fmi2DoStep: expected a finite communicationStepSize > 0 but was {text}")
            ),
            "{:?}",
            f.messages()
        );
    }
    // A step too small to change the time is refused at once (never a loop for ever).
    let f = started("tiny", 1e9, None);
    refused(&f, f.do_step(1e9, 1e-12), "does not advance time");
}

#[test]
fn steps_start_where_the_last_ended() {
    let f = started("time", 1.0, None);
    // Masters that add steps up (t += h) drift by ulps: accepted.
    let mut t = 1.0;
    for _ in 0..1000 {
        assert_eq!(f.do_step(t, 0.1), OK, "{}", f.last_error());
        t += 0.1;
    }
    // And masters that compute t0 + n h as well.
    let mut n = 1000.0;
    for _ in 0..1000 {
        assert_eq!(f.do_step(1.0 + n * 0.1, 0.1), OK, "{}", f.last_error());
        n += 1.0;
    }
    // A step that does not start at the current time is refused.
    assert_eq!(f.do_step(500.0, 0.1), ERROR);
    assert_eq!(
        f.last_error(),
        "fmi2DoStep: expected currentCommunicationPoint = 201 but was 500"
    );

    // The first step starts at the start time.
    let g = started("first", 2.0, None);
    refused(
        &g,
        g.do_step(0.0, 0.1),
        "fmi2DoStep: expected currentCommunicationPoint = 2 but was 0",
    );
}

#[test]
fn the_stop_time_is_not_passed() {
    let f = started("stop", 0.0, Some(1.0));
    // Ten steps of 0.1 summed up end a few ulps past 1.0: still accepted.
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.do_step(t, 0.1), OK, "{}", f.last_error());
        t += 0.1;
    }
    assert_eq!(f.do_step(t, 0.1), ERROR);
    assert!(
        has(&f.messages(), "past the stop time 1"),
        "{:?}",
        f.messages()
    );

    // +inf means no stop time; NaN is refused.
    let i = Instance::of::<Osc>("stop-inf");
    assert_eq!(i.set_integer(vr::substeps, 1000), OK);
    enter_initialization(&i, 0.0, Some(f64::INFINITY));
    assert_eq!(i.fmi2ExitInitializationMode(), OK);
    assert_eq!(i.do_step(0.0, 100.0), OK, "{}", i.last_error());
    let n = Instance::of::<Osc>("stop-nan");
    refused(
        &n,
        n.setup(0.0, Some(f64::NAN)),
        "expected a stopTime >= startTime = 0 but was NaN",
    );

    let t = Instance::of::<Osc>("tolerance");
    let s = unsafe {
        (t.functions().fmi2SetupExperiment)(t.component(), fmi2True, 0.0, 0.0, fmi2False, 0.0)
    };
    assert_eq!(s, WARNING);
    let warning = first_record(&t, WARNING);
    assert_eq!(warning.category, "logStatusWarning");
    assert_eq!(
        warning.message,
        "fmi2SetupExperiment: expected a finite tolerance > 0 but was 0; ignored"
    );
    assert_eq!(t.state(), Some(State::Instantiated));

    let g = Instance::of::<Osc>("stop2");
    refused(
        &g,
        g.setup(0.0, Some(-1.0)),
        "fmi2SetupExperiment: expected a stopTime >= startTime = 0 but was -1",
    );
}

#[test]
fn a_discarded_step_keeps_the_last_successful_time() {
    let f = Instance::of::<Osc>("discard");
    f.initialize();
    assert_eq!(f.do_step(0.0, 0.5), OK);
    let terminated = || {
        let mut v = -1;
        let status = unsafe {
            (f.functions().fmi2GetBooleanStatus)(
                f.component(),
                fmi2StatusKind_fmi2Terminated,
                &mut v,
            )
        };
        assert_eq!(status, OK);
        v
    };
    assert_eq!(terminated(), fmi2False);
    let x = f.get_real(vr::x);
    assert_eq!(f.set_real(vr::limit, 1e-9), OK);
    assert_eq!(f.do_step(0.5, 0.5), DISCARD);
    assert_eq!(terminated(), fmi2True);
    assert_eq!(f.state(), Some(State::StepDiscarded));
    let discard = first_record(&f, DISCARD);
    assert_eq!(discard.category, "logStatusDiscard");
    assert!(discard.message.starts_with("fmi2DoStep: |x| = "));
    assert_eq!(f.last_successful_time(), 0.5);
    assert_eq!(f.get_real(vr::x), x);
    assert_eq!(f.do_step(0.5, 0.5), ERROR);
}

#[test]
fn reset_restores_the_fresh_instance() {
    let f = with_logging::<Osc>("reset", false);
    assert_eq!(f.set_real(vr::k, 9.0), OK);
    f.initialize();
    assert_eq!(f.do_step(0.0, 0.5), OK);
    assert_eq!(set_debug_logging(&f, true, &[c"logEvents"]), OK);
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(f.state(), Some(State::Instantiated));
    f.take_records();
    f.initialize();
    assert_eq!(f.get_real(vr::k), 4.0);
    assert_eq!(f.get_real(vr::x), 1.0);
    // The logging settings of fmi2Instantiate (off) are back: no event messages.
    assert!(f.records().is_empty(), "{:?}", f.records());
    // The experiment is forgotten: the first step starts at the default start time again.
    assert_eq!(f.do_step(0.0, 0.5), OK);
}

#[test]
fn a_panic_is_an_error_not_a_crash() {
    let f = Instance::of::<Osc>("panic");
    f.initialize();
    assert_eq!(f.set_real(vr::u, PANIC_INPUT), OK);
    refused(
        &f,
        f.do_step(0.0, 0.1),
        "fmi2DoStep: internal error (panic: do_step asked to panic)",
    );
    assert_eq!(f.state(), Some(State::Error));
    assert_eq!(f.fmi2Reset(), OK);
    f.initialize();
    assert_eq!(f.do_step(0.0, 0.1), OK);
}

// ---- derivatives ----------------------------------------------------------------------------

/// `fmi2SetRealInputDerivatives` of `vrs` (`orders` and `values` as long).
fn set_input_derivatives(f: &Instance, vrs: &[u32], orders: &[i32], values: &[f64]) -> fmi2Status {
    f.fmi2SetRealInputDerivatives(Some(vrs), vrs.len(), Some(orders), Some(values))
}

/// `fmi2GetRealOutputDerivatives` of `vrs` (`orders` as long), and the derivatives.
fn get_output_derivatives(f: &Instance, vrs: &[u32], orders: &[i32]) -> (fmi2Status, Vec<f64>) {
    let mut out = vec![f64::NAN; vrs.len()];
    let status = f.fmi2GetRealOutputDerivatives(Some(vrs), vrs.len(), Some(orders), Some(&mut out));
    (status, out)
}

/// `fmi2GetDirectionalDerivative` of `unknowns` by `knowns` with the seed `dv_known`, and
/// `dvUnknown`.
fn get_directional_derivatives(
    f: &Instance,
    unknowns: &[u32],
    knowns: &[u32],
    dv_known: &[f64],
) -> (fmi2Status, Vec<f64>) {
    let mut dv_unknown = vec![f64::NAN; unknowns.len()];
    let status = f.fmi2GetDirectionalDerivative(
        Some(unknowns),
        unknowns.len(),
        Some(knowns),
        knowns.len(),
        Some(dv_known),
        Some(&mut dv_unknown),
    );
    (status, dv_unknown)
}

/// Runs one step of 1 s from rest at x = 0 with input 0 and the given input derivatives.
fn x_after_one_step(derivatives: &[(i32, f64)]) -> (Instance<'static>, f64) {
    let f = Instance::of::<Osc>("derivatives");
    assert_eq!(f.set_real(vr::x0, 0.0), OK);
    f.initialize();
    let vrs = vec![vr::u; derivatives.len()];
    let orders: Vec<i32> = derivatives.iter().map(|d| d.0).collect();
    let values: Vec<f64> = derivatives.iter().map(|d| d.1).collect();
    assert_eq!(
        set_input_derivatives(&f, &vrs, &orders, &values),
        OK,
        "{}",
        f.last_error()
    );
    assert_eq!(f.do_step(0.0, 1.0), OK);
    let x = f.get_real(vr::x);
    (f, x)
}

#[test]
fn input_derivatives_hold_for_one_step() {
    let (_, still) = x_after_one_step(&[]);
    assert_eq!(still, 0.0);
    let (f, ramp) = x_after_one_step(&[(1, 1.0)]);
    assert!(ramp > 0.0);
    let (_, ramp2) = x_after_one_step(&[(1, 1.0), (2, 1.0)]);
    assert!(ramp2 > ramp);
    // Cleared after the step: the next step is the same as one with zero derivatives given.
    let state = f.get_raw_state();
    assert_eq!(f.do_step(1.0, 1.0), OK);
    let cleared = f.get_real(vr::x);
    assert_eq!(unsafe { f.set_raw_state(state) }, OK);
    assert_eq!(
        set_input_derivatives(&f, &[vr::u, vr::u], &[1, 2], &[0.0, 0.0]),
        OK
    );
    assert_eq!(f.do_step(1.0, 1.0), OK);
    assert_eq!(f.get_real(vr::x).to_bits(), cleared.to_bits());
    unsafe { f.free_raw_state(state) };
}

#[test]
fn input_derivatives_are_checked() {
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Instantiated, &[
        (|f| set_input_derivatives(f, &[vr::x], &[1], &[1.0]),
         "fmi2SetRealInputDerivatives: 'x' is not an input (causality output)"),
        (|f| set_input_derivatives(f, &[vr::u], &[3], &[1.0]),
         "derivative of 'u': expected an order in 1..=2 but was 3"),
        (|f| set_input_derivatives(f, &[vr::u], &[1], &[f64::NAN]),
         "derivative of 'u': expected a finite value but was NaN"),
        (|f| set_input_derivatives(f, &[vr::hold], &[1], &[1.0]),
         "'hold' (value reference 13) is of type Boolean, expected Real"),
    ]);
}

#[test]
fn output_derivatives() {
    let f = Instance::of::<Osc>("outder");
    f.initialize();
    assert_eq!(f.do_step(0.0, 0.1), OK);
    let (v, a) = (f.get_real(vr::v), f.get_real(vr::a));
    let (status, out) = get_output_derivatives(&f, &[vr::x, vr::x, vr::v], &[1, 2, 1]);
    assert_eq!(status, OK);
    assert_eq!(out, [v, a, a]);
    refused(
        &f,
        get_output_derivatives(&f, &[vr::x], &[3]).0,
        "fmi2GetRealOutputDerivatives: derivative of 'x': expected an order in 1..=2 but was 3",
    );
    #[rustfmt::skip]
    refused_on_fresh::<Osc>(Fresh::Initialized, &[
        (|f| get_output_derivatives(f, &[vr::u], &[1]).0, "'u' is not an output (causality input)"),
    ]);
}

#[test]
fn directional_derivatives() {
    let f = Instance::of::<Osc>("dir");
    f.initialize();
    let knowns = [vr::u, vr::k];
    let dv_known = [2.0, 0.5];
    assert_eq!(
        get_directional_derivatives(&f, &[vr::a, vr::x], &knowns, &dv_known).0,
        ERROR,
        "x by k has no partial derivative in the test model"
    );
    let g = Instance::of::<Osc>("dir2");
    g.initialize();
    let x = g.get_real(vr::x);
    let (status, out) = get_directional_derivatives(&g, &[vr::a], &knowns, &dv_known);
    assert_eq!(status, OK);
    assert_eq!(out[0], 2.0 * 1.0 + 0.5 * (-x));
}

#[test]
fn unsupported_capabilities_are_errors_with_reasons() {
    use common::bare_vr::{s, y};
    #[rustfmt::skip]
    refused_on_fresh::<Bare>(Fresh::Initialized, &[
        (|f| set_input_derivatives(f, &[s], &[1], &[1.0]),
         "fmi2SetRealInputDerivatives: not supported by this model (canInterpolateInputs is false)"),
        (|f| get_output_derivatives(f, &[y], &[1]).0,
         "not supported by this model (maxOutputDerivativeOrder is 0)"),
        (|f| get_directional_derivatives(f, &[y], &[s], &[1.0]).0,
         "not supported by this model (providesDirectionalDerivative is false)"),
    ]);
}

// ---- logging --------------------------------------------------------------------------------

#[test]
fn debug_logging_categories() {
    let f = with_logging::<Osc>("log", false);
    // Off: no debug messages.
    f.initialize();
    assert!(f.records().is_empty(), "{:?}", f.records());
    // logEvents only.
    assert_eq!(set_debug_logging(&f, true, &[c"logEvents"]), OK);
    assert_eq!(f.fmi2Terminate(), OK);
    let records = f.records();
    assert!(!records.is_empty());
    assert!(
        records
            .iter()
            .all(|r| r.category == "logEvents" && r.status == OK),
        "{records:?}"
    );
    assert!(has(&f.messages(), "terminated"));
    // n = 0: every category, call traces (logAll) included.
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(set_debug_logging(&f, true, &[]), OK);
    f.take_records();
    f.initialize();
    assert!(f.records().iter().any(|r| r.category == "logAll"));
    assert!(f.records().iter().any(|r| r.category == "logEvents"));
}

#[test]
fn unknown_categories_are_refused() {
    let f = Instance::of::<Osc>("cat");
    // A `%` in the text must reach the host as text, never as a format.
    assert_eq!(
        set_debug_logging(&f, true, &[c"logEvents", c"%s%n%s"]),
        ERROR
    );
    let r = first_record(&f, ERROR);
    assert!(
        r.message.starts_with(
            "fmi2SetDebugLogging: unknown log category '%s%n%s' (expected one of logStatusWarning"
        ),
        "{}",
        r.message
    );
    assert_eq!(r.category, "logStatusError");
    assert_eq!(r.instance, "cat");
}

#[test]
fn errors_are_reported_with_logging_off() {
    let f = with_logging::<Osc>("off", false);
    f.initialize();
    assert_eq!(set_debug_logging(&f, false, &[]), OK);
    assert_eq!(f.set_real(vr::x, 1.0), ERROR);
    let records = f.records();
    assert_eq!(records.len(), 1, "{records:?}");
    assert_eq!(
        records[0].message,
        "fmi2SetReal: cannot set 'x' (causality output)"
    );
    assert_eq!(records[0].category, "logStatusError");
    assert_eq!(records[0].status, ERROR);
}

// ---- threads --------------------------------------------------------------------------------

/// Runs `n` steps with input `u` and returns the trajectory of x.
fn run(f: &Instance<'static>, n: usize, u: f64) -> Vec<f64> {
    assert_eq!(f.set_real(vr::u, u), OK);
    f.initialize();
    let mut t = 0.0;
    let mut xs = Vec::with_capacity(n);
    for _ in 0..n {
        assert_eq!(f.do_step(t, 0.01), OK, "{}", f.last_error());
        t += 0.01;
        xs.push(f.get_real(vr::x));
    }
    xs
}

#[test]
fn two_instances_on_two_threads() {
    let reference_a = run(&Instance::of::<Osc>("ref-a"), 2000, 0.5);
    let reference_b = run(&Instance::of::<Osc>("ref-b"), 2000, -1.5);
    let a = Instance::of::<Osc>("a");
    let b = Instance::of::<Osc>("b");
    let ta = std::thread::spawn(move || run(&a, 2000, 0.5));
    let tb = std::thread::spawn(move || run(&b, 2000, -1.5));
    let (xa, xb) = (ta.join().expect("thread a"), tb.join().expect("thread b"));
    assert_eq!(xa, reference_a);
    assert_eq!(xb, reference_b);
    assert_ne!(xa, xb);
}

/// An instance created on one thread and stepped on another (some masters do).
#[test]
fn an_instance_moves_between_threads() {
    let f = Instance::of::<Osc>("moving");
    f.initialize();
    let f = std::thread::spawn(move || {
        assert_eq!(f.do_step(0.0, 0.1), OK);
        f
    })
    .join()
    .expect("thread");
    assert_eq!(f.do_step(0.1, 0.1), OK);
    assert!(f.records().iter().all(|r| r.instance == "moving"));
}

/// Instances share nothing: logging settings and values of one do not touch the other.
#[test]
fn instances_are_independent() {
    let a = with_logging::<Osc>("a", false);
    let b = with_logging::<Osc>("b", false);
    assert_eq!(set_debug_logging(&a, true, &[c"logEvents"]), OK);
    assert_eq!(a.set_real(vr::k, 9.0), OK);
    a.initialize();
    b.initialize();
    assert!(a.records().iter().any(|r| r.category == "logEvents"));
    assert!(b.records().is_empty(), "{:?}", b.records());
    assert_eq!(a.get_real(vr::omega), 3.0);
    assert_eq!(b.get_real(vr::omega), 2.0);
    assert!(a.records().iter().all(|r| r.instance == "a"));
}
