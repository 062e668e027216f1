//! The operations: each reads its arguments from the input and makes one or a few FMI calls
//! through [`fmu_host::Instance`] (FMI 2.0) or [`fmu_host::Instance3`] (FMI 3.0, `ops3`), on
//! one of [`SLOTS`] instances per version (an empty slot calls with a NULL instance), each with
//! up to [`MAX_STATES`](super::MAX_STATES) FMU states; serialized states are kept for later
//! deserialization, as they are or damaged (`states`).

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use super::input::{Array, Bytes, CATEGORY_NAMES};
use super::oracle::{bits, status_ok};
use super::version::{Version, V2, V3};
use super::{
    completed_at, discarded_at, name_arg, token_arg, trace, Host, Instantiation, Slot, SLOTS,
};
use fmu::c::*;
use fmu::state::State;
use fmu_host::{Callbacks, Instance, Record, Sink};
use std::ffi::{CStr, CString};

/// `fmi2SetInteger` or `fmi2SetBoolean` of an instance.
type SetInts = fn(&Instance<'static>, Option<&[u32]>, usize, Option<&[i32]>) -> fmi2Status;
/// A Model Exchange read of `n` reals (`fmi2GetDerivatives` and the like) of an instance.
type ReadReals = fn(&Instance<'static>, Option<&mut [f64]>, usize) -> fmi2Status;
/// `fmi2GetInteger` or `fmi2GetBoolean` of an instance.
type GetInts = fn(&Instance<'static>, Option<&[u32]>, usize, Option<&mut [i32]>) -> fmi2Status;

/// `a` if it has at least `n` elements, else NULL: an array argument next to a NULL one, which
/// the FMU must refuse before it reads this one.
fn at_least<T>(a: &[T], n: usize) -> Option<&[T]> {
    (a.len() >= n).then_some(a)
}

fn at_least_mut<T>(a: &mut [T], n: usize) -> Option<&mut [T]> {
    (a.len() >= n).then_some(a)
}

impl<'a> Host<'a> {
    fn state(&self, s: usize) -> Option<State> {
        self.state_of::<V2>(s)
    }

    /// An FMI 2.0 call of slot `s`: see [`Self::call_in`].
    fn call(
        &mut self,
        s: usize,
        name: &str,
        f: impl FnOnce(&Instance<'static>) -> fmi2Status,
    ) -> fmi2Status {
        self.call_in::<V2>(s, name, f)
    }

    pub(super) fn op2(&mut self, s: usize, code: u8) {
        match code {
            0 | 1 => self.instantiate(s),
            2 => self.free::<V2>(s),
            3 => self.setup_experiment(s),
            4 => {
                self.call(s, "fmi2EnterInitializationMode", |i| {
                    i.fmi2EnterInitializationMode()
                });
            }
            5 => {
                self.call(s, "fmi2ExitInitializationMode", |i| {
                    i.fmi2ExitInitializationMode()
                });
            }
            6 => {
                self.call(s, "fmi2Terminate", Instance::fmi2Terminate);
            }
            7 => {
                self.call(s, "fmi2Reset", Instance::fmi2Reset);
            }
            8 | 9 => self.set_real(s),
            10 => self.get_real(s),
            11 => self.set_ints(s, "fmi2SetInteger", Bytes::i32, Instance::fmi2SetInteger),
            12 => self.get_ints(s, "fmi2GetInteger", Instance::fmi2GetInteger),
            13 => self.set_ints(
                s,
                "fmi2SetBoolean",
                Bytes::fmi_bool,
                Instance::fmi2SetBoolean,
            ),
            14 => self.get_ints(s, "fmi2GetBoolean", Instance::fmi2GetBoolean),
            15 => self.strings(s),
            16 | 17 => self.do_step::<V2>(s),
            18 => self.steps::<V2>(s),
            19..=24 => self.fmu_state_op::<V2>(s, code - 19),
            25 => self.derivatives(s),
            26 => self.status_queries(s),
            27 => self.set_debug_logging(s),
            28 => {
                self.call(s, "fmi2CancelStep", Instance::fmi2CancelStep);
            }
            29 | 30 => self.initialize(s),
            32 | 33 => self.model_exchange_call(s),
            _ => self.replay_step::<V2>(s),
        }
    }

    /// One of the Model Exchange functions, with a time or states (possibly non-finite) and an
    /// array length (the model's or another, the array possibly NULL) from the input. A wrong
    /// length or a non-finite value must be refused.
    fn model_exchange_call(&mut self, s: usize) {
        let which = self.input.u8() % 10;
        let n = match self.input.u8() % 4 {
            0 => self.input.below(2 * self.nx + 2),
            _ => self.nx,
        };
        let null = self.input.u8() % 16 == 0;
        let mut values: Vec<f64> = (0..n).map(|_| self.input.f64()).collect();
        let finite = values.iter().all(|v| v.is_finite());
        let count_ok = n == self.nx;
        let status = match which {
            0 => self.call(s, "fmi2EnterEventMode", Instance::fmi2EnterEventMode),
            1 => self.call(s, "fmi2NewDiscreteStates", |i| {
                let mut info = fmi2EventInfo::default();
                let status = i.fmi2NewDiscreteStates((!null).then_some(&mut info));
                if status_ok(status) {
                    assert_eq!(
                        info,
                        fmi2EventInfo::default(),
                        "fmi2NewDiscreteStates: an event"
                    );
                }
                status
            }),
            2 => self.call(s, "fmi2EnterContinuousTimeMode", |i| {
                i.fmi2EnterContinuousTimeMode()
            }),
            3 => self.call(s, "fmi2CompletedIntegratorStep", |i| {
                let (mut enter, mut end) = (fmi2True, fmi2True);
                let status = i.fmi2CompletedIntegratorStep(
                    fmi2True,
                    (!null).then_some(&mut enter),
                    Some(&mut end),
                );
                if status_ok(status) {
                    assert_eq!((enter, end), (fmi2False, fmi2False));
                }
                status
            }),
            4 => {
                let t = values.first().copied().unwrap_or(0.0);
                let status = self.call(s, "fmi2SetTime", |i| i.fmi2SetTime(t));
                if !t.is_finite() {
                    assert_ne!(status, fmi2Status_fmi2OK, "fmi2SetTime({t}) accepted");
                }
                status
            }
            5 => {
                let x = (!null).then_some(&values[..]);
                let status = self.call(s, "fmi2SetContinuousStates", |i| {
                    i.fmi2SetContinuousStates(x, n)
                });
                if !(finite && count_ok) {
                    assert_ne!(
                        status, fmi2Status_fmi2OK,
                        "fmi2SetContinuousStates accepted {values:?}"
                    );
                }
                status
            }
            _ => {
                let out = (!null).then_some(&mut values[..]);
                let (name, read): (&str, ReadReals) = match which {
                    6 => ("fmi2GetDerivatives", Instance::fmi2GetDerivatives),
                    7 => ("fmi2GetContinuousStates", Instance::fmi2GetContinuousStates),
                    8 => (
                        "fmi2GetNominalsOfContinuousStates",
                        Instance::fmi2GetNominalsOfContinuousStates,
                    ),
                    _ => ("fmi2GetEventIndicators", Instance::fmi2GetEventIndicators),
                };
                let status = self.call(s, name, |i| read(i, out, n));
                let expected = if which == 9 { 0 } else { self.nx };
                if n != expected {
                    assert_ne!(status, fmi2Status_fmi2OK, "{name} accepted a length {n}");
                }
                status
            }
        };
        if !self.model_exchange && self.slots[s].is_some() {
            assert_ne!(
                status, fmi2Status_fmi2OK,
                "a Model Exchange function in co-simulation"
            );
        }
    }

    fn instantiate(&mut self, s: usize) {
        if self.slots[s].is_some() {
            return;
        }
        let flags = self.input.u8();
        let logger = flags & 1 == 1;
        let logging_on = flags & 2 == 2;
        let name_kind = (flags >> 2) % 4; // 0: NULL, 1: "", else a name
        let fmu_type = match (flags >> 4) % 4 {
            0 => fmi2Type_fmi2ModelExchange,
            1 => self.input.u32(),
            _ => fmi2Type_fmi2CoSimulation,
        };
        let guid_kind = (flags >> 6) % 4; // 0: NULL, 1: wrong, else right
        let functions_null = self.input.u8() % 16 == 0;
        let location_null = self.input.bool();

        let name = CString::new(format!("fuzz{s}%s%n")).unwrap_or_default();
        let callbacks = match (functions_null, logger) {
            (true, _) => Callbacks::Null,
            (false, true) => Callbacks::Logger(Box::new(Sink::recording())),
            (false, false) => Callbacks::NoLogger,
        };
        let result = Instance::fmi2Instantiate(
            self.functions,
            name_arg(name_kind, &name),
            fmu_type,
            token_arg(guid_kind, &self.guid),
            (!location_null).then_some(c"file:///nonexistent/resources"),
            callbacks,
            fmi2False,
            if logging_on { fmi2True } else { fmi2False },
        );
        let valid = name_kind != 0
            && (fmu_type == fmi2Type_fmi2CoSimulation
                || (fmu_type == fmi2Type_fmi2ModelExchange && self.model_exchange))
            && guid_kind >= 2
            && !functions_null;
        let how = Instantiation {
            function: "fmi2Instantiate",
            valid,
            heard: logger && !functions_null,
            logger,
            name: name_arg(name_kind, &name),
            logging_on,
            model_exchange: fmu_type == fmi2Type_fmi2ModelExchange,
        };
        self.instantiated::<V2>(s, result, &how);
    }

    /// Checks an instantiation's result against its arguments and keeps the instance in
    /// slot `s`: an instance exactly when the arguments are valid, a refusal with a message
    /// when a logger heard it.
    pub(super) fn instantiated<V: Version>(
        &mut self,
        s: usize,
        result: Result<V::Instance, Vec<Record>>,
        how: &Instantiation,
    ) {
        let function = how.function;
        assert_eq!(
            result.is_ok(),
            how.valid,
            "{function}: result vs. arguments"
        );
        let instance = match result {
            Ok(instance) => instance,
            Err(records) => {
                if how.heard {
                    assert!(
                        records.iter().any(|r| r.status == fmi2Status_fmi2Error
                            && r.message.starts_with(&format!("{function}: "))),
                        "{function} refused without a message: {records:?}"
                    );
                }
                return;
            }
        };
        assert_eq!(V::state(&instance), Some(State::Instantiated));
        V::slots_mut(self)[s] = Some(Slot {
            instance,
            logger: how.logger,
            name: how
                .name
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            initial_logging_on: how.logging_on,
            logging_off: !how.logging_on,
            states: Vec::new(),
            model_exchange: how.model_exchange,
        });
    }

    fn setup_experiment(&mut self, s: usize) {
        let (tol_def, tol, start, stop_def, stop) = self.input.experiment(Bytes::fmi_bool);
        self.call(s, "fmi2SetupExperiment", |i| {
            i.fmi2SetupExperiment(tol_def, tol, start, stop_def, stop)
        });
    }

    /// Setup (start 0, no stop time), enter and exit initialization: reaches stepping often.
    fn initialize(&mut self, s: usize) {
        let stop = self.input.stop_time();
        let defined = fmi2Boolean::from(stop.is_some());
        self.call(s, "fmi2SetupExperiment", |i| {
            i.fmi2SetupExperiment(fmi2False, 0.0, 0.0, defined, stop.unwrap_or(0.0))
        });
        self.call(s, "fmi2EnterInitializationMode", |i| {
            i.fmi2EnterInitializationMode()
        });
        if self.input.bool() {
            self.set_real(s);
        }
        self.call(s, "fmi2ExitInitializationMode", |i| {
            i.fmi2ExitInitializationMode()
        });
    }

    fn vrs(&mut self) -> (Array, Vec<u32>) {
        let a = self.input.array();
        let n = match a {
            Array::Len(n) => n,
            Array::Null(_) => 0,
        };
        let nvars = self.nvars;
        let vrs = (0..n).map(|_| self.input.vr(nvars)).collect();
        (a, vrs)
    }

    fn set_real(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let values: Vec<f64> = vrs.iter().map(|_| self.input.f64()).collect();
        let null_values = self.input.u8() % 16 == 0 && !vrs.is_empty();
        if trace() {
            eprintln!("[{s}] fmi2SetReal({vrs:?}, {values:?})");
        }
        let n = a.len();
        let values = if null_values {
            None
        } else {
            at_least(&values, n)
        };
        self.call(s, "fmi2SetReal", |i| i.fmi2SetReal(a.of(&vrs), n, values));
    }

    fn get_real(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let mut out = vec![0.0; vrs.len()];
        let null_out = self.input.u8() % 16 == 0 && !vrs.is_empty();
        let n = a.len();
        let out = if null_out {
            None
        } else {
            at_least_mut(&mut out, n)
        };
        self.call(s, "fmi2GetReal", |i| i.fmi2GetReal(a.of(&vrs), n, out));
    }

    /// `fmi2SetInteger` or `fmi2SetBoolean` (both of C `int`s), the values read by `value`.
    fn set_ints(&mut self, s: usize, name: &str, value: fn(&mut Bytes<'a>) -> i32, set: SetInts) {
        let (a, vrs) = self.vrs();
        let values: Vec<i32> = vrs.iter().map(|_| value(&mut self.input)).collect();
        let n = a.len();
        self.call(s, name, |i| set(i, a.of(&vrs), n, at_least(&values, n)));
    }

    /// `fmi2GetInteger` or `fmi2GetBoolean`.
    fn get_ints(&mut self, s: usize, name: &str, get: GetInts) {
        let (a, vrs) = self.vrs();
        let mut out = vec![0; vrs.len()];
        let n = a.len();
        self.call(s, name, |i| {
            get(i, a.of(&vrs), n, at_least_mut(&mut out, n))
        });
    }

    fn strings(&mut self, s: usize) {
        let (a, vrs) = self.vrs();
        let set = self.input.bool();
        let texts = [c"", c"abc", c"%s%s%n"];
        let values: Vec<Option<&CStr>> = vrs
            .iter()
            .map(|_| match self.input.u8() % 4 {
                0 => None,
                i => Some(texts[usize::from(i) - 1]),
            })
            .collect();
        let mut out: Vec<Option<String>> = vec![None; vrs.len()];
        let n = a.len();
        if set {
            self.call(s, "fmi2SetString", |i| {
                i.fmi2SetString(a.of(&vrs), n, at_least(&values, n))
            });
        } else {
            self.call(s, "fmi2GetString", |i| {
                i.fmi2GetString(a.of(&vrs), n, at_least_mut(&mut out, n))
            });
        }
    }

    /// `fmi2LastSuccessfulTime`, if the state allows asking.
    pub(super) fn last_successful_time(&mut self, s: usize) -> Option<f64> {
        if !matches!(
            self.state(s),
            Some(State::ReadyToStep | State::StepDiscarded | State::Terminated)
        ) {
            return None;
        }
        let mut t = f64::NAN;
        let status = self.call(s, "fmi2GetRealStatus", |i| {
            i.fmi2GetRealStatus(fmi2StatusKind_fmi2LastSuccessfulTime, Some(&mut t))
        });
        assert_eq!(
            status, fmi2Status_fmi2OK,
            "fmi2GetRealStatus(LastSuccessfulTime)"
        );
        Some(t)
    }

    /// One `fmi2DoStep` from `tc` by `h`, with the checks of the step's outcome.
    pub(super) fn step_at(&mut self, s: usize, tc: f64, h: f64) -> fmi2Status {
        let no_prior = self.input.fmi_bool();
        if trace() {
            eprintln!("[{s}] fmi2DoStep({tc:e}, {h:e})");
        }
        let status = self.call(s, "fmi2DoStep", |i| i.fmi2DoStep(tc, h, no_prior));
        if self.slots[s].is_none() {
            return status;
        }
        match status {
            fmi2Status_fmi2OK | fmi2Status_fmi2Warning => {
                assert_eq!(self.state(s), Some(State::ReadyToStep));
                completed_at(self.last_successful_time(s), tc, h);
            }
            fmi2Status_fmi2Discard => {
                assert_eq!(self.state(s), Some(State::StepDiscarded));
                let t = self.last_successful_time(s).unwrap_or(f64::NAN);
                discarded_at(t, tc, h);
            }
            _ => {}
        }
        status
    }

    /// A step of version `V` from the instance's time (or near it, or anywhere).
    pub(super) fn do_step<V: Version>(&mut self, s: usize) {
        let now = V::now(self, s);
        let h = self.input.step();
        let tc = match (self.input.u8() % 8, now) {
            (0..=4, Some(t)) => t,
            (5, Some(t)) => t + h * 1e-12,
            (6, Some(t)) => t - 1.0,
            _ => self.input.f64(),
        };
        V::step(self, s, tc, h);
    }

    /// Up to 32 steps of version `V` of one size, at `t0 + n h` (no accumulation).
    pub(super) fn steps<V: Version>(&mut self, s: usize) {
        let Some(t0) = V::now(self, s) else {
            return;
        };
        let n = 1 + self.input.below(32);
        let h = self.input.step();
        for i in 0..n {
            let tc = t0 + i as f64 * h;
            if V::step(self, s, tc, h) != fmi2Status_fmi2OK {
                break;
            }
        }
    }

    fn derivatives(&mut self, s: usize) {
        let (a, unknowns) = self.vrs();
        let (b, knowns) = self.vrs();
        let dv_known: Vec<f64> = knowns.iter().map(|_| self.input.f64()).collect();
        let mut dv_unknown = vec![0.0; unknowns.len()];
        let orders: Vec<i32> = unknowns.iter().map(|_| self.input.i32()).collect();
        let values: Vec<f64> = unknowns.iter().map(|_| self.input.f64()).collect();
        let (na, nb) = (a.len(), b.len());
        let (pa, pb) = (a.of(&unknowns), b.of(&knowns));
        match self.input.u8() % 3 {
            0 => {
                let dk = b.of(&dv_known);
                let du = a.of_mut(&mut dv_unknown);
                self.call(s, "fmi2GetDirectionalDerivative", |i| {
                    i.fmi2GetDirectionalDerivative(pa, na, pb, nb, dk, du)
                });
            }
            1 => {
                let (po, pv) = (a.of(&orders), a.of(&values));
                self.call(s, "fmi2SetRealInputDerivatives", |i| {
                    i.fmi2SetRealInputDerivatives(pa, na, po, pv)
                });
            }
            _ => {
                let (po, pv) = (a.of(&orders), a.of_mut(&mut dv_unknown));
                self.call(s, "fmi2GetRealOutputDerivatives", |i| {
                    i.fmi2GetRealOutputDerivatives(pa, na, po, pv)
                });
            }
        }
    }

    fn status_queries(&mut self, s: usize) {
        let kind = match self.input.u8() % 8 {
            k @ 0..=5 => u32::from(k),
            6 => u32::MAX,
            _ => self.input.u32(),
        };
        let null_value = self.input.u8() % 8 == 0;
        macro_rules! query {
            ($host:ident, $name:ident, $start:expr) => {{
                let mut v = $start;
                $host.call(s, stringify!($name), |i| {
                    i.$name(kind, (!null_value).then_some(&mut v))
                });
            }};
        }
        match self.input.u8() % 5 {
            0 => query!(self, fmi2GetStatus, fmi2Status_fmi2OK),
            1 => query!(self, fmi2GetRealStatus, 0.0),
            2 => query!(self, fmi2GetIntegerStatus, 0),
            3 => query!(self, fmi2GetBooleanStatus, fmi2False),
            _ => query!(self, fmi2GetStringStatus, None),
        }
    }

    fn set_debug_logging(&mut self, s: usize) {
        let on = self.input.fmi_bool();
        self.debug_logging::<V2>(s, on != fmi2False, |i, n, names| {
            i.fmi2SetDebugLogging(on, n, names)
        });
    }

    /// `fmi2SetDebugLogging` or `fmi3SetDebugLogging` (`set`, turning logging `on` or off)
    /// with categories from the input (an array, NULL or not, of names, NULL or not).
    pub(super) fn debug_logging<V: Version>(
        &mut self,
        s: usize,
        on: bool,
        set: impl FnOnce(&V::Instance, usize, Option<&[Option<&CStr>]>) -> u32,
    ) {
        let a = self.input.array();
        let names: Vec<Option<&CStr>> = match a {
            Array::Len(n) => (0..n)
                .map(|_| match self.input.u8() % 12 {
                    11 => None,
                    i => Some(CATEGORY_NAMES[usize::from(i) % CATEGORY_NAMES.len()]),
                })
                .collect(),
            Array::Null(_) => Vec::new(),
        };
        let n = a.len();
        let name = if V::FMI3 {
            "fmi3SetDebugLogging"
        } else {
            "fmi2SetDebugLogging"
        };
        let status = self.call_in::<V>(s, name, |i| set(i, n, a.of(&names)));
        if status_ok(status) {
            if let Some(slot) = V::slots_mut(self)[s].as_mut() {
                slot.logging_off = !on;
            }
        }
    }

    /// `fmi2GetReal` of every Real variable: the status and the bit patterns.
    pub(super) fn all_reals(&mut self, s: usize) -> (fmi2Status, Vec<u64>) {
        let reals = self.reals.clone();
        let mut out = vec![0.0; reals.len()];
        let get = self.call(s, "fmi2GetReal", |i| {
            i.fmi2GetReal(Some(&reals), reals.len(), Some(&mut out))
        });
        (get, bits(&out))
    }

    pub(super) fn cleanup(&mut self) {
        for s in 0..SLOTS {
            self.free::<V2>(s);
            self.free::<V3>(s);
        }
    }
}
