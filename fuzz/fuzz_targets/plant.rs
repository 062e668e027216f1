//! Random FMI call sequences against the plant (see `reliability::harness`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    reliability::harness::run::<tcipc_plant::Plant>(data);
});
