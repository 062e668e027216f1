//! Random FMI call sequences against the controller (see `reliability::harness`); every call must
//! return within 5 s of CPU time.
#![no_main]
#![forbid(unsafe_code)]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    reliability::harness::run_with_limit::<ftsmc_controller::Controller>(
        data,
        Some(std::time::Duration::from_secs(5)),
    );
});
