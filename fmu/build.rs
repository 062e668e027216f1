//! Compiles the C logger of the layer's tests (`tests/support/logger.c`) and links it into the
//! test binaries only: the library and the FMUs built from it never contain it.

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
