//! The states of an instance, the interfaces, and what a state-table entry says about a
//! function: the mask of the states it may be called in and the interfaces it serves. The
//! entries both versions share are here, each version's own in its adapter (`fmi2::state`,
//! `fmi3::state`), and its names of the states in its [`Api::WORDS`](super::Api::WORDS).

use crate::description::effective_initial;
use crate::var::{Causality, Initial, Variability, Variable};
use serde::{Deserialize, Serialize};

/// The states an instance can be in, named by what they mean (FMI 2.0.5 sections 4.2.4 and
/// 3.2.3; FMI 3.0.2 sections 4.3.1, 3.2 and 2.3). The start (no instance yet) is not here, nor
/// what this FMU never enters: a step in progress or canceled (`fmi2DoStep` never returns
/// `fmi2Pending`), Co-Simulation's Event Mode, Configuration Mode and clocks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Co-Simulation, between steps: FMI 2.0's stepComplete, FMI 3.0's Step Mode.
    ReadyToStep,
    /// Co-Simulation, after a discarded step: FMI 2.0's stepFailed, FMI 3.0's Step Mode with
    /// `terminateSimulation`.
    StepDiscarded,
    /// Model Exchange: after initialization and `EnterEventMode`.
    EventMode,
    /// Model Exchange: after `EnterContinuousTimeMode`, while a solver integrates.
    ContinuousTimeMode,
    Terminated,
    /// After any function returned an error: only reset, free, restoring an FMU state and
    /// getting values for diagnosis remain.
    Error,
    /// After any function returned fatal: only `FreeInstance` remains.
    Fatal,
}

impl State {
    /// This state's bit in a [`Call`] mask.
    #[must_use]
    pub const fn bit(self) -> u16 {
        1 << self as u16
    }

    /// Whether an instance of `interface` can be in this state.
    #[must_use]
    pub const fn belongs_to(self, interface: Interface) -> bool {
        match self {
            Self::ReadyToStep | Self::StepDiscarded => matches!(interface, Interface::CoSimulation),
            Self::EventMode | Self::ContinuousTimeMode => {
                matches!(interface, Interface::ModelExchange)
            }
            _ => true,
        }
    }
}

/// The interface an instance was made for.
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
}

pub(crate) const INSTANTIATED: u16 = State::Instantiated.bit();
pub(crate) const INIT: u16 = State::InitializationMode.bit();
pub(crate) const READY: u16 = State::ReadyToStep.bit();
pub(crate) const DISCARDED: u16 = State::StepDiscarded.bit();
pub(crate) const TERMINATED: u16 = State::Terminated.bit();
pub(crate) const ERROR: u16 = State::Error.bit();
pub(crate) const EVENT: u16 = State::EventMode.bit();
pub(crate) const CONTINUOUS: u16 = State::ContinuousTimeMode.bit();

/// A function's state-table entry: its name (for messages), the states it may be called in,
/// the interfaces it belongs to ([`Interface::bit`]) and, for a function of what the FMU does
/// not offer, why (FMI 3.0's functions of clocks, Event Mode of Co-Simulation and the like).
/// The rules that functions share are entries without a name, which `Call::named` names.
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
    pub(crate) const fn new(allowed: u16) -> Self {
        Self { name: "", allowed, interfaces: BOTH, absent: None, restores: false }
    }

    /// The entry of the function `name`, with these rules.
    pub(crate) const fn named(self, name: &'static str) -> Self {
        Self { name, ..self }
    }

    /// A function of one interface only.
    pub(crate) const fn of(interface: Interface, allowed: u16) -> Self {
        Self { interfaces: interface.bit(), ..Self::new(allowed) }
    }

    /// A function of nothing the FMU offers: allowed nowhere, refused with `why`.
    pub(crate) const fn absent(why: &'static str) -> Self {
        Self::new(0).because(why)
    }

    /// This function, refused with `why` where its interfaces do not serve.
    pub(crate) const fn because(self, why: &'static str) -> Self {
        Self { absent: Some(why), ..self }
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
}

// The entries both versions share (FMI 2.0.5 sections 4.2.4 and 3.2.3, FMI 3.0.2 sections
// 4.3.1, 3.2 and 2.3), named by their rules; each adapter's `state` has the rest.

/// Every state but fatal (FMI 3.0's super state FMU State Setable, section 2.3.1): fatal allows
/// nothing but `FreeInstance` (FMI 2.0.5 section 2.1.3).
const ANY: u16 = INSTANTIATED | INIT | READY | DISCARDED | EVENT | CONTINUOUS | TERMINATED | ERROR;
/// Where Model Exchange evaluates its equations for reading (FMI 3.0.2 sections 2.3.3, 2.3.5,
/// 3.2.1 and 2.3.10; FMI 2.0.5 section 3.2.3), and the error state for diagnosis.
const EVALUATED: u16 = INIT | EVENT | CONTINUOUS | TERMINATED | ERROR;
const CS: Interface = Interface::CoSimulation;
const ME: Interface = Interface::ModelExchange;
const CS_ONLY: &str = "a function of Co-Simulation only";
const ME_ONLY: &str = "a function of Model Exchange only";

pub(crate) const ANYWHERE: Call = Call::new(ANY);
/// The functions that replace the instance's data (`Reset`, `SetFMUstate`).
pub(crate) const RESTORING: Call = Call { restores: true, ..Call::new(ANY) };
pub(crate) const INSTANTIATED_ONLY: Call = Call::new(INSTANTIATED);
pub(crate) const INITIALIZING: Call = Call::new(INIT);
/// Not after an error (FMI 2.0.5 section 4.2.4: stepComplete and stepFailed only): the way out
/// of the error state is a reset, an FMU state or freeing.
pub(crate) const TERMINATING: Call = Call::new(READY | DISCARDED | EVENT | CONTINUOUS);
/// After a discard, termination or an error for diagnosis only (section 4.2.4).
pub(crate) const GETTING: Call = Call::new(EVALUATED | READY | DISCARDED);
/// Which variables may be set in which of these states is [`settable_in`]'s business.
pub(crate) const SETTING: Call = Call::new(INSTANTIATED | INIT | READY | EVENT | CONTINUOUS);
pub(crate) const STEPPING: Call = Call::of(CS, READY).because(CS_ONLY);
pub(crate) const OUTPUT_DERIVATIVES: Call =
    Call::of(CS, READY | DISCARDED | TERMINATED | ERROR).because(CS_ONLY);
pub(crate) const ME_EVENT: Call = Call::of(ME, EVENT).because(ME_ONLY);
pub(crate) const ME_CONTINUOUS: Call = Call::of(ME, CONTINUOUS).because(ME_ONLY);
pub(crate) const ME_EVALUATED: Call = Call::of(ME, EVALUATED).because(ME_ONLY);

/// The states in which a `Set` function may set `v`, or why it never may.
///
/// FMI 2.0.5 section 4.2.4, notes to the table ("settable in state"):
/// - instantiated: variability ≠ constant with initial exact or approx, or causality input;
/// - initializationMode: variability ≠ constant with initial exact, or causality input;
/// - stepComplete (Step Mode): causality input, or causality parameter with variability tunable;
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
        let continuous = if v.variability == Variability::Continuous { CONTINUOUS } else { 0 };
        return Ok(INSTANTIATED | INIT | READY | EVENT | continuous);
    }
    let mut mask = match effective_initial(v) {
        Some(Initial::Exact) => INSTANTIATED | INIT,
        Some(Initial::Approx) => INSTANTIATED,
        Some(Initial::Calculated) | None => return Err("initial calculated".into()),
    };
    if v.causality == Causality::Parameter && v.variability == Variability::Tunable {
        mask |= READY | EVENT;
    }
    Ok(mask)
}
