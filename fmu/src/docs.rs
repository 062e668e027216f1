//! `documentation/index.html` and the README's variable tables, generated from a model's
//! declaration, so the documentation cannot disagree with the model description.
//!
//! Both are deterministic (no dates), like the model description.

use crate::description::{self as xml, escape};
use crate::model::ModelInfo;
use crate::state::Interface;
use crate::var::{EnumType, Kind, Variable};
use crate::version::Fmi;
use crate::Model;
use std::fmt::Write as _;

/// The type, start, unit, min, max and description cells of `v`'s row, unescaped.
fn cells(v: &Variable, types: &[EnumType]) -> [String; 6] {
    [
        type_shown(v),
        start_shown(v, types),
        v.unit.unwrap_or("").to_owned(),
        bound(v, v.min),
        bound(v, v.max),
        description_shown(v),
    ]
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
    let identity = match fmi {
        Fmi::V2 => xml::try_model_description::<M>().map(|_| xml::guid::<M>()),
        Fmi::V3 => {
            xml::describe_fmi3(&M::INFO, M::variables()).map(|_| xml::instantiation_token::<M>())
        }
    };
    let identity = identity.unwrap_or_else(|e| panic!("{e}"));
    html_of(&M::INFO, M::variables(), fmi, &identity, platforms)
}

/// The interfaces an FMU of `info` offers, in the order of its model description.
fn interfaces(info: &ModelInfo) -> Vec<Interface> {
    let me = info.capabilities.model_exchange;
    let all = [(me, Interface::ModelExchange), (true, Interface::CoSimulation)];
    all.into_iter().filter(|p| p.0).map(|p| p.1).collect()
}

/// The Markdown table of `M`'s variables, for its README.
#[must_use]
pub fn markdown_table<M: Model>() -> String {
    markdown_table_of(&M::INFO, M::variables())
}

/// `s` as an HTML `id`: HTML5 ids cannot contain whitespace.
fn html_id(s: &str) -> String {
    escape(&s.replace(char::is_whitespace, "_"))
}

/// `s` as one Markdown table cell: pipes escaped, line breaks as spaces.
fn md(s: &str) -> String {
    s.replace('\\', "\\\\").replace('|', "\\|").replace(['\r', '\n'], " ")
}

/// The start value as a reader wants it: enumeration starts with their item name.
fn start_shown(v: &Variable, types: &[EnumType]) -> String {
    let Some(text) = xml::start_text(&v.kind) else {
        return String::new();
    };
    if let Kind::Enumeration { type_name, start: Some(s) } = v.kind {
        let item = types
            .iter()
            .find(|t| t.name == type_name)
            .and_then(|t| t.items.iter().find(|i| i.1 == s));
        if let Some((name, _, _)) = item {
            return format!("{text} ({name})");
        }
    }
    text
}

fn type_shown(v: &Variable) -> String {
    match v.kind {
        Kind::Enumeration { type_name, .. } => format!("Enumeration {type_name}"),
        ref k => xml::type_name(k).to_owned(),
    }
}

fn bound(v: &Variable, x: Option<f64>) -> String {
    match (x, &v.kind) {
        (None, _) => String::new(),
        (Some(x), Kind::Real { .. }) => xml::real(x),
        (Some(x), _) => format!("{x}"),
    }
}

fn initial_shown(v: &Variable) -> &'static str {
    xml::written_initial(v).map_or("", xml::initial_name)
}

/// The description, with the state a derivative belongs to (unless it already says so).
fn description_shown(v: &Variable) -> String {
    match v.derivative_of {
        Some(state) if v.description.contains(&format!("der({state})")) => v.description.to_owned(),
        Some(state) if v.description.is_empty() => format!("der({state})"),
        Some(state) => format!("{} (der({state}))", v.description),
        None => v.description.to_owned(),
    }
}

/// The HTML page of the model `info` with `variables` in an FMI `fmi` archive of the GUID
/// (FMI 2.0) or instantiation token (FMI 3.0) `identity` with binaries for `platforms`.
#[must_use]
pub fn html_of(
    info: &ModelInfo, variables: &[Variable], fmi: Fmi, identity: &str, platforms: &[String],
) -> String {
    let id = escape(info.model_identifier);
    let titles: Vec<&str> = interfaces(info).into_iter().map(Interface::title).collect();
    let interfaces = titles.join(", ");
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
    let _ = writeln!(o, "<h1>{id}</h1>");
    let _ = writeln!(o, "<p>{}</p>", escape(info.description));

    o.push_str("<table>\n<tbody>\n");
    let caps = &info.capabilities;
    let yes_no = |b: bool| if b { "yes" } else { "no" };
    for (k, v) in [
        ("FMI version", version.to_owned()),
        ("Interfaces", interfaces.clone()),
        ("Platforms", platforms.join(", ")),
        ("Model identifier", info.model_identifier.to_owned()),
        (
            match fmi {
                Fmi::V2 => "GUID",
                Fmi::V3 => "Instantiation token",
            },
            identity.to_owned(),
        ),
        ("Version", info.version.to_owned()),
        ("Author", info.author.to_owned()),
        ("License", info.license.to_owned()),
        ("Interpolates inputs (Co-Simulation)", yes_no(caps.can_interpolate_inputs).to_owned()),
        (
            "Output derivatives up to order (Co-Simulation)",
            caps.max_output_derivative_order.to_string(),
        ),
        (
            match fmi {
                Fmi::V2 => "Directional derivatives",
                Fmi::V3 => "Directional and adjoint derivatives",
            },
            yes_no(caps.provides_directional_derivative).to_owned(),
        ),
        ("FMU state", "get, set and serialize".to_owned()),
        ("Communication step size", "variable (Co-Simulation)".to_owned()),
    ] {
        let _ = writeln!(o, "<tr><th scope=\"row\">{k}</th><td>{}</td></tr>", escape(&v));
    }
    o.push_str("</tbody>\n</table>\n");

    let e = &info.default_experiment;
    o.push_str("<h2>Default experiment</h2>\n<table>\n<tbody>\n");
    let mut rows = vec![
        ("Start time", xml::real(e.start_time)),
        ("Stop time", xml::real(e.stop_time)),
        ("Step size", xml::real(e.step_size)),
    ];
    if let Some(t) = e.tolerance {
        rows.push(("Tolerance", xml::real(t)));
    }
    for (k, v) in rows {
        let _ =
            writeln!(o, "<tr><th scope=\"row\">{k}</th><td class=\"num\">{}</td></tr>", escape(&v));
    }
    o.push_str("</tbody>\n</table>\n");

    o.push_str("<h2>Variables</h2>\n<table>\n<thead>\n<tr>");
    for c in [
        "VR",
        "Name",
        "Causality",
        "Variability",
        "Initial",
        "Type",
        "Start",
        "Unit",
        "Min",
        "Max",
        "Description",
    ] {
        let _ = write!(o, "<th scope=\"col\">{c}</th>");
    }
    o.push_str("</tr>\n</thead>\n<tbody>\n");
    for (i, v) in variables.iter().enumerate() {
        let (id, name) = (html_id(v.name), escape(v.name));
        let causality = xml::causality_name(v.causality);
        let variability = xml::variability_name(v.variability);
        let initial = initial_shown(v);
        let [ty, start, unit, min, max, description] = cells(v, info.types).map(|c| escape(&c));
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
        for t in info.types {
            let _ = writeln!(o, "<h3 id=\"type-{}\">{}</h3>", html_id(t.name), escape(t.name));
            if !t.description.is_empty() {
                let _ = writeln!(o, "<p>{}</p>", escape(t.description));
            }
            o.push_str(
                "<table>\n<thead>\n<tr><th scope=\"col\">Value</th><th scope=\"col\">Item</th>\
                 <th scope=\"col\">Description</th></tr>\n</thead>\n<tbody>\n",
            );
            for (name, value, description) in t.items {
                let _ = writeln!(
                    o,
                    "<tr><td class=\"num\">{value}</td><td><code>{}</code></td><td>{}</td></tr>",
                    escape(name),
                    escape(description)
                );
            }
            o.push_str("</tbody>\n</table>\n");
        }
    }

    o.push_str(
        "<p>Generated from the model's declaration, like its modelDescription.xml.</p>\n\
         </body>\n</html>\n",
    );
    o
}

/// The Markdown variable table of `variables` (and the items of `info`'s enumeration types).
#[must_use]
pub fn markdown_table_of(info: &ModelInfo, variables: &[Variable]) -> String {
    let mut o = String::new();
    o.push_str(
        "| VR | Name | Causality | Variability | Type | Start | Unit | Min | Max | Description |\n",
    );
    o.push_str(
        "|---:|------|-----------|-------------|------|------:|------|----:|----:|-------------|\n",
    );
    for (i, v) in variables.iter().enumerate() {
        let causality = match initial_shown(v) {
            "" => xml::causality_name(v.causality).to_owned(),
            init => format!("{} ({init})", xml::causality_name(v.causality)),
        };
        let name = md(v.name);
        let variability = xml::variability_name(v.variability);
        let [ty, start, unit, min, max, description] = cells(v, info.types).map(|c| md(&c));
        let _ = writeln!(
            o,
            "| {i} | `{name}` | {causality} | {variability} | {ty} | {start} | {unit} | {min} | \
             {max} | {description} |",
        );
    }
    for t in info.types {
        let items: Vec<String> =
            t.items.iter().map(|(name, value, _)| format!("{value} = `{}`", md(name))).collect();
        let _ = write!(o, "\nEnumeration `{}`: {}.\n", md(t.name), items.join(", "));
    }
    o
}
