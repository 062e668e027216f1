//! The generated XML of a test model that uses every feature (enumerations, integers,
//! derivatives, Model Exchange beside co-simulation, every dependency form) validates against
//! the FMI 2.0 schema and passes fmpy's model-description checks (start values, combinations, units, `ModelStructure`). The schema and
//! lxml come with fmpy in the project's venv (`scripts/setup`, which `scripts/test` runs first);
//! without it the test fails and says so.

use fmu::xml;
use fmu::{
    Capabilities, Causality, DefaultExperiment, EnumType, Fmi, Initial, ModelInfo, Variable,
};
use std::path::Path;
use std::process::Command;

const INFO: ModelInfo = ModelInfo {
    model_identifier: "SchemaModel",
    description: "Every feature & <markup>",
    author: "Tests",
    version: "0.0.1",
    license: "MIT",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 1e-3,
        tolerance: None,
    },
    types: &[EnumType {
        name: "Mode",
        description: "Mode",
        items: &[("a", 1, "A"), ("b", 2, "")],
    }],
    capabilities: Capabilities {
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: true,
        model_exchange: true,
    },
};

fmu::variables! {
    mod vr {
        u = Variable::real_input(0.0).unit("N").describe("in\nput"),
        b = Variable {
            kind: fmu::Kind::Boolean { start: Some(true) },
            ..Variable::integer_parameter(0)
        }
        .tunable(),
        e = Variable::enum_parameter("Mode", 1).min(1.0).max(2.0),
        i = Variable::integer_parameter(-3).min(-5.0),
        p = Variable::real_parameter(1e-9).unit("deg"),
        c = Variable::real_calculated_parameter().initial_depends_on(&["p"]),
        x = Variable::real_output().initial(Initial::Exact).start(0.0).unit("m"),
        v = Variable {
            causality: Causality::Local,
            ..Variable::real_output()
        }
        .unit("m/s")
        .derivative_of("x")
        .output_depends_on(&["u", "x"]),
        y = Variable::real_output().output_depends_on(&[]).initial_depends_on(&[]),
    }
}

/// Validates `text` against the FMI `version` schema and fmpy's checks of a model
/// description, then runs the Python `check` on fmpy's reading of it, `m`.
fn validates(version: u8, text: &str, check: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let python = root.join(".venv/bin/python");
    let schema = root.join(format!(
        ".venv/lib/python3.11/site-packages/fmpy/schema/fmi{version}/fmi{version}ModelDescription.xsd"
    ));
    assert!(
        python.is_file() && schema.is_file(),
        "no venv with fmpy at {} (run scripts/setup)",
        python.display()
    );
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"));
    let file = dir.join(format!("SchemaModel{version}.xml"));
    std::fs::write(&file, text).unwrap();
    let out = Command::new(python)
        .arg("-c")
        .arg(format!(
            "import sys; from lxml import etree; \
             s = etree.XMLSchema(etree.parse(sys.argv[1])); d = etree.parse(sys.argv[2]); \
             ok = s.validate(d); print(s.error_log); \
             from fmpy import read_model_description as r; \
             m = r(sys.argv[2], validate=True, validate_variable_names=True, \
               validate_model_structure=True); \
             {check}; \
             sys.exit(0 if ok else 1)"
        ))
        .arg(&schema)
        .arg(&file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{} does not validate:\n{}{}",
        file.display(),
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn generated_xml_validates_against_the_fmi2_schema_and_fmpy() {
    let text = xml::describe(Fmi::V2, &INFO, &vr::VARIABLES).unwrap();
    validates(2, &text, "assert m.fmiVersion == '2.0', m.fmiVersion");
}

/// The FMI 3.0 description of the same test model validates against the FMI 3.0 schema and
/// passes fmpy's checks (its instantiation token, the independent `time`, value-reference
/// dependencies).
#[test]
fn generated_fmi3_xml_validates_against_the_fmi3_schema_and_fmpy() {
    let text = xml::describe(Fmi::V3, &INFO, &vr::VARIABLES).unwrap();
    assert!(text.contains("instantiationToken=\"{"), "{text}");
    assert!(text.contains("causality=\"independent\""), "{text}");
    validates(
        3,
        &text,
        "assert m.fmiVersion == '3.0' and m.modelExchange and m.coSimulation, m",
    );
}
