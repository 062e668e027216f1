//! The committed `modelDescription/*.xml` are what the declarations generate.

#![forbid(unsafe_code)]

#[test]
fn committed_model_descriptions_match_the_declarations() {
    let root = fmu_packager::workspace_root();
    let stale = fmu_packager::stale_descriptions(&root).unwrap();
    assert!(
        stale.is_empty(),
        "{stale:?} differ from what the declarations generate: run `cargo run -p fmu-packager -- write` and commit the result"
    );
}

#[test]
fn every_model_is_listed_under_its_identifier() {
    for m in fmu_packager::models() {
        let xml = (m.model_description)().unwrap();
        assert!(xml.contains(&format!("modelIdentifier=\"{}\"", m.id)));
        assert!(m
            .committed_xml(&fmu_packager::workspace_root())
            .ends_with(format!("modelDescription/{}.xml", m.id)));
    }
}
