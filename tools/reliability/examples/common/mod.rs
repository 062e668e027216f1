//! What the `replay_*` examples share: each replays the files named on its command line.

/// Runs the harness against `M` on each file named on the command line and prints its time.
pub fn replay<M: fmu::Model>() {
    for path in std::env::args().skip(1) {
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let clock = std::time::Instant::now();
        reliability::harness::run::<M>(&data);
        println!("{path}: OK in {:?}", clock.elapsed());
    }
}
