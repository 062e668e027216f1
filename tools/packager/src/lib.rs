//! Writes the project's `modelDescription/*.xml`, and packages each model's release library
//! with its model description and documentation into a deterministic `dist/<id>.fmu` (FMI 2.0)
//! and `dist/fmi3/<id>.fmu` (FMI 3.0, [`Fmi`]).
//!
//! Deterministic means byte-identical on every run from the same sources: fixed entry order,
//! timestamps (1980-01-01, the earliest a ZIP can carry), permissions and compression level.

#![forbid(unsafe_code)]

pub mod platform;
pub mod ssp;

use fmu::xml::DeclarationError;
use fmu::Model;
use platform::{Platform, HOST};
use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// One model of the project, as the packager needs it.
#[derive(Clone, Copy)]
pub struct Fmu {
    /// `modelIdentifier`: the name of the `.fmu`, the `.so` in it and the committed XML.
    pub id: &'static str,
    /// The crate's folder in the workspace (holds its optional `README.md`).
    pub crate_dir: &'static str,
    /// The `[lib] name` of the model's FMU crate (`fmus/`): cargo writes `lib<lib>.so`.
    pub lib: &'static str,
    pub model_description: fn() -> Result<String, DeclarationError>,
    /// The FMI 3.0 `modelDescription.xml`, from the same declaration.
    pub model_description_fmi3: fn() -> Result<String, DeclarationError>,
    /// `documentation/index.html` of the archive of an FMI version with binaries for the
    /// platforms given.
    pub html: fn(fmu::Fmi, &[String]) -> String,
    pub markdown: fn() -> String,
}

impl Fmu {
    fn of<M: Model>(crate_dir: &'static str, lib: &'static str) -> Self {
        Self {
            id: M::INFO.model_identifier,
            crate_dir,
            lib,
            model_description: || fmu::xml::describe(fmu::Fmi::V2, &M::INFO, M::variables()),
            model_description_fmi3: || fmu::xml::describe(fmu::Fmi::V3, &M::INFO, M::variables()),
            html: fmu::docs::html::<M>,
            markdown: fmu::docs::markdown_table::<M>,
        }
    }

    /// `modelDescription/<id>.xml` under `root`.
    #[must_use]
    pub fn committed_xml(&self, root: &Path) -> PathBuf {
        root.join("modelDescription")
            .join(format!("{}.xml", self.id))
    }

    /// `modelDescription/fmi3/<id>.xml` under `root`: the FMI 3.0 description.
    #[must_use]
    pub fn committed_xml_fmi3(&self, root: &Path) -> PathBuf {
        root.join("modelDescription")
            .join("fmi3")
            .join(format!("{}.xml", self.id))
    }

    /// The release library cargo builds for this model under `target_dir`.
    #[must_use]
    pub fn library(&self, target_dir: &Path) -> PathBuf {
        target_dir
            .join("release")
            .join(format!("lib{}.so", self.lib))
    }
}

/// Every model of the project, in a fixed order.
#[must_use]
pub fn models() -> [Fmu; 2] {
    [
        Fmu::of::<tcipc_plant::Plant>("plant", "tcipc_plant_fmu"),
        Fmu::of::<ftsmc_controller::Controller>("controller", "ftsmc_controller_fmu"),
    ]
}

/// The FMI version of an archive: what it is named, holds and must export.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi {
    /// FMI 2.0: `<out>/<id>.fmu`, FMI 2.0's platform names (`binaries/linux64`, ...).
    V2,
    /// FMI 3.0: `<out>/fmi3/<id>.fmu`, FMI 3.0's platform tuples (`binaries/x86_64-linux`, ...).
    V3,
}

impl Fmi {
    /// Every version the project packages, in the order `package` writes them.
    pub const ALL: [Self; 2] = [Self::V2, Self::V3];

    /// The folder under `out` that holds this version's archives.
    #[must_use]
    pub fn dir(self, out: &Path) -> PathBuf {
        match self {
            Self::V2 => out.to_path_buf(),
            Self::V3 => out.join("fmi3"),
        }
    }

    /// This version as the FMI layer knows it.
    #[must_use]
    pub fn layer(self) -> fmu::Fmi {
        match self {
            Self::V2 => fmu::Fmi::V2,
            Self::V3 => fmu::Fmi::V3,
        }
    }

    /// `model`'s `modelDescription.xml` in this version.
    pub fn model_description(self, model: &Fmu) -> Result<String, Error> {
        match self {
            Self::V2 => (model.model_description)(),
            Self::V3 => (model.model_description_fmi3)(),
        }
        .map_err(|e| e.to_string())
    }

    /// The functions the binaries of this version's FMU must export.
    #[must_use]
    pub fn required_symbols(self) -> &'static [&'static str] {
        match self {
            Self::V2 => REQUIRED_SYMBOLS,
            Self::V3 => REQUIRED_SYMBOLS_FMI3,
        }
    }
}

/// The workspace root (the packager lives in `tools/packager`).
#[must_use]
pub fn workspace_root() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    std::fs::canonicalize(&root).unwrap_or(root)
}

/// Every function an FMI 2.0 co-simulation FMU exports (FMI 2.0.5 sections 2.1 and 4.2).
pub const REQUIRED_SYMBOLS: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// An error of the packager, with what it concerns.
pub type Error = String;

/// One file of an archive: its path in the archive, its bytes, its Unix permissions.
pub struct Entry {
    pub path: String,
    pub bytes: Vec<u8>,
    pub mode: u32,
}

/// A ZIP archive of `entries`, in their order, deterministic: fixed timestamps, permissions
/// and deflate level, no extra fields.
pub fn zip(entries: &[Entry]) -> Result<Vec<u8>, Error> {
    let mut w = ZipWriter::new(Cursor::new(Vec::new()));
    for e in entries {
        let options = SimpleFileOptions::default()
            .compression_method(CompressionMethod::Deflated)
            .compression_level(Some(6))
            .last_modified_time(DateTime::default())
            .unix_permissions(e.mode);
        w.start_file(e.path.as_str(), options)
            .map_err(|err| format!("{}: {err}", e.path))?;
        w.write_all(&e.bytes)
            .map_err(|err| format!("{}: {err}", e.path))?;
    }
    let cursor = w.finish().map_err(|e| e.to_string())?;
    Ok(cursor.into_inner())
}

/// The entries of `model`'s FMI `fmi` FMU with `binaries`, each for its platform (in the
/// order of [`platform::PLATFORMS`]; a platform this FMI version has no name for is left out),
/// which its documentation lists.
pub fn entries(
    model: &Fmu,
    fmi: Fmi,
    root: &Path,
    binaries: &[(&Platform, Vec<u8>)],
) -> Result<Vec<Entry>, Error> {
    let mut entries = vec![Entry {
        path: "modelDescription.xml".into(),
        bytes: fmi.model_description(model)?.into_bytes(),
        mode: 0o644,
    }];
    let mut platforms = Vec::new();
    for (p, binary) in binaries {
        if let Some(entry) = p.entry(model, fmi, binary.clone()) {
            platforms.push(format!(
                "{} ({})",
                p.folder(fmi).unwrap_or_default(),
                p.title
            ));
            entries.push(entry);
        }
    }
    entries.push(Entry {
        path: "documentation/index.html".into(),
        bytes: (model.html)(fmi.layer(), &platforms).into_bytes(),
        mode: 0o644,
    });
    let readme = root.join(model.crate_dir).join("README.md");
    if readme.is_file() {
        let bytes = std::fs::read(&readme).map_err(|e| format!("{}: {e}", readme.display()))?;
        entries.push(Entry {
            path: "documentation/README.md".into(),
            bytes,
            mode: 0o644,
        });
    }
    Ok(entries)
}

/// Writes `bytes` to `path` through a temporary file beside it, so a reader never sees half
/// a file and an unchanged file keeps its modification time.
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> Result<bool, Error> {
    if std::fs::read(path).is_ok_and(|old| old == bytes) {
        return Ok(false);
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(true)
}

/// Packages `model` with the shared library at `lib_path` into `out/<id>.fmu` (FMI 2.0, Linux
/// only), after checking that the library exports every FMI function.
pub fn package(model: &Fmu, root: &Path, lib_path: &Path, out: &Path) -> Result<PathBuf, Error> {
    package_fmi(model, Fmi::V2, root, lib_path, &[], out)
}

/// Packages `model` as an FMI `fmi` FMU into [`Fmi::dir`] of `out`, `<id>.fmu`: its model
/// description, the Linux x86_64 library at `lib_path` and the libraries of `cross` (each
/// platform's file, [`Platform::library`]), each checked by [`Platform::check`] (the cross-built
/// ones to export exactly the FMI functions of the Linux one), the documentation.
pub fn package_fmi(
    model: &Fmu,
    fmi: Fmi,
    root: &Path,
    lib_path: &Path,
    cross: &[(&Platform, PathBuf)],
    out: &Path,
) -> Result<PathBuf, Error> {
    let read = |path: &Path, p: &Platform| {
        let target = if p == HOST {
            String::new()
        } else {
            format!(" --target {}", p.target)
        };
        std::fs::read(path).map_err(|e| {
            format!(
                "{}: {e} (build it with cargo build --release{target} -p <crate>)",
                path.display()
            )
        })
    };
    let library = read(lib_path, HOST)?;
    let host = HOST
        .check(&library, fmi.required_symbols())
        .map_err(|e| format!("{}: {e}", lib_path.display()))?;
    let mut binaries = vec![(HOST, library)];
    for &(p, ref path) in cross {
        if p.folder(fmi).is_none() {
            continue;
        }
        let binary = read(path, p)?;
        let b = p
            .check(&binary, fmi.required_symbols())
            .map_err(|e| format!("{}: {e}", path.display()))?;
        if b.functions != host.functions {
            let only = |a: &[String], b: &[String]| -> Vec<String> {
                a.iter().filter(|f| !b.contains(f)).cloned().collect()
            };
            return Err(format!(
                "{}: its FMI functions differ from the Linux library's (only here: {:?}; only \
                 there: {:?})",
                path.display(),
                only(&b.functions, &host.functions),
                only(&host.functions, &b.functions)
            ));
        }
        binaries.push((p, binary));
    }
    binaries.sort_by_key(|(p, _)| platform::PLATFORMS.iter().position(|q| q == *p));
    let archive = zip(&entries(model, fmi, root, &binaries)?)?;
    let path = fmi.dir(out).join(format!("{}.fmu", model.id));
    write_if_changed(&path, &archive)?;
    Ok(path)
}

/// The committed model descriptions that differ from what the declarations generate.
pub fn stale_descriptions(root: &Path) -> Result<Vec<PathBuf>, Error> {
    let mut stale = Vec::new();
    for m in models() {
        let xml = (m.model_description)().map_err(|e| e.to_string())?;
        let path = m.committed_xml(root);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(xml.as_str()) {
            stale.push(path);
        }
        let xml = (m.model_description_fmi3)().map_err(|e| e.to_string())?;
        let path = m.committed_xml_fmi3(root);
        if std::fs::read_to_string(&path).ok().as_deref() != Some(xml.as_str()) {
            stale.push(path);
        }
    }
    Ok(stale)
}

/// The FMI 3.0 functions an FMU binary must export for Co-Simulation (a sample that
/// `fmu::export_fmu!` gives; the Rust tests check the whole list).
pub const REQUIRED_SYMBOLS_FMI3: &[&str] = &[
    "fmi3DoStep",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3FreeInstance",
    "fmi3GetFloat64",
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3SetFloat64",
    "fmi3Terminate",
];
