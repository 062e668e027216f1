//! `modelDescription.xml` (FMI 2.0.5 sections 2.2 and 4.3) of a checked declaration.

use super::check::DeclarationError;
use super::guid::guid_of_text;
use super::rules::type_name;
use super::sections::{
    bounds_and_start, enumeration_type, interface_element, log_categories_and_experiment,
    open_root, unit_definitions, variable_attributes,
};
use super::structure::Structure;
use super::writer::attr;
use super::GENERATION_TOOL;
use crate::model::ModelInfo;
use crate::var::{Kind, Variable};
use crate::version::Fmi;
use crate::Model;
use std::fmt::Write as _;

/// The `modelDescription.xml` of `M`.
///
/// # Panics
/// If the declaration breaks a rule of the standard (see [`describe`]); this runs when the XML
/// is written or packaged, so a broken declaration never ships.
#[must_use]
pub fn model_description<M: Model>() -> String {
    try_model_description::<M>().unwrap_or_else(|e| panic!("{e}"))
}

/// The `modelDescription.xml` of `M`, or every problem of its declaration.
pub fn try_model_description<M: Model>() -> Result<String, DeclarationError> {
    describe(&M::INFO, M::variables())
}

/// The `modelDescription.xml` of the model `info` with `variables` (in value-reference order).
pub fn describe(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let structure = Structure::check(info, variables)?;
    let guid = guid_of_text(&render(&structure, ""));
    Ok(render(&structure, &guid))
}

fn indices(list: &[usize]) -> String {
    let v: Vec<String> = list.iter().map(usize::to_string).collect();
    v.join(" ")
}

/// The GUID of the model `info` with `variables`: see [`guid`].
pub fn describe_guid(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let structure = Structure::check(info, variables)?;
    Ok(guid_of_text(&render(&structure, "")))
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
    describe_guid(&M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

pub(super) fn render(s: &Structure, guid: &str) -> String {
    let info = s.info;
    let caps = &info.capabilities;
    let mut o = String::with_capacity(4096 + 512 * s.variables.len());
    open_root(
        &mut o,
        info,
        "\n ",
        [("fmiVersion", "2.0"), ("modelName", info.model_identifier), ("guid", guid)],
        &[
            ("generationTool", GENERATION_TOOL),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ],
    );

    let flag = |b: bool| if b { "true" } else { "false" };
    // The capabilities both interfaces declare alike, after their own ones.
    let shared = [
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canNotUseMemoryManagementFunctions", "true"),
        ("canGetAndSetFMUstate", "true"),
        ("canSerializeFMUstate", "true"),
        ("providesDirectionalDerivative", flag(caps.provides_directional_derivative)),
    ];
    let head = [("modelIdentifier", info.model_identifier), ("needsExecutionTool", "false")];
    let mut interface = |tag: &str, own: &[(&str, &str)]| {
        let attributes = head.iter().chain(own).chain(&shared);
        interface_element(&mut o, tag, "\n   ", attributes);
    };
    if caps.model_exchange {
        // The same library: `modelIdentifier` as for co-simulation. fmi2CompletedIntegratorStep
        // does nothing: the models have no step events.
        interface("ModelExchange", &[("completedIntegratorStepNotNeeded", "true")]);
    }
    let order = caps.max_output_derivative_order.to_string();
    interface(
        "CoSimulation",
        &[
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", flag(caps.can_interpolate_inputs)),
            ("maxOutputDerivativeOrder", &order),
            ("canRunAsynchronuously", "false"),
        ],
    );

    unit_definitions(&mut o, s);

    if !info.types.is_empty() {
        o.push_str("  <TypeDefinitions>\n");
        for t in info.types {
            enumeration_type(&mut o, t, "SimpleType", Some("Enumeration"));
        }
        o.push_str("  </TypeDefinitions>\n");
    }

    log_categories_and_experiment(&mut o, s, Fmi::V2);

    o.push_str("  <ModelVariables>\n");
    for (i, v) in s.variables.iter().enumerate() {
        let _ = writeln!(o, "    <!-- {} -->", i + 1);
        o.push_str("    <ScalarVariable");
        variable_attributes(&mut o, i, v);
        o.push_str(">\n      <");
        o.push_str(type_name(&v.kind));
        if let Kind::Enumeration { type_name, .. } = v.kind {
            attr(&mut o, "declaredType", type_name);
        }
        if let Some(u) = v.unit {
            attr(&mut o, "unit", u);
        }
        bounds_and_start(&mut o, v);
        if let Some(d) = s.derivative[i] {
            attr(&mut o, "derivative", &d.to_string());
        }
        o.push_str("/>\n    </ScalarVariable>\n");
    }
    o.push_str("  </ModelVariables>\n");

    o.push_str("  <ModelStructure>\n");
    for (element, list) in [
        ("Outputs", &s.outputs),
        ("Derivatives", &s.derivatives),
        ("InitialUnknowns", &s.initial_unknowns),
    ] {
        if list.is_empty() {
            continue; // the schema wants at least one Unknown in each element present
        }
        let _ = writeln!(o, "    <{element}>");
        for u in list {
            o.push_str("      <Unknown");
            attr(&mut o, "index", &u.index.to_string());
            if let Some(d) = &u.dependencies {
                attr(&mut o, "dependencies", &indices(d));
            }
            o.push_str("/>\n");
        }
        let _ = writeln!(o, "    </{element}>");
    }
    o.push_str("  </ModelStructure>\n");
    o.push_str("</fmiModelDescription>\n");
    o
}
