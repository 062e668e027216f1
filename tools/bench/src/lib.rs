//! Benchmarks of the project's FMUs (the figures are in `docs/performance.md`).
//!
//! - [`closed_loop`]: the paper's closed loop (docs/model.md scenario, Gauss-Seidel order) three
//!   ways: the model crates' Rust API directly, the layer's generic C functions in process
//!   (through `fmu_host`), and the packaged shared libraries through their C ABI (through
//!   rust-fmi's importer, the `fmi` crate).
//!
//! The benches are in `benches/`, the interleaved closed-loop ratio in `src/bin/closed_loop.rs`,
//! the plant's work-precision data in `src/bin/work_precision.rs`, the allocation counts in
//! `tests/allocations.rs`; `scripts/bench` runs them all.

#![forbid(unsafe_code)]

pub mod closed_loop;

use std::path::PathBuf;

/// The workspace root (this crate lives in `tools/bench/`).
#[must_use]
pub fn workspace_root() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// The shared library of `lib` (the `[lib] name` of an FMU crate) that the C ABI benches load:
/// `$BENCH_LIB_DIR/lib<lib>.so` if `BENCH_LIB_DIR` is set (`scripts/bench` points it at a copy
/// of the libraries it packaged, so that a concurrent build cannot swap them mid-run), else
/// `target/release/lib<lib>.so`.
#[must_use]
pub fn library_path(lib: &str) -> PathBuf {
    let dir = std::env::var_os("BENCH_LIB_DIR").map_or_else(
        || {
            std::env::var_os("CARGO_TARGET_DIR")
                .map_or_else(|| workspace_root().join("target"), PathBuf::from)
                .join("release")
        },
        PathBuf::from,
    );
    dir.join(format!("lib{lib}.so"))
}
