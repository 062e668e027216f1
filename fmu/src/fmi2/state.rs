//! The FMI 2.0 state machines (FMI 2.0.5 section 4.2.4, "State Machine of Calling Sequence from
//! Master to Slave", and section 3.2.3 for Model Exchange) as a table: each function has a bit
//! mask of the states it may be called in and the interfaces it serves, checked once, by the
//! guard, at the top of every function.

use crate::core::state::{
    Call, Interface, CONTINUOUS, DISCARDED, ERROR, EVENT, FATAL, INIT, INSTANTIATED, READY,
    TERMINATED,
};

// The masks of FMI 2.0.5 section 4.2.4 (the table after the state diagram), in the order of
// the table, with the states of Model Exchange where its table (section 3.2.3) allows the
// function too. `fatal` allows nothing but `fmi2FreeInstance` (section 2.1.3, fmi2Fatal).

/// Everything after instantiation but fatal (and the step in progress, never entered).
const ANY_BUT_BUSY: u16 =
    INSTANTIATED | INIT | READY | DISCARDED | TERMINATED | ERROR | EVENT | CONTINUOUS;
const GETTABLE: u16 = INIT | READY | DISCARDED | TERMINATED | ERROR | EVENT | CONTINUOUS;
const CS: Interface = Interface::CoSimulation;

pub const SET_DEBUG_LOGGING: Call = Call::new("fmi2SetDebugLogging", ANY_BUT_BUSY);
pub const FREE_INSTANCE: Call = Call::new("fmi2FreeInstance", ANY_BUT_BUSY | FATAL);
pub const SETUP_EXPERIMENT: Call = Call::new("fmi2SetupExperiment", INSTANTIATED);
pub const ENTER_INITIALIZATION_MODE: Call = Call::new("fmi2EnterInitializationMode", INSTANTIATED);
pub const EXIT_INITIALIZATION_MODE: Call = Call::new("fmi2ExitInitializationMode", INIT);
/// Not after an error: section 4.2.4 allows `fmi2Terminate` in stepComplete and stepFailed only
/// (section 3.2.3: eventMode and continuousTimeMode).
pub const TERMINATE: Call = Call::new("fmi2Terminate", READY | DISCARDED | EVENT | CONTINUOUS);
pub const RESET: Call = Call::new("fmi2Reset", ANY_BUT_BUSY).restoring();
/// In stepFailed, terminated and error the values are for diagnosis only (section 4.2.4).
pub const GET_REAL: Call = Call::new("fmi2GetReal", GETTABLE);
pub const GET_INTEGER: Call = Call::new("fmi2GetInteger", GETTABLE);
pub const GET_BOOLEAN: Call = Call::new("fmi2GetBoolean", GETTABLE);
pub const GET_STRING: Call = Call::new("fmi2GetString", GETTABLE);
/// Which variables may be set in which of these states is [`settable_in`]'s business.
const SETTABLE: u16 = INSTANTIATED | INIT | READY | EVENT | CONTINUOUS;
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
pub const SET_REAL_INPUT_DERIVATIVES: Call =
    Call::of(CS, "fmi2SetRealInputDerivatives", INSTANTIATED | INIT | READY);
pub const GET_REAL_OUTPUT_DERIVATIVES: Call =
    Call::of(CS, "fmi2GetRealOutputDerivatives", READY | DISCARDED | TERMINATED | ERROR);
pub const DO_STEP: Call = Call::of(CS, "fmi2DoStep", READY);
/// Only in stepInProgress, which this FMU never enters.
pub const CANCEL_STEP: Call = Call::of(CS, "fmi2CancelStep", 0).because(NO_ASYNCHRONOUS_STEP);
pub(super) const NO_ASYNCHRONOUS_STEP: &str =
    "allowed in stepInProgress only, which this FMU never enters (fmi2DoStep never returns fmi2Pending)";
const STATUS: u16 = READY | DISCARDED | TERMINATED;
pub const GET_STATUS: Call = Call::of(CS, "fmi2GetStatus", STATUS);
pub const GET_REAL_STATUS: Call = Call::of(CS, "fmi2GetRealStatus", STATUS);
pub const GET_INTEGER_STATUS: Call = Call::of(CS, "fmi2GetIntegerStatus", STATUS);
pub const GET_BOOLEAN_STATUS: Call = Call::of(CS, "fmi2GetBooleanStatus", STATUS);
pub const GET_STRING_STATUS: Call = Call::of(CS, "fmi2GetStringStatus", STATUS);

const ME: Interface = Interface::ModelExchange;
/// Model Exchange alone (section 3.2.3, the table after the state diagram).
/// Where the continuous states and the event indicators can be read.
const READABLE: u16 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;

pub const ENTER_EVENT_MODE: Call = Call::of(ME, "fmi2EnterEventMode", EVENT | CONTINUOUS);
pub const NEW_DISCRETE_STATES: Call = Call::of(ME, "fmi2NewDiscreteStates", EVENT);
pub const ENTER_CONTINUOUS_TIME_MODE: Call = Call::of(ME, "fmi2EnterContinuousTimeMode", EVENT);
pub const COMPLETED_INTEGRATOR_STEP: Call = Call::of(ME, "fmi2CompletedIntegratorStep", CONTINUOUS);
pub const SET_TIME: Call = Call::of(ME, "fmi2SetTime", EVENT | CONTINUOUS);
pub const SET_CONTINUOUS_STATES: Call = Call::of(ME, "fmi2SetContinuousStates", CONTINUOUS);
pub const GET_EVENT_INDICATORS: Call = Call::of(ME, "fmi2GetEventIndicators", READABLE);
pub const GET_CONTINUOUS_STATES: Call = Call::of(ME, "fmi2GetContinuousStates", READABLE);
pub const GET_DERIVATIVES: Call =
    Call::of(ME, "fmi2GetDerivatives", EVENT | CONTINUOUS | TERMINATED | ERROR);
pub const GET_NOMINALS_OF_CONTINUOUS_STATES: Call = Call::of(
    ME,
    "fmi2GetNominalsOfContinuousStates",
    INSTANTIATED | EVENT | CONTINUOUS | TERMINATED | ERROR,
);
