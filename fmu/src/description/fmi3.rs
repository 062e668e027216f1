//! The FMI 3.0 `modelDescription.xml` (FMI 3.0.2 chapter 2.4, section 4.3) of the same checked
//! declaration as the FMI 2.0 one: the same variables, units, enumerations and
//! `ModelStructure`, in FMI 3.0's elements, plus the independent variable `time` that FMI 3.0
//! requires (value reference [`crate::fmi3::time_vr`]). Dependencies and `derivative` name
//! value references (FMI 2.0: indices). Byte-deterministic, like the FMI 2.0 one.

use super::check::DeclarationError;
use super::guid::guid_of_text;
use super::sections::{
    bounds_and_start, enumeration_type, interface_element, log_categories_and_experiment,
    open_root, unit_definitions, variable_attributes,
};
use super::structure::{Structure, Unknown};
use super::writer::attr;
use crate::model::ModelInfo;
use crate::var::{Kind, Variable};
use crate::version::Fmi;
use crate::Model;

/// The `generationTool` attribute of FMI 3.0 descriptions (no version, as for FMI 2.0).
pub const GENERATION_TOOL_FMI3: &str = "fmu (the FMI layer of this workspace, FMI 3.0)";

/// The FMI 3.0 `modelDescription.xml` of `M`.
///
/// # Panics
/// If the declaration breaks a rule of the standard (as [`super::model_description`]).
#[must_use]
pub fn model_description_fmi3<M: Model>() -> String {
    describe_fmi3(&M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// The FMI 3.0 description of `info` with `variables`.
pub fn describe_fmi3(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let s = Structure::check(info, variables)?;
    let token = guid_of_text(&render(&s, ""));
    Ok(render(&s, &token))
}

/// The `instantiationToken` of `M`: the hash of its whole FMI 3.0 description, as the GUID
/// is of the FMI 2.0 one (so the two differ, and an FMU state of one version is refused by
/// the other).
///
/// # Panics
/// If the declaration is invalid (packaging refuses such a model first).
#[must_use]
pub fn instantiation_token<M: Model>() -> String {
    let s = Structure::check(&M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"));
    guid_of_text(&render(&s, ""))
}

fn value_references(list: &[usize]) -> String {
    let v: Vec<String> = list.iter().map(|i| (i - 1).to_string()).collect();
    v.join(" ")
}

fn fmi3_type(kind: &Kind) -> &'static str {
    match kind {
        Kind::Real { .. } => "Float64",
        Kind::Integer { .. } => "Int32",
        Kind::Boolean { .. } => "Boolean",
        Kind::Enumeration { .. } => "Enumeration",
    }
}

fn render(s: &Structure, token: &str) -> String {
    let info = s.info;
    let caps = &info.capabilities;
    let flag = |b: bool| if b { "true" } else { "false" };
    let mut o = String::with_capacity(4096 + 512 * s.variables.len());
    open_root(
        &mut o,
        info,
        "\n  ",
        [
            ("fmiVersion", "3.0"),
            ("modelName", info.model_identifier),
            ("instantiationToken", token),
        ],
        &[("generationTool", GENERATION_TOOL_FMI3), ("variableNamingConvention", "flat")],
    );

    let derivatives = flag(caps.provides_directional_derivative);
    // The capabilities both interfaces declare alike, after their own ones.
    let shared = [
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesDirectionalDerivatives", derivatives),
        ("providesAdjointDerivatives", derivatives),
        ("providesPerElementDependencies", "false"),
    ];
    let head = [("modelIdentifier", info.model_identifier)];
    let mut interface = |tag: &str, own: &[(&str, &str)]| {
        let attributes = head.iter().chain(&shared).chain(own);
        interface_element(&mut o, tag, "\n    ", attributes);
    };
    if caps.model_exchange {
        // The same library as for Co-Simulation. fmi3CompletedIntegratorStep does nothing (no
        // step events); nothing is discrete, so no fmi3EvaluateDiscreteStates.
        interface(
            "ModelExchange",
            &[
                ("needsCompletedIntegratorStep", "false"),
                ("providesEvaluateDiscreteStates", "false"),
            ],
        );
    }
    let order = caps.max_output_derivative_order.to_string();
    interface(
        "CoSimulation",
        &[
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", &order),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("providesEvaluateDiscreteStates", "false"),
            ("hasEventMode", "false"),
        ],
    );

    unit_definitions(&mut o, s);

    if !info.types.is_empty() || !s.units.is_empty() {
        o.push_str("  <TypeDefinitions>\n");
        // One Float64 type per unit, which the variables of that unit declare: the same as a
        // `unit` on each variable, and what importers with a strict reading of `Float64`
        // (rust-fmi's, which knows no `unit` there) also read.
        for &unit in &s.units {
            o.push_str("    <Float64Type");
            attr(&mut o, "name", unit);
            attr(&mut o, "unit", unit);
            o.push_str("/>\n");
        }
        for t in info.types {
            enumeration_type(&mut o, t, "EnumerationType", None);
        }
        o.push_str("  </TypeDefinitions>\n");
    }

    log_categories_and_experiment(&mut o, s, Fmi::V3);

    o.push_str("  <ModelVariables>\n");
    for (i, v) in s.variables.iter().enumerate() {
        o.push_str("    <");
        o.push_str(fmi3_type(&v.kind));
        variable_attributes(&mut o, i, v);
        match (v.kind, v.unit) {
            (Kind::Enumeration { type_name, .. }, _) => attr(&mut o, "declaredType", type_name),
            (Kind::Real { .. }, Some(unit)) => attr(&mut o, "declaredType", unit),
            // FMI 3.0 integers and Booleans have no unit.
            _ => {}
        }
        bounds_and_start(&mut o, v);
        if let Some(d) = s.derivative[i] {
            attr(&mut o, "derivative", &(d - 1).to_string());
        }
        o.push_str("/>\n");
    }
    o.push_str("    <Float64");
    attr(&mut o, "name", "time");
    attr(&mut o, "valueReference", &s.variables.len().to_string());
    attr(&mut o, "description", "Simulation time");
    attr(&mut o, "causality", "independent");
    attr(&mut o, "variability", "continuous");
    o.push_str("/>\n");
    o.push_str("  </ModelVariables>\n");

    o.push_str("  <ModelStructure>\n");
    let unknowns = |o: &mut String, element: &str, list: &[Unknown]| {
        for u in list {
            o.push_str("    <");
            o.push_str(element);
            attr(o, "valueReference", &(u.index - 1).to_string());
            if let Some(d) = &u.dependencies {
                attr(o, "dependencies", &value_references(d));
            }
            o.push_str("/>\n");
        }
    };
    unknowns(&mut o, "Output", &s.outputs);
    unknowns(&mut o, "ContinuousStateDerivative", &s.derivatives);
    unknowns(&mut o, "InitialUnknown", &s.initial_unknowns);
    o.push_str("  </ModelStructure>\n");
    o.push_str("</fmiModelDescription>\n");
    o
}
