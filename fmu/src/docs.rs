//! `documentation/index.html` and the README's variable tables, generated from a model's
//! declaration, so the documentation cannot disagree with the model description.
//!
//! Both are deterministic (no dates), like the model description.

use crate::description::{self as xml, escape, real};
use crate::var::{EnumType, Kind, Variable};
use crate::version::Fmi;
use crate::Model;
use std::fmt::Write as _;

/// The initial (as the model description writes it), type, start, unit, min, max and
/// description cells of `v`'s row, unescaped; enumeration starts name their item, and a
/// derivative's description the state it belongs to (unless it already says so).
fn cells(v: &Variable, types: &[EnumType]) -> [String; 7] {
    let (ty, item) = match v.kind {
        Kind::Enumeration { type_name, start } => {
            let t = types.iter().find(|t| t.name == type_name);
            let item = t.and_then(|t| t.items.iter().find(|i| Some(i.1) == start));
            (format!("Enumeration {type_name}"), item)
        }
        ref k => (xml::type_name(k).to_owned(), None),
    };
    let mut start = xml::start_text(&v.kind).unwrap_or_default();
    if let Some((name, _, _)) = item {
        start = format!("{start} ({name})");
    }
    let description = match v.derivative_of {
        Some(state) if v.description.contains(&format!("der({state})")) => v.description.into(),
        Some(state) if v.description.is_empty() => format!("der({state})"),
        Some(state) => format!("{} (der({state}))", v.description),
        None => v.description.to_owned(),
    };
    let initial = xml::effective_initial(v).map_or("", xml::initial_name);
    let (min, max) = (xml::bound_text(&v.kind, v.min), xml::bound_text(&v.kind, v.max));
    let unit = v.unit.unwrap_or("").to_owned();
    [initial.into(), ty, start, unit, min, max, description]
}

/// `s` as an HTML `id`: HTML5 ids cannot contain whitespace.
fn html_id(s: &str) -> String {
    escape(&s.replace(char::is_whitespace, "_"))
}

/// `s` as one Markdown table cell: pipes escaped, line breaks as spaces.
fn md(s: &str) -> String {
    s.replace('\\', "\\\\").replace('|', "\\|").replace(['\r', '\n'], " ")
}

/// `documentation/index.html` of `M`'s FMI `fmi` archive with binaries for `platforms` (as
/// the packager names them): its description, FMI version, interfaces, platforms, identity
/// (GUID or instantiation token), default experiment, capabilities, every variable and the
/// enumeration types, as plain HTML5.
///
/// # Panics
/// If the declaration is invalid (as [`xml::model_description`]).
#[must_use]
pub fn html<M: Model>(fmi: Fmi, platforms: &[String]) -> String {
    let (info, variables) = (&M::INFO, M::variables());
    let identity = xml::identity(fmi, info, variables).unwrap_or_else(|e| panic!("{e}"));
    let caps = &info.capabilities;
    let id = escape(info.model_identifier);
    let interfaces =
        if caps.model_exchange { "Model Exchange, Co-Simulation" } else { "Co-Simulation" };
    let version = fmi.number();
    let mut o = String::with_capacity(4096 + 400 * variables.len());
    o.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
    let _ = writeln!(o, "<title>{id}: FMI {version} FMU ({interfaces})</title>");
    o.push_str(
        "<style>\nbody { font-family: sans-serif; margin: 2em; max-width: 80em; }\n\
         table { border-collapse: collapse; margin-bottom: 1.5em; }\n\
         th, td { border: 1px solid #999; padding: 0.2em 0.5em; text-align: left; vertical-align: top; }\n\
         th { background: #eee; }\n\
         td.num { text-align: right; font-family: monospace; }\n\
         </style>\n</head>\n<body>\n",
    );
    let _ = writeln!(o, "<h1>{id}</h1>\n<p>{}</p>", escape(info.description));

    let yes_no = |b: bool| if b { "yes" } else { "no" };
    let (identity_name, derivatives) = match fmi {
        Fmi::V2 => ("GUID", "Directional derivatives"),
        Fmi::V3 => ("Instantiation token", "Directional and adjoint derivatives"),
    };
    let platforms = platforms.join(", ");
    let order = caps.max_output_derivative_order.to_string();
    let interpolates = yes_no(caps.can_interpolate_inputs);
    let rows = [
        ("FMI version", version),
        ("Interfaces", interfaces),
        ("Platforms", &platforms),
        ("Model identifier", info.model_identifier),
        (identity_name, &identity),
        ("Version", info.version),
        ("Author", info.author),
        ("License", info.license),
        ("Interpolates inputs (Co-Simulation)", interpolates),
        ("Output derivatives up to order (Co-Simulation)", &order),
        (derivatives, yes_no(caps.provides_directional_derivative)),
        ("FMU state", "get, set and serialize"),
        ("Communication step size", "variable (Co-Simulation)"),
    ];
    let e = &info.default_experiment;
    let experiment = [
        Some(("Start time", e.start_time)),
        Some(("Stop time", e.stop_time)),
        Some(("Step size", e.step_size)),
        e.tolerance.map(|t| ("Tolerance", t)),
    ];
    o.push_str("<table>\n<tbody>\n");
    for (k, v) in rows.map(|(k, v)| (k, escape(v))) {
        let _ = writeln!(o, "<tr><th scope=\"row\">{k}</th><td>{v}</td></tr>");
    }
    o.push_str("</tbody>\n</table>\n<h2>Default experiment</h2>\n<table>\n<tbody>\n");
    for (k, v) in experiment.into_iter().flatten() {
        let v = escape(&real(v));
        let _ = writeln!(o, "<tr><th scope=\"row\">{k}</th><td class=\"num\">{v}</td></tr>");
    }
    o.push_str("</tbody>\n</table>\n<h2>Variables</h2>\n<table>\n<thead>\n<tr>");
    let columns = "VR Name Causality Variability Initial Type Start Unit Min Max Description";
    for c in columns.split(' ') {
        let _ = write!(o, "<th scope=\"col\">{c}</th>");
    }
    o.push_str("</tr>\n</thead>\n<tbody>\n");
    for (i, v) in variables.iter().enumerate() {
        let (id, name) = (html_id(v.name), escape(v.name));
        let causality = xml::causality_name(v.causality);
        let variability = xml::variability_name(v.variability);
        let [initial, ty, start, unit, min, max, description] =
            cells(v, info.types).map(|c| escape(&c));
        let _ = writeln!(
            o,
            "<tr id=\"{id}\"><td class=\"num\">{i}</td><td><code>{name}</code></td>\
             <td>{causality}</td><td>{variability}</td><td>{initial}</td><td>{ty}</td>\
             <td class=\"num\">{start}</td><td>{unit}</td><td class=\"num\">{min}</td>\
             <td class=\"num\">{max}</td><td>{description}</td></tr>",
        );
    }
    o.push_str("</tbody>\n</table>\n");

    if !info.types.is_empty() {
        o.push_str("<h2>Enumeration types</h2>\n");
    }
    for t in info.types {
        let (id, name) = (html_id(t.name), escape(t.name));
        let _ = writeln!(o, "<h3 id=\"type-{id}\">{name}</h3>");
        if !t.description.is_empty() {
            let _ = writeln!(o, "<p>{}</p>", escape(t.description));
        }
        o.push_str(
            "<table>\n<thead>\n<tr><th scope=\"col\">Value</th><th scope=\"col\">Item</th>\
             <th scope=\"col\">Description</th></tr>\n</thead>\n<tbody>\n",
        );
        for (name, value, description) in t.items {
            let (name, description) = (escape(name), escape(description));
            let _ = writeln!(
                o,
                "<tr><td class=\"num\">{value}</td><td><code>{name}</code></td><td>{description}</td></tr>",
            );
        }
        o.push_str("</tbody>\n</table>\n");
    }
    o.push_str(
        "<p>Generated from the model's declaration, like its modelDescription.xml.</p>\n\
         </body>\n</html>\n",
    );
    o
}

/// The Markdown table of `M`'s variables (and the items of its enumeration types), for its
/// README.
#[must_use]
pub fn markdown_table<M: Model>() -> String {
    let types = M::INFO.types;
    let mut o = String::new();
    o.push_str(
        "| VR | Name | Causality | Variability | Type | Start | Unit | Min | Max | Description |\n\
         |---:|------|-----------|-------------|------|------:|------|----:|----:|-------------|\n",
    );
    for (i, v) in M::variables().iter().enumerate() {
        let [initial, ty, start, unit, min, max, description] = cells(v, types).map(|c| md(&c));
        let causality = match initial.as_str() {
            "" => xml::causality_name(v.causality).to_owned(),
            init => format!("{} ({init})", xml::causality_name(v.causality)),
        };
        let (name, variability) = (md(v.name), xml::variability_name(v.variability));
        let _ = writeln!(
            o,
            "| {i} | `{name}` | {causality} | {variability} | {ty} | {start} | {unit} | {min} | \
             {max} | {description} |",
        );
    }
    for t in types {
        let items: Vec<String> =
            t.items.iter().map(|(name, value, _)| format!("{value} = `{}`", md(name))).collect();
        let _ = write!(o, "\nEnumeration `{}`: {}.\n", md(t.name), items.join(", "));
    }
    o
}
