//! The operations on FMU states, for either FMI version ([`Version`]): get, set, free,
//! serialize and deserialize (kept blobs, damaged blobs, random bytes), a step repeated from a
//! restored state, and freeing an instance with its states.

use super::oracle::status_ok;
use super::version::Version;
use super::{Host, MAX_BLOBS, MAX_STATES};
use fmu::fmu_state::fnv1a;
use fmu::state::State;
use fmu_host::{FmuStates, StateArg, StateId};

/// A serialized state kept for later deserialization, with the version that made it.
pub(super) struct Blob {
    pub fmi3: bool,
    pub bytes: Vec<u8>,
}

impl Host<'_> {
    pub(super) fn state_of<V: Version>(&self, s: usize) -> Option<State> {
        V::slots(self)[s]
            .as_ref()
            .and_then(|sl| V::state(&sl.instance))
    }

    fn states<V: Version>(&self, s: usize) -> &[(StateId, Option<State>)] {
        V::slots(self)[s].as_ref().map_or(&[], |sl| &sl.states)
    }

    pub(super) fn new_state_slot<V: Version>(&self, s: usize) -> bool {
        V::slots(self)[s]
            .as_ref()
            .is_some_and(|sl| sl.states.len() < MAX_STATES)
    }

    /// Frees the instance's FMU states (as a host should before freeing it), then the
    /// instance, which frees the states it could not (a fatal instance refuses to free them)
    /// or that are left on purpose: an odd slot keeps one.
    pub(super) fn free<V: Version>(&mut self, s: usize) {
        let Some(mut slot) = V::slots_mut(self)[s].take() else {
            V::free_null(self);
            return;
        };
        for (k, (id, _)) in std::mem::take(&mut slot.states).into_iter().enumerate() {
            if s % 2 == 1 && k == 0 {
                continue;
            }
            let (status, cleared) = slot.instance.free_fmu_state(StateArg::Live(id));
            if status_ok(status) {
                assert!(cleared, "{} left the pointer set", V::NAMES.free);
            }
        }
    }

    /// Operation `k` on FMU states: get, set, free, serialize, deserialize (4 and 5).
    pub(super) fn fmu_state_op<V: Version>(&mut self, s: usize, k: u8) {
        match k {
            0 => self.get_fmu_state::<V>(s),
            1 => self.set_fmu_state::<V>(s),
            2 => self.free_fmu_state::<V>(s),
            3 => self.serialize::<V>(s),
            _ => self.deserialize::<V>(s),
        }
    }

    fn get_fmu_state<V: Version>(&mut self, s: usize) {
        let name = V::NAMES.get;
        let choice = self.input.u8() % 8;
        let before = self.state_of::<V>(s);
        if choice == 0 {
            self.call_in::<V>(s, name, |i| i.get_fmu_state(StateArg::Null).0);
            return;
        }
        let states = self.states::<V>(s);
        let existing =
            (!states.is_empty() && choice < 3).then(|| usize::from(choice) % states.len());
        if existing.is_none() && !self.new_state_slot::<V>(s) {
            return;
        }
        let arg = existing.map_or(StateArg::New, |k| StateArg::Live(self.states::<V>(s)[k].0));
        let mut got = None;
        let status = self.call_in::<V>(s, name, |i| {
            let (status, id) = i.get_fmu_state(arg);
            got = id;
            status
        });
        let Some(slot) = V::slots_mut(self)[s].as_mut() else {
            return;
        };
        if status_ok(status) {
            let id = got.unwrap_or_else(|| panic!("{name}: OK without a state"));
            match existing {
                Some(k) => {
                    assert_eq!(id, slot.states[k].0, "{name} moved a state");
                    slot.states[k].1 = before;
                }
                None => slot.states.push((id, before)),
            }
        } else if existing.is_none() {
            assert!(got.is_none(), "{name} failed but returned a state");
        }
    }

    fn pick_state<V: Version>(&mut self, s: usize) -> Option<usize> {
        let i = self.input.u8();
        let n = self.states::<V>(s).len();
        (n > 0).then(|| usize::from(i) % n)
    }

    fn set_fmu_state<V: Version>(&mut self, s: usize) {
        let name = V::NAMES.set;
        let pick = self.pick_state::<V>(s);
        let (id, held) = match pick {
            Some(k) => {
                let (id, held) = self.states::<V>(s)[k];
                (Some(id), held)
            }
            None => (None, None),
        };
        let status = self.call_in::<V>(s, name, |i| i.set_fmu_state(id));
        if id.is_none() && V::slots(self)[s].is_some() {
            assert!(!status_ok(status), "{name}(NULL) accepted");
        }
        if status_ok(status) {
            if let Some(held) = held {
                assert_eq!(self.state_of::<V>(s), Some(held), "{name}: restored state");
            }
        }
    }

    fn free_fmu_state<V: Version>(&mut self, s: usize) {
        let name = V::NAMES.free;
        let pick = self.pick_state::<V>(s);
        let mode = self.input.u8() % 4;
        if mode == 0 {
            self.call_in::<V>(s, name, |i| i.free_fmu_state(StateArg::Null).0);
            return;
        }
        let Some(k) = pick.filter(|_| mode != 1) else {
            self.call_in::<V>(s, name, |i| i.free_fmu_state(StateArg::New).0);
            return;
        };
        let id = self.states::<V>(s)[k].0;
        let mut cleared = false;
        let status = self.call_in::<V>(s, name, |i| {
            let (status, c) = i.free_fmu_state(StateArg::Live(id));
            cleared = c;
            status
        });
        if status_ok(status) {
            assert!(cleared, "{name} left the pointer set");
            if let Some(slot) = V::slots_mut(self)[s].as_mut() {
                slot.states.swap_remove(k);
            }
        }
    }

    fn keep_blob(&mut self, blob: Blob) {
        if self.blobs.len() < MAX_BLOBS {
            self.blobs.push(blob);
        } else {
            let i = self.input.below(MAX_BLOBS);
            self.blobs[i] = blob;
        }
    }

    fn serialize<V: Version>(&mut self, s: usize) {
        let names = &V::NAMES;
        let pick = self.pick_state::<V>(s);
        let id = pick.map(|k| self.states::<V>(s)[k].0);
        let null_size = self.input.u8() % 16 == 0;
        let mut size = usize::MAX;
        let status = self.call_in::<V>(s, names.size, |i| {
            i.serialized_fmu_state_size(id, (!null_size).then_some(&mut size))
        });
        if !status_ok(status) {
            return;
        }
        assert!(size < 1 << 24, "{}: {size}", names.size);
        let (len, expect_ok) = match self.input.u8() % 8 {
            0 => (size.saturating_sub(1), false),
            1 => (size + 1 + self.input.below(16), true),
            _ => (size, true),
        };
        let mut blob = vec![0xa5_u8; len];
        let status = self.call_in::<V>(s, names.serialize, |i| {
            i.serialize_fmu_state(id, len, Some(&mut blob))
        });
        if !expect_ok {
            assert!(
                !status_ok(status),
                "{}: short buffer accepted",
                names.serialize
            );
            return;
        }
        assert!(status_ok(status), "{} after its size", names.serialize);
        // The blob reads back, and the state it gives serializes to the same bytes.
        let mut q = None;
        let status = self.call_in::<V>(s, names.deserialize, |i| {
            let (status, id) = i.deserialize_fmu_state(Some(&blob), blob.len(), StateArg::New);
            q = id;
            status
        });
        assert!(status_ok(status), "a serialized state does not deserialize");
        let mut again = vec![0_u8; size];
        let status = self.call_in::<V>(s, names.serialize, |i| {
            i.serialize_fmu_state(q, size, Some(&mut again))
        });
        assert!(status_ok(status));
        assert!(
            again.iter().zip(&blob).all(|(a, b)| a == b),
            "serialize(deserialize(blob)) != blob"
        );
        self.free_fresh::<V>(s, q);
        blob.truncate(size);
        self.keep_blob(Blob {
            fmi3: V::FMI3,
            bytes: blob,
        });
    }

    /// A blob to deserialize, and whether it must be accepted (`Some(true)`: a kept blob of
    /// the version `fmi3` says) or refused (`Some(false)`: a kept blob of the other version,
    /// whose instantiation token or GUID differs).
    fn blob(&mut self, fmi3: bool) -> Option<(Vec<u8>, Option<bool>)> {
        let kind = self.input.u8() % 8;
        let pool = (!self.blobs.is_empty()).then(|| {
            let i = usize::from(self.input.u8()) % self.blobs.len();
            let b = &self.blobs[i];
            (b.bytes.clone(), b.fmi3 == fmi3)
        });
        match (kind, pool) {
            (0 | 1, Some((b, ours))) => Some((b, Some(ours))),
            (2, Some((mut b, _))) => {
                // Truncated, or with garbage appended.
                if self.input.bool() {
                    let n = self.input.below(256).min(b.len());
                    b.truncate(b.len() - n.max(1).min(b.len()));
                } else {
                    let n = 1 + self.input.below(8);
                    b.extend(self.input.take(n).iter().map(|&x| x | 1));
                }
                Some((b, None))
            }
            (3 | 4, Some((mut b, _))) => {
                let fix = kind == 4;
                let n = 1 + self.input.below(8);
                for _ in 0..n {
                    if b.is_empty() {
                        break;
                    }
                    let at = (self.input.u32() as usize) % b.len();
                    match self.input.u8() % 4 {
                        0 => b[at] ^= 1 << (self.input.u8() % 8),
                        1 => b[at] = 0xff,
                        2 => b[at] = 0,
                        _ => b[at] = self.input.u8(),
                    }
                }
                if fix {
                    fix_checksum(&mut b);
                }
                Some((b, None))
            }
            _ => {
                let n = self.input.below(256);
                Some((self.input.take(n).to_vec(), None))
            }
        }
    }

    fn deserialize<V: Version>(&mut self, s: usize) {
        let name = V::NAMES.deserialize;
        let Some((blob, valid)) = self.blob(V::FMI3) else {
            return;
        };
        let target = self.input.u8() % 8;
        let before = self.state_of::<V>(s);
        if target == 0 {
            // NULL FMUstate pointer, or a NULL blob with a length.
            let null_blob = self.input.bool();
            let status = self.call_in::<V>(s, name, |i| {
                if null_blob {
                    i.deserialize_fmu_state(None, blob.len().max(1), StateArg::New)
                        .0
                } else {
                    i.deserialize_fmu_state(Some(&blob), blob.len(), StateArg::Null)
                        .0
                }
            });
            assert!(!status_ok(status), "{name}: NULL accepted");
            return;
        }
        let existing = if target < 3 {
            self.pick_state::<V>(s)
        } else {
            None
        };
        if existing.is_none() && !self.new_state_slot::<V>(s) {
            return;
        }
        let arg = existing.map_or(StateArg::New, |k| StateArg::Live(self.states::<V>(s)[k].0));
        let mut got = None;
        let status = self.call_in::<V>(s, name, |i| {
            let (status, id) = i.deserialize_fmu_state(Some(&blob), blob.len(), arg);
            got = id;
            status
        });
        let Some(slot) = V::slots_mut(self)[s].as_mut() else {
            return;
        };
        if valid == Some(true) && before.is_some_and(|b| b != State::Fatal) {
            assert!(status_ok(status), "{name} refused a valid blob");
        }
        if valid == Some(false) {
            assert!(
                !status_ok(status),
                "{name} accepted the other FMI version's state"
            );
        }
        if status_ok(status) {
            let id = got.unwrap_or_else(|| panic!("{name}: OK without a state"));
            match existing {
                Some(k) => {
                    assert_eq!(id, slot.states[k].0);
                    slot.states[k].1 = None;
                }
                None => slot.states.push((id, None)),
            }
        } else if existing.is_none() {
            assert!(got.is_none(), "{name} failed but returned a state");
        }
    }

    /// Get a state, step, restore, step again: the two steps agree bit for bit.
    pub(super) fn replay_step<V: Version>(&mut self, s: usize) {
        if self.state_of::<V>(s) != Some(State::ReadyToStep) || !self.new_state_slot::<V>(s) {
            return;
        }
        let Some(t) = V::now(self, s) else {
            return;
        };
        let h = self.input.step();
        let mut p = None;
        let status = self.call_in::<V>(s, V::NAMES.get, |i| {
            let (status, id) = i.get_fmu_state(StateArg::New);
            p = id;
            status
        });
        assert!(status_ok(status));
        let first = self.step_outcome::<V>(s, t, h);
        let status = self.call_in::<V>(s, V::NAMES.set, |i| i.set_fmu_state(p));
        assert!(status_ok(status), "{} of a fresh state", V::NAMES.set);
        let second = self.step_outcome::<V>(s, t, h);
        assert_eq!(
            first, second,
            "a step repeated from a restored state differs"
        );
        self.free_fresh::<V>(s, p);
    }

    /// Frees a state just made (NULL if none was): the call must succeed and clear the pointer.
    pub(super) fn free_fresh<V: Version>(&mut self, s: usize, state: Option<StateId>) {
        let mut cleared = false;
        let status = self.call_in::<V>(s, V::NAMES.free, |i| {
            let (status, c) = i.free_fmu_state(state.map_or(StateArg::New, StateArg::Live));
            cleared = c;
            status
        });
        assert!(status_ok(status) && cleared);
    }

    /// A step from `t` by `h` and what it leaves: statuses, every Real, the state.
    fn step_outcome<V: Version>(
        &mut self,
        s: usize,
        t: f64,
        h: f64,
    ) -> (u32, u32, Vec<u64>, Option<State>) {
        let status = V::step(self, s, t, h);
        let (get, reals) = V::reals(self, s);
        (status, get, reals, self.state_of::<V>(s))
    }
}

/// Recomputes the checksum of a serialized state whose payload was changed, so that the
/// payload decoder (not only the checksum) meets the corruption. The header is bincode with
/// fixed-width little-endian integers: magic (8), version (4), GUID (8 + n), payload length
/// (8), checksum (8).
fn fix_checksum(b: &mut [u8]) {
    let Some(len) = b.get(12..20) else {
        return;
    };
    let guid_len = u64::from_le_bytes(len.try_into().unwrap_or([0; 8]));
    let Ok(g) = usize::try_from(guid_len) else {
        return;
    };
    let Some(at) = g.checked_add(28) else {
        return;
    };
    let start = at + 8;
    if b.len() < start {
        return;
    }
    let sum = fnv1a(&b[start..]);
    b[at..start].copy_from_slice(&sum.to_le_bytes());
}
