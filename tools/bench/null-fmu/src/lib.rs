//! `NullFmu`: an FMI 2.0 co-simulation FMU on the project's layer whose step does nothing.
//!
//! It has as many real inputs (10) and outputs (8) as the largest `fmi2SetReal` and
//! `fmi2GetReal` of the closed loop, so that `scripts/bench_fmpy.py` can run the very loop it
//! runs over the plant and the controller over two instances of this FMU: the difference
//! between the two loops is what our models and their step cost in an fmpy master, the rest is
//! fmpy, ctypes and the layer's guard.

#![forbid(unsafe_code)]

use fmu::{Capabilities, DefaultExperiment, Model, ModelError, ModelInfo, Step, Values, Variable};
use serde::{Deserialize, Serialize};

fmu::variables! {
    /// Value references of the do-nothing FMU.
    pub mod vr {
        u0 = Variable::real_input(0.0).describe("Input 0 (unused)"),
        u1 = Variable::real_input(0.0).describe("Input 1 (unused)"),
        u2 = Variable::real_input(0.0).describe("Input 2 (unused)"),
        u3 = Variable::real_input(0.0).describe("Input 3 (unused)"),
        u4 = Variable::real_input(0.0).describe("Input 4 (unused)"),
        u5 = Variable::real_input(0.0).describe("Input 5 (unused)"),
        u6 = Variable::real_input(0.0).describe("Input 6 (unused)"),
        u7 = Variable::real_input(0.0).describe("Input 7 (unused)"),
        u8 = Variable::real_input(0.0).describe("Input 8 (unused)"),
        u9 = Variable::real_input(0.0).describe("Input 9 (unused)"),
        y0 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 0 (always 0)").output_depends_on(&[]),
        y1 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 1 (always 0)").output_depends_on(&[]),
        y2 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 2 (always 0)").output_depends_on(&[]),
        y3 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 3 (always 0)").output_depends_on(&[]),
        y4 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 4 (always 0)").output_depends_on(&[]),
        y5 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 5 (always 0)").output_depends_on(&[]),
        y6 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 6 (always 0)").output_depends_on(&[]),
        y7 = Variable::real_output().initial(fmu::Initial::Exact).start(0.0)
            .describe("Output 7 (always 0)").output_depends_on(&[]),
    }
}

/// The do-nothing model: no state, every call succeeds at once.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NullModel;

impl Model for NullModel {
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "NullFmu",
        description: "Does nothing: the floor of the project's fmpy benchmark",
        author: "tcipc contributors",
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT OR Apache-2.0",
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 10.0,
            step_size: 1e-4,
            tolerance: None,
        },
        types: &[],
        capabilities: Capabilities {
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            provides_directional_derivative: false,
            model_exchange: false,
        },
    };

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn new() -> Self {
        Self
    }

    fn initialize(&mut self, _values: &mut Values, _t0: f64) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(&mut self, _values: &mut Values, _step: &Step) -> Result<(), ModelError> {
        Ok(())
    }
}

fmu::export_fmu!(NullModel);
