//! The FMI 3.0 state machines of Co-Simulation (FMI 3.0.2 section 4.3.1) and Model Exchange
//! (section 3.2, with the common states of section 2.3) as state-table entries over the states
//! this FMU enters: the mask of the states a function may be called in and the interfaces it
//! serves, checked once, by the guard. The entries FMI 2.0 shares are the core's
//! (`core::state`); these are FMI 3.0's own.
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
use crate::core::state::*;
use crate::core::Api;

/// The states an FMI 3.0 instance of `interface` can be in, for tests.
#[must_use]
pub fn states(interface: Interface) -> Vec<State> {
    Fmi3::WORDS.states.iter().map(|s| s.0).filter(|s| s.belongs_to(interface)).collect()
}

const ME: Interface = Interface::ModelExchange;
const NO_EVENT_MODE: &str =
    "the FMU has no Event Mode (hasEventMode=\"false\"; instantiate with eventModeUsed = false)";

pub(super) const CLOCKS: Call = Call::absent("the FMU has no clocks");
pub(super) const CONFIGURATION: Call =
    Call::absent("the FMU has no structural parameters (no Configuration Mode)");
/// `fmi3EvaluateDiscreteStates`, and `fmi3EnterStepMode`: Step Mode follows
/// `fmi3ExitInitializationMode` directly (section 4.3.1 without Event Mode), so there is no
/// Event Mode to leave.
pub(super) const EVENTS: Call = Call::absent(NO_EVENT_MODE);
pub(super) const SCHEDULED: Call = Call::absent("this FMU does not offer Scheduled Execution");
/// Model Exchange: `fmi3EnterEventMode` from Continuous-Time Mode (section 3.2.1),
/// `fmi3UpdateDiscreteStates` in Event Mode; Co-Simulation has no Event Mode.
pub(super) const ENTER_EVENT_MODE: Call = Call::of(ME, CONTINUOUS).because(NO_EVENT_MODE);
pub(super) const UPDATE_DISCRETE_STATES: Call = Call::of(ME, EVENT).because(NO_EVENT_MODE);
/// Sections 2.3.2 (Instantiated) and 2.3.5 (Event Mode) only.
pub(super) const ME_NUMBERS: Call =
    Call::of(ME, INSTANTIATED | EVENT).because("a function of Model Exchange only");
