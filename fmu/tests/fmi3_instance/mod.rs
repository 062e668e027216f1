//! FMI 3.0 instances of a test model through the layer's generic functions, in any state of
//! either interface, with a logger that keeps every message.
#![allow(dead_code)]

use super::common::{vr, PANIC_IN_NEW};
use fmu::fmi3::c::*;
use fmu::state::Interface;
use fmu::Model;
use fmu::{fmi3 as f3, state::State};
use std::cell::RefCell;
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

thread_local! {
    /// The messages logged on this thread, with their status: per thread, as `cargo test` runs
    /// the tests of one binary in parallel threads and the layer logs on the calling thread.
    static LOG: RefCell<Vec<(fmi3Status, String)>> = const { RefCell::new(Vec::new()) };
}

unsafe extern "C" fn log_message(
    _env: fmi3InstanceEnvironment,
    status: fmi3Status,
    _category: fmi3String,
    message: fmi3String,
) {
    let m = unsafe { CStr::from_ptr(message) }
        .to_string_lossy()
        .into_owned();
    LOG.with_borrow_mut(|log| log.push((status, m)));
}

/// The messages logged since the last call, which clears them.
pub fn take_log() -> Vec<(fmi3Status, String)> {
    LOG.take()
}

/// An instance of `M` for `interface` (NULL if refused), with `token` as instantiation token.
pub fn instantiate_with<M: Model>(interface: Interface, name: &str, token: &str) -> fmi3Instance {
    let name = CString::new(name).unwrap();
    let token = CString::new(token).unwrap();
    unsafe {
        match interface {
            Interface::CoSimulation => f3::fmi3InstantiateCoSimulation::<M>(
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
            ),
            Interface::ModelExchange => f3::fmi3InstantiateModelExchange::<M>(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                null_mut(),
                Some(log_message),
            ),
        }
    }
}

/// An instance of `M` for `interface`.
pub fn instantiate<M: Model>(interface: Interface, name: &str) -> fmi3Instance {
    let c = instantiate_with::<M>(interface, name, &fmu::xml::instantiation_token::<M>());
    assert!(!c.is_null(), "{:?}", take_log());
    c
}

/// An instance of `M` for `interface` in `state` (stepFailed: of the oscillator, whose
/// `limit` makes it discard), its log cleared.
pub fn reach<M: Model>(interface: Interface, state: State) -> fmi3Instance {
    let c = instantiate::<M>(interface, &format!("{state:?}"));
    let enter = |c| unsafe {
        assert_eq!(
            f3::fmi3EnterInitializationMode::<M>(c, false, 0.0, 0.0, false, 0.0),
            0
        );
    };
    let init = |c| unsafe {
        enter(c);
        assert_eq!(f3::fmi3ExitInitializationMode::<M>(c), 0);
    };
    let (mut a, mut b, mut d, mut t) = (false, false, false, 0.0);
    unsafe {
        match state {
            State::Instantiated => {}
            State::InitializationMode => enter(c),
            State::ReadyToStep | State::EventMode => init(c),
            State::ContinuousTimeMode => {
                init(c);
                assert_eq!(f3::fmi3EnterContinuousTimeMode::<M>(c), 0);
            }
            State::StepDiscarded => {
                init(c);
                assert_eq!(f3::fmi3SetFloat64::<M>(c, &vr::limit, 1, &0.0, 1), 0);
                let s = f3::fmi3DoStep::<M>(c, 0.0, 0.1, false, &mut a, &mut b, &mut d, &mut t);
                assert_eq!((s, b, a, d), (fmi3Status_fmi3Discard, true, false, false));
            }
            State::Terminated => {
                init(c);
                assert_eq!(f3::fmi3Terminate::<M>(c), 0);
            }
            State::Error => {
                init(c);
                let s = match interface {
                    Interface::CoSimulation => {
                        f3::fmi3DoStep::<M>(c, 5.0, 0.1, false, &mut a, &mut b, &mut d, &mut t)
                    }
                    Interface::ModelExchange => {
                        assert_eq!(f3::fmi3EnterContinuousTimeMode::<M>(c), 0);
                        f3::fmi3SetTime::<M>(c, f64::NAN)
                    }
                };
                assert_eq!(s, fmi3Status_fmi3Error);
            }
            State::Fatal => {
                init(c);
                PANIC_IN_NEW.with(|p| p.set(true));
                let s = f3::fmi3Reset::<M>(c);
                PANIC_IN_NEW.with(|p| p.set(false));
                assert_eq!(s, fmi3Status_fmi3Fatal);
            }
        }
        assert_eq!(f3::instance_state::<M>(c), Some(state));
    }
    take_log();
    c
}
