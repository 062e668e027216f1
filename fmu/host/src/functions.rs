//! The tables of an FMU's FMI 2.0 and FMI 3.0 C functions, filled in process from the layer's
//! generic functions ([`Functions::in_process`], [`Functions3::in_process`]); a shared library
//! is loaded and called through rust-fmi's importer (`fmi` crate) instead. Calls go straight
//! through these pointers: no wrapper, no dispatch, nothing allocated.

use fmu::c::*;
use fmu::fmi3::c::*;
use fmu::state::State;
use fmu::Model;
use std::marker::PhantomData;
use std::os::raw::c_char;

/// `Self { .. }` with each function the layer's generic one of that name in `$module`, for
/// model `$m` (the `$plain` ones are not generic), and the fields `$extra`.
macro_rules! in_process {
    ($krate:ident::$module:ident, $m:ident; $($plain:ident,)*; $($f:ident,)*; $($extra:ident: $v:expr),*) => {
        Self {
            $( $plain: $krate::$module::$plain, )*
            $( $f: $krate::$module::$f::<$m>, )*
            $( $extra: $v, )*
        }
    };
}

macro_rules! functions {
    (
        common { $( $common:ident ( $($ct:ty),* ) -> $cret:ty; )* }
        plain { $( $plain:ident ),* }
        values { $( $get:ident, $set:ident: $vt:ty; )* }
        status { $( $status:ident: $st:ty; )* }
        generic { $( $name:ident ( $($t:ty),* ) $(-> $ret:ty)?; )* }
    ) => {
        /// Every function of the FMI 2.0 co-simulation and Model Exchange interfaces, by its C name, with the
        /// signature of the standard's headers (which the layer's `tests/abi.rs` proves its
        /// functions have). Calling one is `unsafe`: the pointer rules of the standard apply.
        ///
        /// Not `Clone` and not constructible outside this crate: a table is `'static` (in
        /// process), so that the safe calls of [`Instance`](crate::Instance) only ever go
        /// through valid pointers.
        #[allow(non_snake_case)]
        #[non_exhaustive]
        pub struct Functions {
            $( pub $common: unsafe extern "C" fn($($ct),*) -> $cret, )*
            $( pub $plain: unsafe extern "C" fn(fmi2Component) -> fmi2Status, )*
            $(
                pub $get: unsafe extern "C" fn(
                    fmi2Component, *const fmi2ValueReference, usize, *mut $vt
                ) -> fmi2Status,
                pub $set: unsafe extern "C" fn(
                    fmi2Component, *const fmi2ValueReference, usize, *const $vt
                ) -> fmi2Status,
            )*
            $( pub $status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut $st) -> fmi2Status, )*
            $( pub $name: unsafe extern "C" fn($($t),*) $(-> $ret)?, )*
            /// The state-machine state of an instance (`fmu::fmi2::instance_state`): only in
            /// process, where the host knows the model.
            pub instance_state: Option<unsafe fn(fmi2Component) -> Option<State>>,
        }

        impl Functions {
            const fn of<M: Model>() -> Self {
                in_process!(fmu::fmi2, M; $($common,)*; $($plain,)* $($get, $set,)* $($status,)* $($name,)*;
                    instance_state: Some(fmu::fmi2::instance_state::<M>))
            }

            /// Calls the functions without pointers but the instance, and the value and status
            /// functions (NULL arrays of length 0, NULL out-pointers), with `c`, then
            /// `fmi2FreeInstance(c)`: each C name with its status.
            ///
            /// # Safety
            /// As `Functions3::call_each`: `c` is no FMI 2.0 instance of this FMU.
            pub(crate) unsafe fn call_each(&self, c: fmi2Component) -> Vec<(&'static str, fmi2Status)> {
                // SAFETY (every call): the caller's promise; every other pointer is NULL.
                let calls = vec![
                    $( (stringify!($plain), unsafe { (self.$plain)(c) }), )*
                    $(
                        (stringify!($get), unsafe { (self.$get)(c, std::ptr::null(), 0, std::ptr::null_mut()) }),
                        (stringify!($set), unsafe { (self.$set)(c, std::ptr::null(), 0, std::ptr::null()) }),
                    )*
                    $( (stringify!($status), unsafe { (self.$status)(c, 0, std::ptr::null_mut()) }), )*
                ];
                // SAFETY: as above.
                unsafe { (self.fmi2FreeInstance)(c) };
                calls
            }
        }
    };
}

functions! {
    common {
        fmi2GetTypesPlatform() -> *const c_char;
        fmi2GetVersion() -> *const c_char;
    }
    plain {
        fmi2EnterInitializationMode, fmi2ExitInitializationMode, fmi2Terminate, fmi2Reset,
        fmi2CancelStep, fmi2EnterEventMode, fmi2EnterContinuousTimeMode
    }
    values {
        fmi2GetReal, fmi2SetReal: fmi2Real;
        fmi2GetInteger, fmi2SetInteger: fmi2Integer;
        fmi2GetBoolean, fmi2SetBoolean: fmi2Boolean;
        fmi2GetString, fmi2SetString: fmi2String;
    }
    status {
        fmi2GetStatus: fmi2Status;
        fmi2GetRealStatus: fmi2Real;
        fmi2GetIntegerStatus: fmi2Integer;
        fmi2GetBooleanStatus: fmi2Boolean;
        fmi2GetStringStatus: fmi2String;
    }
    generic {
        fmi2SetDebugLogging(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
        fmi2Instantiate(
            fmi2String,
            fmi2Type,
            fmi2String,
            fmi2String,
            *const fmi2CallbackFunctions,
            fmi2Boolean,
            fmi2Boolean
        ) -> fmi2Component;
        fmi2FreeInstance(fmi2Component);
        fmi2SetupExperiment(
            fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real
        ) -> fmi2Status;
        fmi2GetFMUstate(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
        fmi2SetFMUstate(fmi2Component, fmi2FMUstate) -> fmi2Status;
        fmi2FreeFMUstate(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
        fmi2SerializedFMUstateSize(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
        fmi2SerializeFMUstate(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
        fmi2DeSerializeFMUstate(
            fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate
        ) -> fmi2Status;
        fmi2GetDirectionalDerivative(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2ValueReference,
            usize,
            *const fmi2Real,
            *mut fmi2Real
        ) -> fmi2Status;
        fmi2SetRealInputDerivatives(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2Integer,
            *const fmi2Real
        ) -> fmi2Status;
        fmi2GetRealOutputDerivatives(
            fmi2Component,
            *const fmi2ValueReference,
            usize,
            *const fmi2Integer,
            *mut fmi2Real
        ) -> fmi2Status;
        fmi2DoStep(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
        fmi2NewDiscreteStates(fmi2Component, *mut fmi2EventInfo) -> fmi2Status;
        fmi2CompletedIntegratorStep(
            fmi2Component, fmi2Boolean, *mut fmi2Boolean, *mut fmi2Boolean
        ) -> fmi2Status;
        fmi2SetTime(fmi2Component, fmi2Real) -> fmi2Status;
        fmi2SetContinuousStates(fmi2Component, *const fmi2Real, usize) -> fmi2Status;
        fmi2GetDerivatives(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
        fmi2GetEventIndicators(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
        fmi2GetContinuousStates(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
        fmi2GetNominalsOfContinuousStates(fmi2Component, *mut fmi2Real, usize) -> fmi2Status;
    }
}

/// A NULL, zero or false argument, for the calls that only check the instance.
trait Zero {
    fn zero() -> Self;
}

impl<T> Zero for *const T {
    fn zero() -> Self {
        std::ptr::null()
    }
}

impl<T> Zero for *mut T {
    fn zero() -> Self {
        std::ptr::null_mut()
    }
}

macro_rules! zero {
    ($($t:ty = $v:expr),*) => {$(
        impl Zero for $t {
            fn zero() -> Self {
                $v
            }
        }
    )*};
}
zero!(bool = false, f64 = 0.0, usize = 0, u32 = 0);

/// The FMI 3.0 table, from the layer's own list of the functions (`fmu::__fmi3_functions!`:
/// each C name with its signature), so that it has every function, with the signatures that
/// the layer's `tests/abi_fmi3.rs` proves equal to the standard's headers.
macro_rules! functions3 {
    (
        []
        plain { $( $name:ident () -> $ret:ty; )* }
        raw { $( $rname:ident<M> ( $($rarg:ident : $rt:ty),* $(,)? ) $(-> $rret:ty)?; )* }
        guarded { $( $gname:ident<M> ( $c:ident : $ct:ty $(, $garg:ident : $gt:ty)* $(,)? ) -> $gret:ty; )* }
    ) => {
        /// Every FMI 3.0 function, by its C name. As [`Functions`]: calling one is `unsafe`,
        /// and a table is `'static`.
        #[allow(non_snake_case)]
        #[non_exhaustive]
        pub struct Functions3 {
            $( pub $name: unsafe extern "C" fn() -> $ret, )*
            $( pub $rname: unsafe extern "C" fn($($rt),*) $(-> $rret)?, )*
            $( pub $gname: unsafe extern "C" fn($ct $(, $gt)*) -> $gret, )*
            /// The state-machine state of an instance (`fmu::fmi3::instance_state`): only in
            /// process.
            pub instance_state: Option<unsafe fn(fmi3Instance) -> Option<State>>,
        }

        impl Functions3 {
            const fn of<M: Model>() -> Self {
                in_process!(fmu::fmi3, M; $($name,)*; $($rname,)* $($gname,)*;
                    instance_state: Some(fmu::fmi3::instance_state::<M>))
            }

            /// Calls every function that takes an instance with `c`, and every other argument
            /// NULL, zero or false, then `fmi3FreeInstance(c)`: each C name with its status.
            ///
            /// # Safety
            /// `c` is NULL or no FMI 3.0 instance at all, but points to 8 readable bytes (the
            /// FMU must refuse it by its tag without touching anything else).
            pub(crate) unsafe fn call_each(&self, c: fmi3Instance) -> Vec<(&'static str, fmi3Status)> {
                let calls = vec![
                    // SAFETY: the caller's promise; every other pointer is NULL.
                    $( (stringify!($gname), unsafe { (self.$gname)(c $(, <$gt as Zero>::zero())*) }), )*
                ];
                // SAFETY: as above.
                unsafe { (self.fmi3FreeInstance)(c) };
                calls
            }
        }
    };
}
fmu::__fmi3_functions!(functions3;);

/// `Table` of a table type whose instance functions take `*mut c_void` (both versions').
macro_rules! table {
    ($($functions:ident: $free:ident),*) => {$(
        impl crate::Table for $functions {
            fn free_instance(&self) -> unsafe extern "C" fn(*mut std::os::raw::c_void) {
                self.$free
            }
            fn instance_state(&self) -> Option<unsafe fn(*mut std::os::raw::c_void) -> Option<State>> {
                self.instance_state
            }
        }
    )*};
}
table!(Functions: fmi2FreeInstance, Functions3: fmi3FreeInstance);

/// Holds the in-process table of `M` as a constant, so that a reference to it is `'static`.
struct InProcess<M>(PhantomData<M>);

impl<M: Model> InProcess<M> {
    const FUNCTIONS: Functions = Functions::of::<M>();
    const FUNCTIONS3: Functions3 = Functions3::of::<M>();
}

impl Functions {
    /// The layer's generic functions for `M`, in this process: a `'static` table (a constant,
    /// nothing allocated).
    #[must_use]
    pub fn in_process<M: Model>() -> &'static Self {
        &InProcess::<M>::FUNCTIONS
    }
}

impl Functions {
    /// [`call_each`](Self::call_each) with a NULL instance: every call must be refused.
    #[must_use]
    pub fn each_with_null_instance(&self) -> Vec<(&'static str, fmi2Status)> {
        // SAFETY: NULL.
        unsafe { self.call_each(std::ptr::null_mut()) }
    }
}

impl Functions3 {
    /// Every FMI 3.0 function that takes an instance, then `fmi3FreeInstance`, with a NULL
    /// instance and every other argument NULL, zero or false: each C name with its status
    /// (every call must be refused).
    #[must_use]
    pub fn each_with_null_instance(&self) -> Vec<(&'static str, fmi3Status)> {
        // SAFETY: NULL.
        unsafe { self.call_each(std::ptr::null_mut()) }
    }

    /// The layer's generic FMI 3.0 functions for `M`, in this process (a constant).
    #[must_use]
    pub fn in_process<M: Model>() -> &'static Self {
        &InProcess::<M>::FUNCTIONS3
    }
}
