//! The Model Exchange test model of both versions' tests: two continuous states whose
//! derivatives depend on time, a state, an input and a tunable parameter.
#![allow(dead_code)]

use super::common::test_model;
use fmu::{Capabilities, Model, ModelInfo, ModelResult, Step, Values, Variable};
use serde::{Deserialize, Serialize};
use std::cell::Cell;

fmu::variables! {
    /// The spring's value references.
    pub mod vr {
        u = Variable::real_input(0.0).describe("Force"),
        x = Variable::real_output().describe("Position (state)")
            .output_depends_on(&[]).initial_depends_on(&["x0"]),
        v = Variable::real_output().describe("Velocity (state)")
            .output_depends_on(&[]).initial_depends_on(&["v0"]),
        der_x = Variable::real_local().describe("der(x) = v").derivative_of("x")
            .output_depends_on(&["v"]).initial_depends_on(&["v0"]),
        der_v = Variable::real_local().describe("der(v) = -k x + u + t").derivative_of("v")
            .output_depends_on(&["x", "u"]).initial_depends_on(&["x0", "u", "k"]),
        k = Variable::real_parameter(4.0).tunable().describe("Stiffness"),
        x0 = Variable::real_parameter(1.0).describe("Initial position"),
        v0 = Variable::real_parameter(0.0).describe("Initial velocity"),
    }
}

/// `der(x) = v`, `der(v) = -k x + u + t`: the time enters, so `fmi2SetTime` is observable.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Spring;

impl Spring {
    fn derivatives(values: &mut Values, t: f64) {
        let (x, v) = (values.real(vr::x), values.real(vr::v));
        values.set_real(vr::der_x, v);
        values.set_real(vr::der_v, -values.real(vr::k) * x + values.real(vr::u) + t);
    }
}

impl Model for Spring {
    const INFO: ModelInfo = ModelInfo {
        capabilities: Capabilities {
            provides_directional_derivative: true,
            model_exchange: true,
            ..Capabilities::NONE
        },
        ..test_model("Spring", "A spring with a time-dependent force", 1.0)
    };

    fn new() -> Self {
        assert!(
            !super::common::PANIC_IN_NEW.with(Cell::get),
            "Spring::new asked to panic"
        );
        Self
    }

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn initialize(&mut self, values: &mut Values, t0: f64) -> ModelResult {
        values.set_real(vr::x, values.real(vr::x0));
        values.set_real(vr::v, values.real(vr::v0));
        Self::derivatives(values, t0);
        Ok(())
    }

    fn do_step(&mut self, _values: &mut Values, _step: &Step) -> ModelResult {
        Ok(())
    }

    fn evaluate(&mut self, values: &mut Values, t: f64) -> ModelResult {
        Self::derivatives(values, t);
        Ok(())
    }

    fn partial_derivative(&self, values: &Values, unknown: u32, known: u32) -> ModelResult<f64> {
        Ok(match (unknown, known) {
            (vr::der_x, vr::v) | (vr::der_v, vr::u) | (vr::x, vr::x) | (vr::v, vr::v) => 1.0,
            (vr::der_v, vr::x) => -values.real(vr::k),
            _ => 0.0,
        })
    }
}
