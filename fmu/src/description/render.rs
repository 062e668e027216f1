//! The `modelDescription.xml` of a checked declaration in either version: FMI 2.0.5 sections
//! 2.2 and 4.3, or FMI 3.0.2 chapter 2.4 and section 4.3. Both write the same variables, units,
//! enumerations and `ModelStructure`, each in its version's elements; FMI 3.0 adds the
//! independent variable `time` it requires (value reference [`crate::fmi3::time_vr`]) and names
//! value references where FMI 2.0 names 1-based indices.
//!
//! The GUID (FMI 2.0) and the instantiation token (FMI 3.0) are the hash of the description
//! rendered with an empty identity, so the same interface has the same identity on every build,
//! any change of the description changes it, and the two versions' identities differ (an FMU
//! state of one version is refused by the other).

use super::check::DeclarationError;
use super::rules::{bound_text, causality_name, effective_initial, initial_name, start_text};
use super::rules::{type_name, variability_name};
use super::structure::Structure;
use super::units::base_unit;
use super::writer::{attr, real, tag};
use crate::logging::LOG_CATEGORIES;
use crate::model::ModelInfo;
use crate::var::{Kind, Variable};
use crate::version::Fmi;
use crate::Model;
use std::fmt::Write as _;

/// The `generationTool` attributes of FMI 2.0 and FMI 3.0. They carry no version on purpose:
/// the identity hashes the whole description, and a new release of the tool alone must not
/// change a model's GUID.
const GENERATION_TOOL: [&str; 2] =
    ["fmu (the FMI 2.0 layer of this workspace)", "fmu (the FMI layer of this workspace, FMI 3.0)"];

/// The `modelDescription.xml` of `M`.
///
/// # Panics
/// If the declaration breaks a rule of the standard (see [`describe`]); this runs when the XML
/// is written or packaged, so a broken declaration never ships.
#[must_use]
pub fn model_description<M: Model>() -> String {
    describe(Fmi::V2, &M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// The FMI `fmi` `modelDescription.xml` of the model `info` with the variables `vars` (in
/// value-reference order), or every problem of its declaration.
pub fn describe(fmi: Fmi, info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    let s = Structure::check(info, vars)?;
    Ok(render(&s, fmi, &guid_of_text(&render(&s, fmi, ""))))
}

/// The GUID (FMI 2.0) or instantiation token (FMI 3.0) of `info` with the variables `vars`.
pub fn identity(fmi: Fmi, info: &ModelInfo, vars: &[Variable]) -> Result<String, DeclarationError> {
    let s = Structure::check(info, vars)?;
    Ok(guid_of_text(&render(&s, fmi, "")))
}

/// The GUID of `M`: a 128-bit FNV-1a hash of its whole model description (rendered with an
/// empty GUID), formatted as a UUID (version 8, "custom") in braces. The same interface gives
/// the same GUID on every build and Rust version; any change of the description changes it.
///
/// `fmi2Instantiate` calls this once per instance (about 70 us in a release build). It is not
/// memoized: a process-wide cache would be heap that unloading the library orphans.
///
/// # Panics
/// If the declaration is invalid (as [`model_description`]); packaging refuses such a model
/// first, so a shipped FMU never panics here.
#[must_use]
pub fn guid<M: Model>() -> String {
    identity(Fmi::V2, &M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// The `instantiationToken` of `M`: the hash of its whole FMI 3.0 description, as [`guid`] is
/// of the FMI 2.0 one.
///
/// # Panics
/// If the declaration is invalid (packaging refuses such a model first).
#[must_use]
pub fn instantiation_token<M: Model>() -> String {
    identity(Fmi::V3, &M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// `text` hashed with 128-bit FNV-1a (stable by definition, unlike `std`'s `DefaultHasher`),
/// as a braced UUID.
fn guid_of_text(text: &str) -> String {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    let h = text.bytes().fold(OFFSET, |h, b| (h ^ u128::from(b)).wrapping_mul(PRIME));
    // RFC 9562 version 8 and variant bits, so the GUID is a well-formed UUID.
    let h = (h & !(0xf << 76) & !(0x3 << 62)) | (0x8 << 76) | (0x2 << 62);
    let x = format!("{h:032x}");
    let (a, b, c, d, e) = (&x[..8], &x[8..12], &x[12..16], &x[16..20], &x[20..]);
    format!("{{{a}-{b}-{c}-{d}-{e}}}")
}

/// `open`, then each of `attributes` on a line of its own indented by `indent` spaces, then
/// `close`.
fn element(o: &mut String, open: &str, indent: usize, attributes: &[(&str, &str)], close: &str) {
    o.push_str(open);
    for (name, value) in attributes {
        let _ = write!(o, "\n{:indent$}", "");
        attr(o, name, value);
    }
    o.push_str(close);
}

fn render(s: &Structure, fmi: Fmi, identity: &str) -> String {
    let (info, v2) = (s.info, fmi == Fmi::V2);
    let (id, caps) = (info.model_identifier, &info.capabilities);
    let mut o = String::with_capacity(4096 + 512 * s.variables.len());
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(
        "<!-- Generated from the model's variables! declaration by the fmu-packager write \
         command; edit the declaration, not this file. -->\n",
    );
    let identity_name = if v2 { "guid" } else { "instantiationToken" };
    let mut root = vec![("fmiVersion", fmi.number()), ("modelName", id), (identity_name, identity)];
    let optional = [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("license", info.license),
    ];
    root.extend(optional.into_iter().filter(|(_, value)| !value.is_empty()));
    root.extend([
        ("generationTool", GENERATION_TOOL[usize::from(!v2)]),
        ("variableNamingConvention", "flat"),
    ]);
    if v2 {
        root.push(("numberOfEventIndicators", "0"));
    }
    let indent = if v2 { 1 } else { 2 };
    element(&mut o, "<fmiModelDescription", indent, &root, ">\n");

    let flag = |b: bool| if b { "true" } else { "false" };
    let order = caps.max_output_derivative_order.to_string();
    let directional = flag(caps.provides_directional_derivative);
    // Model Exchange uses the same library, `modelIdentifier` as for Co-Simulation. Its
    // CompletedIntegratorStep does nothing (no step events); nothing is discrete, so FMI 3.0
    // has no EvaluateDiscreteStates.
    let (me, cs) = if v2 {
        let head = [("modelIdentifier", id), ("needsExecutionTool", "false")];
        let me = [("completedIntegratorStepNotNeeded", "true")];
        let cs = [
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", flag(caps.can_interpolate_inputs)),
            ("maxOutputDerivativeOrder", &order),
            ("canRunAsynchronuously", "false"),
        ];
        let shared = [
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", directional),
        ];
        ([&head[..], &me, &shared].concat(), [&head[..], &cs, &shared].concat())
    } else {
        let head = [
            ("modelIdentifier", id),
            ("needsExecutionTool", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canGetAndSetFMUState", "true"),
            ("canSerializeFMUState", "true"),
            ("providesDirectionalDerivatives", directional),
            ("providesAdjointDerivatives", directional),
            ("providesPerElementDependencies", "false"),
        ];
        let me = [
            ("needsCompletedIntegratorStep", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ];
        let cs = [
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", &order),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("providesEvaluateDiscreteStates", "false"),
            ("hasEventMode", "false"),
        ];
        ([&head[..], &me].concat(), [&head[..], &cs].concat())
    };
    if caps.model_exchange {
        element(&mut o, "  <ModelExchange", indent + 2, &me, "/>\n");
    }
    element(&mut o, "  <CoSimulation", indent + 2, &cs, "/>\n");

    if !s.units.is_empty() {
        o.push_str("  <UnitDefinitions>\n");
        for &name in &s.units {
            let Some(b) = base_unit(name) else { continue };
            tag(&mut o, "    <Unit", &[("name", name)], ">\n      <BaseUnit");
            b.write_attributes(&mut o);
            o.push_str("/>\n    </Unit>\n");
        }
        o.push_str("  </UnitDefinitions>\n");
    }

    // FMI 3.0: one Float64 type per unit, which the variables of that unit declare: the same as
    // a `unit` on each variable, and what importers with a strict reading of `Float64`
    // (rust-fmi's, which knows no `unit` there) also read.
    let float_types = if v2 { None } else { Some(&s.units) };
    if !info.types.is_empty() || float_types.is_some_and(|u| !u.is_empty()) {
        o.push_str("  <TypeDefinitions>\n");
        for unit in float_types.into_iter().flatten() {
            tag(&mut o, "    <Float64Type", &[("name", unit), ("unit", unit)], "/>\n");
        }
        let element = if v2 { "SimpleType" } else { "EnumerationType" };
        for t in info.types {
            let open = format!("    <{element}");
            let close = if v2 { ">\n      <Enumeration>\n" } else { ">\n" };
            tag(&mut o, &open, &[("name", t.name), ("description", t.description)], close);
            for (name, value, description) in t.items {
                let item =
                    [("name", *name), ("value", &value.to_string()), ("description", description)];
                tag(&mut o, if v2 { "        <Item" } else { "      <Item" }, &item, "/>\n");
            }
            o.push_str(if v2 { "      </Enumeration>\n" } else { "" });
            let _ = writeln!(o, "    </{element}>");
        }
        o.push_str("  </TypeDefinitions>\n");
    }

    o.push_str("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES {
        let description = description.replace("{fmi}", fmi.prefix());
        tag(&mut o, "    <Category", &[("name", name), ("description", &description)], "/>\n");
    }
    o.push_str("  </LogCategories>\n");
    let e = &info.default_experiment;
    let experiment = [
        ("startTime", &real(e.start_time)[..]),
        ("stopTime", &real(e.stop_time)),
        ("tolerance", &e.tolerance.map(real).unwrap_or_default()),
        ("stepSize", &real(e.step_size)),
    ];
    tag(&mut o, "  <DefaultExperiment", &experiment, "/>\n");

    // FMI 2.0 names a variable by its 1-based index, FMI 3.0 by its value reference.
    let number = |index: usize| (index - usize::from(!v2)).to_string();
    o.push_str("  <ModelVariables>\n");
    for (i, v) in s.variables.iter().enumerate() {
        let open = match v.kind {
            _ if v2 => format!("    <!-- {} -->\n    <ScalarVariable", i + 1),
            Kind::Real { .. } => "    <Float64".into(),
            Kind::Integer { .. } => "    <Int32".into(),
            ref kind => format!("    <{}", type_name(kind)),
        };
        let variable = [
            ("name", v.name),
            ("valueReference", &i.to_string()),
            ("description", v.description),
            ("causality", causality_name(v.causality)),
            ("variability", variability_name(v.variability)),
            ("initial", effective_initial(v).map_or("", initial_name)),
        ];
        let close = if v2 { format!(">\n      <{}", type_name(&v.kind)) } else { String::new() };
        tag(&mut o, &open, &variable, &close);
        // Only Real variables have a unit (checked); FMI 3.0's declare their unit's type.
        let unit = match (v.kind, v.unit) {
            (Kind::Enumeration { type_name, .. }, _) => ("declaredType", type_name),
            (_, Some(unit)) => (if v2 { "unit" } else { "declaredType" }, unit),
            _ => ("", ""),
        };
        let type_attributes = [
            unit,
            ("min", &bound_text(&v.kind, v.min)),
            ("max", &bound_text(&v.kind, v.max)),
            ("start", &start_text(&v.kind).unwrap_or_default()),
            ("derivative", &s.derivative[i].map(number).unwrap_or_default()),
        ];
        let close = if v2 { "/>\n    </ScalarVariable>\n" } else { "/>\n" };
        tag(&mut o, "", &type_attributes, close);
    }
    if !v2 {
        let vr = s.variables.len();
        let _ = writeln!(
            o,
            "    <Float64 name=\"time\" valueReference=\"{vr}\" description=\"Simulation time\" \
             causality=\"independent\" variability=\"continuous\"/>"
        );
    }
    o.push_str("  </ModelVariables>\n");

    o.push_str("  <ModelStructure>\n");
    let ms = &s.model_structure;
    for (names, list) in [
        (["Outputs", "Output"], &ms.outputs),
        (["Derivatives", "ContinuousStateDerivative"], &ms.derivatives),
        (["InitialUnknowns", "InitialUnknown"], &ms.initial_unknowns),
    ] {
        // FMI 2.0 groups the unknowns; its schema wants at least one in each group present.
        let group = v2 && !list.is_empty();
        if group {
            let _ = writeln!(o, "    <{}>", names[0]);
        }
        let (open, key) = match v2 {
            true => ("      <Unknown".to_owned(), "index"),
            false => (format!("    <{}", names[1]), "valueReference"),
        };
        for u in list {
            tag(&mut o, &open, &[(key, &number(u.index))], "");
            if let Some(d) = &u.dependencies {
                let d: Vec<String> = d.iter().map(|&j| number(j)).collect();
                attr(&mut o, "dependencies", &d.join(" "));
            }
            o.push_str("/>\n");
        }
        if group {
            let _ = writeln!(o, "    </{}>", names[0]);
        }
    }
    o.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    o
}
