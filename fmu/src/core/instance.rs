//! One FMU instance: the values, the model, time and the state machine, in safe Rust, and the
//! standard's semantics of each call on it. The C functions have already checked the pointers
//! and the call's state mask; the methods here check everything else (value references,
//! types, causality, numbers).

use super::api::{instance_tag, Api, Name};
use super::ptr::max_len;
use super::state::{settable_in, Interface, State};
use crate::description::{causality_name, type_name, variability_name};
use crate::logging::{Category, LogSettings, Logger};
use crate::model::{InputDerivatives, Model, ModelError, Step, Values};
use crate::status::{error, Fail, FmiResult, Res};
use crate::var::{Causality, Kind, Variability, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::CStr;
use std::marker::PhantomData;
use std::os::raw::c_char;

/// Everything an FMU state holds: all that a master can observe or that influences the
/// continuation of a run (FMI 2.0.5 section 2.1.8: "the complete internal state").
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub values: Values,
    pub model: M,
    pub state: State,
    /// The current communication point.
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
    /// `fmi2LastSuccessfulTime`: the end of the last completed step.
    pub last_successful_time: f64,
    /// Model Exchange: the times of the last and the second last `CompletedIntegratorStep`,
    /// and of the last `EnterEventMode`, which bound how far back `SetTime` may go.
    pub integrator_steps: [Option<f64>; 2],
    pub event_time: Option<f64>,
    pub input_derivatives: InputDerivatives,
    /// Knowns were set in Initialization Mode since the last [`Model::initialize`], or time,
    /// states or inputs in eventMode or continuousTimeMode since the last [`Model::evaluate`].
    pub dirty: bool,
    /// A tunable parameter was set since the last step: [`Model::validate`] before the next.
    pub needs_validate: bool,
}

impl<M: Model> Snapshot<M> {
    /// As after `fmi2Instantiate`: start values, a new model, default start time.
    #[must_use]
    pub fn fresh() -> Self {
        let variables = M::variables();
        let start = M::INFO.default_experiment.start_time;
        Self {
            values: Values::from_start(variables),
            model: M::new(),
            state: State::Instantiated,
            time: start,
            start_time: start,
            stop_time: None,
            tolerance: None,
            last_successful_time: start,
            integrator_steps: [None; 2],
            event_time: None,
            input_derivatives: InputDerivatives::new(variables.len()),
            // The calculated values follow from the start values only once computed.
            dirty: true,
            needs_validate: false,
        }
    }

    /// Whether the vectors of a deserialized snapshot fit the model's declaration.
    #[must_use]
    pub fn fits_declaration(&self) -> bool {
        let n = M::variables().len();
        self.values.len() == n && self.input_derivatives.len() == n
    }
}

/// An FMU instance of model `M`, made by version `V`. `repr(C)` keeps `tag` first, where the
/// guard reads it.
#[repr(C)]
pub struct Instance<M, V> {
    /// [`instance_tag`]`::<M, V>()`; 0 once freed.
    pub(crate) tag: u64,
    pub(crate) logger: Logger,
    /// `loggingOn` of `fmi2Instantiate`, restored by `fmi2Reset`.
    pub(crate) initial_logging_on: bool,
    /// The model's GUID, computed once (it goes into every serialized FMU state).
    pub(crate) guid: String,
    /// The interface it was instantiated for: fixed for its lifetime.
    pub(crate) interface: Interface,
    /// Model Exchange: the value references of the continuous states and their derivatives
    /// ([`continuous_states`]); empty for co-simulation.
    pub(crate) continuous: Box<[(u32, u32)]>,
    pub(crate) sim: Snapshot<M>,
    /// The ranges of the cheap accept test of [`Instance::set_real`] ([`real_input_bounds`]).
    pub(crate) real_input_bounds: Box<[f64]>,
    /// The addresses of the FMU states this instance handed out and that are not freed yet:
    /// `fmi2FreeInstance` frees them (FMI 2.0.5 section 2.1.5: it frees everything the FMU's
    /// functions allocated), so a host that forgets one, or an instance that went fatal (where
    /// `fmi2FreeFMUstate` is refused), leaks nothing.
    pub(crate) fmu_states: Vec<usize>,
    version: PhantomData<V>,
}

/// The value references of the continuous states of `M` and of their derivatives, in the
/// order of the derivatives' value references (section 2.2.8: `ModelStructure/Derivatives`).
#[must_use]
pub fn continuous_states<M: Model>() -> Vec<(u32, u32)> {
    let variables = M::variables();
    let vr = |i: usize| u32::try_from(i).unwrap_or(u32::MAX);
    variables
        .iter()
        .enumerate()
        .filter_map(|(d, v)| {
            let state = v.derivative_of?;
            let s = variables.iter().position(|x| x.name == state)?;
            Some((vr(s), vr(d)))
        })
        .collect()
}

/// What a `fmi2Get*`/`fmi2Set*` function accepts.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Access {
    Real,
    /// Integer and Enumeration (FMI 2.0.5 section 2.1.7: enumerations go through the Integer
    /// functions).
    Integer,
    Boolean,
    String,
}

impl Access {
    const fn accepts(self, kind: &Kind) -> bool {
        matches!(
            (self, kind),
            (Self::Real, Kind::Real { .. })
                | (Self::Integer, Kind::Integer { .. } | Kind::Enumeration { .. })
                | (Self::Boolean, Kind::Boolean { .. })
        )
    }

    const fn name(self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer or Enumeration",
            Self::Boolean => "Boolean",
            Self::String => "String",
        }
    }
}

/// The variable of value reference `vr`, or an error naming the number.
fn variable<M: Model>(vr: u32) -> FmiResult<&'static Variable> {
    let variables = M::variables();
    match variables.get(vr as usize) {
        Some(v) => Ok(v),
        None => error!(
            "unknown value reference {vr} (expected 0 to {})",
            variables.len().saturating_sub(1)
        ),
    }
}

/// Variable `vr`, a Real of `causality`, which `what` names ("an input").
fn real_of_causality<M: Model>(
    vr: u32, causality: Causality, what: &str,
) -> FmiResult<&'static Variable> {
    let v = typed::<M>(vr, Access::Real)?;
    if v.causality == causality {
        Ok(v)
    } else {
        error!("'{}' is not {what} (causality {})", v.name, causality_name(v.causality))
    }
}

/// The variable of `vr`, checked to be of a type `access` handles.
fn typed<M: Model>(vr: u32, access: Access) -> FmiResult<&'static Variable> {
    let v = variable::<M>(vr)?;
    if access.accepts(&v.kind) {
        Ok(v)
    } else {
        error!(
            "'{}' (value reference {vr}) is of type {}, expected {}",
            v.name,
            type_name(&v.kind),
            access.name()
        )
    }
}

/// `[min, max]` of a declaration, as a message fragment.
fn range_text(v: &Variable) -> String {
    let lo = v.min.map_or("-inf".to_string(), |x| x.to_string());
    let hi = v.max.map_or("inf".to_string(), |x| x.to_string());
    format!("[{lo}, {hi}]")
}

fn check_range(v: &Variable, x: f64) -> FmiResult<()> {
    if v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi) {
        return error!(
            "cannot set '{}': expected a value in {} but was {x}",
            v.name,
            range_text(v)
        );
    }
    Ok(())
}

/// A model failure outside `fmi2DoStep` is an error: FMI 2.0.5 section 2.1.3 allows
/// `fmi2Discard` in co-simulation only from `fmi2DoStep`, the setters and the status queries.
fn error_only(e: ModelError) -> Fail {
    match e {
        ModelError::Discard { message, .. } | ModelError::Error(message) => Fail::Error(message),
    }
}

/// The relative tolerance with which communication points are compared: masters that
/// compute `t += h` drift from `t0 + n h` by a few ulps per step.
const TIME_RELATIVE_TOLERANCE: f64 = 1e-9;

/// How far apart two times `a`, `b` may be and still be the same communication point of a
/// step of size `h`: relative to the times, never more than a hundredth of the step, never
/// less than a few ulps.
fn time_tolerance(a: f64, b: f64, h: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    (TIME_RELATIVE_TOLERANCE * scale).min(0.01 * h).max(4.0 * f64::EPSILON * scale)
}

/// Whether `fmi2DoStep(tc, h)` from communication point `time`, with stop time `stop`, can
/// step at once: a cheap test that accepts only steps [`step_check`] accepts (test
/// `fast_step_test_is_stricter`), so that only what it refuses needs the full checks.
///
/// `end > tc` and `end <= MAX` make a finite, positive step from a finite `tc` that advances
/// time (NaN fails both). The start may be a few ulps off the current point (`4 eps |tc|`, at
/// most `time_tolerance`'s least value; masters that compute `n h` are that far from the
/// FMU's `t + h`); the end may not pass the stop time at all.
#[inline]
pub(crate) fn steps_at_once(tc: f64, h: f64, time: f64, stop: Option<f64>) -> bool {
    let end = tc + h;
    end > tc
        && end <= f64::MAX
        && (tc - time).abs() <= 4.0 * f64::EPSILON * tc.abs()
        && stop.is_none_or(|stop| end <= stop)
}

/// Per value reference, the values `fmi2SetReal` may store without further checks in
/// stepComplete: `[lo, hi]` for a Real input (its `min`/`max`, within the finite numbers, so
/// that the one range test also refuses NaN and infinities), an empty range for every other
/// variable; all the `lo` first, then all the `hi`. Depends on the declaration only, so an
/// instance builds it once.
fn real_input_bounds<M: Model>() -> Box<[f64]> {
    let ranges: Vec<_> = M::variables().iter().map(real_input_range).collect();
    ranges.iter().map(|r| r.0).chain(ranges.iter().map(|r| r.1)).collect()
}

/// The `real_input_bounds` entries `(lo, hi)` of a variable.
fn real_input_range(v: &Variable) -> (f64, f64) {
    if v.causality == Causality::Input && matches!(v.kind, Kind::Real { .. }) {
        (v.min.unwrap_or(f64::MIN).max(f64::MIN), v.max.unwrap_or(f64::MAX).min(f64::MAX))
    } else {
        (f64::INFINITY, f64::NEG_INFINITY)
    }
}

/// The first check `fmi2DoStep(tc, h)` fails, if any.
pub(super) fn step_check(tc: f64, h: f64, time: f64, stop: Option<f64>) -> Option<Fail> {
    let fail = |m: String| Some(Fail::Error(m));
    if !(h.is_finite() && h > 0.0) {
        return fail(format!("expected a finite communicationStepSize > 0 but was {h}"));
    }
    if !tc.is_finite() {
        return fail(format!("expected a finite currentCommunicationPoint but was {tc}"));
    }
    if (tc - time).abs() > time_tolerance(tc, time, h) {
        return fail(format!("expected currentCommunicationPoint = {time} but was {tc}"));
    }
    let end = tc + h;
    if !(end.is_finite() && end > tc) {
        return fail(format!(
            "communicationStepSize {h} does not advance time from {tc} (expected a step that changes the time)"
        ));
    }
    if let Some(stop) = stop {
        if end - stop > time_tolerance(end, stop, h) {
            return fail(format!("the step would end at {end}, past the stop time {stop}"));
        }
    }
    None
}

/// An instance's getter of values of type `T`.
pub(crate) type Getter<M, V, T> = fn(&mut Instance<M, V>, &[u32], &mut [T]) -> FmiResult;

/// Gets `vrs` by `get` into `out`, each value converted (to `fmi2True`/`fmi2False`, to FMI 3.0's
/// Int64).
pub(crate) fn get_as<M: Model, V: Api, T: Copy + Default, U: From<T>>(
    inst: &mut Instance<M, V>, (vrs, out): (&[u32], &mut [U]), get: Getter<M, V, T>,
) -> FmiResult {
    let mut values = vec![T::default(); vrs.len()];
    let res = get(inst, vrs, &mut values)?;
    for (o, v) in out.iter_mut().zip(values) {
        *o = U::from(v);
    }
    Ok(res)
}

/// `fmi2SetDebugLogging` and `fmi3SetDebugLogging` with their `categories` (FMI 2.0 section
/// 2.1.5, FMI 3.0 section 2.3.2).
pub(crate) unsafe fn set_debug_logging<M: Model, V: Api>(
    inst: &mut Instance<M, V>, logging_on: bool, categories: &[*const c_char],
) -> FmiResult {
    let mut names = Vec::with_capacity(categories.len());
    for (i, &p) in categories.iter().enumerate() {
        if p.is_null() {
            return error!("categories[{i}] is NULL");
        }
        // SAFETY: non-null, NUL-terminated by the host; copied before returning.
        names.push(unsafe { CStr::from_ptr(p) }.to_bytes());
    }
    inst.set_debug_logging(logging_on, &names)
}

impl<M: Model, V: Api> Instance<M, V> {
    #[must_use]
    pub(crate) fn new(logger: Logger, guid: String, interface: Interface) -> Self {
        let initial_logging_on = logger.settings.logging_on;
        Self {
            tag: instance_tag::<M, V>(),
            logger,
            initial_logging_on,
            guid,
            interface,
            continuous: match interface {
                Interface::ModelExchange => continuous_states::<M>().into(),
                Interface::CoSimulation => Box::new([]),
            },
            sim: Snapshot::fresh(),
            real_input_bounds: real_input_bounds::<M>(),
            fmu_states: Vec::new(),
            version: PhantomData,
        }
    }

    /// Logs a debug message of `category` (built only if it is sent).
    #[inline]
    pub(crate) fn log(&self, category: Category, message: impl FnOnce() -> String) {
        self.logger.log(category, message);
    }

    // ---- logging, experiment, mode changes ----------------------------------------------

    /// `fmi2SetDebugLogging` (FMI 2.0.5 section 2.1.5).
    pub(crate) fn set_debug_logging(
        &mut self, logging_on: bool, categories: &[&[u8]],
    ) -> FmiResult {
        self.logger.settings.set(logging_on, categories).map_err(Fail::Error)?;
        Ok(Res::Ok)
    }

    /// `fmi2SetupExperiment` (FMI 2.0.5 section 2.1.6).
    pub(crate) fn setup_experiment(
        &mut self, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>,
    ) -> FmiResult {
        if !start_time.is_finite() {
            return error!("expected a finite startTime but was {start_time}");
        }
        // A stop time of +inf (some masters' "no end") is no stop time.
        let stop_time = stop_time.filter(|&t| t != f64::INFINITY);
        if let Some(stop) = stop_time {
            if stop.is_nan() || stop < start_time {
                return error!("expected a stopTime >= startTime = {start_time} but was {stop}");
            }
        }
        // Some masters pass toleranceDefined with a tolerance of 0: not worth failing the run
        // for, as the models of this layer use their own tolerances; warn and ignore it.
        let mut res = Res::Ok;
        let tolerance = match tolerance {
            Some(tol) if !(tol.is_finite() && tol > 0.0) => {
                self.log(Category::StatusWarning, || {
                    format!(
                        "{}: expected a finite tolerance > 0 but was {tol}; ignored",
                        V::name(Name::SetupExperiment)
                    )
                });
                res = Res::Warning;
                None
            }
            t => t,
        };
        let sim = &mut self.sim;
        sim.tolerance = tolerance;
        sim.model.setup_experiment(tolerance);
        sim.start_time = start_time;
        sim.stop_time = stop_time;
        sim.time = start_time;
        sim.last_successful_time = start_time;
        self.log(Category::Events, || {
            format!(
                "experiment: start {start_time}, stop {}, tolerance {}",
                stop_time.map_or("undefined".into(), |t| t.to_string()),
                tolerance.map_or("undefined".into(), |t| t.to_string())
            )
        });
        Ok(res)
    }

    pub(crate) fn enter_initialization_mode(&mut self) -> FmiResult {
        self.sim.state = State::InitializationMode;
        self.sim.dirty = true;
        self.log(Category::Events, || "entered initializationMode".into());
        Ok(Res::Ok)
    }

    /// Computes the initial unknowns once more and checks the parameters (FMI 2.0.5 section
    /// 4.2.4: on leaving Initialization Mode the slave is ready to step; section 3.2.3: a
    /// model for Model Exchange is in eventMode).
    pub(crate) fn exit_initialization_mode(&mut self) -> FmiResult {
        let sim = &mut self.sim;
        sim.model.initialize(&mut sim.values, sim.start_time).map_err(error_only)?;
        sim.dirty = false;
        sim.model.validate(&sim.values).map_err(error_only)?;
        sim.needs_validate = false;
        sim.state = self.interface.initialized();
        let name = V::state_name(sim.state);
        self.log(Category::Events, || format!("entered {name}"));
        Ok(Res::Ok)
    }

    pub(crate) fn terminate(&mut self) -> FmiResult {
        self.sim.state = State::Terminated;
        self.log(Category::Events, || "terminated".into());
        Ok(Res::Ok)
    }

    /// `fmi2Reset` (FMI 2.0.5 section 2.1.6): "the same state as if fmi2Instantiate would have
    /// been called": start values, a new model, no experiment, and the logging settings of
    /// `fmi2Instantiate` (a `fmi2SetDebugLogging` since then is undone too).
    pub(crate) fn reset(&mut self) -> FmiResult {
        self.sim = Snapshot::fresh();
        self.logger.settings = LogSettings::new(self.initial_logging_on);
        self.log(Category::Events, || "reset to instantiated".into());
        Ok(Res::Ok)
    }

    // ---- values ---------------------------------------------------------------------------

    /// In Initialization Mode a get after a set sees the initial unknowns computed from the
    /// knowns set so far (FMI 2.0.5 section 2.2.8, `InitialUnknowns`); in eventMode and
    /// continuousTimeMode the outputs and derivatives of the time, states and inputs set so far
    /// (section 3.1: the model is evaluated lazily, when something is read).
    #[inline]
    pub(super) fn refresh(&mut self) -> FmiResult<()> {
        // `dirty` first: it is false in every co-simulation state after Initialization Mode.
        if self.sim.dirty {
            self.refresh_now()
        } else {
            Ok(())
        }
    }

    #[cold]
    #[inline(never)]
    fn refresh_now(&mut self) -> FmiResult<()> {
        let sim = &mut self.sim;
        match sim.state {
            State::InitializationMode => {
                sim.model.initialize(&mut sim.values, sim.start_time).map_err(error_only)?
            }
            State::EventMode | State::ContinuousTimeMode => {
                if sim.needs_validate {
                    Self::validate(sim)?;
                }
                sim.model.evaluate(&mut sim.values, sim.time).map_err(error_only)?;
            }
            _ => return Ok(()),
        }
        sim.dirty = false;
        Ok(())
    }

    /// Gets the values of `vrs`, each checked to be of a type `access` handles; in
    /// Initialization Mode after the initial unknowns are computed.
    fn get<T>(
        &mut self, (vrs, out): (&[u32], &mut [T]), access: Access, read: impl Fn(&Values, u32) -> T,
    ) -> FmiResult {
        if !vrs.is_empty() {
            self.refresh()?;
        }
        for (&vr, o) in vrs.iter().zip(out) {
            typed::<M>(vr, access)?;
            *o = read(&self.sim.values, vr);
        }
        Ok(Res::Ok)
    }

    pub(crate) fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> FmiResult {
        self.get((vrs, out), Access::Real, Values::real)
    }

    /// The cheap accept test of `fmi2GetReal` and `fmi3GetFloat64` (`ptr` arrays of `n`
    /// elements, as the host passed them): true if there is nothing to compute first, both
    /// arrays can be taken as they are and every value reference is a declared Real, with the
    /// values in `out`; false (and `out` partly written) for the full checks and their
    /// messages. Cannot panic: it runs outside `catch_unwind`.
    ///
    /// # Safety
    /// The pointer rules of the C functions: `vrs` and `out` have `n` elements, `out` writable
    /// and not aliasing `vrs`.
    #[inline(always)]
    pub(crate) unsafe fn get_reals_at_once(
        &self, vrs: *const u32, n: usize, out: *mut f64,
    ) -> bool {
        if self.sim.dirty || vrs.is_null() || out.is_null() || n > max_len::<u32, f64>() {
            return false;
        }
        // SAFETY: non-null, of a possible length; the caller's promise.
        let (vrs, out) =
            unsafe { (std::slice::from_raw_parts(vrs, n), std::slice::from_raw_parts_mut(out, n)) };
        let variables = M::variables();
        // As long as the declaration (always, but the compiler does not know), so that one
        // test per value covers both.
        let Some(reals) = self.sim.values.reals().get(..variables.len()) else {
            return false;
        };
        for (&vr, o) in vrs.iter().zip(out) {
            match (variables.get(vr as usize), reals.get(vr as usize)) {
                (Some(Variable { kind: Kind::Real { .. }, .. }), Some(&x)) => *o = x,
                _ => return false,
            }
        }
        true
    }

    /// Integers and enumerations.
    pub(crate) fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> FmiResult {
        self.get((vrs, out), Access::Integer, Values::integer)
    }

    pub(crate) fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> FmiResult {
        self.get((vrs, out), Access::Boolean, Values::boolean)
    }

    /// The layer declares no String variables: every value reference is refused.
    pub(crate) fn check_strings(vrs: &[u32]) -> FmiResult {
        for &vr in vrs {
            typed::<M>(vr, Access::String)?;
        }
        Ok(Res::Ok)
    }

    /// The variable of `vr` if a `fmi2Set*` of `access` may set it in the current state.
    fn settable(&self, vr: u32, access: Access) -> FmiResult<&'static Variable> {
        let v = typed::<M>(vr, access)?;
        let state = self.sim.state;
        match settable_in(v) {
            Err(why) => error!("cannot set '{}' ({why})", v.name),
            Ok(mask) if mask & state.bit() == 0 => error!(
                "cannot set '{}' in state {} (causality {}, variability {}: settable in {})",
                v.name,
                V::state_name(state),
                causality_name(v.causality),
                variability_name(v.variability),
                V::state_names(mask)
            ),
            Ok(_) => Ok(v),
        }
    }

    /// Bookkeeping after a successful set of `vrs`.
    fn after_set(&mut self, vrs: &[u32]) {
        let sim = &mut self.sim;
        match sim.state {
            State::Instantiated | State::InitializationMode => sim.dirty = true,
            State::ReadyToStep | State::EventMode | State::ContinuousTimeMode => {
                // Model Exchange evaluates at the next read (co-simulation at the next step).
                sim.dirty |= sim.state != State::ReadyToStep;
                let tunable = vrs.iter().any(|&vr| {
                    M::variables().get(vr as usize).is_some_and(|v| {
                        v.causality == Causality::Parameter && v.variability == Variability::Tunable
                    })
                });
                sim.needs_validate |= tunable;
            }
            _ => {}
        }
    }

    /// The cheap accept test of `fmi2SetReal` and `fmi3SetFloat64` (arrays as in
    /// [`get_reals_at_once`](Self::get_reals_at_once)): true if the instance is in
    /// stepComplete and every value is for a Real input and within its range (one range test
    /// per value, [`real_input_bounds`]), with the values stored; false, with nothing stored,
    /// for the full checks and their messages. In stepComplete inputs are settable and their
    /// bookkeeping has nothing to do (inputs are never tunable parameters). Cannot panic.
    ///
    /// # Safety
    /// `vrs` and `values` have `n` elements.
    #[inline(always)]
    pub(crate) unsafe fn set_reals_at_once(
        &mut self, vrs: *const u32, n: usize, values: *const f64,
    ) -> bool {
        if self.sim.state != State::ReadyToStep
            || vrs.is_null()
            || values.is_null()
            || n > max_len::<u32, f64>()
        {
            return false;
        }
        // SAFETY: non-null, of a possible length; the caller's promise.
        let (vrs, values) =
            unsafe { (std::slice::from_raw_parts(vrs, n), std::slice::from_raw_parts(values, n)) };
        let len = M::variables().len();
        // All three as long as the declaration (always, but the compiler does not know), so
        // that one test per value proves every index in bounds.
        let (Some((lo, hi)), Some(reals)) = (
            self.real_input_bounds.get(..2 * len).map(|b| b.split_at(len)),
            self.sim.values.reals_mut().get_mut(..len),
        ) else {
            return false;
        };
        for (&vr, &x) in vrs.iter().zip(values) {
            let vr = vr as usize;
            if !(vr < len && x >= lo[vr] && x <= hi[vr]) {
                return false;
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            // SAFETY: `vr < len = reals.len()`, tested in the loop above.
            unsafe { *reals.get_unchecked_mut(vr as usize) = x };
        }
        true
    }

    /// Sets reals, all or none: every value is checked before any is stored.
    pub(crate) fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> FmiResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable(vr, Access::Real)?;
            if !x.is_finite() {
                return error!("cannot set '{}': expected a finite value but was {x}", v.name);
            }
            check_range(v, x)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.sim.values.set_real(vr, x);
        }
        self.after_set(vrs);
        Ok(Res::Ok)
    }

    /// Sets integers and enumerations, all or none.
    pub(crate) fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> FmiResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.settable(vr, Access::Integer)?;
            if let Kind::Enumeration { type_name, .. } = v.kind {
                let Some(t) = M::INFO.types.iter().find(|t| t.name == type_name) else {
                    return error!(
                        "'{}' has the undeclared enumeration type '{type_name}'",
                        v.name
                    );
                };
                if !t.items.iter().any(|(_, value, _)| *value == x) {
                    let items: Vec<String> = t
                        .items
                        .iter()
                        .map(|(name, value, _)| format!("{value} ({name})"))
                        .collect();
                    return error!(
                        "cannot set '{}': expected one of {} but was {x}",
                        v.name,
                        items.join(", ")
                    );
                }
            }
            check_range(v, f64::from(x))?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.sim.values.set_integer(vr, x);
        }
        self.after_set(vrs);
        Ok(Res::Ok)
    }

    pub(crate) fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> FmiResult {
        for &vr in vrs {
            self.settable(vr, Access::Boolean)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.sim.values.set_boolean(vr, x);
        }
        self.after_set(vrs);
        Ok(Res::Ok)
    }

    // ---- derivatives ----------------------------------------------------------------------

    /// `fmi2SetRealInputDerivatives` (FMI 2.0.5 section 4.2.1): Real inputs only, orders
    /// 1 to [`InputDerivatives::MAX_ORDER`], only if the model can interpolate inputs.
    pub(crate) fn set_input_derivatives(
        &mut self, vrs: &[u32], orders: &[i32], values: &[f64],
    ) -> FmiResult {
        if !M::INFO.capabilities.can_interpolate_inputs {
            return error!("not supported by this model (canInterpolateInputs is false)");
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = real_of_causality::<M>(vr, Causality::Input, "an input")?;
            if !(1..=InputDerivatives::MAX_ORDER as i32).contains(&order) {
                return error!(
                    "derivative of '{}': expected an order in 1..={} but was {order}",
                    v.name,
                    InputDerivatives::MAX_ORDER
                );
            }
            if !x.is_finite() {
                return error!("derivative of '{}': expected a finite value but was {x}", v.name);
            }
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            // `order` was checked to be in 1..=MAX_ORDER above.
            self.sim.input_derivatives.set(vr, order.unsigned_abs(), x);
        }
        Ok(Res::Ok)
    }

    /// `fmi2GetRealOutputDerivatives` (FMI 2.0.5 section 4.2.1): outputs only, orders 1 to
    /// `maxOutputDerivativeOrder`.
    pub(crate) fn get_output_derivatives(
        &mut self, vrs: &[u32], orders: &[i32], out: &mut [f64],
    ) -> FmiResult {
        let max = M::INFO.capabilities.max_output_derivative_order;
        if max == 0 {
            return error!("not supported by this model (maxOutputDerivativeOrder is 0)");
        }
        for ((&vr, &order), o) in vrs.iter().zip(orders).zip(out) {
            let v = real_of_causality::<M>(vr, Causality::Output, "an output")?;
            if order < 1 || order.unsigned_abs() > max {
                return error!(
                    "derivative of '{}': expected an order in 1..={max} but was {order}",
                    v.name
                );
            }
            *o = self
                .sim
                .model
                .output_derivative(&self.sim.values, vr, order.unsigned_abs())
                .map_err(error_only)?;
        }
        Ok(Res::Ok)
    }

    /// `fmi2GetDirectionalDerivative` (FMI 2.0.5 section 2.1.9):
    /// `dvUnknown_i = sum_j (d unknown_i / d known_j) dvKnown_j`.
    pub(crate) fn get_directional_derivative(
        &mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64],
    ) -> FmiResult {
        if !M::INFO.capabilities.provides_directional_derivative {
            return error!("not supported by this model (providesDirectionalDerivative is false)");
        }
        for &vr in unknowns.iter().chain(knowns) {
            typed::<M>(vr, Access::Real)?;
        }
        if !unknowns.is_empty() {
            self.refresh()?;
        }
        for (&u, out) in unknowns.iter().zip(dv_unknown) {
            let mut sum = 0.0;
            for (&k, &dk) in knowns.iter().zip(dv_known) {
                let partial = self
                    .sim
                    .model
                    .partial_derivative(&self.sim.values, u, k)
                    .map_err(error_only)?;
                sum += partial * dk;
            }
            *out = sum;
        }
        Ok(Res::Ok)
    }

    // ---- stepping -------------------------------------------------------------------------

    /// `fmi2DoStep` (FMI 2.0.5 section 4.2.2).
    ///
    /// The step must be finite, positive and large enough to advance time; it must start at
    /// the current communication point (the start time first, then the end of the previous
    /// step), compared with a relative tolerance; with a defined stop time it may not end
    /// past it. A tunable parameter set since the last step is validated first. The new time
    /// is `current_communication_point + h`.
    pub(crate) fn do_step(&mut self, current_communication_point: f64, h: f64) -> FmiResult {
        let tc = current_communication_point;
        if !steps_at_once(tc, h, self.sim.time, self.sim.stop_time) {
            if let Some(fail) = step_check(tc, h, self.sim.time, self.sim.stop_time) {
                return Err(fail);
            }
        }
        if self.sim.needs_validate {
            Self::validate(&mut self.sim)?;
        }
        match self.step_model(tc, h) {
            Ok(()) => {
                self.step_completed(tc + h);
                Ok(Res::Ok)
            }
            Err(e) => Err(self.step_failed(e)),
        }
    }

    /// The model's step from `tc` over `h`.
    #[inline]
    fn step_model(&mut self, tc: f64, h: f64) -> Result<(), ModelError> {
        let sim = &mut self.sim;
        let step = Step { time: tc, step_size: h, input_derivatives: &sim.input_derivatives };
        sim.model.do_step(&mut sim.values, &step)
    }

    /// The bookkeeping after the model completed its step to `end`.
    #[inline]
    fn step_completed(&mut self, end: f64) {
        let sim = &mut self.sim;
        // Input derivatives describe the input over the coming step only (section 4.2.1).
        sim.input_derivatives.clear();
        sim.time = end;
        sim.last_successful_time = end;
    }

    #[cold]
    #[inline(never)]
    fn validate(sim: &mut Snapshot<M>) -> FmiResult<()> {
        sim.model.validate(&sim.values).map_err(error_only)?;
        sim.needs_validate = false;
        Ok(())
    }

    /// The bookkeeping after a step the model did not complete: a discard moves to stepFailed
    /// at the model's last successful time.
    #[cold]
    #[inline(never)]
    fn step_failed(&mut self, e: ModelError) -> Fail {
        let sim = &mut self.sim;
        sim.input_derivatives.clear();
        match e {
            ModelError::Discard { message, last_successful_time } => {
                sim.state = State::StepDiscarded;
                sim.time = last_successful_time;
                sim.last_successful_time = last_successful_time;
                Fail::Discard(message)
            }
            e @ ModelError::Error(_) => e.into(),
        }
    }
}
#[cfg(test)]
mod tests {
    use super::*;

    /// The fast test of `do_step` accepts only steps the full checks accept, and accepts the
    /// steps masters make.
    #[test]
    fn fast_step_test_is_stricter() {
        let ulps = |x: f64, n: i64| f64::from_bits(x.to_bits().wrapping_add_signed(n));
        let mut times = vec![0.0, -0.0, 1e-4, 0.3, 1.0, 7.25, 1e6, 1e300, -2.5];
        times.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN_POSITIVE]);
        let steps =
            [1e-4, 1e-3, 0.5, 1.0, 1e-300, 5e-324, 0.0, -1e-4, f64::NAN, f64::INFINITY, f64::MAX];
        let (mut checked, mut accepted, mut near) = (0, 0, 0);
        for &time in &times {
            let mut starts = vec![time, -time, f64::NAN, f64::INFINITY, 0.0];
            for n in [-100_000, -9, -5, -4, -3, -1, 1, 2, 3, 4, 5, 9, 100_000, 1 << 40] {
                starts.push(ulps(time, n));
            }
            for &h in &steps {
                starts.extend([time + 0.009 * h, time - 0.011 * h, time + 1e-9 * time]);
                for &tc in &starts {
                    let mut stops = vec![None, Some(tc), Some(tc + h), Some(time)];
                    for n in [-9, -3, -1, 1, 3] {
                        stops.push(Some(ulps(tc + h, n)));
                    }
                    stops.extend([Some(tc + 0.995 * h), Some(tc + 0.98 * h), Some(f64::MAX)]);
                    for &stop in &stops {
                        let valid = steps_at_once(tc, h, time, stop);
                        let refused = step_check(tc, h, time, stop);
                        assert!(
                            !valid || refused.is_none(),
                            "tc {tc}, h {h}, time {time}, stop {stop:?}: {refused:?}"
                        );
                        checked += 1;
                        accepted += usize::from(valid);
                        near += usize::from(valid && tc != time);
                    }
                }
            }
        }
        assert!(checked > 10_000 && accepted > 1_000 && near > 500, "{checked} {accepted} {near}");
        // A master computing `n h` (a few ulps off the FMU's `t + h`) or accumulating
        // `t += h` (exactly the FMU's time), up to a stop time it computed as `N h`: only a
        // last step that ends a few ulps past the stop time takes the full checks.
        for h in [1e-4, 1e-3, 0.1, 1.0 / 3.0] {
            let n_steps = 100_000;
            let stop = Some(f64::from(n_steps) * h);
            let (mut fmu_time, mut t) = (0.0, 0.0);
            for n in 0..n_steps {
                let tc = f64::from(n) * h;
                for (tc, time, how) in [(tc, fmu_time, "n h"), (t, t, "t += h")] {
                    let last = n == n_steps - 1;
                    assert!(
                        steps_at_once(tc, h, time, stop)
                            || last && step_check(tc, h, time, stop).is_none(),
                        "{how}: n {n}, h {h}"
                    );
                }
                fmu_time = tc + h;
                t += h;
            }
        }
    }

    /// The range test of `set_real`'s fast path: finite values in `[min, max]` of Real inputs
    /// only.
    #[test]
    fn real_input_ranges() {
        let input = Variable::real_input(0.0);
        let bounded = Variable { min: Some(-1.0), max: Some(2.0), ..input };
        let wide = Variable { min: Some(f64::NEG_INFINITY), max: Some(f64::INFINITY), ..input };
        let output = Variable { causality: Causality::Output, ..input };
        let accepts = |v: &Variable, x: f64| {
            let (lo, hi) = real_input_range(v);
            x >= lo && x <= hi
        };
        for v in [&input, &bounded, &wide] {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert!(!accepts(v, x), "{x}");
            }
            assert!(accepts(v, 0.0));
        }
        for x in [f64::MAX, f64::MIN, 1e300] {
            assert!(accepts(&input, x) && accepts(&wide, x) && !accepts(&bounded, x));
        }
        assert!(accepts(&bounded, -1.0) && accepts(&bounded, 2.0));
        assert!(!accepts(&bounded, -1.0 - 1e-15) && !accepts(&bounded, 2.0 + 1e-15));
        for x in [0.0, 1.0, f64::NAN] {
            assert!(!accepts(&output, x));
        }
    }
}
