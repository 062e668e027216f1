//! The paper's closed loop (docs/model.md scenario, 10 s at h = 1e-4: 100,000 communication steps,
//! Gauss-Seidel order; see `bench::closed_loop`) five ways in one run: the model crates'
//! Rust API (the floor), and through FMI 2.0 and FMI 3.0 each the layer's generic C functions in
//! process and both packaged shared libraries through their C ABI. One iteration is one whole
//! run from a fresh initialization (not timed). `src/bin/closed_loop.rs` measures the same five
//! interleaved, for ratios.
//!
//!     cargo bench -p bench --bench closed_loop -- \
//!         --warm-up-time 1 --measurement-time 3

use bench::closed_loop::{Direct, Imports, Master, Pair, Slave, H, STEPS};
use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BatchSize, BenchmarkGroup, Criterion, Throughput,
};
use fmi::fmi2::instance::InstanceCS;
use fmi::fmi3::instance::InstanceCS as InstanceCS3;
use fmu_host::{Instance, Instance3};

/// The closed loop through the C functions of `plant` and `controller`, by the FMI version and
/// importer of `I`, as `name`.
fn master<'a, I: Slave<'a>>(
    g: &mut BenchmarkGroup<WallTime>,
    name: &str,
    (plant, controller): (&'a I::Source, &'a I::Source),
) {
    let stop = Some(STEPS as f64 * H);
    g.bench_function(name, |b| {
        b.iter_batched_ref(
            || Master::<I>::start(plant, controller, stop).unwrap(),
            |m| m.run(STEPS, H).unwrap(),
            BatchSize::PerIteration,
        );
    });
}

fn closed_loop(c: &mut Criterion) {
    let c_abi = Imports::load().unwrap_or_else(|e| panic!("{e}"));
    let in_process = Pair::in_process();
    let mut g = c.benchmark_group("closed loop 100000 steps");
    g.sample_size(10);
    g.throughput(Throughput::Elements(STEPS as u64));
    g.bench_function("direct Rust API", |b| {
        b.iter_batched_ref(
            Direct::new,
            |d| d.run(STEPS, H).unwrap(),
            BatchSize::PerIteration,
        );
    });
    let in_process = (&in_process.plant, &in_process.controller);
    master::<Instance>(&mut g, "in-process C functions", in_process);
    master::<InstanceCS>(&mut g, "C ABI (dlopen)", (&c_abi.plant, &c_abi.controller));
    master::<Instance3>(&mut g, "FMI 3.0 in-process C functions", in_process);
    master::<InstanceCS3>(
        &mut g,
        "FMI 3.0 C ABI (dlopen)",
        (&c_abi.plant3, &c_abi.controller3),
    );
    g.finish();
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
