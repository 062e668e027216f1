//! The platforms of the FMUs' binaries: the Linux x86_64 library cargo builds on this machine
//! and the cross-built ones (`scripts/package`), each with its `binaries/` folder in FMI 2.0 and
//! FMI 3.0, and the checks of a binary before it is packed, read with the `object` crate: its
//! format and architecture, the FMI functions it exports, the libraries it depends on (only
//! what every installation of that system has), and for Mach-O the minimum macOS version and,
//! on arm64, a code signature (Apple silicon loads no unsigned code).

use crate::{Entry, Error, Fmi, Fmu};
use object::read::elf::{ElfFile, FileHeader};
use object::read::macho::{MachHeader, MachOFile};
use object::read::pe::{ImageNtHeaders, PeFile};
use object::{Architecture, BinaryFormat, Object};
use std::path::{Path, PathBuf};

/// One platform of the FMUs.
#[derive(Debug, PartialEq, Eq)]
pub struct Platform {
    /// The Rust target cargo builds it for.
    pub target: &'static str,
    /// The `binaries/` folder in FMI 2.0 (FMI 2.0 has no name for 64-bit ARM Linux).
    pub fmi2: Option<&'static str>,
    /// The `binaries/` folder in FMI 3.0 (its platform tuple).
    pub fmi3: &'static str,
    /// What a reader calls it.
    pub title: &'static str,
    pub format: BinaryFormat,
    pub architecture: Architecture,
    /// The libraries a binary may depend on (compared case-insensitively; on Windows the
    /// `api-ms-win-*` API sets too).
    pub system_libraries: &'static [&'static str],
    /// Mach-O: the newest minimum macOS version allowed, as (major, minor).
    pub macos: Option<(u32, u32)>,
}

/// DLLs a Windows installation provides; `api-ms-win-*` API sets are system DLLs too. No
/// MinGW runtime such as `libgcc_s_seh-1.dll` or `libwinpthread-1.dll`: Rust links those
/// statically on the `*-windows-gnu` targets, and an FMU must load on a machine without MinGW.
pub const SYSTEM_DLLS: &[&str] = &[
    "advapi32.dll",
    "bcrypt.dll",
    "bcryptprimitives.dll",
    "kernel32.dll",
    "msvcrt.dll",
    "ntdll.dll",
    "ole32.dll",
    "oleaut32.dll",
    "shell32.dll",
    "ucrtbase.dll",
    "user32.dll",
    "userenv.dll",
    "ws2_32.dll",
];

/// glibc's libraries and the GCC runtime every Linux distribution installs.
const GLIBC: &[&str] = &[
    "libc.so.6",
    "libm.so.6",
    "libgcc_s.so.1",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "ld-linux-x86-64.so.2",
    "ld-linux-aarch64.so.1",
];

/// macOS's C library, math and runtime in one (every other system library is optional).
const LIBSYSTEM: &[&str] = &["/usr/lib/libSystem.B.dylib"];

/// The platform of the library cargo builds here without `--target`.
pub const HOST: &Platform = &PLATFORMS[0];

/// Every platform, in the order of the archives' `binaries/` entries.
pub const PLATFORMS: [Platform; 6] = [
    Platform {
        target: "x86_64-unknown-linux-gnu",
        fmi2: Some("linux64"),
        fmi3: "x86_64-linux",
        title: "Linux on x86-64",
        format: BinaryFormat::Elf,
        architecture: Architecture::X86_64,
        system_libraries: GLIBC,
        macos: None,
    },
    Platform {
        target: "x86_64-pc-windows-gnu",
        fmi2: Some("win64"),
        fmi3: "x86_64-windows",
        title: "64-bit Windows",
        format: BinaryFormat::Pe,
        architecture: Architecture::X86_64,
        system_libraries: SYSTEM_DLLS,
        macos: None,
    },
    Platform {
        target: "i686-pc-windows-gnu",
        fmi2: Some("win32"),
        fmi3: "x86-windows",
        title: "32-bit Windows",
        format: BinaryFormat::Pe,
        architecture: Architecture::I386,
        system_libraries: SYSTEM_DLLS,
        macos: None,
    },
    Platform {
        target: "aarch64-unknown-linux-gnu",
        fmi2: None,
        fmi3: "aarch64-linux",
        title: "Linux on 64-bit ARM",
        format: BinaryFormat::Elf,
        architecture: Architecture::Aarch64,
        system_libraries: GLIBC,
        macos: None,
    },
    Platform {
        target: "x86_64-apple-darwin",
        fmi2: Some("darwin64"),
        fmi3: "x86_64-darwin",
        title: "macOS on Intel (10.13 or later)",
        format: BinaryFormat::MachO,
        architecture: Architecture::X86_64,
        system_libraries: LIBSYSTEM,
        macos: Some((10, 13)),
    },
    Platform {
        target: "aarch64-apple-darwin",
        fmi2: None,
        fmi3: "aarch64-darwin",
        title: "macOS on Apple silicon (11.0 or later)",
        format: BinaryFormat::MachO,
        architecture: Architecture::Aarch64,
        system_libraries: LIBSYSTEM,
        macos: Some((11, 0)),
    },
];

/// The platform of a Rust target, if the FMUs have one.
#[must_use]
pub fn of_target(target: &str) -> Option<&'static Platform> {
    PLATFORMS.iter().find(|p| p.target == target)
}

impl Platform {
    /// Its `binaries/` folder in an FMI `fmi` archive, if that version names it.
    #[must_use]
    pub fn folder(&self, fmi: Fmi) -> Option<&'static str> {
        match fmi {
            Fmi::V2 => self.fmi2,
            Fmi::V3 => Some(self.fmi3),
        }
    }

    /// The file name extension of its shared libraries.
    #[must_use]
    pub fn extension(&self) -> &'static str {
        match self.format {
            BinaryFormat::Pe => "dll",
            BinaryFormat::MachO => "dylib",
            _ => "so",
        }
    }

    /// The library cargo builds for `model` on this platform under `target_dir`
    /// (`--target` for every platform but [`HOST`]).
    #[must_use]
    pub fn library(&self, model: &Fmu, target_dir: &Path) -> PathBuf {
        let dir = if self == HOST {
            target_dir.join("release")
        } else {
            target_dir.join(self.target).join("release")
        };
        let prefix = if self.format == BinaryFormat::Pe {
            ""
        } else {
            "lib"
        };
        dir.join(format!("{prefix}{}.{}", model.lib, self.extension()))
    }

    /// The archive entry of `model`'s `binary` in its FMI `fmi` FMU, if that version names
    /// this platform.
    #[must_use]
    pub fn entry(&self, model: &Fmu, fmi: Fmi, binary: Vec<u8>) -> Option<Entry> {
        Some(Entry {
            path: format!(
                "binaries/{}/{}.{}",
                self.folder(fmi)?,
                model.id,
                self.extension()
            ),
            bytes: binary,
            mode: 0o755,
        })
    }

    /// Whether `name` is a library every installation of this platform has.
    #[must_use]
    pub fn is_system_library(&self, name: &str) -> bool {
        let lower = name.to_ascii_lowercase();
        (self.format == BinaryFormat::Pe && lower.starts_with("api-ms-win-"))
            || self
                .system_libraries
                .iter()
                .any(|s| s.to_ascii_lowercase() == lower)
    }

    /// Checks `binary` for an FMU of this platform: its format and architecture, every FMI
    /// function of `required` exported, only system libraries depended on, and for Mach-O the
    /// minimum macOS version, an `@rpath/` install name and (arm64) a code signature. Returns what it read; the error
    /// names everything that is wrong.
    pub fn check(&self, binary: &[u8], required: &[&str]) -> Result<Binary, Error> {
        let b = Binary::read(binary)?;
        if (b.format, b.architecture) != (self.format, self.architecture) {
            return Err(format!(
                "is {:?} for {:?}, not {:?} for {:?} ({})",
                b.format, b.architecture, self.format, self.architecture, self.target
            ));
        }
        let mut problems = Vec::new();
        let missing: Vec<&str> = required
            .iter()
            .copied()
            .filter(|s| b.functions.binary_search_by(|e| e.as_str().cmp(s)).is_err())
            .collect();
        if !missing.is_empty() {
            problems.push(format!(
                "does not export {} (is fmu::export_fmu! called in its FMU crate's root?)",
                missing.join(", ")
            ));
        }
        let foreign: Vec<&str> = b
            .libraries
            .iter()
            .map(String::as_str)
            .filter(|l| !self.is_system_library(l))
            .collect();
        if !foreign.is_empty() {
            problems.push(format!(
                "depends on {}, which {} does not provide (link it statically)",
                foreign.join(", "),
                self.title
            ));
        }
        if let Some((major, minor)) = self.macos {
            match b.macos {
                None => problems.push("states no minimum macOS version".into()),
                Some(v) if v > (major, minor) => problems.push(format!(
                    "needs macOS {}.{} or later, more than {major}.{minor} (set \
                     MACOSX_DEPLOYMENT_TARGET)",
                    v.0, v.1
                )),
                Some(_) => {}
            }
            match &b.install_name {
                Some(name) if name.starts_with("@rpath/") => {}
                name => problems.push(format!(
                    "has the install name {}, not @rpath/<name> (the build folder would leak \
                     into the archive)",
                    name.as_deref().unwrap_or("(none)")
                )),
            }
            if self.architecture == Architecture::Aarch64 && !b.signed {
                problems.push("has no code signature, which Apple silicon requires".into());
            }
        }
        if problems.is_empty() {
            Ok(b)
        } else {
            Err(problems.join("; "))
        }
    }
}

/// What the checks read of a shared library.
#[derive(Debug)]
pub struct Binary {
    pub format: BinaryFormat,
    pub architecture: Architecture,
    /// The `fmi2*` and `fmi3*` functions it exports (Mach-O's leading underscore removed),
    /// sorted.
    pub functions: Vec<String>,
    /// The libraries it depends on, in the order of the binary.
    pub libraries: Vec<String>,
    /// Mach-O: the minimum macOS version, (major, minor).
    pub macos: Option<(u32, u32)>,
    /// Mach-O: whether it carries a code signature (`LC_CODE_SIGNATURE`).
    pub signed: bool,
    /// Mach-O: its install name (`LC_ID_DYLIB`).
    pub install_name: Option<String>,
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

impl Binary {
    /// Reads an ELF, PE or (thin) Mach-O shared library.
    pub fn read(binary: &[u8]) -> Result<Self, Error> {
        let file = object::File::parse(binary).map_err(|e| format!("not a shared library: {e}"))?;
        let strip = |name: &[u8]| {
            let name = text(name);
            match file.format() {
                BinaryFormat::MachO => name.strip_prefix('_').map(str::to_owned).unwrap_or(name),
                _ => name,
            }
        };
        let mut functions: Vec<String> = file
            .exports()
            .map_err(|e| format!("export table: {e}"))?
            .iter()
            .map(|e| strip(e.name()))
            .filter(|n| n.starts_with("fmi2") || n.starts_with("fmi3"))
            .collect();
        functions.sort();
        functions.dedup();
        let (mut macos, mut signed, mut install_name) = (None, false, None);
        let libraries = match &file {
            object::File::Elf32(elf) => needed(elf)?,
            object::File::Elf64(elf) => needed(elf)?,
            object::File::MachO32(m) => dylibs(m, &mut macos, &mut signed, &mut install_name)?,
            object::File::MachO64(m) => dylibs(m, &mut macos, &mut signed, &mut install_name)?,
            object::File::Pe32(pe) => dlls(pe)?,
            object::File::Pe64(pe) => dlls(pe)?,
            _ => return Err(format!("{:?} is no format of the FMUs", file.format())),
        };
        Ok(Self {
            format: file.format(),
            architecture: file.architecture(),
            functions,
            libraries,
            macos,
            signed,
            install_name,
        })
    }
}

/// The `DT_NEEDED` libraries of an ELF file.
fn needed<H: FileHeader>(elf: &ElfFile<'_, H>) -> Result<Vec<String>, Error> {
    let table = elf
        .elf_dynamic_table()
        .map_err(|e| format!("dynamic section: {e}"))?;
    let mut out = Vec::new();
    for d in table.iter() {
        if d.tag == object::elf::DT_NEEDED {
            out.push(text(
                table
                    .string(d)
                    .map_err(|e| format!("dynamic section: {e}"))?,
            ));
        }
    }
    Ok(out)
}

/// The DLLs a PE image imports, in the order of its import directory (also those it imports
/// by ordinal only).
fn dlls<H: ImageNtHeaders>(pe: &PeFile<'_, H>) -> Result<Vec<String>, Error> {
    let bad = |e: object::Error| format!("import table: {e}");
    let Some(table) = pe.import_table().map_err(bad)? else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    let mut descriptors = table.descriptors().map_err(bad)?;
    while let Some(d) = descriptors.next().map_err(bad)? {
        out.push(text(
            table.name(d.name.get(object::LittleEndian)).map_err(bad)?,
        ));
    }
    Ok(out)
}

/// The dylibs a Mach-O file loads, its minimum macOS version, whether it is signed and its
/// install name.
fn dylibs<H: MachHeader>(
    m: &MachOFile<'_, H>,
    macos: &mut Option<(u32, u32)>,
    signed: &mut bool,
    install_name: &mut Option<String>,
) -> Result<Vec<String>, Error> {
    use object::read::macho::LoadCommandVariant;
    let bad = |e: object::Error| format!("load commands: {e}");
    let endian = m.endian();
    let version = |v: u32| (v >> 16, (v >> 8) & 0xff);
    let mut out = Vec::new();
    let mut commands = m.macho_load_commands().map_err(bad)?;
    while let Some(c) = commands.next().map_err(bad)? {
        match c.variant().map_err(bad)? {
            LoadCommandVariant::Dylib(d) => {
                out.push(text(c.string(endian, d.dylib.name).map_err(bad)?));
            }
            LoadCommandVariant::IdDylib(d) => {
                *install_name = Some(text(c.string(endian, d.dylib.name).map_err(bad)?));
            }
            LoadCommandVariant::BuildVersion(b) => *macos = Some(version(b.minos.get(endian))),
            LoadCommandVariant::VersionMin(v) => *macos = Some(version(v.version.get(endian))),
            LoadCommandVariant::LinkeditData(l)
                if l.cmd.get(endian) == object::macho::LC_CODE_SIGNATURE =>
            {
                *signed = true;
            }
            _ => {}
        }
    }
    Ok(out)
}
