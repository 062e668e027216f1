//! FMI 2.0 co-simulation and Model Exchange (FMI 2.0.5 chapters 2, 4 and 3): the C functions and
//! the instance behind them.
//!
//! Every C function is a plain generic function of the inline module `functions`
//! (`fmu::fmi2::fmi2DoStep::<M>`, with exactly the C signature of `fmi2Functions.h`, which Rust
//! tests call directly), each a call into the core; `#[fmu_macros::exports]` on the module
//! writes the forwards [`export_fmu!`](crate::export_fmu) exports under their names for one
//! model.
//!
//! The adapter on the core ([`crate::core`]): `c` (the C types), [`state`] (the state table
//! of sections 4.2.4 and 3.2.3), the C functions, the status queries of section 4.2.3, and
//! [`Fmi2`], FMI 2.0's words for the core.
//!
//! A panic (a bug of the layer or the model) is reported as `fmi2Error`: it concerns this
//! instance only (there is no shared state), and every way out of the error state (`fmi2Reset`,
//! `fmi2SetFMUstate`, `fmi2FreeInstance`) replaces all of the instance's data. A panic while
//! resetting or restoring is `fmi2Fatal`. (No panic hook is installed: that would change
//! process-wide state.)
//!
//! Pointer rules for every function (FMI 2.0.5 section 2.1): `c` is a pointer this FMU's
//! `fmi2Instantiate` returned and that was not freed; an array argument with a length `n`
//! points to `n` valid elements, may be NULL when `n == 0`, and is refused when NULL with
//! `n > 0`; strings are NUL-terminated; the FMU keeps no pointer the host passed beyond the call
//! (it copies the instance name), except `componentEnvironment` and the logger, which the host
//! guarantees for the instance's lifetime.
// The C names stay; the pointer rules above are every function's `# Safety` section.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod c;
pub mod state;

pub use functions::*;

use crate::core::ptr::out;
use crate::core::state::{Call, State};
use crate::core::{guard, Api, Words};
use crate::model::Model;
use crate::status::{error, Fail, FmiResult, Res};
use c::*;

/// FMI 2.0, for the core.
pub enum Fmi2 {}

/// An instance made by `fmi2Instantiate`.
pub type Instance<M> = crate::core::Instance<M, Fmi2>;

impl Api for Fmi2 {
    const TAG: u64 = 0x464d_4932_494e_5354; // "FMI2INST"
    const STATE_MAGIC: [u8; 8] = *b"FMI2STAT";
    const SET_TIME_TO_SECOND_LAST_STEP: bool = false;
    const TIME: bool = false;
    const WORDS: Words = Words {
        states: [
            (State::Instantiated, "instantiated"),
            (State::InitializationMode, "initializationMode"),
            (State::ReadyToStep, "stepComplete"),
            (State::StepDiscarded, "stepFailed"),
            (State::Terminated, "terminated"),
            (State::Error, "error"),
            (State::Fatal, "fatal"),
            (State::EventMode, "eventMode"),
            (State::ContinuousTimeMode, "continuousTimeMode"),
        ],
        // `fmuType` of `fmi2Instantiate`.
        instance_of: ["fmi2ModelExchange", "fmi2CoSimulation"],
        not_served: "not a function of this instance's interface (it was instantiated as {as})",
        absent: "not allowed in state {state} ({why})",
        types: ["Real", "Integer or Enumeration", "Integer", "Enumeration", "Boolean"],
        kinds: ["Real", "Integer", "Boolean", "Enumeration"],
        identity: ("fmuGUID", "GUID"),
        free_instance: "fmi2FreeInstance",
        setup_experiment: "fmi2SetupExperiment",
        get_fmu_state: "fmi2GetFMUstate",
        deserialize_fmu_state: "fmi2DeSerializeFMUstate",
        serialized_fmu_state_size: "fmi2SerializedFMUstateSize",
        completed_integrator_step: "fmi2CompletedIntegratorStep",
        enter_event_mode: "fmi2EnterEventMode",
        fmu_state: "FMUstate",
        states_vector: "x",
        states_array: "x[]",
        state_count: "nx",
        indicator_count: "ni",
        value_references: "vr[]",
        values: "value[]",
        serialized_state: "serializedState",
        nominals: "x_nominal[]",
        categories: "categories",
        orders: "order[]",
        partials: ["vUnknown_ref[]", "vKnown_ref[]", "dvKnown[]", "dvUnknown[]"],
    };

    fn identity<M: Model>() -> String {
        crate::description::guid::<M>()
    }
}

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { guard::instance::<M, Fmi2>(c) }.map(|inst| inst.sim.state)
}

/// A co-simulation status query (section 4.2.3) `call` of kind `s` into `*value`: the value
/// of `answer` if `s` is its kind (the one kind with a value of this type, `of_type`), else
/// `fmi2Discard` for a status this FMU cannot give (section 2.1.3: "fmi2Discard is returned
/// also if the slave is not able to return the required status information") and `fmi2Error`
/// for a kind that does not exist.
#[allow(clippy::type_complexity)]
unsafe fn query<M: Model, T>(
    c: fmi2Component, call: &'static Call, s: fmi2StatusKind, value: *mut T, of_type: &str,
    answer: Option<(fmi2StatusKind, fn(&Instance<M>) -> T)>,
) -> fmi2Status {
    let body = |inst: &mut Instance<M>| {
        let value = unsafe { out(value, "value") }?;
        match answer {
            Some((kind, get)) if s == kind => *value = get(inst),
            _ => return no_status(s, of_type),
        }
        Ok(Res::Ok)
    };
    unsafe { guard::guard(c, call, body) }
}

#[cold]
fn no_status(kind: fmi2StatusKind, of_type: &str) -> FmiResult {
    let names = ["fmi2DoStepStatus", "fmi2PendingStatus", "fmi2LastSuccessfulTime"];
    match names.iter().chain(&["fmi2Terminated"]).nth(kind as usize) {
        Some(name) => Err(Fail::Discard(format!(
            "{name} has no {of_type} value for this FMU (fmi2DoStep never returns fmi2Pending)"
        ))),
        None => error!("unknown fmi2StatusKind {kind} (expected 0 to 3)"),
    }
}

#[fmu_macros::exports(fmi2)]
mod functions {
    //! The FMI 2.0 C functions (FMI 2.0.5 `fmi2FunctionTypes.h`), generic over the model, with
    //! exactly the C signatures; [`export_fmu!`](crate::export_fmu) exports each under its name.
    //! Every function with an instance runs in the guard with its entry of the state table: the
    //! entry of its rules (shared with the functions of the same rules), named in place by an
    //! inline `const`, so that the guard reads name and rules through one constant pointer.
    #![allow(clippy::too_many_arguments)]

    use super::state::*;
    use super::*;
    use crate::core::guard::{free_instance, guard, set_debug_logging};
    use crate::core::me::{self, Vector::*};
    use crate::core::state::*;
    use crate::core::values::{get, get_output_derivatives, get_reals, none};
    use crate::core::values::{partial_derivatives, set, set_input_derivatives, set_reals};
    use crate::core::{fmu_state as fs, Type::*};
    use crate::logging::{Callback, Logger};
    use std::os::raw::c_char;

    /// `"default"`, static.
    pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
        c"default".as_ptr()
    }

    /// `"2.0"`, static.
    pub unsafe extern "C" fn fmi2GetVersion() -> *const c_char {
        c"2.0".as_ptr()
    }

    /// `fmi2Instantiate` (section 2.1.5): NULL, after logging why, unless `fmuType` is
    /// `fmi2CoSimulation` or, for a model that offers it, `fmi2ModelExchange`, the GUID is this
    /// model's and `instanceName` and `functions` are given. `functions` is copied;
    /// `functions->logger` may be NULL (no logging). The instance name is copied, and the logger
    /// always receives the copy. `visible` has no effect (the FMU has no user interface);
    /// `loggingOn` switches debug logging (every category). The models need no resources.
    #[allow(non_upper_case_globals)] // The C names of the types.
    pub unsafe extern "C" fn fmi2Instantiate<M: Model>(
        name: fmi2String, fmu_type: fmi2Type, guid: fmi2String, _: fmi2String,
        functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean,
    ) -> fmi2Component {
        // SAFETY: the host promises a valid pointer when non-null; it is copied at once.
        let Some(&callbacks) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let (log, env) = (callbacks.logger, callbacks.componentEnvironment);
        let (visible, on) = (visible != fmi2False, logging_on != fmi2False);
        let logger = || unsafe { Logger::new(Callback::Fmi2(log), env, name, on) };
        let interface = match fmu_type {
            fmi2Type_fmi2CoSimulation => Ok(Interface::CoSimulation),
            fmi2Type_fmi2ModelExchange if M::INFO.capabilities.model_exchange => {
                Ok(Interface::ModelExchange)
            }
            fmi2Type_fmi2ModelExchange => Err(format!(
                "expected fmuType fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type} (fmi2ModelExchange: this FMU supports co-simulation only)"
            )),
            _ => Err(format!(
                "expected fmuType fmi2ModelExchange ({fmi2Type_fmi2ModelExchange}) or fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type}"
            )),
        };
        let as_ = interface.as_ref().map_or("", |&i| Fmi2::WORDS.instance_of[i as usize]);
        let details = || format!("as {as_} (visible = {visible}, loggingOn = {on})");
        guard::instantiate::<M, Fmi2>("fmi2Instantiate", logger, interface, guid, None, details)
    }

    pub unsafe extern "C" fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
        free_instance::<M, Fmi2>(c)
    }

    /// `fmi2GetReal` (section 2.1.7): the cheap accept test first, the full checks for the rest.
    pub unsafe extern "C" fn fmi2GetReal<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *mut fmi2Real,
    ) -> fmi2Status {
        get_reals::<M, Fmi2>(c, &const { GETTING.named("fmi2GetReal") }, vr, nvr, value, nvr)
    }

    /// `fmi2SetReal` (section 2.1.7): all or none, a non-finite or out-of-range value, or a
    /// variable that may not be set in this state, refuses the whole call (`fmi2Error`) and
    /// stores nothing. The cheap accept test first, the full checks for the rest.
    pub unsafe extern "C" fn fmi2SetReal<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *const fmi2Real,
    ) -> fmi2Status {
        set_reals::<M, Fmi2>(c, &const { SETTING.named("fmi2SetReal") }, vr, nvr, value, nvr)
    }

    /// `fmi2DoStep` (section 4.2.2; the rules: `Instance::do_step`).
    /// `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states are full copies,
    /// nothing is saved by knowing it). `fmi2Discard` moves to stepFailed; the step
    /// never returns `fmi2Pending`.
    pub unsafe extern "C" fn fmi2DoStep<M: Model>(
        c: fmi2Component, tc: fmi2Real, h: fmi2Real, _: fmi2Boolean,
    ) -> fmi2Status {
        guard::<M, Fmi2>(c, &const { STEPPING.named("fmi2DoStep") }, move |i| i.do_step(tc, h))
    }

    /// `fmi2SetDebugLogging` (section 2.1.5): `nCategories == 0` means every
    /// category; an unknown category is `fmi2Error` and changes nothing.
    pub unsafe extern "C" fn fmi2SetDebugLogging<M: Model>(
        c: fmi2Component, on: fmi2Boolean, n: usize, categories: *const fmi2String,
    ) -> fmi2Status {
        let call = &const { ANYWHERE.named("fmi2SetDebugLogging") };
        set_debug_logging::<M, Fmi2, _>(c, call, on, n, categories)
    }

    /// `fmi2SetupExperiment` (section 2.1.6): the tolerance is stored, the stop
    /// time optional.
    pub unsafe extern "C" fn fmi2SetupExperiment<M: Model>(
        c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start: fmi2Real,
        stop_defined: fmi2Boolean, stop: fmi2Real,
    ) -> fmi2Status {
        let tolerance = (tolerance_defined != fmi2False).then_some(tolerance);
        let stop = (stop_defined != fmi2False).then_some(stop);
        let setup = move |i: &mut Instance<M>| i.setup_experiment(tolerance, start, stop);
        guard::<M, Fmi2>(c, &const { INSTANTIATED_ONLY.named("fmi2SetupExperiment") }, setup)
    }

    pub unsafe extern "C" fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
        let call = &const { INSTANTIATED_ONLY.named("fmi2EnterInitializationMode") };
        let enter = |i: &mut Instance<M>| i.enter_initialization_mode();
        guard::<M, Fmi2>(c, call, enter)
    }

    pub unsafe extern "C" fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
        let exit = |i: &mut Instance<M>| i.exit_initialization_mode();
        guard::<M, Fmi2>(c, &const { INITIALIZING.named("fmi2ExitInitializationMode") }, exit)
    }

    /// `fmi2Terminate`: allowed in stepComplete and stepFailed only, so refused
    /// after an error.
    pub unsafe extern "C" fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
        guard::<M, Fmi2>(c, &const { TERMINATING.named("fmi2Terminate") }, |i| i.terminate())
    }

    /// `fmi2Reset`: back to freshly instantiated (see `Instance::reset`).
    pub unsafe extern "C" fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
        guard::<M, Fmi2>(c, &const { RESTORING.named("fmi2Reset") }, |i| i.reset())
    }

    /// Integers and enumerations.
    pub unsafe extern "C" fn fmi2GetInteger<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *mut fmi2Integer,
    ) -> fmi2Status {
        let call = &const { GETTING.named("fmi2GetInteger") };
        get::<M, Fmi2, _>(c, call, vr, nvr, value, nvr, Integer)
    }

    /// Booleans are `fmi2True` (1) or `fmi2False` (0).
    pub unsafe extern "C" fn fmi2GetBoolean<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *mut fmi2Boolean,
    ) -> fmi2Status {
        let call = &const { GETTING.named("fmi2GetBoolean") };
        get::<M, Fmi2, _>(c, call, vr, nvr, value, nvr, Boolean)
    }

    /// The layer's models have no String variables: any value reference is
    /// refused.
    pub unsafe extern "C" fn fmi2GetString<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, _: *mut fmi2String,
    ) -> fmi2Status {
        none::<M, Fmi2>(c, &const { GETTING.named("fmi2GetString") }, vr, nvr, nvr)
    }

    /// Sets integers and enumerations (an enumeration value must be one of its
    /// type's items), all or none.
    pub unsafe extern "C" fn fmi2SetInteger<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *const fmi2Integer,
    ) -> fmi2Status {
        let call = &const { SETTING.named("fmi2SetInteger") };
        set::<M, Fmi2, _>(c, call, vr, nvr, value, nvr, Integer)
    }

    /// Any non-zero `fmi2Boolean` is true, as in C; it is stored as 1.
    pub unsafe extern "C" fn fmi2SetBoolean<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, value: *const fmi2Boolean,
    ) -> fmi2Status {
        let call = &const { SETTING.named("fmi2SetBoolean") };
        set::<M, Fmi2, _>(c, call, vr, nvr, value, nvr, Boolean)
    }

    /// See `fmi2GetString`.
    pub unsafe extern "C" fn fmi2SetString<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, _: *const fmi2String,
    ) -> fmi2Status {
        none::<M, Fmi2>(c, &const { SETTING.named("fmi2SetString") }, vr, nvr, nvr)
    }

    /// `fmi2GetFMUstate`: a new snapshot if `*FMUstate` is NULL, else overwrites
    /// the one there.
    pub unsafe extern "C" fn fmi2GetFMUstate<M: Model>(
        c: fmi2Component, s: *mut fmi2FMUstate,
    ) -> fmi2Status {
        fs::get::<M, Fmi2>(c, &const { ANYWHERE.named("fmi2GetFMUstate") }, s)
    }

    /// `fmi2SetFMUstate`: the instance becomes exactly what it was when the state
    /// was taken (values, model, time, state-machine state, input derivatives,
    /// last successful time).
    pub unsafe extern "C" fn fmi2SetFMUstate<M: Model>(
        c: fmi2Component, s: fmi2FMUstate,
    ) -> fmi2Status {
        fs::set::<M, Fmi2>(c, &const { RESTORING.named("fmi2SetFMUstate") }, s)
    }

    /// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; a NULL
    /// `*FMUstate` is fine.
    pub unsafe extern "C" fn fmi2FreeFMUstate<M: Model>(
        c: fmi2Component, s: *mut fmi2FMUstate,
    ) -> fmi2Status {
        fs::free::<M, Fmi2>(c, &const { ANYWHERE.named("fmi2FreeFMUstate") }, s)
    }

    pub unsafe extern "C" fn fmi2SerializedFMUstateSize<M: Model>(
        c: fmi2Component, s: fmi2FMUstate, size: *mut usize,
    ) -> fmi2Status {
        fs::size::<M, Fmi2>(c, &const { ANYWHERE.named("fmi2SerializedFMUstateSize") }, s, size)
    }

    /// Writes the serialized state to `serializedState[0..size]`; `size` must be at
    /// least what `fmi2SerializedFMUstateSize` answered (bytes past it are zeroed).
    pub unsafe extern "C" fn fmi2SerializeFMUstate<M: Model>(
        c: fmi2Component, s: fmi2FMUstate, bytes: *mut fmi2Byte, size: usize,
    ) -> fmi2Status {
        let call = &const { ANYWHERE.named("fmi2SerializeFMUstate") };
        fs::serialize_to::<M, Fmi2, _>(c, call, s, bytes, size)
    }

    /// Reads a serialized state into `*FMUstate` (a new one if NULL, else
    /// overwritten). A truncated, corrupt or foreign blob is `fmi2Error` and leaves
    /// `*FMUstate` unchanged.
    pub unsafe extern "C" fn fmi2DeSerializeFMUstate<M: Model>(
        c: fmi2Component, bytes: *const fmi2Byte, size: usize, s: *mut fmi2FMUstate,
    ) -> fmi2Status {
        let call = &const { ANYWHERE.named("fmi2DeSerializeFMUstate") };
        fs::deserialize_to::<M, Fmi2, _>(c, call, bytes, size, s)
    }

    /// `fmi2GetDirectionalDerivative`: `dvUnknown = J dvKnown` from the model's
    /// partial derivatives; `fmi2Error` unless the model provides directional
    /// derivatives.
    pub unsafe extern "C" fn fmi2GetDirectionalDerivative<M: Model>(
        c: fmi2Component, unknowns: Vr, nu: usize, knowns: Vr, nk: usize,
        dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real,
    ) -> fmi2Status {
        let call = &const { GETTING.named("fmi2GetDirectionalDerivative") };
        let (s, r) = (dv_known, dv_unknown);
        partial_derivatives::<M, Fmi2>(c, call, false, unknowns, nu, knowns, nk, s, nk, r, nu)
    }

    pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real,
    ) -> fmi2Status {
        let call = &const { SET_REAL_INPUT_DERIVATIVES.named("fmi2SetRealInputDerivatives") };
        set_input_derivatives::<M, Fmi2>(c, call, vr, nvr, order, value)
    }

    pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: Model>(
        c: fmi2Component, vr: Vr, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real,
    ) -> fmi2Status {
        let call = &const { OUTPUT_DERIVATIVES.named("fmi2GetRealOutputDerivatives") };
        get_output_derivatives::<M, Fmi2>(c, call, vr, nvr, order, value, nvr)
    }

    /// `fmi2CancelStep`: only allowed in stepInProgress, which this FMU never
    /// enters (it never returns `fmi2Pending`), so the state table always refuses
    /// it.
    pub unsafe extern "C" fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
        let call = &const { CANCEL_STEP.named("fmi2CancelStep") };
        let never = |_: &mut Instance<M>| {
            error!("no asynchronous step to cancel (fmi2DoStep never returns fmi2Pending)")
        };
        guard::<M, Fmi2>(c, call, never)
    }

    /// `fmi2GetStatus`: no kind has a value, since no step is ever pending.
    pub unsafe extern "C" fn fmi2GetStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status,
    ) -> fmi2Status {
        let call = &const { STATUS_QUERY.named("fmi2GetStatus") };
        query::<M, _>(c, call, s, value, "fmi2Status", None)
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last completed
    /// step.
    pub unsafe extern "C" fn fmi2GetRealStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real,
    ) -> fmi2Status {
        let call = &const { STATUS_QUERY.named("fmi2GetRealStatus") };
        let last: fn(&Instance<M>) -> f64 = |i| i.sim.last_successful_time;
        let answer = Some((fmi2StatusKind_fmi2LastSuccessfulTime, last));
        query::<M, _>(c, call, s, value, "Real", answer)
    }

    pub unsafe extern "C" fn fmi2GetIntegerStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer,
    ) -> fmi2Status {
        let call = &const { STATUS_QUERY.named("fmi2GetIntegerStatus") };
        query::<M, _>(c, call, s, value, "Integer", None)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: true after a discarded step
    /// (section 4.2.3: the slave wants to end the simulation at
    /// `fmi2LastSuccessfulTime`), since a model discards only when it cannot go on
    /// from there; false otherwise.
    pub unsafe extern "C" fn fmi2GetBooleanStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean,
    ) -> fmi2Status {
        let call = &const { STATUS_QUERY.named("fmi2GetBooleanStatus") };
        let discarded: fn(&Instance<M>) -> _ = |i| (i.sim.state == State::StepDiscarded).into();
        let answer = Some((fmi2StatusKind_fmi2Terminated, discarded));
        query::<M, _>(c, call, s, value, "Boolean", answer)
    }

    pub unsafe extern "C" fn fmi2GetStringStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String,
    ) -> fmi2Status {
        let call = &const { STATUS_QUERY.named("fmi2GetStringStatus") };
        query::<M, _>(c, call, s, value, "String", None)
    }

    // Model Exchange (section 3.2): the semantics are `me`'s.
    /// `fmi2EnterEventMode` (section 3.2.2).
    pub unsafe extern "C" fn fmi2EnterEventMode<M: Model>(c: fmi2Component) -> fmi2Status {
        let call = &const { EVENT_OR_CONTINUOUS.named("fmi2EnterEventMode") };
        me::enter_mode::<M, Fmi2>(c, call, State::EventMode)
    }

    /// `fmi2NewDiscreteStates` (section 3.2.2): nothing to update, no next event.
    pub unsafe extern "C" fn fmi2NewDiscreteStates<M: Model>(
        c: fmi2Component, info: *mut fmi2EventInfo,
    ) -> fmi2Status {
        let call = &const { ME_EVENT.named("fmi2NewDiscreteStates") };
        me::new_discrete_states::<M, Fmi2, _>(c, call, info)
    }

    /// `fmi2EnterContinuousTimeMode` (section 3.2.2).
    pub unsafe extern "C" fn fmi2EnterContinuousTimeMode<M: Model>(c: fmi2Component) -> fmi2Status {
        let call = &const { ME_EVENT.named("fmi2EnterContinuousTimeMode") };
        let state = State::ContinuousTimeMode;
        me::enter_mode::<M, Fmi2>(c, call, state)
    }

    /// `fmi2CompletedIntegratorStep` (section 3.2.2): no step event, no end.
    /// `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states are full copies).
    pub unsafe extern "C" fn fmi2CompletedIntegratorStep<M: Model>(
        c: fmi2Component, no_set_prior: fmi2Boolean, enter_event_mode: *mut fmi2Boolean,
        terminate: *mut fmi2Boolean,
    ) -> fmi2Status {
        let call = &const { ME_CONTINUOUS.named("fmi2CompletedIntegratorStep") };
        let (n, e, t) = (no_set_prior, enter_event_mode, terminate);
        me::completed_integrator_step::<M, Fmi2, _>(c, call, n, e, t)
    }

    /// `fmi2SetTime` (section 3.2.1): a finite time.
    pub unsafe extern "C" fn fmi2SetTime<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
        me::set_time::<M, Fmi2>(c, &const { EVENT_OR_CONTINUOUS.named("fmi2SetTime") }, time)
    }

    /// `fmi2SetContinuousStates` (section 3.2.1): `nx` states, all finite, all
    /// or none stored.
    pub unsafe extern "C" fn fmi2SetContinuousStates<M: Model>(
        c: fmi2Component, x: *const fmi2Real, nx: usize,
    ) -> fmi2Status {
        let call = &const { ME_CONTINUOUS.named("fmi2SetContinuousStates") };
        me::set_continuous_states::<M, Fmi2>(c, call, x, nx)
    }

    /// `fmi2GetDerivatives` (section 3.2.2).
    pub unsafe extern "C" fn fmi2GetDerivatives<M: Model>(
        c: fmi2Component, derivatives: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        let call = &const { GET_DERIVATIVES.named("fmi2GetDerivatives") };
        me::get::<M, Fmi2>(c, call, Derivatives, derivatives, nx)
    }

    /// `fmi2GetEventIndicators` (section 3.2.2): the models have none (`ni = 0`).
    pub unsafe extern "C" fn fmi2GetEventIndicators<M: Model>(
        c: fmi2Component, indicators: *mut fmi2Real, ni: usize,
    ) -> fmi2Status {
        let call = &const { ME_EVALUATED.named("fmi2GetEventIndicators") };
        let i = indicators;
        me::get::<M, Fmi2>(c, call, EventIndicators, i, ni)
    }

    /// `fmi2GetContinuousStates` (section 3.2.2).
    pub unsafe extern "C" fn fmi2GetContinuousStates<M: Model>(
        c: fmi2Component, x: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        let call = &const { ME_EVALUATED.named("fmi2GetContinuousStates") };
        me::get::<M, Fmi2>(c, call, States, x, nx)
    }

    /// `fmi2GetNominalsOfContinuousStates` (section 3.2.2): 1 for every state.
    pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates<M: Model>(
        c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        let call = &const { GET_NOMINALS.named("fmi2GetNominalsOfContinuousStates") };
        me::get::<M, Fmi2>(c, call, Nominals, x_nominal, nx)
    }
}
