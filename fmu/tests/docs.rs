//! The generated documentation of a test model: every variable listed with its attributes,
//! escaping, well-formed HTML, determinism, and the Markdown table.

#[macro_use]
mod common;

use fmu::{
    docs, xml, Capabilities, DefaultExperiment, EnumType, Fmi, Initial, ModelInfo, Variable,
};
use serde::{Deserialize, Serialize};

const INFO: ModelInfo = ModelInfo {
    model_identifier: "DocModel",
    description: "Documented <model> & friends",
    author: "Tests",
    version: "0.1.0",
    license: "MIT",
    default_experiment: DefaultExperiment {
        start_time: 0.0,
        stop_time: 5.0,
        step_size: 0.01,
        tolerance: None,
    },
    types: &[EnumType {
        name: "Law",
        description: "Control law",
        items: &[("smc", 1, "Sliding mode"), ("ftsmc", 2, "Fast terminal")],
    }],
    capabilities: Capabilities {
        can_interpolate_inputs: false,
        max_output_derivative_order: 0,
        provides_directional_derivative: false,
        model_exchange: false,
    },
};

fmu::variables! {
    mod vr {
        u = Variable::real_input(0.0).unit("N.m").min(-1.0).max(1.0).describe("Torque | in"),
        law = Variable::enum_parameter("Law", 2).describe("Which law"),
        y = Variable::real_output()
            .initial(Initial::Exact)
            .start(1e-3)
            .unit("rad")
            .describe("Angle <y>"),
    }
}

#[derive(Clone, Serialize, Deserialize)]
struct DocModel;

declaration_only!(DocModel, INFO, &vr::VARIABLES);

/// Every non-void element is closed in order (a check of well-formedness, not of HTML5 rules).
fn assert_balanced(html: &str) {
    const VOID: [&str; 3] = ["meta", "br", "hr"];
    let mut stack: Vec<String> = Vec::new();
    let mut rest = html;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').expect("unclosed tag");
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if tag.starts_with('!') {
            continue;
        }
        let name: String = tag
            .trim_start_matches('/')
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        if VOID.contains(&name.as_str()) {
            continue;
        }
        if tag.starts_with('/') {
            assert_eq!(stack.pop().as_deref(), Some(name.as_str()), "at </{name}>");
        } else {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed: {stack:?}");
}

#[test]
fn html_lists_every_variable() {
    let platforms = [
        "linux64 (Linux)".to_owned(),
        "win32 (<32-bit> Windows)".to_owned(),
    ];
    let page = docs::html::<DocModel>(Fmi::V2, &platforms);
    assert!(page.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
    assert!(page.contains("<meta charset=\"utf-8\">"));
    assert!(page.contains("<h1>DocModel</h1>"));
    assert!(page.contains("Documented &lt;model&gt; &amp; friends"));
    assert!(page.contains(&xml::guid::<DocModel>()));
    assert!(page.contains("<title>DocModel: FMI 2.0 FMU (Co-Simulation)</title>"));
    assert!(page.contains("<th scope=\"row\">FMI version</th><td>2.0</td>"));
    assert!(page.contains("<th scope=\"row\">Interfaces</th><td>Co-Simulation</td>"));
    assert!(page.contains(
        "<th scope=\"row\">Platforms</th><td>linux64 (Linux), win32 (&lt;32-bit&gt; Windows)</td>"
    ));
    assert!(page.contains(
        "<tr id=\"u\"><td class=\"num\">0</td><td><code>u</code></td><td>input</td><td>continuous</td>\
         <td></td><td>Real</td><td class=\"num\">0</td><td>N.m</td><td class=\"num\">-1</td>\
         <td class=\"num\">1</td><td>Torque | in</td></tr>"
    ));
    assert!(page.contains("<td>Enumeration Law</td><td class=\"num\">2 (ftsmc)</td>"));
    assert!(page.contains("<td>exact</td><td>Real</td><td class=\"num\">0.001</td><td>rad</td>"));
    assert!(page.contains("Angle &lt;y&gt;"));
    assert!(page.contains("<h3 id=\"type-Law\">Law</h3>"));
    assert!(page.contains("<td class=\"num\">1</td><td><code>smc</code></td><td>Sliding mode</td>"));
    assert!(page.contains("<th scope=\"row\">Stop time</th><td class=\"num\">5</td>"));
    assert_balanced(&page);
    assert_eq!(page, docs::html::<DocModel>(Fmi::V2, &platforms));
}

/// The page of the FMI 3.0 archive names FMI 3.0 and the instantiation token, not FMI 2.0's
/// version or GUID; the variables are the same.
#[test]
fn the_fmi3_page_names_its_version_and_token() {
    let page = docs::html::<DocModel>(Fmi::V3, &[]);
    assert!(page.contains("<title>DocModel: FMI 3.0 FMU (Co-Simulation)</title>"));
    assert!(page.contains("<th scope=\"row\">FMI version</th><td>3.0</td>"));
    let token = xml::instantiation_token::<DocModel>();
    assert!(page.contains(&format!(
        "<th scope=\"row\">Instantiation token</th><td>{token}</td>"
    )));
    assert!(!page.contains("2.0") && !page.contains(&xml::guid::<DocModel>()));
    assert!(page.contains("<tr id=\"u\">"));
    assert_balanced(&page);
}

#[test]
fn markdown_table() {
    let t = docs::markdown_table::<DocModel>();
    let lines: Vec<&str> = t.lines().collect();
    assert_eq!(
        lines[0],
        "| VR | Name | Causality | Variability | Type | Start | Unit | Min | Max | Description |"
    );
    assert_eq!(
        lines[2],
        "| 0 | `u` | input | continuous | Real | 0 | N.m | -1 | 1 | Torque \\| in |"
    );
    assert_eq!(
        lines[3],
        "| 1 | `law` | parameter (exact) | fixed | Enumeration Law | 2 (ftsmc) |  |  |  | Which law |"
    );
    assert!(t.contains("Enumeration `Law`: 1 = `smc`, 2 = `ftsmc`."));
    // Every row has the header's number of cells.
    for l in &lines[..2 + vr::VARIABLES.len()] {
        assert_eq!(l.replace("\\|", "").matches('|').count(), 11, "{l}");
    }
}
