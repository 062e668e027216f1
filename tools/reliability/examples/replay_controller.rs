//! Replays fuzz inputs against the controller, outside libFuzzer (stable Rust, any profile), e.g. to
//! time or trace a reproducer: `RELIABILITY_TRACE=1 cargo run --release -p reliability
//! --example replay_controller -- FILE...` (each FMI call, its status, time and log lines on stderr).

fn main() {
    for path in std::env::args().skip(1) {
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
        let clock = std::time::Instant::now();
        reliability::harness::run::<ftsmc_controller::Controller>(&data);
        println!("{path}: OK in {:?}", clock.elapsed());
    }
}
