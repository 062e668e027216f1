//! The FMI 3.0 Co-Simulation state machine (FMI 3.0.2 section 4.3.1, "State Machine for
//! Co-Simulation") as a table over the states this FMU enters: each function has a bit mask
//! of the states it may be called in, checked once, at the top of every function.
//!
//! The states are those of [`crate::fmi2::state::State`], which the shared instance keeps,
//! under FMI 3.0's names: stepComplete is Step Mode, stepFailed is the Step Mode after a
//! discarded step that asked to terminate (`terminateSimulation`). Event Mode, Configuration
//! and Reconfiguration Mode, Intermediate Update Mode, Clock Activation Mode and every Model
//! Exchange state are never entered: the FMU has no events, no structural parameters, no
//! intermediate variables and no clocks (`hasEventMode="false"`, eventModeUsed must be
//! false), so the functions of those states have an empty mask and a reason.

pub use crate::fmi2::state::State;

/// The state's name as FMI 3.0 writes it.
#[must_use]
pub const fn name(state: State) -> &'static str {
    match state {
        State::Instantiated => "Instantiated",
        State::InitializationMode => "Initialization Mode",
        State::StepComplete => "Step Mode",
        State::StepFailed => "Step Mode after a discarded step (terminateSimulation)",
        State::Terminated => "Terminated",
        State::Error => "error",
        State::Fatal => "fatal",
        // Never entered by an FMI 3.0 instance (no asynchronous steps; FMI 3.0 Model Exchange
        // is not offered, so FMI 2.0's Model Exchange states neither).
        State::StepInProgress
        | State::StepCanceled
        | State::EventMode
        | State::ContinuousTimeMode => "(none)",
    }
}

const ALL: [State; 7] = [
    State::Instantiated,
    State::InitializationMode,
    State::StepComplete,
    State::StepFailed,
    State::Terminated,
    State::Error,
    State::Fatal,
];

/// The states an FMI 3.0 instance can be in, for tests.
#[must_use]
pub const fn states() -> [State; 7] {
    ALL
}

const INSTANTIATED: u16 = State::Instantiated.bit();
const INIT: u16 = State::InitializationMode.bit();
const STEP: u16 = State::StepComplete.bit();
const DISCARDED: u16 = State::StepFailed.bit();
const TERMINATED: u16 = State::Terminated.bit();
const ERROR: u16 = State::Error.bit();

/// One FMI 3.0 function: its name, the states it may be called in, and, for a function of a
/// state this FMU never enters, why (then `allowed` is empty).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Call {
    pub name: &'static str,
    pub allowed: u16,
    pub absent: Option<&'static str>,
}

impl Call {
    const fn new(name: &'static str, allowed: u16) -> Self {
        Self {
            name,
            allowed,
            absent: None,
        }
    }

    const fn absent(name: &'static str, why: &'static str) -> Self {
        Self {
            name,
            allowed: 0,
            absent: Some(why),
        }
    }

    #[must_use]
    pub const fn allows(&self, state: State) -> bool {
        self.allowed & state.bit() != 0
    }

    /// The names of the states this call is allowed in, for messages.
    #[must_use]
    pub fn allowed_names(&self) -> String {
        let names: Vec<&str> = ALL
            .iter()
            .filter(|s| self.allows(**s))
            .map(|s| name(*s))
            .collect();
        names.join(", ")
    }
}

/// Every state but fatal: fatal allows nothing but `fmi3FreeInstance` (section 2.2.3).
const ANY: u16 = INSTANTIATED | INIT | STEP | DISCARDED | TERMINATED | ERROR;
/// Getting values: after a discard, termination or an error for diagnosis only.
const GET: u16 = INIT | STEP | DISCARDED | TERMINATED | ERROR;
/// Which variables may be set in which of these states is `fmi2::state::settable_in`'s
/// business (Step Mode: inputs and tunable parameters).
const SET: u16 = INSTANTIATED | INIT | STEP;

const NO_EVENT_MODE: &str =
    "the FMU has no Event Mode (hasEventMode=\"false\"; instantiate with eventModeUsed = false)";
const NO_CLOCKS: &str = "the FMU has no clocks";
const NO_STRUCTURAL: &str = "the FMU has no structural parameters (no Configuration Mode)";
const NO_ME: &str = "this FMI 3.0 FMU offers Co-Simulation only, not Model Exchange";
const NO_SE: &str = "this FMU does not offer Scheduled Execution";

pub const SET_DEBUG_LOGGING: Call = Call::new("fmi3SetDebugLogging", ANY);
pub const ENTER_INITIALIZATION_MODE: Call = Call::new("fmi3EnterInitializationMode", INSTANTIATED);
pub const EXIT_INITIALIZATION_MODE: Call = Call::new("fmi3ExitInitializationMode", INIT);
pub const ENTER_EVENT_MODE: Call = Call::absent("fmi3EnterEventMode", NO_EVENT_MODE);
/// Not after an error, as for FMI 2.0: the way out of the error state is a reset, an FMU
/// state or freeing.
pub const TERMINATE: Call = Call::new("fmi3Terminate", STEP | DISCARDED);
pub const RESET: Call = Call::new("fmi3Reset", ANY);

pub const GET_FLOAT32: Call = Call::new("fmi3GetFloat32", GET);
pub const GET_FLOAT64: Call = Call::new("fmi3GetFloat64", GET);
pub const GET_INT8: Call = Call::new("fmi3GetInt8", GET);
pub const GET_UINT8: Call = Call::new("fmi3GetUInt8", GET);
pub const GET_INT16: Call = Call::new("fmi3GetInt16", GET);
pub const GET_UINT16: Call = Call::new("fmi3GetUInt16", GET);
pub const GET_INT32: Call = Call::new("fmi3GetInt32", GET);
pub const GET_UINT32: Call = Call::new("fmi3GetUInt32", GET);
pub const GET_INT64: Call = Call::new("fmi3GetInt64", GET);
pub const GET_UINT64: Call = Call::new("fmi3GetUInt64", GET);
pub const GET_BOOLEAN: Call = Call::new("fmi3GetBoolean", GET);
pub const GET_STRING: Call = Call::new("fmi3GetString", GET);
pub const GET_BINARY: Call = Call::new("fmi3GetBinary", GET);
pub const GET_CLOCK: Call = Call::absent("fmi3GetClock", NO_CLOCKS);

pub const SET_FLOAT32: Call = Call::new("fmi3SetFloat32", SET);
pub const SET_FLOAT64: Call = Call::new("fmi3SetFloat64", SET);
pub const SET_INT8: Call = Call::new("fmi3SetInt8", SET);
pub const SET_UINT8: Call = Call::new("fmi3SetUInt8", SET);
pub const SET_INT16: Call = Call::new("fmi3SetInt16", SET);
pub const SET_UINT16: Call = Call::new("fmi3SetUInt16", SET);
pub const SET_INT32: Call = Call::new("fmi3SetInt32", SET);
pub const SET_UINT32: Call = Call::new("fmi3SetUInt32", SET);
pub const SET_INT64: Call = Call::new("fmi3SetInt64", SET);
pub const SET_UINT64: Call = Call::new("fmi3SetUInt64", SET);
pub const SET_BOOLEAN: Call = Call::new("fmi3SetBoolean", SET);
pub const SET_STRING: Call = Call::new("fmi3SetString", SET);
pub const SET_BINARY: Call = Call::new("fmi3SetBinary", SET);
pub const SET_CLOCK: Call = Call::absent("fmi3SetClock", NO_CLOCKS);

pub const GET_NUMBER_OF_VARIABLE_DEPENDENCIES: Call =
    Call::new("fmi3GetNumberOfVariableDependencies", ANY);
pub const GET_VARIABLE_DEPENDENCIES: Call = Call::new("fmi3GetVariableDependencies", ANY);

pub const GET_FMU_STATE: Call = Call::new("fmi3GetFMUState", ANY);
pub const SET_FMU_STATE: Call = Call::new("fmi3SetFMUState", ANY);
pub const FREE_FMU_STATE: Call = Call::new("fmi3FreeFMUState", ANY);
pub const SERIALIZED_FMU_STATE_SIZE: Call = Call::new("fmi3SerializedFMUStateSize", ANY);
pub const SERIALIZE_FMU_STATE: Call = Call::new("fmi3SerializeFMUState", ANY);
pub const DESERIALIZE_FMU_STATE: Call = Call::new("fmi3DeserializeFMUState", ANY);

pub const GET_DIRECTIONAL_DERIVATIVE: Call = Call::new("fmi3GetDirectionalDerivative", GET);
pub const GET_ADJOINT_DERIVATIVE: Call = Call::new("fmi3GetAdjointDerivative", GET);

pub const ENTER_CONFIGURATION_MODE: Call =
    Call::absent("fmi3EnterConfigurationMode", NO_STRUCTURAL);
pub const EXIT_CONFIGURATION_MODE: Call = Call::absent("fmi3ExitConfigurationMode", NO_STRUCTURAL);

pub const GET_INTERVAL_DECIMAL: Call = Call::absent("fmi3GetIntervalDecimal", NO_CLOCKS);
pub const GET_INTERVAL_FRACTION: Call = Call::absent("fmi3GetIntervalFraction", NO_CLOCKS);
pub const GET_SHIFT_DECIMAL: Call = Call::absent("fmi3GetShiftDecimal", NO_CLOCKS);
pub const GET_SHIFT_FRACTION: Call = Call::absent("fmi3GetShiftFraction", NO_CLOCKS);
pub const SET_INTERVAL_DECIMAL: Call = Call::absent("fmi3SetIntervalDecimal", NO_CLOCKS);
pub const SET_INTERVAL_FRACTION: Call = Call::absent("fmi3SetIntervalFraction", NO_CLOCKS);
pub const SET_SHIFT_DECIMAL: Call = Call::absent("fmi3SetShiftDecimal", NO_CLOCKS);
pub const SET_SHIFT_FRACTION: Call = Call::absent("fmi3SetShiftFraction", NO_CLOCKS);
pub const EVALUATE_DISCRETE_STATES: Call =
    Call::absent("fmi3EvaluateDiscreteStates", NO_EVENT_MODE);
pub const UPDATE_DISCRETE_STATES: Call = Call::absent("fmi3UpdateDiscreteStates", NO_EVENT_MODE);

pub const ENTER_CONTINUOUS_TIME_MODE: Call = Call::absent("fmi3EnterContinuousTimeMode", NO_ME);
pub const COMPLETED_INTEGRATOR_STEP: Call = Call::absent("fmi3CompletedIntegratorStep", NO_ME);
pub const SET_TIME: Call = Call::absent("fmi3SetTime", NO_ME);
pub const SET_CONTINUOUS_STATES: Call = Call::absent("fmi3SetContinuousStates", NO_ME);
pub const GET_CONTINUOUS_STATE_DERIVATIVES: Call =
    Call::absent("fmi3GetContinuousStateDerivatives", NO_ME);
pub const GET_EVENT_INDICATORS: Call = Call::absent("fmi3GetEventIndicators", NO_ME);
pub const GET_CONTINUOUS_STATES: Call = Call::absent("fmi3GetContinuousStates", NO_ME);
pub const GET_NOMINALS_OF_CONTINUOUS_STATES: Call =
    Call::absent("fmi3GetNominalsOfContinuousStates", NO_ME);
pub const GET_NUMBER_OF_EVENT_INDICATORS: Call =
    Call::absent("fmi3GetNumberOfEventIndicators", NO_ME);
pub const GET_NUMBER_OF_CONTINUOUS_STATES: Call =
    Call::absent("fmi3GetNumberOfContinuousStates", NO_ME);

/// Step Mode follows `fmi3ExitInitializationMode` directly (section 4.3.1 without Event
/// Mode), so there is no Event Mode to leave.
pub const ENTER_STEP_MODE: Call = Call::absent("fmi3EnterStepMode", NO_EVENT_MODE);
pub const GET_OUTPUT_DERIVATIVES: Call = Call::new(
    "fmi3GetOutputDerivatives",
    STEP | DISCARDED | TERMINATED | ERROR,
);
pub const DO_STEP: Call = Call::new("fmi3DoStep", STEP);

pub const ACTIVATE_MODEL_PARTITION: Call = Call::absent("fmi3ActivateModelPartition", NO_SE);
