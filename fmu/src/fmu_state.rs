//! FMU states (FMI 2.0.5 section 2.1.8): snapshots of an instance, and their serialized form.
//!
//! A serialized FMU state is a bincode `Header` followed by the bincode payload (a
//! [`Snapshot`]). The header carries a magic, the format version, the model's GUID, the
//! payload's length and a checksum of it, so that a truncated, corrupt or foreign blob is
//! refused with a message before the payload is decoded. Decoding is bounded by the blob's own
//! size, so a corrupt length prefix cannot make it allocate more than that. Zero bytes after
//! the payload are accepted (a host may pass a larger, zero-padded buffer); others are not.

use crate::instance::Snapshot;
use crate::model::Model;
use crate::status::{error, FmiResult};
use bincode::Options;
use serde::{Deserialize, Serialize};

/// The first bytes of every serialized FMU state of this layer.
pub const MAGIC: [u8; 8] = *b"FMI2STAT";
/// Changes whenever the layout of `Header` or [`Snapshot`] changes.
pub const FORMAT_VERSION: u32 = 2;

#[derive(Serialize, Deserialize)]
struct Header {
    magic: [u8; 8],
    version: u32,
    guid: String,
    payload_len: u64,
    checksum: u64,
}

/// A boxed FMU state as handed to the host (`fmi2FMUstate`). `repr(C)` keeps `tag` first,
/// where [`crate::ffi`] checks it before using the pointer.
#[repr(C)]
pub struct FmuState<M> {
    pub tag: u64,
    pub snapshot: Snapshot<M>,
}

/// FNV-1a, 64 bit: a checksum, and the tag that tells FMU states of different models apart.
#[must_use]
pub const fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut i = 0;
    while i < bytes.len() {
        h ^= bytes[i] as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
        i += 1;
    }
    h
}

/// The tag of the FMU states of the model with this GUID.
#[must_use]
pub fn state_tag(guid: &str) -> u64 {
    fnv1a(guid.as_bytes()) ^ 0x4d55_5354_4154_4531 // "MUSTATE1"
}

fn options(limit: u64) -> impl Options {
    bincode::DefaultOptions::new()
        .with_fixint_encoding()
        .with_little_endian()
        .with_limit(limit)
}

/// The serialized form of `snapshot`.
pub fn serialize<M: Model>(snapshot: &Snapshot<M>, guid: &str) -> FmiResult<Vec<u8>> {
    let payload = match options(u64::MAX).allow_trailing_bytes().serialize(snapshot) {
        Ok(p) => p,
        Err(e) => return error!("cannot serialize the FMU state: {e}"),
    };
    let header = Header {
        magic: MAGIC,
        version: FORMAT_VERSION,
        guid: guid.to_owned(),
        payload_len: payload.len() as u64,
        checksum: fnv1a(&payload),
    };
    let mut out = match options(u64::MAX).allow_trailing_bytes().serialize(&header) {
        Ok(h) => h,
        Err(e) => return error!("cannot serialize the FMU state header: {e}"),
    };
    out.extend_from_slice(&payload);
    Ok(out)
}

/// The snapshot in `blob`, checked against this model's GUID and declaration.
pub fn deserialize<M: Model>(blob: &[u8], guid: &str) -> FmiResult<Snapshot<M>> {
    let limit = blob.len() as u64;
    let mut rest = blob;
    let header: Header = match options(limit)
        .allow_trailing_bytes()
        .deserialize_from(&mut rest)
    {
        Ok(h) => h,
        Err(e) => {
            return error!(
                "not a serialized FMU state of this FMU ({} bytes; header unreadable: {e})",
                blob.len()
            )
        }
    };
    if header.magic != MAGIC {
        return error!("not a serialized FMU state of this FMU (wrong magic)");
    }
    if header.version != FORMAT_VERSION {
        return error!(
            "expected FMU state format version {FORMAT_VERSION} but was {}",
            header.version
        );
    }
    if header.guid != guid {
        return error!(
            "expected an FMU state of GUID {guid} but was one of GUID {}",
            header.guid
        );
    }
    // A buffer larger than the state (as `fmi2SerializeFMUstate` fills it, zero-padded) is
    // fine; anything else after the payload is not.
    let payload_len = usize::try_from(header.payload_len).unwrap_or(usize::MAX);
    if payload_len > rest.len() || rest[payload_len..].iter().any(|&b| b != 0) {
        return error!(
            "expected {} bytes of FMU state after the header but got {} (truncated or corrupt)",
            header.payload_len,
            rest.len()
        );
    }
    let rest = &rest[..payload_len];
    if fnv1a(rest) != header.checksum {
        return error!("the serialized FMU state is corrupt (checksum mismatch)");
    }
    let snapshot: Snapshot<M> = match options(header.payload_len).deserialize(rest) {
        Ok(s) => s,
        Err(e) => return error!("the serialized FMU state is corrupt: {e}"),
    };
    if !snapshot.fits_declaration() {
        return error!("the serialized FMU state does not fit this model's variables");
    }
    Ok(snapshot)
}
