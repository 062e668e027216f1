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

use crate::core::guard;
use crate::core::ptr::{out, slice, slice_mut};
use crate::core::state::{Call, Interface, State};
use crate::core::{Api, Name, Type};
use crate::model::Model;
use crate::status::{error, Res};
use crate::status::{Fail, FmiResult};
use crate::var::Kind;
use c::*;

/// FMI 2.0, for the core.
pub enum Fmi2 {}

/// An instance made by `fmi2Instantiate`.
pub type Instance<M> = crate::core::Instance<M, Fmi2>;

impl Api for Fmi2 {
    const TAG: u64 = 0x464d_4932_494e_5354; // "FMI2INST"
    const STATE_MAGIC: [u8; 8] = *b"FMI2STAT";
    const STATES: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::ReadyToStep,
        State::StepDiscarded,
        State::Terminated,
        State::Error,
        State::Fatal,
        State::EventMode,
        State::ContinuousTimeMode,
    ];
    const SET_TIME_TO_SECOND_LAST_STEP: bool = false;
    const IDENTITY: (&'static str, &'static str) = ("fmuGUID", "GUID");
    const TIME: bool = false;

    fn identity<M: Model>() -> String {
        crate::description::guid::<M>()
    }

    fn name(name: Name) -> &'static str {
        match name {
            Name::SetupExperiment => "fmi2SetupExperiment",
            Name::GetFmuState => "fmi2GetFMUstate",
            Name::DeserializeFmuState => "fmi2DeSerializeFMUstate",
            Name::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Name::CompletedIntegratorStep => "fmi2CompletedIntegratorStep",
            Name::EnterEventMode => "fmi2EnterEventMode",
            Name::FmuState => "FMUstate",
            Name::States => "x",
            Name::StateCount => "nx",
            Name::IndicatorCount => "ni",
            Name::ValueReferences => "vr[]",
            Name::Values => "value[]",
            Name::SerializedState => "serializedState",
            Name::StatesArray => "x[]",
            Name::Nominals => "x_nominal[]",
            Name::Categories => "categories",
            Name::Orders => "order[]",
        }
    }

    fn kind_name(kind: Option<&Kind>) -> &'static str {
        kind.map_or("Real", crate::description::type_name)
    }

    fn type_name(ty: Type) -> &'static str {
        match ty {
            Type::Real => "Real",
            Type::Integer => "Integer or Enumeration",
            Type::Int32 => "Integer",
            Type::Enumeration => "Enumeration",
            Type::Boolean => "Boolean",
            Type::Other(name) => name,
        }
    }

    fn state_name(state: State) -> &'static str {
        match state {
            State::Instantiated => "instantiated",
            State::InitializationMode => "initializationMode",
            State::ReadyToStep => "stepComplete",
            State::StepDiscarded => "stepFailed",
            State::Terminated => "terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "eventMode",
            State::ContinuousTimeMode => "continuousTimeMode",
        }
    }

    /// `fmuType` of `fmi2Instantiate`.
    fn instance_of(interface: Interface) -> &'static str {
        match interface {
            Interface::ModelExchange => "fmi2ModelExchange",
            Interface::CoSimulation => "fmi2CoSimulation",
        }
    }

    fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
        if state == State::Fatal {
            return Fail::Fatal("not allowed in state fatal (only fmi2FreeInstance is)".into());
        }
        if !call.serves(interface) {
            return Fail::Error(format!(
                "not a function of this instance's interface (it was instantiated as {})",
                Self::instance_of(interface)
            ));
        }
        let allowed = match call.absent {
            Some(why) if call.allowed == 0 => why.to_owned(),
            _ => format!("expected one of: {}", Self::state_names(call.allowed)),
        };
        Fail::Error(format!("not allowed in state {} ({allowed})", Self::state_name(state)))
    }
}

/// The one guard (`core::guard`), for FMI 2.0.
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi2Component, call: &'static Call, body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi2Status {
    unsafe { guard::guard(c, call, body) }
}

/// The state an instance is in, for tests and diagnostics; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live instance of this FMU (the module's pointer rules).
pub unsafe fn instance_state<M: Model>(c: fmi2Component) -> Option<State> {
    unsafe { guard::instance::<M, Fmi2>(c) }.map(|inst| inst.sim.state)
}

// Co-simulation's status queries (section 4.2.3).
#[allow(non_upper_case_globals)] // The C names of the kinds.
fn status_kind_name(kind: fmi2StatusKind) -> Option<&'static str> {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => Some("fmi2DoStepStatus"),
        fmi2StatusKind_fmi2PendingStatus => Some("fmi2PendingStatus"),
        fmi2StatusKind_fmi2LastSuccessfulTime => Some("fmi2LastSuccessfulTime"),
        fmi2StatusKind_fmi2Terminated => Some("fmi2Terminated"),
        _ => None,
    }
}

/// `fmi2Discard` for a status this FMU cannot give (section 2.1.3: "fmi2Discard is returned
/// also if the slave is not able to return the required status information"; section 4.2.3);
/// `fmi2Error` for a kind that does not exist.
fn no_status(kind: fmi2StatusKind, of_type: &str) -> FmiResult {
    match status_kind_name(kind) {
        Some(name) => Err(Fail::Discard(format!(
            "{name} has no {of_type} value for this FMU (fmi2DoStep never returns fmi2Pending)"
        ))),
        None => error!("unknown fmi2StatusKind {kind} (expected 0 to 3)"),
    }
}

/// A status query of kind `s` into `*value`: the value of `answer` if `s` is its kind (the one
/// kind with a value of this type, `of_type`), else none.
#[allow(clippy::type_complexity)]
unsafe fn query<M: Model, T>(
    c: fmi2Component, call: &'static Call, (s, value): (fmi2StatusKind, *mut T), of_type: &str,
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
    unsafe { guard::<M>(c, call, body) }
}

#[fmu_macros::exports(fmi2)]
mod functions {
    //! The FMI 2.0 C functions (FMI 2.0.5 `fmi2FunctionTypes.h`), generic over the model, with
    //! exactly the C signatures; [`export_fmu!`](crate::export_fmu) exports each under its name.
    //! Every function with an instance runs in the [`guard`] with its entry of the state table.
    #![allow(clippy::too_many_arguments)]

    use super::*;
    use crate::core::fmu_state;
    use crate::core::me::{self, Vector};
    use crate::core::values;
    use crate::core::Type::*;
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
        instance_name: fmi2String, fmu_type: fmi2Type, fmu_guid: fmi2String,
        _fmu_resource_location: fmi2String, functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean, logging_on: fmi2Boolean,
    ) -> fmi2Component {
        // SAFETY: the host promises a valid pointer when non-null; it is copied at once.
        let Some(&callbacks) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let (log, env, on) =
            (callbacks.logger, callbacks.componentEnvironment, logging_on != fmi2False);
        let logger = || unsafe { Logger::new(Callback::Fmi2(log), env, instance_name, on) };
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
        let details = || {
            let as_ = Fmi2::instance_of(interface.clone().unwrap_or(Interface::CoSimulation));
            let (visible, on) = (visible != fmi2False, logging_on != fmi2False);
            format!("as {as_} (visible = {visible}, loggingOn = {on})")
        };
        let function = "fmi2Instantiate";
        let checks = (interface.clone(), fmu_guid, None);
        unsafe { guard::instantiate::<M, Fmi2>(function, logger, checks, details) }
    }

    pub unsafe extern "C" fn fmi2FreeInstance<M: Model>(c: fmi2Component) {
        unsafe { guard::free_instance::<M, Fmi2>(c) }
    }

    /// `fmi2GetReal` (section 2.1.7): the cheap accept test first, the full checks for the rest.
    pub unsafe extern "C" fn fmi2GetReal<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real,
    ) -> fmi2Status {
        unsafe { values::get_reals::<M, Fmi2>(c, &state::GET_REAL, (vr, nvr), (value, nvr)) }
    }

    /// `fmi2SetReal` (section 2.1.7): all or none, a non-finite or out-of-range value, or a
    /// variable that may not be set in this state, refuses the whole call (`fmi2Error`) and
    /// stores nothing. The cheap accept test first, the full checks for the rest.
    pub unsafe extern "C" fn fmi2SetReal<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real,
    ) -> fmi2Status {
        unsafe { values::set_reals::<M, Fmi2>(c, &state::SET_REAL, (vr, nvr), (value, nvr)) }
    }

    /// `fmi2DoStep` (section 4.2.2; the rules: `Instance::do_step`).
    /// `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states are full copies,
    /// nothing is saved by knowing it). `fmi2Discard` moves to stepFailed; the step
    /// never returns `fmi2Pending`.
    pub unsafe extern "C" fn fmi2DoStep<M: Model>(
        c: fmi2Component, current_communication_point: fmi2Real, communication_step_size: fmi2Real,
        _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
    ) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::DO_STEP, move |inst| {
                inst.do_step(current_communication_point, communication_step_size)
            })
        }
    }

    /// `fmi2SetDebugLogging` (section 2.1.5): `nCategories == 0` means every
    /// category; an unknown category is `fmi2Error` and changes nothing.
    pub unsafe extern "C" fn fmi2SetDebugLogging<M: Model>(
        c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize,
        categories: *const fmi2String,
    ) -> fmi2Status {
        let (call, on) = (&state::SET_DEBUG_LOGGING, logging_on != fmi2False);
        unsafe { guard::set_debug_logging::<M, Fmi2>(c, call, on, (categories, n_categories)) }
    }

    /// `fmi2SetupExperiment` (section 2.1.6): the tolerance is stored, the stop
    /// time optional.
    pub unsafe extern "C" fn fmi2SetupExperiment<M: Model>(
        c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real,
        start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real,
    ) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::SETUP_EXPERIMENT, move |inst| {
                inst.setup_experiment(
                    (tolerance_defined != fmi2False).then_some(tolerance),
                    start_time,
                    (stop_time_defined != fmi2False).then_some(stop_time),
                )
            })
        }
    }

    pub unsafe extern "C" fn fmi2EnterInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::ENTER_INITIALIZATION_MODE, move |inst| {
                inst.enter_initialization_mode()
            })
        }
    }

    pub unsafe extern "C" fn fmi2ExitInitializationMode<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::EXIT_INITIALIZATION_MODE, move |inst| {
                inst.exit_initialization_mode()
            })
        }
    }

    /// `fmi2Terminate`: allowed in stepComplete and stepFailed only, so refused
    /// after an error.
    pub unsafe extern "C" fn fmi2Terminate<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe { guard::<M>(c, &state::TERMINATE, move |inst| inst.terminate()) }
    }

    /// `fmi2Reset`: back to freshly instantiated (see `Instance::reset`).
    pub unsafe extern "C" fn fmi2Reset<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe { guard::<M>(c, &state::RESET, move |inst| inst.reset()) }
    }

    /// Integers and enumerations.
    pub unsafe extern "C" fn fmi2GetInteger<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer,
    ) -> fmi2Status {
        unsafe {
            values::get::<M, Fmi2, _>(c, &state::GET_INTEGER, (vr, nvr), (value, nvr), Integer)
        }
    }

    /// Booleans are `fmi2True` (1) or `fmi2False` (0).
    pub unsafe extern "C" fn fmi2GetBoolean<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean,
    ) -> fmi2Status {
        unsafe {
            values::get::<M, Fmi2, _>(c, &state::GET_BOOLEAN, (vr, nvr), (value, nvr), Boolean)
        }
    }

    /// The layer's models have no String variables: any value reference is
    /// refused.
    pub unsafe extern "C" fn fmi2GetString<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *mut fmi2String,
    ) -> fmi2Status {
        unsafe { values::none::<M, Fmi2>(c, &state::GET_STRING, (vr, nvr), nvr) }
    }

    /// Sets integers and enumerations (an enumeration value must be one of its
    /// type's items), all or none.
    pub unsafe extern "C" fn fmi2SetInteger<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer,
    ) -> fmi2Status {
        unsafe {
            values::set::<M, Fmi2, _>(c, &state::SET_INTEGER, (vr, nvr), (value, nvr), Integer)
        }
    }

    /// Any non-zero `fmi2Boolean` is true, as in C; it is stored as 1.
    pub unsafe extern "C" fn fmi2SetBoolean<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean,
    ) -> fmi2Status {
        unsafe {
            values::set::<M, Fmi2, _>(c, &state::SET_BOOLEAN, (vr, nvr), (value, nvr), Boolean)
        }
    }

    /// See `fmi2GetString`.
    pub unsafe extern "C" fn fmi2SetString<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, _value: *const fmi2String,
    ) -> fmi2Status {
        unsafe { values::none::<M, Fmi2>(c, &state::SET_STRING, (vr, nvr), nvr) }
    }

    /// `fmi2GetFMUstate`: a new snapshot if `*FMUstate` is NULL, else overwrites
    /// the one there.
    pub unsafe extern "C" fn fmi2GetFMUstate<M: Model>(
        c: fmi2Component, fmu_state: *mut fmi2FMUstate,
    ) -> fmi2Status {
        unsafe { fmu_state::get::<M, Fmi2>(c, &state::GET_FMU_STATE, fmu_state) }
    }

    /// `fmi2SetFMUstate`: the instance becomes exactly what it was when the state
    /// was taken (values, model, time, state-machine state, input derivatives,
    /// last successful time).
    pub unsafe extern "C" fn fmi2SetFMUstate<M: Model>(
        c: fmi2Component, fmu_state: fmi2FMUstate,
    ) -> fmi2Status {
        unsafe { fmu_state::set::<M, Fmi2>(c, &state::SET_FMU_STATE, fmu_state) }
    }

    /// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to NULL; a NULL
    /// `*FMUstate` is fine.
    pub unsafe extern "C" fn fmi2FreeFMUstate<M: Model>(
        c: fmi2Component, fmu_state: *mut fmi2FMUstate,
    ) -> fmi2Status {
        unsafe { fmu_state::free::<M, Fmi2>(c, &state::FREE_FMU_STATE, fmu_state) }
    }

    pub unsafe extern "C" fn fmi2SerializedFMUstateSize<M: Model>(
        c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize,
    ) -> fmi2Status {
        unsafe { fmu_state::size::<M, Fmi2>(c, &state::SERIALIZED_FMU_STATE_SIZE, fmu_state, size) }
    }

    /// Writes the serialized state to `serializedState[0..size]`; `size` must be at
    /// least what `fmi2SerializedFMUstateSize` answered (bytes past it are zeroed).
    pub unsafe extern "C" fn fmi2SerializeFMUstate<M: Model>(
        c: fmi2Component, fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize,
    ) -> fmi2Status {
        let (call, bytes) = (&state::SERIALIZE_FMU_STATE, serialized_state.cast());
        unsafe { fmu_state::serialize_to::<M, Fmi2>(c, call, fmu_state, bytes, size) }
    }

    /// Reads a serialized state into `*FMUstate` (a new one if NULL, else
    /// overwritten). A truncated, corrupt or foreign blob is `fmi2Error` and leaves
    /// `*FMUstate` unchanged.
    pub unsafe extern "C" fn fmi2DeSerializeFMUstate<M: Model>(
        c: fmi2Component, serialized_state: *const fmi2Byte, size: usize,
        fmu_state: *mut fmi2FMUstate,
    ) -> fmi2Status {
        let (call, bytes) = (&state::DESERIALIZE_FMU_STATE, serialized_state.cast());
        unsafe { fmu_state::deserialize_to::<M, Fmi2>(c, call, bytes, size, fmu_state) }
    }

    /// `fmi2GetDirectionalDerivative`: `dvUnknown = J dvKnown` from the model's
    /// partial derivatives; `fmi2Error` unless the model provides directional
    /// derivatives.
    pub unsafe extern "C" fn fmi2GetDirectionalDerivative<M: Model>(
        c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize,
        v_known_ref: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real,
        dv_unknown: *mut fmi2Real,
    ) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::GET_DIRECTIONAL_DERIVATIVE, move |inst| {
                inst.get_directional_derivative(
                    slice(v_unknown_ref, n_unknown, "vUnknown_ref[]")?,
                    slice(v_known_ref, n_known, "vKnown_ref[]")?,
                    slice(dv_known, n_known, "dvKnown[]")?,
                    slice_mut(dv_unknown, n_unknown, "dvUnknown[]")?,
                )
            })
        }
    }

    pub unsafe extern "C" fn fmi2SetRealInputDerivatives<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
        value: *const fmi2Real,
    ) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::SET_REAL_INPUT_DERIVATIVES, move |inst| {
                inst.set_input_derivatives(
                    slice(vr, nvr, "vr[]")?,
                    slice(order, nvr, "order[]")?,
                    slice(value, nvr, "value[]")?,
                )
            })
        }
    }

    pub unsafe extern "C" fn fmi2GetRealOutputDerivatives<M: Model>(
        c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer,
        value: *mut fmi2Real,
    ) -> fmi2Status {
        let (call, values) = (&state::GET_REAL_OUTPUT_DERIVATIVES, (value, nvr));
        unsafe { values::get_output_derivatives::<M, Fmi2>(c, call, (vr, nvr), order, values) }
    }

    /// `fmi2CancelStep`: only allowed in stepInProgress, which this FMU never
    /// enters (it never returns `fmi2Pending`), so the state table always refuses
    /// it.
    pub unsafe extern "C" fn fmi2CancelStep<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::CANCEL_STEP, move |_inst| {
                error!("no asynchronous step to cancel (fmi2DoStep never returns fmi2Pending)")
            })
        }
    }

    /// `fmi2GetStatus`: no kind has a value, since no step is ever pending.
    pub unsafe extern "C" fn fmi2GetStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status,
    ) -> fmi2Status {
        unsafe { query::<M, _>(c, &state::GET_STATUS, (s, value), "fmi2Status", None) }
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: the end of the last completed
    /// step.
    pub unsafe extern "C" fn fmi2GetRealStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real,
    ) -> fmi2Status {
        let last: fn(&Instance<M>) -> f64 = |i| i.sim.last_successful_time;
        let answer = Some((fmi2StatusKind_fmi2LastSuccessfulTime, last));
        unsafe { query::<M, _>(c, &state::GET_REAL_STATUS, (s, value), "Real", answer) }
    }

    pub unsafe extern "C" fn fmi2GetIntegerStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer,
    ) -> fmi2Status {
        unsafe { query::<M, _>(c, &state::GET_INTEGER_STATUS, (s, value), "Integer", None) }
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: true after a discarded step
    /// (section 4.2.3: the slave wants to end the simulation at
    /// `fmi2LastSuccessfulTime`), since a model discards only when it cannot go on
    /// from there; false otherwise.
    pub unsafe extern "C" fn fmi2GetBooleanStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean,
    ) -> fmi2Status {
        let discarded: fn(&Instance<M>) -> _ = |i| (i.sim.state == State::StepDiscarded).into();
        let answer = Some((fmi2StatusKind_fmi2Terminated, discarded));
        unsafe { query::<M, _>(c, &state::GET_BOOLEAN_STATUS, (s, value), "Boolean", answer) }
    }

    pub unsafe extern "C" fn fmi2GetStringStatus<M: Model>(
        c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String,
    ) -> fmi2Status {
        unsafe { query::<M, _>(c, &state::GET_STRING_STATUS, (s, value), "String", None) }
    }

    // Model Exchange (section 3.2): the semantics are `me`'s.
    /// `fmi2EnterEventMode` (section 3.2.2).
    pub unsafe extern "C" fn fmi2EnterEventMode<M: Model>(c: fmi2Component) -> fmi2Status {
        unsafe { me::enter_mode::<M, Fmi2>(c, &state::ENTER_EVENT_MODE, State::EventMode) }
    }

    /// `fmi2NewDiscreteStates` (section 3.2.2): nothing to update, no next event.
    pub unsafe extern "C" fn fmi2NewDiscreteStates<M: Model>(
        c: fmi2Component, event_info: *mut fmi2EventInfo,
    ) -> fmi2Status {
        unsafe {
            guard::<M>(c, &state::NEW_DISCRETE_STATES, move |inst| {
                let info = out(event_info, "fmi2eventInfo")?;
                let flags = [
                    &mut info.newDiscreteStatesNeeded,
                    &mut info.terminateSimulation,
                    &mut info.nominalsOfContinuousStatesChanged,
                    &mut info.valuesOfContinuousStatesChanged,
                    &mut info.nextEventTimeDefined,
                ];
                me::update_discrete_states(inst, (flags, &mut info.nextEventTime))
            })
        }
    }

    /// `fmi2EnterContinuousTimeMode` (section 3.2.2).
    pub unsafe extern "C" fn fmi2EnterContinuousTimeMode<M: Model>(c: fmi2Component) -> fmi2Status {
        let call = &state::ENTER_CONTINUOUS_TIME_MODE;
        unsafe { me::enter_mode::<M, Fmi2>(c, call, State::ContinuousTimeMode) }
    }

    /// `fmi2CompletedIntegratorStep` (section 3.2.2): no step event, no end.
    /// `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states are full copies).
    pub unsafe extern "C" fn fmi2CompletedIntegratorStep<M: Model>(
        c: fmi2Component, _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
        enter_event_mode: *mut fmi2Boolean, terminate_simulation: *mut fmi2Boolean,
    ) -> fmi2Status {
        let (call, flags) =
            (&state::COMPLETED_INTEGRATOR_STEP, (enter_event_mode, terminate_simulation));
        unsafe { me::completed_integrator_step::<M, Fmi2, _>(c, call, flags.0, flags.1) }
    }

    /// `fmi2SetTime` (section 3.2.1): a finite time.
    pub unsafe extern "C" fn fmi2SetTime<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
        unsafe { me::set_time::<M, Fmi2>(c, &state::SET_TIME, time) }
    }

    /// `fmi2SetContinuousStates` (section 3.2.1): `nx` states, all finite, all
    /// or none stored.
    pub unsafe extern "C" fn fmi2SetContinuousStates<M: Model>(
        c: fmi2Component, x: *const fmi2Real, nx: usize,
    ) -> fmi2Status {
        unsafe { me::set_continuous_states::<M, Fmi2>(c, &state::SET_CONTINUOUS_STATES, x, nx) }
    }

    /// `fmi2GetDerivatives` (section 3.2.2).
    pub unsafe extern "C" fn fmi2GetDerivatives<M: Model>(
        c: fmi2Component, derivatives: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        unsafe {
            me::get::<M, Fmi2>(c, &state::GET_DERIVATIVES, Vector::Derivatives, (derivatives, nx))
        }
    }

    /// `fmi2GetEventIndicators` (section 3.2.2): the models have none (`ni = 0`).
    pub unsafe extern "C" fn fmi2GetEventIndicators<M: Model>(
        c: fmi2Component, event_indicators: *mut fmi2Real, ni: usize,
    ) -> fmi2Status {
        let (call, vector) = (&state::GET_EVENT_INDICATORS, Vector::EventIndicators);
        unsafe { me::get::<M, Fmi2>(c, call, vector, (event_indicators, ni)) }
    }

    /// `fmi2GetContinuousStates` (section 3.2.2).
    pub unsafe extern "C" fn fmi2GetContinuousStates<M: Model>(
        c: fmi2Component, x: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        unsafe { me::get::<M, Fmi2>(c, &state::GET_CONTINUOUS_STATES, Vector::States, (x, nx)) }
    }

    /// `fmi2GetNominalsOfContinuousStates` (section 3.2.2): 1 for every state.
    pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates<M: Model>(
        c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize,
    ) -> fmi2Status {
        let (call, vector) = (&state::GET_NOMINALS_OF_CONTINUOUS_STATES, Vector::Nominals);
        unsafe { me::get::<M, Fmi2>(c, call, vector, (x_nominal, nx)) }
    }
}
