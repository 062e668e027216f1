//! The bodies of the FMI 3.0 functions beyond a call of the core.

use super::c::*;
use super::{time_vr, Fmi3, Instance};
use crate::core::state::State;
use crate::core::values::{check_partials, variable};
use crate::description::effective_initial;
use crate::model::Model;
use crate::status::{error, FmiResult, Res};
use crate::var::{Causality, Initial, Variable};

/// A body the state table never runs (its mask is empty: the refusal names the reason).
pub(super) fn unreachable() -> FmiResult {
    error!("not offered by this FMU")
}

/// `fmi3GetDirectionalDerivative` (`sensitivity = J seed`, as `fmi2GetDirectionalDerivative`)
/// and, `adjoint`, `fmi3GetAdjointDerivative` (`sensitivity_j = sum_i seed_i d unknown_i / d
/// known_j`, from the same partial derivatives).
pub(super) fn partial_derivatives<M: Model>(
    inst: &mut Instance<M>, (unknowns, knowns): (&[u32], &[u32]),
    (seed, sensitivity): (&[f64], &mut [f64]), adjoint: bool,
) -> FmiResult {
    check_partials::<M, Fmi3>(unknowns, knowns)?;
    if !adjoint {
        return inst.get_directional_derivative(unknowns, knowns, seed, sensitivity);
    }
    let mut sums = vec![0.0; knowns.len()];
    for (&u, &s) in unknowns.iter().zip(seed) {
        // Row `u` of the Jacobian: its directional derivatives along each known.
        for (j, &k) in knowns.iter().enumerate() {
            let mut partial = [0.0];
            inst.get_directional_derivative(&[u], &[k], &[1.0], &mut partial)?;
            sums[j] += s * partial[0];
        }
    }
    if knowns.is_empty() || unknowns.is_empty() {
        // Nothing to compute, but the capability is still checked.
        inst.get_directional_derivative(&[], &[], &[], &mut [])?;
    }
    sensitivity.copy_from_slice(&sums);
    Ok(Res::Ok)
}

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
    let s = match crate::description::model_structure::<M>() {
        Ok(s) => s,
        Err(e) => return error!("{e}"),
    };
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
pub(super) fn dependencies_of<M: Model>(inst: &Instance<M>, vr: u32) -> FmiResult<Vec<u32>> {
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

/// `fmi3GetVariableDependencies`: `nDependencies` must be what
/// `fmi3GetNumberOfVariableDependencies` answered; every element index is 0 (scalars) and
/// every kind `fmi3Dependent` (the model description gives no `dependenciesKind`).
pub(super) fn dependencies<M: Model>(
    inst: &mut Instance<M>, dependent: u32,
    (element_of_dependent, independents, element_of_independents, kinds): (
        &mut [usize],
        &mut [u32],
        &mut [usize],
        &mut [fmi3DependencyKind],
    ),
) -> FmiResult {
    let d = dependencies_of(inst, dependent)?;
    if d.len() != independents.len() {
        return error!(
            "expected nDependencies = {} (fmi3GetNumberOfVariableDependencies) but was {}",
            d.len(),
            independents.len()
        );
    }
    for (i, vr) in d.into_iter().enumerate() {
        element_of_dependent[i] = 0;
        independents[i] = vr;
        element_of_independents[i] = 0;
        kinds[i] = fmi3DependencyKind_fmi3Dependent;
    }
    Ok(Res::Ok)
}
