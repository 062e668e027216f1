//! `NullFmu`: an FMI 2.0 co-simulation FMU on the project's layer whose step does nothing.
//!
//! It has as many real inputs (10) and outputs (8) as the largest `fmi2SetReal` and
//! `fmi2GetReal` of the closed loop, so that `scripts/bench_fmpy.py` can run the very loop it
//! runs over the plant and the controller over two instances of this FMU: the difference
//! between the two loops is what our models and their step cost in an fmpy master, the rest is
//! fmpy, ctypes and the layer's guard.

#![forbid(unsafe_code)]

use fmu::{Model, ModelError, ModelInfo, Step, Values, Variable};
use serde::{Deserialize, Serialize};

/// `fmu::variables!` of the unused real inputs `u<i>` and the outputs `y<i>` that stay 0.
macro_rules! null_variables {
    ($($u:ident = $i:literal),*; $($y:ident = $j:literal),*) => {
        fmu::variables! {
            /// Value references of the do-nothing FMU.
            pub mod vr {
                $($u = Variable::real_input(0.0).describe(concat!("Input ", $i, " (unused)")),)*
                $($y = Variable::real_output()
                    .initial(fmu::Initial::Exact)
                    .start(0.0)
                    .describe(concat!("Output ", $j, " (always 0)"))
                    .output_depends_on(&[]),)*
            }
        }
    };
}

null_variables!(
    u0 = 0, u1 = 1, u2 = 2, u3 = 3, u4 = 4, u5 = 5, u6 = 6, u7 = 7, u8 = 8, u9 = 9;
    y0 = 0, y1 = 1, y2 = 2, y3 = 3, y4 = 4, y5 = 5, y6 = 6, y7 = 7
);

/// The do-nothing model: no state, every call succeeds at once.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NullModel;

impl Model for NullModel {
    /// The controller's default experiment (its sampling step), license and capabilities (none).
    const INFO: ModelInfo = ModelInfo {
        model_identifier: "NullFmu",
        description: "Does nothing: the floor of the project's fmpy benchmark",
        author: "tcipc contributors",
        version: env!("CARGO_PKG_VERSION"),
        types: &[],
        ..ftsmc_controller::Controller::INFO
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
