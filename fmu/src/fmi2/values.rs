//! Getting and setting values (FMI 2.0.5 section 2.1.7): what the functions need beyond
//! the instance's methods (the C Booleans, the String functions).

use super::c::*;
use super::Instance;
use crate::model::Model;
use crate::status::FmiResult;

/// `fmi2SetBoolean` of `vrs` to `values`, any non-zero one true.
pub(super) fn set_boolean<M: Model>(
    inst: &mut Instance<M>,
    vrs: &[u32],
    values: &[fmi2Boolean],
) -> FmiResult {
    let flags: Vec<bool> = values.iter().map(|&b| b != fmi2False).collect();
    inst.set_boolean(vrs, &flags)
}

/// `fmi2GetString` and `fmi2SetString`: the value references checked (there are no String
/// variables, so each is refused), the values never touched.
pub(super) fn strings<M: Model>(_: &mut Instance<M>, vrs: &[u32], _: &[fmi2String]) -> FmiResult {
    Instance::<M>::check_strings(vrs)
}
