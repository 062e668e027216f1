//! The `ModelStructure` of a declaration (FMI 2.0.5 section 2.2.8): which variables are
//! outputs, derivatives and initial unknowns, and their dependencies, checked against the
//! standard's rules while they are resolved.

use super::check::{check_info, check_types, check_variable, DeclarationError};
use super::rules::effective_initial;
use super::units::UNITS;
use crate::model::ModelInfo;
use crate::var::{Causality, Dependencies, Initial, Kind, Variability, Variable};
use crate::Model;
use std::collections::{BTreeSet, HashMap};

/// One `Unknown` of `ModelStructure`: its index and, unless it depends on all knowns, the
/// indices of its dependencies.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Unknown {
    pub index: usize,
    pub dependencies: Option<Vec<usize>>,
}

/// A checked declaration, with everything `ModelStructure` needs resolved to indices.
pub(super) struct Structure<'a> {
    pub(super) info: &'a ModelInfo,
    pub(super) variables: &'a [Variable],
    /// The `derivative` attribute (1-based index of the state) of each variable.
    pub(super) derivative: Vec<Option<usize>>,
    pub(super) units: BTreeSet<&'static str>,
    pub(super) outputs: Vec<Unknown>,
    pub(super) derivatives: Vec<Unknown>,
    pub(super) initial_unknowns: Vec<Unknown>,
}

/// Which knowns an unknown's dependencies may name.
#[derive(Clone, Copy)]
enum Knowns {
    /// `Outputs`, `Derivatives`: inputs, continuous states and the independent variable.
    AtCommunicationPoint,
    /// `InitialUnknowns`: inputs, variables with initial exact and the independent variable.
    InInitializationMode,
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
    let s = Structure::check(&M::INFO, M::variables())?;
    Ok(ModelStructure {
        outputs: s.outputs,
        derivatives: s.derivatives,
        initial_unknowns: s.initial_unknowns,
    })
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
            if let Some(u) = v.unit {
                match UNITS.iter().find(|(n, _)| *n == u) {
                    Some((n, _)) => {
                        units.insert(*n);
                    }
                    None => p.push(format!(
                        "variable {}: unit {u:?} is not in fmu::xml::UNITS (add it there with its SI exponents)",
                        v.name
                    )),
                }
            }
            if let Some(target) = v.derivative_of {
                match index.get(target) {
                    None => p.push(format!(
                        "variable {}: derivative_of names {target:?}, which is not declared",
                        v.name
                    )),
                    Some(&t) if t == i + 1 => {
                        p.push(format!("variable {}: is declared its own derivative", v.name));
                    }
                    Some(&t) => {
                        let state = &variables[t - 1];
                        if !matches!(v.kind, Kind::Real { .. })
                            || !matches!(state.kind, Kind::Real { .. })
                        {
                            p.push(format!(
                                "variable {}: a derivative and its state {target} must both be Real",
                                v.name
                            ));
                        }
                        if v.variability != Variability::Continuous
                            || state.variability != Variability::Continuous
                        {
                            p.push(format!(
                                "variable {}: a derivative and its state {target} must both be continuous",
                                v.name
                            ));
                        }
                        derivative[i] = Some(t);
                    }
                }
            }
        }

        let is_state: Vec<bool> =
            (1..=variables.len()).map(|i| derivative.contains(&Some(i))).collect();
        let is_known = |j: usize, knowns: Knowns| {
            let v = &variables[j - 1];
            matches!(v.causality, Causality::Input | Causality::Independent)
                || match knowns {
                    Knowns::AtCommunicationPoint => is_state[j - 1],
                    Knowns::InInitializationMode => effective_initial(v) == Some(Initial::Exact),
                }
        };
        let resolve = |v: &Variable, deps: Dependencies, knowns: Knowns, p: &mut Vec<String>| {
            let names = match deps {
                Dependencies::All => return None,
                Dependencies::On(names) => names,
            };
            let what = match knowns {
                Knowns::AtCommunicationPoint => "output_dependencies",
                Knowns::InInitializationMode => "initial_dependencies",
            };
            let mut out = Vec::with_capacity(names.len());
            for name in names {
                match index.get(name) {
                    None => p.push(format!(
                        "variable {}: {what} names {name:?}, which is not declared",
                        v.name
                    )),
                    Some(&j) if !is_known(j, knowns) => p.push(format!(
                        "variable {}: {what} names {name}, which is not a known there ({})",
                        v.name,
                        match knowns {
                            Knowns::AtCommunicationPoint =>
                                "only inputs, continuous states and the independent variable are",
                            Knowns::InInitializationMode =>
                                "only inputs, variables with initial exact and the independent variable are",
                        }
                    )),
                    Some(&j) if out.contains(&j) => p.push(format!(
                        "variable {}: {what} names {name} twice",
                        v.name
                    )),
                    Some(&j) => out.push(j),
                }
            }
            out.sort_unstable();
            Some(out)
        };

        let mut outputs = Vec::new();
        let mut derivatives = Vec::new();
        let mut initial = BTreeSet::new();
        for (i, v) in variables.iter().enumerate() {
            let approx_or_calculated =
                matches!(effective_initial(v), Some(Initial::Approx | Initial::Calculated));
            let is_output = v.causality == Causality::Output;
            if is_output && approx_or_calculated || v.causality == Causality::CalculatedParameter {
                initial.insert(i + 1);
            }
            if let Some(t) = derivative[i] {
                // A state and its derivative are initial unknowns when they are computed in
                // Initialization Mode (section 3.1.3 of the standard, as fmpy checks it).
                if approx_or_calculated {
                    initial.insert(i + 1);
                }
                if matches!(
                    effective_initial(&variables[t - 1]),
                    Some(Initial::Approx | Initial::Calculated)
                ) {
                    initial.insert(t);
                }
            }
            let at_points = is_output || derivative[i].is_some();
            if at_points {
                let dependencies =
                    resolve(v, v.output_dependencies, Knowns::AtCommunicationPoint, &mut p);
                let u = Unknown { index: i + 1, dependencies: dependencies.clone() };
                if is_output {
                    outputs.push(u.clone());
                }
                if derivative[i].is_some() {
                    derivatives.push(u);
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
                initial_unknowns.push(Unknown {
                    index: i + 1,
                    dependencies: resolve(
                        v,
                        v.initial_dependencies,
                        Knowns::InInitializationMode,
                        &mut p,
                    ),
                });
            } else if v.initial_dependencies != Dependencies::All {
                p.push(format!(
                    "variable {}: initial_dependencies apply only to initial unknowns (outputs \
                     with initial approx or calculated, calculated parameters, states and \
                     derivatives computed in Initialization Mode)",
                    v.name
                ));
            }
        }

        if p.is_empty() {
            Ok(Self { info, variables, derivative, units, outputs, derivatives, initial_unknowns })
        } else {
            Err(DeclarationError { model: info.model_identifier.to_owned(), problems: p })
        }
    }
}
