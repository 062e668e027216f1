//! The FMI 3.0 state machines of Co-Simulation (FMI 3.0.2 section 4.3.1) and Model Exchange
//! (section 3.2, with the common states of section 2.3) as a table over the states this FMU
//! enters: each function has a bit mask of the states it may be called in and the interfaces
//! it serves, checked once, at the top of every function.
//!
//! The states are the core's, under FMI 3.0's names ([`Fmi3`]): ReadyToStep is Step Mode,
//! StepDiscarded the Step Mode after a discarded step that asked to terminate
//! (`terminateSimulation`); EventMode and ContinuousTimeMode are Model Exchange's. Co-Simulation's
//! Event Mode, Configuration and Reconfiguration Mode, Intermediate Update Mode and Clock
//! Activation Mode are never entered: the FMU has no events, no structural parameters, no
//! intermediate variables and no clocks (`hasEventMode="false"`, eventModeUsed must be
//! false), so the functions of those states have an empty mask (or do not serve
//! Co-Simulation) and a reason.

use super::Fmi3;
use crate::core::state::READY as STEP;
use crate::core::state::{Call, Interface, State};
use crate::core::state::{CONTINUOUS, DISCARDED, ERROR, EVENT, INIT, INSTANTIATED, TERMINATED};
use crate::core::Api;

/// The states an FMI 3.0 instance of `interface` can be in, for tests.
#[must_use]
pub fn states(interface: Interface) -> Vec<State> {
    Fmi3::STATES.iter().copied().filter(|s| s.belongs_to(interface)).collect()
}

const CS: Interface = Interface::CoSimulation;
const ME: Interface = Interface::ModelExchange;

/// Every state but fatal (the super state FMU State Setable, section 2.3.1): fatal allows
/// nothing but `fmi3FreeInstance` (section 2.2.3).
const ANY: u16 = INSTANTIATED | INIT | STEP | DISCARDED | EVENT | CONTINUOUS | TERMINATED | ERROR;
/// Getting values: after a discard, termination or an error for diagnosis only.
const GET: u16 = INIT | STEP | DISCARDED | EVENT | CONTINUOUS | TERMINATED | ERROR;
/// Which variables may be set in which of these states is `fmi2::state::settable_in`'s
/// business (Step Mode and Event Mode: inputs and tunable parameters; Continuous-Time Mode:
/// continuous inputs).
const SET: u16 = INSTANTIATED | INIT | STEP | EVENT | CONTINUOUS;
/// Where Model Exchange evaluates its equations for reading (sections 2.3.3, 2.3.5, 3.2.1 and
/// 2.3.10: Initialization Mode, Event Mode, Continuous-Time Mode, Terminated), and the error
/// state for diagnosis.
const EVALUATED: u16 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;

const NO_EVENT_MODE: &str =
    "the FMU has no Event Mode (hasEventMode=\"false\"; instantiate with eventModeUsed = false)";
const NO_CLOCKS: &str = "the FMU has no clocks";
const NO_STRUCTURAL: &str = "the FMU has no structural parameters (no Configuration Mode)";
const ME_ONLY: &str = "a function of Model Exchange only";
const CS_ONLY: &str = "a function of Co-Simulation only";
const NO_SE: &str = "this FMU does not offer Scheduled Execution";

pub const SET_DEBUG_LOGGING: Call = Call::new("fmi3SetDebugLogging", ANY);
pub const ENTER_INITIALIZATION_MODE: Call = Call::new("fmi3EnterInitializationMode", INSTANTIATED);
pub const EXIT_INITIALIZATION_MODE: Call = Call::new("fmi3ExitInitializationMode", INIT);
/// Model Exchange: from Continuous-Time Mode (section 3.2.1); Co-Simulation has no Event Mode.
pub const ENTER_EVENT_MODE: Call =
    Call::of(ME, "fmi3EnterEventMode", CONTINUOUS).because(NO_EVENT_MODE);
/// Not after an error, as for FMI 2.0: the way out of the error state is a reset, an FMU
/// state or freeing.
pub const TERMINATE: Call = Call::new("fmi3Terminate", STEP | DISCARDED | EVENT | CONTINUOUS);
pub const RESET: Call = Call::new("fmi3Reset", ANY).restoring();
pub const SET_FMU_STATE: Call = Call::new("fmi3SetFMUState", ANY).restoring();

/// Functions of one mask or reason: `[CONSTANT "name" ...] constructor(arguments)`.
macro_rules! calls {
    ($( [$($konst:ident $name:literal)*] $make:ident($arg:expr); )*) => {
        $( calls!(@group $make($arg) $($konst $name)*); )*
    };
    (@group $make:ident($arg:expr) $($konst:ident $name:literal)*) => {
        $( pub const $konst: Call = Call::$make($name, $arg); )*
    };
}

calls! {
    [GET_FLOAT32 "fmi3GetFloat32" GET_FLOAT64 "fmi3GetFloat64" GET_INT8 "fmi3GetInt8" GET_UINT8 "fmi3GetUInt8"
     GET_INT16 "fmi3GetInt16" GET_UINT16 "fmi3GetUInt16" GET_INT32 "fmi3GetInt32" GET_UINT32 "fmi3GetUInt32"
     GET_INT64 "fmi3GetInt64" GET_UINT64 "fmi3GetUInt64" GET_BOOLEAN "fmi3GetBoolean" GET_STRING "fmi3GetString"
     GET_BINARY "fmi3GetBinary"] new(GET);
    [SET_FLOAT32 "fmi3SetFloat32" SET_FLOAT64 "fmi3SetFloat64" SET_INT8 "fmi3SetInt8" SET_UINT8 "fmi3SetUInt8"
     SET_INT16 "fmi3SetInt16" SET_UINT16 "fmi3SetUInt16" SET_INT32 "fmi3SetInt32" SET_UINT32 "fmi3SetUInt32"
     SET_INT64 "fmi3SetInt64" SET_UINT64 "fmi3SetUInt64" SET_BOOLEAN "fmi3SetBoolean" SET_STRING "fmi3SetString"
     SET_BINARY "fmi3SetBinary"] new(SET);
    [GET_CLOCK "fmi3GetClock" SET_CLOCK "fmi3SetClock" GET_INTERVAL_DECIMAL "fmi3GetIntervalDecimal"
     GET_INTERVAL_FRACTION "fmi3GetIntervalFraction" GET_SHIFT_DECIMAL "fmi3GetShiftDecimal"
     GET_SHIFT_FRACTION "fmi3GetShiftFraction" SET_INTERVAL_DECIMAL "fmi3SetIntervalDecimal"
     SET_INTERVAL_FRACTION "fmi3SetIntervalFraction" SET_SHIFT_DECIMAL "fmi3SetShiftDecimal"
     SET_SHIFT_FRACTION "fmi3SetShiftFraction"] absent(NO_CLOCKS);
    [GET_NUMBER_OF_VARIABLE_DEPENDENCIES "fmi3GetNumberOfVariableDependencies"
     GET_VARIABLE_DEPENDENCIES "fmi3GetVariableDependencies" GET_FMU_STATE "fmi3GetFMUState"
     FREE_FMU_STATE "fmi3FreeFMUState"
     SERIALIZED_FMU_STATE_SIZE "fmi3SerializedFMUStateSize" SERIALIZE_FMU_STATE "fmi3SerializeFMUState"
     DESERIALIZE_FMU_STATE "fmi3DeserializeFMUState"] new(ANY);
    [GET_DIRECTIONAL_DERIVATIVE "fmi3GetDirectionalDerivative" GET_ADJOINT_DERIVATIVE "fmi3GetAdjointDerivative"] new(GET);
    [ENTER_CONFIGURATION_MODE "fmi3EnterConfigurationMode" EXIT_CONFIGURATION_MODE "fmi3ExitConfigurationMode"] absent(NO_STRUCTURAL);
}

pub const EVALUATE_DISCRETE_STATES: Call =
    Call::absent("fmi3EvaluateDiscreteStates", NO_EVENT_MODE);
pub const UPDATE_DISCRETE_STATES: Call =
    Call::of(ME, "fmi3UpdateDiscreteStates", EVENT).because(NO_EVENT_MODE);

impl Call {
    /// A function of Model Exchange only.
    const fn me_only(name: &'static str, allowed: u16) -> Self {
        Self::of(ME, name, allowed).because(ME_ONLY)
    }
}

calls! {
    [ENTER_CONTINUOUS_TIME_MODE "fmi3EnterContinuousTimeMode"] me_only(EVENT);
    [COMPLETED_INTEGRATOR_STEP "fmi3CompletedIntegratorStep" SET_TIME "fmi3SetTime"
     SET_CONTINUOUS_STATES "fmi3SetContinuousStates"] me_only(CONTINUOUS);
    [GET_CONTINUOUS_STATE_DERIVATIVES "fmi3GetContinuousStateDerivatives"
     GET_EVENT_INDICATORS "fmi3GetEventIndicators" GET_CONTINUOUS_STATES "fmi3GetContinuousStates"
     GET_NOMINALS_OF_CONTINUOUS_STATES "fmi3GetNominalsOfContinuousStates"] me_only(EVALUATED);
    // Sections 2.3.2 (Instantiated) and 2.3.5 (Event Mode) only.
    [GET_NUMBER_OF_EVENT_INDICATORS "fmi3GetNumberOfEventIndicators"
     GET_NUMBER_OF_CONTINUOUS_STATES "fmi3GetNumberOfContinuousStates"] me_only(INSTANTIATED | EVENT);
}

/// Step Mode follows `fmi3ExitInitializationMode` directly (section 4.3.1 without Event
/// Mode), so there is no Event Mode to leave.
pub const ENTER_STEP_MODE: Call = Call::absent("fmi3EnterStepMode", NO_EVENT_MODE);
pub const GET_OUTPUT_DERIVATIVES: Call =
    Call::of(CS, "fmi3GetOutputDerivatives", STEP | DISCARDED | TERMINATED | ERROR)
        .because(CS_ONLY);
pub const DO_STEP: Call = Call::of(CS, "fmi3DoStep", STEP).because(CS_ONLY);

pub const ACTIVATE_MODEL_PARTITION: Call = Call::absent("fmi3ActivateModelPartition", NO_SE);
