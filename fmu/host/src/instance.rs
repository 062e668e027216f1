//! One FMU instance of either version behind a safe API ([`Handle`]: [`Instance`] for FMI 2.0,
//! [`Instance3`] for FMI 3.0): its instantiation with any argument NULL, the convenient calls
//! of a test or a master (statuses returned, values as slices), its logger's records. Every
//! function by its C name is in `calls`.

use crate::args::{c_str, ptr};
use crate::functions::{Functions, Functions3, Table};
use crate::logger::{log_message, Record, Sink, LOGGER};
use crate::states::{FmuStates, StateArg, StateId, States};
use fmu::c::fmi2Type_fmi2CoSimulation as fmi2CoSimulation;
use fmu::c::{fmi2Boolean, fmi2CallbackFunctions, fmi2False, fmi2True, fmi2Type};
use fmu::state::State;
use fmu::Model;
use std::ffi::{CStr, CString};
use std::os::raw::c_void;
use std::ptr::{null, null_mut};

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

/// One instance of an FMU whose functions are the table `F`, freed on drop (the FMU frees
/// the FMU states still kept).
pub struct Handle<'f, F: Table> {
    pub(crate) f: &'f F,
    /// NULL only for a NULL instance ([`Handle::null`]).
    pub(crate) c: *mut c_void,
    sink: Option<Box<Sink>>,
    pub(crate) states: States,
}

/// An FMI 2.0 instance.
pub type Instance<'f> = Handle<'f, Functions>;
/// An FMI 3.0 instance.
pub type Instance3<'f> = Handle<'f, Functions3>;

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

impl<'f, F: Table> Handle<'f, F> {
    /// The instance `c` an instantiation returned, logging into `sink`; NULL: `Err` with
    /// what the sink received.
    fn made(f: &'f F, c: *mut c_void, sink: Option<Box<Sink>>) -> Result<Self, Vec<Record>> {
        if c.is_null() {
            return Err(sink.map(|s| s.take()).unwrap_or_default());
        }
        Ok(Self { f, c, sink, states: States::default() })
    }

    /// The instance whose every call passes NULL as the instance.
    #[must_use]
    pub fn null(f: &'f F) -> Self {
        Self { f, c: null_mut(), sink: None, states: States::default() }
    }

    #[must_use]
    pub fn functions(&self) -> &'f F {
        self.f
    }

    /// The instance's handle (NULL for a NULL instance), for calls through
    /// [`Self::functions`].
    #[must_use]
    pub fn component(&self) -> *mut c_void {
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
        self.sink.take()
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

    /// The last message of status error or fatal ("" if none; the numbers are the same
    /// in both versions).
    #[must_use]
    pub fn last_error(&self) -> String {
        // fmi2Error and fmi2Fatal, fmi3Error and fmi3Fatal.
        let records = self.records().into_iter().rev();
        records.filter(|r| matches!(r.status, 3 | 4)).map(|r| r.message).next().unwrap_or_default()
    }

    /// Panics unless `status` is OK, with `what` and the last error logged.
    #[track_caller]
    fn check(&self, status: u32, what: &str) {
        assert_eq!(status, 0, "{what}: {}", self.last_error());
    }

    /// The state-machine state (`None` for a NULL instance, or one the table's model does not
    /// take for its own).
    #[must_use]
    pub fn state(&self) -> Option<State> {
        // SAFETY: `c` is NULL or a live instance of the table's model.
        unsafe { (self.f.instance_state())(self.c) }
    }
}

/// The FMU-state calls of a test, on either version.
impl<F: Table> Handle<'_, F>
where
    Self: FmuStates,
{
    /// A new FMU state, kept by this instance.
    ///
    /// # Panics
    /// Unless the call is OK and gives a state.
    pub fn get_state(&self) -> StateId {
        let (status, id) = self.get_fmu_state(StateArg::New);
        self.check(status, "GetFMUState");
        id.expect("GetFMUState: OK without a state")
    }

    /// The serialized form of a state.
    ///
    /// # Panics
    /// Unless both calls are OK.
    pub fn serialize(&self, id: StateId) -> Vec<u8> {
        let mut size = 0;
        self.check(self.serialized_fmu_state_size(Some(id), Some(&mut size)), "StateSize");
        let mut bytes = vec![0_u8; size];
        self.check(self.serialize_fmu_state(Some(id), size, Some(&mut bytes)), "Serialize");
        bytes
    }

    /// Deserializes into a new state: the status and the state, if one was made.
    pub fn deserialize(&self, bytes: &[u8]) -> (u32, Option<StateId>) {
        self.deserialize_fmu_state(Some(bytes), bytes.len(), StateArg::New)
    }
}

/// The in-process constructors of both versions (`$token` gives the model's GUID or token,
/// `$instantiate` names the version's Co-Simulation instantiation).
macro_rules! constructors {
    ($ty:ident, $functions:ident, $($token:ident)::+, $instantiate:literal) => {
        impl $ty<'static> {
            /// An in-process Co-Simulation instance of `M` logging into `sink` (`None`: no
            /// logger).
            ///
            /// # Panics
            /// When the FMU refuses, or `name` contains a NUL.
            #[must_use]
            pub fn with_sink<M: Model>(name: &str, sink: Option<Sink>, logging_on: bool) -> Self {
                let token = CString::new($($token)::+::<M>()).unwrap();
                let (name, f) = (CString::new(name).unwrap(), $functions::in_process::<M>());
                Self::co_simulation(f, &name, &token, sink.map(Box::new), logging_on)
                    .unwrap_or_else(|r| panic!(concat!($instantiate, " refused {:?}: {:?}"), name, r))
            }

            /// An in-process instance of `M` with a recording logger and debug logging on.
            #[must_use]
            pub fn of<M: Model>(name: &str) -> Self {
                Self::with_sink::<M>(name, Some(Sink::recording()), true)
            }

            /// An in-process instance of `M` without a logger.
            #[must_use]
            pub fn quiet<M: Model>() -> Self {
                Self::with_sink::<M>("quiet", None, false)
            }
        }
    };
}
constructors!(Instance, Functions, fmu::xml::guid, "fmi2Instantiate");
constructors!(Instance3, Functions3, fmu::xml::instantiation_token, "fmi3InstantiateCoSimulation");

#[allow(non_snake_case)]
impl<'f> Instance<'f> {
    /// `fmi2Instantiate(name, fmuType, guid, location, callbacks, visible, loggingOn)` with any
    /// of them NULL; the instance, or what was logged when the FMU refused.
    ///
    /// # Errors
    /// When `fmi2Instantiate` returns NULL: the records of the sink (if any).
    #[allow(clippy::too_many_arguments)]
    pub fn fmi2Instantiate(
        f: &'f Functions, name: Option<&CStr>, fmu_type: fmi2Type, guid: Option<&CStr>,
        location: Option<&CStr>, callbacks: Callbacks, visible: fmi2Boolean, on: fmi2Boolean,
    ) -> Result<Self, Vec<Record>> {
        let (env, sink) = match callbacks {
            Callbacks::Null => (None, None),
            Callbacks::NoLogger => (Some(null_mut()), None),
            Callbacks::Logger(sink) => (Some(sink.env()), Some(sink)),
        };
        let functions = env.map(|env| fmi2CallbackFunctions {
            logger: if env.is_null() { None } else { LOGGER },
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: env,
        });
        let [name, guid, location] = [name, guid, location].map(c_str);
        let p = functions.as_ref().map_or(null(), std::ptr::from_ref);
        // SAFETY: NULL or NUL-terminated strings, NULL or callbacks that outlive the call (the
        // FMU copies them), whose environment is the boxed sink that the instance keeps.
        let c = unsafe { (f.fmi2Instantiate)(name, fmu_type, guid, location, p, visible, on) };
        Self::made(f, c, sink)
    }

    /// A Co-Simulation instance, not visible, logging into `sink` (`None`: no logger).
    ///
    /// # Errors
    /// When `fmi2Instantiate` returns NULL: the records of the sink (if any).
    pub fn co_simulation(
        f: &'f Functions, name: &CStr, guid: &CStr, sink: Option<Box<Sink>>, on: bool,
    ) -> Result<Self, Vec<Record>> {
        let (callbacks, cs) =
            (sink.map_or(Callbacks::NoLogger, Callbacks::Logger), fmi2CoSimulation);
        Self::fmi2Instantiate(f, Some(name), cs, Some(guid), None, callbacks, fmi2False, on.into())
    }

    /// `fmi2SetupExperiment` without tolerance.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> u32 {
        let (defined, stop) = (fmi2Boolean::from(stop.is_some()), stop.unwrap_or(0.0));
        self.fmi2SetupExperiment(fmi2False, 0.0, start, defined, stop)
    }

    /// Setup (start 0, no stop time), enter and exit Initialization Mode.
    ///
    /// # Panics
    /// Unless every call is OK and (where the host knows the state) the instance is in
    /// stepComplete.
    pub fn initialize(&self) {
        self.check(self.setup(0.0, None), "fmi2SetupExperiment");
        self.check(self.fmi2EnterInitializationMode(), "fmi2EnterInitializationMode");
        self.check(self.fmi2ExitInitializationMode(), "fmi2ExitInitializationMode");
        let state = self.state();
        assert!(state.is_none_or(|s| s == State::ReadyToStep), "after initialization: {state:?}");
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> u32 {
        self.fmi2DoStep(t, h, fmi2True)
    }

    /// `fmi2GetReal(vr, out)`; `out` has at least as many elements as `vr`.
    #[inline]
    pub fn get_reals_into(&self, vr: &[u32], out: &mut [f64]) -> u32 {
        self.fmi2GetReal(Some(vr), vr.len(), Some(out))
    }

    /// `fmi2GetReal` of `vr`: the status and the values (NaN where not written).
    pub fn get_reals(&self, vr: &[u32]) -> (u32, Vec<f64>) {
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

    /// The real `vr` (as [`Self::reals`]).
    #[must_use]
    pub fn get_real(&self, vr: u32) -> f64 {
        self.reals(&[vr])[0]
    }

    /// `fmi2SetReal(vr, values)`; `values` has at least as many elements as `vr`.
    #[inline]
    pub fn set_reals(&self, vr: &[u32], values: &[f64]) -> u32 {
        self.fmi2SetReal(Some(vr), vr.len(), Some(values))
    }

    pub fn set_real(&self, vr: u32, value: f64) -> u32 {
        self.set_reals(&[vr], &[value])
    }

    pub fn set_integer(&self, vr: u32, value: i32) -> u32 {
        self.fmi2SetInteger(Some(&[vr]), 1, Some(&[value]))
    }

    /// `fmi2LastSuccessfulTime`.
    ///
    /// # Panics
    /// Unless the call is OK.
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        let kind = fmu::c::fmi2StatusKind_fmi2LastSuccessfulTime;
        self.check(self.fmi2GetRealStatus(kind, Some(&mut t)), "fmi2GetRealStatus");
        t
    }

    /// Every FMI 3.0 function that takes an instance, then `fmi3FreeInstance`, each given
    /// this FMI 2.0 instance (the FMU must refuse it, and leave it as it is, by its tag): each
    /// C name with its status.
    #[must_use]
    pub fn fmi3_calls_with_this(&self, f3: &Functions3) -> Vec<(&'static str, u32)> {
        // SAFETY: a live instance (no FMI 3.0 one): its tag is readable; every other
        // argument is NULL or zero.
        unsafe { f3.call_each(self.c) }
    }
}

/// The instance environment and `logMessage` of an instantiation logging into `sink`: NULL
/// for `None`.
fn logging(sink: Option<&Sink>) -> (*mut c_void, fmu::fmi3::c::fmi3LogMessageCallback) {
    sink.map_or((null_mut(), None), |s| (s.env(), Some(log_message)))
}

#[allow(non_snake_case)]
impl<'f> Instance3<'f> {
    /// `fmi3InstantiateCoSimulation` with any string NULL and the required intermediate
    /// variables as an array of `n` (NULL for `None`); `sink` gives the host's `logMessage`
    /// into it (`None`: a NULL `logMessage`). No `intermediateUpdate`.
    ///
    /// # Errors
    /// When it returns NULL: the records of the sink (if any).
    #[allow(clippy::too_many_arguments)]
    pub fn fmi3InstantiateCoSimulation(
        f: &'f Functions3, name: Option<&CStr>, token: Option<&CStr>, path: Option<&CStr>,
        (visible, on, event_mode, early_return): (bool, bool, bool, bool),
        required: Option<&[u32]>, n: usize, sink: Option<Box<Sink>>,
    ) -> Result<Self, Vec<Record>> {
        let ((env, log), required) = (logging(sink.as_deref()), ptr(required, n));
        let [name, token, path] = [name, token, path].map(c_str);
        let (instantiate, (v, e, r)) =
            (f.fmi3InstantiateCoSimulation, (visible, event_mode, early_return));
        // SAFETY: NULL or NUL-terminated strings, NULL or an array of `n`; the environment is
        // the boxed sink that the instance keeps.
        let c = unsafe { instantiate(name, token, path, v, on, e, r, required, n, env, log, None) };
        Self::made(f, c, sink)
    }

    /// `fmi3InstantiateModelExchange` with any of the instance name, token and resource path
    /// NULL; `sink` as for [`Self::fmi3InstantiateCoSimulation`].
    ///
    /// # Errors
    /// When it returns NULL: the records of the sink (if any).
    pub fn fmi3InstantiateModelExchange(
        f: &'f Functions3, (name, token, path): (Option<&CStr>, Option<&CStr>, Option<&CStr>),
        (visible, on): (bool, bool), sink: Option<Box<Sink>>,
    ) -> Result<Self, Vec<Record>> {
        let (env, log) = logging(sink.as_deref());
        let [name, token, path] = [name, token, path].map(c_str);
        // SAFETY: NULL or NUL-terminated strings; the environment is the boxed sink that the
        // instance keeps.
        let c =
            unsafe { (f.fmi3InstantiateModelExchange)(name, token, path, visible, on, env, log) };
        Self::made(f, c, sink)
    }

    /// A Co-Simulation instance, not visible, without event mode or early return, logging into
    /// `sink` (`None`: no logger).
    ///
    /// # Errors
    /// When `fmi3InstantiateCoSimulation` returns NULL: the records of the sink (if any).
    pub fn co_simulation(
        f: &'f Functions3, name: &CStr, token: &CStr, sink: Option<Box<Sink>>, on: bool,
    ) -> Result<Self, Vec<Record>> {
        let (name, token, options) = (Some(name), Some(token), (false, on, false, false));
        Self::fmi3InstantiateCoSimulation(f, name, token, None, options, None, 0, sink)
    }

    /// Enter (start 0, no stop time) and exit Initialization Mode.
    ///
    /// # Panics
    /// Unless both calls are OK.
    pub fn initialize(&self) {
        let status = self.fmi3EnterInitializationMode(false, 0.0, 0.0, false, 0.0);
        self.check(status, "fmi3EnterInitializationMode");
        self.check(self.fmi3ExitInitializationMode(), "fmi3ExitInitializationMode");
    }

    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`, its out-arguments dropped.
    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> u32 {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let outs = (Some(&mut event), Some(&mut terminate), Some(&mut early));
        self.fmi3DoStep((t, h, true), outs.0, outs.1, outs.2, Some(&mut last))
    }

    /// `fmi3GetFloat64(vr, out)`; `out` has at least as many elements as `vr`.
    #[inline]
    pub fn get_float64_into(&self, vr: &[u32], out: &mut [f64]) -> u32 {
        self.fmi3GetFloat64(Some(vr), vr.len(), Some(out), vr.len())
    }

    /// `fmi3SetFloat64(vr, values)`; `values` has at least as many elements as `vr`.
    #[inline]
    pub fn set_float64(&self, vr: &[u32], values: &[f64]) -> u32 {
        self.fmi3SetFloat64(Some(vr), vr.len(), Some(values), vr.len())
    }

    /// The FMI 2.0 functions without pointers but the instance, the value and the status
    /// functions, then `fmi2FreeInstance`, each given this FMI 3.0 instance (the FMU must
    /// refuse it, and leave it as it is, by its tag): each C name with its status.
    #[must_use]
    pub fn fmi2_calls_with_this(&self, f2: &Functions) -> Vec<(&'static str, u32)> {
        // SAFETY: as for `fmi3_calls_with_this`.
        unsafe { f2.call_each(self.c) }
    }
}
