//! FMU states (FMI 2.0.5 section 2.1.8): restoring one and stepping on reproduces the original
//! run bit for bit, in memory and through serialization; a truncated, corrupt or foreign blob
//! is refused with fmi2Error and a message, never a crash.
mod common;

use common::vr;
use common::*;
use fmu::c::*;
use fmu::state::State;
use std::ptr::null_mut;

const OUTPUTS: [u32; 3] = [vr::x, vr::v, vr::a];

/// Steps `n` times from `t` with a changing input and input derivatives; returns the bits of
/// every output after every step.
fn run_on(f: &Instance<'static>, t0: f64, n: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    let mut t = t0;
    for i in 0..n {
        assert_eq!(f.set_real(vr::u, (t * 3.0).sin()), OK);
        let (order, value) = (1, (t * 3.0).cos() * 3.0);
        assert_eq!(
            unsafe {
                (f.functions().fmi2SetRealInputDerivatives)(
                    f.component(),
                    &vr::u,
                    1,
                    &order,
                    &value,
                )
            },
            OK
        );
        if i == n / 2 {
            // A tunable parameter changes half-way.
            assert_eq!(f.set_real(vr::d, 0.3), OK);
        }
        assert_eq!(f.do_step(t, 0.05), OK, "{}", f.last_error());
        t += 0.05;
        let (s, values) = f.get_reals(&OUTPUTS);
        assert_eq!(s, OK);
        bits.extend(values.iter().map(|x| x.to_bits()));
    }
    bits
}

fn started() -> Instance<'static> {
    let f = Instance::of::<Osc>("state");
    assert_eq!(f.set_integer(vr::method, 2), OK);
    f.initialize();
    run_on(&f, 0.0, 7);
    f
}

const T_SAVED: f64 = 7.0 * 0.05;

/// The time after the steps of `started`, summed step by step as `run_on` sums it.
fn summed_start_time() -> f64 {
    (0..7).fold(0.0, |t, _| t + 0.05)
}

#[test]
fn restoring_reproduces_the_run_bit_for_bit() {
    let f = started();
    let t = summed_start_time();
    let saved = f.get_raw_state();
    let original = run_on(&f, t, 20);
    assert_eq!(unsafe { f.set_raw_state(saved) }, OK);
    assert_eq!(run_on(&f, t, 20), original);
    // Again, after other steps moved the instance on.
    assert_eq!(unsafe { f.set_raw_state(saved) }, OK);
    assert_eq!(run_on(&f, t, 20), original);
    unsafe { f.free_raw_state(saved) };
}

#[test]
fn serialized_states_reproduce_the_run_in_another_instance() {
    let f = started();
    let t = summed_start_time();
    assert!((t - T_SAVED).abs() < 1e-12);
    let saved = f.get_raw_state();
    let blob = unsafe { f.serialize_raw(saved) };
    let original = run_on(&f, t, 20);

    let g = Instance::of::<Osc>("other");
    let (s, restored) = g.deserialize_raw(&blob);
    assert_eq!(s, OK, "{}", g.last_error());
    assert_eq!(unsafe { g.set_raw_state(restored) }, OK);
    assert_eq!(g.state(), Some(State::ReadyToStep));
    assert_eq!(run_on(&g, t, 20), original);
    // Serialization is deterministic.
    assert_eq!(unsafe { g.serialize_raw(restored) }, blob);
    unsafe { g.free_raw_state(restored) };
    unsafe { f.free_raw_state(saved) };
}

/// `fmi2GetFMUstate` with a non-NULL `*FMUstate` overwrites that state; the free sets NULL.
#[test]
fn get_overwrites_an_existing_state() {
    let f = started();
    let mut s = f.get_raw_state();
    let before = s;
    let t_before = f.get_real(vr::x);
    assert_eq!(f.do_step(T_SAVED, 0.05), OK, "{}", f.last_error());
    let x_after = f.get_real(vr::x);
    assert_eq!(
        unsafe { (f.functions().fmi2GetFMUstate)(f.component(), &mut s) },
        OK
    );
    assert_eq!(s, before, "the same state object is reused");
    assert_eq!(f.do_step(T_SAVED + 0.05, 0.05), OK, "{}", f.last_error());
    assert_eq!(unsafe { f.set_raw_state(s) }, OK);
    assert_eq!(f.get_real(vr::x), x_after);
    assert_ne!(f.get_real(vr::x), t_before);
    // Freeing NULL is fine; freeing sets NULL.
    let mut none: fmi2FMUstate = null_mut();
    assert_eq!(
        unsafe { (f.functions().fmi2FreeFMUstate)(f.component(), &mut none) },
        OK
    );
    unsafe { f.free_raw_state(s) };
}

/// The state machine state is part of an FMU state: restoring one taken in Initialization
/// Mode goes back there.
#[test]
fn the_state_machine_state_is_restored() {
    let f = Instance::of::<Osc>("modes");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.fmi2EnterInitializationMode(), OK);
    let s = f.get_raw_state();
    assert_eq!(f.fmi2ExitInitializationMode(), OK);
    assert_eq!(unsafe { f.set_raw_state(s) }, OK);
    assert_eq!(f.state(), Some(State::InitializationMode));
    unsafe { f.free_raw_state(s) };
}

/// A state of another model, or a pointer to something else, is refused.
#[test]
fn foreign_state_pointers_are_refused() {
    let f = Instance::of::<Osc>("foreign");
    f.initialize();
    let b = Instance::of::<Bare>("bare");
    b.initialize();
    let bare_state = b.get_raw_state();
    assert_eq!(unsafe { f.set_raw_state(bare_state) }, ERROR);
    assert!(has(
        &f.messages(),
        "fmi2SetFMUstate: FMUstate was not made by this FMU's fmi2GetFMUstate"
    ));
    unsafe { b.free_raw_state(bare_state) };
    let g = Instance::of::<Osc>("null-state");
    assert_eq!(unsafe { g.set_raw_state(null_mut()) }, ERROR);
    assert!(has(&g.messages(), "fmi2SetFMUstate: FMUstate is NULL"));
}

/// Every blob that is not a complete, intact state of this model is refused with a message;
/// each refusal leaves the instance in the error state, from which a reset recovers.
#[test]
fn truncated_corrupt_and_foreign_blobs_are_refused() {
    let f = started();
    let saved = f.get_raw_state();
    let blob = unsafe { f.serialize_raw(saved) };
    unsafe { f.free_raw_state(saved) };
    let g = Instance::of::<Osc>("checker");
    let refuse = |bytes: &[u8], expected: &str| {
        g.take_records();
        let (s, state) = g.deserialize_raw(bytes);
        assert_eq!(s, ERROR, "accepted a bad blob ({expected})");
        assert!(state.is_null());
        let message = g.last_error();
        assert!(
            message.starts_with("fmi2DeSerializeFMUstate: "),
            "{message}"
        );
        assert!(
            message.contains(expected),
            "expected {expected:?} in {message:?}"
        );
        assert_eq!(g.state(), Some(State::Error));
        assert_eq!(g.fmi2Reset(), OK);
    };
    // Every truncation.
    for len in 0..blob.len() {
        refuse(&blob[..len], "");
    }
    refuse(&blob[..blob.len() - 1], "truncated or corrupt");
    refuse(&[], "header unreadable");
    // Every single flipped byte.
    for i in 0..blob.len() {
        let mut bad = blob.clone();
        bad[i] ^= 0x5a;
        refuse(&bad, "");
    }
    // Specific corruptions and their messages.
    let mut magic = blob.clone();
    magic[0] = b'X';
    refuse(&magic, "wrong magic");
    let mut version = blob.clone();
    version[8] = 99;
    refuse(
        &version,
        &format!(
            "expected FMU state format version {} but was 99",
            fmu::fmu_state::FORMAT_VERSION
        ),
    );
    let guid = guid::<Osc>();
    let guid = guid.as_bytes();
    let at = blob
        .windows(guid.len())
        .position(|w| w == guid)
        .expect("GUID in the header");
    let mut foreign = blob.clone();
    foreign[at + 1] = if foreign[at + 1] == b'0' { b'1' } else { b'0' };
    refuse(&foreign, "expected an FMU state of GUID");
    let mut payload = blob.clone();
    let last = payload.len() - 1;
    payload[last] ^= 1;
    refuse(&payload, "checksum mismatch");
    // A huge length prefix (the GUID's) must not allocate: bounded by the blob's size.
    let mut huge = blob.clone();
    huge[12..20].copy_from_slice(&u64::MAX.to_le_bytes());
    refuse(&huge, "header unreadable");
    // Trailing garbage is refused; zero padding (a larger buffer) is accepted.
    let mut trailing = blob.clone();
    trailing.extend_from_slice(&[1, 2, 3]);
    refuse(&trailing, "truncated or corrupt");
    let mut padded = blob.clone();
    padded.extend_from_slice(&[0; 16]);
    let (s, state) = g.deserialize_raw(&padded);
    assert_eq!(s, OK, "{}", g.last_error());
    unsafe { g.free_raw_state(state) };
    // Random bytes.
    let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
    for len in [1, 7, 64, 300, 4096] {
        let noise: Vec<u8> = (0..len)
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                x as u8
            })
            .collect();
        refuse(&noise, "");
    }
}

#[test]
fn serialize_checks_its_buffer() {
    let f = started();
    let saved = f.get_raw_state();
    let mut size = 0;
    assert_eq!(
        unsafe { (f.functions().fmi2SerializedFMUstateSize)(f.component(), saved, &mut size) },
        OK
    );
    let mut small = vec![0u8; size - 1];
    assert_eq!(
        unsafe {
            (f.functions().fmi2SerializeFMUstate)(
                f.component(),
                saved,
                small.as_mut_ptr().cast(),
                small.len(),
            )
        },
        ERROR
    );
    assert!(has(&f.messages(), &format!("fmi2SerializeFMUstate: expected a size >= {size} (fmi2SerializedFMUstateSize) but was {}", size - 1)));
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(
        unsafe { (f.functions().fmi2SerializeFMUstate)(f.component(), saved, null_mut(), size) },
        ERROR
    );
    assert!(has(&f.messages(), "serializedState is NULL"));
    assert_eq!(f.fmi2Reset(), OK);
    assert_eq!(
        unsafe { (f.functions().fmi2SerializedFMUstateSize)(f.component(), saved, null_mut()) },
        ERROR
    );
    assert!(has(
        &f.messages(),
        "fmi2SerializedFMUstateSize: size is NULL"
    ));
    assert_eq!(f.fmi2Reset(), OK);
    unsafe { f.free_raw_state(saved) };
}

/// Only the instance that made a state frees it (its fmi2FreeInstance would free it again
/// otherwise); fmi2FreeInstance frees the states left (section 2.1.5), which `scripts/asan`
/// and `scripts/valgrind` would report as leaks if it did not.
#[test]
fn states_belong_to_the_instance_that_made_them() {
    let a = started();
    let b = Instance::of::<Osc>("other");
    let s = a.get_raw_state();
    let mut p = s;
    assert_eq!(
        unsafe { (b.functions().fmi2FreeFMUstate)(b.component(), &mut p) },
        ERROR
    );
    assert!(
        b.last_error().contains("not made by this instance"),
        "{}",
        b.last_error()
    );
    assert_eq!(p, s);
    // `a` keeps one on purpose: dropping `a` calls fmi2FreeInstance.
    let _kept = a.get_raw_state();
    unsafe { a.free_raw_state(s) };
}
