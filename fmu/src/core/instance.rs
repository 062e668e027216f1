//! One FMU instance: the values, the model, time and the state machine, in safe Rust, and the
//! standard's semantics of each call on it. The C functions have already checked the pointers
//! and the call's state mask; the methods here check everything else (value references,
//! types, causality, numbers).

use super::api::{instance_tag, Api};
use super::state::{Interface, State};
use crate::logging::{Category, LogSettings, Logger};
use crate::model::{InputDerivatives, Model, ModelError, Step, Values};
use crate::status::{error, Fail, FmiResult, Res};
use crate::var::{Causality, Kind, Variable};
use serde::{Deserialize, Serialize};
use std::marker::PhantomData;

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
    /// The ranges of the cheap accept test of `set_reals_at_once` ([`real_input_bounds`]).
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

/// A model failure outside `fmi2DoStep` is an error: FMI 2.0.5 section 2.1.3 allows
/// `fmi2Discard` in co-simulation only from `fmi2DoStep`, the setters and the status queries.
pub(crate) fn error_only(e: ModelError) -> Fail {
    match e {
        ModelError::Discard { message, .. } | ModelError::Error(message) => Fail::Error(message),
    }
}

/// How far apart two times `a`, `b` may be and still be the same communication point of a
/// step of size `h`: relative to the times (1e-9: masters that compute `t += h` drift from
/// `t0 + n h` by a few ulps per step), never more than a hundredth of the step, never less
/// than a few ulps.
fn time_tolerance(a: f64, b: f64, h: f64) -> f64 {
    let scale = a.abs().max(b.abs());
    (1e-9 * scale).min(0.01 * h).max(4.0 * f64::EPSILON * scale)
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
                self.logger.log(Category::StatusWarning, || {
                    format!(
                        "{}: expected a finite tolerance > 0 but was {tol}; ignored",
                        V::WORDS.setup_experiment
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
        self.logger.log(Category::Events, || {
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
        self.logger.log(Category::Events, || "entered initializationMode".into());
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
        sim.state = match self.interface {
            Interface::ModelExchange => State::EventMode,
            Interface::CoSimulation => State::ReadyToStep,
        };
        let name = V::state_name(sim.state);
        self.logger.log(Category::Events, || format!("entered {name}"));
        Ok(Res::Ok)
    }

    pub(crate) fn terminate(&mut self) -> FmiResult {
        self.sim.state = State::Terminated;
        self.logger.log(Category::Events, || "terminated".into());
        Ok(Res::Ok)
    }

    /// `fmi2Reset` (FMI 2.0.5 section 2.1.6): "the same state as if fmi2Instantiate would have
    /// been called": start values, a new model, no experiment, and the logging settings of
    /// `fmi2Instantiate` (a `fmi2SetDebugLogging` since then is undone too).
    pub(crate) fn reset(&mut self) -> FmiResult {
        self.sim = Snapshot::fresh();
        self.logger.settings = LogSettings::new(self.initial_logging_on);
        self.logger.log(Category::Events, || "reset to instantiated".into());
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
        let sim = &mut self.sim;
        let step = Step { time: tc, step_size: h, input_derivatives: &sim.input_derivatives };
        if let Err(e) = sim.model.do_step(&mut sim.values, &step) {
            return Err(self.step_failed(e));
        }
        // Input derivatives describe the input over the coming step only (section 4.2.1).
        sim.input_derivatives.clear();
        (sim.time, sim.last_successful_time) = (tc + h, tc + h);
        Ok(Res::Ok)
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
