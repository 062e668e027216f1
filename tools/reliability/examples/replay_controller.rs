//! Replays fuzz inputs against the controller, outside libFuzzer (stable Rust, any profile), e.g. to
//! time or trace a reproducer: `RELIABILITY_TRACE=1 cargo run --release -p reliability
//! --example replay_controller -- FILE...` (each FMI call, its status, time and log lines on stderr).

mod common;

fn main() {
    common::replay::<ftsmc_controller::Controller>();
}
