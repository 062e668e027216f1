//! One FMU instance behind a safe API: the convenient calls of a test or a master (statuses
//! returned, values as slices), and every FMI function by its C name with the pointer arguments
//! a misuse test needs, made safe as follows.
//!
//! # The safe misuse calls
//! - An array is `Option<&[T]>` with its length `n` given apart: `None` passes NULL (with any
//!   `n`), `Some(a)` needs `n <= a.len()` (checked: a panic otherwise), so the FMU is never given
//!   a pointer to fewer elements than it is told.
//! - An out-argument is `Option<&mut T>`: `None` passes NULL.
//! - FMU states are kept by the instance and named by [`StateId`]: the FMU only ever sees NULL or
//!   a live state of this very instance ([`StateArg`]).
//! - [`Instance::null`] is an instance whose every call passes NULL as the `fmi2Component`.
//!
//! What is left to trust is the FMU: that it checks the NULLs the standard forbids, as the
//! FMUs of this project do (the tests say so), and otherwise keeps to the standard.

use crate::args::{array, array_mut, out, strings};
use crate::functions::Functions;
use crate::logger::{Record, Sink, LOGGER};
use crate::states::{FmuStates, StateFunctions, States};
pub use crate::states::{StateArg, StateId};
use fmu::c::*;
use fmu::state::State;
use fmu::Model;
use std::ffi::{CStr, CString};
use std::os::raw::c_void;
use std::ptr::{self, null, null_mut};

/// The callbacks given to `fmi2Instantiate`.
pub enum Callbacks {
    /// A NULL `functions` pointer.
    Null,
    /// No logger (and no memory functions: the FMUs declare
    /// `canNotUseMemoryManagementFunctions`).
    NoLogger,
    /// The host's logger, into this sink (boxed: its address is the `componentEnvironment`).
    Logger(Box<Sink>),
}

/// A table of an FMU's functions of one FMI version: what [`Handle`] needs of it.
pub trait Table {
    /// The version's byte type.
    type Byte;
    /// `fmi2FreeInstance` or `fmi3FreeInstance`.
    fn free_instance(&self) -> unsafe extern "C" fn(*mut c_void);
    /// The six FMU-state functions.
    fn state_functions(&self) -> StateFunctions<Self::Byte>;
    /// The state of an instance (`fmu::fmi2::instance_state`, `fmu::fmi3::instance_state`).
    fn instance_state(&self) -> unsafe fn(*mut c_void) -> Option<State>;
}

/// One instance of an FMU whose functions are the table `F`, freed on drop (the FMU frees
/// the FMU states still kept): [`Instance`] (FMI 2.0) or [`crate::Instance3`] (FMI 3.0).
pub struct Handle<'f, F: Table> {
    pub(crate) f: &'f F,
    /// NULL only for a NULL instance ([`Handle::null`]).
    pub(crate) c: *mut c_void,
    sink: Option<Box<Sink>>,
    pub(crate) states: States,
}

/// An FMI 2.0 instance.
pub type Instance<'f> = Handle<'f, Functions>;

// SAFETY: an instance may be called from any thread, one call at a time (FMI 2.0.5 section
// 2.1.5, FMI 3.0.2 section 2.2.1); a handle owns it and is not `Sync`. The sink is `Sync`, the
// table plain pointers.
unsafe impl<F: Table> Send for Handle<'_, F> {}

impl<F: Table> Drop for Handle<'_, F> {
    fn drop(&mut self) {
        // SAFETY: `c` is NULL or a live instance, freed once.
        unsafe { (self.f.free_instance())(self.c) }
    }
}

/// `instantiate(name, token)` with both as C strings; its refusal as a message naming
/// `function` and what was logged.
pub(crate) fn named<T>(
    function: &str,
    name: &str,
    token: &str,
    instantiate: impl FnOnce(&CStr, &CStr) -> Result<T, Vec<Record>>,
) -> Result<T, String> {
    let name = CString::new(name).map_err(|e| e.to_string())?;
    let token = CString::new(token).map_err(|e| e.to_string())?;
    instantiate(&name, &token).map_err(|records| {
        format!(
            "{function} returned NULL for {}: {records:?}",
            name.to_string_lossy()
        )
    })
}

/// A string the FMU returned, copied (NULL as `None`).
fn text(p: fmi2String) -> Option<String> {
    // SAFETY: the FMU returns NULL or a NUL-terminated string valid until its next call.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

pub(crate) fn ok(status: fmi2Status, what: &str) -> Result<(), String> {
    if status == fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {status}"))
    }
}

/// What both versions' instances have alike: the table and handle, the sink and its
/// records, the state.
impl<'f, F: Table> Handle<'f, F> {
    /// The instance `c` an instantiation returned, logging into `sink`; NULL: `Err` with
    /// what the sink received.
    pub(crate) fn made(
        f: &'f F,
        c: *mut std::os::raw::c_void,
        sink: Option<Box<Sink>>,
    ) -> Result<Self, Vec<Record>> {
        if c.is_null() {
            return Err(sink.map(|s| s.take()).unwrap_or_default());
        }
        Ok(Self {
            f,
            c,
            sink,
            states: States::default(),
        })
    }

    /// The instance whose every call passes NULL as the instance.
    #[must_use]
    pub fn null(f: &'f F) -> Self {
        Self {
            f,
            c: std::ptr::null_mut(),
            sink: None,
            states: States::default(),
        }
    }

    #[must_use]
    pub fn functions(&self) -> &'f F {
        self.f
    }

    /// The instance's handle (NULL for a NULL instance), for calls through
    /// [`Self::functions`].
    #[must_use]
    pub fn component(&self) -> *mut std::os::raw::c_void {
        self.c
    }

    /// The sink the logger writes to, if there is a logger.
    #[must_use]
    pub fn sink(&self) -> Option<&Sink> {
        self.sink.as_deref()
    }

    /// Frees the instance, handing back the sink (to read after, or to count only the
    /// FMU's bytes as freed).
    #[must_use]
    pub fn free(mut self) -> Option<Box<Sink>> {
        let sink = self.sink.take();
        drop(self);
        sink
    }

    /// The messages received so far.
    #[must_use]
    pub fn records(&self) -> Vec<Record> {
        self.sink.as_ref().map(|s| s.records()).unwrap_or_default()
    }

    /// Takes the messages received so far.
    pub fn take_records(&self) -> Vec<Record> {
        self.sink.as_ref().map(|s| s.take()).unwrap_or_default()
    }

    #[must_use]
    pub fn messages(&self) -> Vec<String> {
        self.records().into_iter().map(|r| r.message).collect()
    }

    pub fn clear_log(&self) {
        let _ = self.take_records();
    }

    /// The last message of status error or fatal ("" if none; the numbers are the same
    /// in both versions).
    #[must_use]
    pub fn last_error(&self) -> String {
        self.records()
            .into_iter()
            .rev()
            .find(|r| r.status == fmi2Status_fmi2Error || r.status == fmi2Status_fmi2Fatal)
            .map(|r| r.message)
            .unwrap_or_default()
    }

    /// Panics unless `status` is OK, with `what` and the last error logged.
    #[track_caller]
    pub(crate) fn check(&self, status: u32, what: &str) {
        assert_eq!(status, 0, "{what}: {}", self.last_error());
    }

    /// The state-machine state (`None` for a NULL instance, or one the
    /// table's model does not take for its own).
    #[must_use]
    pub fn state(&self) -> Option<State> {
        // SAFETY: `c` is NULL or a live instance of the table's model.
        unsafe { (self.f.instance_state())(self.c) }
    }
}

/// `fmi<v>SetDebugLogging` and the call with the experiment (`fmi2SetupExperiment`,
/// `fmi3EnterInitializationMode`), which have the same C shape in both versions.
macro_rules! logging_and_experiment {
    ($boolean:ty, $status:ty: $logging:ident, $experiment:ident) => {
        pub fn $logging(&self, on: $boolean, n: usize, c: Option<&[Option<&CStr>]>) -> $status {
            let names = crate::args::strings(c);
            let p = array(names.as_deref(), n);
            // SAFETY: an array of `n` NULL or NUL-terminated strings, or NULL.
            unsafe { (self.f.$logging)(self.c, on, n, p) }
        }

        /// With `(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
        pub fn $experiment(&self, td: $boolean, tol: f64, t: f64, sd: $boolean, s: f64) -> $status {
            // SAFETY: no pointers but the instance.
            unsafe { (self.f.$experiment)(self.c, td, tol, t, sd, s) }
        }
    };
}
pub(crate) use logging_and_experiment;

/// `new` (a Co-Simulation instance: no resources, not visible, no Event Mode, logging into
/// `sink`, `None`: no logger; the closure makes it), the in-process constructors
/// `with_sink` and `of` (`$token` gives the model's GUID or token).
macro_rules! constructors {
    ($ty:ident, $functions:ident, $($token:ident)::+,
        |$f:ident, $name:ident, $t:ident, $sink:ident, $on:ident| $make:expr) => {
        impl<'f> $ty<'f> {
            /// A Co-Simulation instance logging into `sink` (`None`: no logger).
            ///
            /// # Errors
            /// When the FMU refuses, with what it logged.
            pub fn new(
                $f: &'f $functions,
                $name: &str,
                $t: &str,
                $sink: Option<Box<Sink>>,
                $on: bool,
            ) -> Result<Self, String> {
                $make
            }
        }

        impl $ty<'static> {
            /// An in-process instance of `M` logging into `sink` (`None`: no logger).
            ///
            /// # Panics
            /// When the FMU refuses.
            #[must_use]
            pub fn with_sink<M: Model>(name: &str, sink: Option<Sink>, logging_on: bool) -> Self {
                let token = $($token)::+::<M>();
                let f = $functions::in_process::<M>();
                Self::new(f, name, &token, sink.map(Box::new), logging_on)
                    .unwrap_or_else(|e| panic!("{e}"))
            }

            /// An in-process instance of `M` with a recording logger and debug logging on.
            #[must_use]
            pub fn of<M: Model>(name: &str) -> Self {
                Self::with_sink::<M>(name, Some(Sink::recording()), true)
            }
        }

    };
}
pub(crate) use constructors;

/// The calls with no pointer but the instance, returning `$status`.
macro_rules! plain {
    ($status:ty: $($name:ident),*) => {$(
        pub fn $name(&self) -> $status {
            // SAFETY: no pointers but the instance.
            unsafe { (self.f.$name)(self.c) }
        }
    )*};
}
pub(crate) use plain;

impl<'f> Instance<'f> {
    /// `fmi2Instantiate(name, fmuType, guid, location, callbacks, visible, loggingOn)` with any
    /// of them NULL; the instance, or what was logged when the FMU refused.
    ///
    /// # Errors
    /// When `fmi2Instantiate` returns NULL: the records of the sink (if any).
    #[allow(non_snake_case, clippy::too_many_arguments)]
    pub fn fmi2Instantiate(
        f: &'f Functions,
        name: Option<&CStr>,
        fmu_type: fmi2Type,
        guid: Option<&CStr>,
        location: Option<&CStr>,
        callbacks: Callbacks,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> Result<Self, Vec<Record>> {
        let (functions, sink) = match callbacks {
            Callbacks::Null => (None, None),
            Callbacks::NoLogger => (Some(None), None),
            Callbacks::Logger(sink) => (Some(Some(sink.env())), Some(sink)),
        };
        let functions = functions.map(|env| fmi2CallbackFunctions {
            logger: if env.is_some() { LOGGER } else { None },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: env.unwrap_or(null_mut()),
        });
        let [name, guid, location] = [name, guid, location].map(|s| s.map_or(null(), CStr::as_ptr));
        let (instantiate, p) = (
            f.fmi2Instantiate,
            functions.as_ref().map_or(null(), ptr::from_ref),
        );
        // SAFETY: NULL or NUL-terminated strings, NULL or callbacks that outlive the call (the
        // FMU copies them), whose environment is the boxed sink that the instance keeps.
        let c = unsafe { instantiate(name, fmu_type, guid, location, p, visible, logging_on) };
        Self::made(f, c, sink)
    }

    /// An instance for `fmu_type` (`fmi2ModelExchange` or `fmi2CoSimulation`), as
    /// [`new`](Self::new).
    ///
    /// # Errors
    /// When the FMU refuses, with what it logged.
    pub fn of_type(
        f: &'f Functions,
        fmu_type: fmi2Type,
        name: &str,
        guid: &str,
        sink: Option<Box<Sink>>,
        logging_on: bool,
    ) -> Result<Self, String> {
        let callbacks = sink.map_or(Callbacks::NoLogger, Callbacks::Logger);
        named("fmi2Instantiate", name, guid, |name, guid| {
            let (name, guid, on) = (Some(name), Some(guid), fmi2Boolean::from(logging_on));
            Self::fmi2Instantiate(f, name, fmu_type, guid, None, callbacks, fmi2False, on)
        })
    }

    // ---- the calls of a master ------------------------------------------------------------

    /// `fmi2SetupExperiment` without tolerance.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        let (defined, stop) = (fmi2Boolean::from(stop.is_some()), stop.unwrap_or(0.0));
        self.fmi2SetupExperiment(fmi2False, 0.0, start, defined, stop)
    }

    pub fn enter(&self) -> fmi2Status {
        self.fmi2EnterInitializationMode()
    }

    pub fn exit(&self) -> fmi2Status {
        self.fmi2ExitInitializationMode()
    }

    /// Setup (start 0, no stop time), enter and exit Initialization Mode.
    ///
    /// # Panics
    /// Unless every call is OK and (where the host knows the state) the instance is in
    /// stepComplete.
    pub fn initialize(&self) {
        self.check(self.setup(0.0, None), "fmi2SetupExperiment");
        self.check(self.enter(), "fmi2EnterInitializationMode");
        self.check(self.exit(), "fmi2ExitInitializationMode");
        if let Some(state) = self.state() {
            assert_eq!(state, State::ReadyToStep);
        }
    }

    /// `fmi2SetupExperiment` without tolerance, then `fmi2EnterInitializationMode`.
    ///
    /// # Errors
    /// When either call is not OK.
    pub fn try_setup(&self, start: f64, stop: Option<f64>) -> Result<(), String> {
        ok(self.setup(start, stop), "fmi2SetupExperiment")?;
        ok(self.enter(), "fmi2EnterInitializationMode")
    }

    /// `fmi2ExitInitializationMode`.
    ///
    /// # Errors
    /// When it is not OK.
    pub fn try_exit(&self) -> Result<(), String> {
        ok(self.exit(), "fmi2ExitInitializationMode")
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        self.fmi2DoStep(t, h, fmi2True)
    }

    pub fn terminate(&self) -> fmi2Status {
        self.fmi2Terminate()
    }

    pub fn reset(&self) -> fmi2Status {
        self.fmi2Reset()
    }

    /// `fmi2GetReal(vr, out)`; the lengths must agree.
    #[inline]
    pub fn get_reals_into(&self, vr: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vr.len(), out.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is NULL or live.
        unsafe { (self.f.fmi2GetReal)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }
    }

    /// `fmi2GetReal` of `vr`: the status and the values (NaN where not written).
    pub fn get_reals(&self, vr: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vr.len()];
        (self.get_reals_into(vr, &mut out), out)
    }

    /// The reals of `vr`.
    ///
    /// # Panics
    /// Unless the call is OK.
    #[must_use]
    pub fn reals(&self, vr: &[u32]) -> Vec<f64> {
        let (status, out) = self.get_reals(vr);
        self.check(status, "fmi2GetReal");
        out
    }

    /// The real `vr`.
    ///
    /// # Panics
    /// Unless the call is OK.
    #[must_use]
    pub fn get_real(&self, vr: u32) -> f64 {
        self.reals(&[vr])[0]
    }

    /// `fmi2SetReal(vr, values)`; the lengths must agree.
    #[inline]
    pub fn set_reals(&self, vr: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is NULL or live.
        unsafe { (self.f.fmi2SetReal)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    pub fn set_real(&self, vr: u32, value: f64) -> fmi2Status {
        self.set_reals(&[vr], &[value])
    }

    pub fn set_integers(&self, vr: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        self.fmi2SetInteger(Some(vr), vr.len(), Some(values))
    }

    pub fn set_integer(&self, vr: u32, value: i32) -> fmi2Status {
        self.set_integers(&[vr], &[value])
    }

    /// `fmi2GetInteger` of one variable: the status and the value (`i32::MIN` if not written).
    pub fn get_integer(&self, vr: u32) -> (fmi2Status, i32) {
        let mut v = [i32::MIN];
        (self.fmi2GetInteger(Some(&[vr]), 1, Some(&mut v)), v[0])
    }

    pub fn set_boolean(&self, vr: u32, value: fmi2Boolean) -> fmi2Status {
        self.fmi2SetBoolean(Some(&[vr]), 1, Some(&[value]))
    }

    /// `fmi2GetBoolean` of one variable: the status and the value (-7 if not written).
    pub fn get_boolean(&self, vr: u32) -> (fmi2Status, fmi2Boolean) {
        let mut v = [-7];
        (self.fmi2GetBoolean(Some(&[vr]), 1, Some(&mut v)), v[0])
    }

    /// `fmi2SetDebugLogging(on, categories)` (NULL for no categories).
    ///
    /// # Panics
    /// If a category contains a NUL.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("category without NUL"))
            .collect();
        let names: Vec<Option<&CStr>> = owned.iter().map(|c| Some(c.as_c_str())).collect();
        self.fmi2SetDebugLogging(
            fmi2Boolean::from(on),
            names.len(),
            (!names.is_empty()).then_some(&names[..]),
        )
    }

    /// `fmi2LastSuccessfulTime`.
    ///
    /// # Panics
    /// Unless the call is OK.
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        let status = self.fmi2GetRealStatus(fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut t));
        self.check(status, "fmi2GetRealStatus");
        t
    }

    /// A new FMU state, kept by this instance.
    ///
    /// # Panics
    /// Unless the call is OK and gives a state.
    pub fn get_state(&self) -> StateId {
        let (status, id) = self.get_fmu_state(StateArg::New);
        self.check(status, "fmi2GetFMUstate");
        id.expect("fmi2GetFMUstate: OK without a state")
    }

    pub fn set_state(&self, id: StateId) -> fmi2Status {
        self.set_fmu_state(Some(id))
    }

    /// Frees a state.
    ///
    /// # Panics
    /// Unless the call is OK and clears the pointer.
    pub fn free_state(&self, id: StateId) {
        let (status, cleared) = self.free_fmu_state(StateArg::Live(id));
        self.check(status, "fmi2FreeFMUstate");
        assert!(cleared, "fmi2FreeFMUstate left the pointer set");
    }

    /// The serialized form of a state.
    ///
    /// # Panics
    /// Unless both calls are OK.
    pub fn serialize(&self, id: StateId) -> Vec<u8> {
        let mut size = 0;
        let status = self.serialized_fmu_state_size(Some(id), Some(&mut size));
        self.check(status, "fmi2SerializedFMUstateSize");
        let mut bytes = vec![0_u8; size];
        let status = self.serialize_fmu_state(Some(id), size, Some(&mut bytes));
        self.check(status, "fmi2SerializeFMUstate");
        bytes
    }

    /// Deserializes into a new state: the status and the state, if one was made.
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, Option<StateId>) {
        self.deserialize_fmu_state(Some(bytes), bytes.len(), StateArg::New)
    }
}

/// `fmi2Get<Type>` and `fmi2Set<Type>` of the numeric types.
macro_rules! values {
    ($($get:ident, $set:ident: $t:ty;)*) => {$(
        pub fn $get(&self, vr: Option<&[u32]>, n: usize, value: Option<&mut [$t]>) -> fmi2Status {
            let (vr, value) = (array(vr, n), array_mut(value, n));
            // SAFETY: NULL or arrays of `n` elements.
            unsafe { (self.f.$get)(self.c, vr, n, value) }
        }

        pub fn $set(&self, vr: Option<&[u32]>, n: usize, value: Option<&[$t]>) -> fmi2Status {
            let (vr, value) = (array(vr, n), array(value, n));
            // SAFETY: NULL or arrays of `n` elements.
            unsafe { (self.f.$set)(self.c, vr, n, value) }
        }
    )*};
}

/// `fmi2SetRealInputDerivatives` and `fmi2GetRealOutputDerivatives`.
macro_rules! derivatives {
    ($($name:ident: $value:ty, $array:ident;)*) => {$(
        pub fn $name(
            &self,
            vr: Option<&[u32]>,
            n: usize,
            order: Option<&[i32]>,
            value: Option<$value>,
        ) -> fmi2Status {
            let (vr, order) = (array(vr, n), array(order, n));
            let value = $array(value, n);
            // SAFETY: NULL or arrays of `n` elements.
            unsafe { (self.f.$name)(self.c, vr, n, order, value) }
        }
    )*};
}

/// The Model Exchange reads of an array of `n` reals (either version's: the same C shape).
macro_rules! continuous_reads {
    ($status:ty: $($name:ident,)*) => {$(
        pub fn $name(&self, value: Option<&mut [f64]>, n: usize) -> $status {
            let value = array_mut(value, n);
            // SAFETY: NULL or an array of `n` elements.
            unsafe { (self.f.$name)(self.c, value, n) }
        }
    )*};
}
pub(crate) use continuous_reads;

/// The Model Exchange calls of the same C shape in both versions (`$boolean`: the version's
/// boolean): `CompletedIntegratorStep`, `SetTime`, `SetContinuousStates`.
macro_rules! me_calls {
    ($status:ty, $boolean:ty: $completed:ident, $set_time:ident, $set_states:ident) => {
        /// With `noSetFMUStatePriorToCurrentPoint`, then the out-arguments
        /// `enterEventMode` and `terminateSimulation`.
        pub fn $completed(
            &self,
            p: $boolean,
            e: Option<&mut $boolean>,
            t: Option<&mut $boolean>,
        ) -> $status {
            let (no_prior, e, t) = (p, out(e), out(t));
            // SAFETY: NULL or valid out-pointers.
            unsafe { (self.f.$completed)(self.c, no_prior, e, t) }
        }

        pub fn $set_time(&self, time: f64) -> $status {
            // SAFETY: no pointers but the instance.
            unsafe { (self.f.$set_time)(self.c, time) }
        }

        pub fn $set_states(&self, x: Option<&[f64]>, nx: usize) -> $status {
            let x = array(x, nx);
            // SAFETY: NULL or an array of `nx` elements.
            unsafe { (self.f.$set_states)(self.c, x, nx) }
        }
    };
}
pub(crate) use me_calls;

/// `fmi2Get<Type>Status` of the types without a pointer to copy.
macro_rules! status_queries {
    ($($name:ident: $t:ty,)*) => {$(
        pub fn $name(&self, kind: fmi2StatusKind, value: Option<&mut $t>) -> fmi2Status {
            // SAFETY: NULL or a valid out-pointer.
            unsafe { (self.f.$name)(self.c, kind, out(value)) }
        }
    )*};
}

/// Every FMI function with this instance, by its C name (see the module documentation).
#[allow(non_snake_case)]
impl Instance<'_> {
    logging_and_experiment!(fmi2Boolean, fmi2Status: fmi2SetDebugLogging, fmi2SetupExperiment);

    plain!(fmi2Status:
        fmi2EnterInitializationMode,
        fmi2ExitInitializationMode,
        fmi2Terminate,
        fmi2Reset,
        fmi2CancelStep,
        fmi2EnterEventMode,
        fmi2EnterContinuousTimeMode
    );

    pub fn fmi2NewDiscreteStates(&self, info: Option<&mut fmi2EventInfo>) -> fmi2Status {
        // SAFETY: NULL or a valid out-pointer.
        unsafe { (self.f.fmi2NewDiscreteStates)(self.c, out(info)) }
    }

    me_calls!(fmi2Status, fmi2Boolean:
        fmi2CompletedIntegratorStep, fmi2SetTime, fmi2SetContinuousStates);

    continuous_reads! { fmi2Status:
        fmi2GetDerivatives,
        fmi2GetEventIndicators,
        fmi2GetContinuousStates,
        fmi2GetNominalsOfContinuousStates,
    }

    #[inline]
    pub fn fmi2DoStep(&self, t: f64, h: f64, no_prior: fmi2Boolean) -> fmi2Status {
        // SAFETY: no pointers but the instance.
        unsafe { (self.f.fmi2DoStep)(self.c, t, h, no_prior) }
    }

    values! {
        fmi2GetReal, fmi2SetReal: f64;
        fmi2GetInteger, fmi2SetInteger: i32;
        fmi2GetBoolean, fmi2SetBoolean: fmi2Boolean;
    }

    /// `fmi2GetString`; the strings are copied into `value` (`None` for NULL).
    pub fn fmi2GetString(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        value: Option<&mut [Option<String>]>,
    ) -> fmi2Status {
        let vr = array(vr, n);
        let mut raw: Option<Vec<fmi2String>> = value.as_ref().map(|v| vec![null(); v.len()]);
        let p = array_mut(raw.as_deref_mut(), n);
        // SAFETY: NULL or arrays of `n` elements.
        let status = unsafe { (self.f.fmi2GetString)(self.c, vr, n, p) };
        if let (Some(value), Some(raw)) = (value, raw) {
            for (v, p) in value.iter_mut().zip(raw) {
                *v = text(p);
            }
        }
        status
    }

    pub fn fmi2SetString(
        &self,
        vr: Option<&[u32]>,
        n: usize,
        value: Option<&[Option<&CStr>]>,
    ) -> fmi2Status {
        let values = strings(value);
        let (vr, value) = (array(vr, n), array(values.as_deref(), n));
        // SAFETY: NULL or arrays of `n` elements (NULL or NUL-terminated strings).
        unsafe { (self.f.fmi2SetString)(self.c, vr, n, value) }
    }

    #[allow(clippy::too_many_arguments)]
    pub fn fmi2GetDirectionalDerivative(
        &self,
        unknown: Option<&[u32]>,
        n_unknown: usize,
        known: Option<&[u32]>,
        n_known: usize,
        dv_known: Option<&[f64]>,
        dv_unknown: Option<&mut [f64]>,
    ) -> fmi2Status {
        let (u, k, f) = (array(unknown, n_unknown), array(known, n_known), self.f);
        let (dk, du) = (array(dv_known, n_known), array_mut(dv_unknown, n_unknown));
        // SAFETY: NULL or arrays of their stated lengths.
        unsafe { (f.fmi2GetDirectionalDerivative)(self.c, u, n_unknown, k, n_known, dk, du) }
    }

    derivatives! {
        fmi2SetRealInputDerivatives: &[f64], array;
        fmi2GetRealOutputDerivatives: &mut [f64], array_mut;
    }

    status_queries! {
        fmi2GetStatus: fmi2Status,
        fmi2GetRealStatus: f64,
        fmi2GetIntegerStatus: i32,
        fmi2GetBooleanStatus: fmi2Boolean,
    }

    /// `fmi2GetStringStatus`; the string is copied (`None` for NULL).
    pub fn fmi2GetStringStatus(&self, kind: u32, value: Option<&mut Option<String>>) -> u32 {
        let mut p: fmi2String = null();
        let target = if value.is_some() {
            &raw mut p
        } else {
            null_mut()
        };
        // SAFETY: NULL or a valid out-pointer.
        let status = unsafe { (self.f.fmi2GetStringStatus)(self.c, kind, target) };
        if let Some(v) = value {
            *v = text(p);
        }
        status
    }
}

impl Instance<'static> {
    /// An in-process Model Exchange instance of `M` with a recording logger and debug
    /// logging on.
    ///
    /// # Panics
    /// When `fmi2Instantiate` refuses.
    #[must_use]
    pub fn model_exchange<M: Model>(name: &str) -> Self {
        let (f, sink) = (
            Functions::in_process::<M>(),
            Some(Box::new(Sink::recording())),
        );
        let guid = fmu::xml::guid::<M>();
        Self::of_type(f, fmi2Type_fmi2ModelExchange, name, &guid, sink, true)
            .unwrap_or_else(|e| panic!("{e}"))
    }

    /// An in-process instance of `M` without a logger.
    #[must_use]
    pub fn quiet<M: Model>() -> Self {
        Self::with_sink::<M>("quiet", None, false)
    }
}

constructors!(
    Instance,
    Functions,
    fmu::xml::guid,
    |f, name, guid, sink, on| Self::of_type(f, fmi2Type_fmi2CoSimulation, name, guid, sink, on)
);
