//! The `ModelStructure` of a declaration (FMI 2.0.5 section 2.2.8): which variables are
//! outputs, derivatives and initial unknowns, and their dependencies, checked against the
//! standard's rules while they are resolved.

use super::check::{check_info, check_types, check_variable, DeclarationError};
use super::rules::effective_initial;
use super::units::base_unit;
use crate::model::ModelInfo;
use crate::var::{Causality, Dependencies, Initial, Kind, Variability::Continuous, Variable};
use crate::Model;
use std::collections::{BTreeSet, HashMap};

/// One `Unknown` of `ModelStructure`: its index and, unless it depends on all knowns, the
/// indices of its dependencies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

/// The `ModelStructure` as the standard fixes it, for a declaration that is otherwise valid.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelStructure {
    pub outputs: Vec<Unknown>,
    pub derivatives: Vec<Unknown>,
    pub initial_unknowns: Vec<Unknown>,
}

/// The `ModelStructure` of `M` (indices 1-based), for tools and tests that need it as data.
pub fn model_structure<M: Model>() -> Result<ModelStructure, DeclarationError> {
    Structure::check(&M::INFO, M::variables()).map(|s| s.model_structure)
}

/// A checked declaration, with everything `ModelStructure` needs resolved to indices.
pub(super) struct Structure<'a> {
    pub(super) info: &'a ModelInfo,
    pub(super) variables: &'a [Variable],
    /// The `derivative` attribute (1-based index of the state) of each variable.
    pub(super) derivative: Vec<Option<usize>>,
    pub(super) units: BTreeSet<&'static str>,
    pub(super) model_structure: ModelStructure,
}

impl<'a> Structure<'a> {
    pub(super) fn check(
        info: &'a ModelInfo, variables: &'a [Variable],
    ) -> Result<Self, DeclarationError> {
        let mut p = Vec::new();
        check_info(info, &mut p);
        check_types(info.types, &mut p);

        let mut index: HashMap<&str, usize> = HashMap::new();
        for (i, v) in variables.iter().enumerate() {
            if index.insert(v.name, i + 1).is_some() {
                p.push(format!("variable name {:?} is declared twice", v.name));
            }
        }

        let mut units = BTreeSet::new();
        let mut derivative = vec![None; variables.len()];
        for (i, v) in variables.iter().enumerate() {
            check_variable(v, info.types, &mut p);
            units.extend(v.unit.filter(|u| base_unit(u).is_some()));
            let Some(target) = v.derivative_of else { continue };
            let mut problem = |m: &str| p.push(format!("variable {}: {m}", v.name));
            match index.get(target) {
                None => problem(&format!("derivative_of names {target:?}, which is not declared")),
                Some(&t) if t == i + 1 => problem("is declared its own derivative"),
                Some(&t) => {
                    let pair = [v, &variables[t - 1]];
                    let both = "a derivative and its state";
                    if !pair.iter().all(|v| matches!(v.kind, Kind::Real { .. })) {
                        problem(&format!("{both} {target} must both be Real"));
                    }
                    if !pair.iter().all(|v| v.variability == Continuous) {
                        problem(&format!("{both} {target} must both be continuous"));
                    }
                    derivative[i] = Some(t);
                }
            }
        }

        // Which knowns dependencies may name: at communication points (`Outputs`,
        // `Derivatives`) inputs, continuous states and the independent variable; in
        // Initialization Mode (`InitialUnknowns`) inputs, variables with initial exact and the
        // independent variable.
        let is_known = |j: usize, initialization: bool| {
            let v = &variables[j - 1];
            matches!(v.causality, Causality::Input | Causality::Independent)
                || if initialization {
                    effective_initial(v) == Some(Initial::Exact)
                } else {
                    derivative.contains(&Some(j))
                }
        };
        // The unknown of the `i`th variable (0-based) with `dependencies` on such knowns.
        let unknown = |i: usize, dependencies, initialization: bool, p: &mut Vec<String>| {
            let Dependencies::On(names) = dependencies else {
                return Unknown { index: i + 1, dependencies: None };
            };
            let (what, knowns) = match initialization {
                false => ("output_dependencies", "continuous states"),
                true => ("initial_dependencies", "variables with initial exact"),
            };
            let mut out = Vec::with_capacity(names.len());
            for name in names {
                let problem = match index.get(name) {
                    None => format!("names {name:?}, which is not declared"),
                    Some(&j) if !is_known(j, initialization) => format!(
                        "names {name}, which is not a known there (only inputs, {knowns} and \
                         the independent variable are)"
                    ),
                    Some(&j) if out.contains(&j) => format!("names {name} twice"),
                    Some(&j) => {
                        out.push(j);
                        continue;
                    }
                };
                p.push(format!("variable {}: {what} {problem}", variables[i].name));
            }
            out.sort_unstable();
            Unknown { index: i + 1, dependencies: Some(out) }
        };

        let computed = |v: &Variable| !matches!(effective_initial(v), None | Some(Initial::Exact));
        let (mut outputs, mut derivatives, mut initial) = (Vec::new(), Vec::new(), BTreeSet::new());
        for (i, v) in variables.iter().enumerate() {
            let is_output = v.causality == Causality::Output;
            if is_output && computed(v) || v.causality == Causality::CalculatedParameter {
                initial.insert(i + 1);
            }
            if let Some(t) = derivative[i] {
                // A state and its derivative are initial unknowns when they are computed in
                // Initialization Mode (section 3.1.3 of the standard, as fmpy checks it).
                for (j, v) in [(i + 1, v), (t, &variables[t - 1])] {
                    if computed(v) {
                        initial.insert(j);
                    }
                }
            }
            if is_output || derivative[i].is_some() {
                let u = unknown(i, v.output_dependencies, false, &mut p);
                if derivative[i].is_some() {
                    derivatives.push(u.clone());
                }
                if is_output {
                    outputs.push(u);
                }
            } else if v.output_dependencies != Dependencies::All {
                p.push(format!(
                    "variable {}: output_dependencies apply only to outputs and state derivatives",
                    v.name
                ));
            }
        }
        let mut initial_unknowns = Vec::with_capacity(initial.len());
        for (i, v) in variables.iter().enumerate() {
            if initial.contains(&(i + 1)) {
                initial_unknowns.push(unknown(i, v.initial_dependencies, true, &mut p));
            } else if v.initial_dependencies != Dependencies::All {
                p.push(format!(
                    "variable {}: initial_dependencies apply only to initial unknowns (outputs \
                     with initial approx or calculated, calculated parameters, states and \
                     derivatives computed in Initialization Mode)",
                    v.name
                ));
            }
        }

        if !p.is_empty() {
            let model = info.model_identifier.to_owned();
            return Err(DeclarationError { model, problems: p });
        }
        let model_structure = ModelStructure { outputs, derivatives, initial_unknowns };
        Ok(Self { info, variables, derivative, units, model_structure })
    }
}
