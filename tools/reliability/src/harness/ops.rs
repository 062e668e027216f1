//! The operations: each reads its arguments from the input and makes one or a few FMI calls
//! through [`fmu_host::Instance`], on one of [`SLOTS`] instances (an empty slot calls with a
//! NULL instance), each with up to [`MAX_STATES`] FMU states; serialized states are kept for
//! later deserialization, as they are or damaged.

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use super::input::{Array, Bytes, CATEGORY_NAMES};
use super::oracle::{bits, check, status_ok, Call};
use super::trace;
use fmu::c::*;
use fmu::fmu_state::fnv1a;
use fmu::state::State;
use fmu::{Kind, Model};
use fmu_host::{thread_cpu_time, Callbacks, Functions, Instance, Sink, StateArg, StateId};
use std::ffi::{CStr, CString};

/// Instances at once, FMU states per instance, blobs kept.
const SLOTS: usize = 3;
const MAX_STATES: usize = 4;
const MAX_BLOBS: usize = 4;

/// One live instance and what the oracle needs to know of it.
pub(super) struct Slot {
    pub instance: Instance<'static>,
    pub logger: bool,
    pub name: String,
    pub initial_logging_on: bool,
    /// Whether debug logging is off (only error and fatal messages may arrive).
    pub logging_off: bool,
    /// Live FMU states of this instance, with the state-machine state they hold (if known).
    pub states: Vec<(StateId, Option<State>)>,
}

pub(super) struct Host<'a> {
    pub input: Bytes<'a>,
    pub limit: Option<std::time::Duration>,
    functions: &'static Functions,
    guid: CString,
    nvars: u32,
    /// The instance of the empty slots: every call with a NULL `fmi2Component`.
    null: Instance<'static>,
    slots: [Option<Slot>; SLOTS],
    blobs: Vec<Vec<u8>>,
    reals: Vec<u32>,
    /// Whether the model offers Model Exchange, and its number of continuous states.
    model_exchange: bool,
    nx: usize,
}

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
    pub(super) fn new<M: Model>(data: &'a [u8]) -> Self {
        let reals = M::variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| matches!(v.kind, Kind::Real { .. }))
            .map(|(i, _)| i as u32)
            .collect();
        let functions = Functions::in_process::<M>();
        Self {
            input: Bytes::new(data),
            limit: None,
            functions,
            guid: CString::new(fmu::xml::guid::<M>()).unwrap_or_default(),
            nvars: M::variables().len() as u32,
            null: Instance::null(functions),
            slots: [None, None, None],
            blobs: Vec::new(),
            reals,
            model_exchange: M::INFO.capabilities.model_exchange,
            nx: fmu::fmi2::me::continuous_states::<M>().len(),
        }
    }

    fn state(&self, s: usize) -> Option<State> {
        self.slots[s].as_ref().and_then(|sl| sl.instance.state())
    }

    fn states(&self, s: usize) -> &[(StateId, Option<State>)] {
        self.slots[s].as_ref().map_or(&[], |sl| &sl.states)
    }

    /// Calls `f` with slot `s`'s instance (a NULL instance when the slot is empty) and checks
    /// the invariants of the module documentation.
    fn call(
        &mut self,
        s: usize,
        name: &str,
        f: impl FnOnce(&Instance<'static>) -> fmi2Status,
    ) -> fmi2Status {
        let before = self.state(s);
        let clock = std::time::Instant::now();
        let cpu = thread_cpu_time();
        let status = match self.slots[s].as_mut() {
            Some(slot) => f(&slot.instance),
            None => f(&self.null),
        };
        let call = Call {
            s,
            name,
            status,
            before,
            elapsed: clock.elapsed(),
            cpu: thread_cpu_time().saturating_sub(cpu),
        };
        check(&call, self.limit, self.slots[s].as_mut());
        status
    }

    pub(super) fn op(&mut self) {
        let s = self.input.below(SLOTS);
        match self.input.u8() % 34 {
            0 | 1 => self.instantiate(s),
            2 => self.free(s),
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
            16 | 17 => self.do_step(s),
            18 => self.steps(s),
            19 => self.get_fmu_state(s),
            20 => self.set_fmu_state(s),
            21 => self.free_fmu_state(s),
            22 => self.serialize(s),
            23 | 24 => self.deserialize(s),
            25 => self.derivatives(s),
            26 => self.status_queries(s),
            27 => self.set_debug_logging(s),
            28 => {
                self.call(s, "fmi2CancelStep", Instance::fmi2CancelStep);
            }
            29 | 30 => self.initialize(s),
            32 | 33 => self.model_exchange_call(s),
            _ => self.replay_step(s),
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
        let wrong = c"{00000000-0000-0000-0000-000000000000}";
        let callbacks = match (functions_null, logger) {
            (true, _) => Callbacks::Null,
            (false, true) => Callbacks::Logger(Box::new(Sink::recording())),
            (false, false) => Callbacks::NoLogger,
        };
        let result = Instance::fmi2Instantiate(
            self.functions,
            match name_kind {
                0 => None,
                1 => Some(c""),
                _ => Some(name.as_c_str()),
            },
            fmu_type,
            match guid_kind {
                0 => None,
                1 => Some(wrong),
                _ => Some(self.guid.as_c_str()),
            },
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
        assert_eq!(
            result.is_ok(),
            valid,
            "fmi2Instantiate: result vs. arguments"
        );
        let instance = match result {
            Ok(instance) => instance,
            Err(records) => {
                if logger && !functions_null {
                    assert!(
                        records.iter().any(|r| r.status == fmi2Status_fmi2Error
                            && r.message.starts_with("fmi2Instantiate: ")),
                        "fmi2Instantiate refused without a message: {records:?}"
                    );
                }
                return;
            }
        };
        assert_eq!(instance.state(), Some(State::Instantiated));
        let name = match name_kind {
            1 => String::new(),
            _ => name.to_string_lossy().into_owned(),
        };
        self.slots[s] = Some(Slot {
            instance,
            logger,
            name,
            initial_logging_on: logging_on,
            logging_off: !logging_on,
            states: Vec::new(),
        });
    }

    /// Frees the instance's FMU states (as a host should before freeing it), then the
    /// instance, which frees the states it could not (a fatal instance refuses
    /// fmi2FreeFMUstate) or that are left on purpose: an odd slot keeps one.
    fn free(&mut self, s: usize) {
        let Some(mut slot) = self.slots[s].take() else {
            drop(Instance::null(self.functions));
            return;
        };
        for (k, (id, _)) in std::mem::take(&mut slot.states).into_iter().enumerate() {
            if s % 2 == 1 && k == 0 {
                continue;
            }
            let (status, cleared) = slot.instance.fmi2FreeFMUstate(StateArg::Live(id));
            if status_ok(status) {
                assert!(cleared, "fmi2FreeFMUstate left the pointer set");
            }
        }
    }

    fn setup_experiment(&mut self, s: usize) {
        let tol_def = self.input.fmi_bool();
        let tol = self.input.f64();
        let start = if self.input.bool() {
            0.0
        } else {
            self.input.f64()
        };
        let stop_def = self.input.fmi_bool();
        let stop = self.input.f64();
        self.call(s, "fmi2SetupExperiment", |i| {
            i.fmi2SetupExperiment(tol_def, tol, start, stop_def, stop)
        });
    }

    /// Setup (start 0, no stop time), enter and exit initialization: reaches stepping often.
    fn initialize(&mut self, s: usize) {
        let stop = self.input.u8();
        let (defined, stop_time) = if stop < 128 {
            (fmi2False, 0.0)
        } else {
            (fmi2True, f64::from(stop - 127) * 0.05)
        };
        self.call(s, "fmi2SetupExperiment", |i| {
            i.fmi2SetupExperiment(fmi2False, 0.0, 0.0, defined, stop_time)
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
    fn last_successful_time(&mut self, s: usize) -> Option<f64> {
        if !matches!(
            self.state(s),
            Some(State::StepComplete | State::StepFailed | State::Terminated)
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
    fn step_at(&mut self, s: usize, tc: f64, h: f64) -> fmi2Status {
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
                assert_eq!(self.state(s), Some(State::StepComplete));
                let t = self.last_successful_time(s);
                assert_eq!(
                    t.map(f64::to_bits),
                    Some((tc + h).to_bits()),
                    "time after a step"
                );
            }
            fmi2Status_fmi2Discard => {
                assert_eq!(self.state(s), Some(State::StepFailed));
                let t = self.last_successful_time(s).unwrap_or(f64::NAN);
                // `tc` may differ from the instance's time by the comparison's tolerance.
                let slack = 1e-6 * h.abs().max(tc.abs());
                assert!(
                    t >= tc - slack && t <= tc + h,
                    "fmi2Discard: last successful time {t} outside [{tc}, {}]",
                    tc + h
                );
            }
            _ => {}
        }
        status
    }

    fn do_step(&mut self, s: usize) {
        let now = self.last_successful_time(s);
        let h = self.input.step();
        let tc = match (self.input.u8() % 8, now) {
            (0..=4, Some(t)) => t,
            (5, Some(t)) => t + h * 1e-12,
            (6, Some(t)) => t - 1.0,
            _ => self.input.f64(),
        };
        self.step_at(s, tc, h);
    }

    /// Up to 32 steps of one size, at `t0 + n h` (no accumulation).
    fn steps(&mut self, s: usize) {
        let Some(t0) = self.last_successful_time(s) else {
            return;
        };
        let n = 1 + self.input.below(32);
        let h = self.input.step();
        for i in 0..n {
            let tc = t0 + i as f64 * h;
            if self.step_at(s, tc, h) != fmi2Status_fmi2OK {
                break;
            }
        }
    }

    fn new_state_slot(&self, s: usize) -> bool {
        self.slots[s]
            .as_ref()
            .is_some_and(|sl| sl.states.len() < MAX_STATES)
    }

    fn get_fmu_state(&mut self, s: usize) {
        let choice = self.input.u8() % 8;
        let before = self.state(s);
        if choice == 0 {
            self.call(s, "fmi2GetFMUstate", |i| {
                i.fmi2GetFMUstate(StateArg::Null).0
            });
            return;
        }
        let states = self.states(s);
        let existing =
            (!states.is_empty() && choice < 3).then(|| usize::from(choice) % states.len());
        if existing.is_none() && !self.new_state_slot(s) {
            return;
        }
        let arg = existing.map_or(StateArg::New, |k| StateArg::Live(self.states(s)[k].0));
        let mut got = None;
        let status = self.call(s, "fmi2GetFMUstate", |i| {
            let (status, id) = i.fmi2GetFMUstate(arg);
            got = id;
            status
        });
        let Some(slot) = self.slots[s].as_mut() else {
            return;
        };
        if status_ok(status) {
            let id = got.expect("fmi2GetFMUstate: OK without a state");
            match existing {
                Some(k) => {
                    assert_eq!(id, slot.states[k].0, "fmi2GetFMUstate moved a state");
                    slot.states[k].1 = before;
                }
                None => slot.states.push((id, before)),
            }
        } else if existing.is_none() {
            assert!(got.is_none(), "fmi2GetFMUstate failed but returned a state");
        }
    }

    fn pick_state(&mut self, s: usize) -> Option<usize> {
        let i = self.input.u8();
        let n = self.states(s).len();
        (n > 0).then(|| usize::from(i) % n)
    }

    fn set_fmu_state(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let (id, held) = match pick {
            Some(k) => {
                let (id, held) = self.states(s)[k];
                (Some(id), held)
            }
            None => (None, None),
        };
        let status = self.call(s, "fmi2SetFMUstate", |i| i.fmi2SetFMUstate(id));
        if id.is_none() && self.slots[s].is_some() {
            assert!(!status_ok(status), "fmi2SetFMUstate(NULL) accepted");
        }
        if status_ok(status) {
            if let Some(held) = held {
                assert_eq!(self.state(s), Some(held), "fmi2SetFMUstate: restored state");
            }
        }
    }

    fn free_fmu_state(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let mode = self.input.u8() % 4;
        if mode == 0 {
            self.call(s, "fmi2FreeFMUstate", |i| {
                i.fmi2FreeFMUstate(StateArg::Null).0
            });
            return;
        }
        let Some(k) = pick.filter(|_| mode != 1) else {
            self.call(s, "fmi2FreeFMUstate", |i| {
                i.fmi2FreeFMUstate(StateArg::New).0
            });
            return;
        };
        let id = self.states(s)[k].0;
        let mut cleared = false;
        let status = self.call(s, "fmi2FreeFMUstate", |i| {
            let (status, c) = i.fmi2FreeFMUstate(StateArg::Live(id));
            cleared = c;
            status
        });
        if status_ok(status) {
            assert!(cleared, "fmi2FreeFMUstate left the pointer set");
            if let Some(slot) = self.slots[s].as_mut() {
                slot.states.swap_remove(k);
            }
        }
    }

    fn keep_blob(&mut self, blob: Vec<u8>) {
        if self.blobs.len() < MAX_BLOBS {
            self.blobs.push(blob);
        } else {
            let i = self.input.below(MAX_BLOBS);
            self.blobs[i] = blob;
        }
    }

    fn serialize(&mut self, s: usize) {
        let pick = self.pick_state(s);
        let id = pick.map(|k| self.states(s)[k].0);
        let null_size = self.input.u8() % 16 == 0;
        let mut size = usize::MAX;
        let status = self.call(s, "fmi2SerializedFMUstateSize", |i| {
            i.fmi2SerializedFMUstateSize(id, (!null_size).then_some(&mut size))
        });
        if !status_ok(status) {
            return;
        }
        assert!(size < 1 << 24, "fmi2SerializedFMUstateSize: {size}");
        let (len, expect_ok) = match self.input.u8() % 8 {
            0 => (size.saturating_sub(1), false),
            1 => (size + 1 + self.input.below(16), true),
            _ => (size, true),
        };
        let mut blob = vec![0xa5_u8; len];
        let status = self.call(s, "fmi2SerializeFMUstate", |i| {
            i.fmi2SerializeFMUstate(id, len, Some(&mut blob))
        });
        if !expect_ok {
            assert!(
                !status_ok(status),
                "fmi2SerializeFMUstate: short buffer accepted"
            );
            return;
        }
        assert!(status_ok(status), "fmi2SerializeFMUstate after its size");
        // The blob reads back, and the state it gives serializes to the same bytes.
        let mut q = None;
        let status = self.call(s, "fmi2DeSerializeFMUstate", |i| {
            let (status, id) = i.fmi2DeSerializeFMUstate(Some(&blob), blob.len(), StateArg::New);
            q = id;
            status
        });
        assert!(status_ok(status), "a serialized state does not deserialize");
        let mut again = vec![0_u8; size];
        let status = self.call(s, "fmi2SerializeFMUstate", |i| {
            i.fmi2SerializeFMUstate(q, size, Some(&mut again))
        });
        assert!(status_ok(status));
        assert!(
            again.iter().zip(&blob).all(|(a, b)| a == b),
            "serialize(deserialize(blob)) != blob"
        );
        self.free_fresh(s, q);
        blob.truncate(size);
        self.keep_blob(blob);
    }

    /// A blob to deserialize, and whether it must be accepted.
    fn blob(&mut self) -> Option<(Vec<u8>, bool)> {
        let kind = self.input.u8() % 8;
        let pool = (!self.blobs.is_empty()).then(|| {
            let i = usize::from(self.input.u8()) % self.blobs.len();
            self.blobs[i].clone()
        });
        match (kind, pool) {
            (0 | 1, Some(b)) => Some((b, true)),
            (2, Some(mut b)) => {
                // Truncated, or with garbage appended.
                if self.input.bool() {
                    let n = self.input.below(256).min(b.len());
                    b.truncate(b.len() - n.max(1).min(b.len()));
                } else {
                    let n = 1 + self.input.below(8);
                    b.extend(self.input.take(n).iter().map(|&x| x | 1));
                }
                Some((b, false))
            }
            (3 | 4, Some(mut b)) => {
                let fix = kind == 4;
                let n = 1 + self.input.below(8);
                for _ in 0..n {
                    if b.is_empty() {
                        break;
                    }
                    let at = (self.input.u32() as usize) % b.len();
                    match self.input.u8() % 4 {
                        0 => b[at] ^= 1 << (self.input.u8() % 8),
                        1 => b[at] = 0xff,
                        2 => b[at] = 0,
                        _ => b[at] = self.input.u8(),
                    }
                }
                if fix {
                    fix_checksum(&mut b);
                }
                Some((b, false))
            }
            _ => {
                let n = self.input.below(256);
                Some((self.input.take(n).to_vec(), false))
            }
        }
    }

    fn deserialize(&mut self, s: usize) {
        let Some((blob, valid)) = self.blob() else {
            return;
        };
        let target = self.input.u8() % 8;
        let before = self.state(s);
        if target == 0 {
            // NULL FMUstate pointer, or a NULL blob with a length.
            let null_blob = self.input.bool();
            let status = self.call(s, "fmi2DeSerializeFMUstate", |i| {
                if null_blob {
                    i.fmi2DeSerializeFMUstate(None, blob.len().max(1), StateArg::New)
                        .0
                } else {
                    i.fmi2DeSerializeFMUstate(Some(&blob), blob.len(), StateArg::Null)
                        .0
                }
            });
            assert!(!status_ok(status), "fmi2DeSerializeFMUstate: NULL accepted");
            return;
        }
        let existing = if target < 3 { self.pick_state(s) } else { None };
        if existing.is_none() && !self.new_state_slot(s) {
            return;
        }
        let arg = existing.map_or(StateArg::New, |k| StateArg::Live(self.states(s)[k].0));
        let mut got = None;
        let status = self.call(s, "fmi2DeSerializeFMUstate", |i| {
            let (status, id) = i.fmi2DeSerializeFMUstate(Some(&blob), blob.len(), arg);
            got = id;
            status
        });
        let Some(slot) = self.slots[s].as_mut() else {
            return;
        };
        if valid && before.is_some_and(|b| b != State::Fatal) {
            assert!(
                status_ok(status),
                "fmi2DeSerializeFMUstate refused a valid blob"
            );
        }
        if status_ok(status) {
            let id = got.expect("fmi2DeSerializeFMUstate: OK without a state");
            match existing {
                Some(k) => {
                    assert_eq!(id, slot.states[k].0);
                    slot.states[k].1 = None;
                }
                None => slot.states.push((id, None)),
            }
        } else if existing.is_none() {
            assert!(
                got.is_none(),
                "fmi2DeSerializeFMUstate failed but returned a state"
            );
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
        let status = self.call(s, "fmi2SetDebugLogging", |i| {
            i.fmi2SetDebugLogging(on, n, a.of(&names))
        });
        if status_ok(status) {
            if let Some(slot) = self.slots[s].as_mut() {
                slot.logging_off = on == fmi2False;
            }
        }
    }

    /// Get a state, step, restore, step again: the two steps agree bit for bit.
    fn replay_step(&mut self, s: usize) {
        if self.state(s) != Some(State::StepComplete) || !self.new_state_slot(s) {
            return;
        }
        let Some(t) = self.last_successful_time(s) else {
            return;
        };
        let h = self.input.step();
        let mut p = None;
        let status = self.call(s, "fmi2GetFMUstate", |i| {
            let (status, id) = i.fmi2GetFMUstate(StateArg::New);
            p = id;
            status
        });
        assert!(status_ok(status));
        let first = self.step_outcome(s, t, h);
        let status = self.call(s, "fmi2SetFMUstate", |i| i.fmi2SetFMUstate(p));
        assert!(status_ok(status), "fmi2SetFMUstate of a fresh state");
        let second = self.step_outcome(s, t, h);
        assert_eq!(
            first, second,
            "a step repeated from a restored state differs"
        );
        self.free_fresh(s, p);
    }

    /// Frees a state just made (NULL if none was): the call must succeed and clear the pointer.
    fn free_fresh(&mut self, s: usize, state: Option<StateId>) {
        let mut cleared = false;
        let status = self.call(s, "fmi2FreeFMUstate", |i| {
            let (status, c) = i.fmi2FreeFMUstate(state.map_or(StateArg::New, StateArg::Live));
            cleared = c;
            status
        });
        assert!(status_ok(status) && cleared);
    }

    /// A step from `t` by `h` and what it leaves: statuses, every Real, the state.
    fn step_outcome(
        &mut self,
        s: usize,
        t: f64,
        h: f64,
    ) -> (fmi2Status, fmi2Status, Vec<u64>, Option<State>) {
        let status = self.step_at(s, t, h);
        let reals = self.reals.clone();
        let mut out = vec![0.0; reals.len()];
        let get = self.call(s, "fmi2GetReal", |i| {
            i.fmi2GetReal(Some(&reals), reals.len(), Some(&mut out))
        });
        (status, get, bits(&out), self.state(s))
    }

    pub(super) fn cleanup(&mut self) {
        for s in 0..SLOTS {
            self.free(s);
        }
    }
}

/// Recomputes the checksum of a serialized state whose payload was changed, so that the
/// payload decoder (not only the checksum) meets the corruption. The header is bincode with
/// fixed-width little-endian integers: magic (8), version (4), GUID (8 + n), payload length
/// (8), checksum (8).
fn fix_checksum(b: &mut [u8]) {
    let Some(len) = b.get(12..20) else {
        return;
    };
    let guid_len = u64::from_le_bytes(len.try_into().unwrap_or([0; 8]));
    let Ok(g) = usize::try_from(guid_len) else {
        return;
    };
    let Some(at) = g.checked_add(28) else {
        return;
    };
    let start = at + 8;
    if b.len() < start {
        return;
    }
    let sum = fnv1a(&b[start..]);
    b[at..start].copy_from_slice(&sum.to_le_bytes());
}
