//! The README's variable tables are the ones the declarations generate.

#![forbid(unsafe_code)]

#[test]
fn readme_variable_tables_match_the_declarations() {
    let root = fmu_packager::workspace_root();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    for m in fmu_packager::models() {
        let table = (m.markdown)();
        assert!(
            readme.contains(&table),
            "README.md's table of {} differs from the declaration: paste the output of \
             `cargo run -p fmu-packager -- markdown`",
            m.id
        );
    }
}
