//! The functions of every FMI 2.0 interface type (FMI 2.0.5 section 2.1): versions, logging,
//! instantiation, the experiment, initialization, termination and reset.

use super::c::*;
use super::fmu_state;
use super::guard::{guard, panic_message, slice};
use super::hot;
use super::instance::Instance;
use super::state;
use crate::logging::{Category, Logger};
use crate::model::Model;
use crate::status::error;
use std::ffi::CStr;
use std::os::raw::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

/// `fmi2GetTypesPlatform`: `"default"`. The returned string is static.
pub(super) fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`. The returned string is static.
pub(super) fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2SetDebugLogging` (section 2.1.5): `nCategories == 0` means every category; an
/// unknown category is `fmi2Error` and changes nothing.
pub(super) unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n_categories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SET_DEBUG_LOGGING, |inst| {
            let pointers = slice(categories, n_categories, "categories")?;
            let mut names = Vec::with_capacity(pointers.len());
            for (i, &p) in pointers.iter().enumerate() {
                if p.is_null() {
                    return error!("categories[{i}] is NULL");
                }
                // SAFETY: non-null, NUL-terminated by the host; copied before returning.
                names.push(CStr::from_ptr(p).to_bytes());
            }
            inst.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
}

/// Logs a refusal of `fmi2Instantiate`, if there is a logger.
fn refuse_instantiate(logger: &Logger, message: &str) -> fmi2Component {
    logger.log(Category::StatusError, || {
        format!("fmi2Instantiate: {message}")
    });
    std::ptr::null_mut()
}

/// `fmi2Instantiate` (section 2.1.5): NULL, after logging why, unless `fmuType` is
/// `fmi2CoSimulation`, the GUID is this model's and `instanceName` and `functions` are given.
/// `functions` is copied; `functions->logger` may be NULL (no logging). The instance name is
/// copied, and the logger always receives the copy. `visible` has no effect (the FMU has no
/// user interface); `loggingOn` switches debug logging (every category).
pub(super) unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    fmu_resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let _ = fmu_resource_location; // The layer's models need no resources.
    catch_unwind(|| {
        // SAFETY: the host promises a valid pointer when non-null; it is copied at once.
        let Some(&callbacks) = (unsafe { functions.as_ref() }) else {
            return std::ptr::null_mut();
        };
        let name = if instance_name.is_null() {
            None
        } else {
            // SAFETY: non-null, NUL-terminated by the host; copied here.
            Some(unsafe { CStr::from_ptr(instance_name) }.to_owned())
        };
        let logger = Logger::new(
            callbacks.logger,
            callbacks.componentEnvironment,
            name.clone().unwrap_or_else(|| c"(null)".to_owned()),
            logging_on != fmi2False,
        );
        // The model's parts (its GUID, `M::new`) may panic: that is reported, then NULL.
        let created = catch_unwind(AssertUnwindSafe(|| {
            if name.is_none() {
                return refuse_instantiate(&logger, "instanceName is NULL");
            }
            if fmu_type != fmi2Type_fmi2CoSimulation {
                return refuse_instantiate(
                    &logger,
                    &format!(
                        "expected fmuType fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type} (this FMU supports co-simulation only)"
                    ),
                );
            }
            if fmu_guid.is_null() {
                return refuse_instantiate(&logger, "fmuGUID is NULL");
            }
            let guid = crate::description::guid::<M>();
            // SAFETY: non-null, NUL-terminated by the host.
            let given = unsafe { CStr::from_ptr(fmu_guid) };
            if given.to_bytes() != guid.as_bytes() {
                return refuse_instantiate(
                    &logger,
                    &format!(
                        "expected GUID {guid} but was {} (the modelDescription.xml does not belong to this binary)",
                        given.to_string_lossy()
                    ),
                );
            }
            let inst = Instance::<M>::new(logger.clone(), guid);
            inst.log(Category::Events, || {
                format!(
                    "instantiated {} (visible = {}, loggingOn = {})",
                    M::INFO.model_identifier,
                    visible != fmi2False,
                    logging_on != fmi2False
                )
            });
            Box::into_raw(Box::new(inst)).cast::<c_void>()
        }));
        created.unwrap_or_else(|payload| {
            refuse_instantiate(
                &logger,
                &format!("internal error (panic: {})", panic_message(&*payload)),
            )
        })
    })
    .unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance` (section 2.1.5): allowed in every state, fatal included; NULL is
/// ignored. Frees the FMU states of this instance that the host did not free.
pub(super) unsafe fn free_instance<M: Model>(c: fmi2Component) {
    let _ = catch_unwind(|| {
        // SAFETY: see the module's pointer rules.
        if let Some(inst) = unsafe { hot::instance::<M>(c) } {
            inst.log(Category::Events, || "freed".into());
            // Untag first, so that a later call with the dangling pointer is more likely to
            // be refused than to use freed memory.
            inst.tag = 0;
            // SAFETY: the instance's list of the FMU states it made and that are not freed.
            unsafe { fmu_state::free_all::<M>(&inst.fmu_states) };
            // SAFETY: `c` came from `Box::into_raw` in fmi2Instantiate and is freed once.
            drop(unsafe { Box::from_raw(c.cast::<Instance<M>>()) });
        }
    });
}

/// `fmi2SetupExperiment` (section 2.1.6): the tolerance is stored, the stop time optional.
pub(super) unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::SETUP_EXPERIMENT, |inst| {
            inst.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

pub(super) unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::ENTER_INITIALIZATION_MODE, |inst| {
            inst.enter_initialization_mode()
        })
    }
}

pub(super) unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe {
        guard::<M>(c, &state::EXIT_INITIALIZATION_MODE, |inst| {
            inst.exit_initialization_mode()
        })
    }
}

/// `fmi2Terminate`: allowed in stepComplete and stepFailed only, so refused after an error.
pub(super) unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, &state::TERMINATE, |inst| inst.terminate()) }
}

/// `fmi2Reset`: back to freshly instantiated (see [`Instance::reset`]).
pub(super) unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    unsafe { guard::<M>(c, &state::RESET, |inst| inst.reset()) }
}
