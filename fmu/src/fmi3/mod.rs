//! FMI 3.0 Co-Simulation and Model Exchange (FMI 3.0.2 chapters 2, 4 and 3): the adapter of the
//! C functions on the core ([`crate::core`]), beside the FMI 2.0 one, for the same model.
//!
//! Every FMI 3.0 function exists (section 2.3 lists them), as a plain generic function of the
//! inline module `functions` with its state-table entry ([`state`]). The semantics of values,
//! steps, derivatives, Model Exchange and FMU states are the core's, so both versions of an FMU
//! compute the same numbers; this module adds what FMI 3.0 changes: the instantiation token, the
//! `nValues` of the array functions, the types (Float64, Int32 for integers, Int64 for
//! enumerations, C `bool`), the out-arguments of `fmi3DoStep` and `fmi3UpdateDiscreteStates`, the
//! independent variable `time` (value reference [`time_vr`]), the adjoint derivatives, the variable
//! dependencies and FMI 3.0's state tables. A function of a state this FMU never enters
//! (Co-Simulation's Event Mode, clocks, Configuration Mode, Scheduled Execution) or of the other
//! interface than the instance's is refused with its reason: `fmi3Error` (`fmi3Fatal` in the fatal
//! state). `fmi3InstantiateModelExchange` makes an instance of a model that offers Model Exchange
//! (`Capabilities::model_exchange`) and refuses any other.
//!
//! An FMI 3.0 instance is the core's instance of [`Fmi3`], tagged apart from an FMI 2.0 one
//! (`core::instance_tag`), so that a library exporting both refuses an instance of one version
//! passed to the other's functions. Every function with an instance runs in the core's guard,
//! with FMI 3.0's words for a refusal.
//!
//! The pointer rules are those of [`crate::fmi2`], with `fmi3Instance` for `fmi2Component`.
#![allow(non_snake_case, clippy::missing_safety_doc)]

pub mod c;
pub mod state;

mod imp;

pub use functions::*;

use crate::core::fmu_state as states;
use crate::core::guard;
use crate::core::ptr::slice;
use crate::core::state::{Call, Interface, State};
use crate::core::{Api, Name, Type};
use crate::logging::{Callback, Logger};
use crate::model::Model;
use crate::status::{Fail, FmiResult, Res};
use crate::var::Kind;
use c::*;

/// FMI 3.0, for the core.
pub enum Fmi3 {}

/// An instance made by one of the `fmi3Instantiate*` functions.
pub type Instance<M> = crate::core::Instance<M, Fmi3>;

impl Api for Fmi3 {
    // "FMI2INST" with "FMI3" mixed into its high half.
    const TAG: u64 = 0x464d_4932_494e_5354 ^ 0x464d_4933_0000_0000;
    const STATE_MAGIC: [u8; 8] = *b"FMI3STAT";
    const STATES: &'static [State] = &[
        State::Instantiated,
        State::InitializationMode,
        State::ReadyToStep,
        State::StepDiscarded,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    const SET_TIME_TO_SECOND_LAST_STEP: bool = true;
    const IDENTITY: (&'static str, &'static str) = ("instantiationToken", "instantiationToken");
    const TIME: bool = true;

    fn identity<M: Model>() -> String {
        crate::description::instantiation_token::<M>()
    }

    fn name(name: Name) -> &'static str {
        match name {
            Name::SetupExperiment => "fmi3EnterInitializationMode",
            Name::GetFmuState => "fmi3GetFMUState",
            Name::DeserializeFmuState => "fmi3DeserializeFMUState",
            Name::SerializedFmuStateSize => "fmi3SerializedFMUStateSize",
            Name::CompletedIntegratorStep => "fmi3CompletedIntegratorStep",
            Name::EnterEventMode => "fmi3EnterEventMode",
            Name::FmuState => "FMUState",
            Name::States => "continuousStates",
            Name::StateCount => "nContinuousStates",
            Name::IndicatorCount => "nEventIndicators",
            Name::ValueReferences => "valueReferences[]",
            Name::Values => "values[]",
            Name::SerializedState => "serializedState[]",
            Name::StatesArray => "continuousStates[]",
            Name::Nominals => "nominals[]",
            Name::Categories => "categories[]",
            Name::Orders => "orders[]",
        }
    }

    fn kind_name(kind: Option<&Kind>) -> &'static str {
        match kind {
            None | Some(Kind::Real { .. }) => "Float64",
            Some(Kind::Integer { .. }) => "Int32",
            Some(Kind::Boolean { .. }) => "Boolean",
            Some(Kind::Enumeration { .. }) => "Enumeration (Int64)",
        }
    }

    fn type_name(ty: Type) -> &'static str {
        match ty {
            Type::Real => "Float64",
            Type::Integer | Type::Int32 => "Int32",
            Type::Enumeration => "Int64",
            Type::Boolean => "Boolean",
            Type::Other(name) => name,
        }
    }

    fn state_name(state: State) -> &'static str {
        match state {
            State::Instantiated => "Instantiated",
            State::InitializationMode => "Initialization Mode",
            State::ReadyToStep => "Step Mode",
            State::StepDiscarded => "Step Mode after a discarded step (terminateSimulation)",
            State::Terminated => "Terminated",
            State::Error => "error",
            State::Fatal => "fatal",
            State::EventMode => "Event Mode",
            State::ContinuousTimeMode => "Continuous-Time Mode",
        }
    }

    /// The instantiation function (FMI 3.0 has no type argument).
    fn instance_of(interface: Interface) -> &'static str {
        match interface {
            Interface::ModelExchange => "fmi3InstantiateModelExchange",
            Interface::CoSimulation => "fmi3InstantiateCoSimulation",
        }
    }

    fn refusal(state: State, interface: Interface, call: &Call) -> Fail {
        if state == State::Fatal {
            return Fail::Fatal("not allowed in state fatal (only fmi3FreeInstance is)".into());
        }
        let why = call.absent.unwrap_or("not a function of this interface");
        if !call.serves(interface) {
            return Fail::Error(format!(
                "not offered to an instance of {}: {why}",
                Self::instance_of(interface)
            ));
        }
        if call.allowed == 0 {
            return Fail::Error(format!("not offered: {why}"));
        }
        Fail::Error(format!(
            "not allowed in state {} (expected one of: {})",
            Self::state_name(state),
            Self::state_names(call.allowed)
        ))
    }
}

/// The value reference of `time`, the independent variable every FMI 3.0 model description
/// declares (section 2.4.7.4: exactly one variable is independent): the one after the
/// model's variables.
#[must_use]
pub fn time_vr<M: Model>() -> u32 {
    u32::try_from(M::variables().len()).unwrap_or(u32::MAX)
}

/// The state an FMI 3.0 instance is in, for tests; `None` for a null or foreign `c`.
///
/// # Safety
/// `c` is NULL or a live FMI 3.0 instance of this FMU.
pub unsafe fn instance_state<M: Model>(c: fmi3Instance) -> Option<State> {
    unsafe { guard::instance::<M, Fmi3>(c) }.map(|inst| inst.sim.state)
}

/// The one guard (`core::guard`), for FMI 3.0.
#[inline(always)]
unsafe fn guard<M: Model>(
    c: fmi3Instance, call: &'static Call, body: impl FnOnce(&mut Instance<M>) -> FmiResult,
) -> fmi3Status {
    unsafe { guard::guard(c, call, body) }
}

/// The logger of a new instance, and whether the host named it.
unsafe fn logger(
    name: fmi3String, environment: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, on: bool,
) -> (Logger, bool) {
    unsafe { Logger::new(Callback::Fmi3(log), environment, name, on) }
}

/// A function of what the FMU does not offer: its state-table entry refuses it in every state.
unsafe fn absent<M: Model>(c: fmi3Instance, call: &'static Call) -> fmi3Status {
    unsafe { guard::<M>(c, call, |_| imp::unreachable()) }
}

#[fmu_macros::exports(fmi3)]
mod functions {
    //! The FMI 3.0 C functions (FMI 3.0.2 section 2.3, `fmi3FunctionTypes.h`), generic over the
    //! model, with exactly the C signatures; [`export_fmu!`](crate::export_fmu) exports each under
    //! its name. Every function with an instance runs in the guard with its entry of the state
    //! table.
    #![allow(clippy::too_many_arguments)]

    use super::*;
    use crate::core::me::{self, Vector};
    use crate::core::ptr::{out, slice_mut};
    use crate::core::values;
    use crate::core::Type::*;
    use std::os::raw::c_char;

    /// `"3.0"`, static.
    pub unsafe extern "C" fn fmi3GetVersion() -> *const c_char {
        c"3.0".as_ptr()
    }

    /// `fmi3InstantiateModelExchange` (section 3.2): NULL, after logging why, unless the
    /// model offers Model Exchange (`<ModelExchange>` in its description), the instance name
    /// is given and the token is this model's. `visible` has no effect; `resourcePath` is not
    /// needed.
    pub unsafe extern "C" fn fmi3InstantiateModelExchange<M: Model>(
        instance_name: fmi3String, instantiation_token: fmi3String, _resource_path: fmi3String,
        visible: fmi3Boolean, logging_on: fmi3Boolean,
        instance_environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback,
    ) -> fmi3Instance {
        let interface = match M::INFO.capabilities.model_exchange {
            true => Ok(Interface::ModelExchange),
            false => {
                Err("this FMI 3.0 FMU offers Co-Simulation only (see the model description)".into())
            }
        };
        let logger =
            || unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
        let details = || {
            format!(
                "by fmi3InstantiateModelExchange (visible = {visible}, loggingOn = {logging_on})"
            )
        };
        let function = "fmi3InstantiateModelExchange";
        let checks = (interface, instantiation_token, None);
        unsafe { guard::instantiate::<M, Fmi3>(function, logger, checks, details) }
    }

    /// `fmi3InstantiateCoSimulation` (section 4.2.1): NULL, after logging why, unless the
    /// instance name is given, the token is this model's, `eventModeUsed` is false (the FMU has
    /// no Event Mode) and no intermediate variables are required (it has none). The logger may
    /// be NULL. `visible`, `earlyReturnAllowed` (the FMU never returns early) and
    /// `intermediateUpdate` (it has no intermediate updates) have no effect; `resourcePath` is
    /// not needed.
    pub unsafe extern "C" fn fmi3InstantiateCoSimulation<M: Model>(
        instance_name: fmi3String, instantiation_token: fmi3String, _resource_path: fmi3String,
        visible: fmi3Boolean, logging_on: fmi3Boolean, event_mode_used: fmi3Boolean,
        early_return_allowed: fmi3Boolean,
        _required_intermediate_variables: *const fmi3ValueReference,
        n_required_intermediate_variables: usize, instance_environment: fmi3InstanceEnvironment,
        log_message: fmi3LogMessageCallback, _intermediate_update: fmi3IntermediateUpdateCallback,
    ) -> fmi3Instance {
        let n = n_required_intermediate_variables;
        let option = if event_mode_used {
            Some(
                "eventModeUsed is true but the FMU has no Event Mode (hasEventMode=\"false\")"
                    .into(),
            )
        } else {
            (n != 0).then(|| format!("{n} required intermediate variables given, but the FMU has none (no variable has intermediateUpdate=\"true\")"))
        };
        let logger =
            || unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
        let details = || {
            format!("by fmi3InstantiateCoSimulation (visible = {visible}, loggingOn = {logging_on}, earlyReturnAllowed = {early_return_allowed})")
        };
        let (function, interface) = ("fmi3InstantiateCoSimulation", Ok(Interface::CoSimulation));
        let checks = (interface, instantiation_token, option);
        unsafe { guard::instantiate::<M, Fmi3>(function, logger, checks, details) }
    }

    /// `fmi3InstantiateScheduledExecution`: NULL, after logging why.
    pub unsafe extern "C" fn fmi3InstantiateScheduledExecution<M: Model>(
        instance_name: fmi3String, instantiation_token: fmi3String, _resource_path: fmi3String,
        _visible: fmi3Boolean, logging_on: fmi3Boolean,
        instance_environment: fmi3InstanceEnvironment, log_message: fmi3LogMessageCallback,
        _clock_update: fmi3ClockUpdateCallback, _lock_preemption: fmi3LockPreemptionCallback,
        _unlock_preemption: fmi3UnlockPreemptionCallback,
    ) -> fmi3Instance {
        let interface = Err("this FMU does not offer Scheduled Execution".into());
        let logger =
            || unsafe { logger(instance_name, instance_environment, log_message, logging_on) };
        let function = "fmi3InstantiateScheduledExecution";
        let checks = (interface, instantiation_token, None);
        unsafe { guard::instantiate::<M, Fmi3>(function, logger, checks, String::new) }
    }

    pub unsafe extern "C" fn fmi3FreeInstance<M: Model>(instance: fmi3Instance) {
        unsafe { guard::free_instance::<M, Fmi3>(instance) }
    }

    /// `fmi3SetDebugLogging` (section 2.3.2): `nCategories == 0` means every category.
    pub unsafe extern "C" fn fmi3SetDebugLogging<M: Model>(
        instance: fmi3Instance, logging_on: fmi3Boolean, n_categories: usize,
        categories: *const fmi3String,
    ) -> fmi3Status {
        let (call, on) = (&state::SET_DEBUG_LOGGING, logging_on);
        unsafe {
            guard::set_debug_logging::<M, Fmi3>(instance, call, on, (categories, n_categories))
        }
    }

    /// `fmi3EnterInitializationMode` (section 2.3.4) with the experiment: the
    /// tolerance, start and (optional) stop time.
    pub unsafe extern "C" fn fmi3EnterInitializationMode<M: Model>(
        instance: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64,
        start_time: fmi3Float64, stop_time_defined: fmi3Boolean, stop_time: fmi3Float64,
    ) -> fmi3Status {
        let (tolerance, stop_time) =
            (tolerance_defined.then_some(tolerance), stop_time_defined.then_some(stop_time));
        unsafe {
            guard::<M>(instance, &state::ENTER_INITIALIZATION_MODE, move |inst| {
                // The experiment of `fmi2SetupExperiment`, then Initialization Mode.
                let res = inst.setup_experiment(tolerance, start_time, stop_time)?;
                inst.enter_initialization_mode()?;
                Ok(res)
            })
        }
    }

    /// Leaves for Step Mode (Co-Simulation: no Event Mode) or Event Mode (Model Exchange).
    pub unsafe extern "C" fn fmi3ExitInitializationMode<M: Model>(
        instance: fmi3Instance,
    ) -> fmi3Status {
        unsafe {
            guard::<M>(instance, &state::EXIT_INITIALIZATION_MODE, move |inst| {
                inst.exit_initialization_mode()
            })
        }
    }

    /// From Continuous-Time Mode (Model Exchange).
    pub unsafe extern "C" fn fmi3EnterEventMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
        unsafe { me::enter_mode::<M, Fmi3>(instance, &state::ENTER_EVENT_MODE, State::EventMode) }
    }

    pub unsafe extern "C" fn fmi3Terminate<M: Model>(instance: fmi3Instance) -> fmi3Status {
        unsafe { guard::<M>(instance, &state::TERMINATE, move |inst| inst.terminate()) }
    }

    /// Back to Instantiated, as after instantiation.
    pub unsafe extern "C" fn fmi3Reset<M: Model>(instance: fmi3Instance) -> fmi3Status {
        unsafe { guard::<M>(instance, &state::RESET, move |inst| inst.reset()) }
    }

    pub unsafe extern "C" fn fmi3GetFloat32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3Float32, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_FLOAT32, (vr, nvr), n_values) }
    }

    /// Float64 variables and `time`.
    pub unsafe extern "C" fn fmi3GetFloat64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Float64, n_values: usize,
    ) -> fmi3Status {
        unsafe {
            values::get_reals::<M, Fmi3>(
                instance,
                &state::GET_FLOAT64,
                (vr, nvr),
                (values, n_values),
            )
        }
    }

    pub unsafe extern "C" fn fmi3GetInt8<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _values: *mut fmi3Int8,
        n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_INT8, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetUInt8<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _values: *mut fmi3UInt8,
        n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_UINT8, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetInt16<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, _values: *mut fmi3Int16,
        n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_INT16, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetUInt16<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt16, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_UINT16, (vr, nvr), n_values) }
    }

    /// Integer variables (FMI 2.0's Integer is FMI 3.0's Int32).
    pub unsafe extern "C" fn fmi3GetInt32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int32,
        n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::get::<M, Fmi3, _>(instance, &state::GET_INT32, vrs, values, Int32) }
    }

    pub unsafe extern "C" fn fmi3GetUInt32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt32, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_UINT32, (vr, nvr), n_values) }
    }

    /// Enumerations (section 2.4.7.5: their values are Int64).
    pub unsafe extern "C" fn fmi3GetInt64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize, values: *mut fmi3Int64,
        n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::get::<M, Fmi3, _>(instance, &state::GET_INT64, vrs, values, Enumeration) }
    }

    pub unsafe extern "C" fn fmi3GetUInt64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3UInt64, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_UINT64, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetBoolean<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *mut fmi3Boolean, n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::get::<M, Fmi3, _>(instance, &state::GET_BOOLEAN, vrs, values, Boolean) }
    }

    pub unsafe extern "C" fn fmi3GetString<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *mut fmi3String, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_STRING, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetBinary<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _value_sizes: *mut usize, _values: *mut fmi3Binary, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::GET_BINARY, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3GetClock<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _values: *mut fmi3Clock,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::GET_CLOCK) }
    }

    pub unsafe extern "C" fn fmi3SetFloat32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Float32, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_FLOAT32, (vr, nvr), n_values) }
    }

    /// All or none, with the checks of `fmi2SetReal`; `time` is never settable; in
    /// Continuous-Time Mode continuous states too.
    pub unsafe extern "C" fn fmi3SetFloat64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Float64, n_values: usize,
    ) -> fmi3Status {
        unsafe {
            values::set_reals::<M, Fmi3>(
                instance,
                &state::SET_FLOAT64,
                (vr, nvr),
                (values, n_values),
            )
        }
    }

    pub unsafe extern "C" fn fmi3SetInt8<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Int8, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_INT8, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetUInt8<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt8, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_UINT8, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetInt16<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3Int16, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_INT16, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetUInt16<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt16, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_UINT16, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetInt32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Int32, n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::set::<M, Fmi3, _>(instance, &state::SET_INT32, vrs, values, Int32) }
    }

    pub unsafe extern "C" fn fmi3SetUInt32<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt32, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_UINT32, (vr, nvr), n_values) }
    }

    /// Enumerations: a value must be one of the type's items.
    pub unsafe extern "C" fn fmi3SetInt64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Int64, n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::set::<M, Fmi3, _>(instance, &state::SET_INT64, vrs, values, Enumeration) }
    }

    pub unsafe extern "C" fn fmi3SetUInt64<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3UInt64, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_UINT64, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetBoolean<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        values: *const fmi3Boolean, n_values: usize,
    ) -> fmi3Status {
        let (vrs, values) = ((vr, nvr), (values, n_values));
        unsafe { values::set::<M, Fmi3, _>(instance, &state::SET_BOOLEAN, vrs, values, Boolean) }
    }

    pub unsafe extern "C" fn fmi3SetString<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _values: *const fmi3String, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_STRING, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetBinary<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        _value_sizes: *const usize, _values: *const fmi3Binary, n_values: usize,
    ) -> fmi3Status {
        unsafe { values::none::<M, Fmi3>(instance, &state::SET_BINARY, (vr, nvr), n_values) }
    }

    pub unsafe extern "C" fn fmi3SetClock<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _values: *const fmi3Clock,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::SET_CLOCK) }
    }

    /// The dependencies of an unknown in the current state (section 2.3.9): the
    /// model description's `InitialUnknown` in Instantiated and Initialization
    /// Mode, its `Output` or `ContinuousStateDerivative` after.
    pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies<M: Model>(
        instance: fmi3Instance, value_reference: fmi3ValueReference, n_dependencies: *mut usize,
    ) -> fmi3Status {
        let call = &state::GET_NUMBER_OF_VARIABLE_DEPENDENCIES;
        unsafe {
            guard::<M>(instance, call, move |inst| {
                *out(n_dependencies, "nDependencies")? =
                    imp::dependencies_of(inst, value_reference)?.len();
                Ok(Res::Ok)
            })
        }
    }

    pub unsafe extern "C" fn fmi3GetVariableDependencies<M: Model>(
        instance: fmi3Instance, dependent: fmi3ValueReference,
        element_indices_of_dependent: *mut usize, independents: *mut fmi3ValueReference,
        element_indices_of_independents: *mut usize, dependency_kinds: *mut fmi3DependencyKind,
        n_dependencies: usize,
    ) -> fmi3Status {
        unsafe {
            guard::<M>(instance, &state::GET_VARIABLE_DEPENDENCIES, move |inst| {
                imp::dependencies(
                    inst,
                    dependent,
                    (
                        slice_mut(
                            element_indices_of_dependent,
                            n_dependencies,
                            "elementIndicesOfDependent[]",
                        )?,
                        slice_mut(independents, n_dependencies, "independents[]")?,
                        slice_mut(
                            element_indices_of_independents,
                            n_dependencies,
                            "elementIndicesOfIndependents[]",
                        )?,
                        slice_mut(dependency_kinds, n_dependencies, "dependencyKinds[]")?,
                    ),
                )
            })
        }
    }

    /// FMU states (section 2.3.6): as for FMI 2.0, tagged with the instantiation
    /// token, so that a state of one version is refused by the other.
    pub unsafe extern "C" fn fmi3GetFMUState<M: Model>(
        instance: fmi3Instance, fmu_state: *mut fmi3FMUState,
    ) -> fmi3Status {
        unsafe { states::get::<M, Fmi3>(instance, &state::GET_FMU_STATE, fmu_state) }
    }

    pub unsafe extern "C" fn fmi3SetFMUState<M: Model>(
        instance: fmi3Instance, fmu_state: fmi3FMUState,
    ) -> fmi3Status {
        unsafe { states::set::<M, Fmi3>(instance, &state::SET_FMU_STATE, fmu_state) }
    }

    pub unsafe extern "C" fn fmi3FreeFMUState<M: Model>(
        instance: fmi3Instance, fmu_state: *mut fmi3FMUState,
    ) -> fmi3Status {
        unsafe { states::free::<M, Fmi3>(instance, &state::FREE_FMU_STATE, fmu_state) }
    }

    pub unsafe extern "C" fn fmi3SerializedFMUStateSize<M: Model>(
        instance: fmi3Instance, fmu_state: fmi3FMUState, size: *mut usize,
    ) -> fmi3Status {
        unsafe {
            states::size::<M, Fmi3>(instance, &state::SERIALIZED_FMU_STATE_SIZE, fmu_state, size)
        }
    }

    pub unsafe extern "C" fn fmi3SerializeFMUState<M: Model>(
        instance: fmi3Instance, fmu_state: fmi3FMUState, serialized_state: *mut fmi3Byte,
        size: usize,
    ) -> fmi3Status {
        let (call, bytes) = (&state::SERIALIZE_FMU_STATE, serialized_state.cast());
        unsafe { states::serialize_to::<M, Fmi3>(instance, call, fmu_state, bytes, size) }
    }

    pub unsafe extern "C" fn fmi3DeserializeFMUState<M: Model>(
        instance: fmi3Instance, serialized_state: *const fmi3Byte, size: usize,
        fmu_state: *mut fmi3FMUState,
    ) -> fmi3Status {
        let (call, bytes) = (&state::DESERIALIZE_FMU_STATE, serialized_state.cast());
        unsafe { states::deserialize_to::<M, Fmi3>(instance, call, bytes, size, fmu_state) }
    }

    /// `sensitivity = J seed` (section 2.3.11); `nSeed` is `nKnowns`,
    /// `nSensitivity` is `nUnknowns`.
    pub unsafe extern "C" fn fmi3GetDirectionalDerivative<M: Model>(
        instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
        knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
        n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize,
    ) -> fmi3Status {
        unsafe {
            guard::<M>(instance, &state::GET_DIRECTIONAL_DERIVATIVE, move |inst| {
                imp::partial_derivatives(
                    inst,
                    (
                        slice(unknowns, n_unknowns, "unknowns[]")?,
                        slice(knowns, n_knowns, "knowns[]")?,
                    ),
                    (
                        values::values(seed, n_knowns, n_seed)?,
                        values::values_mut(sensitivity, n_unknowns, n_sensitivity)?,
                    ),
                    false,
                )
            })
        }
    }

    /// `sensitivity = seed^T J`; `nSeed` is `nUnknowns`, `nSensitivity` is `nKnowns`.
    pub unsafe extern "C" fn fmi3GetAdjointDerivative<M: Model>(
        instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
        knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
        n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize,
    ) -> fmi3Status {
        unsafe {
            guard::<M>(instance, &state::GET_ADJOINT_DERIVATIVE, move |inst| {
                imp::partial_derivatives(
                    inst,
                    (
                        slice(unknowns, n_unknowns, "unknowns[]")?,
                        slice(knowns, n_knowns, "knowns[]")?,
                    ),
                    (
                        values::values(seed, n_unknowns, n_seed)?,
                        values::values_mut(sensitivity, n_knowns, n_sensitivity)?,
                    ),
                    true,
                )
            })
        }
    }

    pub unsafe extern "C" fn fmi3EnterConfigurationMode<M: Model>(
        instance: fmi3Instance,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::ENTER_CONFIGURATION_MODE) }
    }

    pub unsafe extern "C" fn fmi3ExitConfigurationMode<M: Model>(
        instance: fmi3Instance,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::EXIT_CONFIGURATION_MODE) }
    }

    pub unsafe extern "C" fn fmi3GetIntervalDecimal<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _intervals: *mut fmi3Float64, _qualifiers: *mut fmi3IntervalQualifier,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::GET_INTERVAL_DECIMAL) }
    }

    pub unsafe extern "C" fn fmi3GetIntervalFraction<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64,
        _qualifiers: *mut fmi3IntervalQualifier,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::GET_INTERVAL_FRACTION) }
    }

    pub unsafe extern "C" fn fmi3GetShiftDecimal<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _shifts: *mut fmi3Float64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::GET_SHIFT_DECIMAL) }
    }

    pub unsafe extern "C" fn fmi3GetShiftFraction<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *mut fmi3UInt64, _resolutions: *mut fmi3UInt64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::GET_SHIFT_FRACTION) }
    }

    pub unsafe extern "C" fn fmi3SetIntervalDecimal<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _intervals: *const fmi3Float64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::SET_INTERVAL_DECIMAL) }
    }

    pub unsafe extern "C" fn fmi3SetIntervalFraction<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::SET_INTERVAL_FRACTION) }
    }

    pub unsafe extern "C" fn fmi3SetShiftDecimal<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _shifts: *const fmi3Float64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::SET_SHIFT_DECIMAL) }
    }

    pub unsafe extern "C" fn fmi3SetShiftFraction<M: Model>(
        instance: fmi3Instance, _vr: *const fmi3ValueReference, _nvr: usize,
        _counters: *const fmi3UInt64, _resolutions: *const fmi3UInt64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::SET_SHIFT_FRACTION) }
    }

    pub unsafe extern "C" fn fmi3EvaluateDiscreteStates<M: Model>(
        instance: fmi3Instance,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::EVALUATE_DISCRETE_STATES) }
    }

    /// Section 2.3.5: nothing to update, no next event (the models have no events).
    pub unsafe extern "C" fn fmi3UpdateDiscreteStates<M: Model>(
        instance: fmi3Instance, discrete_states_need_update: *mut fmi3Boolean,
        terminate_simulation: *mut fmi3Boolean,
        nominals_of_continuous_states_changed: *mut fmi3Boolean,
        values_of_continuous_states_changed: *mut fmi3Boolean,
        next_event_time_defined: *mut fmi3Boolean, next_event_time: *mut fmi3Float64,
    ) -> fmi3Status {
        unsafe {
            guard::<M>(instance, &state::UPDATE_DISCRETE_STATES, move |inst| {
                me::update_discrete_states(
                    inst,
                    (
                        [
                            out(discrete_states_need_update, "discreteStatesNeedUpdate")?,
                            out(terminate_simulation, "terminateSimulation")?,
                            out(
                                nominals_of_continuous_states_changed,
                                "nominalsOfContinuousStatesChanged",
                            )?,
                            out(
                                values_of_continuous_states_changed,
                                "valuesOfContinuousStatesChanged",
                            )?,
                            out(next_event_time_defined, "nextEventTimeDefined")?,
                        ],
                        out(next_event_time, "nextEventTime")?,
                    ),
                )
            })
        }
    }

    /// Model Exchange (section 3.2): the core's semantics (`core::me`),
    /// with FMI 3.0's names and types; `nContinuousStates` and `nEventIndicators` must
    /// be the model's numbers, states and time finite.
    pub unsafe extern "C" fn fmi3EnterContinuousTimeMode<M: Model>(
        instance: fmi3Instance,
    ) -> fmi3Status {
        let call = &state::ENTER_CONTINUOUS_TIME_MODE;
        unsafe { me::enter_mode::<M, Fmi3>(instance, call, State::ContinuousTimeMode) }
    }

    /// No step event, no end; `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states
    /// are full copies).
    pub unsafe extern "C" fn fmi3CompletedIntegratorStep<M: Model>(
        instance: fmi3Instance, _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
        enter_event_mode: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
    ) -> fmi3Status {
        let (call, flags) =
            (&state::COMPLETED_INTEGRATOR_STEP, (enter_event_mode, terminate_simulation));
        unsafe { me::completed_integrator_step::<M, Fmi3, _>(instance, call, flags.0, flags.1) }
    }

    pub unsafe extern "C" fn fmi3SetTime<M: Model>(
        instance: fmi3Instance, time: fmi3Float64,
    ) -> fmi3Status {
        unsafe { me::set_time::<M, Fmi3>(instance, &state::SET_TIME, time) }
    }

    pub unsafe extern "C" fn fmi3SetContinuousStates<M: Model>(
        instance: fmi3Instance, continuous_states: *const fmi3Float64, n_continuous_states: usize,
    ) -> fmi3Status {
        let (call, x) = (&state::SET_CONTINUOUS_STATES, continuous_states);
        unsafe { me::set_continuous_states::<M, Fmi3>(instance, call, x, n_continuous_states) }
    }

    pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives<M: Model>(
        instance: fmi3Instance, derivatives: *mut fmi3Float64, n_continuous_states: usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_CONTINUOUS_STATE_DERIVATIVES, Vector::Derivatives);
        unsafe { me::get::<M, Fmi3>(instance, call, vector, (derivatives, n_continuous_states)) }
    }

    pub unsafe extern "C" fn fmi3GetEventIndicators<M: Model>(
        instance: fmi3Instance, event_indicators: *mut fmi3Float64, n_event_indicators: usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_EVENT_INDICATORS, Vector::EventIndicators);
        unsafe {
            me::get::<M, Fmi3>(instance, call, vector, (event_indicators, n_event_indicators))
        }
    }

    pub unsafe extern "C" fn fmi3GetContinuousStates<M: Model>(
        instance: fmi3Instance, continuous_states: *mut fmi3Float64, n_continuous_states: usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_CONTINUOUS_STATES, Vector::States);
        unsafe {
            me::get::<M, Fmi3>(instance, call, vector, (continuous_states, n_continuous_states))
        }
    }

    pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates<M: Model>(
        instance: fmi3Instance, nominals: *mut fmi3Float64, n_continuous_states: usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_NOMINALS_OF_CONTINUOUS_STATES, Vector::Nominals);
        unsafe { me::get::<M, Fmi3>(instance, call, vector, (nominals, n_continuous_states)) }
    }

    pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators<M: Model>(
        instance: fmi3Instance, n_event_indicators: *mut usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_NUMBER_OF_EVENT_INDICATORS, Vector::EventIndicators);
        unsafe { me::number_of::<M, Fmi3>(instance, call, vector, n_event_indicators) }
    }

    pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates<M: Model>(
        instance: fmi3Instance, n_continuous_states: *mut usize,
    ) -> fmi3Status {
        let (call, vector) = (&state::GET_NUMBER_OF_CONTINUOUS_STATES, Vector::States);
        unsafe { me::number_of::<M, Fmi3>(instance, call, vector, n_continuous_states) }
    }

    pub unsafe extern "C" fn fmi3EnterStepMode<M: Model>(instance: fmi3Instance) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::ENTER_STEP_MODE) }
    }

    /// Outputs only, orders 1 to `maxOutputDerivativeOrder`; `nValues` is
    /// `nValueReferences`.
    pub unsafe extern "C" fn fmi3GetOutputDerivatives<M: Model>(
        instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
        orders: *const fmi3Int32, values: *mut fmi3Float64, n_values: usize,
    ) -> fmi3Status {
        let (call, values) = (&state::GET_OUTPUT_DERIVATIVES, (values, n_values));
        unsafe {
            values::get_output_derivatives::<M, Fmi3>(instance, call, (vr, nvr), orders, values)
        }
    }

    /// `fmi3DoStep` (section 4.2.1): the step of `fmi2DoStep`, and its
    /// out-arguments: never an event or an early return; `terminateSimulation` with
    /// `fmi3Discard` (the model cannot go on past `lastSuccessfulTime`).
    pub unsafe extern "C" fn fmi3DoStep<M: Model>(
        instance: fmi3Instance, current_communication_point: fmi3Float64,
        communication_step_size: fmi3Float64,
        _no_set_fmu_state_prior_to_current_point: fmi3Boolean,
        event_handling_needed: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
        early_return: *mut fmi3Boolean, last_successful_time: *mut fmi3Float64,
    ) -> fmi3Status {
        let (tc, h) = (current_communication_point, communication_step_size);
        unsafe {
            guard::<M>(instance, &state::DO_STEP, move |inst| {
                let event_handling_needed = out(event_handling_needed, "eventHandlingNeeded")?;
                let terminate_simulation = out(terminate_simulation, "terminateSimulation")?;
                let early_return = out(early_return, "earlyReturn")?;
                let last_successful_time = out(last_successful_time, "lastSuccessfulTime")?;
                let outcome = inst.do_step(tc, h);
                // Never an event or an early return; a discard leaves Step Mode with
                // terminateSimulation: a model discards only when it cannot go on.
                (*event_handling_needed, *early_return) = (false, false);
                *terminate_simulation = matches!(outcome, Err(Fail::Discard(_)));
                *last_successful_time = inst.sim.last_successful_time;
                outcome
            })
        }
    }

    pub unsafe extern "C" fn fmi3ActivateModelPartition<M: Model>(
        instance: fmi3Instance, _clock_reference: fmi3ValueReference, _activation_time: fmi3Float64,
    ) -> fmi3Status {
        unsafe { absent::<M>(instance, &state::ACTIVATE_MODEL_PARTITION) }
    }
}
