//! An FMU's C functions as a master calls them: a table of function pointers, either resolved
//! from a shared library (`libloading`, the way fmpy or any C master loads an FMU) or taken
//! from the layer's generic functions in this process, and an instance that frees itself.

use fmu::c::*;
use fmu::Model;
use std::ffi::CString;
use std::path::Path;

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
type FreeInstance = unsafe extern "C" fn(fmi2Component);
type SetupExperiment = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
type ModeChange = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
type DoStep = unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
type GetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *mut fmi2Real,
) -> fmi2Status;
type SetReal = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
) -> fmi2Status;

/// The C functions a co-simulation master needs for a closed loop.
pub struct Functions {
    /// Keeps the shared library loaded while the pointers are in use (`None` in process).
    _library: Option<libloading::Library>,
    instantiate: Instantiate,
    free_instance: FreeInstance,
    setup_experiment: SetupExperiment,
    enter_initialization_mode: ModeChange,
    exit_initialization_mode: ModeChange,
    do_step: DoStep,
    get_real: GetReal,
    set_real: SetReal,
}

impl Functions {
    /// Loads the shared library at `path` and resolves the functions by their FMI names.
    ///
    /// # Errors
    /// When the library cannot be loaded or lacks a function.
    pub fn load(path: &Path) -> Result<Self, String> {
        // SAFETY: loading an FMU runs its initializers; ours (Rust cdylibs) have none that
        // matter. The symbols are resolved with the types of the FMI 2.0 headers, which the
        // layer's `tests/abi.rs` proves the exports have.
        unsafe {
            let library = libloading::Library::new(path)
                .map_err(|e| format!("{}: {e} (build it with scripts/package)", path.display()))?;
            macro_rules! sym {
                ($name:literal) => {
                    *library
                        .get(concat!($name, "\0").as_bytes())
                        .map_err(|e| format!("{}: {}: {e}", path.display(), $name))?
                };
            }
            Ok(Self {
                instantiate: sym!("fmi2Instantiate"),
                free_instance: sym!("fmi2FreeInstance"),
                setup_experiment: sym!("fmi2SetupExperiment"),
                enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
                exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
                do_step: sym!("fmi2DoStep"),
                get_real: sym!("fmi2GetReal"),
                set_real: sym!("fmi2SetReal"),
                _library: Some(library),
            })
        }
    }

    /// The layer's generic C functions for `M`, called in process (no dynamic library): what
    /// the exported functions forward to.
    #[must_use]
    pub fn in_process<M: Model>() -> Self {
        use fmu::fmi2 as ffi;
        Self {
            _library: None,
            instantiate: ffi::fmi2Instantiate::<M>,
            free_instance: ffi::fmi2FreeInstance::<M>,
            setup_experiment: ffi::fmi2SetupExperiment::<M>,
            enter_initialization_mode: ffi::fmi2EnterInitializationMode::<M>,
            exit_initialization_mode: ffi::fmi2ExitInitializationMode::<M>,
            do_step: ffi::fmi2DoStep::<M>,
            get_real: ffi::fmi2GetReal::<M>,
            set_real: ffi::fmi2SetReal::<M>,
        }
    }
}

/// Fails with the function's name unless `status` is `fmi2OK`.
fn ok(status: fmi2Status, function: &str) -> Result<(), String> {
    if status == fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(format!("{function} returned status {status}"))
    }
}

/// One instance of an FMU, freed on drop.
pub struct Slave<'a> {
    f: &'a Functions,
    c: fmi2Component,
}

impl<'a> Slave<'a> {
    /// `fmi2Instantiate` (co-simulation, not visible, logging off) with `logger` (may be
    /// `None`: no logging at all).
    ///
    /// # Errors
    /// When the FMU refuses (a GUID that does not match, for example).
    pub fn instantiate(
        f: &'a Functions,
        name: &str,
        guid: &str,
        logger: fmi2CallbackLogger,
    ) -> Result<Self, String> {
        let name = CString::new(name).map_err(|e| e.to_string())?;
        let guid = CString::new(guid).map_err(|e| e.to_string())?;
        let callbacks = fmi2CallbackFunctions {
            logger,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        // SAFETY: valid NUL-terminated strings and callbacks that outlive the call (the FMU
        // copies them).
        let c = unsafe {
            (f.instantiate)(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                c"file:///nonexistent".as_ptr(),
                &callbacks,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            return Err(format!(
                "fmi2Instantiate returned NULL for {}",
                name.to_string_lossy()
            ));
        }
        Ok(Self { f, c })
    }

    /// `fmi2SetupExperiment` without tolerance, then `fmi2EnterInitializationMode`.
    ///
    /// # Errors
    /// When either call fails.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> Result<(), String> {
        // SAFETY: `c` is a live instance of this library.
        unsafe {
            ok(
                (self.f.setup_experiment)(
                    self.c,
                    fmi2False,
                    0.0,
                    start,
                    fmi2Boolean::from(stop.is_some()),
                    stop.unwrap_or(0.0),
                ),
                "fmi2SetupExperiment",
            )?;
            ok(
                (self.f.enter_initialization_mode)(self.c),
                "fmi2EnterInitializationMode",
            )
        }
    }

    /// `fmi2ExitInitializationMode`.
    ///
    /// # Errors
    /// When the FMU refuses.
    pub fn exit_initialization_mode(&self) -> Result<(), String> {
        // SAFETY: `c` is a live instance of this library.
        ok(
            unsafe { (self.f.exit_initialization_mode)(self.c) },
            "fmi2ExitInitializationMode",
        )
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    #[must_use]
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: `c` is a live instance of this library.
        unsafe { (self.f.do_step)(self.c, t, h, fmi2True) }
    }

    /// `fmi2GetReal(vr, out)`; the lengths must agree.
    #[inline]
    #[must_use]
    pub fn get_real(&self, vr: &[u32], out: &mut [f64]) -> fmi2Status {
        assert_eq!(vr.len(), out.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is a live instance.
        unsafe { (self.f.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) }
    }

    /// `fmi2SetReal(vr, values)`; the lengths must agree.
    #[inline]
    #[must_use]
    pub fn set_real(&self, vr: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vr.len(), values.len());
        // SAFETY: both arrays have `vr.len()` elements; `c` is a live instance.
        unsafe { (self.f.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) }
    }

    /// `fmi2GetReal` that fails on a status other than `fmi2OK`.
    ///
    /// # Errors
    /// On a status other than `fmi2OK`.
    pub fn try_get_real(&self, vr: &[u32], out: &mut [f64]) -> Result<(), String> {
        ok(self.get_real(vr, out), "fmi2GetReal")
    }

    /// `fmi2SetReal` that fails on a status other than `fmi2OK`.
    ///
    /// # Errors
    /// On a status other than `fmi2OK`.
    pub fn try_set_real(&self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        ok(self.set_real(vr, values), "fmi2SetReal")
    }

    /// `fmi2DoStep` that fails on a status other than `fmi2OK`.
    ///
    /// # Errors
    /// On a status other than `fmi2OK`.
    pub fn try_do_step(&self, t: f64, h: f64) -> Result<(), String> {
        ok(self.do_step(t, h), "fmi2DoStep")
    }
}

impl Drop for Slave<'_> {
    fn drop(&mut self) {
        // SAFETY: `c` came from this library's fmi2Instantiate and is freed once.
        unsafe { (self.f.free_instance)(self.c) }
    }
}
