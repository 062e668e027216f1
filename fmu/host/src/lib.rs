//! The in-process test host of the project: how the tests, the reliability harness, the fuzz
//! targets and the allocation and in-process benchmarks call the layer's generic functions of
//! a model, including the calls a well-behaved importer cannot make. A packaged shared library
//! is loaded and called through rust-fmi's importer (the `fmi` crate) instead; which of the two
//! calls what, and why, is in `docs/reliability.md` ("Which importer calls the FMUs").
//!
//! - [`Functions`], [`Functions3`]: the tables of a model's FMI 2.0 and FMI 3.0 C functions, in
//!   process ([`Functions::in_process`]), each typed by fmi-sys's alias of the standard's
//!   headers.
//! - [`Handle`] ([`Instance`], [`Instance3`]): one FMI 2.0 or FMI 3.0 instance behind a safe
//!   API, including the misuse calls by C name (NULL pointers, wrong lengths, NULL instances)
//!   made safe as the module documentation of `calls` says; [`FmuStates`], their FMU-state
//!   calls under one name.
//! - [`Sink`]: a capturing logger (a C variadic `fmi2CallbackLogger`, `src/logger.c`, and the
//!   FMI 3.0 `fmi3LogMessageCallback` [`log_message`] into the same sinks).

mod args;
mod calls;
mod functions;
mod instance;
mod logger;
mod states;

pub use args::{In, Mut, Out};
pub use calls::Dependencies;
pub use functions::{Functions, Functions3, Table};
pub use instance::{Callbacks, Handle, Instance, Instance3};
pub use logger::{fmu_host_record, log_message, Record, Sink, LOGGER};
pub use states::{FmuStates, StateArg, StateId};
