//! The functions of FMI 2.0 Model Exchange alone in its state machine (FMI 2.0.5 section 3.2.3,
//! the table after the state diagram). The functions both interfaces share have one mask each,
//! in [`super::state`], over the states of both.

use super::state::{Call, Interface, CONTINUOUS, ERROR, EVENT, INIT, INSTANTIATED, TERMINATED};

const ME: Interface = Interface::ModelExchange;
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
pub const GET_DERIVATIVES: Call = Call::of(
    ME,
    "fmi2GetDerivatives",
    EVENT | CONTINUOUS | TERMINATED | ERROR,
);
pub const GET_NOMINALS_OF_CONTINUOUS_STATES: Call = Call::of(
    ME,
    "fmi2GetNominalsOfContinuousStates",
    INSTANTIATED | EVENT | CONTINUOUS | TERMINATED | ERROR,
);
