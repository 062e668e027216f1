//! The tables of a model's FMI 2.0 and FMI 3.0 C functions, filled in process from the layer's
//! generic functions ([`Functions::in_process`], [`Functions3::in_process`]). Each field is
//! typed by fmi-sys's `<name>TYPE` alias of the standard's headers (the layer's `tests/abi.rs`
//! proves its functions have those types). Calls go straight through these pointers: no
//! wrapper, no dispatch, nothing allocated.

use fmu::c::{fmi2Boolean, fmi2Type};
use fmu::c::{fmi2CallbackFunctions, fmi2Component, fmi2EventInfo, fmi2Status, fmi2String};
use fmu::fmi3::c::fmi3Instance;
use fmu::state::State;
use fmu::Model;
use std::marker::PhantomData;
use std::os::raw::c_void;

/// The function pointer type an fmi-sys `<name>TYPE` alias (an `Option`) holds.
pub trait Pointer {
    type F;
}

impl<F> Pointer for Option<F> {
    type F = F;
}

/// The function pointer type of fmi-sys's alias `T`.
type Raw<T> = <T as Pointer>::F;

/// The table `$table` of the functions `$plain` (not generic), `$own` (typed here: they take
/// the layer's C structs) and `$f` (typed by fmi-sys's aliases) of `fmu::$v`.
macro_rules! table {
    ($table:ident, $v:ident, $c:ty; $($plain:ident)*; $($own:ident: $t:ty),*; $($f:ident)*) => {
        paste::paste! {
            /// Every function of the version by its C name. Calling one is `unsafe`: the
            /// pointer rules of the standard apply. Not `Clone` and not constructible outside
            /// this crate: a table is `'static` (in process), so that the safe calls of the
            /// instances only ever go through valid pointers.
            #[allow(non_snake_case)]
            #[non_exhaustive]
            pub struct $table {
                $( pub $plain: Raw<fmi_sys::$v::[<$plain TYPE>]>, )*
                $( pub $f: Raw<fmi_sys::$v::[<$f TYPE>]>, )*
                $( pub $own: $t, )*
                /// The state-machine state of an instance (`fmu::<version>::instance_state`).
                pub instance_state: unsafe fn($c) -> Option<State>,
            }

            impl $table {
                const fn of<M: Model>() -> Self {
                    Self {
                        $( $plain: fmu::$v::$plain, )*
                        $( $f: fmu::$v::$f::<M>, )*
                        $( $own: fmu::$v::$own::<M>, )*
                        instance_state: fmu::$v::instance_state::<M>,
                    }
                }
            }
        }
    };
}

table!(Functions, fmi2, fmi2Component; fmi2GetTypesPlatform fmi2GetVersion;
    fmi2Instantiate: unsafe extern "C" fn(
        fmi2String, fmi2Type, fmi2String, fmi2String, *const fmi2CallbackFunctions, fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    fmi2NewDiscreteStates: unsafe extern "C" fn(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
    fmi2SetDebugLogging fmi2FreeInstance fmi2SetupExperiment fmi2EnterInitializationMode
    fmi2ExitInitializationMode fmi2Terminate fmi2Reset fmi2GetReal fmi2GetInteger fmi2GetBoolean
    fmi2GetString fmi2SetReal fmi2SetInteger fmi2SetBoolean fmi2SetString fmi2GetFMUstate
    fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize fmi2SerializeFMUstate
    fmi2DeSerializeFMUstate fmi2GetDirectionalDerivative fmi2EnterEventMode
    fmi2EnterContinuousTimeMode fmi2CompletedIntegratorStep fmi2SetTime fmi2SetContinuousStates
    fmi2GetDerivatives fmi2GetEventIndicators fmi2GetContinuousStates
    fmi2GetNominalsOfContinuousStates fmi2SetRealInputDerivatives fmi2GetRealOutputDerivatives
    fmi2DoStep fmi2CancelStep fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
    fmi2GetBooleanStatus fmi2GetStringStatus);

/// The FMI 3.0 functions that take an instance, but `fmi3FreeInstance`, in the layer's order.
macro_rules! functions3 {
    ($then:ident!($($args:tt)*)) => {
        $then! { $($args)*
            fmi3SetDebugLogging fmi3EnterInitializationMode fmi3ExitInitializationMode
            fmi3EnterEventMode fmi3Terminate fmi3Reset fmi3GetFloat32 fmi3GetFloat64 fmi3GetInt8
            fmi3GetUInt8 fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32 fmi3GetUInt32 fmi3GetInt64
            fmi3GetUInt64 fmi3GetBoolean fmi3GetString fmi3GetBinary fmi3GetClock fmi3SetFloat32
            fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8 fmi3SetInt16 fmi3SetUInt16 fmi3SetInt32
            fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean fmi3SetString fmi3SetBinary
            fmi3SetClock fmi3GetNumberOfVariableDependencies fmi3GetVariableDependencies
            fmi3GetFMUState fmi3SetFMUState fmi3FreeFMUState fmi3SerializedFMUStateSize
            fmi3SerializeFMUState fmi3DeserializeFMUState fmi3GetDirectionalDerivative
            fmi3GetAdjointDerivative fmi3EnterConfigurationMode fmi3ExitConfigurationMode
            fmi3GetIntervalDecimal fmi3GetIntervalFraction fmi3GetShiftDecimal
            fmi3GetShiftFraction fmi3SetIntervalDecimal fmi3SetIntervalFraction
            fmi3SetShiftDecimal fmi3SetShiftFraction fmi3EvaluateDiscreteStates
            fmi3UpdateDiscreteStates fmi3EnterContinuousTimeMode fmi3CompletedIntegratorStep
            fmi3SetTime fmi3SetContinuousStates fmi3GetContinuousStateDerivatives
            fmi3GetEventIndicators fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates
            fmi3GetNumberOfEventIndicators fmi3GetNumberOfContinuousStates fmi3EnterStepMode
            fmi3GetOutputDerivatives fmi3DoStep fmi3ActivateModelPartition }
    };
}

functions3!(table!(Functions3, fmi3, fmi3Instance; fmi3GetVersion; ;
    fmi3InstantiateModelExchange fmi3InstantiateCoSimulation fmi3InstantiateScheduledExecution
    fmi3FreeInstance));

/// # Safety
/// All-zero bits are a valid value of the type: NULL, zero or false.
unsafe trait Zero {}
// SAFETY: (each) as the trait says.
unsafe impl<T> Zero for *const T {}
unsafe impl<T> Zero for *mut T {}
unsafe impl Zero for bool {}
unsafe impl Zero for f64 {}
unsafe impl Zero for usize {}
unsafe impl Zero for u32 {}
unsafe impl Zero for i32 {}

/// A function taking an instance: called with every other argument NULL, zero or false.
trait CallWith {
    /// # Safety
    /// `c` is NULL or points to 8 readable bytes that the FMU must refuse by its tag.
    unsafe fn call_with(self, c: *mut c_void) -> u32;
}

/// [`CallWith`] for the functions with each number of arguments up to that of `$a`.
macro_rules! call_with {
    () => { call_with!(@); };
    ($a:ident $($b:ident)*) => { call_with!(@ $a $($b)*); call_with!($($b)*); };
    (@ $($a:ident)*) => {
        impl<$($a: Zero),*> CallWith for unsafe extern "C" fn(*mut c_void $(, $a)*) -> u32 {
            #[allow(non_snake_case)]
            unsafe fn call_with(self, c: *mut c_void) -> u32 {
                // SAFETY: the caller's promise; every other argument is NULL, zero or false
                // (all-zero bits, valid for each `Zero` type).
                unsafe { self(c $(, std::mem::zeroed::<$a>())*) }
            }
        }
    };
}
call_with!(A B C D E F G H);

/// Each function `$f` of `$table` called with `c` (as [`CallWith`]), then `$free(c)`: each C
/// name with its status.
macro_rules! call_each {
    ($table:expr, $c:expr, $free:ident; $($f:ident)*) => {{
        let (t, c) = ($table, $c);
        // SAFETY (every call): the caller's promise.
        let calls = vec![$( (stringify!($f), unsafe { CallWith::call_with(t.$f, c) }), )*];
        // SAFETY: as above.
        unsafe { (t.$free)(c) };
        calls
    }};
}

impl Functions {
    /// Calls the functions without pointers but the instance, and the value and status
    /// functions (NULL arrays of length 0, NULL out-pointers), with `c`, then
    /// `fmi2FreeInstance(c)`: each C name with its status.
    ///
    /// # Safety
    /// As `Functions3::call_each`: `c` is no FMI 2.0 instance of this FMU.
    pub(crate) unsafe fn call_each(&self, c: fmi2Component) -> Vec<(&'static str, fmi2Status)> {
        call_each!(self, c, fmi2FreeInstance;
            fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Terminate fmi2Reset
            fmi2CancelStep fmi2EnterEventMode fmi2EnterContinuousTimeMode fmi2GetReal fmi2SetReal
            fmi2GetInteger fmi2SetInteger fmi2GetBoolean fmi2SetBoolean fmi2GetString
            fmi2SetString fmi2GetStatus fmi2GetRealStatus fmi2GetIntegerStatus
            fmi2GetBooleanStatus fmi2GetStringStatus)
    }
}

impl Functions3 {
    /// Calls every function that takes an instance with `c`, and every other argument NULL,
    /// zero or false, then `fmi3FreeInstance(c)`: each C name with its status.
    ///
    /// # Safety
    /// `c` is NULL or no FMI 3.0 instance at all, but points to 8 readable bytes (the FMU must
    /// refuse it by its tag without touching anything else).
    pub(crate) unsafe fn call_each(&self, c: fmi3Instance) -> Vec<(&'static str, u32)> {
        functions3!(call_each!(self, c, fmi3FreeInstance;))
    }
}

/// A table of an FMU's functions of one FMI version: what [`crate::Handle`] needs of it.
pub trait Table {
    /// `fmi2FreeInstance` or `fmi3FreeInstance`.
    fn free_instance(&self) -> unsafe extern "C" fn(*mut c_void);
    /// The state of an instance (`fmu::fmi2::instance_state`, `fmu::fmi3::instance_state`).
    fn instance_state(&self) -> unsafe fn(*mut c_void) -> Option<State>;
}

/// `Table` of a table type whose instance functions take `*mut c_void` (both versions').
macro_rules! table_impl {
    ($($functions:ident, $constant:ident, $free:ident;)*) => {$(
        impl $functions {
            /// Every function that takes an instance (FMI 2.0: those without pointers but the
            /// instance, the value and the status functions), then the version's
            /// `FreeInstance`, with a NULL instance and every other argument NULL, zero or
            /// false: each C name with its status (every call must be refused).
            #[must_use]
            pub fn each_with_null_instance(&self) -> Vec<(&'static str, u32)> {
                // SAFETY: NULL.
                unsafe { self.call_each(std::ptr::null_mut()) }
            }

            /// The layer's generic functions for `M`, in this process: a `'static` table (a
            /// constant, nothing allocated).
            #[must_use]
            pub fn in_process<M: Model>() -> &'static Self {
                &InProcess::<M>::$constant
            }
        }

        impl Table for $functions {
            fn free_instance(&self) -> unsafe extern "C" fn(*mut c_void) {
                self.$free
            }
            fn instance_state(&self) -> unsafe fn(*mut c_void) -> Option<State> {
                self.instance_state
            }
        }
    )*};
}
table_impl!(Functions, FUNCTIONS, fmi2FreeInstance; Functions3, FUNCTIONS3, fmi3FreeInstance;);

/// Holds the in-process table of `M` as a constant, so that a reference to it is `'static`.
struct InProcess<M>(PhantomData<M>);

impl<M: Model> InProcess<M> {
    const FUNCTIONS: Functions = Functions::of::<M>();
    const FUNCTIONS3: Functions3 = Functions3::of::<M>();
}
