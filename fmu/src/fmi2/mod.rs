//! FMI 2.0 co-simulation and Model Exchange (FMI 2.0.5 chapters 2, 4 and 3): the C functions and
//! the instance behind them.
//!
//! Every C function is a plain generic function of `functions` (`fmu::fmi2::fmi2DoStep::<M>`,
//! with exactly the C signature of `fmi2Functions.h`, which Rust tests call directly);
//! [`export_fmu!`](crate::export_fmu) exports each under its name for one model.
//!
//! The adapter on the core ([`crate::core`]): `c` (the C types), [`state`] (the state table
//! of sections 4.2.4 and 3.2.3), `functions` (the C functions), `common` (section 2.1:
//! versions, instantiation), `values` (section 2.1.7: C Booleans, Strings) and `cosim`
//! (section 4.2.3: status), and [`Fmi2`], FMI 2.0's words for the core.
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
pub mod state;

mod common;
mod cosim;
mod functions;
mod values;

pub use functions::*;

use crate::core::guard;
use crate::core::state::{Call, Interface, State};
use crate::core::{Api, Name};
use crate::model::Model;
use crate::status::{Fail, FmiResult};
use c::{fmi2Component, fmi2Status};

/// FMI 2.0, for the core.
pub enum Fmi2 {}

/// An instance made by `fmi2Instantiate`.
pub type Instance<M> = crate::core::Instance<M, Fmi2>;

/// The tag of an FMI 2.0 instance of `M`.
#[must_use]
pub const fn instance_tag<M: Model>() -> u64 {
    crate::core::instance_tag::<M, Fmi2>()
}

impl Api for Fmi2 {
    const TAG: u64 = 0x464d_4932_494e_5354; // "FMI2INST"
    const STATE_MAGIC: [u8; 8] = *b"FMI2STAT";
    const STATES: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::ReadyToStep,
        State::StepDiscarded,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];
    const SET_TIME_TO_SECOND_LAST_STEP: bool = false;

    fn name(name: Name) -> &'static str {
        match name {
            Name::SetupExperiment => "fmi2SetupExperiment",
            Name::GetFmuState => "fmi2GetFMUstate",
            Name::DeserializeFmuState => "fmi2DeSerializeFMUstate",
            Name::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Name::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Name::EnterEventMode => "fmi2EnterEventMode",
            Name::FmuState => "FMUstate",
            Name::States => "x",
            Name::StateCount => "nx",
            Name::IndicatorCount => "ni",
        }
    }

    fn state_name(state: State) -> &'static str {
        match state {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::ReadyToStep => "stepComplete",
            State::StepDiscarded => "stepFailed",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
        }
    }

    /// `fmuType` of `fmi2Instantiate`.
    fn instance_of(interface: Interface) -> &'static str {
        match interface {
            Interface::ModelExchange => "fmi2ModelExchange",
            Interface::CoSimulation => "fmi2CoSimulation",
        }
    }

    fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
        if state == State::Fatal {
            return Fail::Fatal("not allowed in state fatal (only fmi2FreeInstance is)".into());
        }
        if !call.serves(interface) {
            return Fail::Error(format!(
                "not a function of this instance's interface (it was instantiated as {})",
                Self::instance_of(interface)
            ));
        }
        let allowed = match call.absent {
            Some(why) if call.allowed == 0 => why.to_owned(),
            _ => format!("expected one of: {}", Self::state_names(call.allowed)),
        };
        Fail::Error(format!(
            "not allowed in state {} ({allowed})",
            Self::state_name(state)
        ))
    }
}

/// The one guard (`core::guard`), for FMI 2.0.
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { guard::guard(c, call, body) }
}

/// The one guard with a cheap accept test (`core::guard::guard_or`), for FMI 2.0.
#[inline(always)]
unsafe fn guard_or<M: Model>(
    c: fmi2Component,
    call: &'static Call,
    accept: impl FnOnce(&mut Instance<M>) -> bool,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { guard::guard_or(c, call, accept, body) }
}

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { guard::instance::<M, Fmi2>(c) }.map(|inst| inst.sim.state)
}
