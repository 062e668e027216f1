//! The bodies of the FMI 3.0 functions beyond a call of the core.

use super::c::*;
use super::{time_vr, Instance};
use crate::core::instance::get_as;
use crate::core::ptr::{slice, slice_mut};
use crate::core::state::State;
use crate::description::effective_initial;
use crate::model::Model;
use crate::status::{error, Fail, FmiResult, Res};
use crate::var::{Causality, Initial, Kind, Variable};

/// A body the state table never runs (its mask is empty: the refusal names the reason).
pub(super) fn unreachable() -> FmiResult {
    error!("not offered by this FMU")
}

/// The array `ptr[0..n]` of an array function, whose `nValues` must be `n` (every variable
/// is a scalar).
#[inline(always)]
pub(super) unsafe fn values<'a, T>(ptr: *const T, n: usize, n_values: usize) -> FmiResult<&'a [T]> {
    check_n_values(n, n_values)?;
    unsafe { slice(ptr, n, "values[]") }
}

#[inline(always)]
pub(super) unsafe fn values_mut<'a, T>(
    ptr: *mut T, n: usize, n_values: usize,
) -> FmiResult<&'a mut [T]> {
    check_n_values(n, n_values)?;
    unsafe { slice_mut(ptr, n, "values[]") }
}

#[inline(always)]
fn check_n_values(n: usize, n_values: usize) -> FmiResult<()> {
    if n == n_values {
        return Ok(());
    }
    Err(n_values_mismatch(n, n_values))
}

#[cold]
#[inline(never)]
fn n_values_mismatch(n: usize, n_values: usize) -> Fail {
    Fail::Error(format!(
        "expected {n} values (one per value reference: every variable is a scalar) but nValues was {n_values}"
    ))
}

/// The variable of `vr`, `None` for `time`, or an error naming the number.
fn variable<M: Model>(vr: u32) -> FmiResult<Option<&'static Variable>> {
    if vr == time_vr::<M>() {
        return Ok(None);
    }
    match M::variables().get(vr as usize) {
        Some(v) => Ok(Some(v)),
        None => error!("unknown value reference {vr} (expected 0 to {})", time_vr::<M>()),
    }
}

/// FMI 3.0's name of a variable's type.
fn type_name(v: Option<&Variable>) -> &'static str {
    match v.map(|v| v.kind) {
        None | Some(Kind::Real { .. }) => "Float64",
        Some(Kind::Integer { .. }) => "Int32",
        Some(Kind::Boolean { .. }) => "Boolean",
        Some(Kind::Enumeration { .. }) => "Enumeration (Int64)",
    }
}

/// The FMI 3.0 type a get or set function wants: that of one of the layer's kinds of
/// variables, or, by its name, one that no variable of the layer has.
#[derive(Clone, Copy)]
enum Type {
    Float64,
    Int32,
    Boolean,
    /// Enumerations, whose values are Int64 (section 2.4.7.5).
    Int64,
    Undeclared(&'static str),
}

impl Type {
    /// Whether a variable of `kind` (`None`: `time`) is of this type: kinds compared, not
    /// names.
    const fn accepts(self, kind: Option<&Kind>) -> bool {
        matches!(
            (self, kind),
            (Self::Float64, None | Some(Kind::Real { .. }))
                | (Self::Int32, Some(Kind::Integer { .. }))
                | (Self::Boolean, Some(Kind::Boolean { .. }))
                | (Self::Int64, Some(Kind::Enumeration { .. }))
        )
    }

    const fn name(self) -> &'static str {
        match self {
            Self::Float64 => "Float64",
            Self::Int32 => "Int32",
            Self::Boolean => "Boolean",
            Self::Int64 => "Int64",
            Self::Undeclared(name) => name,
        }
    }
}

/// Checks that every variable of `vrs` is of FMI 3.0 type `wanted`.
fn typed<M: Model>(vrs: &[u32], wanted: Type) -> FmiResult<()> {
    for &vr in vrs {
        let v = variable::<M>(vr)?;
        if !wanted.accepts(v.map(|v| &v.kind)) {
            return error!(
                "'{}' (value reference {vr}) is of type {}, expected {}",
                v.map_or("time", |v| v.name),
                type_name(v),
                wanted.name()
            );
        }
    }
    Ok(())
}

/// The get and set functions of the types `wanted` that the models never declare: every value
/// reference is refused, naming its type.
pub(super) fn no_variables<M: Model>(
    vrs: &[u32], n_values: usize, wanted: &'static str,
) -> FmiResult {
    check_n_values(vrs.len(), n_values)?;
    typed::<M>(vrs, Type::Undeclared(wanted))?;
    Ok(Res::Ok)
}

pub(super) use crate::core::instance::set_debug_logging;

/// `fmi3EnterInitializationMode`: the experiment of `fmi2SetupExperiment` (a tolerance that
/// is not finite and positive ignored with a warning), then Initialization Mode.
pub(super) fn enter_initialization_mode<M: Model>(
    inst: &mut Instance<M>, tolerance: Option<f64>, start_time: f64, stop_time: Option<f64>,
) -> FmiResult {
    let res = inst.setup_experiment(tolerance, start_time, stop_time)?;
    inst.enter_initialization_mode()?;
    Ok(res)
}

/// `fmi3GetFloat64`: the Float64 variables, and `time` (the current time).
pub(super) fn get_float64<M: Model>(
    inst: &mut Instance<M>, vrs: &[u32], out: &mut [f64],
) -> FmiResult {
    typed::<M>(vrs, Type::Float64)?;
    let time = time_vr::<M>();
    if !vrs.contains(&time) {
        return inst.get_real(vrs, out);
    }
    for (i, &vr) in vrs.iter().enumerate() {
        if vr == time {
            out[i] = inst.sim.time;
        } else {
            inst.get_real(&vrs[i..=i], &mut out[i..=i])?;
        }
    }
    Ok(Res::Ok)
}

/// The value accessors that check the variables' type before they go to the instance.
macro_rules! typed_access {
    ($($name:ident($fmi_type:ident, $values:ty) = $access:expr;)*) => {$(
        pub(super) fn $name<M: Model>(
            inst: &mut Instance<M>,
            vrs: &[u32],
            values: $values,
        ) -> FmiResult {
            typed::<M>(vrs, Type::$fmi_type)?;
            ($access)(inst, vrs, values)
        }
    )*};
}

/// `fmi3SetFloat64`: Float64 variables, not `time`; in Continuous-Time Mode continuous states
/// too.
pub(super) fn set_float64<M: Model>(
    inst: &mut Instance<M>, vrs: &[u32], values: &[f64],
) -> FmiResult {
    typed::<M>(vrs, Type::Float64)?;
    if vrs.contains(&time_vr::<M>()) {
        return error!("cannot set 'time' (causality independent)");
    }
    if inst.sim.state == State::ContinuousTimeMode {
        return set_with_states(inst, vrs, values);
    }
    inst.set_real(vrs, values)
}

typed_access! {
    get_int32(Int32, &mut [i32]) = Instance::get_integer;
    set_int32(Int32, &[i32]) = Instance::set_integer;
    get_boolean(Boolean, &mut [bool]) = Instance::get_boolean;
    set_boolean(Boolean, &[bool]) = Instance::set_boolean;
    // Enumerations, whose FMI 3.0 values are Int64.
    get_int64(Int64, &mut [i64]) = |inst, vrs, out| get_as(inst, (vrs, out), Instance::get_integer);
    set_int64(Int64, &[i64]) = |inst: &mut Instance<M>, vrs, values| {
        inst.set_integer(vrs, &enumeration_values::<M>(vrs, values)?)
    };
}

/// `fmi3SetFloat64` in Continuous-Time Mode, where continuous states may be set too (FMI
/// 3.0.2 section 3.2.1), all or none: the states must be finite, the others settable.
fn set_with_states<M: Model>(inst: &mut Instance<M>, vrs: &[u32], values: &[f64]) -> FmiResult {
    let is_state = |vr: &u32| inst.continuous.iter().any(|&(state, _)| state == *vr);
    let (states, others): (Vec<_>, Vec<_>) =
        vrs.iter().zip(values).partition(|(vr, _)| is_state(vr));
    for &(&vr, &x) in &states {
        if !x.is_finite() {
            let name = M::variables()[vr as usize].name;
            return error!("cannot set '{name}': expected a finite state but was {x}");
        }
    }
    let (vrs, values): (Vec<u32>, Vec<f64>) = others.into_iter().unzip();
    let res = inst.set_real(&vrs, &values)?;
    for (&vr, &x) in states {
        inst.sim.values.set_real(vr, x);
    }
    inst.sim.dirty = true;
    Ok(res)
}

/// Enumeration values as `i32`, all or none: one outside `i32` is no item of any type.
fn enumeration_values<M: Model>(vrs: &[u32], values: &[i64]) -> FmiResult<Vec<i32>> {
    let mut ints = Vec::with_capacity(values.len());
    for (&vr, &x) in vrs.iter().zip(values) {
        match i32::try_from(x) {
            Ok(x) => ints.push(x),
            Err(_) => {
                let name = variable::<M>(vr)?.map_or("time", |v| v.name);
                return error!("cannot set '{name}': {x} is no item of its enumeration");
            }
        }
    }
    Ok(ints)
}

/// Refuses partial derivatives of anything but Float64 variables, `time` included.
fn partials<M: Model>(unknowns: &[u32], knowns: &[u32]) -> FmiResult {
    typed::<M>(unknowns, Type::Float64)?;
    typed::<M>(knowns, Type::Float64)?;
    if unknowns.iter().chain(knowns).any(|&vr| vr == time_vr::<M>()) {
        return error!("no partial derivatives of or with respect to 'time'");
    }
    Ok(Res::Ok)
}

/// `fmi3GetDirectionalDerivative` (`sensitivity = J seed`, as `fmi2GetDirectionalDerivative`)
/// and, `adjoint`, `fmi3GetAdjointDerivative` (`sensitivity_j = sum_i seed_i d unknown_i / d
/// known_j`, from the same partial derivatives).
pub(super) fn partial_derivatives<M: Model>(
    inst: &mut Instance<M>, (unknowns, knowns): (&[u32], &[u32]),
    (seed, sensitivity): (&[f64], &mut [f64]), adjoint: bool,
) -> FmiResult {
    partials::<M>(unknowns, knowns)?;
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
fn dependencies_of<M: Model>(inst: &Instance<M>, vr: u32) -> FmiResult<Vec<u32>> {
    variable::<M>(vr)?;
    match unknowns(inst)?.into_iter().find(|(u, _)| *u == vr) {
        Some((_, Some(d))) => Ok(d),
        Some((_, None)) => Ok(knowns::<M>(before_exit_initialization(inst))),
        None => {
            let name = variable::<M>(vr)?.map_or("time", |v| v.name);
            error!("'{name}' (value reference {vr}) is no unknown of the model structure in this state")
        }
    }
}

pub(super) fn number_of_dependencies<M: Model>(
    inst: &mut Instance<M>, vr: u32, n: &mut usize,
) -> FmiResult {
    *n = dependencies_of(inst, vr)?.len();
    Ok(Res::Ok)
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

/// `fmi3DoStep`'s out-arguments.
pub(super) type StepOut<'a> = (&'a mut bool, &'a mut bool, &'a mut bool, &'a mut f64);

/// `fmi3DoStep`: the shared step, then its out-arguments ([`step_out`]).
pub(super) fn do_step<M: Model>(
    inst: &mut Instance<M>, tc: f64, h: f64, out: StepOut<'_>,
) -> FmiResult {
    let outcome = inst.do_step(tc, h);
    let discarded = matches!(outcome, Err(Fail::Discard(_)));
    step_out(out, discarded, inst.sim.last_successful_time);
    outcome
}

/// The out-arguments of a step that returned (completed, failed or `discarded`): never an
/// event or an early return. A discard leaves the instance in Step
/// Mode after a discarded step, with `terminateSimulation` true: a model discards only when it
/// cannot go on from `lastSuccessfulTime`.
#[inline]
pub(super) fn step_out(
    (event_handling_needed, terminate_simulation, early_return, last_successful_time): StepOut<'_>,
    discarded: bool, last: f64,
) {
    *event_handling_needed = false;
    *early_return = false;
    *terminate_simulation = discarded;
    *last_successful_time = last;
}
