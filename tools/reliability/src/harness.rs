//! The FMI call-sequence interpreter shared by the fuzz targets and the corpus replay.
//!
//! [`run`] reads `data` as a program: each operation is one byte choosing an FMI function,
//! followed by the bytes of its arguments (instance slot, value references, values, step sizes,
//! null pointers, FMU states, serialized blobs). It calls the generic functions of
//! [`fmu::fmi2`] in-process, as a host would, within the host's obligations of FMI 2.0.5
//! section 2.1: every pointer is NULL or valid (an array with its true length), instances and
//! FMU states are only used while alive. Everything else is fair game: wrong states, unknown
//! value references, NaN and infinities, subnormals, zero, negative and huge step sizes, NULL
//! where the standard does not allow it, foreign, truncated and corrupted serialized states
//! (also with a recomputed checksum, so that the decoder itself is exercised), and reset,
//! terminate and free in any order.
//!
//! After every call it checks (a panic here is a finding):
//! - the status is one of `fmi2OK` .. `fmi2Fatal` (never `fmi2Pending`);
//! - `fmi2Error` leaves the instance in error (or fatal), `fmi2Fatal` in fatal; in fatal every
//!   call but `fmi2FreeInstance` answers `fmi2Fatal`; leaving error takes `fmi2Reset` or
//!   `fmi2SetFMUstate`;
//! - a call with a NULL instance answers `fmi2Error`;
//! - the instance's tag says whether the hot paths may be taken ([`fmu::fmi2::tag_is_current`]);
//! - every `fmi2Error`/`fmi2Fatal` of an instance with a logger was logged, with status error or
//!   fatal, as `"<function>: <reason>"`; every message names the instance's own name and a
//!   declared category; with debug logging off only error and fatal messages arrive;
//! - `fmi2DoStep`: `fmi2OK` ends in stepComplete with `fmi2LastSuccessfulTime == t + h`;
//!   `fmi2Discard` ends in stepFailed with a last successful time in `[t, t + h]`;
//! - `fmi2Reset` ends in instantiated; `fmi2SetFMUstate` restores the state-machine state of the
//!   snapshot; a serialized state deserializes and serializes again to the same bytes; a step
//!   from a restored state repeats the original step bit for bit;
//! - `fmi2Instantiate` returns an instance exactly when its arguments are valid.
//!
//! A panic caught inside the layer (reported to the host as `fmi2Error`) is also a finding:
//! under libFuzzer the panic hook aborts; in [`run`] outside libFuzzer it fails at the end.

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use crate::sink::{Record, Sink};
use crate::{callbacks, guid};
use fmu::c::*;
use fmu::fmi2 as ffi;
use fmu::fmu_state::fnv1a;
use fmu::state::State;
use fmu::{Kind, Model, LOG_CATEGORIES};
use std::cell::Cell;
use std::ffi::CString;
use std::marker::PhantomData;
use std::os::raw::c_char;
use std::ptr::{null, null_mut};
use std::sync::Once;

/// Operations per input, instances at once, FMU states per instance, blobs kept.
const MAX_OPS: usize = 256;
const SLOTS: usize = 3;
const MAX_STATES: usize = 4;
const MAX_BLOBS: usize = 4;

const INTERESTING: [f64; 36] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    0.3,
    -0.5,
    2.0,
    10.0,
    100.0,
    1e3,
    1e6,
    1e9,
    1e15,
    1e100,
    1e300,
    f64::MAX,
    -f64::MAX,
    f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e-300,
    1e-9,
    1e-14,
    1e-16,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -1e6,
    -1e300,
    std::f64::consts::PI,
    0.1,
    1e-3,
    9.8,
    0.999,
    -f64::NAN,
];

const STEPS: [f64; 20] = [
    1e-3,
    1e-2,
    0.1,
    5e-4,
    1.0,
    0.0,
    -0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e300,
    f64::MAX,
    5e-324,
    1e-300,
    1e-15,
    10.0,
    100.0,
    1e6,
    2.5e-3,
];

const CATEGORY_NAMES: [&std::ffi::CStr; 9] = [
    c"logStatusWarning",
    c"logStatusDiscard",
    c"logStatusError",
    c"logStatusFatal",
    c"logEvents",
    c"logAll",
    c"logBogus",
    c"",
    c"LOGALL",
];

thread_local! {
    static PANICKED: Cell<usize> = const { Cell::new(0) };
}

/// Counts panics on this thread (the layer catches them; the hook still sees them), then runs
/// the hook that was there before (libFuzzer's aborts).
fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICKED.with(|p| p.set(p.get() + 1));
            previous(info);
        }));
    });
}

/// The CPU time of the calling thread: the per-call bound is on CPU, not wall-clock, time, so
/// that a loaded machine does not make a bounded call look like a hang.
#[cfg(target_os = "linux")]
fn thread_cpu_time() -> std::time::Duration {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid out-pointer; the clock exists on Linux.
    if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return std::time::Duration::ZERO;
    }
    std::time::Duration::new(t.tv_sec as u64, t.tv_nsec as u32)
}

#[cfg(not(target_os = "linux"))]
fn thread_cpu_time() -> std::time::Duration {
    std::time::Duration::ZERO
}

/// `RELIABILITY_TRACE=1` prints every call, its status and what it logged (to read a
/// reproducer).
fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("RELIABILITY_TRACE").is_some())
}

/// Runs the program `data` against model `M`; panics on a broken invariant.
pub fn run<M: Model>(data: &[u8]) {
    run_with_limit::<M>(data, None);
}

/// [`run`], and each FMI call must return within `limit` (the fuzz targets use 5 s: a bound
/// per call, where libFuzzer's `-timeout` bounds a whole input).
pub fn run_with_limit<M: Model>(data: &[u8], limit: Option<std::time::Duration>) {
    install_panic_hook();
    let panics_before = PANICKED.with(Cell::get);
    let mut host = Host::<M>::new(data);
    host.limit = limit;
    let mut ops = 0;
    while !host.input.done() && ops < MAX_OPS {
        host.op();
        ops += 1;
    }
    host.cleanup();
    let panics = PANICKED.with(Cell::get) - panics_before;
    assert!(
        panics == 0,
        "{panics} panic(s) inside the FMU, caught by the layer"
    );
}

// ---- input ----------------------------------------------------------------------------------

struct Bytes<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Bytes<'a> {
    fn done(&self) -> bool {
        self.pos >= self.data.len()
    }

    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    fn take(&mut self, n: usize) -> &'a [u8] {
        let start = self.pos.min(self.data.len());
        let end = (start + n).min(self.data.len());
        self.pos += n;
        &self.data[start..end]
    }

    fn u64(&mut self) -> u64 {
        let mut b = [0u8; 8];
        let s = self.take(8);
        b[..s.len()].copy_from_slice(s);
        u64::from_le_bytes(b)
    }

    fn u32(&mut self) -> u32 {
        let mut b = [0u8; 4];
        let s = self.take(4);
        b[..s.len()].copy_from_slice(s);
        u32::from_le_bytes(b)
    }

    fn below(&mut self, n: usize) -> usize {
        usize::from(self.u8()) % n.max(1)
    }

    fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }

    fn f64(&mut self) -> f64 {
        let b = self.u8();
        if b < 0xe0 {
            INTERESTING[usize::from(b) % INTERESTING.len()]
        } else {
            f64::from_bits(self.u64())
        }
    }

    fn step(&mut self) -> f64 {
        let b = self.u8();
        if b < 0xe0 {
            STEPS[usize::from(b) % STEPS.len()]
        } else {
            self.f64()
        }
    }

    fn i32(&mut self) -> i32 {
        match self.u8() % 8 {
            0 => 0,
            1 => 1,
            2 => 2,
            3 => -1,
            4 => i32::MAX,
            5 => i32::MIN,
            6 => i32::from(self.u8()),
            _ => self.u32() as i32,
        }
    }

    fn fmi_bool(&mut self) -> fmi2Boolean {
        match self.u8() % 4 {
            0 => fmi2False,
            1 | 2 => fmi2True,
            _ => self.u32() as i32,
        }
    }
}

/// An array argument: `n` elements, or NULL (possibly with `n > 0`).
enum Array {
    Null(usize),
    Len(usize),
}

// ---- the host -------------------------------------------------------------------------------

struct Slot {
    c: fmi2Component,
    sink: Box<Sink>,
    logger: bool,
    name: String,
    initial_logging_on: bool,
    /// Whether debug logging is off (only error and fatal messages may arrive).
    logging_off: bool,
    /// Live FMU states of this instance, with the state-machine state they hold (if known).
    states: Vec<(fmi2FMUstate, Option<State>)>,
}

struct Host<'a, M> {
    input: Bytes<'a>,
    slots: [Option<Slot>; SLOTS],
    blobs: Vec<Vec<u8>>,
    reals: Vec<u32>,
    limit: Option<std::time::Duration>,
    _model: PhantomData<M>,
}

fn status_ok(s: fmi2Status) -> bool {
    s == fmi2Status_fmi2OK || s == fmi2Status_fmi2Warning
}

/// Bit patterns, so that NaN compares equal to itself.
fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

impl<'a, M: Model> Host<'a, M> {
    fn new(data: &'a [u8]) -> Self {
        let reals = M::variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
            .map(|(i, _)| i as u32)
            .collect();
        Self {
            input: Bytes { data, pos: 0 },
            slots: [None, None, None],
            blobs: Vec::new(),
            reals,
            limit: None,
            _model: PhantomData,
        }
    }

    fn nvars() -> u32 {
        M::variables().len() as u32
    }

    fn vr(&mut self) -> u32 {
        let n = Self::nvars();
        match self.input.u8() % 8 {
            0..=5 => u32::from(self.input.u8()) % n,
            6 => n + u32::from(self.input.u8() % 4),
            _ => self.input.u32(),
        }
    }

    fn array(&mut self) -> Array {
        match self.input.u8() % 16 {
            0 => Array::Null(0),
            1 => Array::Null(1 + usize::from(self.input.u8() % 4)),
            2 => Array::Null(usize::MAX),
            n => Array::Len(usize::from(n % 5)),
        }
    }

    fn c(&self, s: usize) -> fmi2Component {
        self.slots[s].as_ref().map_or(null_mut(), |sl| sl.c)
    }

    fn state(&self, s: usize) -> Option<State> {
        // SAFETY: the slot's instance is live (or NULL).
        unsafe { ffi::instance_state::<M>(self.c(s)) }
    }

    /// Calls `f` with slot `s`'s instance (NULL when the slot is empty) and checks the
    /// invariants of the module documentation.
    fn call(
        &mut self,
        s: usize,
        name: &str,
        f: impl FnOnce(fmi2Component) -> fmi2Status,
    ) -> fmi2Status {
        let c = self.c(s);
        let before = self.state(s);
        let clock = std::time::Instant::now();
        let cpu = thread_cpu_time();
        let status = f(c);
        let elapsed = clock.elapsed();
        let cpu = thread_cpu_time().saturating_sub(cpu);
        if let Some(limit) = self.limit {
            assert!(cpu <= limit, "{name} took {cpu:?} of CPU (limit {limit:?})");
        }
        assert!(status <= fmi2Status_fmi2Fatal, "{name}: status {status}");
        let Some(slot) = self.slots[s].as_mut() else {
            assert_eq!(status, fmi2Status_fmi2Error, "{name} with a NULL instance");
            return status;
        };
        let before = before.unwrap_or(State::Fatal);
        // SAFETY: live instance.
        let after = unsafe { ffi::instance_state::<M>(slot.c) }.expect("a live instance");
        // SAFETY: live instance.
        let tag_current = unsafe { ffi::tag_is_current::<M>(slot.c) };
        assert_eq!(
            tag_current,
            Some(true),
            "{name}: the hot paths' tag is stale"
        );
        if before == State::Fatal {
            assert_eq!(status, fmi2Status_fmi2Fatal, "{name} in fatal");
        }
        match status {
            fmi2Status_fmi2Error => assert!(
                matches!(after, State::Error | State::Fatal),
                "{name}: fmi2Error left state {after:?}"
            ),
            fmi2Status_fmi2Fatal => assert_eq!(after, State::Fatal, "{name}: fmi2Fatal"),
            _ => {
                if before == State::Error && name != "fmi2Reset" && name != "fmi2SetFMUstate" {
                    assert_eq!(after, State::Error, "{name} left the error state");
                }
            }
        }
        let records = slot.sink.take();
        if name == "fmi2Reset" && status_ok(status) {
            // Messages after the reset follow the settings of fmi2Instantiate again.
            slot.logging_off &= !slot.initial_logging_on;
        }
        if trace() {
            eprintln!(
                "[{s}] {name} -> {status} ({before:?} -> {after:?}) in {elapsed:?} (CPU {cpu:?}) {records:?}"
            );
        }
        check_records(slot, name, status, &records);
        if name == "fmi2Reset" && status_ok(status) {
            assert_eq!(after, State::Instantiated, "fmi2Reset");
            slot.logging_off = !slot.initial_logging_on;
        }
        status
    }

    // ---- operations -------------------------------------------------------------------------

    fn op(&mut self) {
        let s = self.input.below(SLOTS);
        match self.input.u8() % 32 {
            0 | 1 => self.instantiate(s),
            2 => self.free(s),
            3 => self.setup_experiment(s),
            4 => {
                self.call(s, "fmi2EnterInitializationMode", |c| unsafe {
                    ffi::fmi2EnterInitializationMode::<M>(c)
                });
            }
            5 => {
                self.call(s, "fmi2ExitInitializationMode", |c| unsafe {
                    ffi::fmi2ExitInitializationMode::<M>(c)
                });
            }
            6 => {
                self.call(s, "fmi2Terminate", |c| unsafe {
                    ffi::fmi2Terminate::<M>(c)
                });
            }
            7 => {
                self.call(s, "fmi2Reset", |c| unsafe { ffi::fmi2Reset::<M>(c) });
            }
            8 | 9 => self.set_real(s),
            10 => self.get_real(s),
            11 => self.set_integer(s),
            12 => self.get_integer(s),
            13 => self.set_boolean(s),
            14 => self.get_boolean(s),
            15 => self.strings(s),
            16 | 17 => self.do_step(s),
            18 => self.steps(s),
            19 => self.get_fmu_state(s),
            20 => self.set_fmu_state(s),
            21 => self.free_fmu_state(s),
            22 => self.serialize(s),
            23 | 24 => self.deserialize(s),
            25 => self.derivatives(s),
            26 => self.status_queries(s),
            27 => self.set_debug_logging(s),
            28 => {
                self.call(s, "fmi2CancelStep", |c| unsafe {
                    ffi::fmi2CancelStep::<M>(c)
                });
            }
            29 | 30 => self.initialize(s),
            _ => self.replay_step(s),
        }
    }

    fn instantiate(&mut self, s: usize) {
        if self.slots[s].is_some() {
            return;
        }
        let flags = self.input.u8();
        let logger = flags & 1 == 1;
        let logging_on = flags & 2 == 2;
        let name_kind = (flags >> 2) % 4; // 0: NULL, 1: "", else a name
        let fmu_type = match (flags >> 4) % 4 {
            0 => fmi2Type_fmi2ModelExchange,
            1 => self.input.u32(),
            _ => fmi2Type_fmi2CoSimulation,
        };
        let guid_kind = (flags >> 6) % 4; // 0: NULL, 1: wrong, else right
        let functions_null = self.input.u8() % 16 == 0;
        let location_null = self.input.bool();

        let name = CString::new(format!("fuzz{s}%s%n")).unwrap_or_default();
        let right = guid::<M>();
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        let sink = Box::new(Sink::recording());
        let functions = callbacks(sink.env(), logger);
        let c = unsafe {
            ffi::fmi2Instantiate::<M>(
                match name_kind {
                    0 => null(),
                    1 => c"".as_ptr(),
                    _ => name.as_ptr(),
                },
                fmu_type,
                match guid_kind {
                    0 => null(),
                    1 => wrong.as_ptr(),
                    _ => right.as_ptr(),
                },
                if location_null {
                    null()
                } else {
                    c"file:///nonexistent/resources".as_ptr()
                },
                if functions_null { null() } else { &functions },
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        let valid = name_kind != 0
            && fmu_type == fmi2Type_fmi2CoSimulation
            && guid_kind >= 2
            && !functions_null;
        assert_eq!(!c.is_null(), valid, "fmi2Instantiate: result vs. arguments");
        let records = sink.take();
        if c.is_null() {
            if logger && !functions_null {
                assert!(
                    records.iter().any(|r| r.status == fmi2Status_fmi2Error
                        && r.message.starts_with("fmi2Instantiate: ")),
                    "fmi2Instantiate refused without a message: {records:?}"
                );
            }
            return;
        }
        assert_eq!(
            unsafe { ffi::instance_state::<M>(c) },
            Some(State::Instantiated)
        );
        let name = match name_kind {
            1 => String::new(),
            _ => name.to_string_lossy().into_owned(),
        };
        self.slots[s] = Some(Slot {
            c,
            sink,
            logger,
            name,
            initial_logging_on: logging_on,
            logging_off: !logging_on,
            states: Vec::new(),
        });
    }

    /// Frees the instance's FMU states (as a host should before freeing it), then the
    /// instance, which frees the states it could not (a fatal instance refuses
    /// fmi2FreeFMUstate) or that are left on purpose: an odd slot keeps one.
    fn free(&mut self, s: usize) {
        let Some(slot) = self.slots[s].as_mut() else {
            unsafe { ffi::fmi2FreeInstance::<M>(null_mut()) };
            return;
        };
        for (k, (mut p, _)) in std::mem::take(&mut slot.states).into_iter().enumerate() {
            if s % 2 == 1 && k == 0 {
                continue;
            }
            let status = unsafe { ffi::fmi2FreeFMUstate::<M>(slot.c, &mut p) };
            if status_ok(status) {
                assert!(p.is_null(), "fmi2FreeFMUstate left the pointer set");
            }
        }
        unsafe { ffi::fmi2FreeInstance::<M>(slot.c) };
        self.slots[s] = None;
    }

    fn setup_experiment(&mut self, s: usize) {
        let tol_def = self.input.fmi_bool();
        let tol = self.input.f64();
        let start = if self.input.bool() {
            0.0
        } else {
            self.input.f64()
        };
        let stop_def = self.input.fmi_bool();
        let stop = self.input.f64();
        self.call(s, "fmi2SetupExperiment", |c| unsafe {
            ffi::fmi2SetupExperiment::<M>(c, tol_def, tol, start, stop_def, stop)
        });
    }

    /// Setup (start 0, no stop time), enter and exit initialization: reaches stepping often.
    fn initialize(&mut self, s: usize) {
        let stop = self.input.u8();
        let (defined, stop_time) = if stop < 128 {
            (fmi2False, 0.0)
        } else {
            (fmi2True, f64::from(stop - 127) * 0.05)
        };
        self.call(s, "fmi2SetupExperiment", |c| unsafe {
            ffi::fmi2SetupExperiment::<M>(c, fmi2False, 0.0, 0.0, defined, stop_time)
        });
        self.call(s, "fmi2EnterInitializationMode", |c| unsafe {
            ffi::fmi2EnterInitializationMode::<M>(c)
        });
        if self.input.bool() {
            self.set_real(s);
        }
        self.call(s, "fmi2ExitInitializationMode", |c| unsafe {
            ffi::fmi2ExitInitializationMode::<M>(c)
        });
    }

    fn vrs(&mut self) -> (Array, Vec<u32>) {
        let a = self.array();
        let n = match a {
            Array::Len(n) => n,
            Array::Null(_) => 0,
        };
        let vrs = (0..n).map(|_| self.vr()).collect();
        (a, vrs)
    }

    fn set_real(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let values: Vec<f64> = vrs.iter().map(|_| self.input.f64()).collect();
        let null_values = self.input.u8() % 16 == 0 && !vrs.is_empty();
        if trace() {
            eprintln!("[{s}] fmi2SetReal({vrs:?}, {values:?})");
        }
        self.call(s, "fmi2SetReal", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2SetReal::<M>(c, null(), n, values.as_ptr()),
                Array::Len(n) if null_values => ffi::fmi2SetReal::<M>(c, vrs.as_ptr(), n, null()),
                Array::Len(n) => ffi::fmi2SetReal::<M>(c, vrs.as_ptr(), n, values.as_ptr()),
            }
        });
    }

    fn get_real(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let mut out = vec![0.0; vrs.len()];
        let null_out = self.input.u8() % 16 == 0 && !vrs.is_empty();
        self.call(s, "fmi2GetReal", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2GetReal::<M>(c, null(), n, out.as_mut_ptr()),
                Array::Len(n) if null_out => ffi::fmi2GetReal::<M>(c, vrs.as_ptr(), n, null_mut()),
                Array::Len(n) => ffi::fmi2GetReal::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()),
            }
        });
    }

    fn set_integer(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let values: Vec<i32> = vrs.iter().map(|_| self.input.i32()).collect();
        self.call(s, "fmi2SetInteger", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2SetInteger::<M>(c, null(), n, values.as_ptr()),
                Array::Len(n) => ffi::fmi2SetInteger::<M>(c, vrs.as_ptr(), n, values.as_ptr()),
            }
        });
    }

    fn get_integer(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let mut out = vec![0; vrs.len()];
        self.call(s, "fmi2GetInteger", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2GetInteger::<M>(c, null(), n, out.as_mut_ptr()),
                Array::Len(n) => ffi::fmi2GetInteger::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()),
            }
        });
    }

    fn set_boolean(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let values: Vec<i32> = vrs.iter().map(|_| self.input.fmi_bool()).collect();
        self.call(s, "fmi2SetBoolean", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2SetBoolean::<M>(c, null(), n, values.as_ptr()),
                Array::Len(n) => ffi::fmi2SetBoolean::<M>(c, vrs.as_ptr(), n, values.as_ptr()),
            }
        });
    }

    fn get_boolean(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let mut out = vec![0; vrs.len()];
        self.call(s, "fmi2GetBoolean", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2GetBoolean::<M>(c, null(), n, out.as_mut_ptr()),
                Array::Len(n) => ffi::fmi2GetBoolean::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()),
            }
        });
    }

    fn strings(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let set = self.input.bool();
        let texts = [c"", c"abc", c"%s%s%n"];
        let values: Vec<fmi2String> = vrs
            .iter()
            .map(|_| match self.input.u8() % 4 {
                0 => null(),
                i => texts[usize::from(i) - 1].as_ptr(),
            })
            .collect();
        let mut out: Vec<fmi2String> = vec![null(); vrs.len()];
        if set {
            self.call(s, "fmi2SetString", |c| unsafe {
                match a {
                    Array::Null(n) => ffi::fmi2SetString::<M>(c, null(), n, values.as_ptr()),
                    Array::Len(n) => ffi::fmi2SetString::<M>(c, vrs.as_ptr(), n, values.as_ptr()),
                }
            });
        } else {
            self.call(s, "fmi2GetString", |c| unsafe {
                match a {
                    Array::Null(n) => ffi::fmi2GetString::<M>(c, null(), n, out.as_mut_ptr()),
                    Array::Len(n) => ffi::fmi2GetString::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()),
                }
            });
        }
    }

    /// `fmi2LastSuccessfulTime`, if the state allows asking.
    fn last_successful_time(&mut self, s: usize) -> Option<f64> {
        if !matches!(
            self.state(s),
            Some(State::StepComplete | State::StepFailed | State::Terminated)
        ) {
            return None;
        }
        let mut t = f64::NAN;
        let status = self.call(s, "fmi2GetRealStatus", |c| unsafe {
            ffi::fmi2GetRealStatus::<M>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        });
        assert_eq!(
            status, fmi2Status_fmi2OK,
            "fmi2GetRealStatus(LastSuccessfulTime)"
        );
        Some(t)
    }

    /// One `fmi2DoStep` from `tc` by `h`, with the checks of the step's outcome.
    fn step_at(&mut self, s: usize, tc: f64, h: f64) -> fmi2Status {
        let no_prior = self.input.fmi_bool();
        if trace() {
            eprintln!("[{s}] fmi2DoStep({tc:e}, {h:e})");
        }
        let status = self.call(s, "fmi2DoStep", |c| unsafe {
            ffi::fmi2DoStep::<M>(c, tc, h, no_prior)
        });
        if self.slots[s].is_none() {
            return status;
        }
        match status {
            fmi2Status_fmi2OK | fmi2Status_fmi2Warning => {
                assert_eq!(self.state(s), Some(State::StepComplete));
                let t = self.last_successful_time(s);
                assert_eq!(
                    t.map(f64::to_bits),
                    Some((tc + h).to_bits()),
                    "time after a step"
                );
            }
            fmi2Status_fmi2Discard => {
                assert_eq!(self.state(s), Some(State::StepFailed));
                let t = self.last_successful_time(s).unwrap_or(f64::NAN);
                // `tc` may differ from the instance's time by the comparison's tolerance.
                let slack = 1e-6 * h.abs().max(tc.abs());
                assert!(
                    t >= tc - slack && t <= tc + h,
                    "fmi2Discard: last successful time {t} outside [{tc}, {}]",
                    tc + h
                );
            }
            _ => {}
        }
        status
    }

    fn do_step(&mut self, s: usize) {
        let now = self.last_successful_time(s);
        let h = self.input.step();
        let tc = match (self.input.u8() % 8, now) {
            (0..=4, Some(t)) => t,
            (5, Some(t)) => t + h * 1e-12,
            (6, Some(t)) => t - 1.0,
            _ => self.input.f64(),
        };
        self.step_at(s, tc, h);
    }

    /// Up to 32 steps of one size, at `t0 + n h` (no accumulation).
    fn steps(&mut self, s: usize) {
        let Some(t0) = self.last_successful_time(s) else {
            return;
        };
        let n = 1 + self.input.below(32);
        let h = self.input.step();
        for i in 0..n {
            let tc = t0 + i as f64 * h;
            if self.step_at(s, tc, h) != fmi2Status_fmi2OK {
                break;
            }
        }
    }

    fn new_state_slot(&mut self, s: usize) -> bool {
        self.slots[s]
            .as_ref()
            .is_some_and(|sl| sl.states.len() < MAX_STATES)
    }

    fn get_fmu_state(&mut self, s: usize) {
        let choice = self.input.u8() % 8;
        let before = self.state(s);
        if choice == 0 {
            self.call(s, "fmi2GetFMUstate", |c| unsafe {
                ffi::fmi2GetFMUstate::<M>(c, null_mut())
            });
            return;
        }
        let existing = self.slots[s]
            .as_ref()
            .filter(|sl| !sl.states.is_empty() && choice < 3)
            .map(|sl| usize::from(choice) % sl.states.len());
        if existing.is_none() && !self.new_state_slot(s) {
            return;
        }
        let mut p = existing.map_or(null_mut(), |i| self.slots[s].as_ref().unwrap().states[i].0);
        let status = self.call(s, "fmi2GetFMUstate", |c| unsafe {
            ffi::fmi2GetFMUstate::<M>(c, &mut p)
        });
        let Some(slot) = self.slots[s].as_mut() else {
            return;
        };
        if status_ok(status) {
            assert!(!p.is_null(), "fmi2GetFMUstate: OK without a state");
            match existing {
                Some(i) => {
                    assert_eq!(p, slot.states[i].0, "fmi2GetFMUstate moved a state");
                    slot.states[i].1 = before;
                }
                None => slot.states.push((p, before)),
            }
        } else if existing.is_none() {
            assert!(p.is_null(), "fmi2GetFMUstate failed but returned a state");
        }
    }

    fn pick_state(&mut self, s: usize) -> Option<usize> {
        let i = self.input.u8();
        self.slots[s]
            .as_ref()
            .filter(|sl| !sl.states.is_empty())
            .map(|sl| usize::from(i) % sl.states.len())
    }

    fn set_fmu_state(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let (p, held) = match pick {
            Some(i) => self.slots[s].as_ref().unwrap().states[i],
            None => (null_mut(), None),
        };
        let status = self.call(s, "fmi2SetFMUstate", |c| unsafe {
            ffi::fmi2SetFMUstate::<M>(c, p)
        });
        if p.is_null() && self.slots[s].is_some() {
            assert!(!status_ok(status), "fmi2SetFMUstate(NULL) accepted");
        }
        if status_ok(status) {
            if let Some(held) = held {
                assert_eq!(self.state(s), Some(held), "fmi2SetFMUstate: restored state");
            }
        }
    }

    fn free_fmu_state(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let mode = self.input.u8() % 4;
        if mode == 0 {
            self.call(s, "fmi2FreeFMUstate", |c| unsafe {
                ffi::fmi2FreeFMUstate::<M>(c, null_mut())
            });
            return;
        }
        let Some(i) = pick.filter(|_| mode != 1) else {
            let mut p: fmi2FMUstate = null_mut();
            let status = self.call(s, "fmi2FreeFMUstate", |c| unsafe {
                ffi::fmi2FreeFMUstate::<M>(c, &mut p)
            });
            let _ = status;
            return;
        };
        let mut p = self.slots[s].as_ref().unwrap().states[i].0;
        let status = self.call(s, "fmi2FreeFMUstate", |c| unsafe {
            ffi::fmi2FreeFMUstate::<M>(c, &mut p)
        });
        if status_ok(status) {
            assert!(p.is_null(), "fmi2FreeFMUstate left the pointer set");
            if let Some(slot) = self.slots[s].as_mut() {
                slot.states.swap_remove(i);
            }
        }
    }

    fn keep_blob(&mut self, blob: Vec<u8>) {
        if self.blobs.len() < MAX_BLOBS {
            self.blobs.push(blob);
        } else {
            let i = self.input.below(MAX_BLOBS);
            self.blobs[i] = blob;
        }
    }

    fn serialize(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let p = pick.map_or(null_mut(), |i| self.slots[s].as_ref().unwrap().states[i].0);
        let null_size = self.input.u8() % 16 == 0;
        let mut size = usize::MAX;
        let status = self.call(s, "fmi2SerializedFMUstateSize", |c| unsafe {
            if null_size {
                ffi::fmi2SerializedFMUstateSize::<M>(c, p, null_mut())
            } else {
                ffi::fmi2SerializedFMUstateSize::<M>(c, p, &mut size)
            }
        });
        if !status_ok(status) {
            return;
        }
        assert!(size < 1 << 24, "fmi2SerializedFMUstateSize: {size}");
        let (len, expect_ok) = match self.input.u8() % 8 {
            0 => (size.saturating_sub(1), false),
            1 => (size + 1 + self.input.below(16), true),
            _ => (size, true),
        };
        let mut buffer = vec![0xa5_u8 as c_char; len];
        let status = self.call(s, "fmi2SerializeFMUstate", |c| unsafe {
            ffi::fmi2SerializeFMUstate::<M>(c, p, buffer.as_mut_ptr(), len)
        });
        if !expect_ok {
            assert!(
                !status_ok(status),
                "fmi2SerializeFMUstate: short buffer accepted"
            );
            return;
        }
        assert!(status_ok(status), "fmi2SerializeFMUstate after its size");
        let blob: Vec<u8> = buffer.iter().map(|&b| b as u8).collect();
        // The blob reads back, and the state it gives serializes to the same bytes.
        let mut q: fmi2FMUstate = null_mut();
        let status = self.call(s, "fmi2DeSerializeFMUstate", |c| unsafe {
            ffi::fmi2DeSerializeFMUstate::<M>(c, blob.as_ptr().cast(), blob.len(), &mut q)
        });
        assert!(status_ok(status), "a serialized state does not deserialize");
        let mut again = vec![0 as c_char; size];
        let status = self.call(s, "fmi2SerializeFMUstate", |c| unsafe {
            ffi::fmi2SerializeFMUstate::<M>(c, q, again.as_mut_ptr(), size)
        });
        assert!(status_ok(status));
        assert!(
            again.iter().zip(&blob).all(|(&a, &b)| a as u8 == b),
            "serialize(deserialize(blob)) != blob"
        );
        let status = self.call(s, "fmi2FreeFMUstate", |c| unsafe {
            ffi::fmi2FreeFMUstate::<M>(c, &mut q)
        });
        assert!(status_ok(status) && q.is_null());
        self.keep_blob(blob[..size].to_vec());
    }

    /// A blob to deserialize, and whether it must be accepted.
    fn blob(&mut self) -> Option<(Vec<u8>, bool)> {
        let kind = self.input.u8() % 8;
        let pool = (!self.blobs.is_empty()).then(|| {
            let i = usize::from(self.input.u8()) % self.blobs.len();
            self.blobs[i].clone()
        });
        match (kind, pool) {
            (0 | 1, Some(b)) => Some((b, true)),
            (2, Some(mut b)) => {
                // Truncated, or with garbage appended.
                if self.input.bool() {
                    let n = self.input.below(256).min(b.len());
                    b.truncate(b.len() - n.max(1).min(b.len()));
                } else {
                    let n = 1 + self.input.below(8);
                    b.extend(self.input.take(n).iter().map(|&x| x | 1));
                }
                Some((b, false))
            }
            (3 | 4, Some(mut b)) => {
                let fix = kind == 4;
                let n = 1 + self.input.below(8);
                for _ in 0..n {
                    if b.is_empty() {
                        break;
                    }
                    let at = (self.input.u32() as usize) % b.len();
                    match self.input.u8() % 4 {
                        0 => b[at] ^= 1 << (self.input.u8() % 8),
                        1 => b[at] = 0xff,
                        2 => b[at] = 0,
                        _ => b[at] = self.input.u8(),
                    }
                }
                if fix {
                    fix_checksum(&mut b);
                }
                Some((b, false))
            }
            _ => {
                let n = self.input.below(256);
                Some((self.input.take(n).to_vec(), false))
            }
        }
    }

    fn deserialize(&mut self, s: usize) {
        let Some((blob, valid)) = self.blob() else {
            return;
        };
        let target = self.input.u8() % 8;
        let before = self.state(s);
        if target == 0 {
            // NULL FMUstate pointer, or a NULL blob with a length.
            let null_blob = self.input.bool();
            let status = self.call(s, "fmi2DeSerializeFMUstate", |c| unsafe {
                if null_blob {
                    let mut q: fmi2FMUstate = null_mut();
                    ffi::fmi2DeSerializeFMUstate::<M>(c, null(), blob.len().max(1), &mut q)
                } else {
                    ffi::fmi2DeSerializeFMUstate::<M>(
                        c,
                        blob.as_ptr().cast(),
                        blob.len(),
                        null_mut(),
                    )
                }
            });
            assert!(!status_ok(status), "fmi2DeSerializeFMUstate: NULL accepted");
            return;
        }
        let existing = if target < 3 { self.pick_state(s) } else { None };
        if existing.is_none() && !self.new_state_slot(s) {
            return;
        }
        let mut p = existing.map_or(null_mut(), |i| self.slots[s].as_ref().unwrap().states[i].0);
        let status = self.call(s, "fmi2DeSerializeFMUstate", |c| unsafe {
            ffi::fmi2DeSerializeFMUstate::<M>(c, blob.as_ptr().cast(), blob.len(), &mut p)
        });
        let Some(slot) = self.slots[s].as_mut() else {
            return;
        };
        if valid && before.is_some_and(|b| b != State::Fatal) {
            assert!(
                status_ok(status),
                "fmi2DeSerializeFMUstate refused a valid blob"
            );
        }
        if status_ok(status) {
            assert!(!p.is_null());
            match existing {
                Some(i) => {
                    assert_eq!(p, slot.states[i].0);
                    slot.states[i].1 = None;
                }
                None => slot.states.push((p, None)),
            }
        } else if existing.is_none() {
            assert!(
                p.is_null(),
                "fmi2DeSerializeFMUstate failed but returned a state"
            );
        }
    }

    fn derivatives(&mut self, s: usize) {
        let (a, unknowns) = self.vrs();
        let (b, knowns) = self.vrs();
        let dv_known: Vec<f64> = knowns.iter().map(|_| self.input.f64()).collect();
        let mut dv_unknown = vec![0.0; unknowns.len()];
        let orders: Vec<i32> = unknowns.iter().map(|_| self.input.i32()).collect();
        let values: Vec<f64> = unknowns.iter().map(|_| self.input.f64()).collect();
        let len = |x: &Array| match *x {
            Array::Null(n) | Array::Len(n) => n,
        };
        let ptr = |x: &Array, v: &Vec<u32>| match x {
            Array::Null(_) => null(),
            Array::Len(_) => v.as_ptr(),
        };
        let (na, nb) = (len(&a), len(&b));
        let (pa, pb) = (ptr(&a, &unknowns), ptr(&b, &knowns));
        match self.input.u8() % 3 {
            0 => {
                let dk = if matches!(b, Array::Null(_)) {
                    null()
                } else {
                    dv_known.as_ptr()
                };
                let du = if matches!(a, Array::Null(_)) {
                    null_mut()
                } else {
                    dv_unknown.as_mut_ptr()
                };
                self.call(s, "fmi2GetDirectionalDerivative", |c| unsafe {
                    ffi::fmi2GetDirectionalDerivative::<M>(c, pa, na, pb, nb, dk, du)
                });
            }
            1 => {
                let (po, pv) = if matches!(a, Array::Null(_)) {
                    (null(), null())
                } else {
                    (orders.as_ptr(), values.as_ptr())
                };
                self.call(s, "fmi2SetRealInputDerivatives", |c| unsafe {
                    ffi::fmi2SetRealInputDerivatives::<M>(c, pa, na, po, pv)
                });
            }
            _ => {
                let (po, pv) = if matches!(a, Array::Null(_)) {
                    (null(), null_mut())
                } else {
                    (orders.as_ptr(), dv_unknown.as_mut_ptr())
                };
                self.call(s, "fmi2GetRealOutputDerivatives", |c| unsafe {
                    ffi::fmi2GetRealOutputDerivatives::<M>(c, pa, na, po, pv)
                });
            }
        }
    }

    fn status_queries(&mut self, s: usize) {
        let kind = match self.input.u8() % 8 {
            k @ 0..=5 => u32::from(k),
            6 => u32::MAX,
            _ => self.input.u32(),
        };
        let null_value = self.input.u8() % 8 == 0;
        match self.input.u8() % 5 {
            0 => {
                let mut v: fmi2Status = 0;
                let p = if null_value { null_mut() } else { &mut v };
                self.call(s, "fmi2GetStatus", |c| unsafe {
                    ffi::fmi2GetStatus::<M>(c, kind, p)
                });
            }
            1 => {
                let mut v = 0.0;
                let p = if null_value { null_mut() } else { &mut v };
                self.call(s, "fmi2GetRealStatus", |c| unsafe {
                    ffi::fmi2GetRealStatus::<M>(c, kind, p)
                });
            }
            2 => {
                let mut v = 0;
                let p = if null_value { null_mut() } else { &mut v };
                self.call(s, "fmi2GetIntegerStatus", |c| unsafe {
                    ffi::fmi2GetIntegerStatus::<M>(c, kind, p)
                });
            }
            3 => {
                let mut v = 0;
                let p = if null_value { null_mut() } else { &mut v };
                self.call(s, "fmi2GetBooleanStatus", |c| unsafe {
                    ffi::fmi2GetBooleanStatus::<M>(c, kind, p)
                });
            }
            _ => {
                let mut v: fmi2String = null();
                let p = if null_value { null_mut() } else { &mut v };
                self.call(s, "fmi2GetStringStatus", |c| unsafe {
                    ffi::fmi2GetStringStatus::<M>(c, kind, p)
                });
            }
        }
    }

    fn set_debug_logging(&mut self, s: usize) {
        let on = self.input.fmi_bool();
        let a = self.array();
        let names: Vec<fmi2String> = match a {
            Array::Len(n) => (0..n)
                .map(|_| match self.input.u8() % 12 {
                    11 => null(),
                    i => CATEGORY_NAMES[usize::from(i) % CATEGORY_NAMES.len()].as_ptr(),
                })
                .collect(),
            Array::Null(_) => Vec::new(),
        };
        let status = self.call(s, "fmi2SetDebugLogging", |c| unsafe {
            match a {
                Array::Null(n) => ffi::fmi2SetDebugLogging::<M>(c, on, n, null()),
                Array::Len(n) => ffi::fmi2SetDebugLogging::<M>(c, on, n, names.as_ptr()),
            }
        });
        if status_ok(status) {
            if let Some(slot) = self.slots[s].as_mut() {
                slot.logging_off = on == fmi2False;
            }
        }
    }

    /// Get a state, step, restore, step again: the two steps agree bit for bit.
    fn replay_step(&mut self, s: usize) {
        if self.state(s) != Some(State::StepComplete) || !self.new_state_slot(s) {
            return;
        }
        let Some(t) = self.last_successful_time(s) else {
            return;
        };
        let h = self.input.step();
        let mut p: fmi2FMUstate = null_mut();
        let status = self.call(s, "fmi2GetFMUstate", |c| unsafe {
            ffi::fmi2GetFMUstate::<M>(c, &mut p)
        });
        assert!(status_ok(status));
        let first = self.step_outcome(s, t, h);
        let status = self.call(s, "fmi2SetFMUstate", |c| unsafe {
            ffi::fmi2SetFMUstate::<M>(c, p)
        });
        assert!(status_ok(status), "fmi2SetFMUstate of a fresh state");
        let second = self.step_outcome(s, t, h);
        assert_eq!(
            first, second,
            "a step repeated from a restored state differs"
        );
        let status = self.call(s, "fmi2FreeFMUstate", |c| unsafe {
            ffi::fmi2FreeFMUstate::<M>(c, &mut p)
        });
        assert!(status_ok(status) && p.is_null());
    }

    /// A step from `t` by `h` and what it leaves: statuses, every Real, the state.
    fn step_outcome(
        &mut self,
        s: usize,
        t: f64,
        h: f64,
    ) -> (fmi2Status, fmi2Status, Vec<u64>, Option<State>) {
        let status = self.step_at(s, t, h);
        let reals = self.reals.clone();
        let mut out = vec![0.0; reals.len()];
        let get = self.call(s, "fmi2GetReal", |c| unsafe {
            ffi::fmi2GetReal::<M>(c, reals.as_ptr(), reals.len(), out.as_mut_ptr())
        });
        (status, get, bits(&out), self.state(s))
    }

    fn cleanup(&mut self) {
        for s in 0..SLOTS {
            self.free(s);
        }
    }
}

/// The checks on what one call logged.
fn check_records(slot: &Slot, name: &str, status: fmi2Status, records: &[Record]) {
    if !slot.logger {
        assert!(records.is_empty(), "{name}: logged without a logger");
        return;
    }
    for r in records {
        assert_eq!(
            r.instance, slot.name,
            "{name}: logger got another instance name"
        );
        assert!(
            LOG_CATEGORIES.iter().any(|(c, _)| *c == r.category),
            "{name}: undeclared category {}",
            r.category
        );
        assert!(!r.message.is_empty(), "{name}: empty message");
        if slot.logging_off {
            assert!(
                r.status == fmi2Status_fmi2Error || r.status == fmi2Status_fmi2Fatal,
                "{name}: debug message with logging off: {r:?}"
            );
        }
    }
    if status == fmi2Status_fmi2Error || status == fmi2Status_fmi2Fatal {
        let prefix = format!("{name}: ");
        assert!(
            records.iter().any(|r| r.status == status
                && r.message.starts_with(&prefix)
                && r.message.len() > prefix.len()),
            "{name} answered {status} without a message naming it: {records:?}"
        );
    }
}

/// Recomputes the checksum of a serialized state whose payload was changed, so that the
/// payload decoder (not only the checksum) meets the corruption. The header is bincode with
/// fixed-width little-endian integers: magic (8), version (4), GUID (8 + n), payload length
/// (8), checksum (8).
fn fix_checksum(b: &mut [u8]) {
    let Some(len) = b.get(12..20) else {
        return;
    };
    let guid_len = u64::from_le_bytes(len.try_into().unwrap_or([0; 8]));
    let Ok(g) = usize::try_from(guid_len) else {
        return;
    };
    let Some(at) = g.checked_add(28) else {
        return;
    };
    let start = at + 8;
    if b.len() < start {
        return;
    }
    let sum = fnv1a(&b[start..]);
    b[at..start].copy_from_slice(&sum.to_le_bytes());
}

/// The bounds of [`replay`]: each FMI call at most [`REPLAY_CALL_CPU`] of CPU (twice the
/// fuzz targets' 5 s, for unoptimized test builds), and each file at most [`REPLAY_FILE_WALL`]
/// (both times `RELIABILITY_SLOWDOWN`, default 1, for instrumented builds: `scripts/asan` sets 4)
/// of wall-clock time: a call that never returns (a hang) ends the test process with a message,
/// since a thread cannot be interrupted.
pub const REPLAY_CALL_CPU: std::time::Duration = std::time::Duration::from_secs(10);
pub const REPLAY_FILE_WALL: std::time::Duration = std::time::Duration::from_secs(15);

/// Runs every file of `dir` through [`run_with_limit`] (see [`REPLAY_CALL_CPU`]), in name
/// order; the number of files. Each failure names its file.
pub fn replay<M: Model>(dir: &std::path::Path) -> usize {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.is_file())
        .collect();
    files.sort();
    let slowdown = std::env::var("RELIABILITY_SLOWDOWN")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .unwrap_or(1)
        .max(1);
    let (call_cpu, file_wall) = (REPLAY_CALL_CPU * slowdown, REPLAY_FILE_WALL * slowdown);
    for file in &files {
        let data = std::fs::read(file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let (done, watched) = std::sync::mpsc::channel::<()>();
        let name = file.display().to_string();
        let watchdog = std::thread::spawn(move || {
            if let Err(std::sync::mpsc::RecvTimeoutError::Timeout) = watched.recv_timeout(file_wall)
            {
                // Straight to stderr: the test harness's capture would be lost with the exit.
                use std::io::Write as _;
                let _ = writeln!(
                    std::io::stderr().lock(),
                    "{name}: no return within {file_wall:?} (a hang): \
                     RELIABILITY_TRACE=1 shows the call"
                );
                std::process::exit(101);
            }
        });
        let outcome = std::panic::catch_unwind(|| run_with_limit::<M>(&data, Some(call_cpu)));
        let _ = done.send(());
        let _ = watchdog.join();
        if let Err(payload) = outcome {
            let why = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_default();
            panic!("{}: {why}", file.display());
        }
    }
    files.len()
}
