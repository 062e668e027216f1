//! The checks of a binary before it is packed: the reading of a PE32+ image built here
//! (exports, forwarders, imports), the refusal of missing FMI functions, of MinGW runtime DLLs
//! and of another architecture, and the real cross-compiled binaries where they were built.

#![forbid(unsafe_code)]

use fmu_packager::platform::{self, Binary, Platform, HOST, PLATFORMS};
use fmu_packager::{models, Fmi, REQUIRED_SYMBOLS};

fn win64() -> &'static Platform {
    platform::of_target("x86_64-pc-windows-gnu").unwrap()
}

const TEXT_VA: usize = 0x1000;
const TEXT_SIZE: usize = 0x2000;
const TEXT_RAW: usize = 0x200;

fn put16(b: &mut [u8], at: usize, v: u16) {
    b[at..at + 2].copy_from_slice(&v.to_le_bytes());
}

fn put32(b: &mut [u8], at: usize, v: usize) {
    b[at..at + 4].copy_from_slice(&u32::try_from(v).unwrap().to_le_bytes());
}

/// A PE32+ DLL with one executable section holding an export table of `exports` (each a
/// function in the section, or with `forward` a forwarder into the export directory) and
/// an import table of `imports`, laid out as the PE/COFF specification says.
fn pe(exports: &[&str], forward: &[&str], imports: &[&str]) -> Vec<u8> {
    let mut b = vec![0u8; TEXT_RAW + TEXT_SIZE];
    let off = |rva: usize| rva - TEXT_VA + TEXT_RAW;
    b[..2].copy_from_slice(b"MZ");
    put32(&mut b, 0x3c, 0x40);
    b[0x40..0x44].copy_from_slice(b"PE\0\0");
    let coff = 0x44;
    put16(&mut b, coff, 0x8664);
    put16(&mut b, coff + 2, 1);
    put16(&mut b, coff + 16, 240);
    let opt = coff + 20;
    put16(&mut b, opt, 0x20b);
    put32(&mut b, opt + 108, 16);
    let section = opt + 240;
    b[section..section + 5].copy_from_slice(b".text");
    put32(&mut b, section + 8, TEXT_SIZE);
    put32(&mut b, section + 12, TEXT_VA);
    put32(&mut b, section + 16, TEXT_SIZE);
    put32(&mut b, section + 20, TEXT_RAW);
    put32(&mut b, section + 36, 0x6000_0020); // code, execute, read

    // export directory at 0x1000 (40 bytes), its tables, then the names
    let names: Vec<&str> = exports.iter().chain(forward).copied().collect();
    let (dir, functions, name_ptrs, ordinals) = (0x1000, 0x1100, 0x1200, 0x1300);
    put32(&mut b, opt + 112, dir);
    // the export data: the directory, its tables and names (0x1000..0x2400)
    put32(&mut b, opt + 116, 0x1400);
    put32(&mut b, off(dir) + 20, names.len());
    put32(&mut b, off(dir) + 24, names.len());
    put32(&mut b, off(dir) + 28, functions);
    put32(&mut b, off(dir) + 32, name_ptrs);
    put32(&mut b, off(dir) + 36, ordinals);
    let mut strings = 0x1400;
    for (i, name) in names.iter().enumerate() {
        // a function in the section, or (a forwarder) an address inside the export directory
        let address = if i < exports.len() {
            0x2c00 + i
        } else {
            dir + 8
        };
        put32(&mut b, off(functions) + 4 * i, address);
        put32(&mut b, off(name_ptrs) + 4 * i, strings);
        put16(&mut b, off(ordinals) + 2 * i, u16::try_from(i).unwrap());
        b[off(strings)..off(strings) + name.len()].copy_from_slice(name.as_bytes());
        strings += name.len() + 1;
    }
    assert!(strings < 0x2400, "names overflow the test layout");

    // import descriptors at 0x2400 (20 bytes each, zero-terminated), their names at 0x2600
    put32(&mut b, opt + 120, 0x2400);
    put32(&mut b, opt + 124, 20 * (imports.len() + 1));
    let mut strings = 0x2600;
    for (i, dll) in imports.iter().enumerate() {
        put32(&mut b, off(0x2400) + 20 * i + 12, strings);
        b[off(strings)..off(strings) + dll.len()].copy_from_slice(dll.as_bytes());
        strings += dll.len() + 1;
    }
    b
}

#[test]
fn reads_exports_and_imports_of_a_pe32_plus_dll() {
    let dll = pe(
        &["fmi2DoStep", "fmi2Reset", "helper"],
        &["fmi2Forwarded"],
        &["KERNEL32.dll", "msvcrt.dll"],
    );
    let b = Binary::read(&dll).unwrap();
    assert_eq!(
        b.functions,
        ["fmi2DoStep", "fmi2Reset"],
        "a forwarder is no function of the DLL, a helper no FMI function"
    );
    assert_eq!(b.libraries, ["KERNEL32.dll", "msvcrt.dll"]);
}

#[test]
fn a_complete_dll_with_system_imports_passes() {
    let dll = pe(
        REQUIRED_SYMBOLS,
        &[],
        &[
            "api-ms-win-core-synch-l1-2-0.dll",
            "KERNEL32.dll",
            "ntdll.dll",
        ],
    );
    win64().check(&dll, REQUIRED_SYMBOLS).unwrap();
}

#[test]
fn a_missing_function_and_a_mingw_runtime_are_named() {
    let some: Vec<&str> = REQUIRED_SYMBOLS
        .iter()
        .copied()
        .filter(|s| *s != "fmi2DoStep" && *s != "fmi2GetStringStatus")
        .collect();
    let dll = pe(
        &some,
        &[],
        &["KERNEL32.dll", "libgcc_s_seh-1.dll", "libwinpthread-1.dll"],
    );
    let e = win64().check(&dll, REQUIRED_SYMBOLS).unwrap_err();
    assert!(
        e.contains("does not export fmi2DoStep, fmi2GetStringStatus"),
        "{e}"
    );
    assert!(
        e.contains("depends on libgcc_s_seh-1.dll, libwinpthread-1.dll"),
        "{e}"
    );
    assert!(!e.contains("KERNEL32"), "{e}");
}

#[test]
fn what_is_not_a_pe32_plus_image_is_refused_without_panic() {
    let check = |b: &[u8]| win64().check(b, REQUIRED_SYMBOLS);
    assert!(check(b"\x7fELF")
        .unwrap_err()
        .contains("not a shared library"));
    let e = check(&std::fs::read(std::env::current_exe().unwrap()).unwrap()).unwrap_err();
    assert!(e.contains("is Elf for X86_64, not Pe for X86_64"), "{e}");
    let dll = pe(REQUIRED_SYMBOLS, &[], &["KERNEL32.dll"]);
    for cut in [0x30, 0x50, 0x150, 0x300, 0x1000] {
        assert!(check(&dll[..cut]).is_err(), "cut at {cut}");
    }
}

#[test]
fn system_dlls_are_matched_without_case() {
    assert!(win64().is_system_library("KERNEL32.DLL"));
    assert!(win64().is_system_library("api-ms-win-crt-runtime-l1-1-0.dll"));
    assert!(!win64().is_system_library("libstdc++-6.dll"));
    assert!(!HOST.is_system_library("api-ms-win-crt-runtime-l1-1-0.dll"));
    assert!(HOST.is_system_library("libc.so.6"));
    let mac = platform::of_target("aarch64-apple-darwin").unwrap();
    assert!(mac.is_system_library("/usr/lib/libSystem.B.dylib"));
    assert!(!mac.is_system_library("/usr/lib/libiconv.2.dylib"));
}

/// Every platform has its own folder in FMI 3.0 and at most one in FMI 2.0, and a Rust target.
#[test]
fn the_platforms_are_the_reference_fmus_six() {
    let fmi3: Vec<&str> = PLATFORMS.iter().map(|p| p.fmi3).collect();
    assert_eq!(
        fmi3,
        [
            "x86_64-linux",
            "x86_64-windows",
            "x86-windows",
            "aarch64-linux",
            "x86_64-darwin",
            "aarch64-darwin"
        ]
    );
    let fmi2: Vec<&str> = PLATFORMS.iter().filter_map(|p| p.folder(Fmi::V2)).collect();
    assert_eq!(fmi2, ["linux64", "win64", "win32", "darwin64"]);
    for p in &PLATFORMS {
        assert_eq!(platform::of_target(p.target), Some(p));
    }
}

/// The binaries `scripts/package` cross-compiled, where it did (each one missing is named):
/// the check passes, and they export the FMI functions of the Linux library.
#[test]
fn the_cross_compiled_binaries_pass_the_check() {
    let target = fmu_packager::workspace_root().join("target");
    for m in models() {
        // scripts/package builds them; `scripts/test` runs this test before it
        let Ok(linux) = std::fs::read(HOST.library(&m, &target)) else {
            eprintln!("skipped: no {}", HOST.library(&m, &target).display());
            continue;
        };
        let linux = Binary::read(&linux).unwrap();
        for p in &PLATFORMS[1..] {
            let path = p.library(&m, &target);
            let Ok(binary) = std::fs::read(&path) else {
                eprintln!("skipped: no {}", path.display());
                continue;
            };
            let b = p
                .check(&binary, REQUIRED_SYMBOLS)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            assert_eq!(b.functions, linux.functions, "{}", path.display());
            for fmi in Fmi::ALL {
                if let Some(folder) = p.folder(fmi) {
                    let entry = p.entry(&m, fmi, binary.clone()).unwrap();
                    let name = format!("binaries/{folder}/{}.{}", m.id, p.extension());
                    assert_eq!(entry.path, name);
                }
            }
        }
    }
}
