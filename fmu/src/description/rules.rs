//! The rules of FMI 2.0.5 section 2.2.7 (causality, variability and initial) and the
//! standard's names of a declaration's enumerations, in one place: the model description, its
//! checks, the instance's messages and the documentation all use these.

use super::writer::real;
use crate::var::{Causality, Initial, Kind, Variability, Variable};

/// Whether FMI 2.0.5 section 2.2.7 allows `causality` with `variability`: the combinations
/// that take an `initial`, and inputs and the independent variable, which take none.
#[must_use]
pub const fn combination_allowed(causality: Causality, variability: Variability) -> bool {
    use Causality as C;
    use Variability as V;
    !allowed_initials(causality, variability).is_empty()
        || matches!(
            (causality, variability),
            (C::Input, V::Discrete | V::Continuous) | (C::Independent, V::Continuous)
        )
}

/// The `initial` values section 2.2.7 allows for a valid combination (the default first).
#[must_use]
pub const fn allowed_initials(
    causality: Causality, variability: Variability,
) -> &'static [Initial] {
    use Causality as C;
    use Initial as I;
    use Variability as V;
    match (causality, variability) {
        (C::Output | C::Local, V::Constant) | (C::Parameter, V::Fixed | V::Tunable) => &[I::Exact],
        (C::CalculatedParameter | C::Local, V::Fixed | V::Tunable) => &[I::Calculated, I::Approx],
        (C::Output | C::Local, V::Discrete | V::Continuous) => {
            &[I::Calculated, I::Exact, I::Approx]
        }
        _ => &[],
    }
}

/// The `initial` that holds for `v`: the declared one, else the standard's default (FMI 2.0.5
/// section 2.2.7, table 1: the first of `allowed_initials`), or `None` where `initial` is not
/// allowed (inputs, the independent variable) or the combination itself is not.
#[must_use]
pub fn effective_initial(v: &Variable) -> Option<Initial> {
    v.initial.or(allowed_initials(v.causality, v.variability).first().copied())
}

/// The FMI name of a causality (the names in the order of the enumeration's variants).
#[must_use]
pub const fn causality_name(c: Causality) -> &'static str {
    ["parameter", "calculatedParameter", "input", "output", "local", "independent"][c as usize]
}

/// The FMI name of a variability.
#[must_use]
pub const fn variability_name(v: Variability) -> &'static str {
    ["constant", "fixed", "tunable", "discrete", "continuous"][v as usize]
}

/// The FMI name of an initial.
#[must_use]
pub const fn initial_name(i: Initial) -> &'static str {
    ["exact", "approx", "calculated"][i as usize]
}

/// The element name of a variable's type.
#[must_use]
pub const fn type_name(k: &Kind) -> &'static str {
    match k {
        Kind::Real { .. } => "Real",
        Kind::Integer { .. } => "Integer",
        Kind::Boolean { .. } => "Boolean",
        Kind::Enumeration { .. } => "Enumeration",
    }
}

/// A `min` or `max` of `k` as the XML writes it (an integer's is checked to be integral and
/// in range).
#[must_use]
pub fn bound_text(k: &Kind, x: Option<f64>) -> String {
    match (x, k) {
        (None, _) => String::new(),
        (Some(x), Kind::Real { .. }) => real(x),
        (Some(x), _) => format!("{}", x as i32),
    }
}

/// The start value of `k` as the XML writes it.
#[must_use]
pub fn start_text(k: &Kind) -> Option<String> {
    match *k {
        Kind::Real { start } => start.map(real),
        Kind::Integer { start } | Kind::Enumeration { start, .. } => start.map(|s| s.to_string()),
        Kind::Boolean { start } => start.map(|s| s.to_string()),
    }
}
