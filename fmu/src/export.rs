//! [`export_fmu!`](crate::export_fmu): the `#[no_mangle]` C functions of one model, each a
//! one-line forward to the generic function of its name in [`crate::fmi2`] or [`crate::fmi3`].
//!
//! The lists below are the C signatures of `fmi2FunctionTypes.h` and `fmi3FunctionTypes.h`
//! (`tests/abi.rs` and `tests/abi_fmi3.rs` prove them equal to `fmi-sys`'s); `<M>` marks a
//! function generic over the model.

/// Exports every FMI 2.0 function (co-simulation and Model Exchange: `fmi2Instantiate` refuses
/// `fmi2ModelExchange` unless the model offers it) and every FMI 3.0 function for model type
/// `$model` from the calling `cdylib` crate, with the standards' C names and signatures. Call
/// it once, at the root of the model's one-line FMU crate (`crate-type = ["cdylib"]`):
/// `fmu::export_fmu!(my_model::MyModel);`. The symbols are `#[no_mangle]`, so only that crate
/// calls it: the model crate itself stays a plain library that any binary can link beside
/// other models.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        // Blocks, so that the C type names are in scope without being imported into the
        // caller's crate root.
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi2::c::*;
    $crate::__fmi2_functions!($crate::__forward; fmi2, $model);
        };
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi3::c::*;
    $crate::__fmi3_functions!($crate::__forward; fmi3, $model);
        };
    };
}

/// The `#[no_mangle]` forwards of a list, to `$crate::$version::<name>`.
#[doc(hidden)]
#[macro_export]
macro_rules! __forward {
    ([$version:ident, $model:ty]
     $($group:ident {
         $($name:ident $(<$m:ident>)? ($($arg:ident: $t:ty),* $(,)?) $(-> $ret:ty)?;)*
     })*) => {$($(
        /// Exported by `fmu::export_fmu!`.
        ///
        /// # Safety
        /// The pointer rules of the FMI standard (see `fmu::fmi2`).
        #[no_mangle]
        #[allow(non_snake_case, clippy::too_many_arguments)]
        pub unsafe extern "C" fn $name($($arg: $t),*) $(-> $ret)? {
            unsafe { $crate::$version::$name $(::<$crate::__model!($m, $model)>)? ($($arg),*) }
        }
    )*)*};
}

/// The model type of a forward (`$m` only marks the function as generic).
#[doc(hidden)]
#[macro_export]
macro_rules! __model {
    ($m:ident, $model:ty) => {
        $model
    };
}

/// The FMI 2.0 functions (FMI 2.0.5 `fmi2FunctionTypes.h`: co-simulation, then Model Exchange),
/// given to `$then!` after `[$($extra)*]`, in three groups: `plain` (no instance, not generic),
/// `raw` (instantiating and freeing) and `guarded` (the functions of an instance, which come
/// first in their arguments).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_functions {
    ($then:path; $($extra:tt)*) => {
        $then! {
            [$($extra)*]
            plain {
                fmi2GetTypesPlatform() -> *const c_char;
                fmi2GetVersion() -> *const c_char;
            }
            raw {
                fmi2Instantiate<M>(
                    instance_name: fmi2String, fmu_type: fmi2Type, fmu_guid: fmi2String,
                    fmu_resource_location: fmi2String, functions: *const fmi2CallbackFunctions,
                    visible: fmi2Boolean, logging_on: fmi2Boolean,
                ) -> fmi2Component;
                fmi2FreeInstance<M>(c: fmi2Component);
            }
            guarded {
                fmi2GetReal<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Real,
                ) -> fmi2Status;
                fmi2SetReal<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Real,
                ) -> fmi2Status;
                fmi2DoStep<M>(
                    c: fmi2Component, current_communication_point: fmi2Real,
                    communication_step_size: fmi2Real,
                    no_set_fmu_state_prior_to_current_point: fmi2Boolean,
                ) -> fmi2Status;
                fmi2SetDebugLogging<M>(
                    c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize,
                    categories: *const fmi2String,
                ) -> fmi2Status;
                fmi2SetupExperiment<M>(
                    c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real,
                    start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real,
                ) -> fmi2Status;
                fmi2EnterInitializationMode<M>(c: fmi2Component) -> fmi2Status;
                fmi2ExitInitializationMode<M>(c: fmi2Component) -> fmi2Status;
                fmi2Terminate<M>(c: fmi2Component) -> fmi2Status;
                fmi2Reset<M>(c: fmi2Component) -> fmi2Status;
                fmi2GetInteger<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Integer,
                ) -> fmi2Status;
                fmi2GetBoolean<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2Boolean,
                ) -> fmi2Status;
                fmi2GetString<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *mut fmi2String,
                ) -> fmi2Status;
                fmi2SetInteger<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Integer,
                ) -> fmi2Status;
                fmi2SetBoolean<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2Boolean,
                ) -> fmi2Status;
                fmi2SetString<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    value: *const fmi2String,
                ) -> fmi2Status;
                fmi2GetFMUstate<M>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate<M>(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate<M>(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize<M>(
                    c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize,
                ) -> fmi2Status;
                fmi2SerializeFMUstate<M>(
                    c: fmi2Component, fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte,
                    size: usize,
                ) -> fmi2Status;
                fmi2DeSerializeFMUstate<M>(
                    c: fmi2Component, serialized_state: *const fmi2Byte, size: usize,
                    fmu_state: *mut fmi2FMUstate,
                ) -> fmi2Status;
                fmi2GetDirectionalDerivative<M>(
                    c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize,
                    v_known_ref: *const fmi2ValueReference, n_known: usize,
                    dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real,
                ) -> fmi2Status;
                fmi2SetRealInputDerivatives<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    order: *const fmi2Integer, value: *const fmi2Real,
                ) -> fmi2Status;
                fmi2GetRealOutputDerivatives<M>(
                    c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize,
                    order: *const fmi2Integer, value: *mut fmi2Real,
                ) -> fmi2Status;
                fmi2CancelStep<M>(c: fmi2Component) -> fmi2Status;
                fmi2GetStatus<M>(
                    c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status,
                ) -> fmi2Status;
                fmi2GetRealStatus<M>(
                    c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real,
                ) -> fmi2Status;
                fmi2GetIntegerStatus<M>(
                    c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer,
                ) -> fmi2Status;
                fmi2GetBooleanStatus<M>(
                    c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean,
                ) -> fmi2Status;
                fmi2GetStringStatus<M>(
                    c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String,
                ) -> fmi2Status;
                fmi2EnterEventMode<M>(c: fmi2Component) -> fmi2Status;
                fmi2NewDiscreteStates<M>(
                    c: fmi2Component, event_info: *mut fmi2EventInfo,
                ) -> fmi2Status;
                fmi2EnterContinuousTimeMode<M>(c: fmi2Component) -> fmi2Status;
                fmi2CompletedIntegratorStep<M>(
                    c: fmi2Component, no_set_fmu_state_prior_to_current_point: fmi2Boolean,
                    enter_event_mode: *mut fmi2Boolean, terminate_simulation: *mut fmi2Boolean,
                ) -> fmi2Status;
                fmi2SetTime<M>(c: fmi2Component, time: fmi2Real) -> fmi2Status;
                fmi2SetContinuousStates<M>(
                    c: fmi2Component, x: *const fmi2Real, nx: usize,
                ) -> fmi2Status;
                fmi2GetDerivatives<M>(
                    c: fmi2Component, derivatives: *mut fmi2Real, nx: usize,
                ) -> fmi2Status;
                fmi2GetEventIndicators<M>(
                    c: fmi2Component, event_indicators: *mut fmi2Real, ni: usize,
                ) -> fmi2Status;
                fmi2GetContinuousStates<M>(
                    c: fmi2Component, x: *mut fmi2Real, nx: usize,
                ) -> fmi2Status;
                fmi2GetNominalsOfContinuousStates<M>(
                    c: fmi2Component, x_nominal: *mut fmi2Real, nx: usize,
                ) -> fmi2Status;
            }
        }
    };
}

/// The FMI 3.0 functions (FMI 3.0.2 section 2.3, `fmi3FunctionTypes.h`), as
/// [`__fmi2_functions!`](crate::__fmi2_functions).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_functions {
    ($then:path; $($extra:tt)*) => {
        $then! {
            [$($extra)*]
            plain {
                fmi3GetVersion() -> *const c_char;
            }
            raw {
                fmi3InstantiateModelExchange<M>(
                    instance_name: fmi3String, instantiation_token: fmi3String,
                    resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean,
                    instance_environment: fmi3InstanceEnvironment,
                    log_message: fmi3LogMessageCallback,
                ) -> fmi3Instance;
                fmi3InstantiateCoSimulation<M>(
                    instance_name: fmi3String, instantiation_token: fmi3String,
                    resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean,
                    event_mode_used: fmi3Boolean, early_return_allowed: fmi3Boolean,
                    required_intermediate_variables: *const fmi3ValueReference,
                    n_required_intermediate_variables: usize,
                    instance_environment: fmi3InstanceEnvironment,
                    log_message: fmi3LogMessageCallback,
                    intermediate_update: fmi3IntermediateUpdateCallback,
                ) -> fmi3Instance;
                fmi3InstantiateScheduledExecution<M>(
                    instance_name: fmi3String, instantiation_token: fmi3String,
                    resource_path: fmi3String, visible: fmi3Boolean, logging_on: fmi3Boolean,
                    instance_environment: fmi3InstanceEnvironment,
                    log_message: fmi3LogMessageCallback, clock_update: fmi3ClockUpdateCallback,
                    lock_preemption: fmi3LockPreemptionCallback,
                    unlock_preemption: fmi3UnlockPreemptionCallback,
                ) -> fmi3Instance;
                fmi3FreeInstance<M>(instance: fmi3Instance);
            }
            guarded {
                fmi3SetDebugLogging<M>(
                    instance: fmi3Instance, logging_on: fmi3Boolean, n_categories: usize,
                    categories: *const fmi3String,
                ) -> fmi3Status;
                fmi3EnterInitializationMode<M>(
                    instance: fmi3Instance, tolerance_defined: fmi3Boolean, tolerance: fmi3Float64,
                    start_time: fmi3Float64, stop_time_defined: fmi3Boolean,
                    stop_time: fmi3Float64,
                ) -> fmi3Status;
                fmi3ExitInitializationMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3EnterEventMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3Terminate<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3Reset<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3GetFloat32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Float32, n_values: usize,
                ) -> fmi3Status;
                fmi3GetFloat64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Float64, n_values: usize,
                ) -> fmi3Status;
                fmi3GetInt8<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int8, n_values: usize,
                ) -> fmi3Status;
                fmi3GetUInt8<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt8, n_values: usize,
                ) -> fmi3Status;
                fmi3GetInt16<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int16, n_values: usize,
                ) -> fmi3Status;
                fmi3GetUInt16<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt16, n_values: usize,
                ) -> fmi3Status;
                fmi3GetInt32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int32, n_values: usize,
                ) -> fmi3Status;
                fmi3GetUInt32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt32, n_values: usize,
                ) -> fmi3Status;
                fmi3GetInt64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Int64, n_values: usize,
                ) -> fmi3Status;
                fmi3GetUInt64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3UInt64, n_values: usize,
                ) -> fmi3Status;
                fmi3GetBoolean<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Boolean, n_values: usize,
                ) -> fmi3Status;
                fmi3GetString<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3String, n_values: usize,
                ) -> fmi3Status;
                fmi3GetBinary<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    value_sizes: *mut usize, values: *mut fmi3Binary, n_values: usize,
                ) -> fmi3Status;
                fmi3GetClock<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *mut fmi3Clock,
                ) -> fmi3Status;
                fmi3SetFloat32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Float32, n_values: usize,
                ) -> fmi3Status;
                fmi3SetFloat64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Float64, n_values: usize,
                ) -> fmi3Status;
                fmi3SetInt8<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int8, n_values: usize,
                ) -> fmi3Status;
                fmi3SetUInt8<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt8, n_values: usize,
                ) -> fmi3Status;
                fmi3SetInt16<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int16, n_values: usize,
                ) -> fmi3Status;
                fmi3SetUInt16<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt16, n_values: usize,
                ) -> fmi3Status;
                fmi3SetInt32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int32, n_values: usize,
                ) -> fmi3Status;
                fmi3SetUInt32<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt32, n_values: usize,
                ) -> fmi3Status;
                fmi3SetInt64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Int64, n_values: usize,
                ) -> fmi3Status;
                fmi3SetUInt64<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3UInt64, n_values: usize,
                ) -> fmi3Status;
                fmi3SetBoolean<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Boolean, n_values: usize,
                ) -> fmi3Status;
                fmi3SetString<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3String, n_values: usize,
                ) -> fmi3Status;
                fmi3SetBinary<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    value_sizes: *const usize, values: *const fmi3Binary, n_values: usize,
                ) -> fmi3Status;
                fmi3SetClock<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    values: *const fmi3Clock,
                ) -> fmi3Status;
                fmi3GetNumberOfVariableDependencies<M>(
                    instance: fmi3Instance, value_reference: fmi3ValueReference,
                    n_dependencies: *mut usize,
                ) -> fmi3Status;
                fmi3GetVariableDependencies<M>(
                    instance: fmi3Instance, dependent: fmi3ValueReference,
                    element_indices_of_dependent: *mut usize,
                    independents: *mut fmi3ValueReference,
                    element_indices_of_independents: *mut usize,
                    dependency_kinds: *mut fmi3DependencyKind, n_dependencies: usize,
                ) -> fmi3Status;
                fmi3GetFMUState<M>(
                    instance: fmi3Instance, fmu_state: *mut fmi3FMUState,
                ) -> fmi3Status;
                fmi3SetFMUState<M>(instance: fmi3Instance, fmu_state: fmi3FMUState) -> fmi3Status;
                fmi3FreeFMUState<M>(
                    instance: fmi3Instance, fmu_state: *mut fmi3FMUState,
                ) -> fmi3Status;
                fmi3SerializedFMUStateSize<M>(
                    instance: fmi3Instance, fmu_state: fmi3FMUState, size: *mut usize,
                ) -> fmi3Status;
                fmi3SerializeFMUState<M>(
                    instance: fmi3Instance, fmu_state: fmi3FMUState,
                    serialized_state: *mut fmi3Byte, size: usize,
                ) -> fmi3Status;
                fmi3DeserializeFMUState<M>(
                    instance: fmi3Instance, serialized_state: *const fmi3Byte, size: usize,
                    fmu_state: *mut fmi3FMUState,
                ) -> fmi3Status;
                fmi3GetDirectionalDerivative<M>(
                    instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
                    knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
                    n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize,
                ) -> fmi3Status;
                fmi3GetAdjointDerivative<M>(
                    instance: fmi3Instance, unknowns: *const fmi3ValueReference, n_unknowns: usize,
                    knowns: *const fmi3ValueReference, n_knowns: usize, seed: *const fmi3Float64,
                    n_seed: usize, sensitivity: *mut fmi3Float64, n_sensitivity: usize,
                ) -> fmi3Status;
                fmi3EnterConfigurationMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3ExitConfigurationMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3GetIntervalDecimal<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    intervals: *mut fmi3Float64, qualifiers: *mut fmi3IntervalQualifier,
                ) -> fmi3Status;
                fmi3GetIntervalFraction<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
                    qualifiers: *mut fmi3IntervalQualifier,
                ) -> fmi3Status;
                fmi3GetShiftDecimal<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    shifts: *mut fmi3Float64,
                ) -> fmi3Status;
                fmi3GetShiftFraction<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *mut fmi3UInt64, resolutions: *mut fmi3UInt64,
                ) -> fmi3Status;
                fmi3SetIntervalDecimal<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    intervals: *const fmi3Float64,
                ) -> fmi3Status;
                fmi3SetIntervalFraction<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *const fmi3UInt64, resolutions: *const fmi3UInt64,
                ) -> fmi3Status;
                fmi3SetShiftDecimal<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    shifts: *const fmi3Float64,
                ) -> fmi3Status;
                fmi3SetShiftFraction<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    counters: *const fmi3UInt64, resolutions: *const fmi3UInt64,
                ) -> fmi3Status;
                fmi3EvaluateDiscreteStates<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3UpdateDiscreteStates<M>(
                    instance: fmi3Instance, discrete_states_need_update: *mut fmi3Boolean,
                    terminate_simulation: *mut fmi3Boolean,
                    nominals_of_continuous_states_changed: *mut fmi3Boolean,
                    values_of_continuous_states_changed: *mut fmi3Boolean,
                    next_event_time_defined: *mut fmi3Boolean, next_event_time: *mut fmi3Float64,
                ) -> fmi3Status;
                fmi3EnterContinuousTimeMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3CompletedIntegratorStep<M>(
                    instance: fmi3Instance, no_set_fmu_state_prior_to_current_point: fmi3Boolean,
                    enter_event_mode: *mut fmi3Boolean, terminate_simulation: *mut fmi3Boolean,
                ) -> fmi3Status;
                fmi3SetTime<M>(instance: fmi3Instance, time: fmi3Float64) -> fmi3Status;
                fmi3SetContinuousStates<M>(
                    instance: fmi3Instance, continuous_states: *const fmi3Float64,
                    n_continuous_states: usize,
                ) -> fmi3Status;
                fmi3GetContinuousStateDerivatives<M>(
                    instance: fmi3Instance, derivatives: *mut fmi3Float64,
                    n_continuous_states: usize,
                ) -> fmi3Status;
                fmi3GetEventIndicators<M>(
                    instance: fmi3Instance, event_indicators: *mut fmi3Float64,
                    n_event_indicators: usize,
                ) -> fmi3Status;
                fmi3GetContinuousStates<M>(
                    instance: fmi3Instance, continuous_states: *mut fmi3Float64,
                    n_continuous_states: usize,
                ) -> fmi3Status;
                fmi3GetNominalsOfContinuousStates<M>(
                    instance: fmi3Instance, nominals: *mut fmi3Float64, n_continuous_states: usize,
                ) -> fmi3Status;
                fmi3GetNumberOfEventIndicators<M>(
                    instance: fmi3Instance, n_event_indicators: *mut usize,
                ) -> fmi3Status;
                fmi3GetNumberOfContinuousStates<M>(
                    instance: fmi3Instance, n_continuous_states: *mut usize,
                ) -> fmi3Status;
                fmi3EnterStepMode<M>(instance: fmi3Instance) -> fmi3Status;
                fmi3GetOutputDerivatives<M>(
                    instance: fmi3Instance, vr: *const fmi3ValueReference, nvr: usize,
                    orders: *const fmi3Int32, values: *mut fmi3Float64, n_values: usize,
                ) -> fmi3Status;
                fmi3DoStep<M>(
                    instance: fmi3Instance, current_communication_point: fmi3Float64,
                    communication_step_size: fmi3Float64,
                    no_set_fmu_state_prior_to_current_point: fmi3Boolean,
                    event_handling_needed: *mut fmi3Boolean,
                    terminate_simulation: *mut fmi3Boolean, early_return: *mut fmi3Boolean,
                    last_successful_time: *mut fmi3Float64,
                ) -> fmi3Status;
                fmi3ActivateModelPartition<M>(
                    instance: fmi3Instance, clock_reference: fmi3ValueReference,
                    activation_time: fmi3Float64,
                ) -> fmi3Status;
            }
        }
    };
}
