//! The FMI 2.0 co-simulation state machine (FMI 2.0.5 section 4.2.4, "State Machine of Calling
//! Sequence from Master to Slave") as a table: each function has a bit mask of the states it may
//! be called in, checked once, at the top of every exported function. The states of Model
//! Exchange (section 3.2.3) are in the same enum, so that a function both interfaces share has
//! one mask; the functions of Model Exchange alone are in `me_state`.

use crate::description::effective_initial;
use crate::var::{Causality, Initial, Variability, Variable};
use serde::{Deserialize, Serialize};

/// The states of a co-simulation slave. `StartAndEnd` has no instance, so it is not here.
/// `StepInProgress` and `StepCanceled` are never entered: `fmi2DoStep` never returns
/// `fmi2Pending` (the layer runs steps synchronously), but they stay in the table so that it
/// reads like the standard's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// `slaveInitialized` in the standard's diagram: ready for the next step.
    StepComplete,
    StepInProgress,
    /// After `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    StepCanceled,
    Terminated,
    /// After any function returned `fmi2Error`: only reset, free, restoring an FMU state and
    /// getting values for diagnosis remain.
    Error,
    /// After any function returned `fmi2Fatal`: only `fmi2FreeInstance` remains.
    Fatal,
    /// Model Exchange (section 3.2.3): after initialization and `fmi2EnterEventMode`.
    EventMode,
    /// Model Exchange: after `fmi2EnterContinuousTimeMode`, while a solver integrates.
    ContinuousTimeMode,
}

impl State {
    /// This state's bit in a [`Call`] mask.
    #[must_use]
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// The state's name as the standard writes it.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepInProgress => "stepInProgress",
            Self::StepFailed => "stepFailed",
            Self::StepCanceled => "stepCanceled",
            Self::Terminated => "terminated",
            Self::Error => "error",
            Self::Fatal => "fatal",
            Self::EventMode => "eventMode",
            Self::ContinuousTimeMode => "continuousTimeMode",
        }
    }

    /// Whether an instance of `interface` can be in this state.
    #[must_use]
    pub const fn belongs_to(self, interface: Interface) -> bool {
        match self {
            Self::StepComplete | Self::StepInProgress | Self::StepFailed | Self::StepCanceled => {
                matches!(interface, Interface::CoSimulation)
            }
            Self::EventMode | Self::ContinuousTimeMode => {
                matches!(interface, Interface::ModelExchange)
            }
            _ => true,
        }
    }

    const ALL: [State; 11] = [
        Self::Instantiated,
        Self::InitializationMode,
        Self::StepComplete,
        Self::StepInProgress,
        Self::StepFailed,
        Self::StepCanceled,
        Self::Terminated,
        Self::Error,
        Self::Fatal,
        Self::EventMode,
        Self::ContinuousTimeMode,
    ];
}

/// The interface an instance was made for (`fmuType` of `fmi2Instantiate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Interface {
    ModelExchange,
    CoSimulation,
}

impl Interface {
    /// This interface's bit in [`Call::interfaces`].
    #[must_use]
    pub const fn bit(self) -> u8 {
        1 << self as u8
    }

    /// The `fmi2Type` name.
    #[must_use]
    pub const fn type_name(self) -> &'static str {
        match self {
            Self::ModelExchange => "fmi2ModelExchange",
            Self::CoSimulation => "fmi2CoSimulation",
        }
    }

    /// The interface's name as the standards' text writes it.
    #[must_use]
    pub const fn title(self) -> &'static str {
        match self {
            Self::ModelExchange => "Model Exchange",
            Self::CoSimulation => "Co-Simulation",
        }
    }

    /// The state that `fmi2ExitInitializationMode` leads to.
    #[must_use]
    pub const fn initialized(self) -> State {
        match self {
            Self::ModelExchange => State::EventMode,
            Self::CoSimulation => State::StepComplete,
        }
    }
}

pub(super) const INSTANTIATED: u16 = State::Instantiated.bit();
pub(super) const INIT: u16 = State::InitializationMode.bit();
pub(super) const STEP_COMPLETE: u16 = State::StepComplete.bit();
pub(super) const STEP_IN_PROGRESS: u16 = State::StepInProgress.bit();
pub(super) const STEP_FAILED: u16 = State::StepFailed.bit();
pub(super) const STEP_CANCELED: u16 = State::StepCanceled.bit();
pub(super) const TERMINATED: u16 = State::Terminated.bit();
pub(super) const ERROR: u16 = State::Error.bit();
pub(super) const FATAL: u16 = State::Fatal.bit();
pub(super) const EVENT: u16 = State::EventMode.bit();
pub(super) const CONTINUOUS: u16 = State::ContinuousTimeMode.bit();

/// One FMI function: its name (for messages), the states it may be called in, the interfaces
/// it belongs to ([`Interface::bit`]) and, for a function of what the FMU does not offer, why
/// (FMI 3.0's functions of clocks, Event Mode of Co-Simulation and the like).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Call {
    pub name: &'static str,
    pub allowed: u16,
    pub interfaces: u8,
    pub absent: Option<&'static str>,
    /// A panic in it may leave the instance half reset or half restored: fatal, not an error.
    pub restores: bool,
}

const BOTH: u8 = Interface::ModelExchange.bit() | Interface::CoSimulation.bit();

impl Call {
    /// A function of both interfaces.
    pub(crate) const fn new(name: &'static str, allowed: u16) -> Self {
        Self::for_interfaces(BOTH, name, allowed)
    }

    /// A function of one interface only.
    pub(crate) const fn of(interface: Interface, name: &'static str, allowed: u16) -> Self {
        Self::for_interfaces(interface.bit(), name, allowed)
    }

    const fn for_interfaces(interfaces: u8, name: &'static str, allowed: u16) -> Self {
        Self {
            name,
            allowed,
            interfaces,
            absent: None,
            restores: false,
        }
    }

    /// This function, which replaces the instance's data (`Reset`, `SetFMUstate`).
    pub(crate) const fn restoring(self) -> Self {
        Self {
            restores: true,
            ..self
        }
    }

    /// A function of nothing the FMU offers: allowed nowhere, refused with `why`.
    pub(crate) const fn absent(name: &'static str, why: &'static str) -> Self {
        Self::new(name, 0).because(why)
    }

    /// This function, refused with `why` where its interfaces do not serve.
    pub(crate) const fn because(self, why: &'static str) -> Self {
        Self {
            absent: Some(why),
            ..self
        }
    }

    /// Whether an instance of `interface` may call this function at all.
    #[must_use]
    #[inline(always)]
    pub const fn serves(&self, interface: Interface) -> bool {
        self.interfaces & interface.bit() != 0
    }

    #[must_use]
    pub const fn allows(&self, state: State) -> bool {
        self.allowed & state.bit() != 0
    }

    /// The names of the states this call is allowed in, for messages.
    #[must_use]
    pub fn allowed_names(&self) -> String {
        self.allowed_names_in(&State::ALL, State::name)
    }

    /// The names (by `name`) of the `states` this call is allowed in.
    #[must_use]
    pub fn allowed_names_in(&self, states: &[State], name: fn(State) -> &'static str) -> String {
        let names: Vec<&str> = states
            .iter()
            .filter(|s| self.allows(**s))
            .map(|s| name(*s))
            .collect();
        names.join(", ")
    }
}

// The masks of FMI 2.0.5 section 4.2.4 (the table after the state diagram), in the order of
// the table, with the states of Model Exchange where its table (section 3.2.3) allows the
// function too. `fatal` allows nothing but `fmi2FreeInstance` (section 2.1.3, fmi2Fatal).

/// Everything after instantiation except the step in progress and fatal.
const ANY_BUT_BUSY: u16 = INSTANTIATED
    | INIT
    | STEP_COMPLETE
    | STEP_FAILED
    | STEP_CANCELED
    | TERMINATED
    | ERROR
    | EVENT
    | CONTINUOUS;
const GETTABLE: u16 =
    INIT | STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR | EVENT | CONTINUOUS;
const CS: Interface = Interface::CoSimulation;

pub const SET_DEBUG_LOGGING: Call =
    Call::new("fmi2SetDebugLogging", ANY_BUT_BUSY | STEP_IN_PROGRESS);
pub const FREE_INSTANCE: Call = Call::new("fmi2FreeInstance", ANY_BUT_BUSY | FATAL);
pub const SETUP_EXPERIMENT: Call = Call::new("fmi2SetupExperiment", INSTANTIATED);
pub const ENTER_INITIALIZATION_MODE: Call = Call::new("fmi2EnterInitializationMode", INSTANTIATED);
pub const EXIT_INITIALIZATION_MODE: Call = Call::new("fmi2ExitInitializationMode", INIT);
/// Not after an error: section 4.2.4 allows `fmi2Terminate` in stepComplete and stepFailed only
/// (section 3.2.3: eventMode and continuousTimeMode).
pub const TERMINATE: Call = Call::new(
    "fmi2Terminate",
    STEP_COMPLETE | STEP_FAILED | EVENT | CONTINUOUS,
);
pub const RESET: Call = Call::new("fmi2Reset", ANY_BUT_BUSY).restoring();
/// In stepFailed, terminated and error the values are for diagnosis only (section 4.2.4).
pub const GET_REAL: Call = Call::new("fmi2GetReal", GETTABLE);
pub const GET_INTEGER: Call = Call::new("fmi2GetInteger", GETTABLE);
pub const GET_BOOLEAN: Call = Call::new("fmi2GetBoolean", GETTABLE);
pub const GET_STRING: Call = Call::new("fmi2GetString", GETTABLE);
/// Which variables may be set in which of these states is [`settable_in`]'s business.
const SETTABLE: u16 = INSTANTIATED | INIT | STEP_COMPLETE | EVENT | CONTINUOUS;
pub const SET_REAL: Call = Call::new("fmi2SetReal", SETTABLE);
pub const SET_INTEGER: Call = Call::new("fmi2SetInteger", SETTABLE);
pub const SET_BOOLEAN: Call = Call::new("fmi2SetBoolean", SETTABLE);
pub const SET_STRING: Call = Call::new("fmi2SetString", SETTABLE);
pub const GET_FMU_STATE: Call = Call::new("fmi2GetFMUstate", ANY_BUT_BUSY);
pub const SET_FMU_STATE: Call = Call::new("fmi2SetFMUstate", ANY_BUT_BUSY).restoring();
pub const FREE_FMU_STATE: Call = Call::new("fmi2FreeFMUstate", ANY_BUT_BUSY);
pub const SERIALIZED_FMU_STATE_SIZE: Call = Call::new("fmi2SerializedFMUstateSize", ANY_BUT_BUSY);
pub const SERIALIZE_FMU_STATE: Call = Call::new("fmi2SerializeFMUstate", ANY_BUT_BUSY);
pub const DESERIALIZE_FMU_STATE: Call = Call::new("fmi2DeSerializeFMUstate", ANY_BUT_BUSY);
pub const GET_DIRECTIONAL_DERIVATIVE: Call = Call::new("fmi2GetDirectionalDerivative", GETTABLE);
// The functions of co-simulation alone.
pub const SET_REAL_INPUT_DERIVATIVES: Call = Call::of(
    CS,
    "fmi2SetRealInputDerivatives",
    INSTANTIATED | INIT | STEP_COMPLETE,
);
pub const GET_REAL_OUTPUT_DERIVATIVES: Call = Call::of(
    CS,
    "fmi2GetRealOutputDerivatives",
    STEP_COMPLETE | STEP_FAILED | STEP_CANCELED | TERMINATED | ERROR,
);
pub const DO_STEP: Call = Call::of(CS, "fmi2DoStep", STEP_COMPLETE);
pub const CANCEL_STEP: Call = Call::of(CS, "fmi2CancelStep", STEP_IN_PROGRESS);
const STATUS: u16 = STEP_COMPLETE | STEP_IN_PROGRESS | STEP_FAILED | TERMINATED;
pub const GET_STATUS: Call = Call::of(CS, "fmi2GetStatus", STATUS);
pub const GET_REAL_STATUS: Call = Call::of(CS, "fmi2GetRealStatus", STATUS);
pub const GET_INTEGER_STATUS: Call = Call::of(CS, "fmi2GetIntegerStatus", STATUS);
pub const GET_BOOLEAN_STATUS: Call = Call::of(CS, "fmi2GetBooleanStatus", STATUS);
pub const GET_STRING_STATUS: Call = Call::of(CS, "fmi2GetStringStatus", STATUS);

pub use super::me_state::*;

/// The states in which `fmi2Set*` may set `v`, or why it never may.
///
/// FMI 2.0.5 section 4.2.4, notes to the table ("settable in state"):
/// - instantiated: variability ≠ constant with initial exact or approx, or causality input;
/// - initializationMode: variability ≠ constant with initial exact, or causality input;
/// - stepComplete: causality input, or causality parameter with variability tunable;
///
/// and section 3.2.3 for Model Exchange: in eventMode inputs and tunable parameters, in
/// continuousTimeMode continuous inputs.
///
/// Stricter than the standard in one point, on purpose: outputs are never settable, even with
/// `initial` exact or approx, because this layer's models compute every output themselves
/// and a guess set by the master would be silently overwritten.
pub fn settable_in(v: &Variable) -> Result<u16, String> {
    match v.causality {
        Causality::Output => return Err("causality output".into()),
        Causality::CalculatedParameter => return Err("causality calculatedParameter".into()),
        Causality::Independent => return Err("causality independent".into()),
        Causality::Parameter | Causality::Input | Causality::Local => {}
    }
    if v.variability == Variability::Constant {
        return Err("variability constant".into());
    }
    if v.causality == Causality::Input {
        let continuous = if v.variability == Variability::Continuous {
            CONTINUOUS
        } else {
            0
        };
        return Ok(INSTANTIATED | INIT | STEP_COMPLETE | EVENT | continuous);
    }
    let mut mask = match effective_initial(v) {
        Some(Initial::Exact) => INSTANTIATED | INIT,
        Some(Initial::Approx) => INSTANTIATED,
        Some(Initial::Calculated) | None => return Err("initial calculated".into()),
    };
    if v.causality == Causality::Parameter && v.variability == Variability::Tunable {
        mask |= STEP_COMPLETE | EVENT;
    }
    Ok(mask)
}

/// Names the states of `mask`, for messages.
#[must_use]
pub fn state_names(mask: u16) -> String {
    Call::new("", mask).allowed_names()
}
