//! Compiles the variadic C logger (`src/logger.c`) into this library, and so into everything
//! that links it: `fmi2CallbackLogger` is a C variadic function, which stable Rust can call but
//! not define.

fn main() {
    println!("cargo:rerun-if-changed=src/logger.c");
    cc::Build::new()
        .file("src/logger.c")
        .warnings(true)
        .compile("fmu_host_logger");
}
