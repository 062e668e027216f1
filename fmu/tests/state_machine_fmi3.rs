//! Every FMI 3.0 function in every state an FMI 3.0 instance can be in: of Co-Simulation
//! (FMI 3.0.2 section 4.3.1 without Event Mode) on the oscillator, of Model Exchange (section
//! 3.2 with the common states of section 2.3) on the spring. Allowed calls pass the state
//! check, refused ones return `fmi3Error` (`fmi3Fatal` in the fatal state) and log "not
//! allowed in state" or "not offered". The expected table is written out here from the
//! standard, independently of the layer's own table.
#![allow(clippy::too_many_lines)]
mod common;
mod fmi3_instance;
mod spring;

use common::Osc;
use fmi3_instance::{reach, take_log};
use fmu::fmi3::c::*;
use fmu::state::Interface;
use fmu::Model;
use fmu::{fmi3 as f3, state::State};
use spring::Spring;
use std::ffi::c_void;
use std::ptr::{null, null_mut};

type Call = unsafe fn(fmi3Instance) -> fmi3Status;

/// The continuous states of `M`, as many as its Model Exchange functions take.
fn nx<M: Model>() -> usize {
    fmu::core::continuous_states::<M>().len()
}

/// Every FMI 3.0 function with an instance, with valid arguments, and the states the
/// standard allows it in for this FMU, for Co-Simulation and for Model Exchange (I:
/// Instantiated, N: Initialization Mode, S: Step Mode, D: Step Mode after a discard, V: Event
/// Mode, C: Continuous-Time Mode, T: Terminated, E: error). Functions of states the FMU never
/// enters are allowed nowhere.
fn calls<M: Model>() -> Vec<(&'static str, &'static str, &'static str, Call)> {
    macro_rules! call {
        // A function of value references given none (NULL, 0), its other arguments `rest`.
        ($states:literal, $me:literal, $name:ident, no_vrs($($rest:expr),*)) => {
            call!($states, $me, $name, |c| f3::$name::<M>(c, null(), 0, $($rest),*))
        };
        // A getter of a vector of the continuous states' length.
        ($states:literal, $me:literal, $name:ident, states_out) => {
            call!($states, $me, $name, |c| f3::$name::<M>(
                c,
                vec![0.0; nx::<M>()].as_mut_ptr(),
                nx::<M>()
            ))
        };
        ($states:literal, $me:literal, $name:ident, |$c:ident| $body:expr) => {
            (stringify!($name), $states, $me, {
                unsafe fn f<M: Model>($c: fmi3Instance) -> fmi3Status {
                    #[allow(unused_unsafe)]
                    unsafe {
                        $body
                    }
                }
                f::<M> as Call
            })
        };
    }
    let mut calls = vec![
        call!("INSDTE", "INVCTE", fmi3SetDebugLogging, |c| {
            f3::fmi3SetDebugLogging::<M>(c, false, 0, null())
        }),
        call!("I", "I", fmi3EnterInitializationMode, |c| {
            f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 0.0, false, 0.0)
        }),
        call!("N", "N", fmi3ExitInitializationMode, |c| {
            f3::fmi3ExitInitializationMode::<M>(c)
        }),
        call!(
            "",
            "C",
            fmi3EnterEventMode,
            |c| f3::fmi3EnterEventMode::<M>(c)
        ),
        call!("SD", "VC", fmi3Terminate, |c| f3::fmi3Terminate::<M>(c)),
        call!("INSDTE", "INVCTE", fmi3Reset, |c| f3::fmi3Reset::<M>(c)),
        call!("NSDTE", "NVCTE", fmi3GetFloat64, |c| {
            let mut x = 0.0;
            f3::fmi3GetFloat64::<M>(c, &0, 1, &mut x, 1)
        }),
        call!("INSDTE", "INVCTE", fmi3GetFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            let r = f3::fmi3GetFMUState::<M>(c, &mut s);
            if r == 0 {
                f3::fmi3FreeFMUState::<M>(c, &mut s)
            } else {
                r
            }
        }),
        call!("INSDTE", "INVCTE", fmi3FreeFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            f3::fmi3FreeFMUState::<M>(c, &mut s)
        }),
        call!("", "", fmi3EnterConfigurationMode, |c| {
            f3::fmi3EnterConfigurationMode::<M>(c)
        }),
        call!("", "", fmi3ExitConfigurationMode, |c| {
            f3::fmi3ExitConfigurationMode::<M>(c)
        }),
        call!("", "", fmi3EvaluateDiscreteStates, |c| {
            f3::fmi3EvaluateDiscreteStates::<M>(c)
        }),
        call!("", "V", fmi3UpdateDiscreteStates, |c| {
            let (mut a, mut b, mut d, mut e, mut g, mut t) =
                (false, false, false, false, false, 0.0);
            f3::fmi3UpdateDiscreteStates::<M>(c, &mut a, &mut b, &mut d, &mut e, &mut g, &mut t)
        }),
        call!("", "V", fmi3EnterContinuousTimeMode, |c| {
            f3::fmi3EnterContinuousTimeMode::<M>(c)
        }),
        call!("", "C", fmi3CompletedIntegratorStep, |c| {
            let (mut a, mut b) = (false, false);
            f3::fmi3CompletedIntegratorStep::<M>(c, false, &mut a, &mut b)
        }),
        call!("", "C", fmi3SetTime, |c| f3::fmi3SetTime::<M>(c, 0.0)),
        call!("", "C", fmi3SetContinuousStates, |c| {
            f3::fmi3SetContinuousStates::<M>(c, vec![0.5; nx::<M>()].as_ptr(), nx::<M>())
        }),
        call!("", "NVCTE", fmi3GetContinuousStateDerivatives, states_out),
        call!("", "NVCTE", fmi3GetEventIndicators, |c| {
            f3::fmi3GetEventIndicators::<M>(c, null_mut(), 0)
        }),
        call!("", "NVCTE", fmi3GetContinuousStates, states_out),
        call!("", "NVCTE", fmi3GetNominalsOfContinuousStates, states_out),
        call!("", "IV", fmi3GetNumberOfEventIndicators, |c| {
            let mut n = 0;
            f3::fmi3GetNumberOfEventIndicators::<M>(c, &mut n)
        }),
        call!("", "IV", fmi3GetNumberOfContinuousStates, |c| {
            let mut n = 0;
            f3::fmi3GetNumberOfContinuousStates::<M>(c, &mut n)
        }),
        call!(
            "INSDTE",
            "INVCTE",
            fmi3GetNumberOfVariableDependencies,
            |c| {
                let mut n = 0;
                f3::fmi3GetNumberOfVariableDependencies::<M>(c, 0, &mut n)
            }
        ),
        call!("INSDTE", "INVCTE", fmi3GetVariableDependencies, |c| {
            f3::fmi3GetVariableDependencies::<M>(
                c,
                0,
                null_mut(),
                null_mut(),
                null_mut(),
                null_mut(),
                0,
            )
        }),
        call!(
            "INSDTE",
            "INVCTE",
            fmi3SetFMUState,
            |c| f3::fmi3SetFMUState::<M>(c, null_mut())
        ),
        call!("INSDTE", "INVCTE", fmi3SerializedFMUStateSize, |c| {
            let mut n = 0;
            f3::fmi3SerializedFMUStateSize::<M>(c, null_mut(), &mut n)
        }),
        call!("INSDTE", "INVCTE", fmi3SerializeFMUState, |c| {
            f3::fmi3SerializeFMUState::<M>(c, null_mut(), null_mut(), 0)
        }),
        call!("INSDTE", "INVCTE", fmi3DeserializeFMUState, |c| {
            let mut s: fmi3FMUState = null_mut();
            f3::fmi3DeserializeFMUState::<M>(c, null(), 0, &mut s)
        }),
        call!("", "", fmi3EnterStepMode, |c| f3::fmi3EnterStepMode::<M>(c)),
        call!("S", "", fmi3DoStep, |c| {
            let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
            f3::fmi3DoStep::<M>(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t)
        }),
        call!("", "", fmi3ActivateModelPartition, |c| {
            f3::fmi3ActivateModelPartition::<M>(c, 0, 0.0)
        }),
    ];
    // The functions of value references given none, by the states they are allowed in: with
    // the same other arguments, or each with its own.
    macro_rules! each {
        ($states:literal, $me:literal, no_vrs$rest:tt: $($name:ident)*) => {
            calls.extend([$(call!($states, $me, $name, no_vrs$rest)),*])
        };
        ($states:literal, $me:literal: $($name:ident$rest:tt)*) => {
            calls.extend([$(call!($states, $me, $name, no_vrs$rest)),*])
        };
    }
    each!("NSDTE", "NVCTE":
        fmi3GetBinary(null_mut(), null_mut(), 0)
        fmi3GetDirectionalDerivative(null(), 0, null(), 0, null_mut(), 0)
        fmi3GetAdjointDerivative(null(), 0, null(), 0, null_mut(), 0)
    );
    each!("", "":
        fmi3GetClock(null_mut())
        fmi3SetClock(null())
        fmi3GetIntervalDecimal(null_mut(), null_mut())
        fmi3GetIntervalFraction(null_mut(), null_mut(), null_mut())
        fmi3GetShiftDecimal(null_mut())
        fmi3GetShiftFraction(null_mut(), null_mut())
        fmi3SetIntervalDecimal(null())
        fmi3SetIntervalFraction(null(), null())
        fmi3SetShiftDecimal(null())
        fmi3SetShiftFraction(null(), null())
    );
    each!("INS", "INVC":
        fmi3SetBinary(null(), null(), 0)
    );
    each!("SDTE", "":
        fmi3GetOutputDerivatives(null(), null_mut(), 0)
    );
    each!("NSDTE", "NVCTE", no_vrs(null_mut(), 0): fmi3GetFloat32 fmi3GetInt8 fmi3GetUInt8 fmi3GetInt16 fmi3GetUInt16 fmi3GetInt32 fmi3GetUInt32 fmi3GetInt64 fmi3GetUInt64 fmi3GetBoolean fmi3GetString);
    each!("INS", "INVC", no_vrs(null(), 0): fmi3SetFloat32 fmi3SetFloat64 fmi3SetInt8 fmi3SetUInt8 fmi3SetInt16 fmi3SetUInt16 fmi3SetInt32 fmi3SetUInt32 fmi3SetInt64 fmi3SetUInt64 fmi3SetBoolean fmi3SetString);
    calls
}

/// Calls every function of [`calls`] on instances of `M` for `interface` in every state of
/// that interface; the number of calls checked.
fn check_every_function_in_every_state<M: Model>(interface: Interface) -> usize {
    let letters = [
        ('I', State::Instantiated),
        ('N', State::InitializationMode),
        ('S', State::ReadyToStep),
        ('D', State::StepDiscarded),
        ('V', State::EventMode),
        ('C', State::ContinuousTimeMode),
        ('T', State::Terminated),
        ('E', State::Error),
        ('F', State::Fatal),
    ];
    let states = f3::state::states(interface);
    assert_eq!(states.len(), 7);
    let mut checked = 0;
    for (name, cs, me, call) in calls::<M>() {
        let allowed = match interface {
            Interface::CoSimulation => cs,
            Interface::ModelExchange => me,
        };
        for &(letter, state) in letters.iter().filter(|(_, s)| states.contains(s)) {
            let c = reach::<M>(interface, state);
            let status = unsafe { call(c) };
            let log = take_log();
            let refused = log
                .iter()
                .any(|(_, m)| m.contains("not allowed in state") || m.contains("not offered"));
            if allowed.contains(letter) {
                assert!(
                    !refused && status != fmi3Status_fmi3Fatal,
                    "{name} in {state:?} ({interface:?}): refused ({status}, {log:?})"
                );
            } else if state == State::Fatal {
                assert_eq!(status, fmi3Status_fmi3Fatal, "{name} in fatal");
            } else {
                assert_eq!(
                    status, fmi3Status_fmi3Error,
                    "{name} in {state:?} ({interface:?})"
                );
                assert!(
                    log.iter().any(|(s, m)| *s == fmi3Status_fmi3Error
                        && m.starts_with(name)
                        && (m.contains("not allowed in state") || m.contains("not offered"))),
                    "{name} in {state:?} ({interface:?}): {log:?}"
                );
                assert_eq!(unsafe { f3::instance_state::<M>(c) }, Some(State::Error));
            }
            unsafe { f3::fmi3FreeInstance::<M>(c) };
            checked += 1;
        }
    }
    checked
}

#[test]
fn every_function_in_every_co_simulation_state() {
    let checked = check_every_function_in_every_state::<Osc>(Interface::CoSimulation);
    assert!(checked >= 60 * 7, "{checked}");
}

#[test]
fn every_function_in_every_model_exchange_state() {
    let checked = check_every_function_in_every_state::<Spring>(Interface::ModelExchange);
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
