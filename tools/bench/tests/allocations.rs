//! Heap use of both FMUs through the layer's C functions, counted with a counting global
//! allocator (per thread, so that the test harness's own allocations are not counted):
//!
//! - heap bytes per instance (live after `fmi2Instantiate`) and the allocations it makes;
//! - zero allocations in `fmi2DoStep` (h = 1e-4 and 1e-3), in one `fmi2GetReal` of all outputs
//!   and in one `fmi2SetReal` of all inputs, after the first step, with logging off (a host
//!   logger given, `loggingOn = false`), for each FMU alone and in the paper's closed loop;
//! - everything freed by `fmi2FreeInstance`.
//!
//! `cargo test -p bench --test allocations -- --nocapture` prints the figures.

use bench::cabi::{Functions, Slave};
use bench::closed_loop::{
    Master, Pair, CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, PLANT_INPUTS, PLANT_OUTPUTS,
};
use fmu::Model;
use ftsmc_controller::Controller;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use tcipc_plant::Plant;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
    static LIVE_BYTES: Cell<i64> = const { Cell::new(0) };
}

fn count(bytes: i64, allocation: bool) {
    // `try_with`: the allocator may run while the thread's locals are being destroyed.
    let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + u64::from(allocation)));
    let _ = LIVE_BYTES.try_with(|l| l.set(l.get() + bytes));
}

fn size(layout: Layout) -> i64 {
    i64::try_from(layout.size()).unwrap_or(i64::MAX)
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(size(layout), true);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count(size(layout), true);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(-size(layout), false);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(
            i64::try_from(new_size).unwrap_or(i64::MAX) - size(layout),
            true,
        );
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

fn live_bytes() -> i64 {
    LIVE_BYTES.with(Cell::get)
}

extern "C" {
    /// `tests/support/logger.c`: counts its calls.
    fn bench_logger(
        env: *mut std::os::raw::c_void,
        instance: *const std::os::raw::c_char,
        status: std::os::raw::c_uint,
        category: *const std::os::raw::c_char,
        message: *const std::os::raw::c_char,
        ...
    );
    fn bench_logger_calls() -> u64;
}

fn logger() -> fmu::c::fmi2CallbackLogger {
    Some(bench_logger)
}

fn logger_calls() -> u64 {
    // SAFETY: a plain C function without arguments.
    // c_ulong is u64 on linux64, the only platform the FMUs are built for.
    unsafe { bench_logger_calls() }
}

/// Allocations made by `f`.
fn allocations_in(mut f: impl FnMut()) -> u64 {
    let before = allocations();
    f();
    allocations() - before
}

const CALLS: usize = 1000;

/// One FMU alone: instance size, then the calls of a communication step, counted.
fn check<M: Model>(inputs: &[u32], input_values: &[f64], outputs: &[u32]) {
    let name = M::INFO.model_identifier;
    let functions = Functions::in_process::<M>();
    let guid = fmu::xml::guid::<M>(); // fills the layer's process-wide GUID cache first
    let logs = logger_calls();

    // A first instance pays for what is allocated once per process, if anything; the
    // second is what every further instance costs.
    let first = Slave::instantiate(&functions, "first", &guid, logger()).unwrap();
    let (live0, allocs0) = (live_bytes(), allocations());
    let slave = Slave::instantiate(&functions, "second", &guid, logger()).unwrap();
    let bytes = live_bytes() - live0;
    let instantiate_allocs = allocations() - allocs0;
    drop(first);

    slave.setup(0.0, None).unwrap();
    slave.try_set_real(inputs, input_values).unwrap();
    slave.exit_initialization_mode().unwrap();
    let mut out = vec![0.0; outputs.len()];
    // The first step may allocate (lazily sized buffers would be fine there).
    let first_step = allocations_in(|| slave.try_do_step(0.0, 1e-4).unwrap());
    let mut n = 1u32;
    let step_small = allocations_in(|| {
        for _ in 0..CALLS {
            slave.try_do_step(f64::from(n) * 1e-4, 1e-4).unwrap();
            n += 1;
        }
    });
    // Go on from there on a grid of 1e-3.
    let t0 = f64::from(n) * 1e-4;
    let mut k = 0u32;
    let step_large = allocations_in(|| {
        for _ in 0..CALLS {
            slave.try_do_step(t0 + f64::from(k) * 1e-3, 1e-3).unwrap();
            k += 1;
        }
    });
    let get = allocations_in(|| {
        for _ in 0..CALLS {
            slave.try_get_real(outputs, &mut out).unwrap();
        }
    });
    let set = allocations_in(|| {
        for _ in 0..CALLS {
            slave.try_set_real(inputs, input_values).unwrap();
        }
    });
    let live_before_free = live_bytes();
    drop(slave);
    let freed = live_before_free - live_bytes();

    println!(
        "{name}: {bytes} heap bytes per instance ({instantiate_allocs} allocations in \
         fmi2Instantiate); allocations in the first fmi2DoStep: {first_step}; after it, in \
         {CALLS} calls each: fmi2DoStep h=1e-4 {step_small}, fmi2DoStep h=1e-3 {step_large}, \
         fmi2GetReal of {} outputs {get}, fmi2SetReal of {} inputs {set}; fmi2FreeInstance \
         freed {freed} bytes",
        outputs.len(),
        inputs.len()
    );
    assert_eq!(
        step_small, 0,
        "{name}: allocations in fmi2DoStep (h = 1e-4)"
    );
    assert_eq!(
        step_large, 0,
        "{name}: allocations in fmi2DoStep (h = 1e-3)"
    );
    assert_eq!(get, 0, "{name}: allocations in fmi2GetReal");
    assert_eq!(set, 0, "{name}: allocations in fmi2SetReal");
    assert!(bytes > 0, "{name}: an instance lives on the heap");
    assert!(
        freed >= bytes,
        "{name}: fmi2FreeInstance freed {freed} of {bytes} bytes"
    );
    assert_eq!(logger_calls(), logs, "{name}: logged with logging off");
}

#[test]
fn plant_steps_gets_and_sets_without_allocating() {
    check::<Plant>(&PLANT_INPUTS, &[0.1, -0.1, 0.0, 0.0], &PLANT_OUTPUTS);
}

#[test]
fn controller_steps_gets_and_sets_without_allocating() {
    let mut inputs = [0.0; 10];
    inputs[..4].copy_from_slice(&[0.3, -0.3, -0.5, 0.5]);
    check::<Controller>(&CONTROLLER_INPUTS, &inputs, &CONTROLLER_OUTPUTS);
}

#[test]
fn the_closed_loop_does_not_allocate_after_the_first_step() {
    let pair = Pair::in_process();
    let mut master = Master::new(&pair, None).unwrap();
    master.run(1, 1e-4).unwrap();
    let logs = logger_calls();
    let n = allocations_in(|| master.run(CALLS, 1e-4).unwrap());
    println!("paper closed loop: {n} allocations in {CALLS} communication steps (6 calls each)");
    assert_eq!(n, 0);
    assert_eq!(logger_calls(), logs);
}
