//! One co-simulation FMU, FMI 2.0 or 3.0, through rust-fmi's importer: the calls of the master
//! with their status as an FMI status code, and the FMU's log messages of each call.

use std::collections::VecDeque;
use std::ffi::CString;
use std::io::Cursor;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _, InstanceCS as Instance2};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS as Instance3;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Error, Fmi3Model as _, Fmi3Res, GetSet as _};

use crate::log_capture;

/// FMI status codes (the same numbers in FMI 2.0 and 3.0; `PENDING` is FMI 2.0's only).
pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;
pub const PENDING: i32 = 5;

/// The most log messages kept per instance (the oldest go first).
const MAX_MESSAGES: usize = 200;

/// A value to set, in the FMI type of the variable.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Float64(f64),
    /// FMI 2.0's Integer and Enumeration, FMI 3.0's Int32.
    Int32(i32),
    /// FMI 3.0's Enumeration.
    Int64(i64),
    Boolean(bool),
    String(String),
}

/// The type in which a variable is read back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Float64,
    Int32,
    Int64,
    Boolean,
}

/// An FMI call that returned a status the master cannot go on after.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub instance: String,
    pub function: String,
    pub status: i32,
    /// The FMU's log messages since the run began.
    pub messages: Vec<String>,
}

fn status2(r: Result<Fmi2Res, Fmi2Error>) -> i32 {
    match r {
        Ok(Fmi2Res::OK) => OK,
        Ok(Fmi2Res::Warning) => WARNING,
        Ok(Fmi2Res::Pending) => PENDING,
        Err(Fmi2Error::Discard) => DISCARD,
        Err(Fmi2Error::Fatal) => FATAL,
        Err(_) => ERROR,
    }
}

fn status3(r: Result<Fmi3Res, Fmi3Error>) -> i32 {
    match r {
        Ok(Fmi3Res::OK) => OK,
        Ok(Fmi3Res::Warning) => WARNING,
        Err(Fmi3Error::Discard) => DISCARD,
        Err(Fmi3Error::Fatal) => FATAL,
        Err(_) => ERROR,
    }
}

// The instance is declared before its import so that it is freed before the import's
// extracted files are deleted. One per instance, stepped in the hot loop: the variants'
// sizes (the bindings' function tables) cost nothing, a box would cost an indirection.
#[allow(clippy::large_enum_variant)]
enum Inner {
    V2 {
        instance: Instance2,
        _import: Fmi2Import,
    },
    V3 {
        instance: Instance3,
        _import: Fmi3Import,
        /// fmi3DoStep's lastSuccessfulTime of the last step.
        last_successful: f64,
    },
}

/// An instantiated co-simulation FMU.
pub struct Slave {
    name: String,
    inner: Inner,
    /// Log categories switched on after instantiation and after every reset.
    categories: Vec<String>,
    messages: VecDeque<String>,
    /// Set once a run has begun: the next run resets the FMU first.
    used: bool,
    /// Start, stop and tolerance of the run.
    experiment: (f64, f64, Option<f64>),
}

impl Slave {
    /// Extracts and instantiates the FMU (`loggingOn = false`, then the `categories` switched
    /// on with fmi2SetDebugLogging / fmi3SetDebugLogging).
    pub fn load(
        archive: &[u8],
        fmi3: bool,
        name: &str,
        categories: Vec<String>,
    ) -> Result<Slave, Failure> {
        log_capture::install();
        log_capture::take();
        let fail = |function: &str, what: String| Failure {
            instance: name.to_owned(),
            function: function.to_owned(),
            status: ERROR,
            messages: log_capture::take().into_iter().chain([what]).collect(),
        };
        let inner = if fmi3 {
            let f = "fmi3InstantiateCoSimulation";
            let import: Fmi3Import =
                fmi::import::new(Cursor::new(archive)).map_err(|e| fail(f, e.to_string()))?;
            let instance = import
                .instantiate_cs(name, false, false, false, false, &[])
                .map_err(|e| fail(f, e.to_string()))?;
            Inner::V3 {
                instance,
                _import: import,
                last_successful: f64::NAN,
            }
        } else {
            let f = "fmi2Instantiate";
            let import: Fmi2Import =
                fmi::import::new(Cursor::new(archive)).map_err(|e| fail(f, e.to_string()))?;
            let instance = import
                .instantiate_cs(name, false, false)
                .map_err(|e| fail(f, e.to_string()))?;
            Inner::V2 {
                instance,
                _import: import,
            }
        };
        let mut slave = Slave {
            name: name.to_owned(),
            inner,
            categories,
            messages: VecDeque::new(),
            used: false,
            experiment: (0.0, 0.0, None),
        };
        slave.enable_status_logging();
        Ok(slave)
    }

    pub fn name(&self) -> &str {
        &self.name
    }

    pub fn fmi3(&self) -> bool {
        matches!(self.inner, Inner::V3 { .. })
    }

    /// This FMU's name of the FMI function that FMI 2.0 calls `fmi2` + `name`.
    pub fn function(&self, name: &str) -> String {
        if !self.fmi3() {
            return format!("fmi2{name}");
        }
        let renamed = match name {
            "GetReal" => "GetFloat64",
            "SetReal" => "SetFloat64",
            "GetInteger" => "GetInt32",
            "SetInteger" => "SetInt32",
            other => other,
        };
        format!("fmi3{renamed}")
    }

    /// The log messages since the last [`Slave::begin`].
    pub fn messages(&self) -> Vec<String> {
        self.messages.iter().cloned().collect()
    }

    /// Moves the messages logged on this thread into this instance's (the call just made was
    /// this instance's: FMI calls are synchronous).
    #[inline(always)]
    fn collect(&mut self, status: i32) -> i32 {
        if log_capture::pending() {
            self.take_messages();
        }
        status
    }

    // out of the step loop's code: messages are rare
    #[cold]
    #[inline(never)]
    fn take_messages(&mut self) {
        for m in log_capture::take() {
            if self.messages.len() == MAX_MESSAGES {
                self.messages.pop_front();
            }
            self.messages.push_back(m);
        }
    }

    /// A [`Failure`] of `function` with this instance's messages.
    pub fn failure(&self, function: &str, status: i32) -> Failure {
        Failure {
            instance: self.name.clone(),
            function: function.to_owned(),
            status,
            messages: self.messages(),
        }
    }

    /// Fails unless `status` is OK or Warning.
    fn check(&mut self, function: &str, status: i32) -> Result<(), Failure> {
        let status = self.collect(status);
        if status > WARNING {
            return Err(self.failure(function, status));
        }
        Ok(())
    }

    fn enable_status_logging(&mut self) {
        if self.categories.is_empty() {
            return;
        }
        let cats: Vec<&str> = self.categories.iter().map(String::as_str).collect();
        let status = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.set_debug_logging(true, &cats)),
            Inner::V3 { instance, .. } => status3(instance.set_debug_logging(true, &cats)),
        };
        // the master goes on without status messages where the FMU refuses them
        self.collect(status);
        if status > WARNING {
            self.messages.clear();
        }
    }

    /// Starts a run: clears the messages and resets the FMU if a run was made on it before.
    pub fn begin(&mut self) -> Result<(), Failure> {
        self.messages.clear();
        log_capture::take();
        if self.used {
            let f = self.function("Reset");
            let status = match &mut self.inner {
                Inner::V2 { instance, .. } => status2(instance.reset()),
                Inner::V3 { instance, .. } => status3(instance.reset()),
            };
            self.check(&f, status)?;
            self.enable_status_logging();
        }
        self.used = true;
        Ok(())
    }

    /// fmi2SetupExperiment; FMI 3.0 keeps the experiment for fmi3EnterInitializationMode.
    pub fn setup_experiment(
        &mut self,
        start: f64,
        stop: f64,
        tolerance: Option<f64>,
    ) -> Result<(), Failure> {
        self.experiment = (start, stop, tolerance);
        if let Inner::V2 { instance, .. } = &mut self.inner {
            let s = status2(instance.setup_experiment(tolerance, start, Some(stop)));
            self.check("fmi2SetupExperiment", s)?;
        }
        Ok(())
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), Failure> {
        let (start, stop, tolerance) = self.experiment;
        let (f, s) = match &mut self.inner {
            Inner::V2 { instance, .. } => (
                "fmi2EnterInitializationMode",
                status2(instance.enter_initialization_mode()),
            ),
            Inner::V3 { instance, .. } => (
                "fmi3EnterInitializationMode",
                status3(instance.enter_initialization_mode(tolerance, start, Some(stop))),
            ),
        };
        self.check(f, s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), Failure> {
        let f = self.function("ExitInitializationMode");
        let s = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.exit_initialization_mode()),
            Inner::V3 { instance, .. } => status3(instance.exit_initialization_mode()),
        };
        self.check(&f, s)
    }

    /// fmi2Terminate / fmi3Terminate; its status is the caller's to judge.
    pub fn terminate(&mut self) -> i32 {
        let s = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.terminate()),
            Inner::V3 { instance, .. } => status3(instance.terminate()),
        };
        self.collect(s)
    }

    /// Sets one variable by value reference, in its type.
    pub fn set_value(&mut self, vr: u32, value: &Value) -> Result<(), Failure> {
        let (f, s) = match (&mut self.inner, value) {
            (Inner::V2 { instance, .. }, Value::Float64(x)) => {
                ("fmi2SetReal", status2(instance.set_real(&[vr], &[*x])))
            }
            (Inner::V2 { instance, .. }, Value::Int32(x)) => (
                "fmi2SetInteger",
                status2(instance.set_integer(&[vr], &[*x])),
            ),
            (Inner::V2 { instance, .. }, Value::Boolean(x)) => (
                "fmi2SetBoolean",
                status2(instance.set_boolean(&[vr], &[i32::from(*x)])),
            ),
            (Inner::V2 { instance, .. }, Value::String(x)) => (
                "fmi2SetString",
                string_status(x, |c| {
                    status2(instance.set_string(&[vr], &[c]).map(|()| Fmi2Res::OK))
                }),
            ),
            (Inner::V3 { instance, .. }, Value::Float64(x)) => (
                "fmi3SetFloat64",
                status3(instance.set_float64(&[vr], &[*x])),
            ),
            (Inner::V3 { instance, .. }, Value::Int32(x)) => {
                ("fmi3SetInt32", status3(instance.set_int32(&[vr], &[*x])))
            }
            (Inner::V3 { instance, .. }, Value::Int64(x)) => {
                ("fmi3SetInt64", status3(instance.set_int64(&[vr], &[*x])))
            }
            (Inner::V3 { instance, .. }, Value::Boolean(x)) => (
                "fmi3SetBoolean",
                status3(instance.set_boolean(&[vr], &[*x])),
            ),
            (Inner::V3 { instance, .. }, Value::String(x)) => (
                "fmi3SetString",
                string_status(x, |c| {
                    status3(instance.set_string(&[vr], &[c]).map(|()| Fmi3Res::OK))
                }),
            ),
            (Inner::V2 { .. }, Value::Int64(_)) => ("fmi2SetInteger", ERROR),
        };
        self.check(f, s)
    }

    /// Reads one variable back (as f64 for the reals, i64 for integers, 0/1 for booleans).
    pub fn get_value(&mut self, vr: u32, kind: Kind) -> Result<Value, Failure> {
        let mut f = [0.0f64];
        let mut i = [0i32];
        let mut l = [0i64];
        let mut b = [false];
        let (function, s, value) = match (&mut self.inner, kind) {
            (Inner::V2 { instance, .. }, Kind::Float64) => {
                let s = status2(instance.get_real(&[vr], &mut f));
                ("fmi2GetReal", s, Value::Float64(f[0]))
            }
            (Inner::V2 { instance, .. }, Kind::Int32 | Kind::Int64) => {
                let s = status2(instance.get_integer(&[vr], &mut i));
                ("fmi2GetInteger", s, Value::Int32(i[0]))
            }
            (Inner::V2 { instance, .. }, Kind::Boolean) => {
                let s = status2(instance.get_boolean(&[vr], &mut i));
                ("fmi2GetBoolean", s, Value::Boolean(i[0] != 0))
            }
            (Inner::V3 { instance, .. }, Kind::Float64) => {
                let s = status3(instance.get_float64(&[vr], &mut f));
                ("fmi3GetFloat64", s, Value::Float64(f[0]))
            }
            (Inner::V3 { instance, .. }, Kind::Int32) => {
                let s = status3(instance.get_int32(&[vr], &mut i));
                ("fmi3GetInt32", s, Value::Int32(i[0]))
            }
            (Inner::V3 { instance, .. }, Kind::Int64) => {
                let s = status3(instance.get_int64(&[vr], &mut l));
                ("fmi3GetInt64", s, Value::Int64(l[0]))
            }
            (Inner::V3 { instance, .. }, Kind::Boolean) => {
                let s = status3(instance.get_boolean(&[vr], &mut b));
                ("fmi3GetBoolean", s, Value::Boolean(b[0]))
            }
        };
        self.check(function, s)?;
        Ok(value)
    }

    /// fmi2DoStep / fmi3DoStep from `t` over `h`, no FMU state restored before `t`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> i32 {
        let s = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.do_step(t, h, true)),
            Inner::V3 {
                instance,
                last_successful,
                ..
            } => {
                let (mut event, mut terminate, mut early) = (false, false, false);
                status3(instance.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    last_successful,
                ))
            }
        };
        self.collect(s)
    }

    /// fmi2GetReal / fmi3GetFloat64 of `vrs` into `out`.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> i32 {
        let s = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.get_real(vrs, out)),
            Inner::V3 { instance, .. } => status3(instance.get_float64(vrs, out)),
        };
        self.collect(s)
    }

    /// fmi2SetReal / fmi3SetFloat64 of `values` on `vrs`.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> i32 {
        let s = match &mut self.inner {
            Inner::V2 { instance, .. } => status2(instance.set_real(vrs, values)),
            Inner::V3 { instance, .. } => status3(instance.set_float64(vrs, values)),
        };
        self.collect(s)
    }

    /// The end of the last successful step after a Discard: fmi2GetRealStatus's
    /// fmi2LastSuccessfulTime, or fmi3DoStep's lastSuccessfulTime; None where unknown.
    pub fn last_successful_time(&mut self) -> Option<f64> {
        let t = match &mut self.inner {
            Inner::V2 { instance, .. } => {
                let t = instance.last_successful_time().ok();
                self.collect(OK);
                t
            }
            Inner::V3 {
                last_successful, ..
            } => Some(*last_successful),
        };
        t.filter(|t| !t.is_nan())
    }
}

/// A string's call, or Error for a string with a NUL byte (no C string can carry it).
fn string_status(s: &str, call: impl FnOnce(CString) -> i32) -> i32 {
    CString::new(s).map_or(ERROR, call)
}
