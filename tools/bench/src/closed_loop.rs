//! The paper's closed loop (docs/model.md scenario: paper parameters and initial state, FTSMC with
//! the consistent exponents, references 0, `t` from 0 to 10 s, h = 1e-4, so 100,000
//! communication steps) in the Gauss-Seidel order of docs/model.md "Co-simulation semantics":
//!
//! ```text
//! initialization mode: y(t0) = plant outputs; controller inputs <- y(t0); U(t0) = controller
//!                      outputs; plant inputs <- U(t0)
//! for n in 0..N, t_n = n h:
//!     plant.doStep(t_n, h)          U(t_n) held over the step
//!     y = plant.getReal(theta1, dtheta1, theta2, dtheta2)
//!     controller.setReal(theta1, dtheta1, theta2, dtheta2 <- y)
//!     controller.doStep(t_n, h)     the inputs are the sample at t_{n+1}
//!     U = controller.getReal(U1, U2)
//!     plant.setReal(U1, U2 <- U)
//! ```
//!
//! Six calls per communication step, both FMUs stepped once. The references `yr, dyr, ddyr`
//! and the disturbances `d1, d2` stay at their start values (0), as in the paper.
//! `scripts/bench_fmpy.py` runs the same loop through fmpy.

use fmu::{InputDerivatives, Model, Step, Values};
use fmu_host::{Functions, Instance, Library};
use ftsmc_controller::{vars::vr as cvr, Controller};
use tcipc_plant::{vr as pvr, Plant};

/// The paper scenario's communication step.
pub const H: f64 = 1e-4;
/// Communication steps of the paper scenario (10 s at [`H`]).
pub const STEPS: usize = 100_000;

/// The measurements, as plant outputs.
pub const PLANT_MEASUREMENTS: [u32; 4] = [pvr::theta1, pvr::dtheta1, pvr::theta2, pvr::dtheta2];
/// The measurements, as controller inputs.
pub const CONTROLLER_MEASUREMENTS: [u32; 4] =
    [cvr::theta1, cvr::dtheta1, cvr::theta2, cvr::dtheta2];
/// The control, as controller outputs.
pub const CONTROLLER_U: [u32; 2] = [cvr::U1, cvr::U2];
/// The control, as plant inputs.
pub const PLANT_U: [u32; 2] = [pvr::U1, pvr::U2];

/// Every output of the plant (one `fmi2GetReal` of all outputs).
pub const PLANT_OUTPUTS: [u32; 7] = [
    pvr::theta1,
    pvr::dtheta1,
    pvr::theta2,
    pvr::dtheta2,
    pvr::xi,
    pvr::xt1,
    pvr::xt2,
];
/// Every input of the plant.
pub const PLANT_INPUTS: [u32; 4] = [pvr::U1, pvr::U2, pvr::d1, pvr::d2];
/// Every output of the controller.
pub const CONTROLLER_OUTPUTS: [u32; 8] = [
    cvr::U1,
    cvr::U2,
    cvr::S1,
    cvr::S2,
    cvr::e1,
    cvr::e2,
    cvr::de1,
    cvr::de2,
];
/// Every input of the controller.
pub const CONTROLLER_INPUTS: [u32; 10] = [
    cvr::theta1,
    cvr::dtheta1,
    cvr::theta2,
    cvr::dtheta2,
    cvr::yr1,
    cvr::dyr1,
    cvr::ddyr1,
    cvr::yr2,
    cvr::dyr2,
    cvr::ddyr2,
];

/// The paper's closed loop on the model crates' Rust API: [`Model::initialize`] and
/// [`Model::do_step`] on the layer's [`Values`], no FMI layer in between (the floor).
pub struct Direct {
    pub plant: Plant,
    pub plant_values: Values,
    pub controller: Controller,
    pub controller_values: Values,
    derivatives: InputDerivatives,
    /// Communication steps taken.
    pub n: usize,
}

impl Direct {
    /// Both models initialized as a master's initialization mode leaves them (the plant's
    /// outputs at t0 on the controller, `U(t0)` on the plant, each model initialized again on
    /// leaving initialization mode, as the layer does).
    ///
    /// # Panics
    /// If a model refuses its start values (a bug).
    #[must_use]
    pub fn new() -> Self {
        Self::with_plant_values(Values::from_start(&pvr::VARIABLES))
    }

    /// As [`new`](Self::new), with the plant's integrator tolerances `rtol`, `atol`.
    #[must_use]
    pub fn with_plant_tolerances(rtol: f64, atol: f64) -> Self {
        let mut values = Values::from_start(&pvr::VARIABLES);
        values.set_real(pvr::rtol, rtol);
        values.set_real(pvr::atol, atol);
        Self::with_plant_values(values)
    }

    fn with_plant_values(plant_values: Values) -> Self {
        let mut s = Self {
            plant: Plant::new(),
            plant_values,
            controller: Controller::new(),
            controller_values: Values::from_start(&cvr::VARIABLES),
            derivatives: InputDerivatives::new(pvr::VARIABLES.len()),
            n: 0,
        };
        s.plant.initialize(&mut s.plant_values, 0.0).unwrap();
        s.measure();
        s.controller
            .initialize(&mut s.controller_values, 0.0)
            .unwrap();
        s.actuate();
        s.plant.initialize(&mut s.plant_values, 0.0).unwrap();
        s.plant.validate(&s.plant_values).unwrap();
        s.controller
            .initialize(&mut s.controller_values, 0.0)
            .unwrap();
        s.controller.validate(&s.controller_values).unwrap();
        s
    }

    fn measure(&mut self) {
        measure(&self.plant_values, &mut self.controller_values);
    }

    fn actuate(&mut self) {
        actuate(&self.controller_values, &mut self.plant_values);
    }

    /// `steps` more communication steps of size `h`.
    ///
    /// # Errors
    /// When a model fails a step.
    #[inline]
    pub fn run(&mut self, steps: usize, h: f64) -> Result<(), String> {
        for _ in 0..steps {
            let step = Step {
                time: self.n as f64 * h,
                step_size: h,
                input_derivatives: &self.derivatives,
            };
            self.plant
                .do_step(&mut self.plant_values, &step)
                .map_err(|e| format!("plant: {e:?}"))?;
            measure(&self.plant_values, &mut self.controller_values);
            self.controller
                .do_step(&mut self.controller_values, &step)
                .map_err(|e| format!("controller: {e:?}"))?;
            actuate(&self.controller_values, &mut self.plant_values);
            self.n += 1;
        }
        Ok(())
    }

    /// The plant's state `[theta1, dtheta1, theta2, dtheta2]` at the current point.
    #[must_use]
    pub fn state(&self) -> [f64; 4] {
        PLANT_MEASUREMENTS.map(|v| self.plant_values.real(v))
    }
}

/// The plant's measurements onto the controller's inputs.
#[inline]
fn measure(plant: &Values, controller: &mut Values) {
    for (p, c) in PLANT_MEASUREMENTS.iter().zip(CONTROLLER_MEASUREMENTS) {
        controller.set_real(c, plant.real(*p));
    }
}

/// The controller's `U` onto the plant's inputs.
#[inline]
fn actuate(controller: &Values, plant: &mut Values) {
    for (c, p) in CONTROLLER_U.iter().zip(PLANT_U) {
        plant.set_real(p, controller.real(*c));
    }
}

impl Default for Direct {
    fn default() -> Self {
        Self::new()
    }
}

/// Where an FMU's C functions come from.
pub enum Source {
    /// Its shared library.
    Loaded(Box<Library>),
    /// The layer's generic functions, in process.
    InProcess(&'static Functions),
}

impl Source {
    #[must_use]
    pub fn functions(&self) -> &Functions {
        match self {
            Self::Loaded(library) => library.functions(),
            Self::InProcess(functions) => functions,
        }
    }
}

/// The two FMUs' C functions: each loaded from its shared library, or in process.
pub struct Pair {
    pub plant: Source,
    pub controller: Source,
}

impl Pair {
    /// The packaged libraries (see [`crate::library_path`]).
    ///
    /// # Errors
    /// When a library cannot be loaded.
    pub fn load() -> Result<Self, String> {
        Ok(Self {
            plant: Source::Loaded(Box::new(Library::load(&crate::library_path(
                "tcipc_plant_fmu",
            ))?)),
            controller: Source::Loaded(Box::new(Library::load(&crate::library_path(
                "ftsmc_controller_fmu",
            ))?)),
        })
    }

    /// The layer's generic functions, in process.
    #[must_use]
    pub fn in_process() -> Self {
        Self {
            plant: Source::InProcess(Functions::in_process::<Plant>()),
            controller: Source::InProcess(Functions::in_process::<Controller>()),
        }
    }
}

/// The paper's closed loop through the FMUs' C functions, as a Rust master runs it.
pub struct Master<'a> {
    pub plant: Instance<'a>,
    pub controller: Instance<'a>,
    /// Communication steps taken.
    pub n: usize,
    y: [f64; 4],
    u: [f64; 2],
}

impl<'a> Master<'a> {
    /// Both FMUs instantiated (logging off, no logger) and through initialization mode, up to
    /// `stop` (the experiment's stop time, if any).
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn new(pair: &'a Pair, stop: Option<f64>) -> Result<Self, String> {
        let instance = |source: &'a Source, name: &str, guid: String| {
            Instance::new(source.functions(), name, &guid, None, false)
        };
        let plant = instance(&pair.plant, "plant", fmu::xml::guid::<Plant>())?;
        let controller = instance(
            &pair.controller,
            "controller",
            fmu::xml::guid::<Controller>(),
        )?;
        plant.try_setup(0.0, stop)?;
        controller.try_setup(0.0, stop)?;
        let mut y = [0.0; 4];
        let mut u = [0.0; 2];
        plant.try_get_reals_into(&PLANT_MEASUREMENTS, &mut y)?;
        controller.try_set_reals(&CONTROLLER_MEASUREMENTS, &y)?;
        controller.try_get_reals_into(&CONTROLLER_U, &mut u)?;
        plant.try_set_reals(&PLANT_U, &u)?;
        plant.try_exit()?;
        controller.try_exit()?;
        Ok(Self {
            plant,
            controller,
            n: 0,
            y,
            u,
        })
    }

    /// `steps` more communication steps of size `h`.
    ///
    /// # Errors
    /// When a call does not return `fmi2OK`.
    #[inline]
    pub fn run(&mut self, steps: usize, h: f64) -> Result<(), String> {
        let (p, c) = (&self.plant, &self.controller);
        for _ in 0..steps {
            let t = self.n as f64 * h;
            let status = p.do_step(t, h)
                | p.get_reals_into(&PLANT_MEASUREMENTS, &mut self.y)
                | c.set_reals(&CONTROLLER_MEASUREMENTS, &self.y)
                | c.do_step(t, h)
                | c.get_reals_into(&CONTROLLER_U, &mut self.u)
                | p.set_reals(&PLANT_U, &self.u);
            if status != fmu::c::fmi2Status_fmi2OK {
                return Err(format!(
                    "a call of communication step {} (t = {t}) did not return fmi2OK",
                    self.n
                ));
            }
            self.n += 1;
        }
        Ok(())
    }

    /// The plant's state as last read, `[theta1, dtheta1, theta2, dtheta2]`.
    #[must_use]
    pub fn state(&self) -> [f64; 4] {
        self.y
    }
}
