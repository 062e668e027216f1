//! The packager links both model crates as rlibs, and each exports the same `#[no_mangle]`
//! `fmi2*` functions (`fmu::export_fmu!`), which only make sense inside that model's own
//! `cdylib`. The packager never calls them (it reads declarations and packages the `.so` files
//! cargo built), so the duplicates are allowed here, and only here.

fn main() {
    println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
}
