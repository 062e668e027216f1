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
//! Six calls per communication step, both FMUs stepped once; through FMI 2.0 (`fmi2DoStep`,
//! `fmi2GetReal`, `fmi2SetReal`) or FMI 3.0 (`fmi3DoStep`, `fmi3GetFloat64`, `fmi3SetFloat64`):
//! [`Master`] is generic over the version's instance ([`Slave`]). The references `yr, dyr, ddyr`
//! and the disturbances `d1, d2` stay at their start values (0), as in the paper.
//! `scripts/bench_fmpy.py` runs the same loop through fmpy.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{Fmi3Error, Fmi3Res};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};
use fmu::{InputDerivatives, Model, Step, Values};
use fmu_host::{Functions, Functions3, Instance, Instance3, Sink};
use ftsmc_controller::{vars::vr as cvr, Controller};
use std::ffi::{CStr, CString};
use std::fmt::Display;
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

/// An FMU's C functions in process: the layer's generic functions (what the exports forward
/// to), through [`fmu_host`]: rust-fmi's importer loads only shared libraries.
pub struct Source(&'static Functions, &'static Functions3);

impl Source {
    /// The layer's generic functions of `M`, in process.
    #[must_use]
    pub fn in_process<M: Model>() -> Self {
        Self(Functions::in_process::<M>(), Functions3::in_process::<M>())
    }
}

/// The two FMUs' C functions in process.
pub struct Pair {
    pub plant: Source,
    pub controller: Source,
}

impl Pair {
    #[must_use]
    pub fn in_process() -> Self {
        Self {
            plant: Source::in_process::<Plant>(),
            controller: Source::in_process::<Controller>(),
        }
    }
}

/// The two packaged FMUs as rust-fmi's importer (`fmi` crate) loads them, as FMI 2.0 and as
/// FMI 3.0 FMUs: each an FMU folder of its committed model description and its shared library
/// ([`crate::library_path`]), which the importer `dlopen`s.
pub struct Imports {
    pub plant: Fmi2Import,
    pub controller: Fmi2Import,
    pub plant3: Fmi3Import,
    pub controller3: Fmi3Import,
}

impl Imports {
    /// # Errors
    /// When a library or a model description is missing or the importer refuses it.
    pub fn load() -> Result<Self, String> {
        const PLANT: (&str, &str) = ("TcipcPlant", "tcipc_plant_fmu");
        const CONTROLLER: (&str, &str) = ("FtsmcController", "ftsmc_controller_fmu");
        Ok(Self {
            plant: import(PLANT, "", "linux64")?,
            controller: import(CONTROLLER, "", "linux64")?,
            plant3: import(PLANT, "fmi3", "x86_64-linux")?,
            controller3: import(CONTROLLER, "fmi3", "x86_64-linux")?,
        })
    }
}

/// The FMU `id` (its library `lib`) for importer `I`, in a temporary folder: the committed
/// `modelDescription/<xml_dir>/<id>.xml` and `binaries/<platform>/<id>.so`.
fn import<I: FmiImport>(
    (id, lib): (&str, &str),
    xml_dir: &str,
    platform: &str,
) -> Result<I, String> {
    let xml = crate::workspace_root()
        .join("modelDescription")
        .join(xml_dir)
        .join(format!("{id}.xml"));
    let description =
        std::fs::read_to_string(&xml).map_err(|e| format!("{}: {e}", xml.display()))?;
    let dir = tempfile::Builder::new()
        .prefix("bench-fmu")
        .tempdir()
        .map_err(|e| e.to_string())?;
    let binaries = dir.path().join("binaries").join(platform);
    std::fs::create_dir_all(&binaries).map_err(|e| e.to_string())?;
    let library = crate::library_path(lib);
    std::fs::copy(&library, binaries.join(format!("{id}.so")))
        .map_err(|e| format!("{}: {e} (build it with scripts/package)", library.display()))?;
    I::new(dir, &description).map_err(|e| format!("{id}: {e}"))
}

/// The calls of a communication step, by FMI version and importer: an FMI 2.0 [`Instance`] or
/// an FMI 3.0 [`Instance3`] of one FMU in process, or rust-fmi's FMI 2.0 and FMI 3.0
/// Co-Simulation instances of a shared library. The statuses are the C ones (the same numbers
/// in both versions; rust-fmi's results map back to them).
pub trait Slave<'a>: Sized {
    /// Where an instance comes from.
    type Source: 'a;
    /// The version, for messages.
    const FMI: &'static str;
    /// The GUID or instantiation token of `M`.
    fn token<M: Model>() -> CString;
    /// A Co-Simulation instance from `source` for `token`, debug logging off, logging into
    /// `sink` (`None`: no logger); nothing allocated by the host.
    ///
    /// # Errors
    /// When the FMU refuses, or `source` lacks the version.
    fn instantiate(
        source: &'a Self::Source,
        name: &CStr,
        token: &CStr,
        sink: Option<Box<Sink>>,
    ) -> Result<Self, String>;
    /// Into Initialization Mode, from time 0 up to `stop` (FMI 2.0: with `fmi2SetupExperiment`).
    ///
    /// # Errors
    /// When a call is not OK.
    fn enter(&mut self, stop: Option<f64>) -> Result<(), String>;
    /// # Errors
    /// When the call is not OK.
    fn exit(&mut self) -> Result<(), String>;
    fn do_step(&mut self, t: f64, h: f64) -> u32;
    fn get_into(&mut self, vr: &[u32], out: &mut [f64]) -> u32;
    fn set(&mut self, vr: &[u32], values: &[f64]) -> u32;
    /// Frees the instance, handing back its sink.
    fn free(self) -> Option<Box<Sink>>;
}

/// `Slave` for an instance type: its version's name and token, its table in the source, the
/// function that enters Initialization Mode and the call that exits it, its get and set of reals.
macro_rules! slave {
    ($ty:ident, $fmi:literal, $($token:ident)::+, $table:tt, $enter:ident, $exit:ident,
     $get:ident, $set:ident) => {
        impl<'a> Slave<'a> for $ty<'a> {
            type Source = Source;
            const FMI: &'static str = $fmi;
            fn token<M: Model>() -> CString {
                CString::new($($token)::+::<M>()).unwrap_or_default()
            }
            fn instantiate(
                source: &'a Source,
                name: &CStr,
                token: &CStr,
                sink: Option<Box<Sink>>,
            ) -> Result<Self, String> {
                $ty::co_simulation(source.$table, name, token, sink, false)
                    .map_err(|records| format!("{} refused: {records:?}", $fmi))
            }
            fn enter(&mut self, stop: Option<f64>) -> Result<(), String> {
                $enter(self, stop)
            }
            fn exit(&mut self) -> Result<(), String> {
                ok(self.$exit(), stringify!($exit))
            }
            #[inline]
            fn do_step(&mut self, t: f64, h: f64) -> u32 {
                $ty::do_step(self, t, h)
            }
            #[inline]
            fn get_into(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
                self.$get(vr, out)
            }
            #[inline]
            fn set(&mut self, vr: &[u32], values: &[f64]) -> u32 {
                self.$set(vr, values)
            }
            fn free(self) -> Option<Box<Sink>> {
                $ty::free(self)
            }
        }
    };
}

slave! { Instance, "FMI 2.0", fmu::xml::guid, 0, enter2, fmi2ExitInitializationMode,
get_reals_into, set_reals }
slave! { Instance3, "FMI 3.0", fmu::xml::instantiation_token, 1, enter3,
fmi3ExitInitializationMode, get_float64_into, set_float64 }

/// `Ok` for an OK status, else `what` and the status.
fn ok(status: u32, what: &str) -> Result<(), String> {
    (status == 0)
        .then_some(())
        .ok_or_else(|| format!("{what} returned status {status}"))
}

/// `fmi2SetupExperiment` without tolerance from time 0 up to `stop`, then
/// `fmi2EnterInitializationMode`.
fn enter2(i: &Instance, stop: Option<f64>) -> Result<(), String> {
    ok(i.setup(0.0, stop), "fmi2SetupExperiment")?;
    ok(
        i.fmi2EnterInitializationMode(),
        "fmi2EnterInitializationMode",
    )
}

/// `fmi3EnterInitializationMode` without tolerance from time 0 up to `stop`.
fn enter3(i: &Instance3, stop: Option<f64>) -> Result<(), String> {
    let (defined, stop) = (stop.is_some(), stop.unwrap_or(0.0));
    let status = i.fmi3EnterInitializationMode(false, 0.0, 0.0, defined, stop);
    ok(status, "fmi3EnterInitializationMode")
}

/// rust-fmi's FMI 2.0 result as the C status (`fmi2OK`, `fmi2Warning`, else `fmi2Error`: the
/// master only asks for OK).
#[inline]
fn fmi2_status(r: Result<Fmi2Res, Fmi2Error>) -> u32 {
    match r {
        Ok(Fmi2Res::OK) => fmu::c::fmi2Status_fmi2OK,
        Ok(_) => fmu::c::fmi2Status_fmi2Warning,
        Err(_) => fmu::c::fmi2Status_fmi2Error,
    }
}

/// The same for FMI 3.0.
#[inline]
fn fmi3_status(r: Result<Fmi3Res, Fmi3Error>) -> u32 {
    match r {
        Ok(Fmi3Res::OK) => fmu::c::fmi2Status_fmi2OK,
        Ok(_) => fmu::c::fmi2Status_fmi2Warning,
        Err(_) => fmu::c::fmi2Status_fmi2Error,
    }
}

/// What differs between rust-fmi's FMI 2.0 and FMI 3.0 Co-Simulation instances: the rest of
/// [`Slave`] they share through rust-fmi's version-neutral [`FmiInstance`].
pub trait RustFmi: FmiInstance + Sized {
    type Import;
    /// The version, for messages.
    const FMI: &'static str;
    /// What the version's function names start with (`fmi2`, `fmi3`).
    const PREFIX: &'static str;
    /// A Co-Simulation instance, not visible, debug logging off.
    ///
    /// # Errors
    /// When the FMU refuses.
    fn instantiate_cs(source: &Self::Import, name: &str) -> Result<Self, String>;
    fn step(&mut self, t: f64, h: f64) -> u32;
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32;
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32;
}

/// rust-fmi's instances take the GUID or token from the model description and give their own
/// logger, which is never called with logging off: no sink.
impl<'a, I: RustFmi> Slave<'a> for I
where
    I::Import: 'a,
    <I::Status as FmiStatus>::Err: Display,
{
    type Source = I::Import;
    const FMI: &'static str = <I as RustFmi>::FMI;
    fn token<M: Model>() -> CString {
        CString::default()
    }
    fn instantiate(
        source: &'a I::Import,
        name: &CStr,
        _token: &CStr,
        _sink: Option<Box<Sink>>,
    ) -> Result<Self, String> {
        I::instantiate_cs(source, name.to_str().map_err(|e| e.to_string())?)
    }
    fn enter(&mut self, stop: Option<f64>) -> Result<(), String> {
        FmiInstance::enter_initialization_mode(self, None, 0.0, stop)
            .map(drop)
            .map_err(|e| format!("{}EnterInitializationMode: {e}", I::PREFIX))
    }
    fn exit(&mut self) -> Result<(), String> {
        FmiInstance::exit_initialization_mode(self)
            .map(drop)
            .map_err(|e| format!("{}ExitInitializationMode: {e}", I::PREFIX))
    }
    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> u32 {
        self.step(t, h)
    }
    #[inline]
    fn get_into(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
        self.get_reals(vr, out)
    }
    #[inline]
    fn set(&mut self, vr: &[u32], values: &[f64]) -> u32 {
        self.set_reals(vr, values)
    }
    fn free(self) -> Option<Box<Sink>> {
        None
    }
}

impl RustFmi for fmi::fmi2::instance::InstanceCS {
    type Import = Fmi2Import;
    const FMI: &'static str = "FMI 2.0 (rust-fmi)";
    const PREFIX: &'static str = "fmi2";
    fn instantiate_cs(source: &Fmi2Import, name: &str) -> Result<Self, String> {
        source
            .instantiate_cs(name, false, false)
            .map_err(|e| format!("fmi2Instantiate: {e}"))
    }
    #[inline]
    fn step(&mut self, t: f64, h: f64) -> u32 {
        fmi2_status(fmi::fmi2::instance::CoSimulation::do_step(self, t, h, true))
    }
    #[inline]
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
        fmi2_status(fmi::fmi2::instance::Common::get_real(self, vr, out))
    }
    #[inline]
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32 {
        fmi2_status(fmi::fmi2::instance::Common::set_real(self, vr, values))
    }
}

impl RustFmi for fmi::fmi3::instance::InstanceCS {
    type Import = Fmi3Import;
    const FMI: &'static str = "FMI 3.0 (rust-fmi)";
    const PREFIX: &'static str = "fmi3";
    fn instantiate_cs(source: &Fmi3Import, name: &str) -> Result<Self, String> {
        fmi::fmi3::Fmi3Model::instantiate_cs(source, name, false, false, false, false, &[])
            .map_err(|e| format!("fmi3InstantiateCoSimulation: {e}"))
    }
    #[inline]
    fn step(&mut self, t: f64, h: f64) -> u32 {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        fmi3_status(fmi::fmi3::CoSimulation::do_step(
            self,
            t,
            h,
            true,
            &mut event,
            &mut terminate,
            &mut early,
            &mut last,
        ))
    }
    #[inline]
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> u32 {
        fmi3_status(fmi::fmi3::GetSet::get_float64(self, vr, out))
    }
    #[inline]
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> u32 {
        fmi3_status(fmi::fmi3::GetSet::set_float64(self, vr, values))
    }
}

/// The paper's closed loop through the FMUs' C functions, as a Rust master runs it: in process
/// through FMI 2.0 ([`Master::new`]) or FMI 3.0 ([`Master::new3`]), or the shared libraries
/// through rust-fmi ([`Master::imported`], [`Master::imported3`]).
pub struct Master<'a, I = Instance<'a>> {
    pub plant: I,
    pub controller: I,
    /// Communication steps taken.
    pub n: usize,
    y: [f64; 4],
    u: [f64; 2],
    _source: std::marker::PhantomData<&'a ()>,
}

impl<'a> Master<'a> {
    /// Both FMUs instantiated for FMI 2.0 (logging off, no logger) and through initialization
    /// mode, up to `stop` (the experiment's stop time, if any).
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn new(pair: &'a Pair, stop: Option<f64>) -> Result<Self, String> {
        Self::start(&pair.plant, &pair.controller, stop)
    }
}

impl<'a> Master<'a, Instance3<'a>> {
    /// As [`Master::new`], through FMI 3.0.
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn new3(pair: &'a Pair, stop: Option<f64>) -> Result<Self, String> {
        Self::start(&pair.plant, &pair.controller, stop)
    }
}

impl<'a> Master<'a, fmi::fmi2::instance::InstanceCS> {
    /// As [`Master::new`], the shared libraries through rust-fmi's FMI 2.0 importer.
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn imported(imports: &'a Imports, stop: Option<f64>) -> Result<Self, String> {
        Self::start(&imports.plant, &imports.controller, stop)
    }
}

impl<'a> Master<'a, fmi::fmi3::instance::InstanceCS> {
    /// As [`Master::new`], the shared libraries through rust-fmi's FMI 3.0 importer.
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn imported3(imports: &'a Imports, stop: Option<f64>) -> Result<Self, String> {
        Self::start(&imports.plant3, &imports.controller3, stop)
    }
}

impl<'a, I: Slave<'a>> Master<'a, I> {
    /// Both FMUs instantiated (logging off, no logger) and through initialization mode.
    ///
    /// # Errors
    /// When an FMU refuses a call.
    pub fn start(
        plant: &'a I::Source,
        controller: &'a I::Source,
        stop: Option<f64>,
    ) -> Result<Self, String> {
        let mut plant = I::instantiate(plant, c"plant", &I::token::<Plant>(), None)?;
        let mut controller =
            I::instantiate(controller, c"controller", &I::token::<Controller>(), None)?;
        plant.enter(stop)?;
        controller.enter(stop)?;
        let mut y = [0.0; 4];
        let mut u = [0.0; 2];
        let ok = |status: u32, what: &str| {
            (status == fmu::c::fmi2Status_fmi2OK)
                .then_some(())
                .ok_or(format!("{} {what}: status {status}", I::FMI))
        };
        ok(plant.get_into(&PLANT_MEASUREMENTS, &mut y), "get")?;
        ok(controller.set(&CONTROLLER_MEASUREMENTS, &y), "set")?;
        ok(controller.get_into(&CONTROLLER_U, &mut u), "get")?;
        ok(plant.set(&PLANT_U, &u), "set")?;
        plant.exit()?;
        controller.exit()?;
        Ok(Self {
            plant,
            controller,
            n: 0,
            y,
            u,
            _source: std::marker::PhantomData,
        })
    }

    /// `steps` more communication steps of size `h`.
    ///
    /// # Errors
    /// When a call does not return OK.
    #[inline]
    pub fn run(&mut self, steps: usize, h: f64) -> Result<(), String> {
        let (p, c) = (&mut self.plant, &mut self.controller);
        for _ in 0..steps {
            let t = self.n as f64 * h;
            let status = p.do_step(t, h)
                | p.get_into(&PLANT_MEASUREMENTS, &mut self.y)
                | c.set(&CONTROLLER_MEASUREMENTS, &self.y)
                | c.do_step(t, h)
                | c.get_into(&CONTROLLER_U, &mut self.u)
                | p.set(&PLANT_U, &self.u);
            if status != fmu::c::fmi2Status_fmi2OK {
                return Err(format!(
                    "{}: a call of communication step {} (t = {t}) did not return OK",
                    I::FMI,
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
