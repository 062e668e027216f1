//! What the packager's tests share.

use std::path::PathBuf;

/// The debug cdylib cargo built for `lib` as a dependency of this test (`target/debug/deps`).
pub fn debug_library(lib: &str) -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    exe.parent().unwrap().join(format!("lib{lib}.so"))
}

/// `name` under the test's temporary directory, created.
pub fn out_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Every model, packaged from its debug library as an FMI `version` FMU into the test's
/// folder `name`, as rust-fmi's importer `I` loads it.
#[allow(dead_code)] // the tests of the archive import nothing
pub fn imported<I: fmi::traits::FmiImport>(
    version: fmu_packager::Fmi,
    name: &str,
) -> Vec<(fmu_packager::Fmu, I)> {
    let (root, out) = (fmu_packager::workspace_root(), out_dir(name));
    fmu_packager::models()
        .into_iter()
        .map(|m| {
            let lib = debug_library(m.lib);
            let path = fmu_packager::package_fmi(&m, version, &root, &lib, &[], &out).unwrap();
            let import = fmi::import::from_path(&path)
                .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
            (m, import)
        })
        .collect()
}
