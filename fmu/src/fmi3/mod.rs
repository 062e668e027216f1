//! FMI 3.0 Co-Simulation and Model Exchange (FMI 3.0.2 chapters 2, 4 and 3): the adapter of the
//! C functions on the core ([`crate::core`]), beside the FMI 2.0 one, for the same model.
//!
//! Every FMI 3.0 function exists (section 2.3 lists them), as a plain generic function of
//! `functions` with its state-table entry ([`state`]). The semantics of values, steps, derivatives,
//! Model Exchange and FMU states are the core's, so both versions of an FMU compute the same
//! numbers; this module adds what FMI 3.0 changes: the instantiation token, the `nValues` of the
//! array functions, the types (Float64, Int32 for integers, Int64 for enumerations, C `bool`), the
//! out-arguments of `fmi3DoStep` and `fmi3UpdateDiscreteStates`, the independent variable `time`
//! (value reference [`time_vr`]), the adjoint derivatives, the variable dependencies and FMI 3.0's
//! state tables. A function of a state this FMU never enters (Co-Simulation's Event Mode, clocks,
//! Configuration Mode, Scheduled Execution) or of the other interface than the instance's is
//! refused with its reason: `fmi3Error` (`fmi3Fatal` in the fatal state).
//! `fmi3InstantiateModelExchange` makes an instance of a model that offers Model Exchange
//! (`Capabilities::model_exchange`) and refuses any other.
//!
//! An FMI 3.0 instance is the core's instance of [`Fmi3`], tagged apart from an FMI 2.0 one
//! ([`instance_tag`]), so that a library exporting both refuses an instance of one version
//! passed to the other's functions. Every function with an instance runs in the core's guard,
//! with FMI 3.0's words for a refusal.
//!
//! The pointer rules are those of [`crate::fmi2`], with `fmi3Instance` for `fmi2Component`.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod c;
pub mod state;

mod functions;
mod imp;

pub use functions::*;

use crate::core::fmu_state as states;
use crate::core::guard;
use crate::core::state::{Call, Interface, State};
use crate::core::{Api, Name};
use crate::model::Model;
use crate::status::{Fail, FmiResult};
use c::*;

/// FMI 3.0, for the core.
pub enum Fmi3 {}

/// An instance made by one of the `fmi3Instantiate*` functions.
pub type Instance<M> = crate::core::Instance<M, Fmi3>;

/// The tag of an FMI 3.0 instance of `M`.
#[must_use]
pub const fn instance_tag<M: Model>() -> u64 {
    crate::core::instance_tag::<M, Fmi3>()
}

impl Api for Fmi3 {
    // "FMI2INST" with "FMI3" mixed into its high half.
    const TAG: u64 = 0x464d_4932_494e_5354 ^ 0x464d_4933_0000_0000;
    const STATE_MAGIC: [u8; 8] = *b"FMI3STAT";
    const STATES: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::ReadyToStep,
        State::StepDiscarded,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    const SET_TIME_TO_SECOND_LAST_STEP: bool = true;

    fn name(name: Name) -> &'static str {
        match name {
            Name::SetupExperiment => "fmi3EnterInitializationMode",
            Name::GetFmuState => "fmi3GetFMUState",
            Name::DeserializeFmuState => "fmi3DeserializeFMUState",
            Name::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            Name::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Name::EnterEventMode => "fmi3EnterEventMode",
            Name::FmuState => "FMUState",
            Name::States => "continuousStates",
            Name::StateCount => "nContinuousStates",
            Name::IndicatorCount => "nEventIndicators",
        }
    }

    fn state_name(state: State) -> &'static str {
        match state {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::ReadyToStep => "Step Mode",
            State::StepDiscarded => "Step Mode after a discarded step (terminateSimulation)",
            State::Terminated => "Terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "Event Mode",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }

    /// The instantiation function (FMI 3.0 has no type argument).
    fn instance_of(interface: Interface) -> &'static str {
        match interface {
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        }
    }

    fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
        if state == State::Fatal {
            return Fail::Fatal("not allowed in state fatal (only fmi3FreeInstance is)".into());
        }
        let why = call.absent.unwrap_or("not a function of this interface");
        if !call.serves(interface) {
            return Fail::Error(format!(
                "not offered to an instance of {}: {why}",
                Self::instance_of(interface)
            ));
        }
        if call.allowed == 0 {
            return Fail::Error(format!("not offered: {why}"));
        }
        Fail::Error(format!(
            "not allowed in state {} (expected one of: {})",
            Self::state_name(state),
            Self::state_names(call.allowed)
        ))
    }
}

/// The value reference of `time`, the independent variable every FMI 3.0 model description
/// declares (section 2.4.7.4: exactly one variable is independent): the one after the
/// model's variables.
#[must_use]
pub fn time_vr<M: Model>() -> u32 {
    u32::try_from(M::variables().len()).unwrap_or(u32::MAX)
}

/// The state an FMI 3.0 instance is in, for tests; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live FMI 3.0 instance of this FMU.
pub unsafe fn instance_state<M: Model>(c: fmi3Instance) -> Option<State> {
    unsafe { guard::instance::<M, Fmi3>(c) }.map(|inst| inst.sim.state)
}

/// The one guard (`core::guard`), for FMI 3.0.
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi3Instance,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    unsafe { guard::guard(c, call, body) }
}

/// The one guard with a cheap accept test (`core::guard::guard_or`), for FMI 3.0.
#[inline(always)]
unsafe fn guard_or<M: Model>(
    c: fmi3Instance,
    call: &'static Call,
    accept: impl FnOnce(&mut Instance<M>) -> bool,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    unsafe { guard::guard_or(c, call, accept, body) }
}
