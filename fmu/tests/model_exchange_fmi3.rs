//! FMI 3.0 Model Exchange (FMI 3.0.2 chapter 3) on the spring, beside the state table of
//! `state_machine_fmi3.rs`: the model's evaluation through the FMI 3.0 functions, their
//! out-arguments, the checks of `nContinuousStates`, `nEventIndicators` and of non-finite
//! states and times, how far back the time may go, partial derivatives in Model Exchange's
//! states, the variable dependencies, and the two interfaces kept apart (functions, FMU
//! states, a model without Model Exchange).
mod common;
mod fmi3_instance;
mod spring;

use common::{vr as osc, Osc};
use fmi3_instance::{instantiate, instantiate_with, reach, take_log};
use fmu::fmi3::c::*;
use fmu::state::Interface::{CoSimulation, ModelExchange};
use fmu::Model;
use fmu::{fmi3 as f3, state::State};
use spring::{vr, Spring};
use std::ptr::null_mut;

const OK: fmi3Status = fmi3Status_fmi3OK;
const ERROR: fmi3Status = fmi3Status_fmi3Error;

/// A spring in Continuous-Time Mode at time `t` with states `x`.
fn continuous(t: f64, x: [f64; 2]) -> fmi3Instance {
    let c = reach::<Spring>(ModelExchange, State::ContinuousTimeMode);
    unsafe {
        assert_eq!(f3::fmi3SetTime::<Spring>(c, t), OK);
        assert_eq!(f3::fmi3SetContinuousStates::<Spring>(c, x.as_ptr(), 2), OK);
    }
    c
}

fn derivatives(c: fmi3Instance) -> [f64; 2] {
    let mut dx = [f64::NAN; 2];
    assert_eq!(
        unsafe { f3::fmi3GetContinuousStateDerivatives::<Spring>(c, dx.as_mut_ptr(), 2) },
        OK
    );
    dx
}

fn states(c: fmi3Instance) -> [f64; 2] {
    let mut x = [f64::NAN; 2];
    assert_eq!(
        unsafe { f3::fmi3GetContinuousStates::<Spring>(c, x.as_mut_ptr(), 2) },
        OK
    );
    x
}

/// `der(x) = v`, `der(v) = -k x + u + t` through the FMI 3.0 functions: from the start values
/// in Initialization Mode, and after each change of time, states and inputs.
#[test]
fn derivatives_follow_time_states_and_inputs() {
    let c = reach::<Spring>(ModelExchange, State::InitializationMode);
    // x0 = 1, v0 = 0, k = 4, u = 0, t = 0.
    assert_eq!(derivatives(c), [0.0, -4.0]);
    assert_eq!(states(c), [1.0, 0.0]);
    unsafe { f3::fmi3FreeInstance::<Spring>(c) };

    let c = continuous(0.5, [0.5, 0.25]);
    assert_eq!(states(c), [0.5, 0.25]);
    assert_eq!(derivatives(c), [0.25, -4.0 * 0.5 + 0.5]);
    unsafe {
        assert_eq!(f3::fmi3SetFloat64::<Spring>(c, &vr::u, 1, &2.0, 1), OK);
        assert_eq!(derivatives(c), [0.25, -2.0 + 2.0 + 0.5]);
        assert_eq!(f3::fmi3SetTime::<Spring>(c, 1.5), OK);
        assert_eq!(derivatives(c), [0.25, -2.0 + 2.0 + 1.5]);
        // The same numbers through fmi3GetFloat64, and `time`.
        let (mut d, mut t) = (0.0, 0.0);
        assert_eq!(
            f3::fmi3GetFloat64::<Spring>(c, &vr::der_v, 1, &mut d, 1),
            OK
        );
        assert_eq!(d, 1.5);
        let time = f3::time_vr::<Spring>();
        assert_eq!(f3::fmi3GetFloat64::<Spring>(c, &time, 1, &mut t, 1), OK);
        assert_eq!(t, 1.5);
        let mut nominals = [0.0; 2];
        assert_eq!(
            f3::fmi3GetNominalsOfContinuousStates::<Spring>(c, nominals.as_mut_ptr(), 2),
            OK
        );
        assert_eq!(nominals, [1.0, 1.0]);
        assert_eq!(f3::fmi3GetEventIndicators::<Spring>(c, null_mut(), 0), OK);
        f3::fmi3FreeInstance::<Spring>(c);
    }
}

/// The out-arguments: no event, nothing to update, no end; the counts of the model.
#[test]
fn events_and_counts() {
    let c = reach::<Spring>(ModelExchange, State::EventMode);
    unsafe {
        let (mut n_x, mut n_z) = (7, 7);
        assert_eq!(
            f3::fmi3GetNumberOfContinuousStates::<Spring>(c, &mut n_x),
            OK
        );
        assert_eq!(
            f3::fmi3GetNumberOfEventIndicators::<Spring>(c, &mut n_z),
            OK
        );
        assert_eq!((n_x, n_z), (2, 0));
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        let [a, b, d, e, g] = &mut flags;
        assert_eq!(
            f3::fmi3UpdateDiscreteStates::<Spring>(c, a, b, d, e, g, &mut next),
            OK
        );
        assert_eq!((flags, next), ([false; 5], 0.0));
        assert_eq!(f3::fmi3EnterContinuousTimeMode::<Spring>(c), OK);
        let (mut enter, mut terminate) = (true, true);
        assert_eq!(
            f3::fmi3CompletedIntegratorStep::<Spring>(c, true, &mut enter, &mut terminate),
            OK
        );
        assert_eq!((enter, terminate), (false, false));
        assert_eq!(f3::fmi3EnterEventMode::<Spring>(c), OK);
        assert_eq!(f3::instance_state::<Spring>(c), Some(State::EventMode));
        // A NULL out-argument is refused.
        let (mut a, mut b, mut d, mut e) = (false, false, false, false);
        let s = f3::fmi3UpdateDiscreteStates::<Spring>(
            c,
            &mut a,
            &mut b,
            &mut d,
            &mut e,
            null_mut(),
            &mut next,
        );
        assert_eq!(s, ERROR);
        assert!(
            take_log()
                .iter()
                .any(|(_, m)| m.contains("nextEventTimeDefined")),
            "the message names the argument"
        );
        f3::fmi3FreeInstance::<Spring>(c);
    }
}

/// A wrong `nContinuousStates` or `nEventIndicators`, a non-finite state or time, a time
/// before the start time: `fmi3Error` with a message in FMI 3.0's names, and the states and
/// time stay as they were.
#[test]
fn counts_and_non_finite_values_are_refused() {
    type Refused = unsafe fn(fmi3Instance) -> fmi3Status;
    let cases: [(Refused, &str); 7] = [
        (
            |c| unsafe { f3::fmi3SetContinuousStates::<Spring>(c, [0.0; 3].as_ptr(), 3) },
            "expected nContinuousStates = 2 but was 3",
        ),
        (
            |c| unsafe { f3::fmi3GetContinuousStates::<Spring>(c, [0.0; 1].as_mut_ptr(), 1) },
            "expected nContinuousStates = 2 but was 1",
        ),
        (
            |c| unsafe {
                f3::fmi3GetContinuousStateDerivatives::<Spring>(c, [0.0; 1].as_mut_ptr(), 1)
            },
            "expected nContinuousStates = 2 but was 1",
        ),
        (
            |c| unsafe { f3::fmi3GetEventIndicators::<Spring>(c, [0.0; 1].as_mut_ptr(), 1) },
            "expected nEventIndicators = 0 but was 1",
        ),
        (
            |c| unsafe { f3::fmi3SetContinuousStates::<Spring>(c, [0.0, f64::NAN].as_ptr(), 2) },
            "continuousStates[1] ('v') was NaN",
        ),
        (
            |c| unsafe { f3::fmi3SetTime::<Spring>(c, f64::INFINITY) },
            "expected a finite time but was inf",
        ),
        (
            |c| unsafe { f3::fmi3SetTime::<Spring>(c, -0.25) },
            "fmi3SetTime: expected a time >= 0 (startTime) but was -0.25",
        ),
    ];
    for (call, message) in cases {
        let c = continuous(0.5, [0.5, 0.25]);
        take_log();
        assert_eq!(unsafe { call(c) }, ERROR, "{message}");
        let log = take_log();
        assert!(
            log.iter().any(|(s, m)| *s == ERROR && m.contains(message)),
            "{message}: {log:?}"
        );
        assert_eq!(
            unsafe { f3::instance_state::<Spring>(c) },
            Some(State::Error)
        );
        // Readable for diagnosis: nothing was stored.
        assert_eq!(states(c), [0.5, 0.25]);
        let (mut t, time) = (0.0, f3::time_vr::<Spring>());
        assert_eq!(
            unsafe { f3::fmi3GetFloat64::<Spring>(c, &time, 1, &mut t, 1) },
            OK
        );
        assert_eq!(t, 0.5);
        unsafe { f3::fmi3FreeInstance::<Spring>(c) };
    }
}

/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative` in Event Mode and
/// Continuous-Time Mode: the spring's Jacobian of its derivatives by its states.
#[test]
fn partial_derivatives_in_model_exchange_states() {
    for state in [State::EventMode, State::ContinuousTimeMode] {
        let c = reach::<Spring>(ModelExchange, state);
        let unknowns = [vr::der_x, vr::der_v];
        let knowns = [vr::x, vr::v];
        let partials = [
            f3::fmi3GetDirectionalDerivative::<Spring>,
            f3::fmi3GetAdjointDerivative::<Spring>,
        ];
        let [jv, vj] = partials.map(|f| {
            let mut sensitivity = [0.0; 2];
            let (u, k, seed) = (unknowns.as_ptr(), knowns.as_ptr(), [1.0, 2.0].as_ptr());
            let s = unsafe { f(c, u, 2, k, 2, seed, 2, sensitivity.as_mut_ptr(), 2) };
            assert_eq!(s, OK, "{state:?}: {:?}", take_log());
            sensitivity
        });
        unsafe { f3::fmi3FreeInstance::<Spring>(c) };
        // J = [[0, 1], [-k, 0]] with k = 4.
        assert_eq!(jv, [2.0, -4.0], "{state:?}");
        assert_eq!(vj, [-8.0, 1.0], "{state:?}");
    }
}

/// `fmi3GetNumberOfVariableDependencies` and `fmi3GetVariableDependencies` of `dependent`:
/// the independents, after checking that every element index is 0 (scalars) and every kind
/// `fmi3Dependent`.
fn dependencies<M: Model>(c: fmi3Instance, dependent: u32) -> Vec<u32> {
    let mut n = usize::MAX;
    let s = unsafe { f3::fmi3GetNumberOfVariableDependencies::<M>(c, dependent, &mut n) };
    assert_eq!(s, OK, "{dependent}: {:?}", take_log());
    let (mut of_dependent, mut of_independents) = (vec![7; n], vec![7; n]);
    let (mut independents, mut kinds) = (vec![u32::MAX; n], vec![fmi3DependencyKind::MAX; n]);
    let s = unsafe {
        f3::fmi3GetVariableDependencies::<M>(
            c,
            dependent,
            of_dependent.as_mut_ptr(),
            independents.as_mut_ptr(),
            of_independents.as_mut_ptr(),
            kinds.as_mut_ptr(),
            n,
        )
    };
    assert_eq!(s, OK, "{dependent}: {:?}", take_log());
    assert!(of_dependent.iter().chain(&of_independents).all(|&i| i == 0));
    assert!(kinds.iter().all(|&k| k == fmi3DependencyKind_fmi3Dependent));
    independents
}

/// The dependencies of every unknown: the listed ones (an empty list is no dependency), and
/// every known where the declaration lists none (FMI 3.0.2 section 2.4.8); the initial ones
/// before `fmi3ExitInitializationMode`, the runtime ones after (section 2.2.10).
#[test]
fn variable_dependencies_of_every_unknown() {
    let c = reach::<Spring>(ModelExchange, State::EventMode);
    for (dependent, expected) in [
        (vr::x, vec![]),
        (vr::v, vec![]),
        (vr::der_x, vec![vr::v]),
        (vr::der_v, vec![vr::u, vr::x]),
    ] {
        assert_eq!(
            dependencies::<Spring>(c, dependent),
            expected,
            "{dependent}"
        );
    }
    unsafe { f3::fmi3FreeInstance::<Spring>(c) };
    let c = reach::<Spring>(ModelExchange, State::InitializationMode);
    assert_eq!(dependencies::<Spring>(c, vr::der_v), [vr::u, vr::k, vr::x0]);
    unsafe { f3::fmi3FreeInstance::<Spring>(c) };

    // The oscillator's outputs list no dependencies: they depend on every known.
    let time = f3::time_vr::<Osc>();
    let parameters = [
        osc::x0,
        osc::v0,
        osc::m,
        osc::k,
        osc::d,
        osc::limit,
        osc::method,
        osc::substeps,
    ];
    let sorted = |mut v: Vec<u32>| {
        v.sort_unstable();
        v
    };
    let c = reach::<Osc>(CoSimulation, State::ReadyToStep);
    let runtime = sorted([&[osc::u, osc::hold, time][..], &parameters].concat());
    for output in [osc::x, osc::v, osc::a] {
        assert_eq!(dependencies::<Osc>(c, output), runtime, "{output}");
    }
    // A known is no dependent: refused with a message.
    let mut n = 0;
    let s = unsafe { f3::fmi3GetNumberOfVariableDependencies::<Osc>(c, osc::k, &mut n) };
    assert_eq!(s, ERROR);
    assert!(take_log()
        .iter()
        .any(|(_, m)| m.contains("'k' (value reference 7) is no unknown")));
    unsafe { f3::fmi3FreeInstance::<Osc>(c) };
    let c = reach::<Osc>(CoSimulation, State::InitializationMode);
    let initial = sorted([&[osc::u, osc::hold, osc::g, time][..], &parameters].concat());
    assert_eq!(dependencies::<Osc>(c, osc::x), initial);
    unsafe { f3::fmi3FreeInstance::<Osc>(c) };
}

/// A model without Model Exchange refuses `fmi3InstantiateModelExchange` with a message; each
/// interface refuses the other's functions and FMU states.
#[test]
fn the_interfaces_are_kept_apart() {
    let token = fmu::xml::instantiation_token::<Osc>();
    assert!(instantiate_with::<Osc>(ModelExchange, "osc", &token).is_null());
    let log = take_log();
    assert!(
        log.iter().any(|(s, m)| *s == ERROR
            && m.starts_with("fmi3InstantiateModelExchange")
            && m.contains("Co-Simulation only")),
        "{log:?}"
    );
    // A wrong token is refused for Model Exchange as for Co-Simulation.
    assert!(instantiate_with::<Spring>(ModelExchange, "spring", &token).is_null());
    assert!(take_log()
        .iter()
        .any(|(_, m)| m.contains("instantiationToken")));

    let cs = reach::<Spring>(CoSimulation, State::ReadyToStep);
    let me = reach::<Spring>(ModelExchange, State::EventMode);
    unsafe {
        let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
        let s = f3::fmi3DoStep::<Spring>(me, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t);
        assert_eq!(s, ERROR);
        let log = take_log();
        assert!(
            log.iter().any(|(_, m)| m.contains(
                "not offered to an instance of fmi3InstantiateModelExchange: a function of Co-Simulation only"
            )),
            "{log:?}"
        );
        let mut n = 0;
        assert_eq!(
            f3::fmi3GetNumberOfContinuousStates::<Spring>(cs, &mut n),
            ERROR
        );
        let log = take_log();
        assert!(
            log.iter().any(|(_, m)| m.contains(
                "not offered to an instance of fmi3InstantiateCoSimulation: a function of Model Exchange only"
            )),
            "{log:?}"
        );
        // An FMU state of Model Exchange (Event Mode) is no state of Co-Simulation.
        let me = {
            f3::fmi3FreeInstance::<Spring>(me);
            reach::<Spring>(ModelExchange, State::EventMode)
        };
        let cs = {
            f3::fmi3FreeInstance::<Spring>(cs);
            reach::<Spring>(CoSimulation, State::ReadyToStep)
        };
        let mut state: fmi3FMUState = null_mut();
        assert_eq!(f3::fmi3GetFMUState::<Spring>(me, &mut state), OK);
        take_log();
        assert_eq!(f3::fmi3SetFMUState::<Spring>(cs, state), ERROR);
        let log = take_log();
        assert!(
            log.iter().any(|(_, m)| m
                == "fmi3SetFMUState: the FMUState is in state Event Mode, \
                 which an instance of fmi3InstantiateCoSimulation cannot be in"),
            "{log:?}"
        );
        assert_eq!(f3::fmi3SetFMUState::<Spring>(me, state), OK);
        assert_eq!(f3::instance_state::<Spring>(me), Some(State::EventMode));
        assert_eq!(f3::fmi3FreeFMUState::<Spring>(me, &mut state), OK);
        f3::fmi3FreeInstance::<Spring>(me);
        f3::fmi3FreeInstance::<Spring>(cs);
    }
    let c = instantiate::<Spring>(ModelExchange, "spring");
    unsafe { f3::fmi3FreeInstance::<Spring>(c) };
}

/// `fmi3SetTime` goes back no further than FMI 3.0.2 section 3.2.1 allows: the time of the
/// second last `fmi3CompletedIntegratorStep` and of the last `fmi3EnterEventMode`.
#[test]
fn set_time_goes_back_to_the_second_last_completed_step() {
    let c = continuous(0.5, [0.5, 0.25]);
    let completed = |c| {
        let (mut enter, mut terminate) = (true, true);
        let s = unsafe {
            f3::fmi3CompletedIntegratorStep::<Spring>(c, false, &mut enter, &mut terminate)
        };
        assert_eq!(s, OK);
    };
    let set_time = |c, t| unsafe { f3::fmi3SetTime::<Spring>(c, t) };
    completed(c);
    assert_eq!(set_time(c, 0.75), OK);
    completed(c);
    // Back within the last step, and to the second last completed step itself.
    assert_eq!(set_time(c, 0.6), OK);
    assert_eq!(set_time(c, 0.5), OK);
    take_log();
    assert_eq!(set_time(c, 0.4), ERROR);
    let log = take_log();
    assert!(
        log.iter().any(|(_, m)| m
            == "fmi3SetTime: expected a time >= 0.5 (the time of the second last \
                fmi3CompletedIntegratorStep) but was 0.4"),
        "{log:?}"
    );
    unsafe { f3::fmi3FreeInstance::<Spring>(c) };

    let c = continuous(0.5, [0.5, 0.25]);
    unsafe {
        assert_eq!(f3::fmi3SetTime::<Spring>(c, 1.0), OK);
        assert_eq!(f3::fmi3EnterEventMode::<Spring>(c), OK);
        assert_eq!(f3::fmi3EnterContinuousTimeMode::<Spring>(c), OK);
        assert_eq!(f3::fmi3SetTime::<Spring>(c, 1.0), OK);
        take_log();
        assert_eq!(f3::fmi3SetTime::<Spring>(c, 0.75), ERROR);
        let log = take_log();
        assert!(
            log.iter().any(|(_, m)| m.contains(
                "expected a time >= 1 (the time of the last fmi3EnterEventMode) but was 0.75"
            )),
            "{log:?}"
        );
        f3::fmi3FreeInstance::<Spring>(c);
    }
}

/// An FMU state taken in Continuous-Time Mode restores the time, the states and the mode.
#[test]
fn fmu_states_restore_the_continuous_time_mode() {
    let c = continuous(0.5, [0.5, 0.25]);
    let mut state: fmi3FMUState = null_mut();
    unsafe {
        assert_eq!(f3::fmi3GetFMUState::<Spring>(c, &mut state), OK);
        assert_eq!(f3::fmi3SetTime::<Spring>(c, 2.0), OK);
        assert_eq!(
            f3::fmi3SetContinuousStates::<Spring>(c, [9.0, 9.0].as_ptr(), 2),
            OK
        );
        assert_eq!(f3::fmi3EnterEventMode::<Spring>(c), OK);
        assert_eq!(f3::fmi3SetFMUState::<Spring>(c, state), OK);
        assert_eq!(
            f3::instance_state::<Spring>(c),
            Some(State::ContinuousTimeMode)
        );
        assert_eq!(states(c), [0.5, 0.25]);
        assert_eq!(derivatives(c), [0.25, -1.5]);
        assert_eq!(f3::fmi3FreeFMUState::<Spring>(c, &mut state), OK);
        f3::fmi3FreeInstance::<Spring>(c);
    }
}

/// In Continuous-Time Mode `fmi3SetFloat64` sets continuous states too (FMI 3.0.2 section
/// 3.2.1), with inputs, all or none; in Event Mode a state is no settable variable.
#[test]
fn continuous_states_through_set_float64() {
    let c = continuous(0.0, [1.0, 0.0]);
    unsafe {
        let vrs = [vr::x, vr::u];
        assert_eq!(
            f3::fmi3SetFloat64::<Spring>(c, vrs.as_ptr(), 2, [0.5, 2.0].as_ptr(), 2),
            OK
        );
        assert_eq!(states(c), [0.5, 0.0]);
        assert_eq!(derivatives(c), [0.0, -2.0 + 2.0]);
        // A non-finite state refuses the whole call: the input keeps its value.
        let s = f3::fmi3SetFloat64::<Spring>(c, vrs.as_ptr(), 2, [f64::NAN, 3.0].as_ptr(), 2);
        assert_eq!(s, ERROR);
        assert!(take_log().iter().any(|(_, m)| m.contains("cannot set 'x'")));
        let mut u = 0.0;
        assert_eq!(f3::fmi3GetFloat64::<Spring>(c, &vr::u, 1, &mut u, 1), OK);
        assert_eq!((u, states(c)), (2.0, [0.5, 0.0]));
        f3::fmi3FreeInstance::<Spring>(c);
    }
    let c = reach::<Spring>(ModelExchange, State::EventMode);
    unsafe {
        assert_eq!(f3::fmi3SetFloat64::<Spring>(c, &vr::x, 1, &0.5, 1), ERROR);
        assert!(take_log().iter().any(|(_, m)| m.contains("cannot set 'x'")));
        f3::fmi3FreeInstance::<Spring>(c);
    }
}
