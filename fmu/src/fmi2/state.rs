//! The FMI 2.0 state machines (FMI 2.0.5 section 4.2.4, "State Machine of Calling Sequence from
//! Master to Slave", and section 3.2.3 for Model Exchange) as state-table entries: the mask of
//! the states a function may be called in and the interfaces it serves, checked once, by the
//! guard, at the top of every function. The entries FMI 3.0 shares are the core's
//! (`core::state`); these are FMI 2.0's own.

use crate::core::state::*;

const CS: Interface = Interface::CoSimulation;
const ME: Interface = Interface::ModelExchange;

pub(super) const SET_REAL_INPUT_DERIVATIVES: Call = Call::of(CS, INSTANTIATED | INIT | READY);
/// Only in stepInProgress, which this FMU never enters.
pub(super) const CANCEL_STEP: Call = Call::of(CS, 0).because(
    "allowed in stepInProgress only, which this FMU never enters (fmi2DoStep never returns fmi2Pending)",
);
/// The status queries (section 4.2.3).
pub(super) const STATUS_QUERY: Call = Call::of(CS, READY | DISCARDED | TERMINATED);
/// Model Exchange alone (section 3.2.3, the table after the state diagram).
pub(super) const EVENT_OR_CONTINUOUS: Call = Call::of(ME, EVENT | CONTINUOUS);
pub(super) const GET_DERIVATIVES: Call = Call::of(ME, EVENT | CONTINUOUS | TERMINATED | ERROR);
pub(super) const GET_NOMINALS: Call =
    Call::of(ME, INSTANTIATED | EVENT | CONTINUOUS | TERMINATED | ERROR);
