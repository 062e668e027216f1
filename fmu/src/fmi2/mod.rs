//! FMI 2.0 co-simulation (FMI 2.0.5 chapters 2 and 4): the C functions and the instance behind
//! them.
//!
//! Every C function is declared once, in the table of `export` (name, C signature, the Rust
//! function that implements it). The table gives both the generic functions here
//! (`fmu::fmi2::fmi2DoStep::<M>`, with exactly the C signature of `fmi2Functions.h`, which
//! Rust tests call directly) and the `#[no_mangle]` exports of
//! [`export_fmu!`](crate::export_fmu).
//!
//! The implementations, by concern:
//! - `guard`: the one guard every call goes through (pointer, state table, `catch_unwind`,
//!   status and log line), and the pointer helpers;
//! - `hot`: the instance tag and the fast paths of `fmi2DoStep`, `fmi2GetReal` and
//!   `fmi2SetReal`, with the tests that they accept only what the full checks accept;
//! - `common` (section 2.1: instantiation, experiment, mode changes), `values` (section
//!   2.1.7), [`fmu_state`] (section 2.1.8), `derivatives` (sections 2.1.9 and 4.2.1) and
//!   `cosim` (sections 4.2.2 and 4.2.3: stepping and status);
//! - [`instance`]: the standard's semantics of each call on one instance, in safe Rust;
//! - [`state`]: the state machine of section 4.2.4 as a table.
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

mod common;
mod cosim;
mod derivatives;
mod export;
mod guard;
mod hot;
mod values;

pub use instance::Instance;

use crate::model::Model;
use c::*;
use state::State;

/// The generic functions of the table: each forwards to its implementation.
macro_rules! generic_functions {
    (
        []
        plain { $( $name:ident = $m:ident :: $f:ident () -> $ret:ty; )* }
        generic { $( $gname:ident = $gm:ident :: $gf:ident ( $($arg:ident : $t:ty),* ) -> $gret:ty; )* }
    ) => {
        $(
            #[doc = concat!("`", stringify!($name), "`, implemented by `", stringify!($m), "::", stringify!($f), "`.")]
            pub unsafe extern "C" fn $name() -> $ret {
                $m::$f()
            }
        )*
        $(
            #[doc = concat!("`", stringify!($gname), "`, implemented by `", stringify!($gm), "::", stringify!($gf), "`.")]
            #[allow(clippy::too_many_arguments)]
            pub unsafe extern "C" fn $gname<M: Model>( $($arg : $t),* ) -> $gret {
                unsafe { $gm::$gf::<M>( $($arg),* ) }
            }
        )*
    };
}
crate::__fmi2_functions!(generic_functions;);

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { hot::instance::<M>(c) }.map(|inst| inst.sim.state)
}

/// Whether the instance's tag says whether it may take the hot paths, for tests of the
/// boundary's bookkeeping; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn tag_is_current<M: Model>(c: fmi2Component) -> Option<bool> {
    unsafe { hot::instance::<M>(c) }.map(|inst| hot::tag_is_current(inst))
}
