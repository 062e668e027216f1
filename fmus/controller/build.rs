//! On macOS the library's install name (`LC_ID_DYLIB`) is the name it has in the FMU, not the
//! path the linker wrote it to, which would put this machine's build folder into the archive.

fn main() {
    if std::env::var("CARGO_CFG_TARGET_VENDOR").as_deref() == Ok("apple") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-install_name,@rpath/FtsmcController.dylib");
    }
}
