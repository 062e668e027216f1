//! Every refused call is logged with the function, the variable and the reason (a table of
//! refused calls, on the controller); with logging off nothing is formatted: the OK path
//! allocates exactly as much as with no logger at all (a counting global allocator), and the
//! logger is never called.

use fmu::c::*;
use fmu_host::Sink;
use fmu_host::{FmuStates, Functions, Instance, StateArg};
use ftsmc_controller::vars::vr;
use ftsmc_controller::Controller;

// ---- the table of refused calls -------------------------------------------------------------

/// Where the refused call is made.
#[derive(Clone, Copy)]
enum Setup {
    Instantiated,
    Stepping,
}

type Call = fn(&mut Instance) -> fmi2Status;

/// `(what, setup, call, function, fragments the message must contain)`.
const REFUSED: &[(&str, Setup, Call, &str, &[&str])] = &[
    (
        "set an output",
        Setup::Stepping,
        |h| h.set_reals(&[vr::U1], &[1.0]),
        "fmi2SetReal",
        &["'U1'", "causality output"],
    ),
    (
        "NaN measurement",
        Setup::Stepping,
        |h| h.set_reals(&[vr::theta2], &[f64::NAN]),
        "fmi2SetReal",
        &["'theta2'", "expected a finite value", "NaN"],
    ),
    (
        "infinite reference",
        Setup::Instantiated,
        |h| h.set_reals(&[vr::yr1], &[f64::INFINITY]),
        "fmi2SetReal",
        &["'yr1'", "expected a finite value", "inf"],
    ),
    (
        "unknown value reference",
        Setup::Stepping,
        |h| h.set_reals(&[9999], &[0.0]),
        "fmi2SetReal",
        &["unknown value reference 9999"],
    ),
    (
        "fixed parameter after initialization",
        Setup::Stepping,
        |h| h.set_reals(&[vr::g], &[9.81]),
        "fmi2SetReal",
        &["'g'", "in state stepComplete"],
    ),
    (
        "exponent out of range",
        Setup::Instantiated,
        |h| h.set_reals(&[vr::alpha12], &[2.0]),
        "fmi2SetReal",
        &["'alpha12'", "expected a value in [0, 1] but was 2"],
    ),
    (
        "enumeration value not an item",
        Setup::Instantiated,
        |h| h.set_integer(vr::law, 7),
        "fmi2SetInteger",
        &["'law'", "expected one of", "but was 7"],
    ),
    (
        "Real through fmi2SetInteger",
        Setup::Instantiated,
        |h| h.set_integer(vr::theta1, 1),
        "fmi2SetInteger",
        &["'theta1'", "is of type Real"],
    ),
    (
        "zero step",
        Setup::Stepping,
        |h| h.do_step(0.0, 0.0),
        "fmi2DoStep",
        &["communicationStepSize", "but was 0"],
    ),
    (
        "NaN step",
        Setup::Stepping,
        |h| h.do_step(0.0, f64::NAN),
        "fmi2DoStep",
        &["communicationStepSize", "NaN"],
    ),
    (
        "step not at the current time",
        Setup::Stepping,
        |h| h.do_step(5.0, 1e-3),
        "fmi2DoStep",
        &["currentCommunicationPoint", "but was 5"],
    ),
    (
        "step before initialization",
        Setup::Instantiated,
        |h| h.do_step(0.0, 1e-3),
        "fmi2DoStep",
        &["not allowed in state instantiated"],
    ),
    (
        "terminate before initialization",
        Setup::Instantiated,
        |h| h.fmi2Terminate(),
        "fmi2Terminate",
        &["not allowed in state instantiated"],
    ),
    (
        "NULL value array",
        Setup::Stepping,
        |h| h.fmi2GetReal(Some(&[vr::U1]), 1, None),
        "fmi2GetReal",
        &["value[] is NULL but its length is 1"],
    ),
    (
        "garbage FMU state",
        Setup::Stepping,
        |h| {
            let blob = [7u8; 40];
            h.deserialize_fmu_state(Some(&blob), blob.len(), StateArg::New)
                .0
        },
        "fmi2DeSerializeFMUstate",
        &["not a serialized FMU state"],
    ),
    (
        "NULL FMU state",
        Setup::Stepping,
        |h| h.set_fmu_state(None),
        "fmi2SetFMUstate",
        &["FMUstate is NULL"],
    ),
    (
        "unknown log category",
        Setup::Instantiated,
        |h| h.fmi2SetDebugLogging(1, 1, Some(&[Some(c"logNothing")])),
        "fmi2SetDebugLogging",
        &["unknown log category 'logNothing'"],
    ),
    (
        "status of a kind that does not exist",
        Setup::Stepping,
        |h| h.fmi2GetRealStatus(9, Some(&mut 0.0)),
        "fmi2GetRealStatus",
        &["unknown fmi2StatusKind 9"],
    ),
];

#[test]
fn every_refused_call_is_logged_with_function_variable_and_reason() {
    for &(what, setup, call, function, fragments) in REFUSED {
        // Debug logging off: refusals (errors) are reported anyway.
        let mut host = Instance::with_sink::<Controller>("ctl", Some(Sink::recording()), false);
        if let Setup::Stepping = setup {
            host.initialize();
        }
        host.take_records();
        let status = call(&mut host);
        assert_eq!(status, fmi2Status_fmi2Error, "{what}");
        let records = host.take_records();
        assert_eq!(records.len(), 1, "{what}: {records:?}");
        let r = &records[0];
        assert_eq!(r.status, fmi2Status_fmi2Error, "{what}");
        assert_eq!(r.category, "logStatusError", "{what}");
        assert_eq!(r.instance, "ctl", "{what}");
        assert!(
            r.message.starts_with(&format!("{function}: ")),
            "{what}: {}",
            r.message
        );
        for f in fragments {
            assert!(r.message.contains(f), "{what}: '{f}' not in {}", r.message);
        }
    }
}

#[test]
fn a_null_instance_is_refused_without_a_crash() {
    // Nothing to log with: the status says it.
    let null = Instance::null(Functions::in_process::<Controller>());
    assert_eq!(null.fmi2DoStep(0.0, 1e-3, 1), fmi2Status_fmi2Error);
    assert_eq!(null.fmi2GetReal(None, 0, None), fmi2Status_fmi2Error);
    // fmi2FreeInstance(NULL)
    drop(null);
}

// ---- logging off costs nothing --------------------------------------------------------------

/// Allocations made by a fixed workload of successful calls (set, step, get, status).
fn workload(host: &mut Instance) -> u64 {
    host.initialize();
    let inputs = [vr::theta1, vr::dtheta1, vr::theta2, vr::dtheta2];
    let outputs = [vr::U1, vr::U2, vr::S1, vr::S2];
    let mut out = [0.0; 4];
    let calls = allocation_counter::measure(|| {
        for i in 0..500 {
            let t = i as f64 * 1e-3;
            assert_eq!(
                host.set_reals(&inputs, &[0.1, 0.0, -0.1, 0.0]),
                fmi2Status_fmi2OK
            );
            assert_eq!(host.do_step(t, 1e-3), fmi2Status_fmi2OK);
            assert_eq!(host.get_reals_into(&outputs, &mut out), fmi2Status_fmi2OK);
            let _ = host.last_successful_time();
        }
    });
    calls.count_total
}

#[test]
fn with_logging_off_nothing_is_formatted() {
    let mut no_logger = Instance::quiet::<Controller>();
    let baseline = workload(&mut no_logger);

    let mut off = Instance::with_sink::<Controller>("off", Some(Sink::counting()), false);
    let with_logging_off = workload(&mut off);
    assert_eq!(
        off.sink().map_or(0, Sink::count),
        0,
        "the logger was called with logging off"
    );
    assert_eq!(
        with_logging_off, baseline,
        "logging off allocates more than no logger: something is formatted"
    );

    // The same workload with logging on does format (the check above could not pass by luck).
    let mut on = Instance::with_sink::<Controller>("on", Some(Sink::counting()), true);
    let with_logging_on = workload(&mut on);
    assert!(
        on.sink().map_or(0, Sink::count) >= 4 * 500,
        "{}",
        on.sink().map_or(0, Sink::count)
    );
    assert!(
        with_logging_on > baseline,
        "{with_logging_on} vs {baseline}"
    );
    eprintln!(
        "allocations for 500 x (set, step, get, status): no logger {baseline}, logging off \
         {with_logging_off}, logging on {with_logging_on} ({} messages)",
        on.sink().map_or(0, Sink::count)
    );
}
