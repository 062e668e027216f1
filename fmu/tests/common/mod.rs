//! A small test model (a damped oscillator) and a harness that calls the layer's generic C
//! functions the way a host would, with a capturing logger.
#![allow(dead_code)]

use fmu::c::*;
use fmu::fmi2 as ffi;
use fmu::state::State;
use fmu::{
    Capabilities, Causality, DefaultExperiment, Dependencies, EnumType, Kind, Model, ModelError,
    ModelInfo, Step, Values, Variability, Variable,
};
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::ffi::{CStr, CString};
use std::os::raw::{c_char, c_uint, c_void};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// A variable of any kind, for what the constructors of `Variable` do not cover.
const fn var(kind: Kind, causality: Causality, variability: Variability) -> Variable {
    Variable {
        name: "",
        description: "",
        causality,
        variability,
        initial: None,
        kind,
        unit: None,
        min: None,
        max: None,
        output_dependencies: Dependencies::All,
        initial_dependencies: Dependencies::All,
        derivative_of: None,
    }
}

fmu::variables! {
    /// The oscillator's value references.
    pub mod vr {
        u = Variable::real_input(0.0).unit("N").describe("Force"),
        x = Variable::real_output().unit("m").describe("Position"),
        v = Variable::real_output().unit("m/s").describe("Velocity"),
        a = Variable::real_output().describe("Acceleration"),
        x0 = Variable::real_parameter(1.0).describe("Initial position"),
        v0 = Variable::real_parameter(0.0).describe("Initial velocity"),
        m = Variable::real_parameter(1.0).min(1e-6).describe("Mass"),
        k = Variable::real_parameter(4.0).tunable().min(0.0).describe("Stiffness"),
        d = Variable::real_parameter(0.1).tunable().describe("Damping (validated: >= 0)"),
        limit = Variable::real_parameter(1e3).tunable().describe("Discard a step when |x| passes it"),
        omega = Variable::real_calculated_parameter().describe("sqrt(k/m)"),
        method = Variable::enum_parameter("Method", 1).describe("Integrator"),
        substeps = Variable::integer_parameter(10).min(1.0).max(1000.0),
        hold = var(Kind::Boolean { start: Some(false) }, Causality::Input, Variability::Discrete)
            .describe("Ignore input derivatives"),
        g = var(Kind::Real { start: Some(9.81) }, Causality::Local, Variability::Constant)
            .initial(fmu::Initial::Exact),
        guess = var(Kind::Real { start: Some(0.5) }, Causality::Local, Variability::Continuous)
            .initial(fmu::Initial::Approx),
    }
}

pub const METHOD: EnumType = EnumType {
    name: "Method",
    description: "Integration method",
    items: &[
        ("euler", 1, "Symplectic Euler"),
        ("midpoint", 2, "Explicit midpoint"),
    ],
};

thread_local! {
    /// Makes `Osc::new` panic on this thread (to drive an instance into the fatal state).
    pub static PANIC_IN_NEW: Cell<bool> = const { Cell::new(false) };
}

/// Input value that makes `do_step` panic.
pub const PANIC_INPUT: f64 = 12345.0;

#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Osc {
    pub steps: u64,
}

impl Osc {
    fn acceleration(values: &Values, u: f64, x: f64, v: f64) -> f64 {
        (u - values.real(vr::d) * v - values.real(vr::k) * x) / values.real(vr::m)
    }
}

impl Model for Osc {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Osc",
        description: "Damped oscillator",
        author: "tests",
        version: "1",
        license: "MIT",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 0.1,
            tolerance: None,
        },
        types: &[METHOD],
        capabilities: Capabilities {
            can_interpolate_inputs: true,
            max_output_derivative_order: 2,
            provides_directional_derivative: true,
        },
    };

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn new() -> Self {
        assert!(!PANIC_IN_NEW.with(Cell::get), "Osc::new asked to panic");
        Self { steps: 0 }
    }

    fn initialize(&mut self, values: &mut Values, _t0: f64) -> Result<(), ModelError> {
        let (k, m) = (values.real(vr::k), values.real(vr::m));
        values.set_real(vr::omega, (k / m).sqrt());
        values.set_real(vr::x, values.real(vr::x0));
        values.set_real(vr::v, values.real(vr::v0));
        let a = Self::acceleration(
            values,
            values.real(vr::u),
            values.real(vr::x),
            values.real(vr::v),
        );
        values.set_real(vr::a, a);
        Ok(())
    }

    fn validate(&self, values: &Values) -> Result<(), ModelError> {
        let d = values.real(vr::d);
        if d < 0.0 {
            return Err(ModelError::Error(format!("d = {d}: expected d >= 0")));
        }
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, step: &Step) -> Result<(), ModelError> {
        if values.real(vr::u) == PANIC_INPUT {
            panic!("do_step asked to panic");
        }
        let n = values.integer(vr::substeps).max(1);
        let dt = step.step_size / f64::from(n);
        let (mut x, mut v) = (values.real(vr::x), values.real(vr::v));
        let hold = values.boolean(vr::hold);
        let input = |s: f64| {
            if hold {
                values.real(vr::u)
            } else {
                step.input_derivatives.extrapolate(values, vr::u, s)
            }
        };
        for i in 0..n {
            let s = f64::from(i) * dt;
            if values.integer(vr::method) == 1 {
                v += dt * Self::acceleration(values, input(s), x, v);
                x += dt * v;
            } else {
                let a1 = Self::acceleration(values, input(s), x, v);
                let (xm, vm) = (x + 0.5 * dt * v, v + 0.5 * dt * a1);
                let a2 = Self::acceleration(values, input(s + 0.5 * dt), xm, vm);
                x += dt * vm;
                v += dt * a2;
            }
        }
        if x.abs() > values.real(vr::limit) {
            return Err(ModelError::Discard {
                message: format!("|x| = {} passed the limit", x.abs()),
                last_successful_time: step.time,
            });
        }
        let u_end = input(step.step_size);
        values.set_real(vr::x, x);
        values.set_real(vr::v, v);
        values.set_real(vr::a, Self::acceleration(values, u_end, x, v));
        self.steps += 1;
        Ok(())
    }

    fn output_derivative(&self, values: &Values, vr_: u32, order: u32) -> Result<f64, ModelError> {
        match (vr_, order) {
            (vr::x, 1) => Ok(values.real(vr::v)),
            (vr::x, 2) | (vr::v, 1) => Ok(values.real(vr::a)),
            _ => Err(ModelError::Error(format!(
                "no derivative of order {order} for value reference {vr_}"
            ))),
        }
    }

    fn partial_derivative(
        &self,
        values: &Values,
        unknown: u32,
        known: u32,
    ) -> Result<f64, ModelError> {
        match (unknown, known) {
            (vr::a, vr::u) => Ok(1.0 / values.real(vr::m)),
            (vr::a, vr::k) => Ok(-values.real(vr::x) / values.real(vr::m)),
            (vr::x | vr::v, vr::u) => Ok(0.0),
            _ => Err(ModelError::Error(format!(
                "no partial derivative of {unknown} by {known}"
            ))),
        }
    }
}

fmu::variables! {
    pub mod bare_vr {
        y = Variable::real_output(),
        s = var(Kind::Real { start: Some(0.0) }, Causality::Input, Variability::Continuous),
    }
}

/// A model without optional capabilities.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bare;

impl Model for Bare {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "Bare",
        description: "No capabilities",
        author: "tests",
        version: "1",
        license: "MIT",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 1.0,
            step_size: 0.1,
            tolerance: None,
        },
        types: &[],
        capabilities: Capabilities {
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            provides_directional_derivative: false,
        },
    };
    fn variables() -> &'static [Variable] {
        &bare_vr::VARIABLES
    }
    fn new() -> Self {
        Self
    }
    fn initialize(&mut self, values: &mut Values, _t0: f64) -> Result<(), ModelError> {
        values.set_real(bare_vr::y, values.real(bare_vr::s));
        Ok(())
    }
    fn do_step(&mut self, values: &mut Values, _step: &Step) -> Result<(), ModelError> {
        values.set_real(bare_vr::y, values.real(bare_vr::s));
        Ok(())
    }
}

// ---- the capturing logger -------------------------------------------------------------------

extern "C" {
    /// `tests/support/logger.c`: formats like a host and calls [`fmu_test_record`].
    pub fn fmu_test_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
}

/// One logged message.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

/// The messages of one instance; its address is the instance's `componentEnvironment`.
#[derive(Default)]
pub struct Log {
    pub records: Mutex<Vec<Record>>,
}

fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".into()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the C logger with the formatted message.
#[no_mangle]
pub extern "C" fn fmu_test_record(
    env: *mut c_void,
    instance: *const c_char,
    status: c_uint,
    category: *const c_char,
    message: *const c_char,
) {
    if env.is_null() {
        return;
    }
    // SAFETY: every test passes a live `Log` as componentEnvironment.
    let log = unsafe { &*(env as *const Log) };
    let record = Record {
        instance: text(instance),
        status,
        category: text(category),
        message: text(message),
    };
    if let Ok(mut records) = log.records.lock() {
        records.push(record);
    }
}

// ---- the harness ----------------------------------------------------------------------------

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

pub fn guid<M: Model>() -> CString {
    CString::new(fmu::xml::guid::<M>()).expect("GUID without NUL")
}

/// Callbacks with the capturing logger and `log` as environment.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: Some(fmu_test_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// An instance of `M` and its log, freed on drop.
pub struct Fmu<M: Model> {
    pub c: fmi2Component,
    pub log: Box<Log>,
    _model: std::marker::PhantomData<M>,
}

// SAFETY: the instance is Send (the layer promises it; `instance_is_send` checks it) and the
// log is a Mutex.
unsafe impl<M: Model> Send for Fmu<M> {}

impl<M: Model> Fmu<M> {
    /// Instantiates with debug logging on.
    pub fn new(name: &str) -> Self {
        Self::with_logging(name, true)
    }

    pub fn with_logging(name: &str, logging_on: bool) -> Self {
        let log = Box::<Log>::default();
        let name = CString::new(name).expect("name");
        let guid = guid::<M>();
        let cb = callbacks(&log);
        let c = unsafe {
            ffi::fmi2Instantiate::<M>(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                null(),
                &cb,
                fmi2False,
                i32::from(logging_on),
            )
        };
        assert!(
            !c.is_null(),
            "instantiate failed: {:?}",
            log.records.lock().map(|r| r.clone())
        );
        Self {
            c,
            log,
            _model: std::marker::PhantomData,
        }
    }

    pub fn state(&self) -> State {
        unsafe { ffi::instance_state::<M>(self.c) }.expect("live instance")
    }

    pub fn records(&self) -> Vec<Record> {
        self.log
            .records
            .lock()
            .map(|r| r.clone())
            .unwrap_or_default()
    }

    pub fn messages(&self) -> Vec<String> {
        self.records().into_iter().map(|r| r.message).collect()
    }

    pub fn clear_log(&self) {
        if let Ok(mut r) = self.log.records.lock() {
            r.clear();
        }
    }

    /// The last message of status error or fatal.
    pub fn last_error(&self) -> String {
        self.records()
            .into_iter()
            .rev()
            .find(|r| r.status == ERROR || r.status == FATAL)
            .map(|r| r.message)
            .unwrap_or_default()
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        unsafe {
            ffi::fmi2SetupExperiment::<M>(
                self.c,
                fmi2False,
                0.0,
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        }
    }

    pub fn enter(&self) -> fmi2Status {
        unsafe { ffi::fmi2EnterInitializationMode::<M>(self.c) }
    }

    pub fn exit(&self) -> fmi2Status {
        unsafe { ffi::fmi2ExitInitializationMode::<M>(self.c) }
    }

    /// Setup (start 0, no stop), enter and exit Initialization Mode.
    pub fn init(&self) {
        assert_eq!(self.setup(0.0, None), OK, "{}", self.last_error());
        assert_eq!(self.enter(), OK, "{}", self.last_error());
        assert_eq!(self.exit(), OK, "{}", self.last_error());
        assert_eq!(self.state(), State::StepComplete);
    }

    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        unsafe { ffi::fmi2DoStep::<M>(self.c, t, h, fmi2True) }
    }

    pub fn terminate(&self) -> fmi2Status {
        unsafe { ffi::fmi2Terminate::<M>(self.c) }
    }

    pub fn reset(&self) -> fmi2Status {
        unsafe { ffi::fmi2Reset::<M>(self.c) }
    }

    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let s = unsafe { ffi::fmi2GetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }

    pub fn get_real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_reals(&[vr]);
        assert_eq!(s, OK, "{}", self.last_error());
        v[0]
    }

    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        unsafe { ffi::fmi2SetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    pub fn set_real(&self, vr: u32, value: f64) -> fmi2Status {
        self.set_reals(&[vr], &[value])
    }

    pub fn get_integer(&self, vr: u32) -> (fmi2Status, i32) {
        let mut out = [i32::MIN];
        let s = unsafe { ffi::fmi2GetInteger::<M>(self.c, &vr, 1, out.as_mut_ptr()) };
        (s, out[0])
    }

    pub fn set_integer(&self, vr: u32, value: i32) -> fmi2Status {
        unsafe { ffi::fmi2SetInteger::<M>(self.c, &vr, 1, &value) }
    }

    pub fn get_boolean(&self, vr: u32) -> (fmi2Status, fmi2Boolean) {
        let mut out = [-7];
        let s = unsafe { ffi::fmi2GetBoolean::<M>(self.c, &vr, 1, out.as_mut_ptr()) };
        (s, out[0])
    }

    pub fn set_boolean(&self, vr: u32, value: fmi2Boolean) -> fmi2Status {
        unsafe { ffi::fmi2SetBoolean::<M>(self.c, &vr, 1, &value) }
    }

    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| CString::new(*c).expect("category"))
            .collect();
        let pointers: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        unsafe {
            ffi::fmi2SetDebugLogging::<M>(
                self.c,
                i32::from(on),
                pointers.len(),
                if pointers.is_empty() {
                    null()
                } else {
                    pointers.as_ptr()
                },
            )
        }
    }

    /// A new FMU state (the caller frees it with [`free_state`](Self::free_state)).
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = null_mut();
        assert_eq!(
            unsafe { ffi::fmi2GetFMUstate::<M>(self.c, &mut s) },
            OK,
            "{}",
            self.last_error()
        );
        assert!(!s.is_null());
        s
    }

    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        unsafe { ffi::fmi2SetFMUstate::<M>(self.c, s) }
    }

    pub fn free_state(&self, mut s: fmi2FMUstate) {
        assert_eq!(
            unsafe { ffi::fmi2FreeFMUstate::<M>(self.c, &mut s) },
            OK,
            "{}",
            self.last_error()
        );
        assert!(s.is_null());
    }

    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(
            unsafe { ffi::fmi2SerializedFMUstateSize::<M>(self.c, s, &mut size) },
            OK,
            "{}",
            self.last_error()
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe { ffi::fmi2SerializeFMUstate::<M>(self.c, s, bytes.as_mut_ptr().cast(), size) },
            OK,
            "{}",
            self.last_error()
        );
        bytes
    }

    /// Deserializes into a new FMU state: the status and the state (NULL on failure).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = null_mut();
        let status = unsafe {
            ffi::fmi2DeSerializeFMUstate::<M>(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        };
        (status, s)
    }
}

impl<M: Model> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { ffi::fmi2FreeInstance::<M>(self.c) };
    }
}

/// Whether `messages` has one containing `needle`.
pub fn has(messages: &[String], needle: &str) -> bool {
    messages.iter().any(|m| m.contains(needle))
}
