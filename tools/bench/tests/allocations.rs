//! Heap use of both FMUs through the layer's C functions, counted with `allocation-counter`'s
//! global allocator (per thread, so that the test harness's own allocations are not counted):
//!
//! - heap bytes per instance (live after `fmi2Instantiate` / `fmi3InstantiateCoSimulation`)
//!   and the allocations it makes;
//! - zero allocations in `fmi2DoStep` / `fmi3DoStep` (h = 1e-4 and 1e-3), in one
//!   `fmi2GetReal` / `fmi3GetFloat64` of all outputs and in one `fmi2SetReal` /
//!   `fmi3SetFloat64` of all inputs, after the first step, with logging off (a host logger
//!   given, `loggingOn = false`), for each FMU alone and in the paper's closed loop, through
//!   FMI 2.0 and through FMI 3.0;
//! - everything freed by `fmi2FreeInstance` / `fmi3FreeInstance`.
//!
//! `cargo test -p bench --test allocations -- --nocapture` prints the figures.

use allocation_counter::measure;
use bench::closed_loop::{
    Master, Pair, Slave, Source, CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, PLANT_INPUTS, PLANT_OUTPUTS,
};
use fmu::Model;
use fmu_host::{Instance, Instance3, Sink};
use ftsmc_controller::Controller;
use tcipc_plant::Plant;

/// Allocations made by `f` on this thread (`allocation-counter`'s global allocator).
fn allocations_in(f: impl FnOnce()) -> u64 {
    measure(f).count_total
}

/// An instance of `M` with the host's logger into a counting sink, debug logging off. The sink
/// is made by the caller, so that only the FMU's allocations fall between the instantiation's
/// counts.
fn instantiate<'a, I: Slave<'a, Source = Source>>(
    source: &'a Source,
    name: &std::ffi::CStr,
    token: &std::ffi::CStr,
    sink: Box<Sink>,
) -> I {
    I::instantiate(source, name, token, Some(sink)).unwrap_or_else(|e| panic!("{e}"))
}

const CALLS: usize = 1000;

/// One FMU alone, through the FMI version of `I`: instance size, then the calls of a
/// communication step, counted.
fn check<'a, M: Model, I: Slave<'a, Source = Source>>(
    source: &'a Source,
    inputs: &[u32],
    input_values: &[f64],
    outputs: &[u32],
) {
    let name = format!("{} ({})", M::INFO.model_identifier, I::FMI);
    let ok = |status: u32, what: &str| assert_eq!(status, 0, "{name}: {what}");

    let token = I::token::<M>();

    // A first instance pays for what is allocated once per process, if anything; the
    // second is what every further instance costs.
    let first: I = instantiate(source, c"first", &token, Box::new(Sink::counting()));
    let sink = Box::new(Sink::counting());
    let mut second = None;
    let made = measure(|| second = Some(instantiate(source, c"second", &token, sink)));
    let (bytes, instantiate_allocs) = (made.bytes_current, made.count_total);
    let mut slave: I = second.unwrap();
    let first_logs = first.free().map(|s| s.count());

    slave.enter(None).unwrap();
    ok(slave.set(inputs, input_values), "set");
    slave.exit().unwrap();
    let mut out = vec![0.0; outputs.len()];
    // The first step may allocate (lazily sized buffers would be fine there).
    let first_step = allocations_in(|| ok(slave.do_step(0.0, 1e-4), "first step"));
    let mut n = 1u32;
    let step_small = allocations_in(|| {
        for _ in 0..CALLS {
            ok(slave.do_step(f64::from(n) * 1e-4, 1e-4), "step");
            n += 1;
        }
    });
    // Go on from there on a grid of 1e-3.
    let t0 = f64::from(n) * 1e-4;
    let mut k = 0u32;
    let step_large = allocations_in(|| {
        for _ in 0..CALLS {
            ok(slave.do_step(t0 + f64::from(k) * 1e-3, 1e-3), "step");
            k += 1;
        }
    });
    let get = allocations_in(|| {
        for _ in 0..CALLS {
            ok(slave.get_into(outputs, &mut out), "get");
        }
    });
    let set = allocations_in(|| {
        for _ in 0..CALLS {
            ok(slave.set(inputs, input_values), "set");
        }
    });
    let mut sink = None;
    let freed = -measure(|| sink = slave.free()).bytes_current;

    println!(
        "{name}: {bytes} heap bytes per instance ({instantiate_allocs} allocations in \
         instantiation); allocations in the first step: {first_step}; after it, in \
         {CALLS} calls each: step h=1e-4 {step_small}, step h=1e-3 {step_large}, \
         get of {} outputs {get}, set of {} inputs {set}; freeing the instance \
         freed {freed} bytes",
        outputs.len(),
        inputs.len()
    );
    assert_eq!(step_small, 0, "{name}: allocations in a step (h = 1e-4)");
    assert_eq!(step_large, 0, "{name}: allocations in a step (h = 1e-3)");
    assert_eq!(get, 0, "{name}: allocations in a get of the outputs");
    assert_eq!(set, 0, "{name}: allocations in a set of the inputs");
    assert!(bytes > 0, "{name}: an instance lives on the heap");
    assert!(
        freed >= bytes,
        "{name}: freeing the instance freed {freed} of {bytes} bytes"
    );
    let logs = (first_logs, sink.map(|s| s.count()));
    assert_eq!(logs, (Some(0), Some(0)), "{name}: logged with logging off");
}

const PLANT_INPUT_VALUES: [f64; 4] = [0.1, -0.1, 0.0, 0.0];

fn controller_input_values() -> [f64; 10] {
    let mut inputs = [0.0; 10];
    inputs[..4].copy_from_slice(&[0.3, -0.3, -0.5, 0.5]);
    inputs
}

#[test]
fn plant_steps_gets_and_sets_without_allocating() {
    let source = Source::in_process::<Plant>();
    check::<Plant, Instance>(&source, &PLANT_INPUTS, &PLANT_INPUT_VALUES, &PLANT_OUTPUTS);
}

#[test]
fn plant_fmi3_steps_gets_and_sets_without_allocating() {
    let source = Source::in_process::<Plant>();
    check::<Plant, Instance3>(&source, &PLANT_INPUTS, &PLANT_INPUT_VALUES, &PLANT_OUTPUTS);
}

#[test]
fn controller_steps_gets_and_sets_without_allocating() {
    let source = Source::in_process::<Controller>();
    let inputs = controller_input_values();
    check::<Controller, Instance>(&source, &CONTROLLER_INPUTS, &inputs, &CONTROLLER_OUTPUTS);
}

#[test]
fn controller_fmi3_steps_gets_and_sets_without_allocating() {
    let source = Source::in_process::<Controller>();
    let inputs = controller_input_values();
    check::<Controller, Instance3>(&source, &CONTROLLER_INPUTS, &inputs, &CONTROLLER_OUTPUTS);
}

/// The closed loop through the FMI version of `I` makes no allocation after its first step.
fn closed_loop<'a, I: Slave<'a, Source = Source>>(pair: &'a Pair) {
    let mut master = Master::<I>::start(&pair.plant, &pair.controller, None).unwrap();
    master.run(1, 1e-4).unwrap();
    let n = allocations_in(|| master.run(CALLS, 1e-4).unwrap());
    println!(
        "paper closed loop ({}): {n} allocations in {CALLS} communication steps (6 calls each)",
        I::FMI
    );
    assert_eq!(n, 0);
}

#[test]
fn the_closed_loop_does_not_allocate_after_the_first_step() {
    closed_loop::<Instance>(&Pair::in_process());
}

#[test]
fn the_fmi3_closed_loop_does_not_allocate_after_the_first_step() {
    closed_loop::<Instance3>(&Pair::in_process());
}
