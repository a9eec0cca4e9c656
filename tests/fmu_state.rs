//! FMU state: get/set/free, serialization, and refusal of anything that is not a state
//! of this instance or model, against every packaged FMU.

use fmu_tests::{Fmu, Instance, STEPS, assert_refused, fmi2FMUstate, fmi2Status};
use sha2::{Digest, Sha256};

fn started<'a>(fmu: &'a Fmu, name: &str) -> Instance<'a> {
    let inst = fmu.instantiate(name);
    inst.init(0.0, None);
    inst.run(0.0, &STEPS[..3], 0.5);
    inst
}

fn t_after(steps: &[f64]) -> f64 {
    steps.iter().sum()
}

#[test]
fn get_set_free_round_trip() {
    for fmu in Fmu::all() {
        let inst = started(&fmu, "round trip");
        let t0 = t_after(&STEPS[..3]);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut state), fmi2Status::Ok);
        assert!(!state.is_null());
        let first = inst.run(t0, STEPS, 1.0);
        assert_eq!(inst.setFMUstate(state), fmi2Status::Ok);
        assert_eq!(inst.time(), t0, "the time is restored");
        let again = inst.run(t0, STEPS, 1.0);
        assert_eq!(first, again, "{}: bit-identical continuation", fmu.id);
        // Restoring twice from the same state works as well.
        assert_eq!(inst.setFMUstate(state), fmi2Status::Ok);
        assert_eq!(inst.run(t0, STEPS, 1.0), first);
        let freed = state;
        assert_eq!(inst.freeFMUstate(&mut state), fmi2Status::Ok);
        assert!(state.is_null());
        // A freed state is no longer accepted (and never dereferenced).
        assert_refused(
            inst.setFMUstate(freed),
            &inst.log,
            &["fmi2SetFMUstate", "is not an FMU state of this instance"],
        );
        let mut stale = freed;
        assert_refused(
            inst.freeFMUstate(&mut stale),
            &inst.log,
            &["fmi2FreeFMUstate", "is not an FMU state of this instance"],
        );
    }
}

#[test]
fn get_fmu_state_overwrites_in_place() {
    for fmu in Fmu::all() {
        let inst = started(&fmu, "in place");
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut state), fmi2Status::Ok);
        let original = state;
        let t1 = t_after(&STEPS[..3]);
        inst.run(t1, STEPS, 2.0);
        let t2 = STEPS.iter().fold(t1, |t, h| t + h);
        // Overwrite the existing state with the current one.
        assert_eq!(inst.getFMUstate(&mut state), fmi2Status::Ok);
        assert_eq!(state, original, "the same state object is updated");
        let expected = inst.run(t2, STEPS, 3.0);
        assert_eq!(inst.setFMUstate(state), fmi2Status::Ok);
        assert_eq!(inst.time(), t2);
        assert_eq!(inst.run(t2, STEPS, 3.0), expected);
        assert_eq!(inst.freeFMUstate(&mut state), fmi2Status::Ok);
    }
}

#[test]
fn foreign_state_pointers_are_refused() {
    for fmu in Fmu::all() {
        let a = started(&fmu, "a");
        let b = started(&fmu, "b");
        let mut of_b: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(b.getFMUstate(&mut of_b), fmi2Status::Ok);
        let mut local = [0u64; 64];
        let not_a_state: fmi2FMUstate = local.as_mut_ptr().cast();
        let before = a.state_bytes();
        for (what, pointer) in [
            ("another instance's state", of_b),
            ("a pointer to plain memory", not_a_state),
            ("NULL", std::ptr::null_mut()),
        ] {
            assert_refused(
                a.setFMUstate(pointer),
                &a.log,
                &["fmi2SetFMUstate", "is not an FMU state of this instance"],
            );
            assert_eq!(a.state_bytes(), before, "{what}");
            let mut size = 0;
            assert_refused(
                a.serializedFMUstateSize(pointer, &mut size),
                &a.log,
                &[
                    "fmi2SerializedFMUstateSize",
                    "is not an FMU state of this instance",
                ],
            );
            let mut bytes = vec![0u8; 4096];
            assert_refused(
                a.serializeFMUstate(pointer, &mut bytes),
                &a.log,
                &[
                    "fmi2SerializeFMUstate",
                    "is not an FMU state of this instance",
                ],
            );
            if !pointer.is_null() {
                let mut slot = pointer;
                assert_refused(
                    a.freeFMUstate(&mut slot),
                    &a.log,
                    &["fmi2FreeFMUstate", "is not an FMU state of this instance"],
                );
                assert_eq!(slot, pointer, "a refused free leaves the pointer");
                let mut slot = pointer;
                assert_refused(
                    a.getFMUstate(&mut slot),
                    &a.log,
                    &["fmi2GetFMUstate", "is not an FMU state of this instance"],
                );
            }
        }
        assert_eq!(local, [0u64; 64], "the foreign memory was not written");
        // b's state is still fine for b.
        assert_eq!(b.setFMUstate(of_b), fmi2Status::Ok);
        assert_eq!(b.freeFMUstate(&mut of_b), fmi2Status::Ok);
        let t = t_after(&STEPS[..3]);
        assert_eq!(a.run(t, STEPS, 0.0), b.run(t, STEPS, 0.0));
    }
}

#[test]
fn serialize_deserialize_round_trip() {
    for fmu in Fmu::all() {
        let inst = started(&fmu, "serialize");
        let t0 = t_after(&STEPS[..3]);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut state), fmi2Status::Ok);
        let blob = inst.serialize(state);
        assert_eq!(inst.freeFMUstate(&mut state), fmi2Status::Ok);
        // A larger buffer than needed is fine.
        let mut big = vec![0xAAu8; blob.len() + 17];
        let mut again: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut again), fmi2Status::Ok);
        assert_eq!(inst.serializeFMUstate(again, &mut big), fmi2Status::Ok);
        assert_eq!(&big[..blob.len()], &blob[..]);
        // A smaller one is refused.
        let mut small = vec![0u8; blob.len() - 1];
        assert_refused(
            inst.serializeFMUstate(again, &mut small),
            &inst.log,
            &[
                "fmi2SerializeFMUstate",
                &format!("size = {}", blob.len() - 1),
            ],
        );
        assert_eq!(inst.freeFMUstate(&mut again), fmi2Status::Ok);

        let expected = inst.run(t0, STEPS, 4.0);
        let mut restored: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            inst.deSerializeFMUstate(&blob, &mut restored),
            fmi2Status::Ok
        );
        assert_eq!(inst.setFMUstate(restored), fmi2Status::Ok);
        assert_eq!(inst.time(), t0);
        assert_eq!(inst.run(t0, STEPS, 4.0), expected, "{}", fmu.id);
        // Serializing the restored state gives the same bytes.
        assert_eq!(
            inst.deSerializeFMUstate(&blob, &mut restored),
            fmi2Status::Ok
        );
        assert_eq!(inst.serialize(restored), blob);
        assert_eq!(inst.freeFMUstate(&mut restored), fmi2Status::Ok);
        // In a fresh instance of the same model (even one not yet initialized).
        let other = fmu.instantiate("other");
        let mut there: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(other.deSerializeFMUstate(&blob, &mut there), fmi2Status::Ok);
        assert_eq!(other.setFMUstate(there), fmi2Status::Ok);
        assert_eq!(other.run(t0, STEPS, 4.0), expected, "{}", fmu.id);
        assert_eq!(other.freeFMUstate(&mut there), fmi2Status::Ok);
    }
}

/// Deserializing `blob` is refused with a message containing `needle`, and the
/// instance's own state is untouched.
#[track_caller]
fn refused_blob(inst: &Instance<'_>, blob: &[u8], needle: &str, what: &str) {
    let before = inst.state_bytes();
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let s = inst.deSerializeFMUstate(blob, &mut state);
    let messages = inst.log.take();
    assert_eq!(
        s,
        fmi2Status::Error,
        "{}: {what} accepted ({messages:#?})",
        inst.def.id
    );
    assert!(state.is_null(), "{what}: no state handed out");
    assert!(
        messages.iter().any(|m| m.status == fmi2Status::Error
            && m.message.contains("fmi2DeSerializeFMUstate")
            && m.message.contains(needle)),
        "{what}: {messages:#?}"
    );
    assert_eq!(
        inst.state_bytes(),
        before,
        "{what}: the instance was changed"
    );
}

#[test]
fn truncated_blobs_are_refused() {
    for fmu in Fmu::all() {
        let inst = started(&fmu, "truncated");
        let blob = inst.state_bytes();
        for len in 0..blob.len() {
            refused_blob(
                &inst,
                &blob[..len],
                "serialized state refused",
                &format!("{len} of {} bytes", blob.len()),
            );
        }
        // And one byte too many.
        let mut longer = blob.clone();
        longer.push(0);
        refused_blob(&inst, &longer, "serialized state refused", "one byte more");
        let t = t_after(&STEPS[..3]);
        let reference = started(&fmu, "reference");
        assert_eq!(inst.run(t, STEPS, 0.0), reference.run(t, STEPS, 0.0));
    }
}

#[test]
fn corrupted_blobs_are_refused() {
    for fmu in Fmu::all() {
        let inst = started(&fmu, "corrupted");
        let blob = inst.state_bytes();
        for i in 0..blob.len() {
            for flip in [0x01u8, 0x80, 0xFF] {
                let mut bad = blob.clone();
                bad[i] ^= flip;
                refused_blob(
                    &inst,
                    &bad,
                    "serialized state refused",
                    &format!("byte {i} ^ {flip:#x}"),
                );
            }
        }
        let t = t_after(&STEPS[..3]);
        let reference = started(&fmu, "reference");
        assert_eq!(inst.run(t, STEPS, 0.0), reference.run(t, STEPS, 0.0));
    }
}

/// The GUID's place in the layer's blob format: 8 magic bytes, a u32 length, the GUID.
fn guid_range(blob: &[u8]) -> std::ops::Range<usize> {
    let len = u32::from_le_bytes(blob[8..12].try_into().expect("4 bytes")) as usize;
    12..12 + len
}

/// Replaces the GUID and recomputes the checksum, so the blob is well formed but belongs
/// to another model: only the GUID check can refuse it.
fn with_guid(blob: &[u8], guid: &[u8]) -> Vec<u8> {
    let range = guid_range(blob);
    let body = &blob[..blob.len() - 32];
    let mut out = Vec::new();
    out.extend_from_slice(&body[..8]);
    out.extend_from_slice(&(guid.len() as u32).to_le_bytes());
    out.extend_from_slice(guid);
    out.extend_from_slice(&body[range.end..]);
    let checksum = Sha256::digest(&out);
    out.extend_from_slice(&checksum);
    out
}

#[test]
fn blobs_of_other_models_are_refused() {
    let fmus = Fmu::all();
    let instances: Vec<_> = fmus.iter().map(|f| started(f, "models")).collect();
    let blobs: Vec<Vec<u8>> = instances.iter().map(|i| i.state_bytes()).collect();
    for (a, inst) in instances.iter().enumerate() {
        let own = &blobs[a];
        assert_eq!(
            &own[guid_range(own)],
            inst.def.guid().as_bytes(),
            "GUID in the blob"
        );
        // A well-formed blob of this layout with another GUID (a rebuilt model).
        let mut guid = inst.def.guid().as_bytes().to_vec();
        guid[1] = if guid[1] == b'0' { b'1' } else { b'0' };
        refused_blob(
            inst,
            &with_guid(own, &guid),
            "belongs to another model",
            "changed GUID",
        );
        refused_blob(
            inst,
            &with_guid(own, b""),
            "belongs to another model",
            "empty GUID",
        );
        // The blobs of the other FMUs of the project.
        for (b, blob) in blobs.iter().enumerate() {
            if a != b {
                refused_blob(
                    inst,
                    blob,
                    "belongs to another model",
                    &format!("blob of {}", instances[b].def.id),
                );
            }
        }
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.deSerializeFMUstate(own, &mut state), fmi2Status::Ok);
        assert_eq!(inst.freeFMUstate(&mut state), fmi2Status::Ok);
    }
}

/// FMU states can be taken and restored in every state of the life cycle, and restoring
/// one also restores the life-cycle state.
#[test]
fn states_across_the_life_cycle() {
    for fmu in Fmu::all() {
        let inst = fmu.instantiate("phases");
        let mut instantiated: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut instantiated), fmi2Status::Ok);
        inst.init(0.0, None);
        let expected = inst.run(0.0, STEPS, 0.0);
        let mut stepped: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(inst.getFMUstate(&mut stepped), fmi2Status::Ok);
        assert_eq!(inst.terminate(), fmi2Status::Ok);
        // Back to a running state from terminated.
        assert_eq!(inst.setFMUstate(stepped), fmi2Status::Ok);
        let t = t_after(STEPS);
        assert_eq!(inst.doStep(t, 1e-3, 1), fmi2Status::Ok);
        // Back to instantiated: the whole run again.
        assert_eq!(inst.setFMUstate(instantiated), fmi2Status::Ok);
        assert_refused(
            inst.doStep(0.0, 1e-3, 1),
            &inst.log,
            &["fmi2DoStep", "state 'instantiated'"],
        );
        inst.init(0.0, None);
        assert_eq!(inst.run(0.0, STEPS, 0.0), expected);
        // The serialized form of an instantiated state works too.
        let blob = inst.serialize(instantiated);
        let fresh = fmu.instantiate("fresh");
        let mut there: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(fresh.deSerializeFMUstate(&blob, &mut there), fmi2Status::Ok);
        assert_eq!(fresh.setFMUstate(there), fmi2Status::Ok);
        fresh.init(0.0, None);
        assert_eq!(fresh.run(0.0, STEPS, 0.0), expected);
        for mut s in [instantiated, stepped] {
            assert_eq!(inst.freeFMUstate(&mut s), fmi2Status::Ok);
        }
    }
}
