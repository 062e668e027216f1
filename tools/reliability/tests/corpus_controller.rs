//! Replays the controller's fuzz corpus (`fuzz/seeds/controller` and `fuzz/corpus.zip`) through
//! the fuzz harness on stable Rust: every input that the fuzzer kept, every seed and every crash
//! reproducer still runs without a broken invariant.

mod corpus;

#[test]
fn controller_corpus_replays_clean() {
    let inputs = corpus::corpus("controller");
    assert!(inputs.len() > 100, "{} inputs", inputs.len());
    reliability::harness::replay::<ftsmc_controller::Controller>(&inputs);
}
