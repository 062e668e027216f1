//! The checks of a declaration against the rules of the standard that it can break: the model
//! information, enumeration types and each variable (section 2.2.7's table, start values,
//! bounds, units, enumeration starts). Each problem is a message that names what it concerns.

use super::rules::{
    allowed_initials, causality_name, combination_allowed, effective_initial, has_start,
    initial_name, type_name, variability_name,
};
use super::writer::{illegal_xml_char, real};
use crate::model::{DefaultExperiment, ModelInfo};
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
        for p in &self.problems {
            write!(f, "\n  - {p}")?;
        }
        Ok(())
    }
}

impl std::error::Error for DeclarationError {}

fn check_string(what: &str, s: &str, p: &mut Vec<String>) {
    if let Some(c) = illegal_xml_char(s) {
        p.push(format!("{what} contains {c:?}, which XML cannot carry"));
    }
}

pub(super) fn check_info(info: &ModelInfo, p: &mut Vec<String>) {
    let id = info.model_identifier;
    let mut chars = id.chars();
    let c_identifier = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !c_identifier {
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
    let DefaultExperiment { start_time, stop_time, step_size, tolerance } = info.default_experiment;
    if !(start_time.is_finite() && stop_time.is_finite() && start_time < stop_time) {
        p.push(format!(
            "default experiment: expected finite start time < stop time but was {start_time} and {stop_time}"
        ));
    }
    if !(step_size.is_finite() && step_size > 0.0 && step_size <= stop_time - start_time) {
        p.push(format!(
            "default experiment: expected 0 < step size <= stop - start but was {step_size}"
        ));
    }
    if let Some(t) = tolerance {
        if !(t.is_finite() && t > 0.0) {
            p.push(format!("default experiment: expected a positive tolerance but was {t}"));
        }
    }
}

pub(super) fn check_types(types: &[EnumType], p: &mut Vec<String>) {
    for (i, t) in types.iter().enumerate() {
        if t.name.is_empty() {
            p.push("an enumeration type has an empty name".into());
        }
        if types[..i].iter().any(|o| o.name == t.name) {
            p.push(format!("enumeration type {} is declared twice", t.name));
        }
        check_string(&format!("enumeration type {}", t.name), t.name, p);
        check_string(&format!("description of enumeration type {}", t.name), t.description, p);
        if t.items.is_empty() {
            p.push(format!("enumeration type {} has no items", t.name));
        }
        for (j, (name, value, description)) in t.items.iter().enumerate() {
            if name.is_empty() {
                p.push(format!("enumeration type {}: an item has no name", t.name));
            }
            if t.items[..j].iter().any(|o| o.0 == *name) {
                p.push(format!("enumeration type {}: item name {name} is declared twice", t.name));
            }
            if t.items[..j].iter().any(|o| o.1 == *value) {
                p.push(format!(
                    "enumeration type {}: item value {value} is declared twice",
                    t.name
                ));
            }
            check_string(&format!("enumeration type {}: item", t.name), name, p);
            check_string(&format!("enumeration type {}: item {name}", t.name), description, p);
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

    let (c, var) = (v.causality, v.variability);
    let combination =
        format!("causality {} with variability {}", causality_name(c), variability_name(var));
    if !combination_allowed(c, var) {
        p.push(format!("variable {name}: {combination} is not allowed (FMI 2.0.5 section 2.2.7)"));
    } else if let Some(i) = v.initial {
        let allowed = allowed_initials(c, var);
        if allowed.is_empty() {
            p.push(format!(
                "variable {name}: {combination} takes no initial, but initial {} is declared",
                initial_name(i)
            ));
        } else if !allowed.contains(&i) {
            let names: Vec<&str> = allowed.iter().map(|&a| initial_name(a)).collect();
            p.push(format!(
                "variable {name}: {combination} allows initial {} but not {}",
                names.join(" or "),
                initial_name(i)
            ));
        }
    }
    if !matches!(v.kind, Kind::Real { .. }) && var == Variability::Continuous {
        p.push(format!(
            "variable {name}: only Real variables can be continuous, this is {}",
            type_name(&v.kind)
        ));
    }

    let needs_start = c == Causality::Input
        || matches!(effective_initial(v), Some(Initial::Exact | Initial::Approx));
    let forbids_start = c == Causality::Independent
        || (combination_allowed(c, var) && effective_initial(v) == Some(Initial::Calculated));
    if needs_start && !has_start(&v.kind) {
        p.push(format!(
            "variable {name}: {} needs a start value",
            match effective_initial(v) {
                Some(i) => format!("initial {}", initial_name(i)),
                None => format!("causality {}", causality_name(c)),
            }
        ));
    }
    if forbids_start && has_start(&v.kind) {
        p.push(format!(
            "variable {name}: {} cannot have a start value",
            if c == Causality::Independent {
                "the independent variable".to_owned()
            } else {
                "initial calculated".to_owned()
            }
        ));
    }

    for (what, x) in [("min", v.min), ("max", v.max)] {
        match (x, &v.kind) {
            (None, _) => {}
            (Some(x), _) if x.is_nan() => p.push(format!("variable {name}: {what} is NaN")),
            (Some(_), Kind::Boolean { .. }) => {
                p.push(format!("variable {name}: a Boolean has no {what}"));
            }
            (Some(x), Kind::Integer { .. } | Kind::Enumeration { .. })
                if x.fract() != 0.0 || x < f64::from(i32::MIN) || x > f64::from(i32::MAX) =>
            {
                p.push(format!("variable {name}: {what} {x} is not a 32-bit integer"));
            }
            _ => {}
        }
    }
    let lo = v.min.unwrap_or(f64::NEG_INFINITY);
    let hi = v.max.unwrap_or(f64::INFINITY);
    if lo > hi {
        p.push(format!("variable {name}: min {lo} > max {hi}"));
    }
    let start = match v.kind {
        Kind::Real { start } => {
            if let Some(s) = start {
                if !s.is_finite() {
                    p.push(format!("variable {name}: expected a finite start value but was {s}"));
                }
            }
            start
        }
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.map(f64::from),
        Kind::Boolean { .. } => None,
    };
    if let Some(s) = start {
        if s < lo || s > hi {
            p.push(format!("variable {name}: start {s} is outside [{}, {}]", real(lo), real(hi)));
        }
    }
    if v.unit.is_some() && !matches!(v.kind, Kind::Real { .. }) {
        p.push(format!("variable {name}: only Real variables have a unit in FMI 2.0"));
    }
    if let Kind::Enumeration { type_name, start } = v.kind {
        match types.iter().find(|t| t.name == type_name) {
            None => p.push(format!(
                "variable {name}: enumeration type {type_name:?} is not in the model's types"
            )),
            Some(t) => {
                if let Some(s) = start {
                    if !t.items.iter().any(|i| i.1 == s) {
                        let values: Vec<String> =
                            t.items.iter().map(|i| format!("{} ({})", i.1, i.0)).collect();
                        p.push(format!(
                            "variable {name}: start {s} is not an item of {type_name}, expected one of {}",
                            values.join(", ")
                        ));
                    }
                }
            }
        }
    }
}
