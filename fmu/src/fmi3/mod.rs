//! FMI 3.0 Co-Simulation and Model Exchange (FMI 3.0.2 chapters 2, 4 and 3): the C functions,
//! beside the FMI 2.0 ones, on the same instance and the same model.
//!
//! Every FMI 3.0 function exists (section 2.3 lists them); the table of [`export`] declares each
//! once with its C signature, its state-table entry ([`state`]) and its body. The semantics of
//! values, steps, derivatives, Model Exchange (`fmi2::me`) and FMU states are the shared
//! instance's ([`crate::fmi2::Instance`]), so both versions of an FMU compute the same numbers;
//! this module adds what FMI 3.0 changes: the instantiation token, the `nValues` of the array
//! functions, the types (Float64, Int32 for integers, Int64 for enumerations, C `bool`), the
//! out-arguments of `fmi3DoStep` and `fmi3UpdateDiscreteStates`, the independent variable
//! `time` (value reference [`time_vr`]), the adjoint derivatives, the variable dependencies and
//! FMI 3.0's state tables. A function of a state this FMU never enters (Co-Simulation's Event
//! Mode, clocks, Configuration Mode, Scheduled Execution) or of the other interface than the
//! instance's is refused with its reason: `fmi3Error` (`fmi3Fatal` in the fatal state).
//! `fmi3InstantiateModelExchange` makes an instance of a model that offers Model Exchange
//! (`Capabilities::model_exchange`) and refuses any other.
//!
//! An FMI 3.0 instance is the shared instance tagged apart from an FMI 2.0 one
//! ([`instance_tag`]), so that a library exporting both refuses an instance of one version
//! passed to the other's functions. Every function with an instance runs in FMI 2.0's guard,
//! with FMI 3.0's tag and words for a refusal.
//!
//! The pointer rules are those of [`crate::fmi2`], with `fmi3Instance` for `fmi2Component`.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod c;
pub mod state;

mod functions;
mod imp;

pub use functions::*;

use crate::fmi2::fmu_state as states;
use crate::fmi2::state::Interface;
use crate::fmi2::Instance;
use crate::model::Model;
use crate::status::{Fail, FmiResult};
use c::*;
use state::{Call, State};

/// The tag of an FMI 3.0 instance of `M`: the FMI 2.0 instance tag with "FMI3" mixed into its
/// high half, so that neither version's check accepts the other's instances.
#[must_use]
pub const fn instance_tag<M: Model>() -> u64 {
    crate::fmi2::instance_tag::<M>() ^ 0x464d_4933_0000_0000 // "FMI3"
}

/// The value reference of `time`, the independent variable every FMI 3.0 model description
/// declares (section 2.4.7.4: exactly one variable is independent): the one after the
/// model's variables.
#[must_use]
pub fn time_vr<M: Model>() -> u32 {
    u32::try_from(M::variables().len()).unwrap_or(u32::MAX)
}

/// The instance behind `c`, if `c` is non-null, aligned and tagged as an FMI 3.0 instance of
/// `M`.
unsafe fn instance<'a, M: Model>(c: fmi3Instance) -> Option<&'a mut Instance<M>> {
    // SAFETY: see the module's pointer rules.
    unsafe { crate::fmi2::guard::instance(c, const { instance_tag::<M>() }) }
}

/// The state an FMI 3.0 instance is in, for tests; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live FMI 3.0 instance of this FMU.
pub unsafe fn instance_state<M: Model>(c: fmi3Instance) -> Option<State> {
    unsafe { instance::<M>(c) }.map(|inst| inst.sim.state)
}

/// Runs `body` on a checked FMI 3.0 instance in the one guard (`fmi2::guard::checked`).
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi3Instance,
    call: &'static Call,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    unsafe { crate::fmi2::guard::checked(c, const { instance_tag::<M>() }, call, refusal, body) }
}

/// [`guard`] with a cheap accept test (`fmi2::guard::checked_or`).
#[inline(always)]
unsafe fn guard_or<M: Model>(
    c: fmi3Instance,
    call: &'static Call,
    accept: impl FnOnce(&mut Instance<M>) -> bool,
    body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    let tag = const { instance_tag::<M>() };
    unsafe { crate::fmi2::guard::checked_or(c, tag, (call, refusal), accept, body) }
}

/// Why `call` is refused in `state` of an instance of `interface`.
fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
    if state == State::Fatal {
        return Fail::Fatal("not allowed in state fatal (only fmi3FreeInstance is)".into());
    }
    let why = call.absent.unwrap_or("not a function of this interface");
    if !call.serves(interface) {
        return Fail::Error(format!(
            "not offered to an instance of {}: {why}",
            state::instantiated_with(interface)
        ));
    }
    if call.allowed == 0 {
        return Fail::Error(format!("not offered: {why}"));
    }
    Fail::Error(format!(
        "not allowed in state {} (expected one of: {})",
        state::name(state),
        state::allowed_names(call)
    ))
}
