//! Units (FMI 2.0.5 section 2.2.2, `UnitDefinitions`): every unit a declaration may use, with
//! its SI base-unit exponents.

use super::writer::{attr, real};

/// A unit's SI base-unit exponents and factor (`UnitDefinitions/Unit/BaseUnit`, offset 0): a
/// value `v` in this unit is `factor * v` in `kg^kg * m^m * s^s * rad^rad`, the only base units
/// this project's mechanics needs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    /// The exponents of kg, m, s and rad.
    pub exponents: [i8; 4],
    pub factor: f64,
}

const fn si(kg: i8, m: i8, s: i8, rad: i8, factor: f64) -> BaseUnit {
    BaseUnit { exponents: [kg, m, s, rad], factor }
}

/// Every unit a declaration may use, by its Modelica-style name. A unit not in this table is a
/// [`super::DeclarationError`]: add it here, with its exponents, rather than have it silently
/// dropped.
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("1", si(0, 0, 0, 0, 1.0)),
    ("1/s", si(0, 0, -1, 0, 1.0)),
    ("1/s2", si(0, 0, -2, 0, 1.0)),
    ("deg", si(0, 0, 0, 1, std::f64::consts::PI / 180.0)),
    ("kg", si(1, 0, 0, 0, 1.0)),
    ("kg.m2", si(1, 2, 0, 0, 1.0)),
    ("kg/s", si(1, 0, -1, 0, 1.0)),
    ("m", si(0, 1, 0, 0, 1.0)),
    ("m/s", si(0, 1, -1, 0, 1.0)),
    ("m/s2", si(0, 1, -2, 0, 1.0)),
    ("N", si(1, 1, -2, 0, 1.0)),
    ("N.m", si(1, 2, -2, 0, 1.0)),
    ("N.m.s/rad", si(1, 2, -1, -1, 1.0)),
    ("N.m/rad", si(1, 2, -2, -1, 1.0)),
    ("N.s/m", si(1, 0, -1, 0, 1.0)),
    ("N/m", si(1, 0, -2, 0, 1.0)),
    ("rad", si(0, 0, 0, 1, 1.0)),
    ("rad/s", si(0, 0, -1, 1, 1.0)),
    ("rad/s2", si(0, 0, -2, 1, 1.0)),
    ("s", si(0, 0, 1, 0, 1.0)),
];

/// The base unit of `name`, if [`UNITS`] has it.
#[must_use]
pub fn base_unit(name: &str) -> Option<&'static BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, b)| b)
}

impl BaseUnit {
    /// The attributes of a `BaseUnit` element (FMI 2.0 and SSP alike): the non-zero
    /// exponents, then `factor` unless it is 1.
    pub fn write_attributes(&self, out: &mut String) {
        for (name, exponent) in ["kg", "m", "s", "rad"].into_iter().zip(self.exponents) {
            if exponent != 0 {
                attr(out, name, &exponent.to_string());
            }
        }
        if self.factor != 1.0 {
            attr(out, "factor", &real(self.factor));
        }
    }
}
