//! The parts of `modelDescription.xml` that FMI 2.0 and FMI 3.0 write alike.

use super::rules::{causality_name, initial_name, start_text, variability_name, written_initial};
use super::structure::Structure;
use super::units::base_unit;
use super::writer::{attr, attr_opt, real};
use crate::logging::LOG_CATEGORIES;
use crate::model::ModelInfo;
use crate::var::{EnumType, Kind, Variable};
use crate::version::Fmi;
use std::fmt::Write as _;

/// The XML declaration, the note that the file is generated and the start tag of
/// `fmiModelDescription`: the `identity` attributes, the model's optional ones that are not
/// empty and the `tool` ones, each on a line of its own that starts with `indent`.
pub(super) fn open_root(
    o: &mut String, info: &ModelInfo, indent: &str, identity: [(&str, &str); 3],
    tool: &[(&str, &str)],
) {
    o.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    o.push_str(
        "<!-- Generated from the model's variables! declaration by the fmu-packager write \
         command; edit the declaration, not this file. -->\n",
    );
    o.push_str("<fmiModelDescription");
    let optional = [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("license", info.license),
    ];
    let present = optional.into_iter().filter(|(_, value)| !value.is_empty());
    for (name, value) in identity.into_iter().chain(present).chain(tool.iter().copied()) {
        o.push_str(indent);
        attr(o, name, value);
    }
    o.push_str(">\n");
}

/// An interface element (`ModelExchange`, `CoSimulation`): its start tag with `attributes`, each
/// on a line of its own that starts with `indent`, closed at once.
pub(super) fn interface_element<'a>(
    o: &mut String, tag: &str, indent: &str,
    attributes: impl IntoIterator<Item = &'a (&'a str, &'a str)>,
) {
    o.push_str("  <");
    o.push_str(tag);
    for &(name, value) in attributes {
        o.push_str(indent);
        attr(o, name, value);
    }
    o.push_str("/>\n");
}

/// `UnitDefinitions`, if any variable has a unit.
pub(super) fn unit_definitions(o: &mut String, s: &Structure) {
    if s.units.is_empty() {
        return;
    }
    o.push_str("  <UnitDefinitions>\n");
    for &name in &s.units {
        let Some(b) = base_unit(name) else { continue };
        o.push_str("    <Unit");
        attr(o, "name", name);
        o.push_str(">\n      <BaseUnit");
        b.write_attributes(o);
        o.push_str("/>\n    </Unit>\n");
    }
    o.push_str("  </UnitDefinitions>\n");
}

/// An enumeration type as `element`, its items inside `inner` where the version has one.
pub(super) fn enumeration_type(o: &mut String, t: &EnumType, element: &str, inner: Option<&str>) {
    let _ = write!(o, "    <{element}");
    attr(o, "name", t.name);
    attr_opt(o, "description", t.description);
    o.push_str(">\n");
    if let Some(inner) = inner {
        let _ = writeln!(o, "      <{inner}>");
    }
    let indent = if inner.is_some() { "        " } else { "      " };
    for (name, value, description) in t.items {
        o.push_str(indent);
        o.push_str("<Item");
        attr(o, "name", name);
        attr(o, "value", &value.to_string());
        attr_opt(o, "description", description);
        o.push_str("/>\n");
    }
    if let Some(inner) = inner {
        let _ = writeln!(o, "      </{inner}>");
    }
    let _ = writeln!(o, "    </{element}>");
}

/// The attributes every variable has in both versions: name, value reference, description,
/// causality, variability and (where written) initial.
pub(super) fn variable_attributes(o: &mut String, value_reference: usize, v: &Variable) {
    attr(o, "name", v.name);
    attr(o, "valueReference", &value_reference.to_string());
    attr_opt(o, "description", v.description);
    attr(o, "causality", causality_name(v.causality));
    attr(o, "variability", variability_name(v.variability));
    if let Some(init) = written_initial(v) {
        attr(o, "initial", initial_name(init));
    }
}

/// `LogCategories` (in the words of FMI version `fmi`) and `DefaultExperiment`.
pub(super) fn log_categories_and_experiment(o: &mut String, s: &Structure, fmi: Fmi) {
    o.push_str("  <LogCategories>\n");
    for (name, description) in LOG_CATEGORIES {
        o.push_str("    <Category");
        attr(o, "name", name);
        attr_opt(o, "description", &description.replace("{fmi}", fmi.prefix()));
        o.push_str("/>\n");
    }
    o.push_str("  </LogCategories>\n");

    let e = &s.info.default_experiment;
    o.push_str("  <DefaultExperiment");
    attr(o, "startTime", &real(e.start_time));
    attr(o, "stopTime", &real(e.stop_time));
    if let Some(t) = e.tolerance {
        attr(o, "tolerance", &real(t));
    }
    attr(o, "stepSize", &real(e.step_size));
    o.push_str("/>\n");
}

/// A variable's `min`, `max` and `start` attributes.
pub(super) fn bounds_and_start(o: &mut String, v: &Variable) {
    let bound = |x: f64| match v.kind {
        Kind::Real { .. } => real(x),
        // Checked to be integral and in range.
        _ => format!("{}", x as i32),
    };
    if let Some(m) = v.min {
        attr(o, "min", &bound(m));
    }
    if let Some(m) = v.max {
        attr(o, "max", &bound(m));
    }
    if let Some(st) = start_text(&v.kind) {
        attr(o, "start", &st);
    }
}
