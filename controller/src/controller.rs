//! The sampled controller: the laws of [`crate::laws`] behind the FMI co-simulation interface.
//!
//! docs/model.md, "Co-simulation semantics": `U(t0)` comes from the inputs set in Initialization
//! Mode; each `fmi2DoStep(t, h)` takes the current inputs as the sample at `t + h`, advances
//! `I_i` by the trapezoid rule and leaves `U(t + h)` on the outputs until the next step.

use crate::laws::{self, Reaching, Surface};
use crate::vars::{vr, CONTROL_LAW, INTEGRAL_START, LAW_CSMC, LAW_FTSMC, START_ON_MANIFOLD};
use fmu::{DefaultExperiment, Model, ModelError, ModelInfo, ModelResult, Step, Values, Variable};
use serde::{Deserialize, Serialize};
use tcipc_dynamics::{parameters, Coefficients, Params, State};

/// The FTSMC/CSMC controller of the TCIPC. Its state is the FTSMC integral and the last
/// integrand sample the trapezoid rule needs; everything else lives in the layer's [`Values`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    /// `I_i`, the integral of `Phi_i` in eq. (7), at the last sample.
    integral: [f64; 2],
    /// `Phi_i` at the last sample, as computed then (with the gains of that time).
    phi_prev: [f64; 2],
    /// Eq. (1)'s coefficients with the nominal parameters, which are fixed after
    /// initialization: computed there once.
    co: Coefficients,
    /// `1/K_i = c m l^2` with the nominal parameters.
    inv_gain: f64,
}

/// The measurement and reference sample one evaluation of the law uses.
struct Sample {
    /// `[theta1, dtheta1, theta2, dtheta2]`.
    x: State,
    /// `e_i1 = theta_i - yr_i`.
    e: [f64; 2],
    /// `e_i2 = dtheta_i - dyr_i`.
    de: [f64; 2],
    ddyr: [f64; 2],
}

impl Sample {
    fn read(values: &Values) -> Self {
        let theta = [values.real(vr::theta1), values.real(vr::theta2)];
        let dtheta = [values.real(vr::dtheta1), values.real(vr::dtheta2)];
        Self {
            e: [
                theta[0] - values.real(vr::yr1),
                theta[1] - values.real(vr::yr2),
            ],
            de: [
                dtheta[0] - values.real(vr::dyr1),
                dtheta[1] - values.real(vr::dyr2),
            ],
            ddyr: [values.real(vr::ddyr1), values.real(vr::ddyr2)],
            x: State::new(theta[0], dtheta[0], theta[1], dtheta[1]),
        }
    }
}

/// Value references of pendulum `i`'s manifold gains, in [`Surface`] field order.
const SURFACE_VR: [[u32; 8]; 2] = [
    [
        vr::C11,
        vr::C12,
        vr::B11,
        vr::B12,
        vr::alpha11,
        vr::alpha12,
        vr::beta11,
        vr::beta12,
    ],
    [
        vr::C21,
        vr::C22,
        vr::B21,
        vr::B22,
        vr::alpha21,
        vr::alpha22,
        vr::beta21,
        vr::beta22,
    ],
];

fn surface(values: &Values, i: usize) -> Surface {
    let [c1, c2, b1, b2, alpha1, alpha2, beta1, beta2] = SURFACE_VR[i].map(|r| values.real(r));
    Surface {
        c1,
        c2,
        b1,
        b2,
        alpha1,
        alpha2,
        beta1,
        beta2,
    }
}

fn reaching(values: &Values) -> Reaching {
    Reaching {
        zeta: values.real(vr::zeta),
        kappa: values.real(vr::kappa),
        zeta2: values.real(vr::zeta2),
        kappa2: values.real(vr::kappa2),
    }
}

/// The nominal plant parameters, in [`parameters::ALL`] order.
const NOMINAL: [u32; 9] = tcipc_dynamics::physical_value_references!(vr);

fn nominal(values: &Values) -> Params {
    Params::from_array(NOMINAL.map(|v| values.real(v)))
}

/// The allowed ranges of the real parameters; FMI min/max are inclusive, so the open ends
/// are enforced here.
#[derive(Clone, Copy)]
enum Range {
    /// `(0, 1)`.
    Fraction,
    /// `(1, inf)`.
    AboveOne,
    /// `(0, inf)`.
    Positive,
    /// `[0, inf)`.
    NonNegative,
}

impl Range {
    fn contains(self, x: f64) -> bool {
        match self {
            Self::Fraction => x > 0.0 && x < 1.0,
            Self::AboveOne => x > 1.0,
            Self::Positive => x > 0.0,
            Self::NonNegative => x >= 0.0,
        }
    }

    fn text(self) -> &'static str {
        match self {
            Self::Fraction => "(0, 1)",
            Self::AboveOne => "(1, inf)",
            Self::Positive => "(0, inf)",
            Self::NonNegative => "[0, inf)",
        }
    }
}

/// Every range-checked real parameter: the exponents the fixed-time design needs
/// (`0 < alpha < 1 < beta`, `0 < kappa < 1 < kappa2`), positive gains; the nominal plant's
/// ranges are [`parameters::ALL`]'s.
const RANGES: &[(u32, Range)] = &[
    (vr::B11, Range::Positive),
    (vr::B12, Range::Positive),
    (vr::B21, Range::Positive),
    (vr::B22, Range::Positive),
    (vr::C11, Range::Positive),
    (vr::C12, Range::Positive),
    (vr::C21, Range::Positive),
    (vr::C22, Range::Positive),
    (vr::alpha11, Range::Fraction),
    (vr::alpha12, Range::Fraction),
    (vr::alpha21, Range::Fraction),
    (vr::alpha22, Range::Fraction),
    (vr::beta11, Range::AboveOne),
    (vr::beta12, Range::AboveOne),
    (vr::beta21, Range::AboveOne),
    (vr::beta22, Range::AboveOne),
    (vr::zeta, Range::Positive),
    (vr::kappa, Range::Fraction),
    (vr::lambda, Range::Positive),
    (vr::phi, Range::Positive),
    (vr::zeta2, Range::NonNegative),
    (vr::kappa2, Range::AboveOne),
    (vr::U_max, Range::NonNegative),
];

fn check_enum(values: &Values, r: u32, ty: &fmu::EnumType) -> ModelResult {
    let value = values.integer(r);
    if ty.items.iter().any(|&(_, v, _)| v == value) {
        return Ok(());
    }
    let items: Vec<String> = ty
        .items
        .iter()
        .map(|(name, v, _)| format!("{name} = {v}"))
        .collect();
    Err(ModelError::Error(format!(
        "{} = {value} is not a {} ({})",
        vr::VARIABLES[r as usize].name,
        ty.name,
        items.join(", ")
    )))
}

impl Controller {
    /// Evaluates the law on `sample` at time `t` with integrand `phi` and integral
    /// `integral`, and commits state and outputs only if every result is finite (a non-finite
    /// value must never enter the integral).
    fn commit(
        &mut self,
        values: &mut Values,
        sample: &Sample,
        t: f64,
        integral: [f64; 2],
        phi: [f64; 2],
    ) -> ModelResult {
        let inv_gain = self.inv_gain;
        let xi = tcipc_dynamics::big_xi_at(&self.co, t, &sample.x);
        let u_max = values.real(vr::U_max);
        let mut u = [0.0; 2];
        let mut s = [0.0; 2];
        if values.integer(vr::law) == LAW_CSMC {
            let lambda = values.real(vr::lambda);
            let zeta = values.real(vr::zeta);
            let width = values.real(vr::phi);
            for i in 0..2 {
                s[i] = laws::csmc_surface(sample.e[i], sample.de[i], lambda);
                u[i] = laws::csmc_control(
                    inv_gain,
                    xi[i],
                    sample.ddyr[i],
                    sample.de[i],
                    s[i],
                    lambda,
                    zeta,
                    width,
                );
            }
        } else {
            let reaching = reaching(values);
            for i in 0..2 {
                s[i] = laws::ftsmc_surface(sample.de[i], integral[i]);
                u[i] =
                    laws::ftsmc_control(inv_gain, xi[i], sample.ddyr[i], s[i], phi[i], &reaching);
            }
        }
        let u = u.map(|x| laws::saturate(x, u_max));
        let finite = u
            .iter()
            .chain(&s)
            .chain(&integral)
            .chain(&phi)
            .all(|x| x.is_finite());
        if !finite {
            return Err(ModelError::Error(format!(
                "the control law is not finite at t = {t} (U = {u:?}, S = {s:?}, I = \
                 {integral:?}, Phi = {phi:?}); the sample is refused and the state kept"
            )));
        }
        self.integral = integral;
        self.phi_prev = phi;
        values.set_real(vr::U1, u[0]);
        values.set_real(vr::U2, u[1]);
        values.set_real(vr::S1, s[0]);
        values.set_real(vr::S2, s[1]);
        values.set_real(vr::e1, sample.e[0]);
        values.set_real(vr::e2, sample.e[1]);
        values.set_real(vr::de1, sample.de[0]);
        values.set_real(vr::de2, sample.de[1]);
        Ok(())
    }

    /// `[Phi_1, Phi_2]` of `sample` (eq. 7), with each pendulum's own gains.
    fn phi(values: &Values, sample: &Sample) -> [f64; 2] {
        [0, 1].map(|i| surface(values, i).phi(sample.e[i], sample.de[i]))
    }

    /// The FTSMC integral `[I_1, I_2]` (for tests and diagnostics).
    #[must_use]
    pub fn integral(&self) -> [f64; 2] {
        self.integral
    }
}

impl Model for Controller {
    const INFO: ModelInfo = ModelInfo {
        author: "ftsmc-fmu contributors",
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT OR Apache-2.0",
        types: &[CONTROL_LAW, INTEGRAL_START],
        ..ModelInfo::new(
            "FtsmcController",
            "Fast terminal sliding mode controller with fixed-time integral manifolds \
             (and the conventional SMC baseline) for two connected inverted pendulums \
             on carts, as a sampled co-simulation controller",
            DefaultExperiment::new(0.0, 10.0, 1e-4),
        )
    };

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn new() -> Self {
        Self {
            integral: [0.0; 2],
            phi_prev: [0.0; 2],
            co: Coefficients::new(&Params::PAPER),
            inv_gain: Params::PAPER.inv_gain(),
        }
    }

    /// `U(t0)`, `S(t0)`, `e(t0)` from the inputs set so far, with `I_i(t0) = 0` (paper) or
    /// `-e_i2(t0)` (`on_manifold`, so `S_i(t0) = 0`). Safe to call repeatedly: it depends on
    /// the values only, not on an earlier call.
    fn initialize(&mut self, values: &mut Values, t0: f64) -> ModelResult {
        // Invalid parameters would give misleading numbers (or a non-finite law with no
        // hint why); refuse them here with the same message as at exit.
        self.validate(values)?;
        let plant = nominal(values);
        self.co = Coefficients::new(&plant);
        self.inv_gain = plant.inv_gain();
        values.set_real(vr::c, plant.c());
        let sample = Sample::read(values);
        let (integral, phi) = if values.integer(vr::law) == LAW_FTSMC {
            let integral = if values.integer(vr::integral_start) == START_ON_MANIFOLD {
                sample.de.map(|de| -de)
            } else {
                [0.0; 2]
            };
            (integral, Self::phi(values, &sample))
        } else {
            // CSMC has no integral; the FTSMC state stays at rest.
            ([0.0; 2], [0.0; 2])
        };
        self.commit(values, &sample, t0, integral, phi)
    }

    fn validate(&self, values: &Values) -> ModelResult {
        check_enum(values, vr::law, &CONTROL_LAW)?;
        check_enum(values, vr::integral_start, &INTEGRAL_START)?;
        for &(r, range) in RANGES {
            let value = values.real(r);
            if !range.contains(value) {
                return Err(ModelError::Error(format!(
                    "{} = {value} is outside {}",
                    vr::VARIABLES[r as usize].name,
                    range.text()
                )));
            }
        }
        if let Some((p, value)) = parameters::first_outside(NOMINAL.map(|r| values.real(r))) {
            return Err(ModelError::Error(format!(
                "{} = {value} is outside {}",
                p.name,
                p.range_text()
            )));
        }
        Ok(())
    }

    /// The inputs are the sample at `t + h`: `I_i += h (Phi_i(prev) + Phi_i(new)) / 2`, then
    /// `U(t + h)` with `Xi` at `t + h`.
    fn do_step(&mut self, values: &mut Values, step: &Step) -> ModelResult {
        let h = step.step_size;
        let t = step.time + h;
        let sample = Sample::read(values);
        let (integral, phi) = if values.integer(vr::law) == LAW_FTSMC {
            let phi = Self::phi(values, &sample);
            let integral =
                [0, 1].map(|i| laws::trapezoid(self.integral[i], h, self.phi_prev[i], phi[i]));
            (integral, phi)
        } else {
            ([0.0; 2], [0.0; 2])
        };
        self.commit(values, &sample, t, integral, phi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu::InputDerivatives;

    fn fresh() -> (Controller, Values) {
        (Controller::new(), Values::from_start(&vr::VARIABLES))
    }

    fn set_state(values: &mut Values, x: [f64; 4]) {
        values.set_real(vr::theta1, x[0]);
        values.set_real(vr::dtheta1, x[1]);
        values.set_real(vr::theta2, x[2]);
        values.set_real(vr::dtheta2, x[3]);
    }

    /// A controller initialized at the paper's initial state after `setup` of its values.
    fn initialized(setup: impl FnOnce(&mut Values)) -> (Controller, Values) {
        let (mut model, mut values) = fresh();
        setup(&mut values);
        set_state(&mut values, [0.3, -0.3, -0.5, 0.5]);
        model.initialize(&mut values, 0.0).unwrap();
        (model, values)
    }

    /// `[Xi_1, Xi_2]` with the nominal parameters of `values`, at state `x` and time `t`.
    fn xi_of(values: &Values, x: [f64; 4], t: f64) -> [f64; 2] {
        let co = Coefficients::new(&nominal(values));
        tcipc_dynamics::big_xi_at(&co, t, &State::from(x)).into()
    }

    fn step(model: &mut Controller, values: &mut Values, t: f64, h: f64) -> ModelResult {
        let d = InputDerivatives::new(vr::VARIABLES.len());
        model.do_step(
            values,
            &Step {
                time: t,
                step_size: h,
                input_derivatives: &d,
            },
        )
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
    }

    #[test]
    fn defaults_are_valid_and_the_paper_initial_control() {
        let (mut model, mut values) = fresh();
        model.validate(&values).unwrap();
        set_state(&mut values, [0.3, -0.3, -0.5, 0.5]);
        model.initialize(&mut values, 0.0).unwrap();
        assert_eq!(values.real(vr::c), 0.5);
        // I(0) = 0, so S = e_i2.
        assert_eq!(values.real(vr::S1), -0.3);
        assert_eq!(values.real(vr::S2), 0.5);
        assert_eq!(values.real(vr::e2), -0.5);
        assert_eq!(values.real(vr::de1), -0.3);
        let xi = xi_of(&values, [0.3, -0.3, -0.5, 0.5], 0.0);
        let r = reaching(&values);
        let phi1 = surface(&values, 0).phi(0.3, -0.3);
        let u1 = -5.0 * (xi[0] + r.term(-0.3) + phi1);
        assert!(close(values.real(vr::U1), u1));
    }

    #[test]
    fn on_manifold_starts_with_zero_surface() {
        let (model, values) = initialized(|values| {
            values.set_integer(vr::integral_start, START_ON_MANIFOLD);
            values.set_real(vr::dyr2, 0.25);
        });
        assert_eq!(values.real(vr::S1), 0.0);
        assert_eq!(values.real(vr::S2), 0.0);
        assert_eq!(model.integral(), [0.3, -0.25]);
    }

    #[test]
    fn steps_integrate_by_the_trapezoid_rule() {
        let (mut model, mut values) = initialized(|_| {});
        let phi0 = Controller::phi(&values, &Sample::read(&values));
        set_state(&mut values, [0.29, -0.2, -0.45, 0.4]);
        step(&mut model, &mut values, 0.0, 0.01).unwrap();
        let phi1 = Controller::phi(&values, &Sample::read(&values));
        let i1 = [0, 1].map(|i| 0.01 * (phi0[i] + phi1[i]) / 2.0);
        assert_eq!(model.integral(), i1);
        assert!(close(values.real(vr::S1), -0.2 + i1[0]));
        // U at t + h = 0.01: Xi there.
        let xi = xi_of(&values, [0.29, -0.2, -0.45, 0.4], 0.01);
        let u2 = -5.0 * (xi[1] + reaching(&values).term(0.4 + i1[1]) + phi1[1]);
        assert!(close(values.real(vr::U2), u2));
    }

    #[test]
    fn csmc_law_and_outputs() {
        let (mut model, mut values) = initialized(|values| values.set_integer(vr::law, LAW_CSMC));
        // s1 = -0.3 + 3 * 0.3 = 0.6, far outside the layer.
        assert!(close(values.real(vr::S1), 0.6));
        let xi = xi_of(&values, [0.3, -0.3, -0.5, 0.5], 0.0);
        assert!(close(values.real(vr::U1), -5.0 * (xi[0] - 0.9 + 0.6 + 5.0)));
        step(&mut model, &mut values, 0.0, 0.1).unwrap();
        assert_eq!(model.integral(), [0.0; 2]);
    }

    #[test]
    fn saturation_clamps_u() {
        let (_, values) = initialized(|values| values.set_real(vr::U_max, 10.0));
        assert_eq!(values.real(vr::U1).abs(), 10.0);
    }

    #[test]
    fn non_finite_sample_is_refused_and_state_kept() {
        let (mut model, mut values) = initialized(|_| {});
        let before = (model.clone(), values.clone());
        // Finite input whose powers overflow.
        set_state(&mut values, [1e300, -0.3, -0.5, 0.5]);
        let err = step(&mut model, &mut values, 0.0, 0.01).unwrap_err();
        assert!(matches!(err, ModelError::Error(m) if m.contains("not finite")));
        assert_eq!(model, before.0);
        assert_eq!(values.real(vr::U1), before.1.real(vr::U1));
    }

    #[test]
    fn reset_is_a_fresh_model() {
        let (mut model, mut values) = initialized(|_| {});
        step(&mut model, &mut values, 0.0, 0.01).unwrap();
        assert_ne!(model, Controller::new());
        assert_eq!(Controller::new().integral(), [0.0; 2]);
    }

    fn message(values: &Values) -> String {
        match Controller::new().validate(values) {
            Err(ModelError::Error(m)) => m,
            other => panic!("expected an error, got {other:?}"),
        }
    }

    #[test]
    fn validate_names_parameter_and_range() {
        let cases: &[(u32, f64, &str)] = &[
            (vr::alpha11, 1.2, "alpha11 = 1.2 is outside (0, 1)"),
            (vr::alpha22, 0.0, "alpha22 = 0 is outside (0, 1)"),
            (vr::alpha12, 1.0, "alpha12 = 1 is outside (0, 1)"),
            (vr::beta21, 1.0, "beta21 = 1 is outside (1, inf)"),
            (vr::beta12, 0.5, "beta12 = 0.5 is outside (1, inf)"),
            (vr::kappa, 1.0, "kappa = 1 is outside (0, 1)"),
            (vr::kappa2, 0.9, "kappa2 = 0.9 is outside (1, inf)"),
            (vr::B22, 0.0, "B22 = 0 is outside (0, inf)"),
            (vr::C11, -1.0, "C11 = -1 is outside (0, inf)"),
            (vr::zeta, 0.0, "zeta = 0 is outside (0, inf)"),
            (vr::lambda, -3.0, "lambda = -3 is outside (0, inf)"),
            (vr::phi, 0.0, "phi = 0 is outside (0, inf)"),
            (vr::zeta2, -0.1, "zeta2 = -0.1 is outside [0, inf)"),
            (vr::U_max, -1.0, "U_max = -1 is outside [0, inf)"),
            (vr::m, 0.0, "m = 0 is outside (0, inf)"),
            (vr::M, -10.0, "M = -10 is outside (0, inf)"),
            (vr::l, 0.0, "l = 0 is outside (0, inf)"),
            (vr::g, -1.0, "g = -1 is outside [0, inf)"),
            (vr::k, f64::NAN, "k = NaN is outside [0, inf)"),
        ];
        for &(r, value, expected) in cases {
            let mut values = Values::from_start(&vr::VARIABLES);
            values.set_real(r, value);
            assert_eq!(message(&values), expected);
        }
        let mut values = Values::from_start(&vr::VARIABLES);
        values.set_real(vr::zeta2, 0.0);
        values.set_real(vr::U_max, 0.0);
        Controller::new().validate(&values).unwrap();
        values.set_integer(vr::law, 3);
        assert_eq!(
            message(&values),
            "law = 3 is not a ControlLaw (FTSMC = 1, CSMC = 2)"
        );
        let mut values = Values::from_start(&vr::VARIABLES);
        values.set_integer(vr::integral_start, 0);
        assert_eq!(
            message(&values),
            "integral_start = 0 is not a IntegralStart (zero = 1, on_manifold = 2)"
        );
    }

    #[test]
    fn nominal_parameters_are_declared_as_the_plant_declares_them() {
        for (&r, p) in NOMINAL.iter().zip(&parameters::ALL) {
            let v = &vr::VARIABLES[r as usize];
            let declared = (v.name, v.real_start(), v.unit, v.min, v.description);
            assert_eq!(
                declared,
                (p.name, Some(p.start), Some(p.unit), p.min, p.description)
            );
        }
    }

    #[test]
    fn initialize_refuses_invalid_parameters() {
        let (mut model, mut values) = fresh();
        values.set_real(vr::m, 0.0);
        assert!(model.initialize(&mut values, 0.0).is_err());
    }

    #[test]
    fn declaration_is_consistent() {
        let names: Vec<&str> = vr::VARIABLES.iter().map(|v| v.name).collect();
        for v in &vr::VARIABLES {
            assert!(!v.description.is_empty(), "{} has no description", v.name);
            if matches!(v.kind, fmu::Kind::Real { .. }) {
                assert!(v.unit.is_some(), "{} has no unit", v.name);
            }
            if let fmu::Dependencies::On(deps) = v.initial_dependencies {
                let positions: Vec<usize> = deps
                    .iter()
                    .map(|d| names.iter().position(|n| n == d).unwrap())
                    .collect();
                // In value-reference order, as ModelStructure lists them.
                assert!(positions.windows(2).all(|w| w[0] < w[1]), "{}", v.name);
                for d in deps {
                    assert!(names.contains(d), "{}: unknown dependency {d}", v.name);
                    let known = &vr::VARIABLES[names.iter().position(|n| n == d).unwrap()];
                    assert!(
                        matches!(
                            known.causality,
                            fmu::Causality::Input | fmu::Causality::Parameter
                        ),
                        "{}: {d} is not a known",
                        v.name
                    );
                }
            }
        }
        // Every start value is inside its declared min/max.
        for v in &vr::VARIABLES {
            if let Some(start) = v.real_start() {
                assert!(v.min.is_none_or(|m| start >= m), "{}", v.name);
                assert!(v.max.is_none_or(|m| start <= m), "{}", v.name);
            }
        }
    }
}
