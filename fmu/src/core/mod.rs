//! The version-neutral core of the layer: what FMI 2.0 and FMI 3.0 share, named by what it
//! means, generic over the version's [`Api`] and importing neither version.
//!
//! - [`instance`]: one instance (values, model, time, state), the standard's semantics of each
//!   call on it in safe Rust, and the cheap accept tests of the hot calls;
//! - [`state`]: the states, the interfaces and the state-table entry of a function;
//! - `guard`: the one guard every call with an instance goes through (tag, state mask,
//!   interface, `catch_unwind`, the status and the log line); `ptr` the pointer helpers;
//! - [`fmu_state`]: FMU states and their serialized form, tagged with the version's magic;
//! - [`me`]: the semantics of Model Exchange;
//! - `api`: what a version tells the core (tags, words, the rules that differ).
//!
//! The adapters `fmi2` and `fmi3` translate the C signatures, names and wording: each has its
//! C types, its own state-table entries and its functions, which call in here.
// The C functions' arguments, in the order of their C signatures.
#![allow(clippy::too_many_arguments)]

mod api;
pub(crate) mod c;
pub mod fmu_state;
pub(crate) mod guard;
pub mod instance;
pub mod me;
pub(crate) mod ptr;
pub mod state;
pub mod values;

pub use api::{fnv1a, instance_tag, Api, Type, Words};
pub use instance::{continuous_states, Instance};
