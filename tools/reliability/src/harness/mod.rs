//! The FMI call-sequence interpreter shared by the fuzz targets and the corpus replay.
//!
//! [`run`] reads `data` as a program: each operation is one byte choosing an FMI function,
//! followed by the bytes of its arguments (instance slot, value references, values, step sizes,
//! null pointers, FMU states, serialized blobs). It calls the generic functions of
//! [`fmu::fmi2`] in-process through the safe misuse calls of [`fmu_host::Instance`], as a host
//! would, within the host's obligations of FMI 2.0.5 section 2.1: every pointer is NULL or valid (an array with its true length), instances and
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
//! state machines of both FMI 3.0 interfaces after every FMI 3.0 call (`me3::transition`).

//!
//! The modules: `input` decodes the bytes into arguments, `ops`, `ops3` and `me3` make the FMI
//! 2.0, FMI 3.0 and FMI 3.0 Model Exchange calls (one operation at a time, the instances and their FMU states in slots),
//! `states` the FMU-state operations of either version, `oracle` checks the invariants after
//! each call, `version` is what they need to know of a version.

mod input;
mod me3;
mod ops;
mod ops3;
mod oracle;
mod states;
mod version;

use fmu::Model;
use std::cell::Cell;
use std::sync::Once;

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

/// The first byte of a program that makes FMI 3.0 calls besides FMI 2.0 ones.
pub const FMI3_PROGRAM: u8 = ops::FMI3_PROGRAM;
/// The first byte of a program that makes FMI 3.0 Model Exchange calls too.
pub const FMI3_ME_PROGRAM: u8 = ops::FMI3_ME_PROGRAM;

/// Runs the program `data` against model `M`; panics on a broken invariant.
pub fn run<M: Model>(data: &[u8]) {
    run_with_limit::<M>(data, None);
}

/// [`run`], and each FMI call must return within `limit` (the fuzz targets use 5 s: a bound
/// per call, where libFuzzer's `-timeout` bounds a whole input).
pub fn run_with_limit<M: Model>(data: &[u8], limit: Option<std::time::Duration>) {
    install_panic_hook();
    let panics_before = PANICKED.with(Cell::get);
    let mut host = ops::Host::new::<M>(data);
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
