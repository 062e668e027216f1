//! Numerical faults of the plant: pushed to diverge by a huge input, it answers
//! `fmi2Discard` (`fmi3Discard`) with the last good time, keeps finite outputs of that time, and
//! is as good as new after `fmi2Reset` (`fmi3Reset`).

use fmu::c::*;
use fmu::fmi3::c::{fmi3Status_fmi3Discard, fmi3Status_fmi3OK};
use fmu::state::State;
use fmu_host::Sink;
use fmu_host::{Instance, Instance3};
use tcipc_plant::{vr, Plant};

const OUTPUTS: [u32; 7] = [
    vr::theta1,
    vr::dtheta1,
    vr::theta2,
    vr::dtheta2,
    vr::xi,
    vr::xt1,
    vr::xt2,
];

/// `n` clean steps of 1 ms from a freshly initialized instance: the outputs after each.
fn clean_run(host: &mut Instance, n: usize) -> Vec<Vec<u64>> {
    host.initialize();
    let h = 1e-3;
    (0..n)
        .map(|i| {
            assert_eq!(host.do_step(i as f64 * h, h), fmi2Status_fmi2OK);
            host.reals(&OUTPUTS).iter().map(|x| x.to_bits()).collect()
        })
        .collect()
}

#[test]
fn huge_input_discards_with_last_good_time_and_reset_recovers() {
    let mut reference = Instance::quiet::<Plant>();
    let expected = clean_run(&mut reference, 200);

    let mut host = Instance::with_sink::<Plant>("plant", Some(Sink::recording()), true);
    host.initialize();
    let h = 1e-3;
    for i in 0..10 {
        assert_eq!(host.do_step(i as f64 * h, h), fmi2Status_fmi2OK);
    }
    let t = 10.0 * h;
    assert_eq!(
        host.set_reals(&[vr::U1, vr::U2], &[1e12, -1e12]),
        fmi2Status_fmi2OK
    );
    host.take_records();
    let status = host.do_step(t, 1.0);
    assert_eq!(status, fmi2Status_fmi2Discard, "{:?}", host.take_records());
    assert_eq!(host.state(), Some(State::StepDiscarded));
    let last = host.last_successful_time();
    assert!((t..t + 1.0).contains(&last), "last successful time {last}");
    let outputs = host.reals(&OUTPUTS);
    assert!(outputs.iter().all(|x| x.is_finite()), "{outputs:?}");
    let records = host.take_records();
    assert!(
        records.iter().any(|r| r.status == fmi2Status_fmi2Discard
            && r.category == "logStatusDiscard"
            && r.message.starts_with("fmi2DoStep: ")),
        "{records:?}"
    );

    // Usable again after fmi2Reset: the same run as a fresh instance, bit for bit.
    assert_eq!(host.fmi2Reset(), fmi2Status_fmi2OK);
    assert_eq!(host.state(), Some(State::Instantiated));
    assert_eq!(clean_run(&mut host, 200), expected);
}

/// The same through FMI 3.0: `fmi3Discard` asks to terminate (`terminateSimulation`), with
/// `lastSuccessfulTime` in `[t, t + 1)`, and after `fmi3Reset` the instance runs as a fresh one.
#[test]
fn fmi3_huge_input_discards_asking_to_terminate_and_reset_recovers() {
    let run = |i: &Instance3, n: usize| -> Vec<Vec<u64>> {
        i.initialize();
        let mut out = [0.0; OUTPUTS.len()];
        (0..n)
            .map(|k| {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), fmi3Status_fmi3OK);
                assert_eq!(i.get_float64_into(&OUTPUTS, &mut out), fmi3Status_fmi3OK);
                out.iter().map(|x| x.to_bits()).collect()
            })
            .collect()
    };
    let expected = run(&Instance3::with_sink::<Plant>("fresh", None, false), 200);
    let host = Instance3::of::<Plant>("plant3");
    assert_eq!(run(&host, 10).len(), 10);
    assert_eq!(
        host.set_float64(&[vr::U1, vr::U2], &[1e12, -1e12]),
        fmi3Status_fmi3OK
    );
    host.take_records();
    let (mut event, mut terminate, mut early, mut last) = (true, false, true, f64::NAN);
    let t = 0.01;
    let status = host.fmi3DoStep(
        (t, 1.0, false),
        Some(&mut event),
        Some(&mut terminate),
        Some(&mut early),
        Some(&mut last),
    );
    assert_eq!(status, fmi3Status_fmi3Discard, "{:?}", host.take_records());
    assert_eq!((event, terminate, early), (false, true, false));
    assert!((t..t + 1.0).contains(&last), "lastSuccessfulTime {last}");
    assert_eq!(host.state(), Some(State::StepDiscarded));
    assert!(host
        .take_records()
        .iter()
        .any(|r| r.status == fmi3Status_fmi3Discard
            && r.category == "logStatusDiscard"
            && r.message.starts_with("fmi3DoStep: ")));
    assert_eq!(host.fmi3Reset(), fmi3Status_fmi3OK);
    assert_eq!(run(&host, 200), expected);
}
