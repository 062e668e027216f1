//! Random FMI call sequences against the controller (see `reliability::harness`); every call must
//! return within 5 s of CPU time.
#![no_main]
#![forbid(unsafe_code)]

use reliability::harness::run_with_limit;
use std::time::Duration;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    run_with_limit::<ftsmc_controller::Controller>(data, Some(Duration::from_secs(5)));
});
