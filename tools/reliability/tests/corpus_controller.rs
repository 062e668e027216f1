//! Replays the controller's fuzz corpus (`fuzz/corpus/controller`) through the fuzz harness on stable
//! Rust: every input that the fuzzer kept (and every crash reproducer added to it) still runs
//! without a broken invariant.

#[test]
fn controller_corpus_replays_clean() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus/controller");
    let n = reliability::harness::replay::<ftsmc_controller::Controller>(&dir);
    assert!(n > 0, "empty corpus in {}", dir.display());
}
