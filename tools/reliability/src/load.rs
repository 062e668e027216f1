//! Load and lifetime workloads, generic over the model: many instances at once, instances
//! stepped from many threads, compared bit for bit with a sequential run.

use fmu::c::fmi2Status_fmi2OK;
use fmu::{Causality, Kind, Model};
use fmu_host::Instance;

/// The value references of `M`'s Real inputs and of all its Reals.
fn reals<M: Model>() -> (Vec<u32>, Vec<u32>) {
    let mut inputs = Vec::new();
    let mut all = Vec::new();
    for (i, v) in M::variables().iter().enumerate() {
        if matches!(v.kind, Kind::Real { .. }) {
            all.push(i as u32);
            if v.causality == Causality::Input {
                inputs.push(i as u32);
            }
        }
    }
    (inputs, all)
}

/// The input of instance `k` at step `i`: different per instance, small.
fn input(k: usize, i: usize, j: usize) -> f64 {
    1e-3 * ((k * 7 + j * 3) % 11) as f64 * (1.0 + (i as f64 * 1e-2).sin())
}

/// Steps one initialized instance `steps` times by `h` with instance `k`'s inputs; every Real
/// after the last step, as bits.
pub fn trajectory<M: Model>(host: &mut Instance, k: usize, steps: usize, h: f64) -> Vec<u64> {
    let (inputs, all) = reals::<M>();
    for i in 0..steps {
        let u: Vec<f64> = (0..inputs.len()).map(|j| input(k, i, j)).collect();
        assert_eq!(host.set_reals(&inputs, &u), fmi2Status_fmi2OK);
        assert_eq!(
            host.do_step(i as f64 * h, h),
            fmi2Status_fmi2OK,
            "instance {k}, step {i}"
        );
    }
    host.reals(&all).iter().map(|x| x.to_bits()).collect()
}

/// `n` instances alive at once, each initialized and stepped; their results.
pub fn many_at_once<M: Model>(n: usize, steps: usize, h: f64) -> Vec<Vec<u64>> {
    let mut hosts: Vec<Instance> = (0..n).map(|_| Instance::quiet::<M>()).collect();
    for host in &mut hosts {
        host.initialize();
    }
    // Interleaved, one step of every instance at a time, as a master with many slaves would.
    let (inputs, all) = reals::<M>();
    for i in 0..steps {
        for (k, host) in hosts.iter_mut().enumerate() {
            let u: Vec<f64> = (0..inputs.len()).map(|j| input(k, i, j)).collect();
            assert_eq!(host.set_reals(&inputs, &u), fmi2Status_fmi2OK);
            assert_eq!(host.do_step(i as f64 * h, h), fmi2Status_fmi2OK);
        }
    }
    hosts
        .iter_mut()
        .map(|host| host.reals(&all).iter().map(|x| x.to_bits()).collect())
        .collect()
}

/// `per_thread` instances in each of `threads` threads, stepped concurrently; the results in
/// instance order (instance `k` runs in thread `k / per_thread`).
pub fn threaded<M: Model>(
    threads: usize,
    per_thread: usize,
    steps: usize,
    h: f64,
) -> Vec<Vec<u64>> {
    let results: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                scope.spawn(move || {
                    (0..per_thread)
                        .map(|j| {
                            let mut host = Instance::quiet::<M>();
                            host.initialize();
                            trajectory::<M>(&mut host, t * per_thread + j, steps, h)
                        })
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a stepping thread panicked"))
            .collect()
    });
    results.into_iter().flatten().collect()
}

/// The same instances as [`threaded`], one after the other on this thread.
pub fn sequential<M: Model>(n: usize, steps: usize, h: f64) -> Vec<Vec<u64>> {
    (0..n)
        .map(|k| {
            let mut host = Instance::quiet::<M>();
            host.initialize();
            trajectory::<M>(&mut host, k, steps, h)
        })
        .collect()
}

/// Resident set size of this process in bytes (`/proc/self/statm`), 0 where unavailable.
#[must_use]
pub fn rss_bytes() -> usize {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<usize>().ok())
        .map_or(0, |pages| pages * 4096)
}
