//! Load and lifetime of the controller (issue 6): 1,000 instances alive at once in one process, all
//! equal to a lone instance's run; 8 threads each stepping its own instances, bit for bit the
//! results of a sequential run; creating and freeing instances does not grow memory.

use reliability::host::Host;
use reliability::load::{many_at_once, rss_bytes, sequential, threaded, trajectory};

type M = ftsmc_controller::Controller;
const H: f64 = 1e-3;

#[test]
fn a_thousand_instances_at_once() {
    let steps = 20;
    let results = many_at_once::<M>(1000, steps, H);
    assert_eq!(results.len(), 1000);
    for k in [0, 1, 10, 499, 999] {
        let mut lone = Host::<M>::quiet();
        lone.initialize();
        assert_eq!(
            results[k],
            trajectory(&mut lone, k, steps, H),
            "instance {k}"
        );
    }
}

#[test]
fn eight_threads_step_like_one() {
    let (threads, per_thread, steps) = (8, 4, 100);
    let concurrent = threaded::<M>(threads, per_thread, steps, H);
    let one_by_one = sequential::<M>(threads * per_thread, steps, H);
    assert_eq!(concurrent, one_by_one);
}

#[test]
fn instances_come_and_go_without_growth() {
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
