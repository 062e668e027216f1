//! Every refused call is logged with the function, the variable and the reason (a table of
//! refused calls, on the controller); with logging off nothing is formatted: the OK path
//! allocates exactly as much as with no logger at all (a counting global allocator), and the
//! logger is never called.

use fmu::c::*;
use ftsmc_controller::vars::vr;
use ftsmc_controller::Controller;
use reliability::host::Host;
use reliability::sink::Sink;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::ptr::{null, null_mut};

// ---- a per-thread counting allocator ---------------------------------------------------------

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: the caller's layout.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: allocated above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: allocated above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// ---- the table of refused calls -------------------------------------------------------------

/// Where the refused call is made.
#[derive(Clone, Copy)]
enum Setup {
    Instantiated,
    Stepping,
}

type Call = fn(&mut Host<Controller>) -> fmi2Status;

/// `(what, setup, call, function, fragments the message must contain)`.
const REFUSED: &[(&str, Setup, Call, &str, &[&str])] = &[
    (
        "set an output",
        Setup::Stepping,
        |h| h.set_real(&[vr::U1], &[1.0]),
        "fmi2SetReal",
        &["'U1'", "causality output"],
    ),
    (
        "NaN measurement",
        Setup::Stepping,
        |h| h.set_real(&[vr::theta2], &[f64::NAN]),
        "fmi2SetReal",
        &["'theta2'", "expected a finite value", "NaN"],
    ),
    (
        "infinite reference",
        Setup::Instantiated,
        |h| h.set_real(&[vr::yr1], &[f64::INFINITY]),
        "fmi2SetReal",
        &["'yr1'", "expected a finite value", "inf"],
    ),
    (
        "unknown value reference",
        Setup::Stepping,
        |h| h.set_real(&[9999], &[0.0]),
        "fmi2SetReal",
        &["unknown value reference 9999"],
    ),
    (
        "fixed parameter after initialization",
        Setup::Stepping,
        |h| h.set_real(&[vr::g], &[9.81]),
        "fmi2SetReal",
        &["'g'", "in state stepComplete"],
    ),
    (
        "exponent out of range",
        Setup::Instantiated,
        |h| h.set_real(&[vr::alpha12], &[2.0]),
        "fmi2SetReal",
        &["'alpha12'", "expected a value in [0, 1] but was 2"],
    ),
    (
        "enumeration value not an item",
        Setup::Instantiated,
        |h| h.set_integer(&[vr::law], &[7]),
        "fmi2SetInteger",
        &["'law'", "expected one of", "but was 7"],
    ),
    (
        "Real through fmi2SetInteger",
        Setup::Instantiated,
        |h| h.set_integer(&[vr::theta1], &[1]),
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
        |h| h.terminate(),
        "fmi2Terminate",
        &["not allowed in state instantiated"],
    ),
    (
        "NULL value array",
        Setup::Stepping,
        |h| unsafe {
            fmu::fmi2::fmi2GetReal::<Controller>(h.component(), [vr::U1].as_ptr(), 1, null_mut())
        },
        "fmi2GetReal",
        &["value[] is NULL but its length is 1"],
    ),
    (
        "garbage FMU state",
        Setup::Stepping,
        |h| unsafe {
            let mut p: fmi2FMUstate = null_mut();
            let blob = [7u8; 40];
            fmu::fmi2::fmi2DeSerializeFMUstate::<Controller>(
                h.component(),
                blob.as_ptr().cast(),
                blob.len(),
                &mut p,
            )
        },
        "fmi2DeSerializeFMUstate",
        &["not a serialized FMU state"],
    ),
    (
        "NULL FMU state",
        Setup::Stepping,
        |h| unsafe { fmu::fmi2::fmi2SetFMUstate::<Controller>(h.component(), null_mut()) },
        "fmi2SetFMUstate",
        &["FMUstate is NULL"],
    ),
    (
        "unknown log category",
        Setup::Instantiated,
        |h| unsafe {
            let names = [c"logNothing".as_ptr()];
            fmu::fmi2::fmi2SetDebugLogging::<Controller>(h.component(), 1, 1, names.as_ptr())
        },
        "fmi2SetDebugLogging",
        &["unknown log category 'logNothing'"],
    ),
    (
        "status of a kind that does not exist",
        Setup::Stepping,
        |h| unsafe {
            let mut v = 0.0;
            fmu::fmi2::fmi2GetRealStatus::<Controller>(h.component(), 9, &mut v)
        },
        "fmi2GetRealStatus",
        &["unknown fmi2StatusKind 9"],
    ),
];

#[test]
fn every_refused_call_is_logged_with_function_variable_and_reason() {
    for &(what, setup, call, function, fragments) in REFUSED {
        // Debug logging off: refusals (errors) are reported anyway.
        let mut host = Host::<Controller>::new("ctl", Some(Sink::recording()), false);
        if let Setup::Stepping = setup {
            host.initialize();
        }
        host.records();
        let status = call(&mut host);
        assert_eq!(status, fmi2Status_fmi2Error, "{what}");
        let records = host.records();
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
    let status = unsafe { fmu::fmi2::fmi2DoStep::<Controller>(null_mut(), 0.0, 1e-3, 1) };
    assert_eq!(status, fmi2Status_fmi2Error);
    let status = unsafe { fmu::fmi2::fmi2GetReal::<Controller>(null_mut(), null(), 0, null_mut()) };
    assert_eq!(status, fmi2Status_fmi2Error);
    unsafe { fmu::fmi2::fmi2FreeInstance::<Controller>(null_mut()) };
}

// ---- logging off costs nothing --------------------------------------------------------------

/// Allocations made by a fixed workload of successful calls (set, step, get, status).
fn workload(host: &mut Host<Controller>) -> usize {
    host.initialize();
    let inputs = [vr::theta1, vr::dtheta1, vr::theta2, vr::dtheta2];
    let outputs = [vr::U1, vr::U2, vr::S1, vr::S2];
    let mut out = [0.0; 4];
    let before = allocations();
    for i in 0..500 {
        let t = i as f64 * 1e-3;
        assert_eq!(
            host.set_real(&inputs, &[0.1, 0.0, -0.1, 0.0]),
            fmi2Status_fmi2OK
        );
        assert_eq!(host.do_step(t, 1e-3), fmi2Status_fmi2OK);
        let status = unsafe {
            fmu::fmi2::fmi2GetReal::<Controller>(
                host.component(),
                outputs.as_ptr(),
                outputs.len(),
                out.as_mut_ptr(),
            )
        };
        assert_eq!(status, fmi2Status_fmi2OK);
        let _ = host.last_successful_time();
    }
    allocations() - before
}

#[test]
fn with_logging_off_nothing_is_formatted() {
    let mut no_logger = Host::<Controller>::quiet();
    let baseline = workload(&mut no_logger);

    let mut off = Host::<Controller>::new("off", Some(Sink::counting()), false);
    let with_logging_off = workload(&mut off);
    assert_eq!(
        off.sink.count(),
        0,
        "the logger was called with logging off"
    );
    assert_eq!(
        with_logging_off, baseline,
        "logging off allocates more than no logger: something is formatted"
    );

    // The same workload with logging on does format (the check above could not pass by luck).
    let mut on = Host::<Controller>::new("on", Some(Sink::counting()), true);
    let with_logging_on = workload(&mut on);
    assert!(on.sink.count() >= 4 * 500, "{}", on.sink.count());
    assert!(
        with_logging_on > baseline,
        "{with_logging_on} vs {baseline}"
    );
    eprintln!(
        "allocations for 500 x (set, step, get, status): no logger {baseline}, logging off \
         {with_logging_off}, logging on {with_logging_on} ({} messages)",
        on.sink.count()
    );
}
