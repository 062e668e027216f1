//! Every FMI function the harness and the tests make by its C name, on an [`Instance`] or an
//! [`Instance3`], with the pointer arguments a misuse test needs, made safe as follows:
//!
//! - An array is `Option<&[T]>` ([`In`], [`Mut`]) with its length given apart: `None` passes
//!   NULL (with any length), `Some(a)` needs the length to be at most `a.len()` (checked: a
//!   panic otherwise), so the FMU is never told an array has more elements than it has.
//! - An out-argument is `Option<&mut T>` ([`Out`]): `None` passes NULL.
//! - FMU states are kept by the instance and named by [`StateId`]: the FMU only ever sees NULL or
//!   a live state of this very instance ([`StateArg`]).
//! - [`crate::Handle::null`] is an instance whose every call passes NULL as the instance.
//!
//! What is left to trust is the FMU: that it checks the NULLs the standard forbids, as the
//! FMUs of this project do (the tests say so), and otherwise keeps to the standard.

#![allow(non_snake_case)]

use crate::args::{out, ptr, ptr_mut, strings, text, In, Mut, Out};
use crate::instance::{Instance, Instance3};
use crate::states::{FmuStates, StateArg, StateId};
use fmu::c::{fmi2Boolean, fmi2EventInfo, fmi2String};
use std::ffi::CStr;
use std::ptr::{null, null_mut};

/// The four arrays of `fmi3GetVariableDependencies`.
pub type Dependencies<'a> = (Mut<'a, usize>, Mut<'a, u32>, Mut<'a, usize>, Mut<'a, u32>);

/// `no_arguments: [names]`, then `name(parameters) = arguments after the instance;`: the safe
/// call `name` of the table's function `name`, each argument made of the parameters by [`ptr`],
/// [`ptr_mut`] and [`out`] (`no_arguments`: no argument but the instance).
macro_rules! calls {
    ($ty:ident, no_arguments: [$($plain:ident)*]
     $($name:ident($($p:tt: $t:ty),*) = $($a:expr),*;)*) => {
        impl $ty<'_> {
            $( calls!(@ $plain() = ); )*
            $( calls!(@ $name($($p: $t),*) = $($a),*); )*
        }
    };
    (@ $name:ident($($p:tt: $t:ty),*) = $($a:expr),*) => {
        #[inline]
        pub fn $name(&self, $($p: $t),*) -> u32 {
            // SAFETY: each array is NULL or has the elements the FMU is told, each out-pointer
            // NULL or valid (see the module documentation); `c` is NULL or a live instance.
            unsafe { (self.f.$name)(self.c, $($a),*) }
        }
    };
}

/// [`calls!`] with the calls of the same C shape in both versions, each labelled with what it
/// does (`boolean`: the version's boolean type; `reads`: reads of `n` reals).
macro_rules! both {
    ($ty:ident, boolean: $b:ty, logging: $logging:ident, experiment: $experiment:ident,
     completed: $completed:ident, time: $time:ident, states: $states:ident,
     reads: [$($read:ident)*], $($rest:tt)*) => { calls! { $ty, $($rest)*
        $logging(on: $b, n: usize, c: In<Option<&CStr>>) = on, n, ptr(strings(c).as_deref(), n);
        $experiment(td: $b, tol: f64, t: f64, sd: $b, s: f64) = td, tol, t, sd, s;
        $completed(p: $b, e: Out<$b>, t: Out<$b>) = p, out(e), out(t);
        $time(time: f64) = time;
        $states(x: In<f64>, n: usize) = ptr(x, n), n;
        $( $read(x: Mut<f64>, n: usize) = ptr_mut(x, n), n; )*
    } };
}

both! { Instance, boolean: fmi2Boolean, logging: fmi2SetDebugLogging,
    experiment: fmi2SetupExperiment, completed: fmi2CompletedIntegratorStep, time: fmi2SetTime,
    states: fmi2SetContinuousStates, reads: [fmi2GetDerivatives fmi2GetEventIndicators
    fmi2GetContinuousStates fmi2GetNominalsOfContinuousStates], no_arguments: [fmi2Terminate
    fmi2EnterInitializationMode fmi2ExitInitializationMode fmi2Reset fmi2CancelStep
    fmi2EnterEventMode fmi2EnterContinuousTimeMode]
    fmi2NewDiscreteStates(info: Out<fmi2EventInfo>) = out(info);
    fmi2DoStep(t: f64, h: f64, no_prior: fmi2Boolean) = t, h, no_prior;
    fmi2GetReal(vr: In<u32>, n: usize, v: Mut<f64>) = ptr(vr, n), n, ptr_mut(v, n);
    fmi2SetReal(vr: In<u32>, n: usize, v: In<f64>) = ptr(vr, n), n, ptr(v, n);
    fmi2GetInteger(vr: In<u32>, n: usize, v: Mut<i32>) = ptr(vr, n), n, ptr_mut(v, n);
    fmi2SetInteger(vr: In<u32>, n: usize, v: In<i32>) = ptr(vr, n), n, ptr(v, n);
    fmi2GetBoolean(vr: In<u32>, n: usize, v: Mut<fmi2Boolean>) = ptr(vr, n), n, ptr_mut(v, n);
    fmi2SetBoolean(vr: In<u32>, n: usize, v: In<fmi2Boolean>) = ptr(vr, n), n, ptr(v, n);
    fmi2SetString(vr: In<u32>, n: usize, v: In<Option<&CStr>>) =
        ptr(vr, n), n, ptr(strings(v).as_deref(), n);
    fmi2GetDirectionalDerivative(u: In<u32>, nu: usize, k: In<u32>, nk: usize, dk: In<f64>,
        du: Mut<f64>) = ptr(u, nu), nu, ptr(k, nk), nk, ptr(dk, nk), ptr_mut(du, nu);
    fmi2SetRealInputDerivatives(vr: In<u32>, n: usize, order: In<i32>, v: In<f64>) =
        ptr(vr, n), n, ptr(order, n), ptr(v, n);
    fmi2GetRealOutputDerivatives(vr: In<u32>, n: usize, order: In<i32>, v: Mut<f64>) =
        ptr(vr, n), n, ptr(order, n), ptr_mut(v, n);
    fmi2GetStatus(kind: u32, v: Out<u32>) = kind, out(v);
    fmi2GetRealStatus(kind: u32, v: Out<f64>) = kind, out(v);
    fmi2GetIntegerStatus(kind: u32, v: Out<i32>) = kind, out(v);
    fmi2GetBooleanStatus(kind: u32, v: Out<fmi2Boolean>) = kind, out(v);
}

both! { Instance3, boolean: bool, logging: fmi3SetDebugLogging,
    experiment: fmi3EnterInitializationMode, completed: fmi3CompletedIntegratorStep,
    time: fmi3SetTime, states: fmi3SetContinuousStates, reads: [fmi3GetEventIndicators
    fmi3GetContinuousStateDerivatives fmi3GetContinuousStates fmi3GetNominalsOfContinuousStates],
    no_arguments: [fmi3ExitInitializationMode fmi3EnterEventMode fmi3Terminate fmi3Reset
    fmi3EnterConfigurationMode fmi3ExitConfigurationMode fmi3EvaluateDiscreteStates
    fmi3EnterContinuousTimeMode fmi3EnterStepMode]
    fmi3DoStep((t, h, no_prior): (f64, f64, bool), e: Out<bool>, ts: Out<bool>, er: Out<bool>,
        last: Out<f64>) = t, h, no_prior, out(e), out(ts), out(er), out(last);
    fmi3GetDirectionalDerivative((u, nu): (In<u32>, usize), (k, nk): (In<u32>, usize),
        (s, ns): (In<f64>, usize), (o, no): (Mut<f64>, usize)) =
        ptr(u, nu), nu, ptr(k, nk), nk, ptr(s, ns), ns, ptr_mut(o, no), no;
    fmi3GetAdjointDerivative((u, nu): (In<u32>, usize), (k, nk): (In<u32>, usize),
        (s, ns): (In<f64>, usize), (o, no): (Mut<f64>, usize)) =
        ptr(u, nu), nu, ptr(k, nk), nk, ptr(s, ns), ns, ptr_mut(o, no), no;
    fmi3UpdateDiscreteStates([a, b, c, d, e]: [Out<bool>; 5], next: Out<f64>) =
        out(a), out(b), out(c), out(d), out(e), out(next);
    fmi3GetNumberOfContinuousStates(n: Out<usize>) = out(n);
    fmi3GetNumberOfEventIndicators(n: Out<usize>) = out(n);
    fmi3GetOutputDerivatives(vr: In<u32>, nvr: usize, orders: In<i32>, v: Mut<f64>, n: usize) =
        ptr(vr, nvr), nvr, ptr(orders, nvr), ptr_mut(v, n), n;
    fmi3GetNumberOfVariableDependencies(vr: u32, n: Out<usize>) = vr, out(n);
    fmi3GetVariableDependencies(dependent: u32, (e, i, ie, k): Dependencies, n: usize) =
        dependent, ptr_mut(e, n), ptr_mut(i, n), ptr_mut(ie, n), ptr_mut(k, n), n;
}

/// `fmi3Get<Type>` and `fmi3Set<Type>`: `nvr` value references, `n` values.
macro_rules! values3 {
    ($($get:ident $set:ident: $t:ty),*) => { calls! { Instance3, no_arguments: [] $(
        $get(vr: In<u32>, nvr: usize, v: Mut<$t>, n: usize) = ptr(vr, nvr), nvr, ptr_mut(v, n), n;
        $set(vr: In<u32>, nvr: usize, v: In<$t>, n: usize) = ptr(vr, nvr), nvr, ptr(v, n), n;
    )* } };
}

values3!(fmi3GetFloat32 fmi3SetFloat32: f32, fmi3GetFloat64 fmi3SetFloat64: f64,
    fmi3GetInt8 fmi3SetInt8: i8, fmi3GetInt32 fmi3SetInt32: i32, fmi3GetInt64 fmi3SetInt64: i64,
    fmi3GetUInt64 fmi3SetUInt64: u64, fmi3GetBoolean fmi3SetBoolean: bool);

impl Instance<'_> {
    /// `fmi2GetString`; the strings are copied into `value` (`None` for NULL).
    pub fn fmi2GetString(&self, vr: In<u32>, n: usize, value: Mut<Option<String>>) -> u32 {
        let mut raw: Option<Vec<fmi2String>> = value.as_ref().map(|v| vec![null(); v.len()]);
        let p = ptr_mut(raw.as_deref_mut(), n);
        // SAFETY: NULL or arrays of `n` elements.
        let status = unsafe { (self.f.fmi2GetString)(self.c, ptr(vr, n), n, p) };
        for (v, p) in value.into_iter().flatten().zip(raw.into_iter().flatten()) {
            // SAFETY: NULL (as set above) or a string the FMU returned, valid until its next call.
            *v = unsafe { text(p) };
        }
        status
    }

    /// `fmi2GetStringStatus`; the string is copied (`None` for NULL).
    pub fn fmi2GetStringStatus(&self, kind: u32, value: Out<Option<String>>) -> u32 {
        let mut p: fmi2String = null();
        let target = if value.is_some() { &raw mut p } else { null_mut() };
        // SAFETY: NULL or a valid out-pointer.
        let status = unsafe { (self.f.fmi2GetStringStatus)(self.c, kind, target) };
        if let Some(v) = value {
            // SAFETY: as for `fmi2GetString`.
            *v = unsafe { text(p) };
        }
        status
    }
}

/// [`FmuStates`] of a version's instances: its six FMU-state functions.
macro_rules! fmu_states {
    ($($ty:ident: $get:ident $set:ident $free:ident $size:ident $serialize:ident
        $deserialize:ident;)*) => {$(
        impl FmuStates for $ty<'_> {
            fn get_fmu_state(&self, arg: StateArg) -> (u32, Option<StateId>) {
                // SAFETY: NULL, or a pointer to NULL or to a live state of this instance.
                self.states.with_arg(arg, |p| unsafe { (self.f.$get)(self.c, p) })
            }

            fn set_fmu_state(&self, state: Option<StateId>) -> u32 {
                // SAFETY: NULL or a live state of this instance.
                unsafe { (self.f.$set)(self.c, self.states.pointer(state)) }
            }

            fn free_fmu_state(&self, arg: StateArg) -> (u32, bool) {
                // SAFETY: as for the get call.
                let free = self.f.$free;
                let (status, left) = self.states.with_arg(arg, |p| unsafe { free(self.c, p) });
                (status, left.is_none())
            }

            fn serialized_fmu_state_size(&self, state: Option<StateId>, size: Out<usize>) -> u32 {
                // SAFETY: NULL or a live state; NULL or a valid out-pointer.
                unsafe { (self.f.$size)(self.c, self.states.pointer(state), out(size)) }
            }

            fn serialize_fmu_state(&self, s: Option<StateId>, n: usize, buffer: Mut<u8>) -> u32 {
                let (p, buffer) = (self.states.pointer(s), ptr_mut(buffer, n).cast());
                // SAFETY: NULL or a live state; NULL or `n` writable bytes.
                unsafe { (self.f.$serialize)(self.c, p, buffer, n) }
            }

            fn deserialize_fmu_state(&self, b: In<u8>, n: usize, a: StateArg)
                -> (u32, Option<StateId>) {
                let (bytes, f) = (ptr(b, n).cast(), self.f.$deserialize);
                // SAFETY: NULL or `n` readable bytes; the state pointer as for the get call.
                self.states.with_arg(a, |p| unsafe { f(self.c, bytes, n, p) })
            }
        }
    )*};
}
fmu_states! {
    Instance: fmi2GetFMUstate fmi2SetFMUstate fmi2FreeFMUstate fmi2SerializedFMUstateSize
        fmi2SerializeFMUstate fmi2DeSerializeFMUstate;
    Instance3: fmi3GetFMUState fmi3SetFMUState fmi3FreeFMUState fmi3SerializedFMUStateSize
        fmi3SerializeFMUState fmi3DeserializeFMUState;
}
