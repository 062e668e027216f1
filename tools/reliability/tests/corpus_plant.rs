//! Replays the plant's fuzz corpus (`fuzz/corpus/plant`) through the fuzz harness on stable
//! Rust: every input that the fuzzer kept (and every crash reproducer added to it) still runs
//! without a broken invariant.

#[test]
fn plant_corpus_replays_clean() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/plant");
    let n = reliability::harness::replay::<tcipc_plant::Plant>(&dir);
    assert!(n > 0, "empty corpus in {}", dir.display());
}
