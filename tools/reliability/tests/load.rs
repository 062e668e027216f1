//! Load and lifetime of both FMUs, their debug shared libraries packaged and loaded by
//! rust-fmi's importer: 1,000 instances alive at once in one process, all equal to a lone
//! instance's run; 8 threads each stepping its own instances, bit for bit the results of a
//! sequential run; creating and freeing instances does not grow memory.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::FmiInstance;
use fmu::{Causality, Kind, Model};

const H: f64 = 1e-3;

/// The FMI 2.0 FMU of `M` as rust-fmi imports it: a temporary FMU folder of its committed
/// model description and the debug library cargo built for this test (`target/debug/deps`).
fn fmu<M: Model>() -> Fmi2Import {
    let (id, lib) = match M::INFO.model_identifier {
        "TcipcPlant" => ("TcipcPlant", "tcipc_plant_fmu"),
        "FtsmcController" => ("FtsmcController", "ftsmc_controller_fmu"),
        other => panic!("no FMU crate for {other}"),
    };
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let xml = std::fs::read_to_string(root.join(format!("modelDescription/{id}.xml"))).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let binaries = dir.path().join("binaries/linux64");
    std::fs::create_dir_all(&binaries).unwrap();
    let exe = std::env::current_exe().unwrap();
    let library = exe.parent().unwrap().join(format!("lib{lib}.so"));
    std::fs::copy(&library, binaries.join(format!("{id}.so"))).unwrap();
    fmi::traits::FmiImport::new(dir, &xml).unwrap()
}

fn a_thousand_instances_at_once<M: Model>() {
    let (fmu, steps) = (fmu::<M>(), 20);
    let results = many_at_once::<M>(&fmu, 1000, steps, H);
    assert_eq!(results.len(), 1000);
    for k in [0, 1, 10, 499, 999] {
        let mut lone = initialized(&fmu);
        assert_eq!(
            results[k],
            trajectory::<M>(&mut lone, k, steps, H),
            "instance {k}"
        );
    }
}

fn eight_threads_step_like_one<M: Model>() {
    let fmu = fmu::<M>();
    let (threads, per_thread, steps) = (8, 4, 100);
    let concurrent = threaded::<M>(&fmu, threads, per_thread, steps, H);
    let one_by_one = sequential::<M>(&fmu, threads * per_thread, steps, H);
    assert_eq!(concurrent, one_by_one);
}

fn instances_come_and_go_without_growth<M: Model>() {
    // Sanitizers keep freed memory in quarantine: RSS says nothing there (scripts/asan sets it).
    if std::env::var_os("RELIABILITY_SKIP_RSS").is_some() {
        return;
    }
    let fmu = fmu::<M>();
    let round = || drop(many_at_once::<M>(&fmu, 1000, 2, H));
    round();
    round();
    let before = rss_bytes();
    for _ in 0..5 {
        round();
    }
    let after = rss_bytes();
    eprintln!("RSS before {before} B, after 5 x 1000 instances {after} B");
    assert!(
        after <= before + (8 << 20),
        "RSS grew from {before} to {after} bytes"
    );
}

/// The checks above as tests of each model, in a module named after it.
macro_rules! tests_of {
    ($($module:ident: $model:ty),*) => {$(
        mod $module {
            #[test]
            fn a_thousand_instances_at_once() {
                super::a_thousand_instances_at_once::<$model>();
            }

            #[test]
            fn eight_threads_step_like_one() {
                super::eight_threads_step_like_one::<$model>();
            }

            #[test]
            fn instances_come_and_go_without_growth() {
                super::instances_come_and_go_without_growth::<$model>();
            }
        }
    )*};
}

tests_of!(plant: tcipc_plant::Plant, controller: ftsmc_controller::Controller);

// The workloads: `M` is the FMU's model, for its value references.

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

/// An instance of `fmu` through initialization mode (logging off).
///
/// # Panics
/// When a call is not OK.
fn initialized(fmu: &Fmi2Import) -> InstanceCS {
    let mut instance = fmu.instantiate_cs("load", false, false).unwrap();
    FmiInstance::enter_initialization_mode(&mut instance, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut instance).unwrap();
    instance
}

/// One step of instance `k` at step `i` (its inputs, then the step).
fn step<M: Model>(instance: &mut InstanceCS, k: usize, i: usize, h: f64) {
    let (inputs, _) = reals::<M>();
    let u: Vec<f64> = (0..inputs.len()).map(|j| input(k, i, j)).collect();
    instance.set_real(&inputs, &u).unwrap();
    let status = instance.do_step(i as f64 * h, h, true);
    assert!(status.is_ok(), "instance {k}, step {i}: {status:?}");
}

/// Every Real of an instance, as bits.
fn bits<M: Model>(instance: &mut InstanceCS) -> Vec<u64> {
    let (_, all) = reals::<M>();
    let mut values = vec![0.0; all.len()];
    instance.get_real(&all, &mut values).unwrap();
    values.iter().map(|x| x.to_bits()).collect()
}

/// Steps one initialized instance `steps` times by `h` with instance `k`'s inputs; every Real
/// after the last step, as bits.
fn trajectory<M: Model>(instance: &mut InstanceCS, k: usize, steps: usize, h: f64) -> Vec<u64> {
    for i in 0..steps {
        step::<M>(instance, k, i, h);
    }
    bits::<M>(instance)
}

/// `n` instances of `fmu` alive at once, each initialized and stepped; their results.
fn many_at_once<M: Model>(fmu: &Fmi2Import, n: usize, steps: usize, h: f64) -> Vec<Vec<u64>> {
    let mut instances: Vec<InstanceCS> = (0..n).map(|_| initialized(fmu)).collect();
    // Interleaved, one step of every instance at a time, as a master with many slaves would.
    for i in 0..steps {
        for (k, instance) in instances.iter_mut().enumerate() {
            step::<M>(instance, k, i, h);
        }
    }
    instances.iter_mut().map(bits::<M>).collect()
}

/// `per_thread` instances in each of `threads` threads, stepped concurrently; the results in
/// instance order (instance `k` runs in thread `k / per_thread`).
fn threaded<M: Model>(
    fmu: &Fmi2Import,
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
                            let mut instance = initialized(fmu);
                            trajectory::<M>(&mut instance, t * per_thread + j, steps, h)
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
fn sequential<M: Model>(fmu: &Fmi2Import, n: usize, steps: usize, h: f64) -> Vec<Vec<u64>> {
    (0..n)
        .map(|k| trajectory::<M>(&mut initialized(fmu), k, steps, h))
        .collect()
}

/// Resident set size of this process in bytes (`/proc/self/statm`), 0 where unavailable.
#[must_use]
fn rss_bytes() -> usize {
    std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<usize>().ok())
        .map_or(0, |pages| pages * 4096)
}
