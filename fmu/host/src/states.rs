//! The FMU states an instance keeps, for either FMI version: the FMU only ever sees NULL or a
//! live state of the very instance it is called with, named by a [`StateId`]. Both versions'
//! FMU-state functions have the same C shape (`fmi2FMUstate` and `fmi3FMUState` are both
//! `void *`), so one macro writes both instances' calls of them.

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
        assert!(
            !p.is_null(),
            "{id:?} is not a live FMU state of this instance"
        );
        p
    }

    /// `id` as the pointer a call takes (NULL for `None`).
    pub(crate) fn pointer(&self, id: Option<StateId>) -> *mut c_void {
        id.map_or(null_mut(), |id| self.live(id))
    }

    pub(crate) fn keep(&self, p: *mut c_void) -> StateId {
        let mut states = self.0.borrow_mut();
        if let Some(i) = states.iter().position(|q| q.is_null()) {
            states[i] = p;
            StateId(i)
        } else {
            states.push(p);
            StateId(states.len() - 1)
        }
    }

    /// Calls `f` with the `FMUState*` of `arg`; then keeps what the FMU left there: the state
    /// it names, if any (a `Live` state the FMU moved or cleared is no longer kept under its
    /// old id).
    pub(crate) fn with_arg(
        &self,
        arg: StateArg,
        f: impl FnOnce(*mut *mut c_void) -> u32,
    ) -> (u32, Option<StateId>) {
        match arg {
            StateArg::Null => (f(null_mut()), None),
            StateArg::New => {
                let mut p = null_mut();
                let status = f(&mut p);
                (status, (!p.is_null()).then(|| self.keep(p)))
            }
            StateArg::Live(id) => {
                let before = self.live(id);
                let mut p = before;
                let status = f(&mut p);
                if p == before {
                    return (status, Some(id));
                }
                self.0.borrow_mut()[id.0] = null_mut();
                (status, (!p.is_null()).then(|| self.keep(p)))
            }
        }
    }
}

/// The FMU-state calls of an instance of either version, under one name each, so that the
/// reliability harness drives both with one code.
pub trait FmuStates {
    /// `fmi2GetFMUstate` / `fmi3GetFMUState`: the status and the state the pointer names
    /// afterwards.
    fn get_fmu_state(&self, arg: StateArg) -> (u32, Option<StateId>);
    /// `fmi2SetFMUstate` / `fmi3SetFMUState` of NULL or a live state.
    fn set_fmu_state(&self, state: Option<StateId>) -> u32;
    /// `fmi2FreeFMUstate` / `fmi3FreeFMUState`: the status and whether the pointer is NULL
    /// afterwards (the state, if it was one, then no longer kept).
    fn free_fmu_state(&self, arg: StateArg) -> (u32, bool);
    /// `fmi2SerializedFMUstateSize` / `fmi3SerializedFMUStateSize`.
    fn serialized_fmu_state_size(&self, state: Option<StateId>, size: Option<&mut usize>) -> u32;
    /// `fmi2SerializeFMUstate` / `fmi3SerializeFMUState` into the first `n` bytes of `buffer`
    /// (NULL for `None`).
    fn serialize_fmu_state(
        &self,
        state: Option<StateId>,
        n: usize,
        buffer: Option<&mut [u8]>,
    ) -> u32;
    /// `fmi2DeSerializeFMUstate` / `fmi3DeserializeFMUState` of the first `n` bytes of `bytes`
    /// (NULL for `None`).
    fn deserialize_fmu_state(
        &self,
        bytes: Option<&[u8]>,
        n: usize,
        arg: StateArg,
    ) -> (u32, Option<StateId>);
}

/// The FMU-state calls of `$instance` (whose table is `self.f`, its handle `self.c`, its
/// [`States`] `self.states`) by their C names, and [`FmuStates`] by them.
macro_rules! fmu_state_calls {
    ($instance:ident: $get:ident, $set:ident, $free:ident, $size:ident, $serialize:ident, $deserialize:ident) => {
        #[allow(non_snake_case)]
        impl $instance<'_> {
            #[doc = concat!("`", stringify!($get), "`: see [`FmuStates::get_fmu_state`].")]
            pub fn $get(&self, arg: crate::StateArg) -> (u32, Option<crate::StateId>) {
                let f = self.f.$get;
                // SAFETY: NULL, or a pointer to NULL or to a live state of this instance.
                self.states.with_arg(arg, |p| unsafe { f(self.c, p) })
            }

            #[doc = concat!("`", stringify!($set), "` of NULL or a live state.")]
            pub fn $set(&self, state: Option<crate::StateId>) -> u32 {
                // SAFETY: NULL or a live state of this instance.
                unsafe { (self.f.$set)(self.c, self.states.pointer(state)) }
            }

            #[doc = concat!("`", stringify!($free), "`: see [`FmuStates::free_fmu_state`].")]
            pub fn $free(&self, arg: crate::StateArg) -> (u32, bool) {
                let f = self.f.$free;
                // SAFETY: as for the get call.
                let (status, left) = self.states.with_arg(arg, |p| unsafe { f(self.c, p) });
                (status, left.is_none())
            }

            pub fn $size(&self, state: Option<crate::StateId>, size: Option<&mut usize>) -> u32 {
                let p = self.states.pointer(state);
                // SAFETY: NULL or a live state; NULL or a valid out-pointer.
                unsafe { (self.f.$size)(self.c, p, crate::args::out(size)) }
            }

            #[doc = concat!("`", stringify!($serialize), "` into the first `n` bytes of `buffer` (NULL for `None`).")]
            pub fn $serialize(&self, state: Option<crate::StateId>, n: usize, buffer: Option<&mut [u8]>) -> u32 {
                let p = self.states.pointer(state);
                let buffer = crate::args::array_mut(buffer, n, "serializedState").cast();
                // SAFETY: NULL or a live state; NULL or `n` writable bytes.
                unsafe { (self.f.$serialize)(self.c, p, buffer, n) }
            }

            #[doc = concat!("`", stringify!($deserialize), "` of the first `n` bytes of `bytes` (NULL for `None`).")]
            pub fn $deserialize(
                &self,
                bytes: Option<&[u8]>,
                n: usize,
                arg: crate::StateArg,
            ) -> (u32, Option<crate::StateId>) {
                let bytes = crate::args::array(bytes, n, "serializedState").cast();
                let f = self.f.$deserialize;
                // SAFETY: NULL or `n` readable bytes; the state pointer as for the get call.
                self.states.with_arg(arg, |p| unsafe { f(self.c, bytes, n, p) })
            }
        }

        impl crate::FmuStates for $instance<'_> {
            fn get_fmu_state(&self, arg: crate::StateArg) -> (u32, Option<crate::StateId>) {
                self.$get(arg)
            }
            fn set_fmu_state(&self, state: Option<crate::StateId>) -> u32 {
                self.$set(state)
            }
            fn free_fmu_state(&self, arg: crate::StateArg) -> (u32, bool) {
                self.$free(arg)
            }
            fn serialized_fmu_state_size(&self, state: Option<crate::StateId>, size: Option<&mut usize>) -> u32 {
                self.$size(state, size)
            }
            fn serialize_fmu_state(&self, state: Option<crate::StateId>, n: usize, buffer: Option<&mut [u8]>) -> u32 {
                self.$serialize(state, n, buffer)
            }
            fn deserialize_fmu_state(&self, bytes: Option<&[u8]>, n: usize, arg: crate::StateArg) -> (u32, Option<crate::StateId>) {
                self.$deserialize(bytes, n, arg)
            }
        }
    };
}
pub(crate) use fmu_state_calls;
