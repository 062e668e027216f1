//! The FMI 3.0 functions the core does not have: the variable dependencies.

use super::c::*;
use super::{time_vr, Fmi3, Instance};
use crate::core::guard::guard;
use crate::core::ptr::{out, slice_mut};
use crate::core::state::State;
use crate::core::state::ANYWHERE;
use crate::core::values::variable;
use crate::description::effective_initial;
use crate::model::Model;
use crate::status::{error, Fail, FmiResult, Res};
use crate::var::{Causality, Initial, Variable};

/// Whether `inst` is before `fmi3ExitInitializationMode`, where the dependencies are the
/// initial ones (FMI 3.0.2 section 2.2.10).
fn before_exit_initialization<M: Model>(inst: &Instance<M>) -> bool {
    matches!(inst.sim.state, State::Instantiated | State::InitializationMode)
}

/// The knowns (FMI 3.0.2 section 2.4.8, `dependencies`), in value-reference order: inputs,
/// continuous states, parameters and the independent variable after initialization; inputs,
/// variables with initial exact and the independent variable before. An unknown without a
/// dependency list depends on all of them.
fn knowns<M: Model>(initial: bool) -> Vec<u32> {
    let states: Vec<u32> = crate::core::continuous_states::<M>().into_iter().map(|p| p.0).collect();
    let vr = |i: usize| u32::try_from(i).unwrap_or(u32::MAX);
    let known = |(i, v): &(usize, &Variable)| {
        v.causality == Causality::Input
            || if initial {
                effective_initial(v) == Some(Initial::Exact)
            } else {
                v.causality == Causality::Parameter || states.contains(&vr(*i))
            }
    };
    let variables = M::variables().iter().enumerate();
    let mut list: Vec<u32> = variables.filter(known).map(|(i, _)| vr(i)).collect();
    list.push(time_vr::<M>());
    list
}

/// The unknowns of the model description for the current state, with their dependencies
/// (value references), `None` where an unknown depends on every known.
fn unknowns<M: Model>(inst: &Instance<M>) -> FmiResult<Vec<(u32, Option<Vec<u32>>)>> {
    let s = crate::description::model_structure::<M>().map_err(|e| Fail::Error(e.to_string()))?;
    let initial = before_exit_initialization(inst);
    let lists = if initial { vec![s.initial_unknowns] } else { vec![s.outputs, s.derivatives] };
    let to_vr = |index: usize| u32::try_from(index - 1).unwrap_or(u32::MAX);
    Ok(lists
        .into_iter()
        .flatten()
        .map(|u| (to_vr(u.index), u.dependencies.map(|d| d.into_iter().map(to_vr).collect())))
        .collect())
}

/// The dependencies of `vr` in the current state: those its `ModelStructure` entry lists, or
/// every known where it lists none (section 2.4.8: "If dependencies is not present, it must be
/// assumed that the unknown depends on all knowns").
fn dependencies_of<M: Model>(inst: &Instance<M>, vr: u32) -> FmiResult<Vec<u32>> {
    variable::<M, Fmi3>(vr)?;
    match unknowns(inst)?.into_iter().find(|(u, _)| *u == vr) {
        Some((_, Some(d))) => Ok(d),
        Some((_, None)) => Ok(knowns::<M>(before_exit_initialization(inst))),
        None => {
            let name = variable::<M, Fmi3>(vr)?.map_or("time", |v| v.name);
            error!("'{name}' (value reference {vr}) is no unknown of the model structure in this state")
        }
    }
}

/// `fmi3GetNumberOfVariableDependencies` of `vr` into `*n`.
pub(super) unsafe fn number_of_dependencies<M: Model>(
    c: fmi3Instance, vr: fmi3ValueReference, n: *mut usize,
) -> fmi3Status {
    let body = |inst: &mut Instance<M>| {
        *unsafe { out(n, "nDependencies") }? = dependencies_of(inst, vr)?.len();
        Ok(Res::Ok)
    };
    unsafe { guard(c, &const { ANYWHERE.named("fmi3GetNumberOfVariableDependencies") }, body) }
}

/// `fmi3GetVariableDependencies`: `nDependencies` must be what
/// `fmi3GetNumberOfVariableDependencies` answered; every element index is 0 (scalars) and
/// every kind `fmi3Dependent` (the model description gives no `dependenciesKind`).
pub(super) unsafe fn dependencies<M: Model>(
    c: fmi3Instance, dependent: fmi3ValueReference, elements: *mut usize,
    independents: *mut fmi3ValueReference, independent_elements: *mut usize,
    kinds: *mut fmi3DependencyKind, n: usize,
) -> fmi3Status {
    let body = |inst: &mut Instance<M>| {
        let elements = unsafe { slice_mut(elements, n, "elementIndicesOfDependent[]") }?;
        let independents = unsafe { slice_mut(independents, n, "independents[]") }?;
        let independent_elements =
            unsafe { slice_mut(independent_elements, n, "elementIndicesOfIndependents[]") }?;
        let kinds = unsafe { slice_mut(kinds, n, "dependencyKinds[]") }?;
        let d = dependencies_of(inst, dependent)?;
        if d.len() != n {
            return error!(
                "expected nDependencies = {} (fmi3GetNumberOfVariableDependencies) but was {n}",
                d.len()
            );
        }
        for (i, vr) in d.into_iter().enumerate() {
            (elements[i], independents[i], independent_elements[i]) = (0, vr, 0);
            kinds[i] = fmi3DependencyKind_fmi3Dependent;
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, &const { ANYWHERE.named("fmi3GetVariableDependencies") }, body) }
}
