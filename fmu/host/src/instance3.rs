//! One FMI 3.0 instance (Co-Simulation or Model Exchange) behind a safe API, as
//! [`crate::Instance`] is for FMI 2.0: the calls of a master, and every function by its C
//! name with the pointer arguments a misuse test needs, made safe by the rules of that module
//! (an array is `Option<&[T]>` with its length given apart and checked against it: for the
//! value functions, the values array against `nValues`, so that the FMU is never told it has
//! more elements than it has).

use crate::args::{array, array_mut, out};
use crate::functions::Functions3;
use crate::instance::{
    constructors, continuous_reads, logging_and_experiment, me_calls, named, ok, plain,
};
use crate::logger::{Record, Sink, LOG_MESSAGE};
use fmu::fmi3::c::*;
use fmu::Model;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// The four arrays of `fmi3GetVariableDependencies`, each NULL for `None`.
pub type Dependencies<'a> = (
    Option<&'a mut [usize]>,
    Option<&'a mut [u32]>,
    Option<&'a mut [usize]>,
    Option<&'a mut [fmi3DependencyKind]>,
);

/// An FMI 3.0 instance.
pub type Instance3<'f> = crate::instance::Handle<'f, Functions3>;

/// A string argument: NULL for `None`.
fn c_str(s: Option<&CStr>) -> fmi3String {
    s.map_or(null(), CStr::as_ptr)
}

/// The instance environment and `logMessage` of an instantiation logging into `sink`: NULL
/// for `None`.
fn logging(sink: Option<&Sink>) -> (fmi3InstanceEnvironment, fmi3LogMessageCallback) {
    sink.map_or((null_mut(), None), |s| (s.env(), LOG_MESSAGE))
}

impl<'f> Instance3<'f> {
    /// `fmi3InstantiateCoSimulation` with any string NULL and the required intermediate
    /// variables as an array of `n_required` (NULL for `None`); `sink` gives the host's
    /// `logMessage` into it (`None`: a NULL `logMessage`). No `intermediateUpdate`.
    ///
    /// # Errors
    /// When it returns NULL: the records of the sink (if any).
    #[allow(non_snake_case, clippy::too_many_arguments)]
    pub fn fmi3InstantiateCoSimulation(
        f: &'f Functions3,
        name: Option<&CStr>,
        token: Option<&CStr>,
        resource_path: Option<&CStr>,
        (visible, on, event_mode, early_return): (bool, bool, bool, bool),
        required: Option<&[u32]>,
        n: usize,
        sink: Option<Box<Sink>>,
    ) -> Result<Self, Vec<Record>> {
        let (env, log) = logging(sink.as_deref());
        let [name, token, path] = [name, token, resource_path].map(c_str);
        let (instantiate, required) = (f.fmi3InstantiateCoSimulation, array(required, n));
        let flags = (visible, on, event_mode, early_return);
        // SAFETY: NULL or NUL-terminated strings, NULL or an array of `n`; the environment is
        // the boxed sink that the instance keeps.
        let c = unsafe {
            let (v, on, e, r) = flags;
            instantiate(name, token, path, v, on, e, r, required, n, env, log, None)
        };
        Self::made(f, c, sink)
    }

    /// `fmi3InstantiateModelExchange` with any of the instance name, token and resource path
    /// NULL; `sink` as for [`Self::fmi3InstantiateCoSimulation`].
    ///
    /// # Errors
    /// When it returns NULL: the records of the sink (if any).
    #[allow(non_snake_case)]
    pub fn fmi3InstantiateModelExchange(
        f: &'f Functions3,
        (name, token, resource_path): (Option<&CStr>, Option<&CStr>, Option<&CStr>),
        (visible, logging_on): (bool, bool),
        sink: Option<Box<Sink>>,
    ) -> Result<Self, Vec<Record>> {
        let (env, log) = logging(sink.as_deref());
        let [name, token, path] = [name, token, resource_path].map(c_str);
        let instantiate = f.fmi3InstantiateModelExchange;
        // SAFETY: NULL or NUL-terminated strings; the environment is the boxed sink that the
        // instance keeps.
        let c = unsafe { instantiate(name, token, path, visible, logging_on, env, log) };
        Self::made(f, c, sink)
    }

    // ---- the calls of a master ------------------------------------------------------------

    /// `fmi3EnterInitializationMode` without tolerance, starting at `start`, up to `stop`.
    ///
    /// # Errors
    /// When it is not OK.
    pub fn try_enter(&self, start: f64, stop: Option<f64>) -> Result<(), String> {
        let (defined, stop) = (stop.is_some(), stop.unwrap_or(0.0));
        let status = self.fmi3EnterInitializationMode(false, 0.0, start, defined, stop);
        ok(status, "fmi3EnterInitializationMode")
    }

    /// # Errors
    /// When `fmi3ExitInitializationMode` is not OK.
    pub fn try_exit(&self) -> Result<(), String> {
        ok(
            self.fmi3ExitInitializationMode(),
            "fmi3ExitInitializationMode",
        )
    }

    /// Enter (start 0, no stop time) and exit Initialization Mode.
    ///
    /// # Panics
    /// Unless both calls are OK.
    pub fn initialize(&self) {
        let done = self.try_enter(0.0, None).and_then(|()| self.try_exit());
        assert!(done.is_ok(), "{done:?}: {}", self.last_error());
    }

    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`, its out-arguments dropped.
    #[inline]
    pub fn do_step(&self, t: f64, h: f64) -> fmi3Status {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let outs = (Some(&mut event), Some(&mut terminate), Some(&mut early));
        self.fmi3DoStep((t, h, true), outs.0, outs.1, outs.2, Some(&mut last))
    }

    /// `fmi3GetFloat64(vr, out)`; the lengths must agree.
    #[inline]
    pub fn get_float64_into(&self, vr: &[u32], out: &mut [f64]) -> fmi3Status {
        assert_eq!(vr.len(), out.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is NULL or live.
        unsafe {
            (self.f.fmi3GetFloat64)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
        }
    }

    /// # Errors
    /// When [`Self::get_float64_into`] is not OK.
    pub fn try_get_float64_into(&self, vr: &[u32], out: &mut [f64]) -> Result<(), String> {
        ok(self.get_float64_into(vr, out), "fmi3GetFloat64")
    }

    /// `fmi3SetFloat64(vr, values)`; the lengths must agree.
    #[inline]
    pub fn set_float64(&self, vr: &[u32], values: &[f64]) -> fmi3Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is NULL or live.
        unsafe {
            (self.f.fmi3SetFloat64)(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len())
        }
    }

    /// # Errors
    /// When [`Self::set_float64`] is not OK.
    pub fn try_set_float64(&self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        ok(self.set_float64(vr, values), "fmi3SetFloat64")
    }
}

/// `fmi3Get<Type>` and `fmi3Set<Type>`: `nvr` value references, `n_values` values.
macro_rules! values {
    ($($get:ident, $set:ident: $t:ty;)*) => {$(
        pub fn $get(&self, vr: Option<&[u32]>, nvr: usize, v: Option<&mut [$t]>, n: usize) -> u32 {
            // SAFETY: NULL or arrays of `nvr` and `n` elements.
            unsafe { (self.f.$get)(self.c, array(vr, nvr), nvr, array_mut(v, n), n) }
        }

        pub fn $set(&self, vr: Option<&[u32]>, nvr: usize, v: Option<&[$t]>, n: usize) -> u32 {
            // SAFETY: NULL or arrays of `nvr` and `n` elements.
            unsafe { (self.f.$set)(self.c, array(vr, nvr), nvr, array(v, n), n) }
        }
    )*};
}

/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` (one C signature), each
/// array with the length the call is told.
macro_rules! partials {
    ($($name:ident),*) => {$(
        pub fn $name(
            &self,
            (unknowns, n_unknowns): (Option<&[u32]>, usize),
            (knowns, n_knowns): (Option<&[u32]>, usize),
            (seed, n_seed): (Option<&[f64]>, usize),
            (sensitivity, n_sensitivity): (Option<&mut [f64]>, usize),
        ) -> fmi3Status {
            let (u, k) = (array(unknowns, n_unknowns), array(knowns, n_knowns));
            let (s, out) = (array(seed, n_seed), array_mut(sensitivity, n_sensitivity));
            let f = self.f.$name;
            // SAFETY: NULL or arrays of their stated lengths.
            unsafe { f(self.c, u, n_unknowns, k, n_knowns, s, n_seed, out, n_sensitivity) }
        }
    )*};
}

/// Every FMI 3.0 function with this instance that the tests make, by its C name.
#[allow(non_snake_case)]
impl Instance3<'_> {
    logging_and_experiment!(bool, fmi3Status: fmi3SetDebugLogging, fmi3EnterInitializationMode);

    plain!(fmi3Status:
        fmi3ExitInitializationMode,
        fmi3EnterEventMode,
        fmi3Terminate,
        fmi3Reset,
        fmi3EnterConfigurationMode,
        fmi3ExitConfigurationMode,
        fmi3EvaluateDiscreteStates,
        fmi3EnterContinuousTimeMode,
        fmi3EnterStepMode
    );

    values! {
        fmi3GetFloat32, fmi3SetFloat32: f32;
        fmi3GetFloat64, fmi3SetFloat64: f64;
        fmi3GetInt8, fmi3SetInt8: i8;
        fmi3GetInt32, fmi3SetInt32: i32;
        fmi3GetInt64, fmi3SetInt64: i64;
        fmi3GetUInt64, fmi3SetUInt64: u64;
        fmi3GetBoolean, fmi3SetBoolean: bool;
    }

    /// `fmi3DoStep` with NULL or real out-arguments: `eventHandlingNeeded`,
    /// `terminateSimulation`, `earlyReturn`, `lastSuccessfulTime`.
    #[inline]
    pub fn fmi3DoStep(
        &self,
        (t, h, no_prior): (f64, f64, bool),
        event_handling_needed: Option<&mut bool>,
        terminate_simulation: Option<&mut bool>,
        early_return: Option<&mut bool>,
        last_successful_time: Option<&mut f64>,
    ) -> fmi3Status {
        let (e, ts) = (out(event_handling_needed), out(terminate_simulation));
        let (er, last) = (out(early_return), out(last_successful_time));
        // SAFETY: NULL or valid out-pointers.
        unsafe { (self.f.fmi3DoStep)(self.c, t, h, no_prior, e, ts, er, last) }
    }

    partials!(fmi3GetDirectionalDerivative, fmi3GetAdjointDerivative);

    /// `fmi3UpdateDiscreteStates` with NULL or real out-arguments: `discreteStatesNeedUpdate`,
    /// `terminateSimulation`, `nominalsOfContinuousStatesChanged`,
    /// `valuesOfContinuousStatesChanged`, `nextEventTimeDefined`, then `nextEventTime`.
    pub fn fmi3UpdateDiscreteStates(
        &self,
        [a, b, c, d, e]: [Option<&mut bool>; 5],
        next_event_time: Option<&mut f64>,
    ) -> fmi3Status {
        let (f, [a, b, c, d, e]) = (self.f.fmi3UpdateDiscreteStates, [a, b, c, d, e].map(out));
        // SAFETY: NULL or valid out-pointers.
        unsafe { f(self.c, a, b, c, d, e, out(next_event_time)) }
    }

    me_calls!(fmi3Status, bool:
        fmi3CompletedIntegratorStep, fmi3SetTime, fmi3SetContinuousStates);

    continuous_reads! { fmi3Status:
        fmi3GetContinuousStateDerivatives,
        fmi3GetEventIndicators,
        fmi3GetContinuousStates,
        fmi3GetNominalsOfContinuousStates,
    }

    pub fn fmi3GetNumberOfContinuousStates(&self, n: Option<&mut usize>) -> fmi3Status {
        // SAFETY: NULL or a valid out-pointer.
        unsafe { (self.f.fmi3GetNumberOfContinuousStates)(self.c, out(n)) }
    }

    pub fn fmi3GetNumberOfEventIndicators(&self, n: Option<&mut usize>) -> fmi3Status {
        // SAFETY: NULL or a valid out-pointer.
        unsafe { (self.f.fmi3GetNumberOfEventIndicators)(self.c, out(n)) }
    }

    pub fn fmi3GetOutputDerivatives(
        &self,
        vr: Option<&[u32]>,
        nvr: usize,
        orders: Option<&[i32]>,
        values: Option<&mut [f64]>,
        n_values: usize,
    ) -> fmi3Status {
        let f = self.f.fmi3GetOutputDerivatives;
        let vr = array(vr, nvr);
        // SAFETY: NULL or arrays of their stated lengths.
        unsafe {
            f(
                self.c,
                vr,
                nvr,
                array(orders, nvr),
                array_mut(values, n_values),
                n_values,
            )
        }
    }

    pub fn fmi3GetNumberOfVariableDependencies(&self, vr: u32, n: Option<&mut usize>) -> u32 {
        // SAFETY: NULL or a valid out-pointer.
        unsafe { (self.f.fmi3GetNumberOfVariableDependencies)(self.c, vr, out(n)) }
    }

    /// `fmi3GetVariableDependencies` into four arrays of `n` elements (each NULL for `None`):
    /// `elementIndicesOfDependent`, `independents`, `elementIndicesOfIndependents`,
    /// `dependencyKinds`.
    pub fn fmi3GetVariableDependencies(
        &self,
        dependent: u32,
        (elements, independents, independent_elements, kinds): Dependencies,
        n: usize,
    ) -> fmi3Status {
        let (e, i) = (array_mut(elements, n), array_mut(independents, n));
        let (ie, k) = (array_mut(independent_elements, n), array_mut(kinds, n));
        // SAFETY: NULL or arrays of `n` elements.
        unsafe { (self.f.fmi3GetVariableDependencies)(self.c, dependent, e, i, ie, k, n) }
    }
}

impl Instance3<'_> {
    /// The FMI 2.0 functions without pointers but the instance, the value and the status
    /// functions, then `fmi2FreeInstance`, each given this FMI 3.0 instance (the FMU must
    /// refuse it, and leave it as it is, by its tag): each C name with its status.
    #[must_use]
    pub fn fmi2_calls_with_this(&self, f2: &crate::Functions) -> Vec<(&'static str, u32)> {
        // SAFETY: a live instance (no FMI 2.0 one): its tag is readable; every other
        // argument is NULL or zero.
        unsafe { f2.call_each(self.c) }
    }
}

impl crate::Instance<'_> {
    /// Every FMI 3.0 function that takes an instance, then `fmi3FreeInstance`, each given
    /// this FMI 2.0 instance (the FMU must refuse it, and leave it as it is, by its tag): each
    /// C name with its status.
    #[must_use]
    pub fn fmi3_calls_with_this(&self, f3: &Functions3) -> Vec<(&'static str, fmi3Status)> {
        // SAFETY: as for `fmi2_calls_with_this`.
        unsafe { f3.call_each(self.component()) }
    }
}

constructors!(
    Instance3,
    Functions3,
    fmu::xml::instantiation_token,
    |f, name, token, sink, on| {
        named("fmi3InstantiateCoSimulation", name, token, |name, token| {
            let (name, token, options) = (Some(name), Some(token), (false, on, false, false));
            Self::fmi3InstantiateCoSimulation(f, name, token, None, options, None, 0, sink)
        })
    }
);

impl Instance3<'static> {
    /// An in-process Model Exchange instance of `M` with a recording logger, debug logging
    /// `logging_on`.
    ///
    /// # Panics
    /// When `fmi3InstantiateModelExchange` refuses.
    #[must_use]
    pub fn model_exchange<M: Model>(name: &str, logging_on: bool) -> Self {
        let token = fmu::xml::instantiation_token::<M>();
        let f = Functions3::in_process::<M>();
        let sink = Some(Box::new(Sink::recording()));
        let instantiate = |name: &CStr, token: &CStr| {
            let strings = (Some(name), Some(token), None);
            Self::fmi3InstantiateModelExchange(f, strings, (false, logging_on), sink)
        };
        named("fmi3InstantiateModelExchange", name, &token, instantiate)
            .unwrap_or_else(|e| panic!("{e}"))
    }
}
