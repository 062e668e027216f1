//! What the packager's tests share.

use std::path::PathBuf;

/// The debug cdylib cargo built for `lib` as a dependency of this test (`target/debug/deps`).
pub fn debug_library(lib: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().join(format!("lib{lib}.so"))
}

/// `name` under the test's temporary directory, created.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}
