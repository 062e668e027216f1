//! A minimal host for the reliability tests: one instance of model `M` driven through the
//! generic C functions of [`fmu::fmi2`], with a [`Sink`] as its logger.

use crate::sink::{Record, Sink};
use crate::{callbacks, guid};
use fmu::c::*;
use fmu::fmi2 as ffi;
use fmu::state::State;
use fmu::Model;
use std::ffi::CString;
use std::marker::PhantomData;
use std::ptr::{null, null_mut};

/// One instance. Dropping it frees the instance (and nothing else: FMU states are the caller's).
pub struct Host<M: Model> {
    c: fmi2Component,
    /// Boxed so that its address (the `componentEnvironment`) is stable.
    pub sink: Box<Sink>,
    _model: PhantomData<M>,
}

// SAFETY: an instance may be called from any thread, one call at a time (FMI 2.0.5 section
// 2.1.5); `Host` owns it and is not `Sync`.
unsafe impl<M: Model> Send for Host<M> {}

impl<M: Model> Host<M> {
    /// A new instance; `sink` receives its messages (`None`: a NULL logger).
    pub fn new(name: &str, sink: Option<Sink>, logging_on: bool) -> Self {
        let has_logger = sink.is_some();
        let sink = Box::new(sink.unwrap_or_default());
        let functions = callbacks(sink.env(), has_logger);
        let name = CString::new(name).unwrap_or_default();
        let guid = guid::<M>();
        // SAFETY: valid strings and callbacks, which the FMU copies.
        let c = unsafe {
            ffi::fmi2Instantiate::<M>(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                null(),
                &functions,
                fmi2False,
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        assert!(!c.is_null(), "fmi2Instantiate failed: {:?}", sink.take());
        Self {
            c,
            sink,
            _model: PhantomData,
        }
    }

    /// A silent instance (NULL logger).
    #[must_use]
    pub fn quiet() -> Self {
        Self::new("quiet", None, false)
    }

    #[must_use]
    pub fn component(&self) -> fmi2Component {
        self.c
    }

    #[must_use]
    pub fn state(&self) -> Option<State> {
        // SAFETY: a live instance.
        unsafe { ffi::instance_state::<M>(self.c) }
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe {
            ffi::fmi2SetupExperiment::<M>(
                self.c,
                fmi2False,
                0.0,
                start,
                fmi2Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { ffi::fmi2EnterInitializationMode::<M>(self.c) }
    }

    pub fn exit(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { ffi::fmi2ExitInitializationMode::<M>(self.c) }
    }

    /// Setup (start 0, no stop time), enter and exit initialization; panics unless all OK.
    pub fn initialize(&mut self) {
        assert_eq!(self.setup(0.0, None), fmi2Status_fmi2OK);
        assert_eq!(self.enter(), fmi2Status_fmi2OK);
        assert_eq!(self.exit(), fmi2Status_fmi2OK);
    }

    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of their true length.
        unsafe { ffi::fmi2SetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of their true length.
        unsafe { ffi::fmi2SetInteger::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// The reals of `vrs`; panics unless the call is OK.
    pub fn get_real(&mut self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: arrays of their true length.
        let status =
            unsafe { ffi::fmi2GetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2GetReal");
        out
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { ffi::fmi2DoStep::<M>(self.c, t, h, fmi2True) }
    }

    pub fn reset(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { ffi::fmi2Reset::<M>(self.c) }
    }

    pub fn terminate(&mut self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { ffi::fmi2Terminate::<M>(self.c) }
    }

    /// `fmi2LastSuccessfulTime`; panics unless the call is OK.
    pub fn last_successful_time(&mut self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: a live instance, a valid out-pointer.
        let status = unsafe {
            ffi::fmi2GetRealStatus::<M>(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
        };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2GetRealStatus");
        t
    }

    /// A new FMU state; panics unless OK. Free it with [`Self::free_state`].
    pub fn get_state(&mut self) -> fmi2FMUstate {
        let mut p: fmi2FMUstate = null_mut();
        // SAFETY: a live instance, a valid out-pointer.
        let status = unsafe { ffi::fmi2GetFMUstate::<M>(self.c, &mut p) };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2GetFMUstate");
        p
    }

    /// # Safety
    /// `p` is NULL or a live FMU state of this instance.
    pub unsafe fn set_state(&mut self, p: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the caller's promise.
        unsafe { ffi::fmi2SetFMUstate::<M>(self.c, p) }
    }

    /// # Safety
    /// `p` is NULL or a live FMU state of this instance; it is freed.
    pub unsafe fn free_state(&mut self, mut p: fmi2FMUstate) {
        // SAFETY: the caller's promise.
        let status = unsafe { ffi::fmi2FreeFMUstate::<M>(self.c, &mut p) };
        assert_eq!(status, fmi2Status_fmi2OK, "fmi2FreeFMUstate");
    }

    /// The messages received since the last call.
    pub fn records(&self) -> Vec<Record> {
        self.sink.take()
    }
}

impl<M: Model> Drop for Host<M> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { ffi::fmi2FreeInstance::<M>(self.c) };
    }
}
