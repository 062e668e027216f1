//! FMI 2.0 Model Exchange (FMI 2.0.5 chapter 3) on a small model with two continuous states:
//! every Model Exchange function and the shared functions whose masks differ in every state of
//! section 3.2.3 (the expected table written out here from the standard, independently of the
//! layer's), the refusal of the other interface's functions both ways, the `nx`/`ni` and
//! finiteness checks, and the model's evaluation through the C functions.
mod common;
mod spring;

use common::*;
use fmu::c::*;
use fmu::core::Api;
use fmu::fmi2::Fmi2;
use fmu::state::State;
use spring::{vr, Spring};
use std::ptr::null_mut;

const EVENT: &str = "eventMode";
const CONTINUOUS: &str = "continuousTimeMode";
const STATES: [&str; 6] = fmi2_states([EVENT, CONTINUOUS]);

/// A Model Exchange instance with a recording logger and debug logging on.
fn me() -> Instance<'static> {
    let logger = fmu_host::Callbacks::Logger(Box::new(Sink::recording()));
    let (f, guid) = (Functions::in_process::<Spring>(), guid::<Spring>());
    let (me, name) = (fmi2Type_fmi2ModelExchange, Some(c"spring"));
    Instance::fmi2Instantiate(f, name, me, Some(&guid), None, logger, fmi2False, fmi2True)
        .unwrap_or_else(|records| panic!("fmi2Instantiate refused: {records:?}"))
}

/// A Model Exchange instance in `state`, its log cleared.
fn reach(state: &str) -> Instance<'static> {
    let f = me();
    if state != INSTANTIATED {
        assert_eq!(f.setup(0.0, None), OK);
        assert_eq!(f.fmi2EnterInitializationMode(), OK);
    }
    match state {
        INSTANTIATED | INIT => {}
        EVENT => assert_eq!(f.fmi2ExitInitializationMode(), OK),
        CONTINUOUS => {
            assert_eq!(f.fmi2ExitInitializationMode(), OK);
            assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
        }
        TERMINATED => {
            assert_eq!(f.fmi2ExitInitializationMode(), OK);
            assert_eq!(f.fmi2Terminate(), OK);
        }
        ERROR_STATE => {
            assert_eq!(f.fmi2ExitInitializationMode(), OK);
            assert_eq!(f.fmi2SetTime(f64::NAN), ERROR);
        }
        _ => panic!("unknown state {state}"),
    }
    assert_eq!(f.state().map(Fmi2::state_name), Some(state));
    f.take_records();
    f
}

type Call = fn(&Instance<'static>) -> fmi2Status;

/// `(function, a call with valid arguments, the states section 3.2.3 allows it in)`.
fn table() -> Vec<(&'static str, Call, &'static [&'static str])> {
    const READABLE: &[&str] = &[INIT, EVENT, CONTINUOUS, TERMINATED, ERROR_STATE];
    vec![
        (
            "fmi2EnterEventMode",
            |f| f.fmi2EnterEventMode(),
            &[EVENT, CONTINUOUS],
        ),
        (
            "fmi2NewDiscreteStates",
            |f| f.fmi2NewDiscreteStates(Some(&mut fmi2EventInfo::default())),
            &[EVENT],
        ),
        (
            "fmi2EnterContinuousTimeMode",
            |f| f.fmi2EnterContinuousTimeMode(),
            &[EVENT],
        ),
        (
            "fmi2CompletedIntegratorStep",
            |f| f.fmi2CompletedIntegratorStep(fmi2True, Some(&mut 7), Some(&mut 7)),
            &[CONTINUOUS],
        ),
        ("fmi2SetTime", |f| f.fmi2SetTime(0.25), &[EVENT, CONTINUOUS]),
        (
            "fmi2SetContinuousStates",
            |f| f.fmi2SetContinuousStates(Some(&[0.5, 0.25]), 2),
            &[CONTINUOUS],
        ),
        (
            "fmi2GetEventIndicators",
            |f| f.fmi2GetEventIndicators(None, 0),
            READABLE,
        ),
        (
            "fmi2GetContinuousStates",
            |f| f.fmi2GetContinuousStates(Some(&mut [0.0; 2]), 2),
            READABLE,
        ),
        (
            "fmi2GetDerivatives",
            |f| f.fmi2GetDerivatives(Some(&mut [0.0; 2]), 2),
            &[EVENT, CONTINUOUS, TERMINATED, ERROR_STATE],
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            |f| f.fmi2GetNominalsOfContinuousStates(Some(&mut [0.0; 2]), 2),
            &[INSTANTIATED, EVENT, CONTINUOUS, TERMINATED, ERROR_STATE],
        ),
        ("fmi2Terminate", |f| f.fmi2Terminate(), &[EVENT, CONTINUOUS]),
        (
            "fmi2SetReal",
            |f| f.set_real(vr::u, 1.0),
            &[INSTANTIATED, INIT, EVENT, CONTINUOUS],
        ),
        ("fmi2GetReal", |f| f.get_reals(&[vr::der_v]).0, READABLE),
        (
            "fmi2GetDirectionalDerivative",
            |f| {
                f.fmi2GetDirectionalDerivative(
                    Some(&[vr::der_v]),
                    1,
                    Some(&[vr::x]),
                    1,
                    Some(&[1.0]),
                    Some(&mut [0.0]),
                )
            },
            READABLE,
        ),
        (
            "fmi2ExitInitializationMode",
            |f| f.fmi2ExitInitializationMode(),
            &[INIT],
        ),
    ]
}

#[test]
fn every_model_exchange_function_in_every_state() {
    for (name, call, allowed) in table() {
        for state in STATES {
            let f = reach(state);
            let status = call(&f);
            if allowed.contains(&state) {
                assert_eq!(status, OK, "{name} in {state}: {:?}", f.messages());
            } else {
                assert_eq!(status, ERROR, "{name} in {state}");
                assert_eq!(f.state(), Some(State::Error), "{name} in {state}");
                assert!(
                    has(
                        &f.messages(),
                        &format!("{name}: not allowed in state {state}")
                    ),
                    "{name} in {state}: {:?}",
                    f.messages()
                );
            }
        }
    }
}

#[test]
fn the_mode_changes_of_the_state_diagram() {
    let f = reach(INIT);
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    assert_eq!(f.state(), Some(State::EventMode));
    assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
    assert_eq!(f.state(), Some(State::ContinuousTimeMode));
    assert_eq!(f.fmi2EnterEventMode(), OK);
    assert_eq!(f.state(), Some(State::EventMode));
    let mut info = fmi2EventInfo {
        newDiscreteStatesNeeded: 7,
        terminateSimulation: 7,
        nominalsOfContinuousStatesChanged: 7,
        valuesOfContinuousStatesChanged: 7,
        nextEventTimeDefined: 7,
        nextEventTime: 7.0,
    };
    assert_eq!(f.fmi2NewDiscreteStates(Some(&mut info)), OK);
    assert_eq!(
        info,
        fmi2EventInfo::default(),
        "nothing to do, no next event"
    );
    assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
    let (mut enter, mut terminate) = (7, 7);
    assert_eq!(
        f.fmi2CompletedIntegratorStep(fmi2False, Some(&mut enter), Some(&mut terminate)),
        OK
    );
    assert_eq!((enter, terminate), (fmi2False, fmi2False));
    assert_eq!(f.fmi2Terminate(), OK);
    assert_eq!(f.state(), Some(State::Terminated));
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(f.state(), Some(State::Instantiated));
    // Still Model Exchange after the reset.
    f.initialize_me();
}

/// What a Model Exchange setup, enter and exit leave (see `reach`).
trait InitializeMe {
    fn initialize_me(&self);
}

impl InitializeMe for Instance<'_> {
    fn initialize_me(&self) {
        assert_eq!(self.setup(0.0, None), OK);
        assert_eq!(self.fmi2EnterInitializationMode(), OK);
        assert_eq!(self.fmi2ExitInitializationMode(), OK);
        assert_eq!(self.state(), Some(State::EventMode));
    }
}

#[test]
fn null_out_pointers_are_refused() {
    let f = reach(EVENT);
    assert_eq!(f.fmi2NewDiscreteStates(None), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2NewDiscreteStates: fmi2eventInfo is NULL"
    ));
    let f = reach(CONTINUOUS);
    assert_eq!(
        f.fmi2CompletedIntegratorStep(fmi2False, None, Some(&mut 0)),
        ERROR
    );
    assert!(has(
        &f.messages(),
        "fmi2CompletedIntegratorStep: enterEventMode is NULL"
    ));
    let f = reach(CONTINUOUS);
    assert_eq!(f.fmi2GetDerivatives(None, 2), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2GetDerivatives: derivatives[] is NULL but its length is 2"
    ));
}

#[test]
fn array_lengths_must_be_the_models() {
    let cases: [(&str, Call, &str); 5] = [
        (
            "fmi2SetContinuousStates",
            |f| f.fmi2SetContinuousStates(Some(&[1.0]), 1),
            "expected nx = 2 but was 1",
        ),
        (
            "fmi2GetDerivatives",
            |f| f.fmi2GetDerivatives(Some(&mut [0.0; 3]), 3),
            "expected nx = 2 but was 3",
        ),
        (
            "fmi2GetContinuousStates",
            |f| f.fmi2GetContinuousStates(None, 0),
            "expected nx = 2 but was 0",
        ),
        (
            "fmi2GetNominalsOfContinuousStates",
            |f| f.fmi2GetNominalsOfContinuousStates(Some(&mut [0.0]), 1),
            "expected nx = 2 but was 1",
        ),
        (
            "fmi2GetEventIndicators",
            |f| f.fmi2GetEventIndicators(Some(&mut [0.0]), 1),
            "expected ni = 0 but was 1",
        ),
    ];
    for (name, call, message) in cases {
        let f = reach(CONTINUOUS);
        assert_eq!(call(&f), ERROR, "{name}");
        assert!(
            has(&f.messages(), &format!("{name}: {message}")),
            "{name}: {:?}",
            f.messages()
        );
        assert_eq!(f.state(), Some(State::Error));
    }
}

#[test]
fn non_finite_states_and_times_are_refused_and_change_nothing() {
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let f = reach(CONTINUOUS);
        assert_eq!(f.fmi2SetTime(t), ERROR);
        assert!(has(
            &f.messages(),
            &format!("fmi2SetTime: expected a finite time but was {t}")
        ));
    }
    let f = reach(CONTINUOUS);
    assert_eq!(f.fmi2SetContinuousStates(Some(&[5.0, f64::NAN]), 2), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2SetContinuousStates: expected finite states but x[1] ('v') was NaN"
    ));
    let mut x = [0.0; 2];
    assert_eq!(f.fmi2GetContinuousStates(Some(&mut x), 2), OK);
    assert_eq!(x, [1.0, 0.0], "nothing of the refused call stored");
}

/// `fmi2SetTime` goes back no further than FMI 2.0.5 section 3.2.2 allows: not over the
/// previous `fmi2CompletedIntegratorStep` or `fmi2EnterEventMode`. FMI 2.0 names no start time
/// as a bound (FMI 3.0 does).
#[test]
fn set_time_goes_back_to_the_last_completed_step() {
    let completed = |f: &Instance| {
        let (mut enter, mut terminate) = (1, 1);
        let s = f.fmi2CompletedIntegratorStep(fmi2False, Some(&mut enter), Some(&mut terminate));
        assert_eq!(s, OK);
    };
    let f = reach(CONTINUOUS);
    assert_eq!(f.fmi2SetTime(-0.5), OK);
    assert_eq!(f.fmi2SetTime(0.5), OK);
    completed(&f);
    assert_eq!(f.fmi2SetTime(0.75), OK);
    assert_eq!(f.fmi2SetTime(0.5), OK);
    assert_eq!(f.fmi2SetTime(0.25), ERROR);
    assert!(
        has(
            &f.messages(),
            "fmi2SetTime: expected a time >= 0.5 (the time of the last \
             fmi2CompletedIntegratorStep) but was 0.25"
        ),
        "{:?}",
        f.messages()
    );

    let f = reach(CONTINUOUS);
    assert_eq!(f.fmi2SetTime(1.0), OK);
    assert_eq!(f.fmi2EnterEventMode(), OK);
    assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
    assert_eq!(f.fmi2SetTime(0.75), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2SetTime: expected a time >= 1 (the time of the last fmi2EnterEventMode) but was 0.75"
    ));
}

#[test]
fn derivatives_follow_time_states_and_inputs() {
    let f = reach(INIT);
    let mut x = [0.0; 2];
    assert_eq!(f.fmi2GetContinuousStates(Some(&mut x), 2), OK);
    assert_eq!(x, [1.0, 0.0], "the initial states from x0, v0");
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    let mut dx = [0.0; 2];
    assert_eq!(f.fmi2GetDerivatives(Some(&mut dx), 2), OK);
    assert_eq!(dx, [0.0, -4.0]);
    assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
    assert_eq!(f.fmi2SetTime(0.5), OK);
    assert_eq!(f.fmi2SetContinuousStates(Some(&[2.0, 3.0]), 2), OK);
    assert_eq!(f.set_real(vr::u, 1.5), OK);
    assert_eq!(f.fmi2GetDerivatives(Some(&mut dx), 2), OK);
    assert_eq!(dx, [3.0, -8.0 + 1.5 + 0.5]);
    assert_eq!(f.reals(&[vr::x, vr::v, vr::der_v]), [2.0, 3.0, -6.0]);
    let mut nominals = [0.0; 2];
    assert_eq!(
        f.fmi2GetNominalsOfContinuousStates(Some(&mut nominals), 2),
        OK
    );
    assert_eq!(nominals, [1.0, 1.0]);
    // The Jacobian of the derivatives: d der_v / d (x, u).
    let mut jv = [0.0; 2];
    assert_eq!(
        f.fmi2GetDirectionalDerivative(
            Some(&[vr::der_x, vr::der_v]),
            2,
            Some(&[vr::x, vr::v, vr::u]),
            3,
            Some(&[1.0, 10.0, 100.0]),
            Some(&mut jv),
        ),
        OK
    );
    assert_eq!(jv, [10.0, -4.0 + 100.0]);
    // A tunable parameter in event mode.
    assert_eq!(f.fmi2EnterEventMode(), OK);
    assert_eq!(f.set_real(vr::k, 1.0), OK);
    assert_eq!(f.fmi2GetDerivatives(Some(&mut dx), 2), OK);
    assert_eq!(dx, [3.0, -2.0 + 1.5 + 0.5]);
    // Not in continuous-time mode (section 3.2.3: continuous inputs only).
    assert_eq!(f.fmi2EnterContinuousTimeMode(), OK);
    assert_eq!(f.set_real(vr::k, 2.0), ERROR);
    assert!(has(
        &f.messages(),
        "cannot set 'k' in state continuousTimeMode"
    ));
}

#[test]
fn each_interface_refuses_the_others_functions() {
    let interface = |f: &Instance<'static>, name: &str, of: &str| {
        has(
            &f.messages(),
            &format!(
                "{name}: not a function of this instance's interface (it was instantiated as {of})"
            ),
        )
    };
    // Co-simulation functions in Model Exchange, also in states both interfaces have.
    for state in [INIT, TERMINATED] {
        let f = reach(state);
        assert_eq!(
            f.fmi2GetRealOutputDerivatives(Some(&[vr::x]), 1, Some(&[1]), Some(&mut [0.0])),
            ERROR
        );
        assert!(
            interface(&f, "fmi2GetRealOutputDerivatives", "fmi2ModelExchange"),
            "{:?}",
            f.messages()
        );
    }
    let f = reach(EVENT);
    assert_eq!(f.fmi2DoStep(0.0, 0.1, fmi2False), ERROR);
    assert!(interface(&f, "fmi2DoStep", "fmi2ModelExchange"));
    let f = reach(TERMINATED);
    assert_eq!(
        f.fmi2GetRealStatus(fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut 0.0)),
        ERROR
    );
    assert!(interface(&f, "fmi2GetRealStatus", "fmi2ModelExchange"));

    // Model Exchange functions in co-simulation.
    for (name, call, _) in table().into_iter().take(10) {
        let f = Instance::of::<Spring>("cs");
        f.initialize();
        f.take_records();
        assert_eq!(call(&f), ERROR, "{name}");
        assert!(
            interface(&f, name, "fmi2CoSimulation"),
            "{name}: {:?}",
            f.messages()
        );
        assert_eq!(f.state(), Some(State::Error));
    }
}

#[test]
fn fmu_states_stay_with_their_interface() {
    let f = reach(CONTINUOUS);
    assert_eq!(f.fmi2SetContinuousStates(Some(&[0.5, 0.25]), 2), OK);
    let s = f.get_state();
    assert_eq!(f.fmi2SetContinuousStates(Some(&[9.0, 9.0]), 2), OK);
    assert_eq!(f.set_fmu_state(Some(s)), OK);
    assert_eq!(f.state(), Some(State::ContinuousTimeMode));
    let mut x = [0.0; 2];
    assert_eq!(f.fmi2GetContinuousStates(Some(&mut x), 2), OK);
    assert_eq!(x, [0.5, 0.25]);

    // A co-simulation instance's stepComplete state is no state of Model Exchange.
    let cs = Instance::of::<Spring>("cs");
    cs.initialize();
    let bytes = cs.serialize(cs.get_state());
    let (status, restored) = f.deserialize(&bytes);
    assert_eq!(status, OK);
    assert_eq!(
        f.set_fmu_state(Some(restored.expect("deserialized"))),
        ERROR
    );
    assert!(has(
        &f.messages(),
        "fmi2SetFMUstate: the FMUstate is in state stepComplete, which an instance of fmi2ModelExchange cannot be in"
    ));
}

#[test]
fn a_model_without_model_exchange_refuses_to_be_instantiated_for_it() {
    let sink = Sink::recording();
    let cb = callbacks(&sink);
    let name = std::ffi::CString::new("osc").unwrap();
    let guid = guid::<Osc>();
    let c = unsafe {
        fmu::fmi2::fmi2Instantiate::<Osc>(
            name.as_ptr(),
            fmi2Type_fmi2ModelExchange,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        )
    };
    assert_eq!(c, null_mut());
    let messages: Vec<String> = sink.take().into_iter().map(|r| r.message).collect();
    assert!(has(
        &messages,
        "fmi2Instantiate: expected fmuType fmi2CoSimulation (1) but was 0 (fmi2ModelExchange: this FMU supports co-simulation only)"
    ), "{messages:?}");
}
