//! Every FMI function in every state of the co-simulation state machine (FMI 2.0.5 section
//! 4.2.4): allowed calls pass the state check, refused ones return `fmi2Error` (`fmi2Fatal` in
//! the fatal state), log "<function>: not allowed in state <state>" and move to the error
//! state. The expected table is written out here from the standard, independently of the
//! layer's own table.
mod common;

use common::*;
use fmu::c::*;
use fmu::core::Api;
use fmu::fmi2::Fmi2;
use fmu::state::State;
use fmu_host::{FmuStates, StateArg};
use std::ptr::{null, null_mut};

type Call = fn(&Instance<'static>, fmi2FMUstate, &[u8]) -> fmi2Status;

const STEP_COMPLETE: &str = "stepComplete";
const STEP_FAILED: &str = "stepFailed";
/// Every state but fatal.
const STATES: [&str; 6] = fmi2_states([STEP_COMPLETE, STEP_FAILED]);

/// The states reachable by this FMU (stepInProgress and stepCanceled never are: no call
/// returns fmi2Pending) and how to reach them.
fn reach(state: &str) -> Instance<'static> {
    let f = Instance::of::<Osc>(state);
    match state {
        INSTANTIATED => {}
        INIT => {
            assert_eq!(f.setup(0.0, None), OK);
            assert_eq!(f.fmi2EnterInitializationMode(), OK);
        }
        STEP_COMPLETE => f.initialize(),
        STEP_FAILED => {
            f.initialize();
            assert_eq!(f.set_real(common::vr::limit, 0.0), OK);
            assert_eq!(f.do_step(0.0, 0.1), DISCARD);
        }
        TERMINATED => {
            f.initialize();
            assert_eq!(f.fmi2Terminate(), OK);
        }
        ERROR_STATE => {
            f.initialize();
            assert_eq!(f.do_step(5.0, 0.1), ERROR);
        }
        _ => panic!("unknown state {state}"),
    }
    assert_eq!(f.state().map(Fmi2::state_name), Some(state));
    f.take_records();
    f
}

/// `(function, call with benign arguments, states where the standard allows it)`.
type Row = (&'static str, Call, &'static [&'static str]);

/// The status of a host call (some also return what the FMU left in a state pointer).
trait Status {
    fn status(self) -> fmi2Status;
}

impl Status for fmi2Status {
    fn status(self) -> fmi2Status {
        self
    }
}

impl<T> Status for (fmi2Status, T) {
    fn status(self) -> fmi2Status {
        self.0
    }
}

fn row(name: &'static str, call: Call, allowed: &'static [&'static str]) -> Row {
    (name, call, allowed)
}

/// Rows `allowed => function, ... (arguments);`: each function is the host's safe call of that
/// C name, with these arguments.
macro_rules! by_name {
    ($($allowed:expr => $($name:ident),+ ($($arg:expr),*);)*) => {{
        let mut rows = Vec::new();
        $(by_name!(@row rows, $allowed, ($($arg),*), $($name),+);)*
        rows
    }};
    (@row $rows:ident, $allowed:expr, $args:tt, $($name:ident),+) => {
        $rows.extend([$(row(stringify!($name), |f, _, _| f.$name $args.status(), $allowed)),+]);
    };
}

fn table() -> Vec<Row> {
    const ALL_BUT_FATAL: &[&str] = &STATES;
    const GETTABLE: &[&str] = &[INIT, STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE];
    const SETTABLE: &[&str] = &[INSTANTIATED, INIT, STEP_COMPLETE];
    const STATUS: &[&str] = &[STEP_COMPLETE, STEP_FAILED, TERMINATED];
    let mut rows = by_name! {
        ALL_BUT_FATAL => fmi2SetDebugLogging(fmi2True, 0, None);
        &[INSTANTIATED] => fmi2SetupExperiment(fmi2False, 0.0, 0.0, fmi2True, 10.0);
        &[INSTANTIATED] => fmi2EnterInitializationMode();
        &[INIT] => fmi2ExitInitializationMode();
        &[STEP_COMPLETE, STEP_FAILED] => fmi2Terminate();
        ALL_BUT_FATAL => fmi2Reset();
        GETTABLE => fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2GetString(None, 0, None);
        SETTABLE => fmi2SetReal, fmi2SetInteger, fmi2SetBoolean, fmi2SetString(None, 0, None);
        GETTABLE => fmi2GetDirectionalDerivative(None, 0, None, 0, None, None);
        SETTABLE => fmi2SetRealInputDerivatives(None, 0, None, None);
        &[STEP_COMPLETE, STEP_FAILED, TERMINATED, ERROR_STATE] =>
            fmi2GetRealOutputDerivatives(None, 0, None, None);
        &[STEP_COMPLETE] => fmi2DoStep(0.0, 0.1, fmi2True);
        &[] => fmi2CancelStep();
        STATUS => fmi2GetStatus(fmi2StatusKind_fmi2DoStepStatus, Some(&mut 0));
        STATUS => fmi2GetRealStatus(fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut 0.0));
        STATUS => fmi2GetIntegerStatus(fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut 0));
        STATUS => fmi2GetBooleanStatus(fmi2StatusKind_fmi2Terminated, Some(&mut 0));
        STATUS => fmi2GetStringStatus(fmi2StatusKind_fmi2PendingStatus, Some(&mut None));
    };
    rows.extend([
        row(
            "fmi2GetFMUstate",
            |f, _, _| f.get_fmu_state(StateArg::New).0,
            ALL_BUT_FATAL,
        ),
        row(
            "fmi2FreeFMUstate",
            |f, _, _| f.free_fmu_state(StateArg::New).0,
            ALL_BUT_FATAL,
        ),
    ]);
    // The calls with another instance's state, which the host's safe calls cannot take.
    rows.extend([
        row(
            "fmi2SetFMUstate",
            |f, s, _| unsafe { f.set_raw_state(s) },
            ALL_BUT_FATAL,
        ),
        row(
            "fmi2SerializedFMUstateSize",
            |f, s, _| {
                let mut size = 0;
                unsafe { (f.functions().fmi2SerializedFMUstateSize)(f.component(), s, &mut size) }
            },
            ALL_BUT_FATAL,
        ),
        row(
            "fmi2SerializeFMUstate",
            |f, s, blob| {
                let mut buffer = vec![0u8; blob.len()];
                unsafe {
                    (f.functions().fmi2SerializeFMUstate)(
                        f.component(),
                        s,
                        buffer.as_mut_ptr().cast(),
                        buffer.len(),
                    )
                }
            },
            ALL_BUT_FATAL,
        ),
        row(
            "fmi2DeSerializeFMUstate",
            |f, _, blob| {
                f.deserialize_fmu_state(Some(blob), blob.len(), StateArg::New)
                    .0
            },
            ALL_BUT_FATAL,
        ),
    ]);
    rows
}

/// A valid FMU state (and its serialized form) from another instance of the same model.
fn donor() -> (Instance<'static>, fmi2FMUstate, Vec<u8>) {
    let d = Instance::of::<Osc>("donor");
    d.initialize();
    let s = d.get_raw_state();
    let blob = unsafe { d.serialize_raw(s) };
    (d, s, blob)
}

#[test]
fn every_function_in_every_state() {
    let (_d, donor_state, blob) = donor();
    let mut checked = 0;
    let functions = table().len();
    for (name, call, allowed) in table() {
        for state in STATES {
            let f = reach(state);
            let status = call(&f, donor_state, &blob);
            let refusal = format!("{name}: not allowed in state {state}");
            let refused = has(&f.messages(), &refusal);
            if allowed.contains(&state) {
                assert!(!refused, "{name} refused in {state}: {:?}", f.messages());
                assert_ne!(status, ERROR, "{name} in {state}: {:?}", f.messages());
                assert_ne!(status, FATAL, "{name} in {state}: {:?}", f.messages());
            } else {
                assert_eq!(status, ERROR, "{name} in {state} should be refused");
                assert!(
                    refused,
                    "{name} in {state}: expected {refusal:?} in {:?}",
                    f.messages()
                );
                assert_eq!(f.state(), Some(State::Error), "{name} in {state}");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, functions * STATES.len());
    // Every FMI 2.0 co-simulation function but the instance-less three and fmi2FreeInstance.
    assert_eq!(functions, 34 - 4);
}

/// In the fatal state nothing but fmi2FreeInstance is allowed (FMI 2.0.5 section 2.1.3).
#[test]
fn fatal_allows_only_free() {
    let (_d, donor_state, blob) = donor();
    for (name, call, _) in table() {
        let f = Instance::of::<Osc>("fatal");
        f.initialize();
        PANIC_IN_NEW.with(|p| p.set(true));
        let status = f.fmi2Reset();
        PANIC_IN_NEW.with(|p| p.set(false));
        assert_eq!(status, FATAL);
        assert_eq!(f.state(), Some(State::Fatal));
        assert!(has(
            &f.messages(),
            "fmi2Reset: internal error (panic: Osc::new asked to panic)"
        ));
        assert_eq!(call(&f, donor_state, &blob), FATAL, "{name} in fatal");
        assert!(
            has(
                &f.messages(),
                &format!("{name}: not allowed in state fatal")
            ),
            "{name}"
        );
        assert_eq!(f.state(), Some(State::Fatal));
        // Dropping `f` frees it: allowed in fatal.
    }
}

#[test]
fn free_instance_in_every_state() {
    for state in STATES {
        let f = reach(state);
        drop(f);
    }
    unsafe { (Functions::in_process::<Osc>().fmi2FreeInstance)(null_mut()) };
}

/// The normal life cycle, with the state after each transition.
#[test]
fn life_cycle() {
    let f = Instance::of::<Osc>("life");
    assert_eq!(f.state(), Some(State::Instantiated));
    assert_eq!(f.setup(0.0, Some(1.0)), OK);
    assert_eq!(f.fmi2EnterInitializationMode(), OK);
    assert_eq!(f.state(), Some(State::InitializationMode));
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    assert_eq!(f.state(), Some(State::ReadyToStep));
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.do_step(t, 0.1), OK, "{}", f.last_error());
        t += 0.1;
    }
    assert_eq!(f.fmi2Terminate(), OK);
    assert_eq!(f.state(), Some(State::Terminated));
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(f.state(), Some(State::Instantiated));
    f.initialize();
}

/// A failed step: stepFailed, the slave asks to end at the last successful time, and the
/// master may still terminate (several masters do).
#[test]
fn discard_then_terminate() {
    let f = reach(STEP_FAILED);
    assert_eq!(f.last_successful_time(), 0.0);
    let mut terminated = -1;
    let kind = fmi2StatusKind_fmi2Terminated;
    assert_eq!(f.fmi2GetBooleanStatus(kind, Some(&mut terminated)), OK);
    assert_eq!(terminated, fmi2True);
    assert_eq!(f.fmi2Terminate(), OK);
    assert_eq!(f.state(), Some(State::Terminated));
}

/// After an error, fmi2Terminate is refused; reset and restoring an FMU state recover.
#[test]
fn error_recovery() {
    let f = Instance::of::<Osc>("recover");
    f.initialize();
    let saved = f.get_raw_state();
    assert_eq!(f.do_step(1.0, 0.1), ERROR);
    assert_eq!(f.state(), Some(State::Error));
    assert_eq!(f.fmi2Terminate(), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2Terminate: not allowed in state error"
    ));
    assert_eq!(unsafe { f.set_raw_state(saved) }, OK);
    assert_eq!(f.state(), Some(State::ReadyToStep));
    assert_eq!(f.do_step(0.0, 0.1), OK);
    assert_eq!(f.do_step(5.0, 0.1), ERROR);
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(f.state(), Some(State::Instantiated));
    unsafe { f.free_raw_state(saved) };
}

/// Status queries answer as the standard says for an FMU that never returns fmi2Pending.
#[test]
fn status_queries() {
    let f = reach(STEP_COMPLETE);
    let (mut s, mut text, mut i, mut r) = (OK, None, 0, 0.0);
    for kind in [
        fmi2StatusKind_fmi2DoStepStatus,
        fmi2StatusKind_fmi2PendingStatus,
    ] {
        assert_eq!(f.fmi2GetStatus(kind, Some(&mut s)), DISCARD);
    }
    let pending = fmi2StatusKind_fmi2PendingStatus;
    assert_eq!(f.fmi2GetStringStatus(pending, Some(&mut text)), DISCARD);
    let do_step = fmi2StatusKind_fmi2DoStepStatus;
    assert_eq!(f.fmi2GetIntegerStatus(do_step, Some(&mut i)), DISCARD);
    assert_eq!(f.fmi2GetRealStatus(do_step, Some(&mut r)), DISCARD);
    // A discard of a status query changes no state.
    assert_eq!(f.state(), Some(State::ReadyToStep));
    assert_eq!(f.do_step(0.0, 0.25), OK);
    assert_eq!(f.last_successful_time(), 0.25);
    // Unknown kind, null value: errors.
    assert_eq!(f.fmi2GetRealStatus(99, Some(&mut r)), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2GetRealStatus: unknown fmi2StatusKind 99"
    ));
    let g = reach(STEP_COMPLETE);
    let last = fmi2StatusKind_fmi2LastSuccessfulTime;
    assert_eq!(g.fmi2GetRealStatus(last, None), ERROR);
    assert!(has(&g.messages(), "fmi2GetRealStatus: value is NULL"));
}

#[test]
fn null_instance_is_refused() {
    let c = null_mut();
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2DoStep)(c, 0.0, 0.1, 0) },
        ERROR
    );
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2Reset)(c) },
        ERROR
    );
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2GetReal)(c, null(), 0, null_mut()) },
        ERROR
    );
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2SetDebugLogging)(c, 1, 0, null()) },
        ERROR
    );
    // A pointer to something that is not an instance is refused by its tag.
    let mut not_an_instance = [0u64; 64];
    let c = not_an_instance.as_mut_ptr().cast();
    assert_eq!(
        unsafe { (Functions::in_process::<Osc>().fmi2Terminate)(c) },
        ERROR
    );
}

/// An instance of another model of this layer (another FMU in the same process, whose
/// functions have the same names) is refused by every function, not taken for one of this
/// model: the hot paths and the guarded ones alike.
#[test]
fn another_models_instance_is_refused() {
    let f = Instance::of::<Osc>("osc");
    let c = f.component();
    let (vr, mut x) = ([0u32], [0.0]);
    unsafe {
        assert_eq!(
            (Functions::in_process::<Bare>().fmi2DoStep)(c, 0.0, 0.1, 0),
            ERROR
        );
        assert_eq!(
            (Functions::in_process::<Bare>().fmi2GetReal)(c, vr.as_ptr(), 1, x.as_mut_ptr()),
            ERROR
        );
        assert_eq!(
            (Functions::in_process::<Bare>().fmi2SetReal)(c, vr.as_ptr(), 1, x.as_ptr()),
            ERROR
        );
        assert_eq!((Functions::in_process::<Bare>().fmi2Terminate)(c), ERROR);
        // Not freed by the other model's function: the instance still works.
        (Functions::in_process::<Bare>().fmi2FreeInstance)(c);
        assert_eq!(
            (Functions::in_process::<Osc>().fmi2EnterInitializationMode)(c),
            OK
        );
    }
    assert!(f.records().iter().all(|r| r.status != ERROR));
}
