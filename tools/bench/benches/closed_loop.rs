//! The paper's closed loop (docs/model.md scenario, 10 s at h = 1e-4: 100,000 communication steps,
//! Gauss-Seidel order; see `bench::closed_loop`) three ways in one run: the model crates'
//! Rust API (the floor), the layer's generic C functions in process, and both packaged shared
//! libraries through their C ABI. One iteration is one whole run from a fresh initialization
//! (not timed). `src/bin/closed_loop.rs` measures the same three interleaved, for ratios.
//!
//!     cargo bench -p bench --bench closed_loop -- \
//!         --warm-up-time 1 --measurement-time 3

use bench::closed_loop::{Direct, Master, Pair, H, STEPS};
use criterion::{criterion_group, criterion_main, BatchSize, Criterion, Throughput};

fn closed_loop(c: &mut Criterion) {
    let c_abi = Pair::load().unwrap_or_else(|e| panic!("{e}"));
    let in_process = Pair::in_process();
    let stop = Some(STEPS as f64 * H);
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
    g.bench_function("in-process C functions", |b| {
        b.iter_batched_ref(
            || Master::new(&in_process, stop).unwrap(),
            |m| m.run(STEPS, H).unwrap(),
            BatchSize::PerIteration,
        );
    });
    g.bench_function("C ABI (dlopen)", |b| {
        b.iter_batched_ref(
            || Master::new(&c_abi, stop).unwrap(),
            |m| m.run(STEPS, H).unwrap(),
            BatchSize::PerIteration,
        );
    });
    g.finish();
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
