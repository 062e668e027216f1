//! The FMI 3.0 operations (FMI 3.0.2 Co-Simulation, through [`fmu_host::Instance3`]), on their
//! own slots: instantiation with any arguments, Initialization Mode with any experiment, the
//! Float64, Int32, Int64 (enumerations) and Boolean accessors with `nValues` right or wrong and
//! `time` among the value references, the accessors of types the models never declare,
//! `fmi3DoStep` with NULL or real out-arguments, the FMU-state functions (`states`),
//! directional and adjoint derivatives, output derivatives, variable dependencies, and the
//! functions of states this FMU never enters. Besides the oracle's checks after every call:
//! - a wrong `nValues` (or a seed or sensitivity of the wrong length) is never OK, nor is
//!   setting `time`, nor an accessor of a type some value reference is not of;
//! - `fmi3DoStep` OK ends in Step Mode at `t + h` exactly (`lastSuccessfulTime` and `time`),
//!   with no event, early return or termination; `fmi3Discard` asks to terminate, with a
//!   last successful time in `[t, t + h]`;
//! - a directional derivative equals the adjoint one for one unknown and one known;
//! - the dependencies of a variable name variables of the model;
//! - `fmi3InstantiateCoSimulation` returns an instance exactly when its arguments are valid.

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use super::input::{Array, Bytes};
use super::oracle::{bits, status_ok};
use super::version::V3;
use super::{completed_at, discarded_at, name_arg, token_arg, Host, Instantiation};
use fmu::fmi3::c::*;
use fmu::state::State;
use fmu::{Kind, Model};
use fmu_host::{Instance3, Sink};
use std::ffi::CString;

/// The FMI 3.0 operations.
pub(super) const OPS: u8 = 28;

/// A variable's FMI 3.0 type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Type3 {
    Float64,
    Int32,
    /// An enumeration (set and got as `fmi3Int64`).
    Int64,
    Boolean,
    /// A type no variable has (Float32, Int8, UInt64, ...).
    Undeclared,
}

/// The FMI 3.0 type of each variable of `M`, by value reference, and of `time` (the value
/// reference after them).
pub(super) fn types<M: Model>() -> Vec<Type3> {
    M::variables()
        .iter()
        .map(|v| match v.kind {
            Kind::Real { .. } => Type3::Float64,
            Kind::Integer { .. } => Type3::Int32,
            Kind::Enumeration { .. } => Type3::Int64,
            Kind::Boolean { .. } => Type3::Boolean,
        })
        .chain([Type3::Float64])
        .collect()
}

/// `fmi3GetDirectionalDerivative` or `fmi3GetAdjointDerivative` of an instance.
type Partial = fn(
    &Instance3<'static>,
    (Option<&[u32]>, usize),
    (Option<&[u32]>, usize),
    (Option<&[f64]>, usize),
    (Option<&mut [f64]>, usize),
) -> u32;

/// A function without arguments but the instance.
type Plain = fn(&Instance3<'static>) -> u32;

/// The functions without arguments but the instance (the oracle knows in which states of which
/// interface each is offered: `oracle::transition`).
const PLAIN: [(&str, Plain); 9] = [
    (
        "fmi3ExitInitializationMode",
        Instance3::fmi3ExitInitializationMode,
    ),
    ("fmi3Terminate", Instance3::fmi3Terminate),
    ("fmi3Reset", Instance3::fmi3Reset),
    ("fmi3EnterEventMode", Instance3::fmi3EnterEventMode),
    ("fmi3EnterStepMode", Instance3::fmi3EnterStepMode),
    (
        "fmi3EnterConfigurationMode",
        Instance3::fmi3EnterConfigurationMode,
    ),
    (
        "fmi3ExitConfigurationMode",
        Instance3::fmi3ExitConfigurationMode,
    ),
    (
        "fmi3EvaluateDiscreteStates",
        Instance3::fmi3EvaluateDiscreteStates,
    ),
    (
        "fmi3EnterContinuousTimeMode",
        Instance3::fmi3EnterContinuousTimeMode,
    ),
];

/// The value functions of one type with arrays of `T`.
type Get3<T> = fn(&Instance3<'static>, Option<&[u32]>, usize, Option<&mut [T]>, usize) -> u32;
type Set3<T> = fn(&Instance3<'static>, Option<&[u32]>, usize, Option<&[T]>, usize) -> u32;

impl Bytes<'_> {
    /// An `fmi3Int64`: small, the `i32` bounds and one past them, the `i64` bounds, any.
    fn i64(&mut self) -> i64 {
        match self.u8() % 8 {
            0 => 0,
            1 => 1,
            2 => i64::from(i32::MAX) + 1,
            3 => i64::from(i32::MIN) - 1,
            4 => i64::MAX,
            5 => i64::MIN,
            6 => i64::from(self.i32()),
            _ => self.u64() as i64,
        }
    }

    /// `nValues` for `n` value references: mostly `n`, sometimes another.
    fn n_values(&mut self, n: usize) -> usize {
        match self.u8() % 8 {
            0 => n.saturating_add(1),
            1 => n.saturating_sub(1),
            2 => self.below(6),
            _ => n,
        }
    }
}

/// An array of `n` elements made by `f`, if `n` is small; a huge `n` (told with a NULL array
/// of value references) gets a NULL array too.
fn buffer<T>(n: usize, f: impl FnMut(usize) -> T) -> Option<Vec<T>> {
    (n <= 1 << 10).then(|| (0..n).map(f).collect())
}

impl<'a> Host<'a> {
    fn call3(&mut self, s: usize, name: &str, f: impl FnOnce(&Instance3<'static>) -> u32) -> u32 {
        self.call_in::<V3>(s, name, f)
    }

    fn state3(&self, s: usize) -> Option<State> {
        self.state_of::<V3>(s)
    }

    fn live3(&self, s: usize) -> bool {
        self.slots3[s].is_some()
    }

    pub(super) fn op3(&mut self, s: usize, code: u8) {
        match code {
            0 | 1 => self.instantiate3(s, false),
            2 => self.free::<V3>(s),
            3 => self.enter_initialization3(s),
            4..=6 => self.plain3(s, usize::from(code - 4)),
            7 | 8 => self.set_float64(s),
            9 => self.get_float64(s),
            10 => self.discrete3(s),
            11 => self.undeclared_types(s),
            12 => self.do_step::<V3>(s),
            13 => self.step_with_a_null_out_argument(s),
            14 => self.steps::<V3>(s),
            15 | 16 => self.initialize3(s),
            17..=22 => self.fmu_state_op::<V3>(s, code - 17),
            23 => self.partials3(s),
            24 => self.dependencies3(s),
            25 => self.set_debug_logging3(s),
            26 => {
                let k = 3 + usize::from(self.input.u8() % 6);
                self.plain3(s, k);
            }
            27 => self.replay_step::<V3>(s),
            _ => self.op_me3(s, code - OPS),
        }
    }

    /// `fmi3InstantiateCoSimulation`, or with `model_exchange` `fmi3InstantiateModelExchange`
    /// (the arguments of Co-Simulation alone are read all the same).
    pub(super) fn instantiate3(&mut self, s: usize, model_exchange: bool) {
        if self.live3(s) {
            return;
        }
        let flags = self.input.u8();
        let logger = flags & 1 == 1;
        let logging_on = flags & 2 == 2;
        let name_kind = (flags >> 2) % 4; // 0: NULL, 1: "", else a name
        let token_kind = (flags >> 4) % 4; // 0: NULL, 1: wrong, else right
        let event_mode_used = flags >> 6 == 3;
        let more = self.input.u8();
        let (visible, early_return_allowed) = (more & 1 == 1, more & 2 == 2);
        let resource_null = more & 4 == 4;
        // Required intermediate variables: none (NULL or an empty array), or some (NULL or not).
        let required: Vec<u32> = (0..usize::from((more >> 3) % 4))
            .map(|k| k as u32)
            .collect();
        let required_null = more >> 5 & 1 == 1;
        let n_required = if (more >> 6) == 0 { required.len() } else { 0 };

        let name = CString::new(format!("fuzz3-{s}%s%n")).unwrap_or_default();
        let (name_c, token) = (
            name_arg(name_kind, &name),
            token_arg(token_kind, &self.token),
        );
        let resource = (!resource_null).then_some(c"file:///nonexistent/resources/");
        let sink = logger.then(|| Box::new(Sink::recording()));
        let (function, result, valid) = if model_exchange {
            let result = Instance3::fmi3InstantiateModelExchange(
                self.functions3,
                (name_c, token, resource),
                (visible, logging_on),
                sink,
            );
            let valid = self.model_exchange;
            ("fmi3InstantiateModelExchange", result, valid)
        } else {
            let result = Instance3::fmi3InstantiateCoSimulation(
                self.functions3,
                name_c,
                token,
                resource,
                (visible, logging_on, event_mode_used, early_return_allowed),
                (!required_null).then_some(&required[..]),
                n_required,
                sink,
            );
            let valid = !event_mode_used && n_required == 0;
            ("fmi3InstantiateCoSimulation", result, valid)
        };
        let how = Instantiation {
            function,
            valid: name_kind != 0 && token_kind >= 2 && valid,
            heard: logger,
            logger,
            name: name_c,
            logging_on,
            model_exchange,
        };
        self.instantiated::<V3>(s, result, &how);
    }

    fn enter_initialization3(&mut self, s: usize) {
        let (tol_def, tol, start, stop_def, stop) = self.input.experiment(Bytes::bool);
        self.call3(s, "fmi3EnterInitializationMode", |i| {
            i.fmi3EnterInitializationMode(tol_def, tol, start, stop_def, stop)
        });
    }

    /// Enter (start 0, maybe a stop time) and exit Initialization Mode, maybe setting
    /// Float64 values in between: reaches Step Mode often.
    fn initialize3(&mut self, s: usize) {
        let (defined, stop) = self.input.stop_time().map_or((false, 0.0), |t| (true, t));
        let enter = |i: &Instance3| i.fmi3EnterInitializationMode(false, 0.0, 0.0, defined, stop);
        self.call3(s, "fmi3EnterInitializationMode", enter);
        if self.input.bool() {
            self.set_float64(s);
        }
        self.plain3(s, 0);
    }

    /// Value references (`time` among them), as an array or NULL.
    fn vrs3(&mut self) -> (Array, Vec<u32>) {
        let a = self.input.array();
        let n = match a {
            Array::Len(n) => n,
            Array::Null(_) => 0,
        };
        let nvars = self.nvars + 1;
        let vrs = (0..n).map(|_| self.input.vr(nvars)).collect();
        (a, vrs)
    }

    /// Whether every value reference of `vrs` is a variable of type `t`.
    fn all_of(&self, vrs: &[u32], t: Type3) -> bool {
        vrs.iter()
            .all(|&vr| self.types3.get(vr as usize) == Some(&t))
    }

    /// A set of type `t`: `nValues` values from `value`, maybe NULL; never OK with a wrong
    /// `nValues`, NULL values, or a value reference of another type. The status and the value
    /// references.
    fn set3<T>(
        &mut self,
        s: usize,
        (name, t): (&str, Type3),
        value: fn(&mut Bytes<'a>) -> T,
        set: Set3<T>,
    ) -> (u32, Vec<u32>) {
        let (a, vrs) = self.vrs3();
        let n = a.len();
        let n_values = self.input.n_values(n);
        let values = buffer(n_values, |_| value(&mut self.input));
        let values = values.filter(|_| self.input.u8() % 16 != 0);
        let status = self.call3(s, name, |i| {
            set(i, a.of(&vrs), n, values.as_deref(), n_values)
        });
        self.check_values(s, (name, t), status, (&vrs, n, n_values, values.is_none()));
        (status, vrs)
    }

    /// A get of type `t`, as [`Self::set3`].
    fn get3<T: Default>(&mut self, s: usize, (name, t): (&str, Type3), get: Get3<T>) {
        let (a, vrs) = self.vrs3();
        let n = a.len();
        let n_values = self.input.n_values(n);
        let out = buffer(n_values, |_| T::default());
        let mut out = out.filter(|_| self.input.u8() % 16 != 0);
        let status = self.call3(s, name, |i| {
            get(i, a.of(&vrs), n, out.as_deref_mut(), n_values)
        });
        self.check_values(s, (name, t), status, (&vrs, n, n_values, out.is_none()));
    }

    /// What an OK status of a value function says: `nValues` was `n`, the values were not
    /// NULL (unless there were none), every value reference is of type `t`.
    fn check_values(
        &self,
        s: usize,
        (name, t): (&str, Type3),
        status: u32,
        (vrs, n, n_values, null): (&[u32], usize, usize, bool),
    ) {
        if status_ok(status) && self.live3(s) {
            assert_eq!(n_values, n, "{name} accepted nValues = {n_values} for {n}");
            assert!(!null || n == 0, "{name} accepted NULL values");
            assert!(self.all_of(vrs, t), "{name} accepted {vrs:?}");
        }
    }

    fn set_float64(&mut self, s: usize) {
        let time = self.nvars;
        let named = ("fmi3SetFloat64", Type3::Float64);
        let (status, vrs) = self.set3(s, named, Bytes::f64, Instance3::fmi3SetFloat64);
        if status_ok(status) {
            assert!(!vrs.contains(&time), "fmi3SetFloat64 set 'time'");
        }
    }

    fn get_float64(&mut self, s: usize) {
        self.get3(
            s,
            ("fmi3GetFloat64", Type3::Float64),
            Instance3::fmi3GetFloat64,
        );
    }

    /// Int32, Int64 (enumerations) or Boolean, set or got.
    fn discrete3(&mut self, s: usize) {
        macro_rules! set {
            ($t:ident, $value:expr, $f:ident) => {{
                self.set3(s, (stringify!($f), Type3::$t), $value, Instance3::$f);
            }};
        }
        macro_rules! get {
            ($t:ident, $f:ident) => {
                self.get3(s, (stringify!($f), Type3::$t), Instance3::$f)
            };
        }
        match self.input.u8() % 6 {
            0 => set!(Int32, Bytes::i32, fmi3SetInt32),
            1 => get!(Int32, fmi3GetInt32),
            2 => set!(Int64, Bytes::i64, fmi3SetInt64),
            3 => get!(Int64, fmi3GetInt64),
            4 => set!(Boolean, Bytes::bool, fmi3SetBoolean),
            _ => get!(Boolean, fmi3GetBoolean),
        }
    }

    /// The accessors of types no variable has: OK only for no value reference at all.
    fn undeclared_types(&mut self, s: usize) {
        let none = Type3::Undeclared;
        match self.input.u8() % 4 {
            0 => self.get3(s, ("fmi3GetFloat32", none), Instance3::fmi3GetFloat32),
            1 => {
                let f32 = |b: &mut Bytes| b.f64() as f32;
                self.set3(s, ("fmi3SetFloat32", none), f32, Instance3::fmi3SetFloat32);
            }
            2 => self.get3(s, ("fmi3GetInt8", none), Instance3::fmi3GetInt8),
            _ => {
                let u64 = |b: &mut Bytes| b.u64();
                self.set3(s, ("fmi3SetUInt64", none), u64, Instance3::fmi3SetUInt64);
            }
        }
    }

    /// The current time (`fmi3GetFloat64` of `time`), if the state allows asking.
    pub(super) fn time3(&mut self, s: usize) -> Option<f64> {
        if !matches!(
            self.state3(s),
            Some(State::ReadyToStep | State::StepDiscarded | State::Terminated)
        ) {
            return None;
        }
        let time = [self.nvars];
        let mut t = [f64::NAN];
        let status = self.call3(s, "fmi3GetFloat64", |i| {
            i.fmi3GetFloat64(Some(&time), 1, Some(&mut t), 1)
        });
        assert_eq!(status, fmi3Status_fmi3OK, "fmi3GetFloat64(time)");
        Some(t[0])
    }

    /// `fmi3GetFloat64` of every Float64 variable: the status and the bit patterns.
    pub(super) fn all_float64(&mut self, s: usize) -> (u32, Vec<u64>) {
        let reals = self.reals.clone();
        let mut out = vec![0.0; reals.len()];
        let get = self.call3(s, "fmi3GetFloat64", |i| {
            i.fmi3GetFloat64(Some(&reals), reals.len(), Some(&mut out), reals.len())
        });
        (get, bits(&out))
    }

    /// One `fmi3DoStep` from `tc` by `h`, with the checks of its outcome.
    pub(super) fn step_at3(&mut self, s: usize, tc: f64, h: f64) -> u32 {
        let no_prior = self.input.bool();
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let status = self.call3(s, "fmi3DoStep", |i| {
            let outs = (Some(&mut event), Some(&mut terminate), Some(&mut early));
            i.fmi3DoStep((tc, h, no_prior), outs.0, outs.1, outs.2, Some(&mut last))
        });
        if !self.live3(s) {
            return status;
        }
        match status {
            fmi3Status_fmi3OK | fmi3Status_fmi3Warning => {
                assert_eq!(self.state3(s), Some(State::ReadyToStep));
                assert_eq!(
                    (event, terminate, early),
                    (false, false, false),
                    "fmi3DoStep flags"
                );
                completed_at(Some(last), tc, h);
                completed_at(self.time3(s), tc, h);
            }
            fmi3Status_fmi3Discard => {
                assert_eq!(self.state3(s), Some(State::StepDiscarded));
                assert!(terminate, "fmi3Discard without terminateSimulation");
                discarded_at(last, tc, h);
            }
            _ => {}
        }
        status
    }

    /// `fmi3DoStep` at the current time with one out-argument NULL: never OK.
    fn step_with_a_null_out_argument(&mut self, s: usize) {
        let t = self.time3(s).unwrap_or(0.0);
        let h = self.input.step();
        let null = self.input.below(4);
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let status = self.call3(s, "fmi3DoStep", |i| {
            i.fmi3DoStep(
                (t, h, false),
                (null != 0).then_some(&mut event),
                (null != 1).then_some(&mut terminate),
                (null != 2).then_some(&mut early),
                (null != 3).then_some(&mut last),
            )
        });
        assert!(
            !status_ok(status),
            "fmi3DoStep with a NULL out-argument accepted"
        );
    }

    /// A directional, adjoint or output derivative, the lengths right or wrong.
    fn partials3(&mut self, s: usize) {
        let (a, unknowns) = self.vrs3();
        let (b, knowns) = self.vrs3();
        let (nu, nk) = (a.len(), b.len());
        let which = self.input.u8() % 3;
        let (n_seed, n_sensitivity) = match which {
            0 => (self.input.n_values(nk), self.input.n_values(nu)),
            1 => (self.input.n_values(nu), self.input.n_values(nk)),
            _ => (0, self.input.n_values(nu)),
        };
        let seed = buffer(n_seed, |_| self.input.f64());
        let orders: Vec<i32> = unknowns.iter().map(|_| self.input.i32()).collect();
        let mut sensitivity = buffer(n_sensitivity, |_| 0.0);
        let (pu, pk) = (a.of(&unknowns), b.of(&knowns));
        let (name, status) = if which < 2 {
            let (name, f): (_, Partial) = if which == 0 {
                (
                    "fmi3GetDirectionalDerivative",
                    Instance3::fmi3GetDirectionalDerivative,
                )
            } else {
                (
                    "fmi3GetAdjointDerivative",
                    Instance3::fmi3GetAdjointDerivative,
                )
            };
            let (seeds, out) = (
                (seed.as_deref(), n_seed),
                (sensitivity.as_deref_mut(), n_sensitivity),
            );
            (
                name,
                self.call3(s, name, |i| f(i, (pu, nu), (pk, nk), seeds, out)),
            )
        } else {
            let name = "fmi3GetOutputDerivatives";
            let out = sensitivity.as_deref_mut();
            (
                name,
                self.call3(s, name, |i| {
                    i.fmi3GetOutputDerivatives(pu, nu, a.of(&orders), out, n_sensitivity)
                }),
            )
        };
        if !(status_ok(status) && self.live3(s)) {
            return;
        }
        let (seeds, sensitivities) = match which {
            0 => (nk, nu),
            1 => (nu, nk),
            _ => (0, nu),
        };
        assert_eq!(
            (n_seed, n_sensitivity),
            (seeds, sensitivities),
            "{name} accepted wrong lengths"
        );
        if which == 0 && nu == 1 && nk == 1 {
            // One unknown, one known: J seed and seed^T J are the same number.
            let mut adjoint = [f64::NAN];
            let status = self.call3(s, "fmi3GetAdjointDerivative", |i| {
                i.fmi3GetAdjointDerivative(
                    (pu, 1),
                    (pk, 1),
                    (seed.as_deref(), 1),
                    (Some(&mut adjoint), 1),
                )
            });
            assert!(
                status_ok(status),
                "fmi3GetAdjointDerivative after the directional one"
            );
            let d = sensitivity.as_ref().map_or(f64::NAN, |v| v[0]);
            assert!(
                d == adjoint[0] || (d.is_nan() && adjoint[0].is_nan()),
                "directional {d} vs. adjoint {} of {unknowns:?} by {knowns:?}",
                adjoint[0]
            );
        }
    }

    /// The number of dependencies of a variable, then the dependencies with that number (or
    /// another, or NULL arrays).
    fn dependencies3(&mut self, s: usize) {
        let vr = self.input.vr(self.nvars + 1);
        let null_n = self.input.u8() % 16 == 0;
        let mut n = usize::MAX;
        let status = self.call3(s, "fmi3GetNumberOfVariableDependencies", |i| {
            i.fmi3GetNumberOfVariableDependencies(vr, (!null_n).then_some(&mut n))
        });
        let n = if status_ok(status) {
            assert!(n <= self.nvars as usize, "{n} dependencies");
            n
        } else {
            self.input.below(4)
        };
        let asked = self.input.n_values(n);
        let null = self.input.u8() % 16;
        let (mut e, mut d, mut ie) = (vec![7; asked], vec![u32::MAX; asked], vec![7; asked]);
        let mut k = vec![99; asked];
        let status = self.call3(s, "fmi3GetVariableDependencies", |i| {
            i.fmi3GetVariableDependencies(
                vr,
                (
                    (null != 1).then_some(&mut e[..]),
                    (null != 2).then_some(&mut d[..]),
                    (null != 3).then_some(&mut ie[..]),
                    (null != 4).then_some(&mut k[..]),
                ),
                asked,
            )
        });
        if status_ok(status) && self.live3(s) {
            assert!(
                d.iter().all(|&x| x < self.nvars + 1),
                "fmi3GetVariableDependencies: independents {d:?}"
            );
            assert!(
                k.iter().all(|&x| x <= fmi3DependencyKind_fmi3Dependent),
                "dependency kinds {k:?}"
            );
        }
    }

    fn set_debug_logging3(&mut self, s: usize) {
        let on = self.input.bool();
        self.debug_logging::<V3>(s, on, |i, n, names| i.fmi3SetDebugLogging(on, n, names));
    }

    /// A function without arguments but the instance, of [`PLAIN`].
    fn plain3(&mut self, s: usize, k: usize) {
        let (name, f) = PLAIN[k];
        self.call3(s, name, f);
    }
}
