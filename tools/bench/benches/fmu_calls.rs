//! Per call, for each FMU: `fmi2DoStep` at h = 1e-4 and 1e-3, one `fmi2GetReal` of all
//! outputs, one `fmi2SetReal` of all inputs, each twice: on the model crate's Rust API
//! (`Model::do_step` on `Values`, `Values::real`/`set_real`) and through the packaged shared
//! library's C ABI (loaded and called by rust-fmi's importer, the `fmi` crate;
//! `bench::closed_loop::Imports`).
//!
//!     scripts/bench                       (builds, packages, runs everything)
//!     cargo bench -p bench --bench fmu_calls -- \
//!         --warm-up-time 1 --measurement-time 3
//!
//! Steps run in chunks of 0.2 s of simulated time from the paper's initial state, inputs held
//! (the plant's at 0, the controller's at the initial measurement), each chunk on a fresh,
//! initialized instance that has taken one untimed step; only the steps are timed.

use bench::closed_loop::{
    Imports, CONTROLLER_INPUTS, CONTROLLER_OUTPUTS, PLANT_INPUTS, PLANT_OUTPUTS,
};
use criterion::{black_box, criterion_group, criterion_main, BenchmarkId, Criterion};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiInstance;
use fmu::{InputDerivatives, Model, Step, Values};
use ftsmc_controller::Controller;
use std::time::{Duration, Instant};
use tcipc_plant::Plant;

/// Simulated time per chunk of timed steps.
const CHUNK_TIME: f64 = 0.2;

/// One FMU's benchmark setting.
struct Case {
    inputs: &'static [u32],
    input_values: Vec<f64>,
    outputs: &'static [u32],
    /// The FMU's FMI 2.0 import.
    import: fn(&Imports) -> &Fmi2Import,
}

fn plant_case() -> Case {
    Case {
        inputs: &PLANT_INPUTS,
        input_values: vec![0.0; 4],
        outputs: &PLANT_OUTPUTS,
        import: |i| &i.plant,
    }
}

fn controller_case() -> Case {
    let mut input_values = vec![0.0; 10];
    input_values[..4].copy_from_slice(&[0.3, -0.3, -0.5, 0.5]);
    Case {
        inputs: &CONTROLLER_INPUTS,
        input_values,
        outputs: &CONTROLLER_OUTPUTS,
        import: |i| &i.controller,
    }
}

/// A model initialized with `case`'s inputs, after one step of `h`.
fn fresh_model<M: Model>(case: &Case, h: f64, derivatives: &InputDerivatives) -> (M, Values) {
    let mut values = Values::from_start(M::variables());
    for (&v, &x) in case.inputs.iter().zip(&case.input_values) {
        values.set_real(v, x);
    }
    let mut model = M::new();
    model.initialize(&mut values, 0.0).unwrap();
    model.validate(&values).unwrap();
    let step = Step {
        time: 0.0,
        step_size: h,
        input_derivatives: derivatives,
    };
    model.do_step(&mut values, &step).unwrap();
    (model, values)
}

/// An instance through initialization mode with `case`'s inputs, after one step of `h`.
fn fresh_slave(import: &Fmi2Import, case: &Case, h: f64) -> InstanceCS {
    let mut slave = import.instantiate_cs("bench", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut slave, None, 0.0, None).unwrap();
    slave.set_real(case.inputs, &case.input_values).unwrap();
    FmiInstance::exit_initialization_mode(&mut slave).unwrap();
    slave.do_step(0.0, h, true).unwrap();
    slave
}

/// Times `iters` steps of `h`, in chunks on fresh models.
fn steps_rust<M: Model>(case: &Case, h: f64, iters: u64) -> Duration {
    let derivatives = InputDerivatives::new(M::variables().len());
    let chunk = (CHUNK_TIME / h).round() as u64;
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let n = left.min(chunk);
        let (mut model, mut values) = fresh_model::<M>(case, h, &derivatives);
        let start = Instant::now();
        for i in 1..=n {
            let step = Step {
                time: i as f64 * h,
                step_size: h,
                input_derivatives: &derivatives,
            };
            model.do_step(black_box(&mut values), &step).unwrap();
        }
        total += start.elapsed();
        left -= n;
    }
    total
}

/// Times `iters` calls of `fmi2DoStep(h)`, in chunks on fresh instances.
fn steps_c(import: &Fmi2Import, case: &Case, h: f64, iters: u64) -> Duration {
    let chunk = (CHUNK_TIME / h).round() as u64;
    let mut total = Duration::ZERO;
    let mut left = iters;
    while left > 0 {
        let n = left.min(chunk);
        let slave = fresh_slave(import, case, h);
        let start = Instant::now();
        for i in 1..=n {
            if slave.do_step(i as f64 * h, h, true).is_err() {
                panic!("fmi2DoStep failed");
            }
        }
        total += start.elapsed();
        left -= n;
        drop(slave);
    }
    total
}

fn bench_fmu<M: Model>(c: &mut Criterion, case: &Case) {
    let name = M::INFO.model_identifier;
    let imports = Imports::load().unwrap_or_else(|e| panic!("{e}"));
    let import = (case.import)(&imports);
    let mut g = c.benchmark_group(name);
    for h in [1e-4, 1e-3] {
        g.bench_function(
            BenchmarkId::new(format!("fmi2DoStep h={h:e}"), "rust"),
            |b| {
                b.iter_custom(|iters| steps_rust::<M>(case, h, iters));
            },
        );
        g.bench_function(
            BenchmarkId::new(format!("fmi2DoStep h={h:e}"), "c_abi"),
            |b| {
                b.iter_custom(|iters| steps_c(import, case, h, iters));
            },
        );
    }
    let derivatives = InputDerivatives::new(M::variables().len());
    let (_, mut values) = fresh_model::<M>(case, 1e-4, &derivatives);
    let mut slave = fresh_slave(import, case, 1e-4);
    let mut out = vec![0.0; case.outputs.len()];
    let get = format!("fmi2GetReal {} outputs", case.outputs.len());
    let set = format!("fmi2SetReal {} inputs", case.inputs.len());
    g.bench_function(BenchmarkId::new(get.as_str(), "rust"), |b| {
        b.iter(|| {
            let values = black_box(&values);
            for (o, &v) in out.iter_mut().zip(black_box(case.outputs)) {
                *o = values.real(v);
            }
            black_box(&mut out);
        });
    });
    g.bench_function(BenchmarkId::new(get.as_str(), "c_abi"), |b| {
        b.iter(|| black_box(slave.get_real(black_box(case.outputs), black_box(&mut out))));
    });
    g.bench_function(BenchmarkId::new(set.as_str(), "rust"), |b| {
        b.iter(|| {
            let values = black_box(&mut values);
            for (&v, &x) in black_box(case.inputs)
                .iter()
                .zip(black_box(&case.input_values))
            {
                values.set_real(v, x);
            }
        });
    });
    g.bench_function(BenchmarkId::new(set.as_str(), "c_abi"), |b| {
        b.iter(|| black_box(slave.set_real(black_box(case.inputs), black_box(&case.input_values))));
    });
    g.finish();
}

fn plant(c: &mut Criterion) {
    bench_fmu::<Plant>(c, &plant_case());
}

fn controller(c: &mut Criterion) {
    bench_fmu::<Controller>(c, &controller_case());
}

criterion_group!(benches, plant, controller);
criterion_main!(benches);
