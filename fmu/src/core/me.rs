//! Model Exchange (FMI 2.0.5 chapter 3; FMI 3.0.2 chapter 3): the semantics on an instance of
//! the C functions of Model Exchange alone, of both versions (their state-table entries are
//! in `fmi2::state` and `fmi3::state`).
//!
//! The layer keeps the time, the continuous states (the variables that a `der_*` variable's
//! `derivative_of` names) and the inputs in the instance's values, and asks the model to
//! evaluate ([`Model::evaluate`]) only when something is read after one of them changed. The
//! layer's models have no events: the event functions report nothing to do.

use super::api::Api;
use super::guard::guard;
use super::instance::Instance;
use super::ptr::{out, slice, slice_mut};
use super::state::{Call, State};
use crate::logging::Category;
use crate::model::Model;
use crate::status::{error, FmiResult, Res, Status};
use std::ffi::c_void;

/// Refuses an array length other than the model's number (`what`: the argument's name).
fn check_count(what: &str, expected: usize, given: usize) -> FmiResult<()> {
    if given != expected {
        return error!("expected {what} = {expected} but was {given}");
    }
    Ok(())
}

/// `EnterEventMode`, `EnterContinuousTimeMode`: to `state`.
pub(crate) unsafe fn enter_mode<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, state: State,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        inst.sim.state = state;
        if state == State::EventMode {
            inst.sim.event_time = Some(inst.sim.time);
        }
        inst.logger.log(Category::Events, || format!("entered {}", V::state_name(state)));
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `fmi3UpdateDiscreteStates`, the event iteration: nothing is discrete and the prescribed
/// signals are functions of time, so there is nothing to update and no next event.
pub(crate) unsafe fn update_discrete_states<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, need_update: *mut bool, terminate: *mut bool,
    nominals_changed: *mut bool, values_changed: *mut bool, next_time_defined: *mut bool,
    next_time: *mut f64,
) -> Status {
    let body = |_: &mut Instance<M, V>| {
        let flags = [
            (need_update, "discreteStatesNeedUpdate"),
            (terminate, "terminateSimulation"),
            (nominals_changed, "nominalsOfContinuousStatesChanged"),
            (values_changed, "valuesOfContinuousStatesChanged"),
            (next_time_defined, "nextEventTimeDefined"),
        ];
        for (p, what) in flags {
            unsafe { out(p, what) }?;
        }
        *unsafe { out(next_time, "nextEventTime") }? = 0.0;
        for (p, _) in flags {
            // SAFETY: non-null, checked above.
            unsafe { *p = false };
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `fmi2NewDiscreteStates`: as [`update_discrete_states`], into the `fmi2EventInfo` `info`
/// (all zero: nothing to update, no next event).
pub(crate) unsafe fn new_discrete_states<M: Model, V: Api, T: Default>(
    c: *mut c_void, call: &'static Call, info: *mut T,
) -> Status {
    let body = |_: &mut Instance<M, V>| {
        *unsafe { out(info, "fmi2eventInfo") }? = T::default();
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `CompletedIntegratorStep`: no step event, no end (either version's booleans).
/// `noSetFMUStatePriorToCurrentPoint` is ignored (FMU states are full copies).
pub(crate) unsafe fn completed_integrator_step<M: Model, V: Api, B: From<bool>>(
    c: *mut c_void, call: &'static Call, _no_set_fmu_state_prior: B, enter_event_mode: *mut B,
    terminate_simulation: *mut B,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let enter_event_mode = unsafe { out(enter_event_mode, "enterEventMode") }?;
        let terminate_simulation = unsafe { out(terminate_simulation, "terminateSimulation") }?;
        let sim = &mut inst.sim;
        sim.integrator_steps = [Some(sim.time), sim.integrator_steps[0]];
        *enter_event_mode = false.into();
        *terminate_simulation = false.into();
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `SetTime`: a finite time, not before the earliest time `SetTime` may set: FMI 3.0.2 section
/// 3.2.1 lists the start time, the time of the second last `fmi3CompletedIntegratorStep` and of
/// the last `fmi3EnterEventMode`; FMI 2.0.5 section 3.2.2 forbids going back over the previous
/// `fmi2CompletedIntegratorStep` or `fmi2EnterEventMode` (and names no start time).
pub(crate) unsafe fn set_time<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, time: f64,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        if !time.is_finite() {
            return error!("expected a finite time but was {time}");
        }
        let sim = &inst.sim;
        let (start, step) = if V::SET_TIME_TO_SECOND_LAST_STEP {
            (Some(sim.start_time), sim.integrator_steps[1].map(|t| (t, "the second last")))
        } else {
            (None, sim.integrator_steps[0].map(|t| (t, "the last")))
        };
        let (completed, enter_event_mode) =
            (V::WORDS.completed_integrator_step, V::WORDS.enter_event_mode);
        let bounds = [
            start.map(|t| (t, "startTime".to_owned())),
            step.map(|(t, which)| (t, format!("the time of {which} {completed}"))),
            sim.event_time.map(|t| (t, format!("the time of the last {enter_event_mode}"))),
        ];
        let earliest = bounds.into_iter().flatten().max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((earliest, what)) = earliest.filter(|&(t, _)| time < t) {
            return error!("expected a time >= {earliest} ({what}) but was {time}");
        }
        inst.sim.time = time;
        inst.sim.dirty = true;
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `SetContinuousStates`: `x[0..nx]`, `nx` the model's number, all finite, all or none stored.
pub(crate) unsafe fn set_continuous_states<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, x: *const f64, nx: usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let x = unsafe { slice(x, nx, V::WORDS.states_array) }?;
        check_count(V::WORDS.state_count, inst.continuous.len(), nx)?;
        for (i, (&value, &(state, _))) in x.iter().zip(inst.continuous.iter()).enumerate() {
            if !value.is_finite() {
                let name = M::variables()[state as usize].name;
                let x = V::WORDS.states_vector;
                return error!("expected finite states but {x}[{i}] ('{name}') was {value}");
            }
        }
        for (&value, &(state, _)) in x.iter().zip(inst.continuous.iter()) {
            inst.sim.values.set_real(state, value);
        }
        inst.sim.dirty = true;
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// What the Model Exchange get functions read: the continuous states, their derivatives or
/// nominals (1 for every state), or the event indicators (the models have none).
#[derive(Clone, Copy, PartialEq, Eq)]
pub(crate) enum Vector {
    States,
    Derivatives,
    Nominals,
    EventIndicators,
}

/// Reads `vector` into `values[0..n]`, after the model has evaluated what changed.
pub(crate) unsafe fn get<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vector: Vector, values: *mut f64, n: usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let (w, states) = (&V::WORDS, inst.continuous.len());
        let (array, count, expected) = match vector {
            Vector::States => (w.states_array, w.state_count, states),
            Vector::Derivatives => ("derivatives[]", w.state_count, states),
            Vector::Nominals => (w.nominals, w.state_count, states),
            Vector::EventIndicators => ("eventIndicators[]", w.indicator_count, 0),
        };
        let out = unsafe { slice_mut(values, n, array) }?;
        check_count(count, expected, n)?;
        let pick = match vector {
            Vector::Nominals => {
                out.fill(1.0);
                return Ok(Res::Ok);
            }
            Vector::EventIndicators => return Ok(Res::Ok),
            Vector::States => |&(state, _): &(u32, u32)| state,
            Vector::Derivatives => |&(_, derivative): &(u32, u32)| derivative,
        };
        inst.refresh()?;
        for (o, pair) in out.iter_mut().zip(inst.continuous.iter()) {
            *o = inst.sim.values.real(pick(pair));
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `fmi3GetNumberOfContinuousStates` (`indicators` false), `fmi3GetNumberOfEventIndicators`:
/// the number into `*n`.
pub(crate) unsafe fn number_of<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, indicators: bool, n: *mut usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let (what, number) = match indicators {
            true => (V::WORDS.indicator_count, 0),
            false => (V::WORDS.state_count, inst.continuous.len()),
        };
        *unsafe { out(n, what) }? = number;
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}
