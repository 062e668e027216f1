//! FMI 2.0 co-simulation and Model Exchange (FMI 2.0.5 chapters 2, 4 and 3): the C functions and
//! the instance behind them.
//!
//! Every C function is a plain generic function of `functions` (`fmu::fmi2::fmi2DoStep::<M>`,
//! with exactly the C signature of `fmi2Functions.h`, which Rust tests call directly);
//! [`export_fmu!`](crate::export_fmu) exports each under its name for one model.
//!
//! The implementations, by concern:
//! - `guard`: the instance tag and the one guard every call goes through (pointer, state
//!   table, `catch_unwind`, status and log line), and the pointer helpers;
//! - `common` (section 2.1: versions, logging, instantiation), `values` (section 2.1.7: C
//!   Booleans, Strings), [`fmu_state`] (section 2.1.8) and `cosim` (section 4.2.3: status);
//! - [`instance`]: the standard's semantics of each call on one instance, in safe Rust;
//! - [`state`]: the state machine of section 4.2.4 as a table (with the states of section
//!   3.2.3), `me_state` the masks of the Model Exchange functions;
//! - [`me`]: Model Exchange (chapter 3): the semantics of its functions, of both versions.
//!
//! A panic (a bug of the layer or the model) is reported as `fmi2Error`: it concerns this
//! instance only (there is no shared state), and every way out of the error state (`fmi2Reset`,
//! `fmi2SetFMUstate`, `fmi2FreeInstance`) replaces all of the instance's data. A panic while
//! resetting or restoring is `fmi2Fatal`. (No panic hook is installed: that would change
//! process-wide state.)
//!
//! Pointer rules for every function (FMI 2.0.5 section 2.1): `c` is a pointer this FMU's
//! `fmi2Instantiate` returned and that was not freed; an array argument with a length `n`
//! points to `n` valid elements, may be NULL when `n == 0`, and is refused when NULL with
//! `n > 0`; strings are NUL-terminated; the FMU keeps no pointer the host passed beyond the call
//! (it copies the instance name), except `componentEnvironment` and the logger, which the host
//! guarantees for the instance's lifetime.
// The C names stay; the pointer rules above are every function's `# Safety` section.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod c;
pub mod fmu_state;
pub mod instance;
pub mod state;

pub(crate) mod common;
mod cosim;
mod functions;
pub(crate) mod guard;
pub mod me;
mod me_state;
pub(crate) mod values;

pub use functions::*;
pub use guard::instance_tag;
pub use instance::Instance;

use crate::model::Model;
use c::fmi2Component;
use state::State;

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { guard::instance::<M>(c, instance_tag::<M>()) }.map(|inst| inst.sim.state)
}
