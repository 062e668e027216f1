//! The FMU states an instance keeps, for either FMI version: the FMU only ever sees NULL or a
//! live state of the very instance it is called with, named by a [`StateId`]. Both versions'
//! FMU-state functions have the same C shape (`fmi2FMUstate` and `fmi3FMUState` are both
//! `void *`), so one implementation of [`FmuStates`] serves both.

use std::cell::RefCell;
use std::os::raw::c_void;
use std::ptr::null_mut;

/// One of the FMU states an instance keeps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StateId(pub(crate) usize);

/// The `FMUState*` argument of a call.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateArg {
    /// The pointer itself is NULL.
    Null,
    /// A pointer to a NULL FMU state (a new state, for the calls that make one).
    New,
    /// A pointer to this live state.
    Live(StateId),
}

/// The live FMU states of one instance; NULL where one was freed.
#[derive(Default)]
pub(crate) struct States(RefCell<Vec<*mut c_void>>);

impl States {
    pub(crate) fn live(&self, id: StateId) -> *mut c_void {
        let p = self.0.borrow().get(id.0).copied().unwrap_or(null_mut());
        assert!(!p.is_null(), "{id:?} is not a live FMU state of this instance");
        p
    }

    /// `id` as the pointer a call takes (NULL for `None`).
    pub(crate) fn pointer(&self, id: Option<StateId>) -> *mut c_void {
        id.map_or(null_mut(), |id| self.live(id))
    }

    pub(crate) fn keep(&self, p: *mut c_void) -> StateId {
        let mut states = self.0.borrow_mut();
        let free = states.iter().position(|q| q.is_null());
        let i = free.unwrap_or_else(|| {
            states.push(null_mut());
            states.len() - 1
        });
        states[i] = p;
        StateId(i)
    }

    /// Calls `f` with the `FMUState*` of `arg`; then keeps what the FMU left there: the state
    /// it names, if any (a `Live` state the FMU moved or cleared is no longer kept under its
    /// old id).
    pub(crate) fn with_arg(
        &self, arg: StateArg, f: impl FnOnce(*mut *mut c_void) -> u32,
    ) -> (u32, Option<StateId>) {
        let before = match arg {
            StateArg::Null => return (f(null_mut()), None),
            StateArg::New => null_mut(),
            StateArg::Live(id) => self.live(id),
        };
        let mut p = before;
        let status = f(&mut p);
        if let StateArg::Live(id) = arg {
            if p == before {
                return (status, Some(id));
            }
            self.0.borrow_mut()[id.0] = null_mut();
        }
        (status, (!p.is_null()).then(|| self.keep(p)))
    }
}

/// The FMU-state calls of an instance of either version, under one name each, so that the
/// reliability harness and the tests drive both with one code: `fmi2GetFMUstate` /
/// `fmi3GetFMUState` and so on, the state pointers as [`StateArg`] and [`StateId`].
pub trait FmuStates {
    /// The status and the state the pointer names afterwards.
    fn get_fmu_state(&self, arg: StateArg) -> (u32, Option<StateId>);
    /// Of NULL or a live state.
    fn set_fmu_state(&self, state: Option<StateId>) -> u32;
    /// The status and whether the pointer is NULL afterwards (the state, if it was one, then
    /// no longer kept).
    fn free_fmu_state(&self, arg: StateArg) -> (u32, bool);
    fn serialized_fmu_state_size(&self, state: Option<StateId>, size: Option<&mut usize>) -> u32;
    /// Into the first `n` bytes of `buffer` (NULL for `None`).
    fn serialize_fmu_state(&self, s: Option<StateId>, n: usize, buffer: Option<&mut [u8]>) -> u32;
    /// Of the first `n` bytes of `bytes` (NULL for `None`).
    fn deserialize_fmu_state(
        &self, bytes: Option<&[u8]>, n: usize, arg: StateArg,
    ) -> (u32, Option<StateId>);
}
