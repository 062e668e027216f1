//! Each model, packaged, loads through rust-fmi's importer (`fmi` crate) as a third-party
//! master would load it: instantiate, set up, initialize, step over the default experiment's
//! first steps, and read every real output.

#![forbid(unsafe_code)]

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::fmi2::schema::Causality;
use fmi::traits::{FmiImport, FmiInstance};
use std::path::PathBuf;

mod common;

fn packaged(m: &fmu_packager::Fmu) -> PathBuf {
    let (root, lib) = (fmu_packager::workspace_root(), common::debug_library(m.lib));
    let out = common::out_dir("fmi-import");
    fmu_packager::package(m, &root, &lib, &out).unwrap()
}

#[test]
fn every_model_loads_steps_and_answers_through_the_fmi_importer() {
    for m in fmu_packager::models() {
        let path = packaged(&m);
        let import: Fmi2Import = fmi::import::from_path(&path).unwrap();
        let md = import.model_description();
        let expected = (m.model_description)().unwrap();
        assert!(expected.contains(&format!("guid=\"{}\"", md.guid)));
        let outputs: Vec<u32> = md
            .get_model_variables()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.value_reference)
            .collect();
        assert!(!outputs.is_empty(), "{}", m.id);
        let experiment = md.default_experiment.as_ref().unwrap();
        let t0 = experiment.start_time.unwrap();
        let h = experiment.step_size.unwrap();

        let mut instance = import.instantiate_cs("import-test", false, true).unwrap();
        assert_eq!(Common::get_version(&instance), "2.0");
        instance
            .setup_experiment(None, t0, experiment.stop_time)
            .unwrap();
        Common::enter_initialization_mode(&mut instance).unwrap();
        Common::exit_initialization_mode(&mut instance).unwrap();
        for n in 0..5 {
            // Time as start + n h, never summed.
            instance
                .do_step(t0 + f64::from(n) * h, h, true)
                .unwrap_or_else(|e| panic!("{}: step {n}: {e:?}", m.id));
        }
        let mut values = vec![f64::NAN; outputs.len()];
        instance.get_real(&outputs, &mut values).unwrap();
        assert!(
            values.iter().all(|v| v.is_finite()),
            "{}: outputs {values:?}",
            m.id
        );
        Common::terminate(&mut instance).unwrap();
        assert_eq!(instance.name(), "import-test");
    }
}
