//! Compiles the C logger of `tests/allocations.rs` (stable Rust cannot define the variadic
//!    `fmi2CallbackLogger`) and links it into the test binaries only.

fn main() {
    println!("cargo:rerun-if-changed=tests/support/logger.c");
    let objects = cc::Build::new()
        .file("tests/support/logger.c")
        .warnings(true)
        .cargo_metadata(false)
        .compile_intermediates();
    for object in objects {
        println!("cargo:rustc-link-arg-tests={}", object.display());
    }
}
