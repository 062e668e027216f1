//! The table of the FMI 2.0 co-simulation C functions, and [`export_fmu!`](crate::export_fmu).
//!
//! [`__fmi2_functions!`](crate::__fmi2_functions) is the one list of the functions: each with
//! its C name, the Rust function that implements it (`module::function` of [`crate::fmi2`])
//! and its C signature. It hands the list to a macro of the caller's choice: `fmi2/mod.rs`
//! makes the generic functions of it, `export_fmu!` the `#[no_mangle]` exports. A function is
//! added by adding a line here (and its implementation), nowhere else.

/// The FMI 2.0 co-simulation functions, given to `$then!` after `[$($extra)*]`, in two groups:
/// `plain` (independent of the model) and `generic` (over the model type).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_functions {
    ($then:path; $($extra:tt)*) => {
        $then! {
            [$($extra)*]
            plain {
                fmi2GetTypesPlatform = common::get_types_platform() -> *const ::std::os::raw::c_char;
                fmi2GetVersion = common::get_version() -> *const ::std::os::raw::c_char;
            }
            generic {
                fmi2SetDebugLogging = common::set_debug_logging(c: fmi2Component, logging_on: fmi2Boolean, n_categories: usize, categories: *const fmi2String) -> fmi2Status;
                fmi2Instantiate = common::instantiate(instance_name: fmi2String, fmu_type: fmi2Type, fmu_guid: fmi2String, fmu_resource_location: fmi2String, functions: *const fmi2CallbackFunctions, visible: fmi2Boolean, logging_on: fmi2Boolean) -> fmi2Component;
                fmi2FreeInstance = common::free_instance(c: fmi2Component) -> ();
                fmi2SetupExperiment = common::setup_experiment(c: fmi2Component, tolerance_defined: fmi2Boolean, tolerance: fmi2Real, start_time: fmi2Real, stop_time_defined: fmi2Boolean, stop_time: fmi2Real) -> fmi2Status;
                fmi2EnterInitializationMode = common::enter_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2ExitInitializationMode = common::exit_initialization_mode(c: fmi2Component) -> fmi2Status;
                fmi2Terminate = common::terminate(c: fmi2Component) -> fmi2Status;
                fmi2Reset = common::reset(c: fmi2Component) -> fmi2Status;
                fmi2GetReal = hot::get_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Real) -> fmi2Status;
                fmi2GetInteger = values::get_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBoolean = values::get_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetString = values::get_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut fmi2String) -> fmi2Status;
                fmi2SetReal = hot::set_real(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Real) -> fmi2Status;
                fmi2SetInteger = values::set_integer(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Integer) -> fmi2Status;
                fmi2SetBoolean = values::set_boolean(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2Boolean) -> fmi2Status;
                fmi2SetString = values::set_string(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const fmi2String) -> fmi2Status;
                fmi2GetFMUstate = fmu_state::get_fmu_state(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SetFMUstate = fmu_state::set_fmu_state(c: fmi2Component, fmu_state: fmi2FMUstate) -> fmi2Status;
                fmi2FreeFMUstate = fmu_state::free_fmu_state(c: fmi2Component, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2SerializedFMUstateSize = fmu_state::serialized_fmu_state_size(c: fmi2Component, fmu_state: fmi2FMUstate, size: *mut usize) -> fmi2Status;
                fmi2SerializeFMUstate = fmu_state::serialize_fmu_state(c: fmi2Component, fmu_state: fmi2FMUstate, serialized_state: *mut fmi2Byte, size: usize) -> fmi2Status;
                fmi2DeSerializeFMUstate = fmu_state::deserialize_fmu_state(c: fmi2Component, serialized_state: *const fmi2Byte, size: usize, fmu_state: *mut fmi2FMUstate) -> fmi2Status;
                fmi2GetDirectionalDerivative = derivatives::get_directional_derivative(c: fmi2Component, v_unknown_ref: *const fmi2ValueReference, n_unknown: usize, v_known_ref: *const fmi2ValueReference, n_known: usize, dv_known: *const fmi2Real, dv_unknown: *mut fmi2Real) -> fmi2Status;
                fmi2SetRealInputDerivatives = derivatives::set_real_input_derivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *const fmi2Real) -> fmi2Status;
                fmi2GetRealOutputDerivatives = derivatives::get_real_output_derivatives(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, order: *const fmi2Integer, value: *mut fmi2Real) -> fmi2Status;
                fmi2DoStep = hot::do_step(c: fmi2Component, current_communication_point: fmi2Real, communication_step_size: fmi2Real, no_set_fmu_state_prior_to_current_point: fmi2Boolean) -> fmi2Status;
                fmi2CancelStep = cosim::cancel_step(c: fmi2Component) -> fmi2Status;
                fmi2GetStatus = cosim::get_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status;
                fmi2GetRealStatus = cosim::get_real_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status;
                fmi2GetIntegerStatus = cosim::get_integer_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Integer) -> fmi2Status;
                fmi2GetBooleanStatus = cosim::get_boolean_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status;
                fmi2GetStringStatus = cosim::get_string_status(c: fmi2Component, s: fmi2StatusKind, value: *mut fmi2String) -> fmi2Status;
            }
        }
    };
}

/// Exports every FMI 2.0 co-simulation function for model type `$model` from the calling
/// `cdylib` crate, with the standard's C names and signatures, each a one-line forward to the
/// generic function of the same name in [`fmu::fmi2`](crate::fmi2). Call it once, at the root
/// of the model's one-line FMU crate (`crate-type = ["cdylib"]`):
/// `fmu::export_fmu!(my_model::MyModel);`. The symbols are `#[no_mangle]`, so only that crate
/// calls it: the model crate itself stays a plain library that any binary can link beside
/// other models.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        // A block, so that the C type names are in scope for the signatures without being
        // imported into the caller's crate root.
        const _: () = {
            #[allow(unused_imports)]
            use $crate::c::*;
    $crate::__fmi2_functions!($crate::__fmi2_exports; $model);
        };
    };
}

/// The `#[no_mangle]` exports of the table for one model (used by
/// [`export_fmu!`](crate::export_fmu)).
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_exports {
    (
        [$model:ty]
        plain { $( $name:ident = $m:ident :: $f:ident () -> $ret:ty; )* }
        generic { $( $gname:ident = $gm:ident :: $gf:ident ( $($arg:ident : $t:ty),* ) -> $gret:ty; )* }
    ) => {
        $(
            #[doc = concat!("`", stringify!($name), "` of FMI 2.0, exported by `fmu::export_fmu!`.")]
            #[doc = ""]
            #[doc = "# Safety"]
            #[doc = "Callable from C at any time; returns a static string."]
            #[no_mangle]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn $name() -> $ret {
                unsafe { $crate::fmi2::$name() }
            }
        )*
        $(
            #[doc = concat!("`", stringify!($gname), "` of FMI 2.0, exported by `fmu::export_fmu!`.")]
            #[doc = ""]
            #[doc = "# Safety"]
            #[doc = "The pointer rules of the FMI 2.0 standard; see `fmu::fmi2`."]
            #[no_mangle]
            #[allow(non_snake_case, clippy::too_many_arguments)]
            pub unsafe extern "C" fn $gname( $($arg : $t),* ) -> $gret {
                // A block, so that callers that deny `unsafe_op_in_unsafe_fn` compile too.
                unsafe { $crate::fmi2::$gname::<$model>( $($arg),* ) }
            }
        )*
    };
}
