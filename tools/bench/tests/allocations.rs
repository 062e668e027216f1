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

use bench::closed_loop::{
    Master, Pair, CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, PLANT_INPUTS, PLANT_OUTPUTS,
};
use fmu::Model;
use fmu_host::{Callbacks, Counting, Functions, Instance, Sink};
use ftsmc_controller::Controller;
use tcipc_plant::Plant;

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    Counting::allocations()
}

fn live_bytes() -> i64 {
    Counting::live_bytes()
}

/// Allocations made by `f`.
fn allocations_in(f: impl FnOnce()) -> u64 {
    Counting::allocations_in(f)
}

/// An instance of `M` with the host's logger into a counting sink, debug logging off. The sink
/// is made by the caller, so that only the FMU's allocations fall between `fmi2Instantiate`'s
/// counts.
fn instantiate<'f>(
    f: &'f Functions,
    name: &std::ffi::CStr,
    guid: &std::ffi::CStr,
    sink: Box<Sink>,
) -> Instance<'f> {
    Instance::fmi2Instantiate(
        f,
        Some(name),
        fmu::c::fmi2Type_fmi2CoSimulation,
        Some(guid),
        None,
        Callbacks::Logger(sink),
        fmu::c::fmi2False,
        fmu::c::fmi2False,
    )
    .unwrap_or_else(|records| panic!("fmi2Instantiate: {records:?}"))
}

const CALLS: usize = 1000;

/// One FMU alone: instance size, then the calls of a communication step, counted.
fn check<M: Model>(inputs: &[u32], input_values: &[f64], outputs: &[u32]) {
    let name = M::INFO.model_identifier;
    let functions = Functions::in_process::<M>();
    // fills the layer's process-wide GUID cache first
    let guid = std::ffi::CString::new(fmu::xml::guid::<M>()).unwrap();

    // A first instance pays for what is allocated once per process, if anything; the
    // second is what every further instance costs.
    let first = instantiate(functions, c"first", &guid, Box::new(Sink::counting()));
    let sink = Box::new(Sink::counting());
    let (live0, allocs0) = (live_bytes(), allocations());
    let slave = instantiate(functions, c"second", &guid, sink);
    let bytes = live_bytes() - live0;
    let instantiate_allocs = allocations() - allocs0;
    let first_logs = first.free().map(|s| s.count());

    slave.try_setup(0.0, None).unwrap();
    slave.try_set_reals(inputs, input_values).unwrap();
    slave.try_exit().unwrap();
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
            slave.try_get_reals_into(outputs, &mut out).unwrap();
        }
    });
    let set = allocations_in(|| {
        for _ in 0..CALLS {
            slave.try_set_reals(inputs, input_values).unwrap();
        }
    });
    let live_before_free = live_bytes();
    let sink = slave.free();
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
    let logs = (first_logs, sink.map(|s| s.count()));
    assert_eq!(logs, (Some(0), Some(0)), "{name}: logged with logging off");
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
    let n = allocations_in(|| master.run(CALLS, 1e-4).unwrap());
    println!("paper closed loop: {n} allocations in {CALLS} communication steps (6 calls each)");
    assert_eq!(n, 0);
}
