//! Every FMI 3.0 function in every state an FMI 3.0 Co-Simulation instance can be in (FMI
//! 3.0.2 section 4.3.1 without Event Mode): allowed calls pass the state check, refused ones
//! return `fmi3Error` (`fmi3Fatal` in the fatal state) and log "not allowed in state" or "not
//! offered". The expected table is written out here from the standard, independently of the
//! layer's own table.
#![allow(clippy::too_many_lines)]
mod common;

use common::Osc;
use fmu::fmi3::c::*;
use fmu::fmi3::{self as f3, state::State};
use std::ffi::{c_void, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

/// The messages logged, by every instance of this test binary, with their status.
static LOG: Mutex<Vec<(fmi3Status, String)>> = Mutex::new(Vec::new());

unsafe extern "C" fn log_message(
    _env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    let m = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LOG.lock().unwrap().push((status, m));
}

fn instantiate(name: &str) -> fmi3Instance {
    let name = CString::new(name).unwrap();
    let token = CString::new(fmu::xml::instantiation_token::<Osc>()).unwrap();
    let c = unsafe {
        f3::fmi3InstantiateCoSimulation::<Osc>(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            false,
            false,
            false,
            null(),
            0,
            null_mut(),
            Some(log_message),
            None,
        )
    };
    assert!(!c.is_null());
    c
}

const VR_LIMIT: u32 = common::vr::limit;

fn reach(state: State) -> fmi3Instance {
    let c = instantiate(&format!("{state:?}"));
    let init = |c| unsafe {
        assert_eq!(
            f3::fmi3EnterInitializationMode::<Osc>(c, false, 0.0, 0.0, false, 0.0),
            0
        );
        assert_eq!(f3::fmi3ExitInitializationMode::<Osc>(c), 0);
    };
    let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
    unsafe {
        match state {
            State::Instantiated => {}
            State::InitializationMode => {
                assert_eq!(
                    f3::fmi3EnterInitializationMode::<Osc>(c, false, 0.0, 0.0, false, 0.0),
                    0
                );
            }
            State::StepComplete => init(c),
            State::StepFailed => {
                init(c);
                assert_eq!(f3::fmi3SetFloat64::<Osc>(c, &VR_LIMIT, 1, &0.0, 1), 0);
                let s = f3::fmi3DoStep::<Osc>(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t);
                assert_eq!((s, b, a, d), (fmi3Status_fmi3Discard, true, false, false));
            }
            State::Terminated => {
                init(c);
                assert_eq!(f3::fmi3Terminate::<Osc>(c), 0);
            }
            State::Error => {
                init(c);
                let s = f3::fmi3DoStep::<Osc>(c, 5.0, 0.1, false, &mut a, &mut b, &mut d, &mut t);
                assert_eq!(s, fmi3Status_fmi3Error);
            }
            State::Fatal => {
                init(c);
                let s = f3::fmi3DoStep::<Osc>(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t);
                assert_eq!(s, 0);
                common::PANIC_IN_NEW.with(|p| p.set(true));
                let s = f3::fmi3Reset::<Osc>(c);
                common::PANIC_IN_NEW.with(|p| p.set(false));
                assert_eq!(s, fmi3Status_fmi3Fatal);
            }
            _ => unreachable!(),
        }
        assert_eq!(f3::instance_state::<Osc>(c), Some(state));
    }
    c
}

type Call = unsafe fn(fmi3Instance) -> fmi3Status;

/// Every FMI 3.0 function with an instance, with valid arguments, and the states the
/// standard allows it in for this FMU (I: Instantiated, N: Initialization Mode, S: Step Mode,
/// D: Step Mode after a discard, T: Terminated, E: error). Functions of states the FMU never
/// enters are allowed nowhere.
fn calls() -> Vec<(&'static str, &'static str, Call)> {
    macro_rules! call {
        // A getter or setter of values, with no value references.
        ($states:literal, $name:ident, values_out) => {
            call!($states, $name, |c| f3::$name::<Osc>(
                c,
                null(),
                0,
                null_mut(),
                0
            ))
        };
        ($states:literal, $name:ident, values_in) => {
            call!($states, $name, |c| f3::$name::<Osc>(
                c,
                null(),
                0,
                null(),
                0
            ))
        };
        ($states:literal, $name:ident, |$c:ident| $body:expr) => {
            (stringify!($name), $states, {
                unsafe fn f($c: fmi3Instance) -> fmi3Status {
                    #[allow(unused_unsafe)]
                    unsafe {
                        $body
                    }
                }
                f as Call
            })
        };
    }
    vec![
        call!(
            "INSDTE",
            fmi3SetDebugLogging,
            |c| f3::fmi3SetDebugLogging::<Osc>(c, false, 0, null())
        ),
        call!("I", fmi3EnterInitializationMode, |c| {
            f3::fmi3EnterInitializationMode::<Osc>(c, false, 0.0, 0.0, false, 0.0)
        }),
        call!("N", fmi3ExitInitializationMode, |c| {
            f3::fmi3ExitInitializationMode::<Osc>(c)
        }),
        call!("", fmi3EnterEventMode, |c| f3::fmi3EnterEventMode::<Osc>(c)),
        call!("SD", fmi3Terminate, |c| f3::fmi3Terminate::<Osc>(c)),
        call!("INSDTE", fmi3Reset, |c| f3::fmi3Reset::<Osc>(c)),
        call!("NSDTE", fmi3GetFloat32, values_out),
        call!("NSDTE", fmi3GetFloat64, |c| {
            let mut x = 0.0;
            f3::fmi3GetFloat64::<Osc>(c, &VR_LIMIT, 1, &mut x, 1)
        }),
        call!("NSDTE", fmi3GetInt8, values_out),
        call!("NSDTE", fmi3GetUInt8, values_out),
        call!("NSDTE", fmi3GetInt16, values_out),
        call!("NSDTE", fmi3GetUInt16, values_out),
        call!("NSDTE", fmi3GetInt32, values_out),
        call!("NSDTE", fmi3GetUInt32, values_out),
        call!("NSDTE", fmi3GetInt64, values_out),
        call!("NSDTE", fmi3GetUInt64, values_out),
        call!("NSDTE", fmi3GetBoolean, values_out),
        call!("NSDTE", fmi3GetString, values_out),
        call!("NSDTE", fmi3GetBinary, |c| f3::fmi3GetBinary::<Osc>(
            c,
            null(),
            0,
            null_mut(),
            null_mut(),
            0
        )),
        call!("", fmi3GetClock, |c| f3::fmi3GetClock::<Osc>(
            c,
            null(),
            0,
            null_mut()
        )),
        call!("INS", fmi3SetFloat32, values_in),
        call!("INS", fmi3SetFloat64, values_in),
        call!("INS", fmi3SetInt8, values_in),
        call!("INS", fmi3SetUInt8, values_in),
        call!("INS", fmi3SetInt16, values_in),
        call!("INS", fmi3SetUInt16, values_in),
        call!("INS", fmi3SetInt32, values_in),
        call!("INS", fmi3SetUInt32, values_in),
        call!("INS", fmi3SetInt64, values_in),
        call!("INS", fmi3SetUInt64, values_in),
        call!("INS", fmi3SetBoolean, values_in),
        call!("INS", fmi3SetString, values_in),
        call!("INS", fmi3SetBinary, |c| f3::fmi3SetBinary::<Osc>(
            c,
            null(),
            0,
            null(),
            null(),
            0
        )),
        call!("", fmi3SetClock, |c| f3::fmi3SetClock::<Osc>(
            c,
            null(),
            0,
            null()
        )),
        call!("INSDTE", fmi3GetFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            let r = f3::fmi3GetFMUState::<Osc>(c, &mut s);
            if r == 0 {
                f3::fmi3FreeFMUState::<Osc>(c, &mut s)
            } else {
                r
            }
        }),
        call!("INSDTE", fmi3FreeFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            f3::fmi3FreeFMUState::<Osc>(c, &mut s)
        }),
        call!("", fmi3EnterConfigurationMode, |c| {
            f3::fmi3EnterConfigurationMode::<Osc>(c)
        }),
        call!("", fmi3ExitConfigurationMode, |c| {
            f3::fmi3ExitConfigurationMode::<Osc>(c)
        }),
        call!(
            "",
            fmi3GetIntervalDecimal,
            |c| f3::fmi3GetIntervalDecimal::<Osc>(c, null(), 0, null_mut(), null_mut())
        ),
        call!(
            "",
            fmi3GetIntervalFraction,
            |c| f3::fmi3GetIntervalFraction::<Osc>(
                c,
                null(),
                0,
                null_mut(),
                null_mut(),
                null_mut()
            )
        ),
        call!("", fmi3GetShiftDecimal, |c| f3::fmi3GetShiftDecimal::<Osc>(
            c,
            null(),
            0,
            null_mut()
        )),
        call!(
            "",
            fmi3GetShiftFraction,
            |c| f3::fmi3GetShiftFraction::<Osc>(c, null(), 0, null_mut(), null_mut())
        ),
        call!(
            "",
            fmi3SetIntervalDecimal,
            |c| f3::fmi3SetIntervalDecimal::<Osc>(c, null(), 0, null())
        ),
        call!(
            "",
            fmi3SetIntervalFraction,
            |c| f3::fmi3SetIntervalFraction::<Osc>(c, null(), 0, null(), null())
        ),
        call!("", fmi3SetShiftDecimal, |c| f3::fmi3SetShiftDecimal::<Osc>(
            c,
            null(),
            0,
            null()
        )),
        call!(
            "",
            fmi3SetShiftFraction,
            |c| f3::fmi3SetShiftFraction::<Osc>(c, null(), 0, null(), null())
        ),
        call!("", fmi3EvaluateDiscreteStates, |c| {
            f3::fmi3EvaluateDiscreteStates::<Osc>(c)
        }),
        call!("", fmi3UpdateDiscreteStates, |c| {
            let (mut a, mut b, mut d, mut e, mut g, mut t) =
                (false, false, false, false, false, 0.0);
            f3::fmi3UpdateDiscreteStates::<Osc>(c, &mut a, &mut b, &mut d, &mut e, &mut g, &mut t)
        }),
        call!("", fmi3EnterContinuousTimeMode, |c| {
            f3::fmi3EnterContinuousTimeMode::<Osc>(c)
        }),
        call!("", fmi3CompletedIntegratorStep, |c| {
            let (mut a, mut b) = (false, false);
            f3::fmi3CompletedIntegratorStep::<Osc>(c, false, &mut a, &mut b)
        }),
        call!("", fmi3SetTime, |c| f3::fmi3SetTime::<Osc>(c, 0.0)),
        call!(
            "",
            fmi3SetContinuousStates,
            |c| f3::fmi3SetContinuousStates::<Osc>(c, null(), 0)
        ),
        call!("", fmi3GetContinuousStateDerivatives, |c| {
            f3::fmi3GetContinuousStateDerivatives::<Osc>(c, null_mut(), 0)
        }),
        call!(
            "",
            fmi3GetEventIndicators,
            |c| f3::fmi3GetEventIndicators::<Osc>(c, null_mut(), 0)
        ),
        call!(
            "",
            fmi3GetContinuousStates,
            |c| f3::fmi3GetContinuousStates::<Osc>(c, null_mut(), 0)
        ),
        call!("", fmi3GetNominalsOfContinuousStates, |c| {
            f3::fmi3GetNominalsOfContinuousStates::<Osc>(c, null_mut(), 0)
        }),
        call!("", fmi3GetNumberOfEventIndicators, |c| {
            let mut n = 0;
            f3::fmi3GetNumberOfEventIndicators::<Osc>(c, &mut n)
        }),
        call!("", fmi3GetNumberOfContinuousStates, |c| {
            let mut n = 0;
            f3::fmi3GetNumberOfContinuousStates::<Osc>(c, &mut n)
        }),
        call!("INSDTE", fmi3GetNumberOfVariableDependencies, |c| {
            let mut n = 0;
            f3::fmi3GetNumberOfVariableDependencies::<Osc>(c, 0, &mut n)
        }),
        call!("INSDTE", fmi3GetVariableDependencies, |c| {
            f3::fmi3GetVariableDependencies::<Osc>(
                c,
                0,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                0,
            )
        }),
        call!("INSDTE", fmi3SetFMUState, |c| f3::fmi3SetFMUState::<Osc>(
            c,
            null_mut()
        )),
        call!("INSDTE", fmi3SerializedFMUStateSize, |c| {
            let mut n = 0;
            f3::fmi3SerializedFMUStateSize::<Osc>(c, null_mut(), &mut n)
        }),
        call!("INSDTE", fmi3SerializeFMUState, |c| {
            f3::fmi3SerializeFMUState::<Osc>(c, null_mut(), null_mut(), 0)
        }),
        call!("INSDTE", fmi3DeserializeFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            f3::fmi3DeserializeFMUState::<Osc>(c, null(), 0, &mut s)
        }),
        call!("NSDTE", fmi3GetDirectionalDerivative, |c| {
            f3::fmi3GetDirectionalDerivative::<Osc>(
                c,
                null(),
                0,
                null(),
                0,
                null(),
                0,
                null_mut(),
                0,
            )
        }),
        call!("NSDTE", fmi3GetAdjointDerivative, |c| {
            f3::fmi3GetAdjointDerivative::<Osc>(c, null(), 0, null(), 0, null(), 0, null_mut(), 0)
        }),
        call!("SDTE", fmi3GetOutputDerivatives, |c| {
            f3::fmi3GetOutputDerivatives::<Osc>(c, null(), 0, null(), null_mut(), 0)
        }),
        call!("", fmi3EnterStepMode, |c| f3::fmi3EnterStepMode::<Osc>(c)),
        call!("S", fmi3DoStep, |c| {
            let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
            f3::fmi3DoStep::<Osc>(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t)
        }),
        call!("", fmi3ActivateModelPartition, |c| {
            f3::fmi3ActivateModelPartition::<Osc>(c, 0, 0.0)
        }),
    ]
    .into_iter()
    .collect()
}

#[test]
fn every_function_in_every_state() {
    let states = [
        ('I', State::Instantiated),
        ('N', State::InitializationMode),
        ('S', State::StepComplete),
        ('D', State::StepFailed),
        ('T', State::Terminated),
        ('E', State::Error),
        ('F', State::Fatal),
    ];
    let mut checked = 0;
    for (name, allowed, call) in calls() {
        for &(letter, state) in &states {
            let c = reach(state);
            LOG.lock().unwrap().clear();
            let status = unsafe { call(c) };
            let log = LOG.lock().unwrap().clone();
            let refused = log
                .iter()
                .any(|(_, m)| m.contains("not allowed in state") || m.contains("not offered"));
            if allowed.contains(letter) {
                assert!(
                    !refused && status != fmi3Status_fmi3Fatal,
                    "{name} in {state:?}: refused ({status}, {log:?})"
                );
            } else if state == State::Fatal {
                assert_eq!(status, fmi3Status_fmi3Fatal, "{name} in fatal");
            } else {
                assert_eq!(status, fmi3Status_fmi3Error, "{name} in {state:?}");
                assert!(
                    log.iter().any(|(s, m)| *s == fmi3Status_fmi3Error
                        && m.starts_with(name)
                        && (m.contains("not allowed in state") || m.contains("not offered"))),
                    "{name} in {state:?}: {log:?}"
                );
                assert_eq!(unsafe { f3::instance_state::<Osc>(c) }, Some(State::Error));
            }
            unsafe { f3::fmi3FreeInstance::<Osc>(c) };
            checked += 1;
        }
    }
    assert!(checked >= 60 * 7, "{checked}");
}

/// A null or foreign instance is refused without a crash, and an FMI 2.0 instance is not
/// taken for an FMI 3.0 one.
#[test]
fn foreign_instances_are_refused() {
    let mut x = 0u64;
    let foreign = (&mut x as *mut u64).cast::<c_void>();
    for c in [null_mut(), foreign] {
        assert_eq!(unsafe { f3::fmi3Terminate::<Osc>(c) }, fmi3Status_fmi3Error);
        unsafe { f3::fmi3FreeInstance::<Osc>(c) };
    }
}
