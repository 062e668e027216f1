//! Replays the plant's fuzz corpus (`fuzz/seeds/plant` and `fuzz/corpus.zip`) through the fuzz
//! harness on stable Rust: every input that the fuzzer kept, every seed and every crash
//! reproducer still runs without a broken invariant.

mod corpus;

#[test]
fn plant_corpus_replays_clean() {
    let inputs = corpus::corpus("plant");
    assert!(inputs.len() > 100, "{} inputs", inputs.len());
    reliability::harness::replay::<tcipc_plant::Plant>(&inputs);
}
