//! FMU states (FMI 2.0.5 section 2.1.8): snapshots of an instance, their serialized form, and
//! the six C functions of them.
//!
//! A serialized FMU state is a bincode `Header` followed by the bincode payload (a
//! [`Snapshot`]). The header carries the magic of the version that wrote it
//! ([`Api::STATE_MAGIC`]), the format version, the model's GUID, the
//! payload's length and a checksum of it, so that a truncated, corrupt or foreign blob is
//! refused with a message before the payload is decoded. Decoding is bounded by the blob's own
//! size, so a corrupt length prefix cannot make it allocate more than that. Zero bytes after
//! the payload are accepted (a host may pass a larger, zero-padded buffer); others are not.

pub use super::api::fnv1a;
use super::api::Api;
use super::guard::guard;
use super::instance::{Instance, Snapshot};
use super::ptr::{out, slice, slice_mut};
use super::state::Call;
use crate::logging::Category;
use crate::model::Model;
use crate::status::{error, Fail, FmiResult, Res, Status};
use bincode::Options;
use serde::{Deserialize, Serialize};
use std::ffi::c_void;

/// Changes whenever the layout of `Header` or [`Snapshot`] changes.
pub const FORMAT_VERSION: u32 = 4;

#[derive(Serialize, Deserialize)]
struct Header {
    magic: [u8; 8],
    version: u32,
    guid: String,
    payload_len: u64,
    checksum: u64,
}

/// A boxed FMU state as handed to the host (`fmi2FMUstate`, `fmi3FMUState`). `repr(C)` keeps
/// `tag` first,
/// where `fmu_state_mut` checks it before using the pointer.
#[repr(C)]
pub struct FmuState<M> {
    pub tag: u64,
    pub snapshot: Snapshot<M>,
}

/// The tag of the FMU states of the model with this GUID.
#[must_use]
pub fn state_tag(guid: &str) -> u64 {
    fnv1a(guid.as_bytes()) ^ 0x4d55_5354_4154_4531 // "MUSTATE1"
}

fn options(limit: u64) -> impl Options {
    bincode::DefaultOptions::new().with_fixint_encoding().with_little_endian().with_limit(limit)
}

/// The serialized form of `snapshot`.
pub fn serialize<M: Model, V: Api>(snapshot: &Snapshot<M>, guid: &str) -> FmiResult<Vec<u8>> {
    let payload = options(u64::MAX).serialize(snapshot);
    let payload =
        payload.map_err(|e| Fail::Error(format!("cannot serialize the FMU state: {e}")))?;
    let header = Header {
        magic: V::STATE_MAGIC,
        version: FORMAT_VERSION,
        guid: guid.to_owned(),
        payload_len: payload.len() as u64,
        checksum: fnv1a(&payload),
    };
    let mut out = options(u64::MAX)
        .serialize(&header)
        .map_err(|e| Fail::Error(format!("cannot serialize the FMU state header: {e}")))?;
    out.extend_from_slice(&payload);
    Ok(out)
}

/// The snapshot in `blob`, checked against this model's GUID and declaration.
pub fn deserialize<M: Model, V: Api>(blob: &[u8], guid: &str) -> FmiResult<Snapshot<M>> {
    let limit = blob.len() as u64;
    let mut rest = blob;
    let header = options(limit).allow_trailing_bytes().deserialize_from(&mut rest);
    let header: Header = header.map_err(|e| {
        let n = blob.len();
        Fail::Error(format!(
            "not a serialized FMU state of this FMU ({n} bytes; header unreadable: {e})"
        ))
    })?;
    if header.magic != V::STATE_MAGIC {
        return error!(
            "not a serialized FMU state of this FMU version (wrong magic {}, expected {})",
            String::from_utf8_lossy(&header.magic),
            String::from_utf8_lossy(&V::STATE_MAGIC)
        );
    }
    if header.version != FORMAT_VERSION {
        return error!(
            "expected FMU state format version {FORMAT_VERSION} but was {}",
            header.version
        );
    }
    if header.guid != guid {
        return error!("expected an FMU state of GUID {guid} but was one of GUID {}", header.guid);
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
    let snapshot = options(header.payload_len).deserialize::<Snapshot<M>>(rest);
    let snapshot =
        snapshot.map_err(|e| Fail::Error(format!("the serialized FMU state is corrupt: {e}")))?;
    let n = M::variables().len();
    if !(snapshot.values.fit(n) && snapshot.input_derivatives.fit(n)) {
        return error!("the serialized FMU state does not fit this model's variables");
    }
    Ok(snapshot)
}

/// The FMU state behind `p`, if it is tagged as one of this model's.
unsafe fn fmu_state_mut<'a, M: Model, V: Api>(
    p: *mut c_void, tag: u64,
) -> FmiResult<&'a mut FmuState<M>> {
    let word = V::WORDS.fmu_state;
    if p.is_null() {
        return error!("{word} is NULL");
    }
    if (p as usize) % std::mem::align_of::<FmuState<M>>() != 0
        // SAFETY: non-null and aligned; the host promises a state this FMU made. The tag is
        // the first field (`repr(C)`).
        || unsafe { *(p as *const u64) } != tag
    {
        return error!(
            "{word} was not made by this FMU's {} or {}, or was freed",
            V::WORDS.get_fmu_state,
            V::WORDS.deserialize_fmu_state
        );
    }
    // SAFETY: tagged as a live `FmuState<M>` of this model.
    Ok(unsafe { &mut *(p as *mut FmuState<M>) })
}

fn boxed_state<M: Model>(tag: u64, snapshot: Snapshot<M>) -> *mut c_void {
    Box::into_raw(Box::new(FmuState { tag, snapshot })).cast::<std::os::raw::c_void>()
}

impl<M: Model, V: Api> Instance<M, V> {
    /// Frees the FMU states this instance handed out and that are not freed yet
    /// (`FreeInstance` frees them, FMI 2.0.5 section 2.1.5).
    ///
    /// # Safety
    /// Each address was registered by `GetFMUstate`/`DeSerializeFMUstate` from `Box::into_raw`,
    /// and removed from the list when `FreeFMUstate` freed it.
    pub(crate) unsafe fn free_fmu_states(&mut self) {
        for &address in &self.fmu_states {
            let p = address as *mut FmuState<M>;
            // SAFETY: see the function's contract.
            unsafe {
                (*p).tag = 0;
                drop(Box::from_raw(p));
            }
        }
    }
}

/// `GetFMUstate` into `*slot`: a new FMU state if it is NULL, else overwrites the one there.
pub(crate) unsafe fn get<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, slot: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let slot = unsafe { out(slot, V::WORDS.fmu_state) }?;
        let tag = state_tag(&inst.guid);
        if slot.is_null() {
            *slot = boxed_state(tag, inst.sim.clone());
            inst.fmu_states.push(*slot as usize);
        } else {
            unsafe { fmu_state_mut::<M, V>(*slot, tag) }?.snapshot = inst.sim.clone();
        }
        inst.logger.log(Category::Events, || "FMU state stored".into());
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `SetFMUstate` from `p`: the instance becomes exactly what it was when the state was taken.
pub(crate) unsafe fn set<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, p: *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let stored = unsafe { fmu_state_mut::<M, V>(p, state_tag(&inst.guid)) }?;
        let state = stored.snapshot.state;
        if !state.belongs_to(inst.interface) {
            return error!(
                "the {} is in state {}, which an instance of {} cannot be in",
                V::WORDS.fmu_state,
                V::state_name(state),
                V::WORDS.instance_of[inst.interface as usize]
            );
        }
        inst.sim = stored.snapshot.clone();
        let (state, time) = (V::state_name(inst.sim.state), inst.sim.time);
        inst.logger
            .log(Category::Events, || format!("FMU state restored (state {state}, time {time})"));
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `FreeFMUstate` of `*slot`, then NULL there; a NULL `*slot` is fine.
pub(crate) unsafe fn free<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, slot: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let slot = unsafe { out(slot, V::WORDS.fmu_state) }?;
        if slot.is_null() {
            return Ok(Res::Ok);
        }
        // Only the instance that made a state frees it: its FreeInstance would free it again
        // otherwise.
        let Some(i) = inst.fmu_states.iter().position(|&a| a == *slot as usize) else {
            let word = V::WORDS.fmu_state;
            return error!("the {word} was not made by this instance (or is already freed)");
        };
        let stored = unsafe { fmu_state_mut::<M, V>(*slot, state_tag(&inst.guid)) }?;
        stored.tag = 0;
        // SAFETY: tagged as a live `FmuState<M>` made by `Box::into_raw` here.
        drop(unsafe { Box::from_raw((*slot).cast::<FmuState<M>>()) });
        inst.fmu_states.swap_remove(i);
        *slot = std::ptr::null_mut();
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `SerializedFMUstateSize` of `p` into `*size`: the length of [`serialize`]'s form.
pub(crate) unsafe fn size<M: Model, V: Api>(
    c: *mut c_void, call: &'static Call, p: *mut c_void, size: *mut usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let size = unsafe { out(size, "size") }?;
        let stored = unsafe { fmu_state_mut::<M, V>(p, state_tag(&inst.guid)) }?;
        *size = serialize::<M, V>(&stored.snapshot, &inst.guid)?.len();
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `SerializeFMUstate` of `p` into `buffer[0..size]`; `size` must be at least what
/// `SerializedFMUstateSize` answered (bytes past it are zeroed).
pub(crate) unsafe fn serialize_to<M: Model, V: Api, B>(
    c: *mut c_void, call: &'static Call, p: *mut c_void, buffer: *mut B, size: usize,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let stored = unsafe { fmu_state_mut::<M, V>(p, state_tag(&inst.guid)) }?;
        let bytes = serialize::<M, V>(&stored.snapshot, &inst.guid)?;
        if size < bytes.len() {
            let (n, function) = (bytes.len(), V::WORDS.serialized_fmu_state_size);
            return error!("expected a size >= {n} ({function}) but was {size}");
        }
        let buffer = unsafe { slice_mut(buffer.cast::<u8>(), size, "serializedState") }?;
        let (head, tail) = buffer.split_at_mut(bytes.len());
        head.copy_from_slice(&bytes);
        tail.fill(0);
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}

/// `DeSerializeFMUstate` of `bytes[0..size]` into `*slot` (a new FMU state if NULL, else
/// overwritten). A truncated, corrupt or foreign blob is refused and leaves `*slot` unchanged.
pub(crate) unsafe fn deserialize_to<M: Model, V: Api, B>(
    c: *mut c_void, call: &'static Call, bytes: *const B, size: usize, slot: *mut *mut c_void,
) -> Status {
    let body = |inst: &mut Instance<M, V>| {
        let slot = unsafe { out(slot, V::WORDS.fmu_state) }?;
        let bytes = unsafe { slice(bytes.cast::<u8>(), size, V::WORDS.serialized_state) }?;
        let tag = state_tag(&inst.guid);
        // Check an existing target before decoding, so that nothing changes on error.
        let target = (!slot.is_null()).then(|| unsafe { fmu_state_mut::<M, V>(*slot, tag) });
        let target = target.transpose()?;
        let snapshot = deserialize::<M, V>(bytes, &inst.guid)?;
        match target {
            Some(existing) => existing.snapshot = snapshot,
            None => {
                *slot = boxed_state(tag, snapshot);
                inst.fmu_states.push(*slot as usize);
            }
        }
        Ok(Res::Ok)
    };
    unsafe { guard(c, call, body) }
}
