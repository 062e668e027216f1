//! The two connected inverted pendulums on carts (TCIPC) of docs/model.md, section "Plant", as an
//! FMI 2.0 co-simulation FMU (`TcipcPlant`).
//!
//! [`tcipc_dynamics`] holds eq. (1), its signals and its Jacobian; [`integrator`] the adaptive
//! Runge-Kutta driver; this module the interface (declared once in [`vr`]) and
//! [`fmu::Model`] glue. Plain safe Rust: the `fmu` layer owns every C function.

#![forbid(unsafe_code)]

pub mod integrator;

use fmu::{
    Capabilities, DefaultExperiment, InputDerivatives, Model, ModelError, ModelInfo, ModelResult,
    Step, Values, Variable,
};
use integrator::{Failure, Integrator, Point, Policy, Stages, Tolerances, MAX_STEPS};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use tcipc_dynamics::{parameters, with_physical, Coefficients, Forcing, Input, Params, State};

/// A state component beyond this magnitude (rad or rad/s), or a non-finite one, ends the step
/// with `fmi2Discard`: the pendulums have fallen far past any physical meaning, and the
/// integrator would only spend ever smaller steps on a blow-up.
pub const STATE_BOUND: f64 = 1e6;

/// A physical parameter of eq. (1), declared as [`tcipc_dynamics::parameters`] has it.
const fn physical(p: &parameters::Declared) -> Variable {
    let v = Variable::real_parameter(p.start);
    Variable {
        min: p.min,
        ..v.unit(p.unit).describe(p.description)
    }
}

/// The time derivative of state `state` (Model Exchange).
const fn derivative(
    state: &'static str,
    unit: &'static str,
    description: &'static str,
) -> Variable {
    Variable::real_local()
        .unit(unit)
        .describe(description)
        .derivative_of(state)
}

fmu::variables! {
    /// Value references of the plant's variables.
    pub mod vr {
        U1 = Variable::real_input(0.0).unit("N.m").describe("Control torque on pendulum 1"),
        U2 = Variable::real_input(0.0).unit("N.m").describe("Control torque on pendulum 2"),
        d1 = Variable::real_input(0.0).unit("rad/s2")
            .describe("Disturbance acceleration added to ddtheta1 (not in the paper)"),
        d2 = Variable::real_input(0.0).unit("rad/s2")
            .describe("Disturbance acceleration added to ddtheta2 (not in the paper)"),

        theta1 = Variable::real_output().unit("rad").describe("Angle of pendulum 1 (state x11)")
            .output_depends_on(&[]).initial_depends_on(&["theta1_0"]),
        dtheta1 = Variable::real_output().unit("rad/s")
            .describe("Angular velocity of pendulum 1 (state x12)")
            .output_depends_on(&[]).initial_depends_on(&["dtheta1_0"]),
        theta2 = Variable::real_output().unit("rad").describe("Angle of pendulum 2 (state x21)")
            .output_depends_on(&[]).initial_depends_on(&["theta2_0"]),
        dtheta2 = Variable::real_output().unit("rad/s")
            .describe("Angular velocity of pendulum 2 (state x22)")
            .output_depends_on(&[]).initial_depends_on(&["dtheta2_0"]),
        xi = Variable::real_output().unit("m").describe("Prescribed signal xi = sin(omega t)")
            .output_depends_on(&[]).initial_depends_on(&["omega"]),
        xt1 = Variable::real_output().unit("m")
            .describe("Prescribed position of cart 1, xt1 = sin(omega1 t)")
            .output_depends_on(&[]).initial_depends_on(&["omega1"]),
        xt2 = Variable::real_output().unit("m")
            .describe("Prescribed position of cart 2, xt2 = sin(omega2 t) + F")
            .output_depends_on(&[]).initial_depends_on(&["omega2", "F"]),

        der_theta1 = derivative("theta1", "rad/s", "der(theta1) = dtheta1")
            .output_depends_on(&["dtheta1"]).initial_depends_on(&["dtheta1_0"]),
        der_dtheta1 = derivative("dtheta1", "rad/s2", "der(dtheta1): eq. (1), first line")
            .output_depends_on(&["theta1", "dtheta1", "theta2", "U1", "d1"])
            .initial_depends_on(with_physical!["theta1_0", "dtheta1_0", "theta2_0", "U1", "d1"]),
        der_theta2 = derivative("theta2", "rad/s", "der(theta2) = dtheta2")
            .output_depends_on(&["dtheta2"]).initial_depends_on(&["dtheta2_0"]),
        der_dtheta2 = derivative("dtheta2", "rad/s2", "der(dtheta2): eq. (1), second line")
            .output_depends_on(&["theta1", "theta2", "dtheta2", "U2", "d2"])
            .initial_depends_on(with_physical!["theta1_0", "theta2_0", "dtheta2_0", "U2", "d2"]),

        g = physical(&parameters::G),
        M = physical(&parameters::BIG_M),
        m = physical(&parameters::M),
        l = physical(&parameters::L),
        k = physical(&parameters::K),
        omega = physical(&parameters::OMEGA),
        omega1 = physical(&parameters::OMEGA1),
        omega2 = physical(&parameters::OMEGA2),
        F = physical(&parameters::F),
        c = Variable::real_calculated_parameter().unit(parameters::C_UNIT)
            .describe(parameters::C_DESCRIPTION).initial_depends_on(&["M", "m"]),

        theta1_0 = Variable::real_parameter(0.3).unit("rad").describe("Initial theta1"),
        dtheta1_0 = Variable::real_parameter(-0.3).unit("rad/s").describe("Initial dtheta1"),
        theta2_0 = Variable::real_parameter(-0.5).unit("rad").describe("Initial theta2"),
        dtheta2_0 = Variable::real_parameter(0.5).unit("rad/s").describe("Initial dtheta2"),

        rtol = Variable::real_parameter(1e-10).tunable().unit("1").min(1e-14).max(0.1)
            .describe("Relative tolerance of the integrator's local error per step"),
        atol = Variable::real_parameter(1e-12).tunable().unit("1").min(1e-16).max(1.0)
            .describe("Absolute tolerance of the integrator's local error per step (rad, rad/s)"),
    }
}

const STATES: [u32; 4] = [vr::theta1, vr::dtheta1, vr::theta2, vr::dtheta2];
const DERIVATIVES: [u32; 4] = [
    vr::der_theta1,
    vr::der_dtheta1,
    vr::der_theta2,
    vr::der_dtheta2,
];
const INPUTS: [u32; 4] = [vr::U1, vr::U2, vr::d1, vr::d2];
const STATE_NAMES: [&str; 4] = ["theta1", "dtheta1", "theta2", "dtheta2"];
/// The physical parameters, in [`parameters::ALL`] order.
const PHYSICAL: [u32; 9] = tcipc_dynamics::physical_value_references!(vr);

/// The plant FMU: the whole simulation state, so that serde serialization is an FMU state.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    params: Params,
    co: Coefficients,
    /// Time of `x`.
    t: f64,
    /// `[theta1, dtheta1, theta2, dtheta2]` at `t`.
    x: [f64; 4],
    /// `f(t, x, u(t))` with the inputs of the step that ended at `t` (FSAL stage).
    xdot: [f64; 4],
    /// The input drive `U_i/(c m l^2) + d_i` contained in `xdot`, so that new inputs shift
    /// `xdot` without a new evaluation (inputs enter eq. (1) additively).
    w_end: [f64; 2],
    integrator: Integrator,
    /// `fmi2SetupExperiment`'s tolerance: tightens `rtol`, never loosens it, so a master's
    /// generic default (often 1e-4) cannot silently cost accuracy.
    experiment_rtol: Option<f64>,
}

/// The right-hand side of one `fmi2DoStep`: the coupling and input drive at each stage time
/// are computed once per stage in [`Stages::prepare`], so an evaluation costs two sines.
struct StepRhs<'a> {
    co: &'a Coefficients,
    values: &'a Values,
    derivatives: &'a InputDerivatives,
    /// Start of the communication step: the input derivatives' time origin.
    t_comm: f64,
    /// Whether the master gave input derivatives (else the inputs are held: `w0`).
    ramp: bool,
    w0: Vector2<f64>,
    forcing: [Forcing; 7],
    drive: [Vector2<f64>; 7],
    /// `(t, xi)` at the last stage prepared, which is `t_end` once a step lands there.
    last_xi: (f64, f64),
}

impl StepRhs<'_> {
    #[inline]
    fn drive_at(&self, t: f64) -> Vector2<f64> {
        if !self.ramp {
            return self.w0;
        }
        let dt = t - self.t_comm;
        let u = INPUTS.map(|v| self.derivatives.extrapolate(self.values, v, dt));
        self.co.drive(&u.into())
    }
}

impl Stages<4> for StepRhs<'_> {
    #[inline]
    fn prepare(&mut self, t: f64, h: f64, nodes: &[f64]) {
        // Stage 0 is the FSAL stage, given: start at 1. Repeated nodes share one sine.
        for i in 1..nodes.len() {
            if nodes[i] == nodes[i - 1] && i > 1 {
                self.forcing[i] = self.forcing[i - 1];
                self.drive[i] = self.drive[i - 1];
            } else {
                let ts = t + nodes[i] * h;
                self.forcing[i] = self.co.forcing_at(ts);
                self.drive[i] = self.drive_at(ts);
            }
        }
        if let Some(last) = nodes.len().checked_sub(1) {
            self.last_xi = (t + nodes[last] * h, self.forcing[last].xi);
        }
    }

    #[inline]
    fn eval(&mut self, stage: usize, x: &[f64; 4]) -> [f64; 4] {
        let x = State::from(*x);
        tcipc_dynamics::rhs_forced(self.co, &self.forcing[stage], &x, &self.drive[stage]).into()
    }
}

impl Plant {
    fn inputs(values: &Values) -> Input {
        INPUTS.map(|v| values.real(v)).into()
    }

    fn tolerances(&self, values: &Values) -> Tolerances {
        let rtol = values.real(vr::rtol);
        Tolerances {
            rtol: self.experiment_rtol.map_or(rtol, |t| t.min(rtol)),
            atol: values.real(vr::atol),
        }
    }

    /// Writes the outputs and the derivative locals for the current `(t, x, xdot)`.
    fn publish(&self, values: &mut Values, xi: f64) {
        for (i, &v) in STATES.iter().enumerate() {
            values.set_real(v, self.x[i]);
            values.set_real(DERIVATIVES[i], self.xdot[i]);
        }
        let (xt1, xt2) = self.co.carts(self.t);
        values.set_real(vr::xi, xi);
        values.set_real(vr::xt1, xt1);
        values.set_real(vr::xt2, xt2);
    }

    /// The integrator's counters (for benchmarks and tests).
    #[must_use]
    pub fn stats(&self) -> integrator::Stats {
        self.integrator.stats
    }

    /// Chooses which Runge-Kutta pairs the integrator may use (default: the cheaper per step).
    pub fn set_policy(&mut self, policy: Policy) {
        self.integrator.policy = policy;
    }
}

impl Model for Plant {
    const INFO: ModelInfo = ModelInfo {
        author: "tcipc contributors",
        version: env!("CARGO_PKG_VERSION"),
        license: "MIT OR Apache-2.0",
        capabilities: Capabilities {
            can_interpolate_inputs: true,
            max_output_derivative_order: 1,
            provides_directional_derivative: true,
            model_exchange: true,
        },
        ..ModelInfo::new(
            "TcipcPlant",
            "Two connected inverted pendulums on carts (eq. 1), integrated \
             by an adaptive embedded Runge-Kutta pair inside each communication step",
            DefaultExperiment::new(0.0, 10.0, 1e-3),
        )
    };

    fn variables() -> &'static [Variable] {
        &vr::VARIABLES
    }

    fn new() -> Self {
        let params = Params::PAPER;
        Self {
            params,
            co: Coefficients::new(&params),
            t: 0.0,
            x: [0.0; 4],
            xdot: [0.0; 4],
            w_end: [0.0; 2],
            integrator: Integrator::new(Policy::Auto),
            experiment_rtol: None,
        }
    }

    fn setup_experiment(&mut self, tolerance: Option<f64>) {
        self.experiment_rtol = tolerance;
    }

    fn initialize(&mut self, values: &mut Values, t0: f64) -> ModelResult {
        self.params = Params::from_array(PHYSICAL.map(|v| values.real(v)));
        self.co = Coefficients::new(&self.params);
        values.set_real(vr::c, self.params.c());
        self.t = t0;
        self.x = [vr::theta1_0, vr::dtheta1_0, vr::theta2_0, vr::dtheta2_0].map(|v| values.real(v));
        let u = Self::inputs(values);
        self.xdot = tcipc_dynamics::rhs(&self.co, t0, &self.x.into(), &u).into();
        self.w_end = self.co.drive(&u).into();
        self.integrator.restart();
        self.publish(values, self.co.signals(t0).xi);
        Ok(())
    }

    fn validate(&self, values: &Values) -> ModelResult {
        if let Some((p, value)) = parameters::first_outside(PHYSICAL.map(|v| values.real(v))) {
            return Err(ModelError::Error(format!(
                "parameter {} must be in {} but was {value}",
                p.name,
                p.range_text()
            )));
        }
        for (v, name) in [(vr::rtol, "rtol"), (vr::atol, "atol")] {
            let value = values.real(v);
            if value.is_nan() || value <= 0.0 {
                return Err(ModelError::Error(format!(
                    "parameter {name} must be > 0 but was {value}"
                )));
            }
        }
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, step: &Step) -> ModelResult {
        let t_end = step.time + step.step_size;
        let u0 = Self::inputs(values);
        let w0 = self.co.drive(&u0);
        // Exactly zero derivatives extrapolate to the same value: then the inputs are held.
        let ramp = step.input_derivatives.given()
            && INPUTS
                .iter()
                .zip(&u0)
                .any(|(&v, u)| step.input_derivatives.extrapolate(values, v, 1.0) != *u);
        let mut k1 = self.xdot;
        if (step.time - self.t).abs() <= 1e-12 * (1.0 + step.time.abs()) {
            // FSAL: only the input drive changed since `xdot` was computed.
            k1[1] += w0[0] - self.w_end[0];
            k1[3] += w0[1] - self.w_end[1];
        } else {
            // The master moved time without us (not FMI-conformant, but cheap to survive).
            k1 = tcipc_dynamics::rhs(&self.co, step.time, &self.x.into(), &u0).into();
        }
        let mut p = Point {
            t: step.time,
            x: self.x,
            f: k1,
        };
        let tol = self.tolerances(values);
        let mut rhs = StepRhs {
            co: &self.co,
            values,
            derivatives: step.input_derivatives,
            t_comm: step.time,
            ramp,
            w0,
            forcing: [Forcing::default(); 7],
            drive: [Vector2::zeros(); 7],
            last_xi: (f64::NAN, 0.0),
        };
        let result = self
            .integrator
            .advance(&mut rhs, &mut p, t_end, &tol, STATE_BOUND);
        let t = p.t;
        let w_end = rhs.drive_at(t);
        // The last stage of the last accepted step is at `t` (to rounding): reuse its sine.
        let xi = if (rhs.last_xi.0 - t).abs() <= 4.0 * f64::EPSILON * t.abs().max(1.0) {
            rhs.last_xi.1
        } else {
            self.co.signals(t).xi
        };
        self.t = t;
        self.x = p.x;
        self.xdot = p.f;
        self.w_end = w_end.into();
        match result {
            Ok(()) => {
                self.publish(values, xi);
                Ok(())
            }
            Err(failure) => {
                self.publish(values, self.co.signals(t).xi);
                let message = match failure {
                    Failure::Diverged {
                        time,
                        component,
                        value,
                    } => format!(
                        "the state diverged: {} would reach {value:.4e} in the step after \
                         t = {time} (bound |x| <= {STATE_BOUND:e}); the state is left at t = {time}",
                        STATE_NAMES[component]
                    ),
                    Failure::StepSizeUnderflow { time, step } => format!(
                        "step size underflow: the error control asked for a step of {step:e} s \
                         at t = {time}; the state is left at t = {time}"
                    ),
                    Failure::TooManySteps { time } => format!(
                        "{MAX_STEPS} internal steps did not reach the end of the communication \
                         step ({} s): take shorter communication steps or looser tolerances; \
                         the state is left at t = {time}",
                        step.step_size
                    ),
                };
                Err(ModelError::Discard {
                    message,
                    last_successful_time: t,
                })
            }
        }
    }

    /// Model Exchange: eq. (1) at `(t, x, u)` from the states and inputs a solver set; the
    /// prescribed signals are functions of `t`.
    fn evaluate(&mut self, values: &mut Values, t: f64) -> ModelResult {
        let u = Self::inputs(values);
        self.t = t;
        self.x = STATES.map(|v| values.real(v));
        self.xdot = tcipc_dynamics::rhs(&self.co, t, &self.x.into(), &u).into();
        self.w_end = self.co.drive(&u).into();
        self.publish(values, self.co.signals(t).xi);
        Ok(())
    }

    fn output_derivative(&self, values: &Values, vr: u32, order: u32) -> ModelResult<f64> {
        if order != 1 {
            return Err(ModelError::Error(format!(
                "output derivatives of order 1 are provided, not {order}"
            )));
        }
        let co = &self.co;
        Ok(match vr {
            vr::theta1 => values.real(vr::dtheta1),
            vr::dtheta1 => self.xdot[1],
            vr::theta2 => values.real(vr::dtheta2),
            vr::dtheta2 => self.xdot[3],
            vr::xi => co.omega * (co.omega * self.t).cos(),
            vr::xt1 => co.omega1 * (co.omega1 * self.t).cos(),
            vr::xt2 => co.omega2 * (co.omega2 * self.t).cos(),
            _ => {
                return Err(ModelError::Error(format!(
                    "value reference {vr} is not an output of TcipcPlant"
                )))
            }
        })
    }

    fn partial_derivative(&self, values: &Values, unknown: u32, known: u32) -> ModelResult<f64> {
        let column = STATES
            .iter()
            .position(|&v| v == known)
            .map(|j| (false, j))
            .or_else(|| INPUTS.iter().position(|&v| v == known).map(|j| (true, j)))
            .ok_or_else(|| {
                ModelError::Error(format!(
                    "directional derivatives are with respect to the states and inputs; \
                     value reference {known} is neither"
                ))
            })?;
        if let Some(i) = DERIVATIVES.iter().position(|&v| v == unknown) {
            let x = STATES.map(|v| values.real(v)).into();
            let (dx, du) = tcipc_dynamics::jacobian(&self.co, values.real(vr::xi), &x);
            return Ok(match column {
                (false, j) => dx[(i, j)],
                (true, j) => du[(i, j)],
            });
        }
        if let Some(i) = STATES.iter().position(|&v| v == unknown) {
            // An output that is a state: the identity on states, no feedthrough of inputs.
            return Ok(if column == (false, i) { 1.0 } else { 0.0 });
        }
        if [vr::xi, vr::xt1, vr::xt2].contains(&unknown) {
            return Ok(0.0);
        }
        Err(ModelError::Error(format!(
            "value reference {unknown} is not an output or state derivative of TcipcPlant"
        )))
    }
}

#[cfg(test)]
mod tests;
