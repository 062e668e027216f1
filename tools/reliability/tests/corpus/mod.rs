//! The inputs of the corpus replay tests (`corpus_*.rs`).

/// The inputs the corpus replay runs for `target` (`plant`, `controller`), in name order: the
/// hand-made seeds and reproducers of `fuzz/seeds/<target>/` and the fuzzer's minimized corpus,
/// the entries `corpus/<target>/*` of `fuzz/corpus.zip` (one archive rather than thousands of
/// tracked files; `scripts/fuzz` unpacks it and `--merge` rewrites it). Each with its name.
pub fn corpus(target: &str) -> Vec<(String, Vec<u8>)> {
    let fuzz = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let seeds = fuzz.join("seeds").join(target);
    let mut inputs: Vec<_> = std::fs::read_dir(&seeds)
        .unwrap_or_else(|e| panic!("{}: {e}", seeds.display()))
        .map(|e| e.unwrap())
        .map(|e| {
            let name = format!("fuzz/seeds/{target}/{}", e.file_name().to_string_lossy());
            (name, std::fs::read(e.path()).unwrap())
        })
        .collect();
    let archive = fuzz.join("corpus.zip");
    let file =
        std::fs::File::open(&archive).unwrap_or_else(|e| panic!("{}: {e}", archive.display()));
    let mut zip =
        zip::ZipArchive::new(file).unwrap_or_else(|e| panic!("{}: {e}", archive.display()));
    let prefix = format!("corpus/{target}/");
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).unwrap();
        if entry.is_file() && entry.name().starts_with(&prefix) {
            let name = format!("fuzz/corpus.zip:{}", entry.name());
            let mut data = Vec::new();
            std::io::Read::read_to_end(&mut entry, &mut data).unwrap();
            inputs.push((name, data));
        }
    }
    inputs.sort();
    inputs
}
