//! `modelDescription.xml` generation on a small test model: structure, indices, the
//! `ModelStructure` rules, escaping, number formatting, the GUID, and every validation failure.

#[macro_use]
mod common;

use fmu::xml::{self, DeclarationError, Unknown};
use fmu::{
    Capabilities, Causality, DefaultExperiment, Dependencies, EnumType, Fmi, Initial, Kind,
    ModelInfo, Variability, Variable,
};
use serde::{Deserialize, Serialize};

const MODE: EnumType = EnumType {
    name: "Mode",
    description: "How the test model runs",
    items: &[("off", 1, "Nothing happens"), ("on", 2, "Things happen")],
};

const INFO: ModelInfo = ModelInfo {
    model_identifier: "TestModel",
    description: "A test model <with> \"markup\" & 'quotes'",
    author: "Tests",
    version: "1.2.3",
    license: "MIT",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 2.0,
        step_size: 1e-3,
        tolerance: Some(1e-6),
    },
    types: &[MODE],
    capabilities: Capabilities {
        can_interpolate_inputs: true,
        max_output_derivative_order: 1,
        provides_directional_derivative: false,
        model_exchange: false,
    },
};

const fn local(v: Variable) -> Variable {
    Variable {
        causality: Causality::Local,
        ..v
    }
}

fmu::variables! {
    /// The test model's variables.
    pub mod vr {
        u = Variable::real_input(0.5).unit("N.m").min(-10.0).max(10.0).describe("Torque in"),
        k = Variable::real_parameter(7.0 / 13.0).unit("N/m").min(0.0).describe("Stiffness"),
        mode = Variable::enum_parameter("Mode", 2).describe("Mode"),
        n = Variable::integer_parameter(3).min(1.0).max(10.0).describe("Count"),
        k2 = Variable::real_calculated_parameter()
            .unit("N/m")
            .initial_depends_on(&["k", "n"])
            .describe("Twice k"),
        x = Variable::real_output()
            .initial(Initial::Exact)
            .start(0.1)
            .unit("rad")
            .output_depends_on(&[])
            .describe("Angle"),
        w = local(Variable::real_output())
            .unit("rad/s")
            .derivative_of("x")
            .output_depends_on(&["x"])
            .initial_depends_on(&["x", "k"])
            .describe("Angular velocity"),
        y = Variable::real_output()
            .unit("rad")
            .output_depends_on(&["u", "x"])
            .initial_depends_on(&[])
            .describe("Angle plus input"),
        z = Variable::real_output()
            .initial(Initial::Approx)
            .start(1e-20)
            .describe("All dependencies"),
    }
}

#[derive(Clone, Serialize, Deserialize)]
struct TestModel;

declaration_only!(TestModel, INFO, &vr::VARIABLES);

fn describe(vars: &[Variable]) -> Result<String, DeclarationError> {
    xml::describe(Fmi::V2, &INFO, vars)
}

/// The problems of an invalid declaration, joined for `contains` checks.
fn problems(vars: &[Variable]) -> String {
    match describe(vars) {
        Ok(_) => panic!("expected the declaration to be refused"),
        Err(e) => e.to_string(),
    }
}

fn base() -> Vec<Variable> {
    vr::VARIABLES.to_vec()
}

/// The problems of the test model's declaration after `change`.
fn problems_after(change: impl FnOnce(&mut Vec<Variable>)) -> String {
    let mut v = base();
    change(&mut v);
    problems(&v)
}

/// The lines of `text` between the first line containing `open` and the next containing `close`.
fn section<'a>(text: &'a str, open: &str, close: &str) -> Vec<&'a str> {
    let lines: Vec<&str> = text.lines().collect();
    let start = lines
        .iter()
        .position(|l| l.contains(open))
        .unwrap_or_else(|| panic!("{open} missing"));
    let end = start
        + lines[start..]
            .iter()
            .position(|l| l.contains(close))
            .unwrap_or_else(|| panic!("{close} missing"));
    lines[start + 1..end].iter().map(|l| l.trim()).collect()
}

/// The lines inside element `name` of `text` (the first one) are the lines of `expected`, each
/// trimmed.
#[track_caller]
fn assert_section(text: &str, name: &str, expected: &str) {
    let inside = section(text, &format!("<{name}>"), &format!("</{name}>"));
    assert_eq!(inside, expected.lines().map(str::trim).collect::<Vec<_>>());
}

#[test]
fn header_and_capabilities() {
    let x = xml::model_description::<TestModel>();
    assert!(x.starts_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"));
    for a in [
        "fmiVersion=\"2.0\"",
        "modelName=\"TestModel\"",
        "version=\"1.2.3\"",
        "variableNamingConvention=\"flat\"",
        "numberOfEventIndicators=\"0\"",
        "modelIdentifier=\"TestModel\"",
        "needsExecutionTool=\"false\"",
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canInterpolateInputs=\"true\"",
        "maxOutputDerivativeOrder=\"1\"",
        "canRunAsynchronuously=\"false\"",
        "canBeInstantiatedOnlyOncePerProcess=\"false\"",
        "canNotUseMemoryManagementFunctions=\"true\"",
        "canGetAndSetFMUstate=\"true\"",
        "canSerializeFMUstate=\"true\"",
        "providesDirectionalDerivative=\"false\"",
    ] {
        assert!(x.contains(a), "{a} missing");
    }
    assert!(!x.contains("generationDateAndTime"));
    assert!(x.contains(&format!("guid=\"{}\"", xml::guid::<TestModel>())));
    assert!(x.contains(
        "<DefaultExperiment startTime=\"0\" stopTime=\"2\" tolerance=\"1e-6\" stepSize=\"0.001\"/>"
    ));
    // Elements in the order of the schema.
    let order = [
        "<CoSimulation",
        "<UnitDefinitions>",
        "<TypeDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
    ];
    let pos: Vec<usize> = order.iter().map(|e| x.find(e).expect(e)).collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{pos:?}");
}

#[test]
fn escaping() {
    let x = xml::model_description::<TestModel>();
    assert!(x.contains(
        "description=\"A test model &lt;with&gt; &quot;markup&quot; &amp; &apos;quotes&apos;\""
    ));
    assert_eq!(
        xml::escape("a\n\tb\r<&>\"'"),
        "a&#10;&#9;b&#13;&lt;&amp;&gt;&quot;&apos;"
    );
    let mut vars = base();
    vars[0].description = "line one\nline two";
    assert!(describe(&vars).unwrap().contains("line one&#10;line two"));
    vars[0].description = "bell \u{7}";
    assert!(problems(&vars).contains("XML cannot carry"));
}

#[test]
fn variables_and_indices() {
    let x = xml::model_description::<TestModel>();
    let mv = section(&x, "<ModelVariables>", "</ModelVariables>");
    assert_eq!(mv.len(), 4 * vr::VARIABLES.len());
    for (i, v) in vr::VARIABLES.iter().enumerate() {
        assert_eq!(mv[4 * i], format!("<!-- {} -->", i + 1));
        assert!(
            mv[4 * i + 1].starts_with(&format!(
                "<ScalarVariable name=\"{}\" valueReference=\"{i}\"",
                v.name
            )),
            "{}",
            mv[4 * i + 1]
        );
    }
    let sv = |name: &str| {
        let i = mv
            .iter()
            .position(|l| l.contains(&format!("name=\"{name}\"")))
            .unwrap();
        (mv[i], mv[i + 1])
    };
    assert_eq!(
        sv("u"),
        (
            "<ScalarVariable name=\"u\" valueReference=\"0\" description=\"Torque in\" causality=\"input\" variability=\"continuous\">",
            "<Real unit=\"N.m\" min=\"-10\" max=\"10\" start=\"0.5\"/>"
        )
    );
    assert_eq!(
        sv("k").1,
        "<Real unit=\"N/m\" min=\"0\" start=\"0.5384615384615384\"/>"
    );
    assert!(sv("k")
        .0
        .contains("causality=\"parameter\" variability=\"fixed\" initial=\"exact\""));
    assert_eq!(
        sv("mode").1,
        "<Enumeration declaredType=\"Mode\" start=\"2\"/>"
    );
    assert_eq!(sv("n").1, "<Integer min=\"1\" max=\"10\" start=\"3\"/>");
    assert!(sv("k2").0.contains(
        "causality=\"calculatedParameter\" variability=\"fixed\" initial=\"calculated\""
    ));
    assert_eq!(sv("k2").1, "<Real unit=\"N/m\"/>");
    assert_eq!(sv("w").1, "<Real unit=\"rad/s\" derivative=\"6\"/>");
    assert!(sv("w")
        .0
        .contains("causality=\"local\" variability=\"continuous\" initial=\"calculated\""));
    assert_eq!(sv("z").1, "<Real start=\"1e-20\"/>");
}

#[test]
fn model_structure() {
    let x = xml::model_description::<TestModel>();
    assert_section(
        &x,
        "Outputs",
        r#"<Unknown index="6" dependencies=""/>
           <Unknown index="8" dependencies="1 6"/>
           <Unknown index="9"/>"#,
    );
    assert_section(
        &x,
        "Derivatives",
        r#"<Unknown index="7" dependencies="6"/>"#,
    );
    // Calculated parameter k2 (5), derivative w (7), outputs y (8, calculated) and z (9,
    // approx); not x (6): an exact output and state is a known.
    assert_section(
        &x,
        "InitialUnknowns",
        r#"<Unknown index="5" dependencies="2 4"/>
           <Unknown index="7" dependencies="2 6"/>
           <Unknown index="8" dependencies=""/>
           <Unknown index="9"/>"#,
    );
    let s = xml::model_structure::<TestModel>().unwrap();
    assert_eq!(
        s.derivatives,
        [Unknown {
            index: 7,
            dependencies: Some(vec![6])
        }]
    );
}

#[test]
fn initial_unknowns_include_calculated_states_once() {
    let mut vars = base();
    // The state x calculated too: it joins, once, in index order.
    vars[vr::x as usize].initial = Some(Initial::Calculated);
    vars[vr::x as usize].kind = Kind::Real { start: None };
    // No longer a known for w's initialization.
    vars[vr::w as usize].initial_dependencies = Dependencies::On(&["k"]);
    let s = xml::describe(Fmi::V2, &INFO, &vars).unwrap();
    let iu: Vec<&str> = section(&s, "<InitialUnknowns>", "</InitialUnknowns>");
    let idx: Vec<&str> = iu.iter().map(|l| l.split('"').nth(1).unwrap()).collect();
    assert_eq!(idx, ["5", "6", "7", "8", "9"]);
}

#[test]
fn units_are_defined_with_base_units() {
    let x = xml::model_description::<TestModel>();
    assert_section(
        &x,
        "UnitDefinitions",
        r#"<Unit name="N.m">
           <BaseUnit kg="1" m="2" s="-2"/>
           </Unit>
           <Unit name="N/m">
           <BaseUnit kg="1" s="-2"/>
           </Unit>
           <Unit name="rad">
           <BaseUnit rad="1"/>
           </Unit>
           <Unit name="rad/s">
           <BaseUnit s="-1" rad="1"/>
           </Unit>"#,
    );
    let mut vars = base();
    vars[0].unit = Some("furlong/fortnight");
    assert!(problems(&vars).contains("unit \"furlong/fortnight\" is not in fmu::xml::UNITS"));
}

#[test]
fn enumeration_types_and_log_categories() {
    let x = xml::model_description::<TestModel>();
    assert_section(
        &x,
        "TypeDefinitions",
        r#"<SimpleType name="Mode" description="How the test model runs">
           <Enumeration>
           <Item name="off" value="1" description="Nothing happens"/>
           <Item name="on" value="2" description="Things happen"/>
           </Enumeration>
           </SimpleType>"#,
    );
    let cats = section(&x, "<LogCategories>", "</LogCategories>").join("\n");
    for c in [
        "logStatusError",
        "logStatusWarning",
        "logStatusDiscard",
        "logEvents",
        "logAll",
    ] {
        assert!(cats.contains(&format!("name=\"{c}\"")), "{c}");
    }
}

#[test]
fn reals_round_trip() {
    for x in [
        0.0,
        -0.0,
        1.0,
        -2.5,
        1e-3,
        7.0 / 13.0,
        0.1 + 0.2,
        1e-4,
        9.999e-5,
        1e15,
        123456789012345.6,
        1e300,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        std::f64::consts::PI,
    ] {
        let s = xml::real(x);
        let back: f64 = s.parse().unwrap();
        assert_eq!(back.to_bits(), x.to_bits(), "{x} printed as {s}");
        assert!(s.len() <= 24, "{s} is not short");
    }
    assert_eq!(xml::real(1e-3), "0.001");
    assert_eq!(xml::real(1e-9), "1e-9");
    assert_eq!(xml::real(7.0 / 13.0), "0.5384615384615384");
    assert_eq!(xml::real(f64::INFINITY), "INF");
}

#[test]
fn deterministic() {
    assert_eq!(
        xml::model_description::<TestModel>(),
        xml::model_description::<TestModel>()
    );
}

#[test]
fn guid_is_a_braced_uuid_and_follows_the_interface() {
    let g = xml::guid::<TestModel>();
    assert_eq!(g.len(), 38);
    assert!(g.starts_with('{') && g.ends_with('}'));
    let parts: Vec<&str> = g[1..37].split('-').collect();
    assert_eq!(
        parts.iter().map(|p| p.len()).collect::<Vec<_>>(),
        [8, 4, 4, 4, 12]
    );
    assert!(parts[2].starts_with('8'), "version 8");
    assert_eq!(g, xml::identity(Fmi::V2, &INFO, &vr::VARIABLES).unwrap());
    assert_eq!(g, xml::guid::<TestModel>(), "cached value");

    // Every kind of change of the interface changes the GUID.
    let mut changes: Vec<Vec<Variable>> = Vec::new();
    let mut v = base();
    v[0].kind = Kind::Real { start: Some(0.25) };
    changes.push(v);
    let mut v = base();
    v[1].name = "k_renamed";
    v[4].initial_dependencies = Dependencies::On(&["k_renamed", "n"]);
    v[6].initial_dependencies = Dependencies::On(&["x", "k_renamed"]);
    changes.push(v);
    let mut v = base();
    v[0].unit = Some("N");
    changes.push(v);
    let mut v = base();
    v[7].output_dependencies = Dependencies::On(&["u"]);
    changes.push(v);
    let mut v = base();
    v[1].variability = Variability::Tunable;
    changes.push(v);
    let mut v = base();
    v.push(Variable::real_output().named("extra"));
    changes.push(v);
    let mut guids = vec![g.clone()];
    for c in &changes {
        let other = xml::identity(Fmi::V2, &INFO, c).unwrap();
        assert!(!guids.contains(&other), "{other} repeats");
        guids.push(other);
    }
    let info = ModelInfo {
        version: "1.2.4",
        ..INFO
    };
    assert_ne!(g, xml::identity(Fmi::V2, &info, &vr::VARIABLES).unwrap());
    let info = ModelInfo {
        default_experiment: DefaultExperiment {
            stop_time: 3.0,
            ..INFO.default_experiment
        },
        ..INFO
    };
    assert_ne!(g, xml::identity(Fmi::V2, &info, &vr::VARIABLES).unwrap());
}

#[test]
fn duplicate_names() {
    assert!(problems_after(|v| v[3].name = "k").contains("variable name \"k\" is declared twice"));
}

#[test]
fn dependencies_must_be_declared_knowns() {
    enum Of {
        Outputs,
        InitialUnknowns,
    }
    // (variable, which of its dependencies, the names, the problem)
    #[rustfmt::skip]
    let cases: [(usize, Of, &'static [&'static str], &str); 7] = [
        (7, Of::Outputs, &["nope"], "output_dependencies names \"nope\", which is not declared"),
        (7, Of::Outputs, &["z"], "names z, which is not a known"),
        // A parameter is no known at communication points.
        (7, Of::Outputs, &["k"], "names k, which is not a known"),
        (7, Of::InitialUnknowns, &["k2"], "initial_dependencies names k2, which is not a known"),
        (7, Of::Outputs, &["u", "u"], "names u twice"),
        (1, Of::Outputs, &["u"], "output_dependencies apply only to outputs"),
        (5, Of::InitialUnknowns, &["u"], "initial_dependencies apply only to initial unknowns"),
    ];
    for (i, of, names, expected) in cases {
        let problems = problems_after(|v| match of {
            Of::Outputs => v[i].output_dependencies = Dependencies::On(names),
            Of::InitialUnknowns => v[i].initial_dependencies = Dependencies::On(names),
        });
        assert!(problems.contains(expected), "{expected}: {problems}");
    }
}

#[test]
fn causality_variability_initial_rules() {
    assert!(problems_after(|v| v[0].initial = Some(Initial::Exact))
        .contains("variable u: causality input with variability continuous takes no initial"));

    assert!(
        problems_after(|v| v[1].variability = Variability::Continuous)
            .contains("variable k: causality parameter with variability continuous is not allowed")
    );

    assert!(problems_after(|v| v[0].variability = Variability::Fixed)
        .contains("causality input with variability fixed is not allowed"));

    assert!(problems_after(|v| v[1].initial = Some(Initial::Approx))
        .contains("allows initial exact but not approx"));

    assert!(problems_after(|v| v[4].initial = Some(Initial::Exact))
        .contains("allows initial calculated or approx but not exact"));

    let mut v = base();
    v[3].variability = Variability::Continuous;
    v[3].causality = Causality::Output;
    v[3].initial = Some(Initial::Exact);
    assert!(problems(&v).contains("only Real variables can be continuous, this is Integer"));
}

#[test]
fn start_value_rules() {
    assert!(problems_after(|v| v[0].kind = Kind::Real { start: None })
        .contains("variable u: causality input needs a start value"));

    assert!(problems_after(|v| v[1].kind = Kind::Real { start: None })
        .contains("variable k: initial exact needs a start value"));

    assert!(problems_after(|v| v[8].kind = Kind::Real { start: None })
        .contains("variable z: initial approx needs a start value"));

    assert!(
        problems_after(|v| v[7].kind = Kind::Real { start: Some(1.0) })
            .contains("variable y: initial calculated cannot have a start value")
    );

    let mut v = base();
    v.push(
        Variable {
            causality: Causality::Independent,
            initial: None,
            ..Variable::real_input(0.0)
        }
        .named("time"),
    );
    assert!(problems(&v).contains("the independent variable cannot have a start value"));

    let mut v = base();
    v[0].kind = Kind::Real {
        start: Some(f64::NAN),
    };
    assert!(problems(&v).contains("expected a finite start value but was NaN"));

    assert!(
        problems_after(|v| v[0].kind = Kind::Real { start: Some(11.0) })
            .contains("variable u: start 11 is outside [-10, 10]")
    );

    assert!(problems_after(|v| v[0].min = Some(20.0)).contains("min 20 > max 10"));

    assert!(problems_after(|v| v[3].min = Some(0.5)).contains("min 0.5 is not a 32-bit integer"));
}

#[test]
fn enumeration_rules() {
    let mut v = base();
    v[2].kind = Kind::Enumeration {
        type_name: "Mode",
        start: Some(3),
    };
    assert!(
        problems(&v).contains("start 3 is not an item of Mode, expected one of 1 (off), 2 (on)")
    );

    let mut v = base();
    v[2].kind = Kind::Enumeration {
        type_name: "Gear",
        start: Some(1),
    };
    assert!(problems(&v).contains("enumeration type \"Gear\" is not in the model's types"));

    const BAD: EnumType = EnumType {
        name: "Mode",
        description: "",
        items: &[("a", 1, ""), ("a", 1, "")],
    };
    let info = ModelInfo {
        types: &[MODE, BAD],
        ..INFO
    };
    let e = xml::describe(Fmi::V2, &info, &vr::VARIABLES)
        .unwrap_err()
        .to_string();
    assert!(e.contains("enumeration type Mode is declared twice"), "{e}");
    assert!(e.contains("item name a is declared twice"), "{e}");
    assert!(e.contains("item value 1 is declared twice"), "{e}");
}

#[test]
fn derivative_rules() {
    assert!(problems_after(|v| v[6].derivative_of = Some("nope"))
        .contains("derivative_of names \"nope\", which is not declared"));

    assert!(problems_after(|v| v[6].derivative_of = Some("w"))
        .contains("is declared its own derivative"));

    assert!(problems_after(|v| v[6].derivative_of = Some("k")).contains("must both be continuous"));
}

#[test]
fn model_info_rules() {
    let info = ModelInfo {
        model_identifier: "1 bad-id",
        default_experiment: DefaultExperiment {
            start_time: 1.0,
            stop_time: 0.0,
            step_size: -1.0,
            tolerance: Some(0.0),
        },
        ..INFO
    };
    let e = xml::describe(Fmi::V2, &info, &vr::VARIABLES).unwrap_err();
    assert_eq!(e.problems.len(), 4, "{e}");
    assert!(e.to_string().contains("is not a C identifier"));
}

#[test]
#[should_panic(expected = "the declaration of model TestModel is invalid")]
fn model_description_panics_on_an_invalid_declaration() {
    #[derive(Clone, Serialize, Deserialize)]
    struct Broken;
    static BROKEN: [Variable; 1] = [Variable::real_input(0.0).initial(Initial::Exact).named("u")];
    declaration_only!(Broken, INFO, &BROKEN);
    let _ = xml::model_description::<Broken>();
}
