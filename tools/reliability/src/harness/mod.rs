//! The FMI call-sequence interpreter shared by the fuzz targets and the corpus replay.
//!
//! [`run`] reads `data` as a program: each operation is one byte choosing an FMI function, followed
//! by the bytes of its arguments (instance slot, value references, values, step sizes, null
//! pointers, FMU states, serialized blobs). It calls the generic functions of [`fmu::fmi2`]
//! in-process through the safe misuse calls of [`fmu_host::Instance`], as a host would, within the
//! host's obligations of FMI 2.0.5 section 2.1: every pointer is NULL or valid (an array with its
//! true length), instances and FMU states are only used while alive. Everything else is fair game:
//! wrong states, unknown value references, NaN and infinities, subnormals, zero, negative and huge
//! step sizes, NULL where the standard does not allow it, foreign, truncated and corrupted
//! serialized states (also with a recomputed checksum, so that the decoder itself is exercised),
//! and reset, terminate and free in any order.
//!
//! After every call it checks (a panic here is a finding):
//! - the status is one of `fmi2OK` .. `fmi2Fatal` (never `fmi2Pending`);
//! - `fmi2Error` leaves the instance in error (or fatal), `fmi2Fatal` in fatal; in fatal every
//!   call but `fmi2FreeInstance` answers `fmi2Fatal`; leaving error takes `fmi2Reset` or
//!   `fmi2SetFMUstate`;
//! - a call with a NULL instance answers `fmi2Error`;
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
//!
//! A program that starts with [`FMI3_PROGRAM`] makes FMI 3.0 calls too (`ops3`), on FMI 3.0
//! instances of their own, checked by the same oracle with FMI 3.0's names (`version`): the
//! state machine, the messages, the FMU states, the instance's tag, no panic; and the FMI 3.0
//! checks of `ops3`'s documentation. Without that first byte a program means what it meant
//! before FMI 3.0 was added, so the corpus keeps its meaning. A program that starts with
//! [`FMI3_ME_PROGRAM`] makes FMI 3.0 Model Exchange calls besides (`me3`), on FMI 3.0 Model
//! Exchange instances in the same slots, with the checks of `me3`'s documentation and the
//! state machines of both FMI 3.0 interfaces after every FMI 3.0 call (`oracle::transition`).

//!
//! The modules: `input` decodes the bytes into arguments, `ops`, `ops3` and `me3` make the FMI 2.0,
//! FMI 3.0 and FMI 3.0 Model Exchange calls (one operation at a time, the instances and their FMU
//! states in slots), `states` the FMU-state operations of either version, `oracle` checks the
//! invariants after each call, `version` is what they need to know of a version.

mod input;
mod me3;
mod ops;
mod ops3;
mod oracle;
mod states;
mod version;

use fmu::state::State;
use fmu::{Kind, Model};
use fmu_host::{Functions, Functions3, Instance, Instance3, StateId};
use input::Bytes;
use oracle::{check, Call};
use states::Blob;
use std::cell::Cell;
use std::ffi::{CStr, CString};
use std::sync::Once;
use version::Version;

/// Operations per input.
const MAX_OPS: usize = 256;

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

/// `RELIABILITY_TRACE=1` prints every call, its status and what it logged (to read a
/// reproducer).
fn trace() -> bool {
    static TRACE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *TRACE.get_or_init(|| std::env::var_os("RELIABILITY_TRACE").is_some())
}

/// `n` pseudo-random bytes from `seed` (xorshift64, advanced): the same on every run, for the
/// tests that run the harness on programs no fuzzer made.
pub fn pseudo_random(seed: &mut u64, n: usize) -> Vec<u8> {
    (0..n)
        .map(|_| {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 24) as u8
        })
        .collect()
}

/// Runs `count` pseudo-random programs of `len` bytes from `seed` against `M`, each after
/// `prefix` (e.g. [`FMI3_PROGRAM`], for programs with FMI 3.0 calls).
pub fn run_pseudo_random<M: Model>(seed: u64, count: usize, len: usize, prefix: &[u8]) {
    let mut seed = seed;
    for _ in 0..count {
        let data = [prefix, &pseudo_random(&mut seed, len)].concat();
        run::<M>(&data);
    }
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
    let mut host = Host::new::<M>(data);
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

/// The bounds of [`replay`]: each FMI call at most [`REPLAY_CALL_CPU`] of CPU (twice the
/// fuzz targets' 5 s, for unoptimized test builds), and each file at most [`REPLAY_FILE_WALL`]
/// (both times `RELIABILITY_SLOWDOWN`, default 1, for instrumented builds: `scripts/asan` sets 4)
/// of wall-clock time: a call that never returns (a hang) ends the test process with a message,
/// since a thread cannot be interrupted.
pub const REPLAY_CALL_CPU: std::time::Duration = std::time::Duration::from_secs(10);
pub const REPLAY_FILE_WALL: std::time::Duration = std::time::Duration::from_secs(15);

/// Runs each input through [`run_with_limit`] (see [`REPLAY_CALL_CPU`]), in order; the number
/// of inputs. Each failure names its input.
pub fn replay<M: Model>(inputs: &[(String, Vec<u8>)]) -> usize {
    let slowdown = std::env::var("RELIABILITY_SLOWDOWN")
        .ok()
        .and_then(|s| s.parse::<u32>().ok())
        .unwrap_or(1)
        .max(1);
    let (call_cpu, file_wall) = (REPLAY_CALL_CPU * slowdown, REPLAY_FILE_WALL * slowdown);
    for (name, data) in inputs {
        let (done, watched) = std::sync::mpsc::channel::<()>();
        let watched_name = name.clone();
        let watchdog = std::thread::spawn(move || {
            if let Err(std::sync::mpsc::RecvTimeoutError::Timeout) = watched.recv_timeout(file_wall)
            {
                // Straight to stderr: the test harness's capture would be lost with the exit.
                use std::io::Write as _;
                let _ = writeln!(
                    std::io::stderr().lock(),
                    "{watched_name}: no return within {file_wall:?} (a hang): \
                     RELIABILITY_TRACE=1 shows the call"
                );
                std::process::exit(101);
            }
        });
        let outcome = std::panic::catch_unwind(|| run_with_limit::<M>(data, Some(call_cpu)));
        let _ = done.send(());
        let _ = watchdog.join();
        if let Err(payload) = outcome {
            let why = payload
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| payload.downcast_ref::<&str>().map(|s| (*s).to_string()))
                .unwrap_or_default();
            panic!("{name}: {why}");
        }
    }
    inputs.len()
}

/// Instances at once (per version), FMU states per instance, blobs kept.
const SLOTS: usize = 3;
const MAX_STATES: usize = 4;
const MAX_BLOBS: usize = 4;

/// The first byte of a program that makes FMI 3.0 calls too: its operations are chosen among
/// the FMI 2.0 ones and [`ops3::OPS`] more. A program without it means what it meant
/// before FMI 3.0 was added (no file of the committed corpus starts with this byte).
pub const FMI3_PROGRAM: u8 = 0xf3;
/// The first byte of a program that makes FMI 3.0 Model Exchange calls too: its operations
/// are those of an [`FMI3_PROGRAM`] and [`me3::OPS`] more (no file of the committed
/// corpus starts with this byte).
pub const FMI3_ME_PROGRAM: u8 = 0xf5;
/// The FMI 2.0 operations.
const OPS: u8 = 34;

/// One live instance (`I`: of either version) and what the oracle needs to know of it.
struct Slot<I> {
    instance: I,
    logger: bool,
    name: String,
    initial_logging_on: bool,
    /// Whether debug logging is off (only error and fatal messages may arrive).
    logging_off: bool,
    /// Live FMU states of this instance, with the state-machine state they hold (if known).
    states: Vec<(StateId, Option<State>)>,
    /// Whether it is a Model Exchange instance.
    model_exchange: bool,
}

struct Host<'a> {
    input: Bytes<'a>,
    limit: Option<std::time::Duration>,
    functions: &'static Functions,
    functions3: &'static Functions3,
    guid: CString,
    token: CString,
    nvars: u32,
    /// The instance of the empty slots: every call with a NULL `fmi2Component`.
    null: Instance<'static>,
    /// The same for FMI 3.0: every call with a NULL `fmi3Instance`.
    null3: Instance3<'static>,
    slots: [Option<Slot<Instance<'static>>>; SLOTS],
    slots3: [Option<Slot<Instance3<'static>>>; SLOTS],
    blobs: Vec<Blob>,
    reals: Vec<u32>,
    /// Each variable's FMI 3.0 type, by value reference (`time` last).
    types3: Vec<ops3::Type3>,
    /// Whether the model offers Model Exchange, and its number of continuous states.
    model_exchange: bool,
    nx: usize,
    /// The FMI 3.0 operations of the program: none, those of [`FMI3_PROGRAM`], or those and
    /// the Model Exchange ones ([`FMI3_ME_PROGRAM`]).
    ops3: u8,
}

/// Checks the time `t` after a step from `tc` by `h` that was completed: `tc + h` exactly.
fn completed_at(t: Option<f64>, tc: f64, h: f64) {
    assert_eq!(
        t.map(f64::to_bits),
        Some((tc + h).to_bits()),
        "time after a step from {tc} by {h}"
    );
}

/// Checks the last successful time `t` of a step from `tc` by `h` that was discarded: in
/// `[tc, tc + h]` (`tc` may differ from the instance's time by the comparison's tolerance).
fn discarded_at(t: f64, tc: f64, h: f64) {
    let slack = 1e-6 * h.abs().max(tc.abs());
    assert!(
        t >= tc - slack && t <= tc + h,
        "discarded step: last successful time {t} outside [{tc}, {}]",
        tc + h
    );
}

/// What the oracle needs to judge an instantiation: the function, whether its arguments are
/// valid, whether a refusal must have been heard by a logger, and the instance's settings.
struct Instantiation<'n> {
    function: &'static str,
    valid: bool,
    heard: bool,
    logger: bool,
    name: Option<&'n CStr>,
    logging_on: bool,
    model_exchange: bool,
}

/// The instance name of an instantiation: `kind` 0 NULL, 1 empty, else `name`.
fn name_arg(kind: u8, name: &CStr) -> Option<&CStr> {
    match kind {
        0 => None,
        1 => Some(c""),
        _ => Some(name),
    }
}

/// The GUID or instantiation token: `kind` 0 NULL, 1 a wrong one, else `right`.
fn token_arg(kind: u8, right: &CStr) -> Option<&CStr> {
    match kind {
        0 => None,
        1 => Some(c"{00000000-0000-0000-0000-000000000000}"),
        _ => Some(right),
    }
}

impl<'a> Host<'a> {
    fn new<M: Model>(data: &'a [u8]) -> Self {
        let ops3 = match data.first() {
            Some(&FMI3_PROGRAM) => ops3::OPS,
            Some(&FMI3_ME_PROGRAM) => ops3::OPS + me3::OPS,
            _ => 0,
        };
        let data = if ops3 > 0 { &data[1..] } else { data };
        let reals = M::variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
            .map(|(i, _)| i as u32)
            .collect();
        let functions = Functions::in_process::<M>();
        let functions3 = Functions3::in_process::<M>();
        Self {
            input: Bytes::new(data),
            limit: None,
            functions,
            functions3,
            guid: CString::new(fmu::xml::guid::<M>()).unwrap_or_default(),
            token: CString::new(fmu::xml::instantiation_token::<M>()).unwrap_or_default(),
            nvars: M::variables().len() as u32,
            null: Instance::null(functions),
            null3: Instance3::null(functions3),
            slots: [None, None, None],
            slots3: [None, None, None],
            blobs: Vec::new(),
            reals,
            types3: ops3::types::<M>(),
            model_exchange: M::INFO.capabilities.model_exchange,
            nx: fmu::core::continuous_states::<M>().len(),
            ops3,
        }
    }

    /// Calls `f` with the instance of slot `s` of version `V` (a NULL instance when the slot
    /// is empty) and checks the invariants of the module documentation.
    fn call_in<V: Version>(
        &mut self,
        s: usize,
        name: &str,
        f: impl FnOnce(&V::Instance) -> u32,
    ) -> u32 {
        let before = self.state_of::<V>(s);
        let clock = std::time::Instant::now();
        let cpu = cpu_time::ThreadTime::now();
        let status = match V::slots(self)[s].as_ref() {
            Some(slot) => f(&slot.instance),
            None => f(V::null(self)),
        };
        let call = Call {
            s,
            name,
            status,
            before,
            elapsed: clock.elapsed(),
            cpu: cpu.elapsed(),
        };
        check::<V>(&call, self.limit, V::slots_mut(self)[s].as_mut());
        status
    }

    /// One operation: an FMI 2.0 one, or in a program of [`FMI3_PROGRAM`] or
    /// [`FMI3_ME_PROGRAM`] one of either version.
    fn op(&mut self) {
        let s = self.input.below(SLOTS);
        let code = self.input.u8();
        match code % (OPS + self.ops3) {
            k if k < OPS => self.op2(s, k),
            k => self.op3(s, k - OPS),
        }
    }
}
