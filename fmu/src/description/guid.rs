//! The GUID of a model description's text (the model's GUID, [`super::guid`], is that of its
//! model description rendered with an empty GUID), so that the same interface has the same
//! GUID on every build and any change of the description changes it.

/// 128-bit FNV-1a: stable by definition, unlike `std`'s `DefaultHasher`.
fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    const PRIME: u128 = 0x0000_0000_0100_0000_0000_0000_0000_013b;
    bytes.iter().fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

pub(super) fn guid_of_text(text: &str) -> String {
    let mut h = fnv1a_128(text.as_bytes());
    // RFC 9562 version 8 and variant bits, so the GUID is a well-formed UUID.
    h = (h & !(0xf << 76)) | (0x8 << 76);
    h = (h & !(0x3 << 62)) | (0x2 << 62);
    let hex = format!("{h:032x}");
    format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
}
