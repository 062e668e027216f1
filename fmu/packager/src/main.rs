//! `fmu-packager`: model descriptions, documentation and `.fmu` archives of the project's models.
//!
//! ```text
//! fmu-packager write                                  writes modelDescription/<id>.xml
//! fmu-packager check                                  fails if those differ from the declarations
//! fmu-packager package [--target-dir DIR] [--out DIR] writes DIR/<id>.fmu (default target, dist)
//! fmu-packager markdown                               prints the README variable tables
//! ```

use fmu_packager::{models, package, stale_descriptions, workspace_root, write_if_changed};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str =
    "usage: fmu-packager write | check | package [--target-dir DIR] [--out DIR] | markdown";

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
    let mut target_dir =
        std::env::var_os("CARGO_TARGET_DIR").map_or_else(|| root.join("target"), PathBuf::from);
    let mut out = root.join("dist");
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
            _ => return Err(format!("unexpected argument {o:?}\n{USAGE}")),
        }
    }
    match command.as_str() {
        "write" => {
            for m in models() {
                let xml = (m.model_description)().map_err(|e| e.to_string())?;
                let path = m.committed_xml(&root);
                let changed = write_if_changed(&path, xml.as_bytes())?;
                print(&format!(
                    "{}{}\n",
                    path.display(),
                    if changed { "" } else { " (unchanged)" }
                ))?;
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
            for m in models() {
                let library = m.library(&target_dir);
                print(&format!(
                    "{}\n",
                    package(&m, &root, &library, &out)?.display()
                ))?;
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
