//! FMI 3.0 Model Exchange (FMI 3.0.2 chapter 3, through [`fmu_host::Instance3`]), in the programs
//! of [`FMI3_ME_PROGRAM`](super::FMI3_ME_PROGRAM): `fmi3InstantiateModelExchange` with any
//! arguments (an instance exactly when they are valid and the model offers Model Exchange), each
//! Model Exchange function with fuzzed times, states, lengths and NULL arguments, a few explicit
//! Euler steps in Continuous-Time Mode, and those steps repeated from a restored FMU state. Besides
//! the oracle's checks after every call (with [`transition`](super::oracle::transition) for the
//! state machines of both interfaces):
//! - a wrong `nContinuousStates` or `nEventIndicators`, a NULL array or out-argument, a
//!   non-finite time or state is never OK;
//! - OK out-arguments say what a model without events says: no discrete update, no event, no
//!   end, no next event time; the numbers are the model's; the nominals are positive;
//! - the states read back are the states set, the time is the time set;
//! - integrating again from a restored FMU state repeats the first run bit for bit.

// The C names of the statuses are matched on as constants.
#![allow(non_upper_case_globals)]

use super::oracle::{bits, status_ok};
use super::version::V3;
use super::Host;
use fmu::fmi3::c::*;
use fmu::state::State;
use fmu_host::{FmuStates, Instance3, StateArg};

/// The Model Exchange operations.
pub(super) const OPS: u8 = 4;

/// An ME read of `n` reals of an instance (`fmi3GetContinuousStates` and the like).
type Read = fn(&Instance3<'static>, Option<&mut [f64]>, usize) -> fmi3Status;

/// The reads: name, function, whether the length is the number of event indicators.
const READS: [(&str, Read, bool); 4] = [
    (
        "fmi3GetContinuousStateDerivatives",
        Instance3::fmi3GetContinuousStateDerivatives,
        false,
    ),
    (
        "fmi3GetContinuousStates",
        Instance3::fmi3GetContinuousStates,
        false,
    ),
    (
        "fmi3GetNominalsOfContinuousStates",
        Instance3::fmi3GetNominalsOfContinuousStates,
        false,
    ),
    (
        "fmi3GetEventIndicators",
        Instance3::fmi3GetEventIndicators,
        true,
    ),
];

impl Host<'_> {
    pub(super) fn op_me3(&mut self, s: usize, code: u8) {
        match code {
            0 => self.instantiate3(s, true),
            1 => self.me_call3(s),
            2 => {
                let n = 1 + self.input.below(16);
                let h = self.input.step();
                self.integrate3(s, n, h);
            }
            _ => self.replay_integration3(s),
        }
    }

    /// One Model Exchange function, with a time or states (possibly non-finite), a length
    /// (the model's or another, the array possibly NULL) and NULL out-arguments from the input.
    fn me_call3(&mut self, s: usize) {
        let which = self.input.u8() % 12;
        let n = match self.input.u8() % 4 {
            0 => self.input.below(2 * self.nx + 2),
            _ => self.nx,
        };
        let null = (self.input.u8() % 16 == 0).then(|| self.input.below(6));
        let mut values: Vec<f64> = (0..n).map(|_| self.input.f64()).collect();
        let valid = values.iter().all(|v| v.is_finite()) && null.is_none();
        match which {
            0 => {
                self.plain_me3(s, "fmi3EnterEventMode");
            }
            1 => {
                let (mut flags, mut next) = ([true; 5], f64::NAN);
                let status = self.call_in::<V3>(s, "fmi3UpdateDiscreteStates", |i| {
                    let [a, b, c, d, e] = &mut flags;
                    let outs = [a, b, c, d, e].map(Some);
                    let mut outs = outs
                        .into_iter()
                        .enumerate()
                        .map(|(k, o)| o.filter(|_| null != Some(k)));
                    let outs = std::array::from_fn(|_| outs.next().flatten());
                    i.fmi3UpdateDiscreteStates(outs, (null != Some(5)).then_some(&mut next))
                });
                if status_ok(status) {
                    assert!(
                        null.is_none() && flags == [false; 5],
                        "fmi3UpdateDiscreteStates: {flags:?}"
                    );
                }
            }
            2 => {
                self.plain_me3(s, "fmi3EnterContinuousTimeMode");
            }
            3 => {
                let (mut enter, mut end) = (true, true);
                let status = self.call_in::<V3>(s, "fmi3CompletedIntegratorStep", |i| {
                    let outs = (
                        (null != Some(0)).then_some(&mut enter),
                        (null != Some(1)).then_some(&mut end),
                    );
                    i.fmi3CompletedIntegratorStep(true, outs.0, outs.1)
                });
                if status_ok(status) {
                    assert!(
                        null.is_none_or(|k| k > 1) && !enter && !end,
                        "fmi3CompletedIntegratorStep: {enter} {end}"
                    );
                }
            }
            4 => {
                let t = values.first().copied().unwrap_or(0.0);
                let status = self.call_in::<V3>(s, "fmi3SetTime", |i| i.fmi3SetTime(t));
                assert!(
                    !status_ok(status) || t.is_finite(),
                    "fmi3SetTime({t}) accepted"
                );
            }
            5 => {
                let x = null.is_none().then_some(&values[..]);
                let status = self.call_in::<V3>(s, "fmi3SetContinuousStates", |i| {
                    i.fmi3SetContinuousStates(x, n)
                });
                let accepted = status_ok(status) && self.slots3[s].is_some();
                assert!(
                    !accepted || (valid && n == self.nx),
                    "fmi3SetContinuousStates accepted {n}: {values:?}"
                );
            }
            6..=9 => {
                let (name, read, indicators) = READS[usize::from(which - 6)];
                let out = null.is_none().then_some(&mut values[..]);
                let status = self.call_in::<V3>(s, name, |i| read(i, out, n));
                let expected = if indicators { 0 } else { self.nx };
                if status_ok(status) && self.slots3[s].is_some() {
                    assert!(
                        n == expected && (null.is_none() || n == 0),
                        "{name} accepted a length {n}"
                    );
                    if name == "fmi3GetNominalsOfContinuousStates" {
                        assert!(
                            values.iter().all(|&v| v.is_finite() && v > 0.0),
                            "nominals {values:?}"
                        );
                    }
                }
            }
            _ => {
                let (name, expected) = if which == 10 {
                    ("fmi3GetNumberOfContinuousStates", self.nx)
                } else {
                    ("fmi3GetNumberOfEventIndicators", 0)
                };
                let mut got = usize::MAX;
                let status = self.call_in::<V3>(s, name, |i| {
                    let out = null.is_none().then_some(&mut got);
                    if which == 10 {
                        i.fmi3GetNumberOfContinuousStates(out)
                    } else {
                        i.fmi3GetNumberOfEventIndicators(out)
                    }
                });
                if status_ok(status) && self.slots3[s].is_some() {
                    assert_eq!((null, got), (None, expected), "{name}");
                }
            }
        }
    }

    fn plain_me3(&mut self, s: usize, name: &str) -> fmi3Status {
        let f = if name == "fmi3EnterEventMode" {
            Instance3::fmi3EnterEventMode
        } else {
            Instance3::fmi3EnterContinuousTimeMode
        };
        self.call_in::<V3>(s, name, f)
    }

    /// The continuous states (or derivatives: `which` 0) of slot `s`; `None` unless OK.
    fn read3(&mut self, s: usize, which: usize) -> Option<Vec<f64>> {
        let (name, read, _) = READS[which];
        let mut x = vec![f64::NAN; self.nx];
        let nx = self.nx;
        let status = self.call_in::<V3>(s, name, |i| read(i, Some(&mut x), nx));
        status_ok(status).then_some(x)
    }

    /// Brings an ME instance of slot `s` from Instantiated, Initialization Mode or Event Mode
    /// to Continuous-Time Mode; whether it is there.
    fn reach_continuous3(&mut self, s: usize) -> bool {
        let Some(slot) = self.slots3[s].as_ref() else {
            return false;
        };
        if !slot.model_exchange {
            return false;
        }
        if self.state_of::<V3>(s) == Some(State::Instantiated) {
            self.call_in::<V3>(s, "fmi3EnterInitializationMode", |i| {
                i.fmi3EnterInitializationMode(false, 0.0, 0.0, false, 0.0)
            });
        }
        if self.state_of::<V3>(s) == Some(State::InitializationMode) {
            self.call_in::<V3>(
                s,
                "fmi3ExitInitializationMode",
                Instance3::fmi3ExitInitializationMode,
            );
        }
        if self.state_of::<V3>(s) == Some(State::EventMode) {
            self.plain_me3(s, "fmi3EnterContinuousTimeMode");
        }
        self.state_of::<V3>(s) == Some(State::ContinuousTimeMode)
    }

    /// Up to `n` explicit Euler steps of size `h` in Continuous-Time Mode (reached first): the
    /// statuses and the bit patterns of the states after each step.
    fn integrate3(&mut self, s: usize, n: usize, h: f64) -> Vec<(fmi3Status, Vec<u64>)> {
        let mut run = Vec::new();
        if !self.reach_continuous3(s) {
            return run;
        }
        let Some(mut t) = self.time_of3(s) else {
            return run;
        };
        for _ in 0..n {
            let (Some(x), Some(dx)) = (self.read3(s, 1), self.read3(s, 0)) else {
                break;
            };
            let next: Vec<f64> = x.iter().zip(&dx).map(|(x, d)| x + h * d).collect();
            t += h;
            let set_time = self.call_in::<V3>(s, "fmi3SetTime", |i| i.fmi3SetTime(t));
            let nx = self.nx;
            let set = self.call_in::<V3>(s, "fmi3SetContinuousStates", |i| {
                i.fmi3SetContinuousStates(Some(&next), nx)
            });
            if !(status_ok(set_time) && status_ok(set)) {
                run.push((set_time.max(set), bits(&next)));
                break;
            }
            assert_eq!(
                self.time_of3(s).map(f64::to_bits),
                Some(t.to_bits()),
                "time after fmi3SetTime"
            );
            let back = self
                .read3(s, 1)
                .expect("fmi3GetContinuousStates after a set");
            assert_eq!(
                bits(&back),
                bits(&next),
                "states read back after fmi3SetContinuousStates"
            );
            let (mut enter, mut end) = (true, true);
            let done = self.call_in::<V3>(s, "fmi3CompletedIntegratorStep", |i| {
                i.fmi3CompletedIntegratorStep(true, Some(&mut enter), Some(&mut end))
            });
            run.push((done, bits(&back)));
            if !status_ok(done) {
                break;
            }
        }
        run
    }

    /// `time` (`fmi3GetFloat64`) of slot `s`, if OK.
    fn time_of3(&mut self, s: usize) -> Option<f64> {
        let time = [self.nvars];
        let mut t = [f64::NAN];
        let status = self.call_in::<V3>(s, "fmi3GetFloat64", |i| {
            i.fmi3GetFloat64(Some(&time), 1, Some(&mut t), 1)
        });
        status_ok(status).then_some(t[0])
    }

    /// Get a state in Continuous-Time Mode, integrate, restore, integrate again: the two runs
    /// agree bit for bit.
    fn replay_integration3(&mut self, s: usize) {
        let n = 1 + self.input.below(8);
        let h = self.input.step();
        if !self.reach_continuous3(s) || !self.new_state_slot::<V3>(s) {
            return;
        }
        let mut p = None;
        let status = self.call_in::<V3>(s, "fmi3GetFMUState", |i| {
            let (status, id) = i.get_fmu_state(StateArg::New);
            p = id;
            status
        });
        assert!(status_ok(status), "fmi3GetFMUState in Continuous-Time Mode");
        let first = self.integrate3(s, n, h);
        let status = self.call_in::<V3>(s, "fmi3SetFMUState", |i| i.set_fmu_state(p));
        assert!(status_ok(status), "fmi3SetFMUState of a fresh state");
        let second = self.integrate3(s, n, h);
        assert_eq!(
            first, second,
            "an integration repeated from a restored state differs"
        );
        self.free_fresh::<V3>(s, p);
    }
}
