//! Functions of every FMI 2.0 interface type (FMI 2.0.5 section 2.1) that are more than a call
//! in the core: versions, instantiation and freeing.

use super::c::*;
use super::{Fmi2, Instance};
use crate::core::fmu_state;
use crate::core::guard::{instance, panic_message};
use crate::core::instance::identity_mismatch;
use crate::core::state::Interface;
use crate::core::Api;
use crate::logging::{Category, Logger};
use crate::model::Model;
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

/// Logs a refusal of `fmi2Instantiate`, if there is a logger.
fn refuse_instantiate(logger: &Logger, message: &str) -> fmi2Component {
    logger.log(Category::StatusError, || {
        format!("fmi2Instantiate: {message}")
    });
    std::ptr::null_mut()
}

/// `fmi2Instantiate` (section 2.1.5): NULL, after logging why, unless `fmuType` is
/// `fmi2CoSimulation` or, for a model that offers it, `fmi2ModelExchange`, the GUID is this
/// model's and `instanceName` and `functions` are given.
/// `functions` is copied; `functions->logger` may be NULL (no logging). The instance name is
/// copied, and the logger always receives the copy. `visible` has no effect (the FMU has no
/// user interface); `loggingOn` switches debug logging (every category).
#[allow(non_upper_case_globals)] // The C names of the types.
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
            let interface = match fmu_type {
                fmi2Type_fmi2CoSimulation => Interface::CoSimulation,
                fmi2Type_fmi2ModelExchange if M::INFO.capabilities.model_exchange => {
                    Interface::ModelExchange
                }
                fmi2Type_fmi2ModelExchange => {
                    return refuse_instantiate(
                        &logger,
                        &format!(
                            "expected fmuType fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type} (fmi2ModelExchange: this FMU supports co-simulation only)"
                        ),
                    )
                }
                _ => {
                    return refuse_instantiate(
                        &logger,
                        &format!(
                            "expected fmuType fmi2ModelExchange ({fmi2Type_fmi2ModelExchange}) or fmi2CoSimulation ({fmi2Type_fmi2CoSimulation}) but was {fmu_type}"
                        ),
                    )
                }
            };
            let guid = crate::description::guid::<M>();
            if let Some(why) = unsafe { identity_mismatch(("fmuGUID", "GUID"), &guid, fmu_guid) } {
                return refuse_instantiate(&logger, &why);
            }
            let inst = Instance::<M>::new(logger.clone(), guid, interface);
            inst.log(Category::Events, || {
                format!(
                    "instantiated {} as {} (visible = {}, loggingOn = {})",
                    M::INFO.model_identifier,
                    Fmi2::instance_of(interface),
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
        if let Some(inst) = unsafe { instance::<M, Fmi2>(c) } {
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
