//! A small test model (a damped oscillator), a model without capabilities, and what the tests
//! take from the host (`fmu_host`): instances of them through the layer's generic C functions,
//! with a capturing logger.
#![allow(dead_code)]

use fmu::c::*;
use fmu::{
    Capabilities, Causality, DefaultExperiment, EnumType, Kind, Model, ModelError, ModelInfo,
    ModelResult, Step, Values, Variability, Variable,
};
use serde::{Deserialize, Serialize};
use std::cell::Cell;
use std::ffi::CString;
use std::ptr::null_mut;

/// A variable of any kind, for what the constructors of `Variable` do not cover.
const fn var(kind: Kind, causality: Causality, variability: Variability) -> Variable {
    Variable {
        kind,
        causality,
        variability,
        initial: None,
        ..Variable::real_output()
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

/// A test model's description: by "tests", from 0 to `stop_time` in steps of 0.1.
pub const fn test_model(
    model_identifier: &'static str,
    description: &'static str,
    stop_time: f64,
) -> ModelInfo {
    let experiment = DefaultExperiment::new(0.0, stop_time, 0.1);
    ModelInfo {
        author: "tests",
        version: "1",
        license: "MIT",
        ..ModelInfo::new(model_identifier, description, experiment)
    }
}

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
        types: &[METHOD],
        capabilities: Capabilities {
            can_interpolate_inputs: true,
            max_output_derivative_order: 2,
            provides_directional_derivative: true,
            ..Capabilities::NONE
        },
        ..test_model("Osc", "Damped oscillator", 10.0)
    };

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn new() -> Self {
        assert!(!PANIC_IN_NEW.with(Cell::get), "Osc::new asked to panic");
        Self { steps: 0 }
    }

    fn initialize(&mut self, values: &mut Values, _t0: f64) -> ModelResult {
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

    fn validate(&self, values: &Values) -> ModelResult {
        let d = values.real(vr::d);
        if d < 0.0 {
            return Err(ModelError::Error(format!("d = {d}: expected d >= 0")));
        }
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, step: &Step) -> ModelResult {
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

    fn output_derivative(&self, values: &Values, vr_: u32, order: u32) -> ModelResult<f64> {
        match (vr_, order) {
            (vr::x, 1) => Ok(values.real(vr::v)),
            (vr::x, 2) | (vr::v, 1) => Ok(values.real(vr::a)),
            _ => Err(ModelError::Error(format!(
                "no derivative of order {order} for value reference {vr_}"
            ))),
        }
    }

    fn partial_derivative(&self, values: &Values, unknown: u32, known: u32) -> ModelResult<f64> {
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

/// `impl Model for $model` of a model that only declares `$info` and `$variables` (its
/// initialization and step do nothing), for what the layer derives from a declaration.
macro_rules! declaration_only {
    ($model:ident, $info:expr, $variables:expr) => {
        impl fmu::Model for $model {
            const INFO: fmu::ModelInfo = $info;
            fn variables() -> &'static [fmu::Variable] {
                $variables
            }
            fn new() -> Self {
                Self
            }
            fn initialize(&mut self, _: &mut fmu::Values, _: f64) -> fmu::ModelResult {
                Ok(())
            }
            fn do_step(&mut self, _: &mut fmu::Values, _: &fmu::Step) -> fmu::ModelResult {
                Ok(())
            }
        }
    };
}

/// A model without optional capabilities (and equations no test reads).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Bare;

declaration_only!(
    Bare,
    test_model("Bare", "No capabilities", 1.0),
    &bare_vr::VARIABLES
);

// ---- the host ------------------------------------------------------------------------------

#[allow(unused_imports)]
pub use fmu_host::{FmuStates, Functions, Instance, Sink};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

// The FMI 2.0 states both interfaces have (FMI 2.0.5 sections 3.2.3 and 4.2.4), as the
// messages name them: written out from the standard, independently of the layer's table.
pub const INSTANTIATED: &str = "instantiated";
pub const INIT: &str = "initializationMode";
pub const TERMINATED: &str = "terminated";
pub const ERROR_STATE: &str = "error";

/// An FMI 2.0 interface's states but fatal, in order: `own` are the two between
/// initialization and termination.
pub const fn fmi2_states(own: [&'static str; 2]) -> [&'static str; 6] {
    [INSTANTIATED, INIT, own[0], own[1], TERMINATED, ERROR_STATE]
}

pub fn guid<M: Model>() -> CString {
    CString::new(fmu::xml::guid::<M>()).expect("GUID without NUL")
}

/// Callbacks with the host's logger into `sink`, for calls of `fmi2Instantiate` by hand.
pub fn callbacks(sink: &Sink) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        logger: fmu_host::LOGGER,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: sink.env(),
    }
}

/// An in-process instance of `M` with a recording logger, debug logging `on` or off.
pub fn with_logging<M: Model>(name: &str, on: bool) -> Instance<'static> {
    Instance::with_sink::<M>(name, Some(Sink::recording()), on)
}

/// Whether `messages` has one containing `needle`.
pub fn has(messages: &[String], needle: &str) -> bool {
    messages.iter().any(|m| m.contains(needle))
}

/// `status` is `fmi2Error` and `instance` logged a message containing `message`.
#[track_caller]
pub fn refused(instance: &Instance, status: fmi2Status, message: &str) {
    assert_eq!(status, fmi2Status_fmi2Error, "{message}");
    assert!(
        has(&instance.messages(), message),
        "{:?}",
        instance.messages()
    );
}

/// FMU states as raw pointers, for the misuse tests of the layer: states that no instance
/// keeps, handed to any instance (the host's safe calls take only an instance's own states).
pub trait RawStates {
    fn get_raw_state(&self) -> fmi2FMUstate;
    /// # Safety
    /// `s` is NULL or a state this FMU gave out and did not free (of this instance or another
    /// one, of this model or another: which the FMU must tell apart).
    unsafe fn set_raw_state(&self, s: fmi2FMUstate) -> fmi2Status;
    /// # Safety
    /// As for [`RawStates::set_raw_state`].
    unsafe fn free_raw_state(&self, s: fmi2FMUstate);
    /// # Safety
    /// As for [`RawStates::set_raw_state`].
    unsafe fn serialize_raw(&self, s: fmi2FMUstate) -> Vec<u8>;
    fn deserialize_raw(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate);
}

impl RawStates for Instance<'_> {
    /// A new FMU state that this instance does not keep: the caller frees it (or
    /// `fmi2FreeInstance` does), and may hand it to any instance.
    ///
    /// # Panics
    /// Unless the call is OK and gives a state.
    fn get_raw_state(&self) -> fmi2FMUstate {
        let mut p = null_mut();
        // SAFETY: a valid out-pointer to NULL.
        let status = unsafe { (self.functions().fmi2GetFMUstate)(self.component(), &mut p) };
        assert_eq!(status, OK, "fmi2GetFMUstate: {}", self.last_error());
        assert!(!p.is_null(), "fmi2GetFMUstate: OK without a state");
        p
    }

    /// `fmi2SetFMUstate(s)`.
    ///
    /// # Safety
    /// `s` is NULL or a state this FMU gave out and did not free (of this instance or another
    /// one, of this model or another: which the FMU must tell apart).
    unsafe fn set_raw_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: the caller's promise.
        unsafe { (self.functions().fmi2SetFMUstate)(self.component(), s) }
    }

    /// Frees `s`.
    ///
    /// # Safety
    /// As for [`Self::set_raw_state`].
    ///
    /// # Panics
    /// Unless the call is OK and clears the pointer.
    unsafe fn free_raw_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: the caller's promise.
        let status = unsafe { (self.functions().fmi2FreeFMUstate)(self.component(), &mut s) };
        assert_eq!(status, OK, "fmi2FreeFMUstate: {}", self.last_error());
        assert!(s.is_null(), "fmi2FreeFMUstate left the pointer set");
    }

    /// The serialized form of `s`.
    ///
    /// # Safety
    /// As for [`Self::set_raw_state`].
    ///
    /// # Panics
    /// Unless both calls are OK.
    unsafe fn serialize_raw(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: the caller's promise; a valid out-pointer.
        let status = unsafe {
            (self.functions().fmi2SerializedFMUstateSize)(self.component(), s, &mut size)
        };
        assert_eq!(
            status,
            OK,
            "fmi2SerializedFMUstateSize: {}",
            self.last_error()
        );
        let mut bytes = vec![0_u8; size];
        // SAFETY: the caller's promise; `size` writable bytes.
        let status = unsafe {
            (self.functions().fmi2SerializeFMUstate)(
                self.component(),
                s,
                bytes.as_mut_ptr().cast(),
                size,
            )
        };
        assert_eq!(status, OK, "fmi2SerializeFMUstate: {}", self.last_error());
        bytes
    }

    /// Deserializes into a new state that this instance does not keep: the status and the
    /// state (NULL on failure).
    fn deserialize_raw(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut p = null_mut();
        // SAFETY: `bytes.len()` readable bytes, a valid out-pointer to NULL.
        let status = unsafe {
            (self.functions().fmi2DeSerializeFMUstate)(
                self.component(),
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut p,
            )
        };
        (status, p)
    }
}
