//! What a model supplies to the layer: its description, its variables and its equations.
//!
//! The layer owns every value a master can get or set ([`Values`], indexed by value reference)
//! and the FMI state machine; a model only computes. It never sees a pointer.

use crate::var::{EnumType, Kind, Variable};
use serde::{de::DeserializeOwned, Deserialize, Serialize};

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

impl DefaultExperiment {
    /// From `start_time` to `stop_time` in communication steps of `step_size`, without a
    /// tolerance.
    #[must_use]
    pub const fn new(start_time: f64, stop_time: f64, step_size: f64) -> Self {
        Self { start_time, stop_time, step_size, tolerance: None }
    }
}

/// Co-simulation capabilities that differ between models. The others are the same for every
/// model of this layer (variable step size, FMU state get/set and serialization, no memory
/// management functions needed, not limited to one instance per process).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    /// `canInterpolateInputs`: the model uses the derivatives of `fmi2SetRealInputDerivatives`.
    pub can_interpolate_inputs: bool,
    /// `maxOutputDerivativeOrder`: orders `fmi2GetRealOutputDerivatives` answers.
    pub max_output_derivative_order: u32,
    /// `providesDirectionalDerivative`.
    pub provides_directional_derivative: bool,
    /// The FMU offers Model Exchange beside Co-Simulation, in every FMI version (`<ModelExchange>`
    /// in the model descriptions; FMI 2.0's `fmi2Instantiate` with `fmi2ModelExchange`, FMI
    /// 3.0's `fmi3InstantiateModelExchange`): the model implements [`Model::evaluate`] and
    /// declares its continuous states by `der_*` variables with `derivative_of`.
    pub model_exchange: bool,
}

impl Capabilities {
    /// None of the optional capabilities; a model names those it has over these:
    /// `Capabilities { model_exchange: true, ..Capabilities::NONE }`.
    pub const NONE: Self = Self {
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: false,
        model_exchange: false,
    };
}

/// The model-level attributes of `modelDescription.xml`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelName` and `modelIdentifier` (the shared library's file name).
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub license: &'static str,
    pub default_experiment: DefaultExperiment,
    pub types: &'static [EnumType],
    pub capabilities: Capabilities,
}

/// A declaration names what its model has over [`ModelInfo::new`]'s defaults:
/// `ModelInfo { author: "..", ..ModelInfo::new(..) }`.
impl ModelInfo {
    /// A model with no author, version, license or enumeration types (absent from the model
    /// description) and none of the optional capabilities.
    #[must_use]
    pub const fn new(
        model_identifier: &'static str, description: &'static str,
        default_experiment: DefaultExperiment,
    ) -> Self {
        Self {
            model_identifier,
            description,
            author: "",
            version: "",
            license: "",
            default_experiment,
            types: &[],
            capabilities: Capabilities::NONE,
        }
    }
}

/// Every value a master can get or set, indexed by value reference. Reals and integer-like
/// values (Integer, Enumeration, Boolean as 0/1) have one slot per variable each, so a value
/// reference indexes both without a lookup table.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Values {
    reals: Vec<f64>,
    integers: Vec<i32>,
}

impl Values {
    /// The start values of `variables`; variables without a start are 0.
    #[must_use]
    pub fn from_start(variables: &[Variable]) -> Self {
        let reals = variables.iter().map(|v| v.real_start().unwrap_or(0.0)).collect();
        let integers = variables.iter().map(|v| match v.kind {
            Kind::Integer { start } | Kind::Enumeration { start, .. } => start.unwrap_or(0),
            Kind::Boolean { start } => start.unwrap_or(false).into(),
            Kind::Real { .. } => 0,
        });
        Self { reals, integers: integers.collect() }
    }

    /// The real value of `vr`. Panics on a value reference the model did not declare: model
    /// code only uses its own `vr::` constants, the layer checks the host's.
    #[must_use]
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }

    #[inline]
    pub fn set_real(&mut self, vr: u32, value: f64) {
        self.reals[vr as usize] = value;
    }

    /// The integer or enumeration value of `vr`.
    #[must_use]
    #[inline]
    pub fn integer(&self, vr: u32) -> i32 {
        self.integers[vr as usize]
    }

    #[must_use]
    #[inline]
    pub fn boolean(&self, vr: u32) -> bool {
        self.integer(vr) != 0
    }

    #[inline]
    pub fn set_integer(&mut self, vr: u32, value: i32) {
        self.integers[vr as usize] = value;
    }

    #[inline]
    pub fn set_boolean(&mut self, vr: u32, value: bool) {
        self.set_integer(vr, value.into());
    }

    /// The real values, indexed by value reference (the cheap accept tests, which must not
    /// panic).
    #[inline]
    pub(crate) fn reals(&self) -> &[f64] {
        &self.reals
    }

    #[inline]
    pub(crate) fn reals_mut(&mut self) -> &mut [f64] {
        &mut self.reals
    }

    /// Whether these values are for `n` variables (the layer checks a deserialized FMU state
    /// against the declaration with it).
    pub(crate) fn fit(&self, n: usize) -> bool {
        self.reals.len() == n && self.integers.len() == n
    }
}

/// Input derivatives a master gave with `fmi2SetRealInputDerivatives` for the coming step
/// (orders 1 and 2; zero where none was given).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct InputDerivatives {
    /// The first and the second derivative of each input (in an FMU state as two vectors).
    orders: [Vec<f64>; 2],
    /// Some derivative was set since the last [`clear`](Self::clear): most masters never
    /// give any, and then a step need not touch the vectors.
    given: bool,
}

impl InputDerivatives {
    /// The highest order stored.
    pub const MAX_ORDER: u32 = 2;

    #[must_use]
    pub fn new(len: usize) -> Self {
        Self { orders: [vec![0.0; len], vec![0.0; len]], given: false }
    }

    /// Whether any derivative was given for the coming step.
    #[must_use]
    #[inline]
    pub fn given(&self) -> bool {
        self.given
    }

    /// Stores the `order`-th derivative (1 or 2) of input `vr`. The layer checks both.
    pub fn set(&mut self, vr: u32, order: u32, value: f64) {
        self.given = true;
        self.orders[order as usize - 1][vr as usize] = value;
    }

    /// Whether these derivatives are for `n` variables (see [`Values::fit`]).
    pub(crate) fn fit(&self, n: usize) -> bool {
        self.orders.iter().all(|o| o.len() == n)
    }

    /// Forgets every derivative: they hold for one step only.
    #[inline]
    pub fn clear(&mut self) {
        if self.given {
            self.orders.iter_mut().for_each(|o| o.fill(0.0));
            self.given = false;
        }
    }

    /// Input `vr` at `dt` after the communication point, extrapolated by its Taylor polynomial:
    /// `u + u' dt + u'' dt^2 / 2`.
    #[must_use]
    #[inline]
    pub fn extrapolate(&self, values: &Values, vr: u32, dt: f64) -> f64 {
        let ([first, second], i) = (&self.orders, vr as usize);
        values.real(vr) + dt * (first[i] + 0.5 * dt * second[i])
    }
}

/// One `fmi2DoStep`: from `time` to `time + step_size`.
#[derive(Clone, Copy, Debug)]
pub struct Step<'a> {
    pub time: f64,
    pub step_size: f64,
    pub input_derivatives: &'a InputDerivatives,
}

/// What a model call returns.
pub type ModelResult<T = ()> = Result<T, ModelError>;

/// Why a model call did not succeed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// `fmi2Discard`: the step could not be completed and the model cannot go on past
    /// `last_successful_time`, where it is left; `fmi2GetBooleanStatus(fmi2Terminated)` then
    /// answers true. The master may still restore an FMU state or reset.
    Discard { message: String, last_successful_time: f64 },
    /// `fmi2Error`: invalid parameters or inputs, or a failed computation.
    Error(String),
}

/// A model: its declaration and its equations, in plain safe Rust.
///
/// The layer calls these in the order the FMI state machine allows, with values it has
/// already checked against the declaration (known value reference, allowed causality,
/// variability and state, finite reals).
pub trait Model: Clone + Send + Serialize + DeserializeOwned + 'static {
    const INFO: ModelInfo;

    /// Every variable, in value-reference order (the `VARIABLES` of
    /// [`variables!`](crate::variables)).
    /// Must not panic: the cheap accept tests call it outside `catch_unwind`.
    fn variables() -> &'static [Variable];

    /// A fresh model, as after `fmi2Instantiate` or `fmi2Reset`.
    fn new() -> Self;

    /// `fmi2SetupExperiment`'s tolerance (`None` unless `toleranceDefined`), for a model with
    /// an internal integrator (FMI 2.0.5 section 4.2.1: the relative tolerance of the FMU's
    /// integrator). Called before Initialization Mode.
    fn setup_experiment(&mut self, _tolerance: Option<f64>) {}

    /// Computes the calculated parameters and every initial unknown from the knowns in
    /// `values` (start values, parameters and inputs as set so far), at start time `t0`.
    /// Called in Initialization Mode before a get that follows a set, and on leaving it.
    fn initialize(&mut self, values: &mut Values, t0: f64) -> ModelResult;

    /// Checks the parameters; called on `fmi2ExitInitializationMode` (after
    /// [`initialize`](Model::initialize)) and before the next step after a tunable parameter
    /// changed. The message names the parameter and its allowed range.
    fn validate(&self, _values: &Values) -> ModelResult {
        Ok(())
    }

    /// Advances from `step.time` to `step.time + step.step_size`, reading inputs and writing
    /// outputs in `values`.
    fn do_step(&mut self, values: &mut Values, step: &Step) -> ModelResult;

    /// The `order`-th time derivative of output `vr` at the current communication point
    /// (1 <= order <= `max_output_derivative_order`, `vr` an output: the layer checks both).
    fn output_derivative(&self, _values: &Values, _vr: u32, _order: u32) -> ModelResult<f64> {
        Err(ModelError::Error("output derivatives are not provided by this model".into()))
    }

    /// Model Exchange (FMI 2.0.5 and FMI 3.0.2 chapter 3): from the continuous states, inputs
    /// and parameters in `values` at time `t`, computes the state derivatives (the variables
    /// with `derivative_of`) and the outputs into `values`. Called only when
    /// `capabilities.model_exchange` is true, in Event Mode and Continuous-Time Mode, before a
    /// read that follows a change of time, states or inputs.
    fn evaluate(&mut self, _values: &mut Values, _t: f64) -> ModelResult {
        Err(ModelError::Error("Model Exchange is not provided by this model".into()))
    }

    /// The partial derivative of `unknown` with respect to `known` at the current point
    /// (both declared value references, checked by the layer).
    fn partial_derivative(&self, _values: &Values, _unknown: u32, _known: u32) -> ModelResult<f64> {
        Err(ModelError::Error("directional derivatives are not provided by this model".into()))
    }
}
