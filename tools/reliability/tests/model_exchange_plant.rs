//! The fuzz harness on pseudo-random inputs with the plant, which offers Model Exchange: a
//! quarter of its instantiations are Model Exchange instances, and one op in 17 is a Model
//! Exchange function (with fuzzed times, states and lengths), so that the invariants of the
//! harness (statuses, states, messages, the refusal of wrong lengths and non-finite values)
//! are checked over the Model Exchange state machine as over co-simulation.

/// xorshift64: the inputs are the same on every run.
fn bytes(seed: &mut u64, n: usize) -> Vec<u8> {
    (0..n)
        .map(|_| {
            *seed ^= *seed << 13;
            *seed ^= *seed >> 7;
            *seed ^= *seed << 17;
            (*seed >> 24) as u8
        })
        .collect()
}

#[test]
fn random_inputs_hold_the_invariants_over_both_interfaces() {
    let mut seed = 0x9e37_79b9_7f4a_7c15;
    for _ in 0..300 {
        let data = bytes(&mut seed, 600);
        reliability::harness::run::<tcipc_plant::Plant>(&data);
    }
}
