//! 1. Both model crates export the same `fmi2*` symbols (`fmu::export_fmu!`), and this crate
//!    links both as rlibs to call their Rust API: the linker is told to keep the first
//!    definition. No code here calls those symbols by name (the benches call the layer's
//!    generic functions or resolve the symbols in the shared libraries with `dlsym`), so which
//!    one it keeps does not matter. (Fat LTO merges the crates before linking and cannot be
//!    told so: `scripts/bench` builds with `CARGO_PROFILE_BENCH_LTO=false`.)
//! 2. Compiles the C logger of `tests/allocations.rs` (stable Rust cannot define the variadic
//!    `fmi2CallbackLogger`) and links it into the test binaries only.

fn main() {
    println!("cargo:rerun-if-changed=tests/support/logger.c");
    println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
    let objects = cc::Build::new()
        .file("tests/support/logger.c")
        .warnings(true)
        .cargo_metadata(false)
        .compile_intermediates();
    for object in objects {
        println!("cargo:rustc-link-arg-tests={}", object.display());
    }
}
