//! Reliability checks of the project's FMUs.
//!
//! - [`harness`]: the FMI call-sequence interpreter that the `cargo fuzz` targets (`fuzz/`) and
//!   the stable corpus replay (`tests/corpus_*.rs`) share: `run::<M>(bytes)` drives a model
//!   through the generic C functions of [`fmu::fmi2`] and [`fmu::fmi3`] (by way of
//!   `fmu_host`) and checks invariants after every call.
//!
//! The load test (`tests/load.rs`) and the soak run (`examples/soak.rs`) call the packaged
//! shared libraries through rust-fmi's importer (the `fmi` crate) instead.
//!
//! This crate is generic over [`fmu::Model`] and links no model: the two model crates export
//! the same `fmi2*` symbols, so each test binary (and each fuzz target) links one of them. Its
//! FMI calls all go through [`fmu_host`], the one crate of the tools with `unsafe` code.
#![forbid(unsafe_code)]

pub mod harness;
