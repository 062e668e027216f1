//! The GUID of a model: a hash of its whole model description, so that the same interface
//! has the same GUID on every build and any change of the description changes it.

use super::check::DeclarationError;
use super::model_description::render;
use super::structure::Structure;
use crate::model::ModelInfo;
use crate::var::Variable;
use crate::Model;

/// The GUID of the model `info` with `variables`: see [`guid`].
pub fn describe_guid(info: &ModelInfo, variables: &[Variable]) -> Result<String, DeclarationError> {
    let structure = Structure::check(info, variables)?;
    Ok(guid_of_text(&render(&structure, "")))
}

/// The GUID of `M`: a 128-bit FNV-1a hash of its whole model description (rendered with an
/// empty GUID), formatted as a UUID (version 8, "custom") in braces. The same interface gives
/// the same GUID on every build and Rust version; any change of the description changes it.
///
/// `fmi2Instantiate` calls this once per instance (about 70 us in a release build). It is not
/// memoized: a process-wide cache would be heap that unloading the library orphans.
///
/// # Panics
/// If the declaration is invalid (as [`model_description`]); packaging refuses such a model
/// first, so a shipped FMU never panics here.
#[must_use]
pub fn guid<M: Model>() -> String {
    describe_guid(&M::INFO, M::variables()).unwrap_or_else(|e| panic!("{e}"))
}

/// 128-bit FNV-1a: stable by definition, unlike `std`'s `DefaultHasher`.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

pub(super) fn guid_of_text(text: &str) -> String {
    let mut h = fnv1a_128(text.as_bytes());
    // RFC 9562 version 8 and variant bits, so the GUID is a well-formed UUID.
    h = (h & !(0xf << 76)) | (0x8 << 76);
    h = (h & !(0x3 << 62)) | (0x2 << 62);
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}
