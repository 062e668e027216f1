//! Getting and setting values (FMI 2.0.5 section 2.1.7, FMI 3.0.2 section 2.3.3), one body per
//! rule for both versions: the C functions' arrays, the type of each value reference (in the
//! version's words), the state in which it may be set, the checks of each value, all or none.
//! `GetReal`/`GetFloat64` and `SetReal`/`SetFloat64` run their cheap accept test first.

use super::api::{kind_name, Api, Type};
use super::guard::{guard, guard_or};
use super::instance::{error_only, Instance};
use super::ptr::{max_len, slice, slice_mut};
use super::state::{settable_in, Call, State};
use crate::description::{causality_name, variability_name};
use crate::model::{InputDerivatives, Model};
use crate::status::{error, FmiResult, Res, Status};
use crate::var::{Causality, Kind, Variability, Variable};
use std::ffi::c_void;
use std::fmt::Display;

/// A C value type of a Get or Set function: how it is read from and stored in [`Values`].
pub(crate) trait Value: Copy + Display {
    fn from_real(x: f64) -> Self;
    fn from_integer(x: i32) -> Self;
    fn real(self) -> f64;
    fn integer(self) -> i64;
}

macro_rules! values {
    ($($t:ty: $from_real:expr, $from_integer:expr, $real:expr, $integer:expr;)*) => {$(
        impl Value for $t {
            fn from_real(x: f64) -> Self { $from_real(x) }
            fn from_integer(x: i32) -> Self { $from_integer(x) }
            fn real(self) -> f64 { $real(self) }
            fn integer(self) -> i64 { $integer(self) }
        }
    )*};
}

// Each type is read and stored as what its functions handle (the rest never happens).
values! {
    f64: |x| x, f64::from, |x| x, |x: f64| x as i64;
    i32: |_| 0, |x| x, f64::from, i64::from;
    i64: |_| 0, i64::from, |x| x as f64, |x| x;
    bool: |_| false, |x| x != 0, |x| f64::from(u8::from(x)), i64::from;
}

/// The variable of `vr`, `None` for FMI 3.0's `time` (the value reference after the model's
/// variables), or an error naming the number.
pub(crate) fn variable<M: Model, V: Api>(vr: u32) -> FmiResult<Option<&'static Variable>> {
    let variables = M::variables();
    if V::TIME && vr as usize == variables.len() {
        return Ok(None);
    }
    match variables.get(vr as usize) {
        Some(v) => Ok(Some(v)),
        None => error!(
            "unknown value reference {vr} (expected 0 to {})",
            variables.len() - usize::from(!V::TIME && !variables.is_empty())
        ),
    }
}

/// The variable of `vr`, checked to be of type `ty` (`None`: `time`).
pub(crate) fn typed<M: Model, V: Api>(vr: u32, ty: Type) -> FmiResult<Option<&'static Variable>> {
    let v = variable::<M, V>(vr)?;
    if ty.accepts(v.map(|v| &v.kind)) {
        return Ok(v);
    }
    error!(
        "'{}' (value reference {vr}) is of type {}, expected {}",
        v.map_or("time", |v| v.name),
        kind_name::<V>(v.map(|v| &v.kind)),
        ty.name::<V>()
    )
}

/// Variable `vr`, a Real of `causality`, which `what` names ("an input").
pub(crate) fn real_of_causality<M: Model, V: Api>(
    vr: u32, causality: Causality, what: &str,
) -> FmiResult<&'static Variable> {
    match typed::<M, V>(vr, Type::Real)? {
        Some(v) if v.causality == causality => Ok(v),
        v => error!(
            "'{}' is not {what} (causality {})",
            v.map_or("time", |v| v.name),
            v.map_or("independent", |v| causality_name(v.causality))
        ),
    }
}

/// Refuses partial derivatives of anything but Real variables, FMI 3.0's `time` included.
pub(crate) fn check_partials<M: Model, V: Api>(unknowns: &[u32], knowns: &[u32]) -> FmiResult<()> {
    for &vr in unknowns.iter().chain(knowns) {
        if typed::<M, V>(vr, Type::Real)?.is_none() {
            return error!("no partial derivatives of or with respect to 'time'");
        }
    }
    Ok(())
}

/// The value references `vr[0..nvr]` of a Get or Set function, `nValues` of them (FMI 3.0),
/// each of type `ty`.
unsafe fn value_references<'a, M: Model, V: Api>(
    vr: *const u32, nvr: usize, n_values: usize, ty: Type,
) -> FmiResult<&'a [u32]> {
    let vrs = unsafe { slice(vr, nvr, V::WORDS.value_references) }?;
    check_n_values(nvr, n_values)?;
    vrs.iter().try_for_each(|&vr| typed::<M, V>(vr, ty).map(|_| ()))?;
    Ok(vrs)
}

/// FMI 3.0's `nValues` must be `n` (every variable is a scalar; FMI 2.0 passes `n`).
fn check_n_values(n: usize, n_values: usize) -> FmiResult<()> {
    if n != n_values {
        return error!(
            "expected {n} values (one per value reference: every variable is a scalar) but nValues was {n_values}"
        );
    }
    Ok(())
}

/// A Get function: `values[0..nvr]` (`nValues` long in FMI 3.0) of the value references
/// `vr[0..nvr]` of type `ty`.
pub(crate) unsafe fn get<M: Model, V: Api, T: Value>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, values: *mut T,
    n_values: usize, ty: Type,
) -> Status {
    unsafe { guard::<M, V>(c, call, move |inst| inst.get(vr, nvr, values, n_values, ty)) }
}

/// A Set function, as [`get`]: all or none.
pub(crate) unsafe fn set<M: Model, V: Api, T: Value>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, values: *const T,
    n_values: usize, ty: Type,
) -> Status {
    unsafe { guard::<M, V>(c, call, move |inst| inst.set(vr, nvr, values, n_values, ty)) }
}

/// A Get or Set function of a type no variable has (named by the function's name after
/// `fmi2Get`, `fmi3Set`, ...): every value reference is refused, the values never touched.
pub(crate) unsafe fn none<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, n_values: usize,
) -> Status {
    unsafe {
        guard::<M, V>(c, call, move |_| {
            value_references::<M, V>(vr, nvr, n_values, Type::Other(&call.name[7..]))?;
            Ok(Res::Ok)
        })
    }
}

/// `GetReal`, `GetFloat64`: the cheap accept test first, the full checks for the rest.
#[inline(always)]
pub(crate) unsafe fn get_reals<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, values: *mut f64,
    n_values: usize,
) -> Status {
    let accept = move |inst: &mut Instance<M, V>| {
        n_values == nvr && unsafe { inst.get_reals_at_once(vr, nvr, values) }
    };
    let body =
        move |inst: &mut Instance<M, V>| unsafe { inst.get(vr, nvr, values, n_values, Type::Real) };
    unsafe { guard_or(c, call, accept, body) }
}

/// `SetReal`, `SetFloat64`: a non-finite or out-of-range value, or a variable that may not be
/// set in this state, refuses the whole call and stores nothing. The cheap accept test first,
/// the full checks for the rest.
#[inline(always)]
pub(crate) unsafe fn set_reals<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, values: *const f64,
    n_values: usize,
) -> Status {
    let accept = move |inst: &mut Instance<M, V>| {
        n_values == nvr && unsafe { inst.set_reals_at_once(vr, nvr, values) }
    };
    let body =
        move |inst: &mut Instance<M, V>| unsafe { inst.set(vr, nvr, values, n_values, Type::Real) };
    unsafe { guard_or(c, call, accept, body) }
}

/// `GetRealOutputDerivatives`, `GetOutputDerivatives` (FMI 2.0.5 section 4.2.1): outputs only,
/// orders 1 to `maxOutputDerivativeOrder`.
pub(crate) unsafe fn get_output_derivatives<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, orders: *const i32,
    values: *mut f64, n_values: usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let vrs = unsafe { slice(vr, nvr, V::WORDS.value_references) }?;
        let orders = unsafe { slice(orders, nvr, V::WORDS.orders) }?;
        check_n_values(nvr, n_values)?;
        let out = unsafe { slice_mut(values, nvr, V::WORDS.values) }?;
        let max = M::INFO.capabilities.max_output_derivative_order;
        if max == 0 {
            return error!("not supported by this model (maxOutputDerivativeOrder is 0)");
        }
        for ((&vr, &order), o) in vrs.iter().zip(orders).zip(out) {
            let v = real_of_causality::<M, V>(vr, Causality::Output, "an output")?;
            if order < 1 || order.unsigned_abs() > max {
                let name = v.name;
                return error!(
                    "derivative of '{name}': expected an order in 1..={max} but was {order}"
                );
            }
            let (model, values) = (&inst.sim.model, &inst.sim.values);
            *o = model.output_derivative(values, vr, order.unsigned_abs()).map_err(error_only)?;
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `fmi2SetRealInputDerivatives` (FMI 2.0.5 section 4.2.1): Real inputs only, orders
/// 1 to [`InputDerivatives::MAX_ORDER`], only if the model can interpolate inputs.
pub(crate) unsafe fn set_input_derivatives<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, vr: *const u32, nvr: usize, orders: *const i32,
    values: *const f64,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let vrs = unsafe { slice(vr, nvr, V::WORDS.value_references) }?;
        let orders = unsafe { slice(orders, nvr, V::WORDS.orders) }?;
        let values = unsafe { slice(values, nvr, V::WORDS.values) }?;
        if !M::INFO.capabilities.can_interpolate_inputs {
            return error!("not supported by this model (canInterpolateInputs is false)");
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let v = real_of_causality::<M, V>(vr, Causality::Input, "an input")?;
            if !(1..=InputDerivatives::MAX_ORDER as i32).contains(&order) {
                return error!(
                    "derivative of '{}': expected an order in 1..={} but was {order}",
                    v.name,
                    InputDerivatives::MAX_ORDER
                );
            }
            if !x.is_finite() {
                return error!("derivative of '{}': expected a finite value but was {x}", v.name);
            }
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            // `order` was checked to be in 1..=MAX_ORDER above.
            inst.sim.input_derivatives.set(vr, order.unsigned_abs(), x);
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `GetDirectionalDerivative` (`sensitivity = J seed`, of `nKnowns` seeds and `nUnknowns`
/// sensitivities) and, `adjoint`, FMI 3.0's `GetAdjointDerivative` (`sensitivity_j = sum_i
/// seed_i d unknown_i / d known_j`, of `nUnknowns` seeds and `nKnowns` sensitivities), from
/// the model's partial derivatives. FMI 2.0 passes the lengths it implies as `nSeed` and
/// `nSensitivity`, and checks the capability before the value references.
pub(crate) unsafe fn partial_derivatives<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, adjoint: bool, unknowns: *const u32, n_unknowns: usize,
    knowns: *const u32, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let [u, k, s, r] = V::WORDS.partials;
        let unknowns = unsafe { slice(unknowns, n_unknowns, u) }?;
        let knowns = unsafe { slice(knowns, n_knowns, k) }?;
        let (n_in, n_out) = if adjoint { (n_unknowns, n_knowns) } else { (n_knowns, n_unknowns) };
        check_n_values(n_in, n_seed)?;
        let seed = unsafe { slice(seed, n_in, s) }?;
        check_n_values(n_out, n_sensitivity)?;
        let sensitivity = unsafe { slice_mut(sensitivity, n_out, r) }?;
        if V::TIME {
            check_partials::<M, V>(unknowns, knowns)?;
        }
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
    };
    unsafe { guard(c, call, body) }
}

impl<M: Model, V: Api> Instance<M, V> {
    /// Every type checked first, then (in Initialization Mode, Event Mode and Continuous-Time
    /// Mode, after a change) the model's values brought up to date, then the values read.
    unsafe fn get<T: Value>(
        &mut self, vr: *const u32, nvr: usize, values: *mut T, n_values: usize, ty: Type,
    ) -> FmiResult {
        let vrs = unsafe { value_references::<M, V>(vr, nvr, n_values, ty) }?;
        let out = unsafe { slice_mut(values, nvr, V::WORDS.values) }?;
        let time = M::variables().len();
        if vrs.iter().any(|&vr| vr as usize != time) {
            self.refresh()?;
        }
        let (values, t) = (&self.sim.values, self.sim.time);
        for (&vr, o) in vrs.iter().zip(out) {
            *o = match M::variables().get(vr as usize).map(|v| &v.kind) {
                None => T::from_real(t),
                Some(Kind::Real { .. }) => T::from_real(values.real(vr)),
                Some(_) => T::from_integer(values.integer(vr)),
            };
        }
        Ok(Res::Ok)
    }

    /// Every value checked before any is stored. FMI 3.0 sets continuous states in
    /// Continuous-Time Mode too (FMI 3.0.2 section 3.2.1): they must be finite.
    unsafe fn set<T: Value>(
        &mut self, vr: *const u32, nvr: usize, values: *const T, n_values: usize, ty: Type,
    ) -> FmiResult {
        let vrs = unsafe { value_references::<M, V>(vr, nvr, n_values, ty) }?;
        let values = unsafe { slice(values, nvr, V::WORDS.values) }?;
        // FMI 3.0's Int64 enumeration values outside `i32` are no item of any type.
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = variable::<M, V>(vr)? else { continue };
            let integer = matches!(v.kind, Kind::Integer { .. } | Kind::Enumeration { .. });
            if integer && i32::try_from(x.integer()).is_err() {
                return error!("cannot set '{}': {x} is no item of its enumeration", v.name);
            }
        }
        let states = V::TIME && self.sim.state == State::ContinuousTimeMode;
        let mut state_set = false;
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = variable::<M, V>(vr)? else {
                return error!("cannot set 'time' (causality independent)");
            };
            if states && self.continuous.iter().any(|&(state, _)| state == vr) {
                if !x.real().is_finite() {
                    return error!("cannot set '{}': expected a finite state but was {x}", v.name);
                }
                state_set = true;
                continue;
            }
            self.settable(v)?;
            check_value::<M>(v, x)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = &mut self.sim.values;
            match M::variables()[vr as usize].kind {
                Kind::Real { .. } => v.set_real(vr, x.real()),
                Kind::Boolean { .. } => v.set_boolean(vr, x.integer() != 0),
                // Checked to be an `i32` above.
                _ => v.set_integer(vr, x.integer() as i32),
            }
        }
        self.after_set(vrs);
        self.sim.dirty |= state_set;
        Ok(Res::Ok)
    }

    // ---- derivatives ----------------------------------------------------------------------

    /// `fmi2GetDirectionalDerivative` (FMI 2.0.5 section 2.1.9):
    /// `dvUnknown_i = sum_j (d unknown_i / d known_j) dvKnown_j`.
    pub(crate) fn get_directional_derivative(
        &mut self, unknowns: &[u32], knowns: &[u32], dv_known: &[f64], dv_unknown: &mut [f64],
    ) -> FmiResult {
        if !M::INFO.capabilities.provides_directional_derivative {
            return error!("not supported by this model (providesDirectionalDerivative is false)");
        }
        check_partials::<M, V>(unknowns, knowns)?;
        if !unknowns.is_empty() {
            self.refresh()?;
        }
        for (&u, out) in unknowns.iter().zip(dv_unknown) {
            let mut sum = 0.0;
            for (&k, &dk) in knowns.iter().zip(dv_known) {
                let partial = self
                    .sim
                    .model
                    .partial_derivative(&self.sim.values, u, k)
                    .map_err(error_only)?;
                sum += partial * dk;
            }
            *out = sum;
        }
        Ok(Res::Ok)
    }

    /// `v` if a Set function may set it in the current state.
    fn settable(&self, v: &'static Variable) -> FmiResult<()> {
        let state = self.sim.state;
        match settable_in(v) {
            Err(why) => error!("cannot set '{}' ({why})", v.name),
            Ok(mask) if mask & state.bit() == 0 => error!(
                "cannot set '{}' in state {} (causality {}, variability {}: settable in {})",
                v.name,
                V::state_name(state),
                causality_name(v.causality),
                variability_name(v.variability),
                V::state_names(mask)
            ),
            Ok(_) => Ok(()),
        }
    }

    /// Bookkeeping after a successful set of `vrs`.
    fn after_set(&mut self, vrs: &[u32]) {
        let sim = &mut self.sim;
        match sim.state {
            State::Instantiated | State::InitializationMode => sim.dirty = true,
            State::ReadyToStep | State::EventMode | State::ContinuousTimeMode => {
                // Model Exchange evaluates at the next read (co-simulation at the next step).
                sim.dirty |= sim.state != State::ReadyToStep;
                let tunable = vrs.iter().any(|&vr| {
                    M::variables().get(vr as usize).is_some_and(|v| {
                        v.causality == Causality::Parameter && v.variability == Variability::Tunable
                    })
                });
                sim.needs_validate |= tunable;
            }
            _ => {}
        }
    }

    /// The cheap accept test of `fmi2GetReal` and `fmi3GetFloat64` (`ptr` arrays of `n`
    /// elements, as the host passed them): true if there is nothing to compute first, both
    /// arrays can be taken as they are and every value reference is a declared Real, with the
    /// values in `out`; false (and `out` partly written) for the full checks and their
    /// messages. Cannot panic: it runs outside `catch_unwind`.
    ///
    /// # Safety
    /// The pointer rules of the C functions: `vrs` and `out` have `n` elements, `out` writable
    /// and not aliasing `vrs`.
    #[inline(always)]
    pub(crate) unsafe fn get_reals_at_once(
        &self, vrs: *const u32, n: usize, out: *mut f64,
    ) -> bool {
        if self.sim.dirty || vrs.is_null() || out.is_null() || n > max_len::<u32, f64>() {
            return false;
        }
        // SAFETY: non-null, of a possible length; the caller's promise.
        let (vrs, out) =
            unsafe { (std::slice::from_raw_parts(vrs, n), std::slice::from_raw_parts_mut(out, n)) };
        let variables = M::variables();
        // As long as the declaration (always, but the compiler does not know), so that one
        // test per value covers both.
        let Some(reals) = self.sim.values.reals().get(..variables.len()) else {
            return false;
        };
        for (&vr, o) in vrs.iter().zip(out) {
            match (variables.get(vr as usize), reals.get(vr as usize)) {
                (Some(Variable { kind: Kind::Real { .. }, .. }), Some(&x)) => *o = x,
                _ => return false,
            }
        }
        true
    }

    /// The cheap accept test of `fmi2SetReal` and `fmi3SetFloat64` (arrays as in
    /// [`get_reals_at_once`](Self::get_reals_at_once)): true if the instance is in
    /// stepComplete and every value is for a Real input and within its range (one range test
    /// per value, [`real_input_bounds`]), with the values stored; false, with nothing stored,
    /// for the full checks and their messages. In stepComplete inputs are settable and their
    /// bookkeeping has nothing to do (inputs are never tunable parameters). Cannot panic.
    ///
    /// # Safety
    /// `vrs` and `values` have `n` elements.
    #[inline(always)]
    pub(crate) unsafe fn set_reals_at_once(
        &mut self, vrs: *const u32, n: usize, values: *const f64,
    ) -> bool {
        if self.sim.state != State::ReadyToStep
            || vrs.is_null()
            || values.is_null()
            || n > max_len::<u32, f64>()
        {
            return false;
        }
        // SAFETY: non-null, of a possible length; the caller's promise.
        let (vrs, values) =
            unsafe { (std::slice::from_raw_parts(vrs, n), std::slice::from_raw_parts(values, n)) };
        let len = M::variables().len();
        // All three as long as the declaration (always, but the compiler does not know), so
        // that one test per value proves every index in bounds.
        let (Some((lo, hi)), Some(reals)) = (
            self.real_input_bounds.get(..2 * len).map(|b| b.split_at(len)),
            self.sim.values.reals_mut().get_mut(..len),
        ) else {
            return false;
        };
        for (&vr, &x) in vrs.iter().zip(values) {
            let vr = vr as usize;
            if !(vr < len && x >= lo[vr] && x <= hi[vr]) {
                return false;
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            // SAFETY: `vr < len = reals.len()`, tested in the loop above.
            unsafe { *reals.get_unchecked_mut(vr as usize) = x };
        }
        true
    }
}

/// Whether `x` may be stored in `v`: a finite real, an integer in range, an enumeration's item.
fn check_value<M: Model>(v: &Variable, x: impl Value) -> FmiResult<()> {
    let number = match v.kind {
        Kind::Boolean { .. } => return Ok(()),
        Kind::Real { .. } if !x.real().is_finite() => {
            return error!("cannot set '{}': expected a finite value but was {x}", v.name);
        }
        Kind::Real { .. } => x.real(),
        Kind::Integer { .. } => x.integer() as f64,
        Kind::Enumeration { type_name, .. } => {
            // An `i32`: checked before.
            let x = x.integer() as i32;
            let Some(t) = M::INFO.types.iter().find(|t| t.name == type_name) else {
                return error!("'{}' has the undeclared enumeration type '{type_name}'", v.name);
            };
            if !t.items.iter().any(|(_, value, _)| *value == x) {
                let items: Vec<String> =
                    t.items.iter().map(|(name, value, _)| format!("{value} ({name})")).collect();
                let items = items.join(", ");
                return error!("cannot set '{}': expected one of {items} but was {x}", v.name);
            }
            f64::from(x)
        }
    };
    if v.min.is_some_and(|lo| number < lo) || v.max.is_some_and(|hi| number > hi) {
        let lo = v.min.map_or("-inf".to_string(), |x| x.to_string());
        let hi = v.max.map_or("inf".to_string(), |x| x.to_string());
        return error!(
            "cannot set '{}': expected a value in [{lo}, {hi}] but was {number}",
            v.name
        );
    }
    Ok(())
}
