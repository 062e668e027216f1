//! FMU states (FMI 2.0.5 section 2.1.8): restoring one and stepping on reproduces the original
//! run bit for bit, in memory and through serialization; a truncated, corrupt or foreign blob
//! is refused with fmi2Error and a message, never a crash.
mod common;

use common::vr;
use common::*;
use fmu::c::*;
use fmu::fmi2;
use fmu::state::State;
use std::ptr::null_mut;

const OUTPUTS: [u32; 3] = [vr::x, vr::v, vr::a];

/// Steps `n` times from `t` with a changing input and input derivatives; returns the bits of
/// every output after every step.
fn run_on(f: &Fmu<Osc>, t0: f64, n: usize) -> Vec<u64> {
    let mut bits = Vec::new();
    let mut t = t0;
    for i in 0..n {
        assert_eq!(f.set_real(vr::u, (t * 3.0).sin()), OK);
        let (order, value) = (1, (t * 3.0).cos() * 3.0);
        assert_eq!(
            unsafe { fmi2::fmi2SetRealInputDerivatives::<Osc>(f.c, &vr::u, 1, &order, &value) },
            OK
        );
        if i == n / 2 {
            // A tunable parameter changes half-way.
            assert_eq!(f.set_real(vr::d, 0.3), OK);
        }
        assert_eq!(f.step(t, 0.05), OK, "{}", f.last_error());
        t += 0.05;
        let (s, values) = f.get_reals(&OUTPUTS);
        assert_eq!(s, OK);
        bits.extend(values.iter().map(|x| x.to_bits()));
    }
    bits
}

fn started() -> Fmu<Osc> {
    let f = Fmu::<Osc>::new("state");
    assert_eq!(f.set_integer(vr::method, 2), OK);
    f.init();
    run_on(&f, 0.0, 7);
    f
}

const T_SAVED: f64 = 7.0 * 0.05;

#[test]
fn restoring_reproduces_the_run_bit_for_bit() {
    let f = started();
    let mut t = 0.0;
    for _ in 0..7 {
        t += 0.05;
    }
    let saved = f.get_state();
    let original = run_on(&f, t, 20);
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(run_on(&f, t, 20), original);
    // Again, after other steps moved the instance on.
    assert_eq!(f.set_state(saved), OK);
    assert_eq!(run_on(&f, t, 20), original);
    f.free_state(saved);
}

#[test]
fn serialized_states_reproduce_the_run_in_another_instance() {
    let f = started();
    let mut t = 0.0;
    for _ in 0..7 {
        t += 0.05;
    }
    assert!((t - T_SAVED).abs() < 1e-12);
    let saved = f.get_state();
    let blob = f.serialize(saved);
    let original = run_on(&f, t, 20);

    let g = Fmu::<Osc>::new("other");
    let (s, restored) = g.deserialize(&blob);
    assert_eq!(s, OK, "{}", g.last_error());
    assert_eq!(g.set_state(restored), OK);
    assert_eq!(g.state(), State::StepComplete);
    assert_eq!(run_on(&g, t, 20), original);
    // Serialization is deterministic.
    assert_eq!(g.serialize(restored), blob);
    g.free_state(restored);
    f.free_state(saved);
}

/// `fmi2GetFMUstate` with a non-NULL `*FMUstate` overwrites that state; the free sets NULL.
#[test]
fn get_overwrites_an_existing_state() {
    let f = started();
    let mut s = f.get_state();
    let before = s;
    let t_before = f.get_real(vr::x);
    assert_eq!(f.step(T_SAVED, 0.05), OK, "{}", f.last_error());
    let x_after = f.get_real(vr::x);
    assert_eq!(unsafe { fmi2::fmi2GetFMUstate::<Osc>(f.c, &mut s) }, OK);
    assert_eq!(s, before, "the same state object is reused");
    assert_eq!(f.step(T_SAVED + 0.05, 0.05), OK, "{}", f.last_error());
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.get_real(vr::x), x_after);
    assert_ne!(f.get_real(vr::x), t_before);
    // Freeing NULL is fine; freeing sets NULL.
    let mut none: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { fmi2::fmi2FreeFMUstate::<Osc>(f.c, &mut none) }, OK);
    f.free_state(s);
}

/// The state machine state is part of an FMU state: restoring one taken in Initialization
/// Mode goes back there.
#[test]
fn the_state_machine_state_is_restored() {
    let f = Fmu::<Osc>::new("modes");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    let s = f.get_state();
    assert_eq!(f.exit(), OK);
    assert_eq!(f.set_state(s), OK);
    assert_eq!(f.state(), State::InitializationMode);
    f.free_state(s);
}

/// A state of another model, or a pointer to something else, is refused.
#[test]
fn foreign_state_pointers_are_refused() {
    let f = Fmu::<Osc>::new("foreign");
    f.init();
    let b = Fmu::<Bare>::new("bare");
    b.init();
    let bare_state = b.get_state();
    assert_eq!(f.set_state(bare_state), ERROR);
    assert!(has(
        &f.messages(),
        "fmi2SetFMUstate: FMUstate was not made by this FMU's fmi2GetFMUstate"
    ));
    b.free_state(bare_state);
    let g = Fmu::<Osc>::new("null-state");
    assert_eq!(g.set_state(null_mut()), ERROR);
    assert!(has(&g.messages(), "fmi2SetFMUstate: FMUstate is NULL"));
}

/// Every blob that is not a complete, intact state of this model is refused with a message;
/// each refusal leaves the instance in the error state, from which a reset recovers.
#[test]
fn truncated_corrupt_and_foreign_blobs_are_refused() {
    let f = started();
    let saved = f.get_state();
    let blob = f.serialize(saved);
    f.free_state(saved);
    let g = Fmu::<Osc>::new("checker");
    let refuse = |bytes: &[u8], expected: &str| {
        g.clear_log();
        let (s, state) = g.deserialize(bytes);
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
        assert_eq!(g.state(), State::Error);
        assert_eq!(g.reset(), OK);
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
    let (s, state) = g.deserialize(&padded);
    assert_eq!(s, OK, "{}", g.last_error());
    g.free_state(state);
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
    let saved = f.get_state();
    let mut size = 0;
    assert_eq!(
        unsafe { fmi2::fmi2SerializedFMUstateSize::<Osc>(f.c, saved, &mut size) },
        OK
    );
    let mut small = vec![0u8; size - 1];
    assert_eq!(
        unsafe {
            fmi2::fmi2SerializeFMUstate::<Osc>(f.c, saved, small.as_mut_ptr().cast(), small.len())
        },
        ERROR
    );
    assert!(has(&f.messages(), &format!("fmi2SerializeFMUstate: expected a size >= {size} (fmi2SerializedFMUstateSize) but was {}", size - 1)));
    assert_eq!(f.reset(), OK);
    assert_eq!(
        unsafe { fmi2::fmi2SerializeFMUstate::<Osc>(f.c, saved, null_mut(), size) },
        ERROR
    );
    assert!(has(&f.messages(), "serializedState is NULL"));
    assert_eq!(f.reset(), OK);
    assert_eq!(
        unsafe { fmi2::fmi2SerializedFMUstateSize::<Osc>(f.c, saved, null_mut()) },
        ERROR
    );
    assert!(has(
        &f.messages(),
        "fmi2SerializedFMUstateSize: size is NULL"
    ));
    assert_eq!(f.reset(), OK);
    f.free_state(saved);
}

/// Only the instance that made a state frees it (its fmi2FreeInstance would free it again
/// otherwise); fmi2FreeInstance frees the states left (section 2.1.5), which `scripts/asan`
/// and `scripts/valgrind` would report as leaks if it did not.
#[test]
fn states_belong_to_the_instance_that_made_them() {
    let a = started();
    let b = Fmu::<Osc>::new("other");
    let s = a.get_state();
    let mut p = s;
    assert_eq!(unsafe { fmi2::fmi2FreeFMUstate::<Osc>(b.c, &mut p) }, ERROR);
    assert!(
        b.last_error().contains("not made by this instance"),
        "{}",
        b.last_error()
    );
    assert_eq!(p, s);
    // `a` keeps one on purpose: dropping `a` calls fmi2FreeInstance.
    let _kept = a.get_state();
    a.free_state(s);
}
