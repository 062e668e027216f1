//! The invariants checked after every call (see the module documentation of the harness): a
//! panic here is a finding.

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use super::version::Version;
use super::Slot;
use fmu::c::*;
use fmu::state::State;
use fmu::LOG_CATEGORIES;
use fmu_host::Record;
use std::time::Duration;

pub(super) fn status_ok(s: fmi2Status) -> bool {
    s == fmi2Status_fmi2OK || s == fmi2Status_fmi2Warning
}

/// Bit patterns, so that NaN compares equal to itself.
pub(super) fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// What one call of slot `s` (`None`: an empty slot, so a NULL instance) did: its status, the
/// state before it, the CPU and wall-clock time it took.
pub(super) struct Call<'a> {
    pub s: usize,
    pub name: &'a str,
    /// An `fmi2Status` or an `fmi3Status`: the same numbers (FMI 3.0 has no `Pending`).
    pub status: fmi2Status,
    pub before: Option<State>,
    pub cpu: Duration,
    pub elapsed: Duration,
}

/// The checks of one call of version `V`.
pub(super) fn check<V: Version>(
    call: &Call,
    limit: Option<Duration>,
    slot: Option<&mut Slot<V::Instance>>,
) {
    let Call {
        s,
        name,
        status,
        before,
        cpu,
        elapsed,
    } = *call;
    if let Some(limit) = limit {
        assert!(cpu <= limit, "{name} took {cpu:?} of CPU (limit {limit:?})");
    }
    assert!(status <= fmi2Status_fmi2Fatal, "{name}: status {status}");
    let Some(slot) = slot else {
        assert_eq!(status, fmi2Status_fmi2Error, "{name} with a NULL instance");
        return;
    };
    let before = before.unwrap_or(State::Fatal);
    let after = V::state(&slot.instance).expect("a live instance");
    if before == State::Fatal {
        assert_eq!(status, fmi2Status_fmi2Fatal, "{name} in fatal");
    }
    match status {
        fmi2Status_fmi2Error => assert!(
            matches!(after, State::Error | State::Fatal),
            "{name}: fmi2Error left state {after:?}"
        ),
        fmi2Status_fmi2Fatal => assert_eq!(after, State::Fatal, "{name}: fmi2Fatal"),
        _ => {
            if before == State::Error && name != V::NAMES.reset && name != V::NAMES.set {
                assert_eq!(after, State::Error, "{name} left the error state");
            }
        }
    }
    if V::FMI3 && !matches!(before, State::Error | State::Fatal) {
        match transition(name, slot.model_exchange, before) {
            Some(Expect::Refused) => assert_eq!(
                status, fmi2Status_fmi2Error,
                "{name} in {before:?} (Model Exchange: {})",
                slot.model_exchange
            ),
            Some(Expect::Allowed(Some(to))) if status_ok(status) => assert_eq!(
                after, to,
                "{name} from {before:?} (Model Exchange: {})",
                slot.model_exchange
            ),
            _ => {}
        }
    }
    let records = V::take_records(&slot.instance);
    let reset = name == V::NAMES.reset && status_ok(status);
    if reset {
        // Messages after the reset follow the settings of fmi2Instantiate again.
        slot.logging_off &= !slot.initial_logging_on;
    }
    if super::trace() {
        eprintln!(
            "[{s}] {name} -> {status} ({before:?} -> {after:?}) in {elapsed:?} (CPU {cpu:?}) {records:?}"
        );
    }
    check_records(slot, V::logged_name(&slot.name), name, status, &records);
    if reset {
        assert_eq!(after, State::Instantiated, "{name}");
        slot.logging_off = !slot.initial_logging_on;
    }
}

/// The checks on what one call logged.
fn check_records<I>(
    slot: &Slot<I>,
    logged_name: &str,
    name: &str,
    status: fmi2Status,
    records: &[Record],
) {
    if !slot.logger {
        assert!(records.is_empty(), "{name}: logged without a logger");
        return;
    }
    for r in records {
        assert_eq!(
            r.instance, logged_name,
            "{name}: logger got another instance name"
        );
        assert!(
            LOG_CATEGORIES.iter().any(|(c, _)| *c == r.category),
            "{name}: undeclared category {}",
            r.category
        );
        assert!(!r.message.is_empty(), "{name}: empty message");
        if slot.logging_off {
            assert!(
                r.status == fmi2Status_fmi2Error || r.status == fmi2Status_fmi2Fatal,
                "{name}: debug message with logging off: {r:?}"
            );
        }
    }
    if status == fmi2Status_fmi2Error || status == fmi2Status_fmi2Fatal {
        let prefix = format!("{name}: ");
        assert!(
            records.iter().any(|r| r.status == status
                && r.message.starts_with(&prefix)
                && r.message.len() > prefix.len()),
            "{name} answered {status} without a message naming it: {records:?}"
        );
    }
}

/// What a call may do from a state: be refused (`fmi3Error`), or be called, and if OK leave a
/// given state (`None`: a state another check judges).
#[derive(Debug)]
pub(super) enum Expect {
    Refused,
    Allowed(Option<State>),
}

/// What `name` may do from `before` (out of error and fatal, which the oracle's other checks
/// cover) by FMI 3.0.2's state machines: Co-Simulation without Event Mode (section 4.3.1),
/// Model Exchange (section 3.2, with the common states of section 2.3); `None` for a function
/// not in the table.
pub(super) fn transition(name: &str, model_exchange: bool, before: State) -> Option<Expect> {
    use State::*;
    let me = model_exchange;
    let to = |allowed: bool, after: Option<State>| {
        Some(if allowed {
            Expect::Allowed(after)
        } else {
            Expect::Refused
        })
    };
    let stay = Some(before);
    match name {
        "fmi3EnterInitializationMode" => to(before == Instantiated, Some(InitializationMode)),
        "fmi3ExitInitializationMode" => to(
            before == InitializationMode,
            Some(if me { EventMode } else { ReadyToStep }),
        ),
        "fmi3EnterEventMode" => to(me && before == ContinuousTimeMode, Some(EventMode)),
        "fmi3UpdateDiscreteStates" => to(me && before == EventMode, stay),
        "fmi3EnterContinuousTimeMode" => to(me && before == EventMode, Some(ContinuousTimeMode)),
        "fmi3CompletedIntegratorStep" | "fmi3SetTime" | "fmi3SetContinuousStates" => {
            to(me && before == ContinuousTimeMode, stay)
        }
        "fmi3GetContinuousStateDerivatives"
        | "fmi3GetEventIndicators"
        | "fmi3GetContinuousStates"
        | "fmi3GetNominalsOfContinuousStates" => to(
            me && matches!(
                before,
                InitializationMode | EventMode | ContinuousTimeMode | Terminated
            ),
            stay,
        ),
        "fmi3GetNumberOfEventIndicators" | "fmi3GetNumberOfContinuousStates" => {
            to(me && matches!(before, Instantiated | EventMode), stay)
        }
        "fmi3Terminate" => to(
            if me {
                matches!(before, EventMode | ContinuousTimeMode)
            } else {
                matches!(before, ReadyToStep | StepDiscarded)
            },
            Some(Terminated),
        ),
        // The step's outcome is checked by the step's operation.
        "fmi3DoStep" => to(!me && before == ReadyToStep, None),
        "fmi3GetOutputDerivatives" => to(
            !me && matches!(before, ReadyToStep | StepDiscarded | Terminated),
            stay,
        ),
        "fmi3EnterStepMode"
        | "fmi3EvaluateDiscreteStates"
        | "fmi3EnterConfigurationMode"
        | "fmi3ExitConfigurationMode" => to(false, None),
        _ => None,
    }
}
