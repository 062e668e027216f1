//! Units (FMI 2.0.5 section 2.2.2, `UnitDefinitions`): every unit a declaration may use, with
//! its SI base-unit exponents.

use super::writer::{attr, real};

/// A unit's SI base-unit exponents, factor and offset (`UnitDefinitions/Unit/BaseUnit`):
/// a value `v` in this unit is `factor * v + offset` in `kg^kg * m^m * ... * rad^rad`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    pub kg: i8,
    pub m: i8,
    pub s: i8,
    pub a: i8,
    pub k: i8,
    pub mol: i8,
    pub cd: i8,
    pub rad: i8,
    pub factor: f64,
    pub offset: f64,
}

impl BaseUnit {
    const ONE: Self =
        Self { kg: 0, m: 0, s: 0, a: 0, k: 0, mol: 0, cd: 0, rad: 0, factor: 1.0, offset: 0.0 };

    /// `kg^kg m^m s^s rad^rad`, the only base units this project's mechanics needs.
    const fn si(kg: i8, m: i8, s: i8, rad: i8) -> Self {
        Self { kg, m, s, rad, ..Self::ONE }
    }
}

/// Every unit a declaration may use, by its Modelica-style name. A unit not in this table is a
/// [`DeclarationError`]: add it here, with its exponents, rather than have it silently dropped.
pub const UNITS: &[(&str, BaseUnit)] = &[
    ("1", BaseUnit::ONE),
    ("1/s", BaseUnit::si(0, 0, -1, 0)),
    ("1/s2", BaseUnit::si(0, 0, -2, 0)),
    ("deg", BaseUnit { factor: std::f64::consts::PI / 180.0, ..BaseUnit::si(0, 0, 0, 1) }),
    ("kg", BaseUnit::si(1, 0, 0, 0)),
    ("kg.m2", BaseUnit::si(1, 2, 0, 0)),
    ("kg/s", BaseUnit::si(1, 0, -1, 0)),
    ("m", BaseUnit::si(0, 1, 0, 0)),
    ("m/s", BaseUnit::si(0, 1, -1, 0)),
    ("m/s2", BaseUnit::si(0, 1, -2, 0)),
    ("N", BaseUnit::si(1, 1, -2, 0)),
    ("N.m", BaseUnit::si(1, 2, -2, 0)),
    ("N.m.s/rad", BaseUnit::si(1, 2, -1, -1)),
    ("N.m/rad", BaseUnit::si(1, 2, -2, -1)),
    ("N.s/m", BaseUnit::si(1, 0, -1, 0)),
    ("N/m", BaseUnit::si(1, 0, -2, 0)),
    ("rad", BaseUnit::si(0, 0, 0, 1)),
    ("rad/s", BaseUnit::si(0, 0, -1, 1)),
    ("rad/s2", BaseUnit::si(0, 0, -2, 1)),
    ("s", BaseUnit::si(0, 0, 1, 0)),
];

/// The base unit of `name`, if [`UNITS`] has it.
#[must_use]
pub fn base_unit(name: &str) -> Option<&'static BaseUnit> {
    UNITS.iter().find(|(n, _)| *n == name).map(|(_, b)| b)
}

impl BaseUnit {
    /// The attributes of a `BaseUnit` element (FMI 2.0 and SSP alike): the non-zero
    /// exponents, then `factor` and `offset` unless they are 1 and 0.
    pub fn write_attributes(&self, out: &mut String) {
        for (name, exponent) in [
            ("kg", self.kg),
            ("m", self.m),
            ("s", self.s),
            ("A", self.a),
            ("K", self.k),
            ("mol", self.mol),
            ("cd", self.cd),
            ("rad", self.rad),
        ] {
            if exponent != 0 {
                attr(out, name, &exponent.to_string());
            }
        }
        if self.factor != 1.0 {
            attr(out, "factor", &real(self.factor));
        }
        if self.offset != 0.0 {
            attr(out, "offset", &real(self.offset));
        }
    }
}
