//! Co-simulation (FMI 2.0.5 chapter 4): the status queries (section 4.2.3). The step is
//! `Instance::do_step` (section 4.2.2), whose cheap accept test comes first.

use super::c::*;
use crate::status::{error, Fail, FmiResult, Res};

#[allow(non_upper_case_globals)] // The C names of the kinds.
fn status_kind_name(kind: fmi2StatusKind) -> Option<&'static str> {
    match kind {
        fmi2StatusKind_fmi2DoStepStatus => Some("fmi2DoStepStatus"),
        fmi2StatusKind_fmi2PendingStatus => Some("fmi2PendingStatus"),
        fmi2StatusKind_fmi2LastSuccessfulTime => Some("fmi2LastSuccessfulTime"),
        fmi2StatusKind_fmi2Terminated => Some("fmi2Terminated"),
        _ => None,
    }
}

/// `fmi2Discard` for a status this FMU cannot give (section 2.1.3: "fmi2Discard is returned
/// also if the slave is not able to return the required status information"; section 4.2.3);
/// `fmi2Error` for a kind that does not exist.
pub(super) fn no_status(kind: fmi2StatusKind, of_type: &str) -> FmiResult {
    match status_kind_name(kind) {
        Some(name) => Err(Fail::Discard(format!(
            "{name} has no {of_type} value for this FMU (fmi2DoStep never returns fmi2Pending)"
        ))),
        None => error!("unknown fmi2StatusKind {kind} (expected 0 to 3)"),
    }
}

/// A status query of kind `s` into `value`: `get()` if `s` is the one `kind` that has a value
/// of this type (`of_type`), else [`no_status`].
pub(super) fn status<T>(
    s: fmi2StatusKind,
    value: &mut T,
    (kind, of_type): (fmi2StatusKind, &str),
    get: impl FnOnce() -> T,
) -> FmiResult {
    if s != kind {
        return no_status(s, of_type);
    }
    *value = get();
    Ok(Res::Ok)
}
