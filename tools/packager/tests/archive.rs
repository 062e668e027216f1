//! The `.fmu` archive: its entries, their fixed metadata, byte-identical repeat builds, and the
//! check of the library's exported FMI functions.

#![forbid(unsafe_code)]

use fmu_packager::platform::{Binary, HOST, PLATFORMS};
use fmu_packager::{entries, models, package, zip, Entry, Fmi, REQUIRED_SYMBOLS};
use std::io::Read;
use std::process::Command;

mod common;

use common::{debug_library, out_dir};

#[test]
fn zip_is_deterministic_with_fixed_metadata() {
    let files = [
        Entry {
            path: "a.txt".into(),
            bytes: b"hello hello hello".to_vec(),
            mode: 0o644,
        },
        Entry {
            path: "bin/b.so".into(),
            bytes: vec![7; 10_000],
            mode: 0o755,
        },
    ];
    let one = zip(&files).unwrap();
    std::thread::sleep(std::time::Duration::from_millis(1100));
    let two = zip(&files).unwrap();
    assert_eq!(one, two, "a second archive a second later differs");

    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(one)).unwrap();
    let names: Vec<&str> = archive.file_names().collect();
    assert_eq!(names, ["a.txt", "bin/b.so"]);
    for (i, mode) in [(0, 0o644), (1, 0o755)] {
        let mut f = archive.by_index(i).unwrap();
        assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
        assert_eq!(f.unix_mode().unwrap() & 0o777, mode);
        let t = f.last_modified().unwrap();
        assert_eq!(
            (t.year(), t.month(), t.day(), t.hour(), t.minute()),
            (1980, 1, 1, 0, 0)
        );
        let mut bytes = Vec::new();
        f.read_to_end(&mut bytes).unwrap();
        assert_eq!(bytes, files[i].bytes);
    }
}

#[test]
fn fmu_entries_in_fixed_order() {
    let root = fmu_packager::workspace_root();
    // FMI 2.0's platform name and FMI 3.0's platform tuple
    let fmi2 = [
        "linux64/{}.so",
        "win64/{}.dll",
        "win32/{}.dll",
        "darwin64/{}.dylib",
    ];
    let fmi3 = [
        "x86_64-linux/{}.so",
        "x86_64-windows/{}.dll",
        "x86-windows/{}.dll",
        "aarch64-linux/{}.so",
        "x86_64-darwin/{}.dylib",
        "aarch64-darwin/{}.dylib",
    ];
    for (fmi, folders) in [(Fmi::V2, &fmi2[..]), (Fmi::V3, &fmi3[..])] {
        for m in models() {
            // one fake binary of every platform: FMI 2.0 has no name for two of them
            let binaries: Vec<_> = PLATFORMS.iter().map(|p| (p, b"\x7fELF".to_vec())).collect();
            let e = entries(&m, fmi, &root, &binaries).unwrap();
            let paths: Vec<&str> = e.iter().map(|e| e.path.as_str()).collect();
            let mut expected = vec!["modelDescription.xml".to_owned()];
            expected.extend(
                folders
                    .iter()
                    .map(|f| format!("binaries/{}", f.replace("{}", m.id))),
            );
            expected.push("documentation/index.html".into());
            if root.join(m.crate_dir).join("README.md").is_file() {
                expected.push("documentation/README.md".into());
            }
            assert_eq!(paths, expected);
            let xml = match fmi {
                Fmi::V2 => (m.model_description)(),
                Fmi::V3 => (m.model_description_fmi3)(),
            };
            assert_eq!(e[0].bytes, xml.unwrap().into_bytes());
        }
    }
}

/// `documentation/index.html` of each archive states the archive's FMI version and exactly
/// the interfaces its model description declares; neither names the other version's
/// functions or statuses.
#[test]
fn the_documentation_names_the_archives_version_and_interfaces() {
    let root = fmu_packager::workspace_root();
    for fmi in Fmi::ALL {
        for m in models() {
            let binaries: Vec<_> = PLATFORMS.iter().map(|p| (p, b"\x7fELF".to_vec())).collect();
            let e = entries(&m, fmi, &root, &binaries).unwrap();
            let text = |path: &str| {
                let entry = e.iter().find(|e| e.path == path).unwrap();
                String::from_utf8(entry.bytes.clone()).unwrap()
            };
            let (xml, html) = (
                text("modelDescription.xml"),
                text("documentation/index.html"),
            );
            let (version, other) = match fmi {
                Fmi::V2 => ("2.0", "fmi3"),
                Fmi::V3 => ("3.0", "fmi2"),
            };
            assert!(
                !xml.contains(other) && !html.contains(other),
                "{} {fmi:?}",
                m.id
            );
            assert!(xml.contains(&format!("fmiVersion=\"{version}\"")));
            let row = format!("<th scope=\"row\">FMI version</th><td>{version}</td>");
            assert!(html.contains(&row), "{} {fmi:?}: no {row}", m.id);
            let declared: Vec<&str> = [
                ("<ModelExchange", "Model Exchange"),
                ("<CoSimulation", "Co-Simulation"),
            ]
            .into_iter()
            .filter(|(element, _)| xml.contains(element))
            .map(|(_, title)| title)
            .collect();
            let row = format!(
                "<th scope=\"row\">Interfaces</th><td>{}</td>",
                declared.join(", ")
            );
            assert!(html.contains(&row), "{} {fmi:?}: no {row}", m.id);
            let platforms = match fmi {
                Fmi::V2 => {
                    "linux64 (Linux on x86-64), win64 (64-bit Windows), win32 (32-bit Windows), \
                     darwin64 (macOS on Intel (10.13 or later))"
                }
                Fmi::V3 => {
                    "x86_64-linux (Linux on x86-64), x86_64-windows (64-bit Windows), \
                     x86-windows (32-bit Windows), aarch64-linux (Linux on 64-bit ARM), \
                     x86_64-darwin (macOS on Intel (10.13 or later)), aarch64-darwin (macOS on \
                     Apple silicon (11.0 or later))"
                }
            };
            let row = format!("<th scope=\"row\">Platforms</th><td>{platforms}</td>");
            assert!(html.contains(&row), "{} {fmi:?}: no {row}", m.id);
        }
    }
}

#[test]
fn packaging_twice_gives_identical_fmus() {
    let root = fmu_packager::workspace_root();
    for m in models() {
        // The library read once: other builds in the same target directory may replace it.
        let lib = std::fs::read(debug_library(m.lib)).unwrap();
        let binaries = [(HOST, lib)];
        let a = zip(&entries(&m, Fmi::V2, &root, &binaries).unwrap()).unwrap();
        let b = zip(&entries(&m, Fmi::V2, &root, &binaries).unwrap()).unwrap();
        assert!(a == b, "{}: two archives of the same inputs differ", m.id);
    }
}

#[test]
fn package_writes_the_fmu_named_by_its_identifier() {
    let root = fmu_packager::workspace_root();
    for m in models() {
        let path = package(&m, &root, &debug_library(m.lib), &out_dir("fmu")).unwrap();
        assert!(path.ends_with(format!("{}.fmu", m.id)));
        let file = std::fs::File::open(&path).unwrap();
        let archive = zip::ZipArchive::new(file).unwrap();
        let so = format!("binaries/linux64/{}.so", m.id);
        assert!(archive.file_names().any(|n| n == so), "{}: no {so}", m.id);
    }
}

#[test]
fn the_libraries_export_every_fmi_function() {
    for m in models() {
        let lib = std::fs::read(debug_library(m.lib)).unwrap();
        for fmi in Fmi::ALL {
            HOST.check(&lib, fmi.required_symbols())
                .unwrap_or_else(|e| panic!("{}: {e}", m.id));
        }
    }
}

#[test]
fn a_missing_export_is_named() {
    // This test binary is an ELF with a dynamic symbol table but no FMI functions.
    let elf = std::fs::read(std::env::current_exe().unwrap()).unwrap();
    let e = HOST.check(&elf, REQUIRED_SYMBOLS).unwrap_err();
    assert!(
        e.contains("fmi2GetTypesPlatform") && e.contains("fmi2GetStringStatus"),
        "{e}"
    );
    assert!(HOST
        .check(b"not an elf", REQUIRED_SYMBOLS)
        .unwrap_err()
        .contains("not a shared library"));
    assert!(
        HOST.check(b"\x7fELF\x02\x01", REQUIRED_SYMBOLS).is_err(),
        "a truncated ELF is refused"
    );
}

/// The `object` crate's reading of the Linux library against binutils': the FMI functions
/// (`nm -D`) and the `NEEDED` libraries (`readelf -d`).
#[test]
fn the_binary_read_agrees_with_nm_and_readelf() {
    let lib = debug_library(models()[0].lib);
    let (Ok(nm), Ok(readelf)) = (
        Command::new("nm")
            .args(["-D", "--defined-only", "--format=posix"])
            .arg(&lib)
            .output(),
        Command::new("readelf").arg("-d").arg(&lib).output(),
    ) else {
        eprintln!("skipped: no nm or readelf");
        return;
    };
    // nm's POSIX format: "name type value size"; T/W/i are defined functions.
    let mut functions: Vec<String> = String::from_utf8_lossy(&nm.stdout)
        .lines()
        .filter_map(|l| {
            let mut f = l.split_whitespace();
            let (name, kind) = (f.next()?, f.next()?);
            matches!(kind, "T" | "W" | "i").then(|| name.split('@').next().unwrap().to_owned())
        })
        .filter(|n| n.starts_with("fmi2") || n.starts_with("fmi3"))
        .collect();
    functions.sort();
    functions.dedup();
    // readelf: " 0x... (NEEDED)  Shared library: [libc.so.6]"
    let needed: Vec<String> = String::from_utf8_lossy(&readelf.stdout)
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| Some(l.split('[').nth(1)?.trim_end_matches(']').to_owned()))
        .collect();
    let b = Binary::read(&std::fs::read(&lib).unwrap()).unwrap();
    assert!(functions.len() > 100, "{functions:?}");
    assert_eq!(b.functions, functions);
    assert!(!needed.is_empty());
    assert_eq!(b.libraries, needed);
}
