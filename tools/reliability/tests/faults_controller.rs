//! Numerical faults of the controller: NaN or infinite measurements are refused at
//! `fmi2SetReal` with a message naming the variable, nothing of the call is stored, and after
//! recovery (`fmi2SetFMUstate` to a state before the fault, or `fmi2Reset`) the outputs equal
//! those of a clean run bit for bit: the integral of the FTSMC surface is not poisoned.

#![allow(non_upper_case_globals)]

use fmu::c::*;
use fmu::state::State;
use fmu_host::Sink;
use fmu_host::{FmuStates, Instance, StateArg};
use ftsmc_controller::vars::vr;
use ftsmc_controller::Controller;

const MEASUREMENTS: [u32; 4] = [vr::theta1, vr::dtheta1, vr::theta2, vr::dtheta2];

/// Every output of the controller.
fn all_outputs() -> Vec<u32> {
    (0..)
        .zip(<Controller as fmu::Model>::variables())
        .filter(|(_, v)| v.causality == fmu::Causality::Output)
        .map(|(vr, _)| vr)
        .collect()
}
const H: f64 = 1e-3;

/// A smooth measurement sequence (a decaying swing), the same for every run.
fn measurement(i: usize) -> [f64; 4] {
    let t = i as f64 * H;
    let d = (-t).exp();
    [
        0.3 * d * (3.0 * t).cos(),
        -0.3 * d * (3.0 * t).sin(),
        -0.5 * d * (2.0 * t).cos(),
        0.5 * d * (2.0 * t).sin(),
    ]
}

/// Steps `from..to` with clean measurements; the outputs (as bits) after each step.
fn run(host: &mut Instance, from: usize, to: usize) -> Vec<Vec<u64>> {
    (from..to)
        .map(|i| {
            assert_eq!(
                host.set_reals(&MEASUREMENTS, &measurement(i)),
                fmi2Status_fmi2OK
            );
            assert_eq!(host.do_step(i as f64 * H, H), fmi2Status_fmi2OK);
            host.reals(&all_outputs())
                .iter()
                .map(|x| x.to_bits())
                .collect()
        })
        .collect()
}

/// A controller logging into a recording sink (debug logging `on` or off), initialized and
/// stepped `k` clean steps; its outputs after them.
fn started(k: usize, on: bool) -> (Instance<'static>, Vec<Vec<u64>>) {
    let mut host = Instance::with_sink::<Controller>("ctl", Some(Sink::recording()), on);
    host.initialize();
    let outputs = run(&mut host, 0, k);
    (host, outputs)
}

fn clean(n: usize) -> Vec<Vec<u64>> {
    let mut host = Instance::quiet::<Controller>();
    host.initialize();
    run(&mut host, 0, n)
}

/// Sets one bad measurement after `k` clean steps; checks the refusal and its message.
fn refuse(host: &mut Instance, k: usize, bad: f64, which: usize) {
    let mut sample = measurement(k);
    let before = host.reals(&MEASUREMENTS);
    sample[which] = bad;
    host.take_records();
    assert_eq!(host.set_reals(&MEASUREMENTS, &sample), fmi2Status_fmi2Error);
    assert_eq!(host.state(), Some(State::Error));
    let records = host.take_records();
    let name = ["theta1", "dtheta1", "theta2", "dtheta2"][which];
    assert!(
        records.iter().any(|r| r.status == fmi2Status_fmi2Error
            && r.category == "logStatusError"
            && r.message.starts_with("fmi2SetReal: ")
            && r.message.contains(&format!("'{name}'"))
            && r.message.contains("finite")),
        "{records:?}"
    );
    // Nothing of the refused call was stored (values are readable in the error state).
    assert_eq!(
        host.reals(&MEASUREMENTS)
            .iter()
            .map(|x| x.to_bits())
            .collect::<Vec<_>>(),
        before.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    // A step is refused in the error state, so the integral cannot see the bad value.
    assert_eq!(host.do_step(k as f64 * H, H), fmi2Status_fmi2Error);
}

#[test]
fn non_finite_measurements_are_refused_and_restore_recovers_exactly() {
    let n = 300;
    let expected = clean(n);
    let k = 120;
    for (bad, which) in [
        (f64::NAN, 0),
        (f64::INFINITY, 1),
        (f64::NEG_INFINITY, 2),
        (-f64::NAN, 3),
    ] {
        let (mut host, mut outputs) = started(k, false);
        let saved = host.get_state();
        refuse(&mut host, k, bad, which);
        assert_eq!(host.set_fmu_state(Some(saved)), fmi2Status_fmi2OK);
        assert_eq!(host.state(), Some(State::ReadyToStep));
        outputs.extend(run(&mut host, k, n));
        assert_eq!(
            outputs, expected,
            "after restoring past {bad} in input {which}"
        );
        assert_eq!(host.free_fmu_state(StateArg::Live(saved)), (0, true));
    }
}

#[test]
fn non_finite_measurements_are_refused_and_reset_recovers_exactly() {
    let n = 200;
    let expected = clean(n);
    let (mut host, _) = started(50, true);
    refuse(&mut host, 50, f64::NAN, 0);
    assert_eq!(host.fmi2Reset(), fmi2Status_fmi2OK);
    assert_eq!(host.state(), Some(State::Instantiated));
    host.initialize();
    assert_eq!(run(&mut host, 0, n), expected);
}

#[test]
fn huge_finite_measurements_give_finite_outputs_or_a_refused_step() {
    // Finite but absurd measurements are accepted (no min/max on them); the step then either
    // gives finite outputs or is refused with a message (never a NaN torque with fmi2OK), and
    // a restore still recovers exactly.
    let n = 100;
    let expected = clean(n);
    let (mut host, mut outputs) = started(40, false);
    let saved = host.get_state();
    for x in [f64::MAX, -f64::MAX, 1e300, 1e10, 5e-324] {
        let status = host.set_reals(&MEASUREMENTS, &[x; 4]);
        assert_eq!(status, fmi2Status_fmi2OK);
        host.take_records();
        match host.do_step(40.0 * H, H) {
            fmi2Status_fmi2OK => {
                let u = host.reals(&all_outputs());
                assert!(u.iter().all(|v| v.is_finite()), "{x}: {u:?}");
            }
            fmi2Status_fmi2Error => {
                let records = host.take_records();
                assert!(
                    records.iter().any(|r| r.message.starts_with("fmi2DoStep: ")
                        && r.message.contains("not finite")),
                    "{x}: {records:?}"
                );
            }
            status => panic!("{x}: status {status}"),
        }
        assert_eq!(host.set_fmu_state(Some(saved)), fmi2Status_fmi2OK);
    }
    outputs.extend(run(&mut host, 40, n));
    assert_eq!(outputs, expected);
    assert_eq!(host.free_fmu_state(StateArg::Live(saved)), (0, true));
}
