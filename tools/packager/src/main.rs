//! `fmu-packager`: model descriptions, documentation and `.fmu` archives of the project's models.
//!
//! ```text
//! fmu-packager write                                  writes modelDescription/<id>.xml
//! fmu-packager check                                  fails if those differ from the declarations
//! fmu-packager package [--target-dir DIR] [--out DIR] [--target TRIPLE]...
//!                                                     writes DIR/<id>.fmu (default target, dist),
//!                                                     with the binaries of each cross-built Rust
//!                                                     target given, and DIR/TcipcClosedLoop.ssp;
//!                                                     the same for FMI 3.0 in DIR/fmi3
//! fmu-packager markdown                               prints the README variable tables
//! fmu-packager exports FILE                           lists the FMI functions a .so, .dll or
//!                                                     .dylib exports, its platform, minimum
//!                                                     macOS version and libraries; fails where
//!                                                     `package` would refuse it
//! ```
#![forbid(unsafe_code)]

use fmu_packager::platform::{self, Binary, Platform};
use fmu_packager::{
    models, package_fmi, ssp, stale_descriptions, workspace_root, write_if_changed, Fmi,
    REQUIRED_SYMBOLS,
};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: fmu-packager write | check | package [--target-dir DIR] [--out DIR] [--target TRIPLE]... | markdown | exports FILE";

/// Prints `text`; a closed pipe (`| head`) is no error of the packager.
fn print(text: &str) -> Result<(), String> {
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("stdout: {e}")),
        _ => Ok(()),
    }
}

fn run(args: &[String]) -> Result<(), String> {
    let root = workspace_root();
    let (command, options) = args.split_first().ok_or(USAGE)?;
    if command == "exports" {
        let [file] = options else {
            return Err(USAGE.into());
        };
        return exports(file);
    }
    let mut target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let mut out = root.join("dist");
    let mut cross: Vec<&'static Platform> = Vec::new();
    let mut rest = options.iter();
    while let Some(o) = rest.next() {
        let mut value = || {
            rest.next()
                .map(PathBuf::from)
                .ok_or_else(|| format!("{o} needs a value\n{USAGE}"))
        };
        match o.as_str() {
            "--target-dir" if command == "package" => target_dir = value()?,
            "--out" if command == "package" => out = value()?,
            "--target" if command == "package" => {
                let triple = value()?;
                let triple = triple.to_string_lossy();
                let p = platform::of_target(&triple)
                    .filter(|p| *p != platform::HOST)
                    .ok_or_else(|| format!("no cross-built platform for the target {triple}"))?;
                cross.push(p);
            }
            _ => return Err(format!("unexpected argument {o:?}\n{USAGE}")),
        }
    }
    match command.as_str() {
        "write" => {
            for m in models() {
                let xml = (m.model_description)().map_err(|e| e.to_string())?;
                let fmi3 = (m.model_description_fmi3)().map_err(|e| e.to_string())?;
                for (path, xml) in [
                    (m.committed_xml(&root), xml),
                    (m.committed_xml_fmi3(&root), fmi3),
                ] {
                    let changed = write_if_changed(&path, xml.as_bytes())?;
                    print(&format!(
                        "{}{}\n",
                        path.display(),
                        if changed { "" } else { " (unchanged)" }
                    ))?;
                }
            }
        }
        "check" => {
            let stale = stale_descriptions(&root)?;
            if !stale.is_empty() {
                let list: Vec<String> = stale.iter().map(|p| p.display().to_string()).collect();
                return Err(format!(
                    "{} differ from the declarations: run `cargo run -p fmu-packager -- write`",
                    list.join(", ")
                ));
            }
        }
        "package" => {
            for fmi in Fmi::ALL {
                for m in models() {
                    let library = m.library(&target_dir);
                    let binaries: Vec<_> = cross
                        .iter()
                        .map(|p| (*p, p.library(&m, &target_dir)))
                        .collect();
                    let path = package_fmi(&m, fmi, &root, &library, &binaries, &out)?;
                    print(&format!("{}\n", path.display()))?;
                }
                // The closed loop as an SSP system, packing the FMUs just written.
                print(&format!("{}\n", ssp::package(fmi, &out)?.display()))?;
            }
        }
        "markdown" => {
            for m in models() {
                print(&format!("### {}\n\n{}\n", m.id, (m.markdown)()))?;
            }
        }
        _ => return Err(format!("unknown command {command:?}\n{USAGE}")),
    }
    Ok(())
}

/// `exports FILE`: the FMI functions an FMU binary exports and what it depends on, checked
/// like `package` checks them (against the FMI 2.0 functions).
fn exports(file: &str) -> Result<(), String> {
    let bytes = std::fs::read(file).map_err(|e| format!("{file}: {e}"))?;
    let b = Binary::read(&bytes).map_err(|e| format!("{file}: {e}"))?;
    let p = platform::PLATFORMS
        .iter()
        .find(|p| (p.format, p.architecture) == (b.format, b.architecture))
        .ok_or_else(|| {
            format!(
                "{file}: {:?} for {:?} is no platform of the FMUs",
                b.format, b.architecture
            )
        })?;
    let mut text: String = b.functions.iter().map(|n| format!("{n}\n")).collect();
    text.push_str(&format!("platform: {} ({})\n", p.fmi3, p.target));
    if let Some((major, minor)) = b.macos {
        text.push_str(&format!("minimum macOS: {major}.{minor}\n"));
    }
    if let Some(name) = &b.install_name {
        text.push_str(&format!("install name: {name}\n"));
    }
    text.push_str(&format!("imports: {}\n", b.libraries.join(" ")));
    print(&text)?;
    p.check(&bytes, REQUIRED_SYMBOLS)
        .map(drop)
        .map_err(|e| format!("{file}: {e}"))
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-packager: {e}");
            ExitCode::FAILURE
        }
    }
}
