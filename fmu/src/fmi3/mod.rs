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

use crate::core::state::{Interface, State};
use crate::core::{guard, Api, Words};
use crate::logging::{Callback, Logger};
use crate::model::Model;
use c::*;

/// FMI 3.0, for the core.
pub enum Fmi3 {}

/// An instance made by one of the `fmi3Instantiate*` functions.
pub type Instance<M> = crate::core::Instance<M, Fmi3>;

impl Api for Fmi3 {
    // "FMI2INST" with "FMI3" mixed into its high half.
    const TAG: u64 = 0x464d_4932_494e_5354 ^ 0x464d_4933_0000_0000;
    const STATE_MAGIC: [u8; 8] = *b"FMI3STAT";
    const SET_TIME_TO_SECOND_LAST_STEP: bool = true;
    const TIME: bool = true;
    const WORDS: Words = Words {
        states: [
            (State::Instantiated, "Instantiated"),
            (State::InitializationMode, "Initialization Mode"),
            (State::ReadyToStep, "Step Mode"),
            (State::StepDiscarded, "Step Mode after a discarded step (terminateSimulation)"),
            (State::EventMode, "Event Mode"),
            (State::ContinuousTimeMode, "Continuous-Time Mode"),
            (State::Terminated, "Terminated"),
            (State::Error, "error"),
            (State::Fatal, "fatal"),
        ],
        // The instantiation functions (FMI 3.0 has no type argument).
        instance_of: ["fmi3InstantiateModelExchange", "fmi3InstantiateCoSimulation"],
        not_served: "not offered to an instance of {as}: {why}",
        absent: "not offered: {why}",
        types: ["Float64", "Int32", "Int32", "Int64", "Boolean"],
        kinds: ["Float64", "Int32", "Boolean", "Enumeration (Int64)"],
        identity: ("instantiationToken", "instantiationToken"),
        free_instance: "fmi3FreeInstance",
        setup_experiment: "fmi3EnterInitializationMode",
        get_fmu_state: "fmi3GetFMUState",
        deserialize_fmu_state: "fmi3DeserializeFMUState",
        serialized_fmu_state_size: "fmi3SerializedFMUStateSize",
        completed_integrator_step: "fmi3CompletedIntegratorStep",
        enter_event_mode: "fmi3EnterEventMode",
        fmu_state: "FMUState",
        states_vector: "continuousStates",
        states_array: "continuousStates[]",
        state_count: "nContinuousStates",
        indicator_count: "nEventIndicators",
        value_references: "valueReferences[]",
        values: "values[]",
        serialized_state: "serializedState[]",
        nominals: "nominals[]",
        categories: "categories[]",
        orders: "orders[]",
        partials: ["unknowns[]", "knowns[]", "values[]", "values[]"],
    };

    fn identity<M: Model>() -> String {
        crate::description::instantiation_token::<M>()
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

/// `function`, one of the `fmi3Instantiate*`, from the arguments all three have; `option` the
/// refusal of the others'.
#[allow(clippy::too_many_arguments)]
unsafe fn instantiate<M: Model>(
    function: &str, interface: Result<Interface, String>, name: fmi3String, token: fmi3String,
    on: bool, env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, option: Option<String>,
    details: impl FnOnce() -> String,
) -> fmi3Instance {
    let logger = move || unsafe { Logger::new(Callback::Fmi3(log), env, name, on) };
    unsafe { guard::instantiate::<M, Fmi3>(function, logger, interface, token, option, details) }
}

#[fmu_macros::exports(fmi3)]
mod functions {
    //! The FMI 3.0 C functions (FMI 3.0.2 section 2.3, `fmi3FunctionTypes.h`), generic over the
    //! model, with exactly the C signatures; [`export_fmu!`](crate::export_fmu) exports each under
    //! its name. Every function with an instance runs in the guard with its entry of the state
    //! table: the entry of its rules (shared with the functions of the same rules), named in
    //! place by an inline `const`, so that the guard reads name and rules through one constant
    //! pointer.
    #![allow(clippy::too_many_arguments)]

    use super::state::*;
    use super::*;
    use crate::core::guard::{absent, do_step, free_instance, guard, set_debug_logging};
    use crate::core::me::{self, Vector::*};
    use crate::core::state::*;
    use crate::core::values::{get, get_output_derivatives, get_reals, none};
    use crate::core::values::{partial_derivatives, set, set_reals};
    use crate::core::{fmu_state as fs, Type::*};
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
        name: fmi3String, token: fmi3String, _: fmi3String, visible: fmi3Boolean, on: fmi3Boolean,
        env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
    ) -> fmi3Instance {
        let interface = match M::INFO.capabilities.model_exchange {
            true => Ok(Interface::ModelExchange),
            false => {
                Err("this FMI 3.0 FMU offers Co-Simulation only (see the model description)".into())
            }
        };
        let function = "fmi3InstantiateModelExchange";
        let details = || format!("by {function} (visible = {visible}, loggingOn = {on})");
        instantiate::<M>(function, interface, name, token, on, env, log, None, details)
    }

    /// `fmi3InstantiateCoSimulation` (section 4.2.1): NULL, after logging why, unless the
    /// instance name is given, the token is this model's, `eventModeUsed` is false (the FMU has
    /// no Event Mode) and no intermediate variables are required (it has none). The logger may
    /// be NULL. `visible`, `earlyReturnAllowed` (the FMU never returns early) and
    /// `intermediateUpdate` (it has no intermediate updates) have no effect; `resourcePath` is
    /// not needed.
    pub unsafe extern "C" fn fmi3InstantiateCoSimulation<M: Model>(
        name: fmi3String, token: fmi3String, _: fmi3String, visible: fmi3Boolean, on: fmi3Boolean,
        event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean,
        _: *const fmi3ValueReference, n_required_intermediate_variables: usize,
        env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback,
        _: fmi3IntermediateUpdateCallback,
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
        let details = || {
            format!("by fmi3InstantiateCoSimulation (visible = {visible}, loggingOn = {on}, earlyReturnAllowed = {early_return_allowed})")
        };
        let (function, interface) = ("fmi3InstantiateCoSimulation", Ok(Interface::CoSimulation));
        instantiate::<M>(function, interface, name, token, on, env, log, option, details)
    }

    /// `fmi3InstantiateScheduledExecution`: NULL, after logging why.
    pub unsafe extern "C" fn fmi3InstantiateScheduledExecution<M: Model>(
        name: fmi3String, token: fmi3String, _: fmi3String, _: fmi3Boolean, on: fmi3Boolean,
        env: fmi3InstanceEnvironment, log: fmi3LogMessageCallback, _: fmi3ClockUpdateCallback,
        _: fmi3LockPreemptionCallback, _: fmi3UnlockPreemptionCallback,
    ) -> fmi3Instance {
        let interface = Err("this FMU does not offer Scheduled Execution".into());
        let function = "fmi3InstantiateScheduledExecution";
        instantiate::<M>(function, interface, name, token, on, env, log, None, String::new)
    }

    pub unsafe extern "C" fn fmi3FreeInstance<M: Model>(c: fmi3Instance) {
        free_instance::<M, Fmi3>(c)
    }

    /// `fmi3SetDebugLogging` (section 2.3.2): `nCategories == 0` means every category.
    pub unsafe extern "C" fn fmi3SetDebugLogging<M: Model>(
        c: fmi3Instance, on: fmi3Boolean, n: usize, categories: *const fmi3String,
    ) -> fmi3Status {
        let call = &const { ANYWHERE.named("fmi3SetDebugLogging") };
        set_debug_logging::<M, Fmi3, _>(c, call, on, n, categories)
    }

    /// `fmi3EnterInitializationMode` (section 2.3.4) with the experiment: the
    /// tolerance, start and (optional) stop time.
    pub unsafe extern "C" fn fmi3EnterInitializationMode<M: Model>(
        c: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64,
        start_time: fmi3Float64, stop_time_defined: fmi3Boolean, stop_time: fmi3Float64,
    ) -> fmi3Status {
        let call = &const { INSTANTIATED_ONLY.named("fmi3EnterInitializationMode") };
        let (tolerance, stop) =
            (tolerance_defined.then_some(tolerance), stop_time_defined.then_some(stop_time));
        guard::<M, Fmi3>(c, call, move |i| {
            let res = i.setup_experiment(tolerance, start_time, stop)?;
            i.enter_initialization_mode()?;
            Ok(res)
        })
    }

    /// Leaves for Step Mode (Co-Simulation: no Event Mode) or Event Mode (Model Exchange).
    pub unsafe extern "C" fn fmi3ExitInitializationMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        let exit = |i: &mut Instance<M>| i.exit_initialization_mode();
        guard::<M, Fmi3>(c, &const { INITIALIZING.named("fmi3ExitInitializationMode") }, exit)
    }

    /// From Continuous-Time Mode (Model Exchange).
    pub unsafe extern "C" fn fmi3EnterEventMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        let call = &const { ENTER_EVENT_MODE.named("fmi3EnterEventMode") };
        me::enter_mode::<M, Fmi3>(c, call, State::EventMode)
    }

    pub unsafe extern "C" fn fmi3Terminate<M: Model>(c: fmi3Instance) -> fmi3Status {
        guard::<M, Fmi3>(c, &const { TERMINATING.named("fmi3Terminate") }, |i| i.terminate())
    }

    /// Back to Instantiated, as after instantiation.
    pub unsafe extern "C" fn fmi3Reset<M: Model>(c: fmi3Instance) -> fmi3Status {
        guard::<M, Fmi3>(c, &const { RESTORING.named("fmi3Reset") }, |i| i.reset())
    }

    pub unsafe extern "C" fn fmi3GetFloat32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3Float32, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetFloat32") }, vr, nvr, nv)
    }

    /// Float64 variables and `time`.
    pub unsafe extern "C" fn fmi3GetFloat64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *mut fmi3Float64, nv: usize,
    ) -> fmi3Status {
        get_reals::<M, Fmi3>(c, &const { GETTING.named("fmi3GetFloat64") }, vr, nvr, v, nv)
    }

    pub unsafe extern "C" fn fmi3GetInt8<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3Int8, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetInt8") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetUInt8<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3UInt8, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetUInt8") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetInt16<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3Int16, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetInt16") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetUInt16<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3UInt16, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetUInt16") }, vr, nvr, nv)
    }

    /// Integer variables (FMI 2.0's Integer is FMI 3.0's Int32).
    pub unsafe extern "C" fn fmi3GetInt32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *mut fmi3Int32, nv: usize,
    ) -> fmi3Status {
        get::<M, Fmi3, _>(c, &const { GETTING.named("fmi3GetInt32") }, vr, nvr, v, nv, Int32)
    }

    pub unsafe extern "C" fn fmi3GetUInt32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3UInt32, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetUInt32") }, vr, nvr, nv)
    }

    /// Enumerations (section 2.4.7.5: their values are Int64).
    pub unsafe extern "C" fn fmi3GetInt64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *mut fmi3Int64, nv: usize,
    ) -> fmi3Status {
        get::<M, Fmi3, _>(c, &const { GETTING.named("fmi3GetInt64") }, vr, nvr, v, nv, Enumeration)
    }

    pub unsafe extern "C" fn fmi3GetUInt64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3UInt64, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetUInt64") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetBoolean<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *mut fmi3Boolean, nv: usize,
    ) -> fmi3Status {
        get::<M, Fmi3, _>(c, &const { GETTING.named("fmi3GetBoolean") }, vr, nvr, v, nv, Boolean)
    }

    pub unsafe extern "C" fn fmi3GetString<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut fmi3String, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetString") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetBinary<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *mut usize, _: *mut fmi3Binary, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { GETTING.named("fmi3GetBinary") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3GetClock<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *mut fmi3Clock,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3GetClock") })
    }

    pub unsafe extern "C" fn fmi3SetFloat32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3Float32, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetFloat32") }, vr, nvr, nv)
    }

    /// All or none, with the checks of `fmi2SetReal`; `time` is never settable; in
    /// Continuous-Time Mode continuous states too.
    pub unsafe extern "C" fn fmi3SetFloat64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *const fmi3Float64, nv: usize,
    ) -> fmi3Status {
        set_reals::<M, Fmi3>(c, &const { SETTING.named("fmi3SetFloat64") }, vr, nvr, v, nv)
    }

    pub unsafe extern "C" fn fmi3SetInt8<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3Int8, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetInt8") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetUInt8<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3UInt8, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetUInt8") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetInt16<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3Int16, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetInt16") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetUInt16<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3UInt16, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetUInt16") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetInt32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *const fmi3Int32, nv: usize,
    ) -> fmi3Status {
        set::<M, Fmi3, _>(c, &const { SETTING.named("fmi3SetInt32") }, vr, nvr, v, nv, Int32)
    }

    pub unsafe extern "C" fn fmi3SetUInt32<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3UInt32, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetUInt32") }, vr, nvr, nv)
    }

    /// Enumerations: a value must be one of the type's items.
    pub unsafe extern "C" fn fmi3SetInt64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *const fmi3Int64, nv: usize,
    ) -> fmi3Status {
        set::<M, Fmi3, _>(c, &const { SETTING.named("fmi3SetInt64") }, vr, nvr, v, nv, Enumeration)
    }

    pub unsafe extern "C" fn fmi3SetUInt64<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3UInt64, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetUInt64") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetBoolean<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, v: *const fmi3Boolean, nv: usize,
    ) -> fmi3Status {
        set::<M, Fmi3, _>(c, &const { SETTING.named("fmi3SetBoolean") }, vr, nvr, v, nv, Boolean)
    }

    pub unsafe extern "C" fn fmi3SetString<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const fmi3String, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetString") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetBinary<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, _: *const usize, _: *const fmi3Binary, nv: usize,
    ) -> fmi3Status {
        none::<M, Fmi3>(c, &const { SETTING.named("fmi3SetBinary") }, vr, nvr, nv)
    }

    pub unsafe extern "C" fn fmi3SetClock<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *const fmi3Clock,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3SetClock") })
    }

    /// The dependencies of an unknown in the current state (section 2.3.9): the
    /// model description's `InitialUnknown` in Instantiated and Initialization
    /// Mode, its `Output` or `ContinuousStateDerivative` after.
    pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies<M: Model>(
        c: fmi3Instance, vr: fmi3ValueReference, n: *mut usize,
    ) -> fmi3Status {
        imp::number_of_dependencies::<M>(c, vr, n)
    }

    pub unsafe extern "C" fn fmi3GetVariableDependencies<M: Model>(
        c: fmi3Instance, dependent: fmi3ValueReference, elements: *mut usize,
        independents: *mut fmi3ValueReference, independent_elements: *mut usize,
        kinds: *mut fmi3DependencyKind, n: usize,
    ) -> fmi3Status {
        imp::dependencies::<M>(c, dependent, elements, independents, independent_elements, kinds, n)
    }

    /// FMU states (section 2.3.6): as for FMI 2.0, tagged with the instantiation
    /// token, so that a state of one version is refused by the other.
    pub unsafe extern "C" fn fmi3GetFMUState<M: Model>(
        c: fmi3Instance, s: *mut fmi3FMUState,
    ) -> fmi3Status {
        fs::get::<M, Fmi3>(c, &const { ANYWHERE.named("fmi3GetFMUState") }, s)
    }

    pub unsafe extern "C" fn fmi3SetFMUState<M: Model>(
        c: fmi3Instance, s: fmi3FMUState,
    ) -> fmi3Status {
        fs::set::<M, Fmi3>(c, &const { RESTORING.named("fmi3SetFMUState") }, s)
    }

    pub unsafe extern "C" fn fmi3FreeFMUState<M: Model>(
        c: fmi3Instance, s: *mut fmi3FMUState,
    ) -> fmi3Status {
        fs::free::<M, Fmi3>(c, &const { ANYWHERE.named("fmi3FreeFMUState") }, s)
    }

    pub unsafe extern "C" fn fmi3SerializedFMUStateSize<M: Model>(
        c: fmi3Instance, s: fmi3FMUState, size: *mut usize,
    ) -> fmi3Status {
        fs::size::<M, Fmi3>(c, &const { ANYWHERE.named("fmi3SerializedFMUStateSize") }, s, size)
    }

    pub unsafe extern "C" fn fmi3SerializeFMUState<M: Model>(
        c: fmi3Instance, s: fmi3FMUState, bytes: *mut fmi3Byte, size: usize,
    ) -> fmi3Status {
        let call = &const { ANYWHERE.named("fmi3SerializeFMUState") };
        fs::serialize_to::<M, Fmi3, _>(c, call, s, bytes, size)
    }

    pub unsafe extern "C" fn fmi3DeserializeFMUState<M: Model>(
        c: fmi3Instance, bytes: *const fmi3Byte, size: usize, s: *mut fmi3FMUState,
    ) -> fmi3Status {
        let call = &const { ANYWHERE.named("fmi3DeserializeFMUState") };
        fs::deserialize_to::<M, Fmi3, _>(c, call, bytes, size, s)
    }

    /// `sensitivity = J seed` (section 2.3.11); `nSeed` is `nKnowns`,
    /// `nSensitivity` is `nUnknowns`.
    pub unsafe extern "C" fn fmi3GetDirectionalDerivative<M: Model>(
        c: fmi3Instance, u: Vr, nu: usize, k: Vr, nk: usize, s: *const fmi3Float64, ns: usize,
        r: *mut fmi3Float64, nr: usize,
    ) -> fmi3Status {
        let call = &const { GETTING.named("fmi3GetDirectionalDerivative") };
        partial_derivatives::<M, Fmi3>(c, call, false, u, nu, k, nk, s, ns, r, nr)
    }

    /// `sensitivity = seed^T J`; `nSeed` is `nUnknowns`, `nSensitivity` is `nKnowns`.
    pub unsafe extern "C" fn fmi3GetAdjointDerivative<M: Model>(
        c: fmi3Instance, u: Vr, nu: usize, k: Vr, nk: usize, s: *const fmi3Float64, ns: usize,
        r: *mut fmi3Float64, nr: usize,
    ) -> fmi3Status {
        let call = &const { GETTING.named("fmi3GetAdjointDerivative") };
        partial_derivatives::<M, Fmi3>(c, call, true, u, nu, k, nk, s, ns, r, nr)
    }

    pub unsafe extern "C" fn fmi3EnterConfigurationMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CONFIGURATION.named("fmi3EnterConfigurationMode") })
    }

    pub unsafe extern "C" fn fmi3ExitConfigurationMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CONFIGURATION.named("fmi3ExitConfigurationMode") })
    }

    pub unsafe extern "C" fn fmi3GetIntervalDecimal<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *mut fmi3Float64, _: *mut fmi3IntervalQualifier,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3GetIntervalDecimal") })
    }

    pub unsafe extern "C" fn fmi3GetIntervalFraction<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *mut fmi3UInt64, _: *mut fmi3UInt64,
        _: *mut fmi3IntervalQualifier,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3GetIntervalFraction") })
    }

    pub unsafe extern "C" fn fmi3GetShiftDecimal<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *mut fmi3Float64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3GetShiftDecimal") })
    }

    pub unsafe extern "C" fn fmi3GetShiftFraction<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *mut fmi3UInt64, _: *mut fmi3UInt64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3GetShiftFraction") })
    }

    pub unsafe extern "C" fn fmi3SetIntervalDecimal<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *const fmi3Float64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3SetIntervalDecimal") })
    }

    pub unsafe extern "C" fn fmi3SetIntervalFraction<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *const fmi3UInt64, _: *const fmi3UInt64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3SetIntervalFraction") })
    }

    pub unsafe extern "C" fn fmi3SetShiftDecimal<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *const fmi3Float64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3SetShiftDecimal") })
    }

    pub unsafe extern "C" fn fmi3SetShiftFraction<M: Model>(
        c: fmi3Instance, _: Vr, _: usize, _: *const fmi3UInt64, _: *const fmi3UInt64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { CLOCKS.named("fmi3SetShiftFraction") })
    }

    pub unsafe extern "C" fn fmi3EvaluateDiscreteStates<M: Model>(c: fmi3Instance) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { EVENTS.named("fmi3EvaluateDiscreteStates") })
    }

    /// Section 2.3.5: nothing to update, no next event (the models have no events).
    pub unsafe extern "C" fn fmi3UpdateDiscreteStates<M: Model>(
        c: fmi3Instance, need_update: *mut fmi3Boolean, terminate: *mut fmi3Boolean,
        nominals_changed: *mut fmi3Boolean, values_changed: *mut fmi3Boolean,
        next_time_defined: *mut fmi3Boolean, next_time: *mut fmi3Float64,
    ) -> fmi3Status {
        let call = &const { UPDATE_DISCRETE_STATES.named("fmi3UpdateDiscreteStates") };
        let (u, t, n, v, d) =
            (need_update, terminate, nominals_changed, values_changed, next_time_defined);
        me::update_discrete_states::<M, Fmi3>(c, call, u, t, n, v, d, next_time)
    }

    /// Model Exchange (section 3.2): the core's semantics (`core::me`),
    /// with FMI 3.0's names and types; `nContinuousStates` and `nEventIndicators` must
    /// be the model's numbers, states and time finite.
    pub unsafe extern "C" fn fmi3EnterContinuousTimeMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        let call = &const { ME_EVENT.named("fmi3EnterContinuousTimeMode") };
        let state = State::ContinuousTimeMode;
        me::enter_mode::<M, Fmi3>(c, call, state)
    }

    /// No step event, no end; `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states
    /// are full copies).
    pub unsafe extern "C" fn fmi3CompletedIntegratorStep<M: Model>(
        c: fmi3Instance, no_set_prior: fmi3Boolean, enter_event_mode: *mut fmi3Boolean,
        terminate: *mut fmi3Boolean,
    ) -> fmi3Status {
        let call = &const { ME_CONTINUOUS.named("fmi3CompletedIntegratorStep") };
        let (e, t) = (enter_event_mode, terminate);
        me::completed_integrator_step::<M, Fmi3, _>(c, call, no_set_prior, e, t)
    }

    pub unsafe extern "C" fn fmi3SetTime<M: Model>(
        c: fmi3Instance, time: fmi3Float64,
    ) -> fmi3Status {
        me::set_time::<M, Fmi3>(c, &const { ME_CONTINUOUS.named("fmi3SetTime") }, time)
    }

    pub unsafe extern "C" fn fmi3SetContinuousStates<M: Model>(
        c: fmi3Instance, x: *const fmi3Float64, nx: usize,
    ) -> fmi3Status {
        let call = &const { ME_CONTINUOUS.named("fmi3SetContinuousStates") };
        me::set_continuous_states::<M, Fmi3>(c, call, x, nx)
    }

    pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives<M: Model>(
        c: fmi3Instance, d: *mut fmi3Float64, n: usize,
    ) -> fmi3Status {
        let call = &const { ME_EVALUATED.named("fmi3GetContinuousStateDerivatives") };
        me::get::<M, Fmi3>(c, call, Derivatives, d, n)
    }

    pub unsafe extern "C" fn fmi3GetEventIndicators<M: Model>(
        c: fmi3Instance, i: *mut fmi3Float64, n: usize,
    ) -> fmi3Status {
        let call = &const { ME_EVALUATED.named("fmi3GetEventIndicators") };
        me::get::<M, Fmi3>(c, call, EventIndicators, i, n)
    }

    pub unsafe extern "C" fn fmi3GetContinuousStates<M: Model>(
        c: fmi3Instance, x: *mut fmi3Float64, n: usize,
    ) -> fmi3Status {
        let call = &const { ME_EVALUATED.named("fmi3GetContinuousStates") };
        me::get::<M, Fmi3>(c, call, States, x, n)
    }

    pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates<M: Model>(
        c: fmi3Instance, x: *mut fmi3Float64, n: usize,
    ) -> fmi3Status {
        let call = &const { ME_EVALUATED.named("fmi3GetNominalsOfContinuousStates") };
        me::get::<M, Fmi3>(c, call, Nominals, x, n)
    }

    pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators<M: Model>(
        c: fmi3Instance, n: *mut usize,
    ) -> fmi3Status {
        let call = &const { ME_NUMBERS.named("fmi3GetNumberOfEventIndicators") };
        me::number_of::<M, Fmi3>(c, call, true, n)
    }

    pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates<M: Model>(
        c: fmi3Instance, n: *mut usize,
    ) -> fmi3Status {
        let call = &const { ME_NUMBERS.named("fmi3GetNumberOfContinuousStates") };
        me::number_of::<M, Fmi3>(c, call, false, n)
    }

    pub unsafe extern "C" fn fmi3EnterStepMode<M: Model>(c: fmi3Instance) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { EVENTS.named("fmi3EnterStepMode") })
    }

    /// Outputs only, orders 1 to `maxOutputDerivativeOrder`; `nValues` is
    /// `nValueReferences`.
    pub unsafe extern "C" fn fmi3GetOutputDerivatives<M: Model>(
        c: fmi3Instance, vr: Vr, nvr: usize, orders: *const fmi3Int32, v: *mut fmi3Float64,
        nv: usize,
    ) -> fmi3Status {
        let call = &const { OUTPUT_DERIVATIVES.named("fmi3GetOutputDerivatives") };
        get_output_derivatives::<M, Fmi3>(c, call, vr, nvr, orders, v, nv)
    }

    /// `fmi3DoStep` (section 4.2.1): the step of `fmi2DoStep`, and its
    /// out-arguments: never an event or an early return; `terminateSimulation` with
    /// `fmi3Discard` (the model cannot go on past `lastSuccessfulTime`).
    pub unsafe extern "C" fn fmi3DoStep<M: Model>(
        c: fmi3Instance, tc: fmi3Float64, h: fmi3Float64, no_set_prior: fmi3Boolean,
        event: *mut fmi3Boolean, terminate: *mut fmi3Boolean, early_return: *mut fmi3Boolean,
        last_successful_time: *mut fmi3Float64,
    ) -> fmi3Status {
        let (n, e, t, r, l) = (no_set_prior, event, terminate, early_return, last_successful_time);
        do_step::<M, Fmi3>(c, &const { STEPPING.named("fmi3DoStep") }, tc, h, n, e, t, r, l)
    }

    pub unsafe extern "C" fn fmi3ActivateModelPartition<M: Model>(
        c: fmi3Instance, _: fmi3ValueReference, _: fmi3Float64,
    ) -> fmi3Status {
        absent::<M, Fmi3>(c, &const { SCHEDULED.named("fmi3ActivateModelPartition") })
    }
}
