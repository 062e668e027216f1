//! The one test host of the project: how the tests, the reliability harness, the fuzz targets
//! and the benchmarks call an FMU.
//!
//! - [`Functions`]: the table of an FMU's FMI 2.0 C functions, in process
//!   ([`Functions::in_process`], the layer's generic functions for a model) or from its shared
//!   library ([`Library::load`], as a third-party master loads it).
//! - [`Instance`]: one instance behind a safe API, including the misuse calls (NULL pointers,
//!   wrong lengths, NULL instances) made safe as its module documentation says.
//! - [`Sink`]: a capturing logger (a C variadic `fmi2CallbackLogger`, `src/logger.c`).
//! - [`Counting`]: a counting global allocator; [`thread_cpu_time`], to bound a call.
//!
//! This crate and the FMI layer are the only ones with `unsafe` code.

mod clock;
mod counting;
mod functions;
mod instance;
mod logger;

pub use clock::thread_cpu_time;
pub use counting::Counting;
pub use functions::{Functions, Library};
pub use instance::{Callbacks, Instance, StateArg, StateId};
pub use logger::{fmu_host_record, Record, Sink, LOGGER};
