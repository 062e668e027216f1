//! Load and lifetime of both FMUs: 1,000 instances alive at once in one process, all
//! equal to a lone instance's run; 8 threads each stepping its own instances, bit for bit the
//! results of a sequential run; creating and freeing instances does not grow memory.

use fmu::Model;
use fmu_host::Instance;
use reliability::load::{many_at_once, rss_bytes, sequential, threaded, trajectory};

const H: f64 = 1e-3;

fn a_thousand_instances_at_once<M: Model>() {
    let steps = 20;
    let results = many_at_once::<M>(1000, steps, H);
    assert_eq!(results.len(), 1000);
    for k in [0, 1, 10, 499, 999] {
        let mut lone = Instance::quiet::<M>();
        lone.initialize();
        assert_eq!(
            results[k],
            trajectory::<M>(&mut lone, k, steps, H),
            "instance {k}"
        );
    }
}

fn eight_threads_step_like_one<M: Model>() {
    let (threads, per_thread, steps) = (8, 4, 100);
    let concurrent = threaded::<M>(threads, per_thread, steps, H);
    let one_by_one = sequential::<M>(threads * per_thread, steps, H);
    assert_eq!(concurrent, one_by_one);
}

fn instances_come_and_go_without_growth<M: Model>() {
    // Sanitizers keep freed memory in quarantine: RSS says nothing there (scripts/asan sets it).
    if std::env::var_os("RELIABILITY_SKIP_RSS").is_some() {
        return;
    }
    let round = || drop(many_at_once::<M>(1000, 2, H));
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
