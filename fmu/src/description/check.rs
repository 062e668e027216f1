//! The checks of a declaration against the rules of the standard that it can break: the model
//! information, enumeration types and each variable (section 2.2.7's table, start values,
//! bounds, units, enumeration starts). Each problem is a message that names what it concerns.

use super::rules::{allowed_initials, causality_name, combination_allowed, effective_initial};
use super::rules::{initial_name, start_text, type_name, variability_name};
use super::units::base_unit;
use super::writer::real;
use crate::model::ModelInfo;
use crate::var::{Causality, EnumType, Initial, Kind, Variability, Variable};
use std::fmt;

/// Why a declaration cannot be described: every problem found, each naming what it concerns.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DeclarationError {
    pub model: String,
    pub problems: Vec<String>,
}

impl fmt::Display for DeclarationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the declaration of model {} is invalid:", self.model)?;
        self.problems.iter().try_for_each(|p| write!(f, "\n  - {p}"))
    }
}

impl std::error::Error for DeclarationError {}

/// A problem if `s` holds a character that XML 1.0 cannot carry at all, even escaped.
fn check_string(what: &str, s: &str, p: &mut Vec<String>) {
    let legal = |c| matches!(c, '\t' | '\n' | '\r' | ' '..='\u{fffd}' | '\u{10000}'..);
    if let Some(c) = s.chars().find(|&c| !legal(c)) {
        p.push(format!("{what} contains {c:?}, which XML cannot carry"));
    }
}

pub(super) fn check_info(info: &ModelInfo, p: &mut Vec<String>) {
    let id = info.model_identifier;
    let mut chars = id.chars();
    let head = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    if !(head && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')) {
        p.push(format!(
            "model_identifier {id:?} is not a C identifier (it names the shared library and the FMU)"
        ));
    }
    for (what, s) in [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
        ("license", info.license),
    ] {
        check_string(&format!("model {what}"), s, p);
    }
    let e = info.default_experiment;
    let (start, stop, step) = (e.start_time, e.stop_time, e.step_size);
    let mut expected = |m: String| p.push(format!("default experiment: expected {m}"));
    if !(start.is_finite() && stop.is_finite() && start < stop) {
        expected(format!("finite start time < stop time but was {start} and {stop}"));
    }
    if !(step.is_finite() && step > 0.0 && step <= stop - start) {
        expected(format!("0 < step size <= stop - start but was {step}"));
    }
    if let Some(t) = e.tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
        expected(format!("a positive tolerance but was {t}"));
    }
}

pub(super) fn check_types(types: &[EnumType], p: &mut Vec<String>) {
    for (i, t) in types.iter().enumerate() {
        let ty = t.name;
        if ty.is_empty() {
            p.push("an enumeration type has an empty name".into());
        }
        if types[..i].iter().any(|o| o.name == ty) {
            p.push(format!("enumeration type {ty} is declared twice"));
        }
        check_string(&format!("enumeration type {ty}"), ty, p);
        check_string(&format!("description of enumeration type {ty}"), t.description, p);
        if t.items.is_empty() {
            p.push(format!("enumeration type {ty} has no items"));
        }
        for (j, &(name, value, description)) in t.items.iter().enumerate() {
            let before = &t.items[..j];
            if name.is_empty() {
                p.push(format!("enumeration type {ty}: an item has no name"));
            }
            if before.iter().any(|o| o.0 == name) {
                p.push(format!("enumeration type {ty}: item name {name} is declared twice"));
            }
            if before.iter().any(|o| o.1 == value) {
                p.push(format!("enumeration type {ty}: item value {value} is declared twice"));
            }
            check_string(&format!("enumeration type {ty}: item"), name, p);
            check_string(&format!("enumeration type {ty}: item {name}"), description, p);
        }
    }
}

pub(super) fn check_variable(v: &Variable, types: &[EnumType], p: &mut Vec<String>) {
    let name = v.name;
    if name.is_empty() {
        p.push("a variable has an empty name".into());
    }
    if name.contains(['\r', '\n', '\t']) {
        p.push(format!("variable {name:?}: flat names cannot contain CR, LF or TAB"));
    }
    check_string(&format!("variable name {name:?}"), name, p);
    check_string(&format!("description of variable {name}"), v.description, p);
    let mut problem = |m: String| p.push(format!("variable {name}: {m}"));

    let (c, var) = (v.causality, v.variability);
    let combination =
        format!("causality {} with variability {}", causality_name(c), variability_name(var));
    let allowed = allowed_initials(c, var);
    match v.initial {
        _ if !combination_allowed(c, var) => {
            problem(format!("{combination} is not allowed (FMI 2.0.5 section 2.2.7)"));
        }
        Some(i) if allowed.is_empty() => problem(format!(
            "{combination} takes no initial, but initial {} is declared",
            initial_name(i)
        )),
        Some(i) if !allowed.contains(&i) => {
            let names: Vec<&str> = allowed.iter().map(|&a| initial_name(a)).collect();
            let (names, i) = (names.join(" or "), initial_name(i));
            problem(format!("{combination} allows initial {names} but not {i}"));
        }
        _ => {}
    }
    let is_real = matches!(v.kind, Kind::Real { .. });
    if !is_real && var == Variability::Continuous {
        let ty = type_name(&v.kind);
        problem(format!("only Real variables can be continuous, this is {ty}"));
    }

    let initial = effective_initial(v);
    let has_start = start_text(&v.kind).is_some();
    if !has_start
        && (c == Causality::Input || matches!(initial, Some(Initial::Exact | Initial::Approx)))
    {
        let what = match initial {
            Some(i) => format!("initial {}", initial_name(i)),
            None => format!("causality {}", causality_name(c)),
        };
        problem(format!("{what} needs a start value"));
    }
    if has_start && c == Causality::Independent {
        problem("the independent variable cannot have a start value".into());
    } else if has_start && combination_allowed(c, var) && initial == Some(Initial::Calculated) {
        problem("initial calculated cannot have a start value".into());
    }

    for (what, x) in [("min", v.min), ("max", v.max)] {
        match (x, &v.kind) {
            (None, _) => {}
            (Some(x), _) if x.is_nan() => problem(format!("{what} is NaN")),
            (Some(_), Kind::Boolean { .. }) => problem(format!("a Boolean has no {what}")),
            (Some(x), Kind::Integer { .. } | Kind::Enumeration { .. })
                if x.fract() != 0.0 || x < f64::from(i32::MIN) || x > f64::from(i32::MAX) =>
            {
                problem(format!("{what} {x} is not a 32-bit integer"));
            }
            _ => {}
        }
    }
    let lo = v.min.unwrap_or(f64::NEG_INFINITY);
    let hi = v.max.unwrap_or(f64::INFINITY);
    if lo > hi {
        problem(format!("min {lo} > max {hi}"));
    }
    let start = match v.kind {
        Kind::Real { start } => start,
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.map(f64::from),
        Kind::Boolean { .. } => None,
    };
    if let Some(s) = start.filter(|s| !s.is_finite()) {
        problem(format!("expected a finite start value but was {s}"));
    }
    if let Some(s) = start.filter(|&s| s < lo || s > hi) {
        problem(format!("start {s} is outside [{}, {}]", real(lo), real(hi)));
    }
    if v.unit.is_some() && !is_real {
        problem("only Real variables have a unit in FMI 2.0".into());
    }
    if let Some(u) = v.unit.filter(|u| base_unit(u).is_none()) {
        let add = "add it there with its SI exponents";
        problem(format!("unit {u:?} is not in fmu::xml::UNITS ({add})"));
    }
    let Kind::Enumeration { type_name, start } = v.kind else {
        return;
    };
    match (types.iter().find(|t| t.name == type_name), start) {
        (None, _) => {
            problem(format!("enumeration type {type_name:?} is not in the model's types"));
        }
        (Some(t), Some(s)) if !t.items.iter().any(|i| i.1 == s) => {
            let values: Vec<String> =
                t.items.iter().map(|i| format!("{} ({})", i.1, i.0)).collect();
            let values = values.join(", ");
            problem(format!("start {s} is not an item of {type_name}, expected one of {values}"));
        }
        _ => {}
    }
}
