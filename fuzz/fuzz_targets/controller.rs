//! Random FMI call sequences against the controller (see `reliability::harness`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    reliability::harness::run::<ftsmc_controller::Controller>(data);
});
