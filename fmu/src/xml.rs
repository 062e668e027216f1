//! `modelDescription.xml`, generated from a model's declaration. (Provisional: being written.)

use crate::Model;

/// The GUID of `M`: a deterministic hash of its declaration, so the same interface gives the
/// same GUID and any change of the interface changes it.
#[must_use]
pub fn guid<M: Model>() -> String {
    // Provisional FNV-1a over the variable names; the XML issue replaces it by a hash of the
    // whole generated description.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in M::variables() {
        for b in v.name.bytes() {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    format!("{{{h:016x}}}")
}
