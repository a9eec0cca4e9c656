//! FMU states (`fmi2GetFMUstate` and friends) and their byte serialization.
//!
//! A serialized state is `MAGIC`, the GUID, the phase and times, the three value arrays,
//! the input derivatives, the model's internal state ([`Model::internal_state`]) and a
//! SHA-256 checksum of all that; deserializing checks every length before reading,
//! so a truncated, corrupted or foreign blob is refused rather than read out of bounds.

use crate::Model;
use crate::instance::{Core, Instance, Phase};
use sha2::{Digest, Sha256};

const MAGIC: &[u8; 8] = b"RCFMUST3";
const CHECKSUM_LEN: usize = 32;

/// A saved FMU state, handed to the importer as an opaque pointer.
pub(crate) struct Snapshot<M> {
    pub(crate) core: Core<M>,
}

pub(crate) fn serialize<M: Model>(instance: &Instance<M>, core: &Core<M>) -> Vec<u8> {
    let mut out = Vec::with_capacity(serialized_size(instance, core));
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&(instance.guid.len() as u32).to_le_bytes());
    out.extend_from_slice(instance.guid.as_bytes());
    out.push(core.phase.to_byte());
    for x in [core.time, core.start_time, core.last_successful_time] {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.push(u8::from(core.stop_time.is_some()));
    out.extend_from_slice(&core.stop_time.unwrap_or(0.0).to_le_bytes());
    out.extend_from_slice(&(core.values.reals.len() as u32).to_le_bytes());
    for x in &core.values.reals {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&(core.values.integers.len() as u32).to_le_bytes());
    for x in &core.values.integers {
        out.extend_from_slice(&x.to_le_bytes());
    }
    out.extend_from_slice(&(core.values.booleans.len() as u32).to_le_bytes());
    out.extend(core.values.booleans.iter().map(|&b| u8::from(b)));
    for x in &core.values.input_rates {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let internal = internal_state(core);
    out.extend_from_slice(&(internal.len() as u32).to_le_bytes());
    for x in &internal {
        out.extend_from_slice(&x.to_le_bytes());
    }
    let checksum = Sha256::digest(&out);
    out.extend_from_slice(&checksum);
    out
}

/// The model's internal state (none before initialization ends).
fn internal_state<M: Model>(core: &Core<M>) -> Vec<f64> {
    core.model.as_ref().map_or_else(Vec::new, M::internal_state)
}

pub(crate) fn serialized_size<M: Model>(instance: &Instance<M>, core: &Core<M>) -> usize {
    MAGIC.len()
        + 4
        + instance.guid.len()
        + 1
        + 3 * 8
        + 1
        + 8
        + 4
        + 8 * core.values.reals.len()
        + 4
        + 4 * core.values.integers.len()
        + 4
        + core.values.booleans.len()
        + 8 * core.values.input_rates.len()
        + 4
        + 8 * internal_state(core).len()
        + CHECKSUM_LEN
}

/// Reads bytes in order, refusing to go past the end.
struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&end| end <= self.bytes.len());
        match end {
            Some(end) => {
                let slice = &self.bytes[self.at..end];
                self.at = end;
                Ok(slice)
            }
            None => Err(format!(
                "truncated: {what} needs {n} bytes at offset {} of {}",
                self.at,
                self.bytes.len()
            )),
        }
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        let b = self.take(4, what)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    fn f64(&mut self, what: &str) -> Result<f64, String> {
        let b = self.take(8, what)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_le_bytes(a))
    }

    fn count(&mut self, what: &str, expected: usize) -> Result<usize, String> {
        let n = self.u32(what)? as usize;
        if n == expected {
            Ok(n)
        } else {
            Err(format!("{what}: {n} in the blob, this FMU has {expected}"))
        }
    }
}

pub(crate) fn deserialize<M: Model>(
    instance: &Instance<M>,
    bytes: &[u8],
) -> Result<Core<M>, String> {
    if bytes.len() < MAGIC.len() + CHECKSUM_LEN {
        return Err(format!(
            "truncated: {} bytes is shorter than any FMU state",
            bytes.len()
        ));
    }
    let (body, checksum) = bytes.split_at(bytes.len() - CHECKSUM_LEN);
    let mut r = Reader { bytes: body, at: 0 };
    if r.take(MAGIC.len(), "magic")? != MAGIC {
        return Err("not an FMU state of this project (bad magic bytes)".to_owned());
    }
    let guid_len = r.u32("GUID length")? as usize;
    let guid = r.take(guid_len, "GUID")?;
    if guid != instance.guid.as_bytes() {
        return Err(format!(
            "the state belongs to another model (GUID {}, this FMU is {})",
            String::from_utf8_lossy(guid),
            instance.guid
        ));
    }
    if Sha256::digest(body).as_slice() != checksum {
        return Err("corrupted: the checksum does not match the content".to_owned());
    }
    let phase_byte = r.take(1, "phase")?[0];
    let phase =
        Phase::from_byte(phase_byte).ok_or_else(|| format!("unknown phase {phase_byte}"))?;
    if phase == Phase::Fatal {
        // No instance of this layer ever enters the fatal state, so no state of one can be
        // in it; restoring it would leave the instance refusing every call for good.
        return Err("phase 'fatal': no FMU state of this layer is ever in it".to_owned());
    }
    let time = r.f64("time")?;
    let start_time = r.f64("start time")?;
    let last_successful_time = r.f64("last successful time")?;
    let has_stop = r.take(1, "stop-time flag")?[0] != 0;
    let stop = r.f64("stop time")?;
    let [n_real, n_int, n_bool] = instance.value_counts();
    let n = r.count("Real values", n_real)?;
    let mut values = instance.core.values.clone();
    for slot in values.reals.iter_mut().take(n) {
        *slot = r.f64("Real value")?;
    }
    let n = r.count("Integer values", n_int)?;
    for slot in values.integers.iter_mut().take(n) {
        let b = r.take(4, "Integer value")?;
        *slot = i32::from_le_bytes([b[0], b[1], b[2], b[3]]);
    }
    let n = r.count("Boolean values", n_bool)?;
    let bools = r.take(n, "Boolean values")?;
    for (slot, &b) in values.booleans.iter_mut().zip(bools) {
        *slot = b != 0;
    }
    for slot in values.input_rates.iter_mut() {
        *slot = r.f64("input derivative")?;
        if !slot.is_finite() {
            return Err("an input derivative in the state is not finite".to_owned());
        }
    }
    let n_internal = r.u32("internal state length")? as usize;
    let internal_bytes = r.take(
        n_internal
            .checked_mul(8)
            .ok_or("internal state length overflows")?,
        "internal state",
    )?;
    let internal: Vec<f64> = internal_bytes
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect();
    if r.at != body.len() {
        return Err(format!(
            "{} unexpected bytes after the values",
            body.len() - r.at
        ));
    }
    if ![time, start_time, last_successful_time]
        .iter()
        .all(|t| t.is_finite())
    {
        return Err("a time in the state is not finite".to_owned());
    }
    let mut core = Core {
        phase,
        time,
        start_time,
        stop_time: has_stop.then_some(stop),
        last_successful_time,
        values,
        model: None,
        outputs_stale: true,
        on_demand_stale: true,
        inputs_unchecked: true,
    };
    instance.rebuild_model(&mut core)?;
    match core.model.as_mut() {
        Some(model) => model.restore_internal_state(&internal, time)?,
        None if !internal.is_empty() => {
            return Err(format!(
                "{} numbers of internal state in a state taken before initialization ended",
                internal.len()
            ));
        }
        None => {}
    }
    Ok(core)
}

#[cfg(test)]
mod tests {
    use super::Reader;

    #[test]
    fn reader_refuses_to_read_past_the_end() {
        let bytes = [1u8, 2, 3, 4, 5, 6];
        let mut r = Reader {
            bytes: &bytes,
            at: 0,
        };
        assert_eq!(r.take(2, "head"), Ok(&bytes[..2]));
        assert_eq!(r.u32("word"), Ok(u32::from_le_bytes([3, 4, 5, 6])));
        assert_eq!(r.take(0, "nothing"), Ok(&bytes[6..]));
        let e = r.take(1, "one more").unwrap_err();
        assert!(e.contains("one more needs 1 bytes at offset 6 of 6"), "{e}");
        assert_eq!(r.at, 6, "a refused read does not advance");
        assert!(r.f64("time").is_err());
    }

    #[test]
    fn reader_survives_lengths_that_overflow() {
        let bytes = [0u8; 8];
        let mut r = Reader {
            bytes: &bytes,
            at: 3,
        };
        assert!(r.take(usize::MAX, "huge").is_err());
        assert!(r.take(usize::MAX - 2, "wrapping").is_err());
        assert_eq!(r.at, 3);
    }

    #[test]
    fn counts_must_match_the_model() {
        let bytes = 5u32.to_le_bytes();
        let mut r = Reader {
            bytes: &bytes,
            at: 0,
        };
        let e = r.count("Real values", 4).unwrap_err();
        assert_eq!(e, "Real values: 5 in the blob, this FMU has 4");
        let mut r = Reader {
            bytes: &bytes,
            at: 0,
        };
        assert_eq!(r.count("Real values", 5), Ok(5));
    }
}
