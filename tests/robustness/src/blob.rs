//! The export layer's serialized FMU state (generic/fmi-export/src/state.rs), read back.
//!
//! `MAGIC`, the GUID (u32 length and bytes), the phase byte, time, start time and last
//! successful time (f64), a stop-time flag and value, the Real, Integer and Boolean values
//! (each a u32 count and the values), the input derivatives (one f64 per Real, no count),
//! the model's internal state (a u32 count and f64s) and a SHA-256 of all that. Everything
//! little-endian.
//!
//! The tests use it to compare instances by their complete state, to read the life-cycle
//! state and the time an instance is in, and to craft blobs that are well formed (their
//! checksum is right) but carry content the FMU must judge by itself.

use fmi_export::Values;
use sha2::{Digest, Sha256};

pub const MAGIC: &[u8; 8] = b"RCFMUST3";
const CHECKSUM_LEN: usize = 32;

/// The phase bytes of `fmi_export::Phase`, in declaration order.
pub mod phase {
    pub const INSTANTIATED: u8 = 0;
    pub const INITIALIZATION_MODE: u8 = 1;
    pub const STEP_COMPLETE: u8 = 2;
    pub const STEP_FAILED: u8 = 3;
    pub const TERMINATED: u8 = 4;
    pub const ERROR: u8 = 5;
    pub const FATAL: u8 = 6;

    /// The name the layer's messages use.
    pub fn name(p: u8) -> &'static str {
        match p {
            INSTANTIATED => "instantiated",
            INITIALIZATION_MODE => "initialization mode",
            STEP_COMPLETE => "step complete",
            STEP_FAILED => "step failed",
            TERMINATED => "terminated",
            ERROR => "error",
            FATAL => "fatal",
            _ => "(unknown phase)",
        }
    }
}

/// One serialized FMU state, decoded.
#[derive(Clone, Debug, PartialEq)]
pub struct Blob {
    pub guid: Vec<u8>,
    pub phase: u8,
    pub time: f64,
    pub start_time: f64,
    pub last_successful_time: f64,
    pub has_stop: bool,
    /// The stop time as stored (0 when there is none).
    pub stop: f64,
    pub values: Values,
    /// The model's own state beyond its values (the robot's sampled sensor).
    pub internal: Vec<f64>,
}

impl Blob {
    pub fn stop_time(&self) -> Option<f64> {
        self.has_stop.then_some(self.stop)
    }

    /// The bytes the layer would write for this state, checksum included.
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::new();
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&(self.guid.len() as u32).to_le_bytes());
        out.extend_from_slice(&self.guid);
        out.push(self.phase);
        for x in [self.time, self.start_time, self.last_successful_time] {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.push(u8::from(self.has_stop));
        out.extend_from_slice(&self.stop.to_le_bytes());
        out.extend_from_slice(&(self.values.reals.len() as u32).to_le_bytes());
        for x in &self.values.reals {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&(self.values.integers.len() as u32).to_le_bytes());
        for x in &self.values.integers {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&(self.values.booleans.len() as u32).to_le_bytes());
        out.extend(self.values.booleans.iter().map(|&b| u8::from(b)));
        for x in &self.values.input_rates {
            out.extend_from_slice(&x.to_le_bytes());
        }
        out.extend_from_slice(&(self.internal.len() as u32).to_le_bytes());
        for x in &self.internal {
            out.extend_from_slice(&x.to_le_bytes());
        }
        seal(out)
    }
}

/// Appends the SHA-256 of `body`, as the layer does.
pub fn seal(mut body: Vec<u8>) -> Vec<u8> {
    let checksum = Sha256::digest(&body);
    body.extend_from_slice(&checksum);
    body
}

/// `bytes` without its checksum, the checksum recomputed: a blob whose content, not its
/// integrity, is what is wrong.
pub fn reseal(bytes: &[u8]) -> Vec<u8> {
    let body = &bytes[..bytes.len().saturating_sub(CHECKSUM_LEN)];
    seal(body.to_vec())
}

/// The phase byte of a state in the layer's format (255 when it has none).
pub fn phase_of(bytes: &[u8]) -> u8 {
    let Some(len) = bytes.get(8..12) else {
        return 255;
    };
    let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
    bytes.get(12 + len).copied().unwrap_or(255)
}

struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len())?;
        let slice = &self.bytes[self.at..end];
        self.at = end;
        Some(slice)
    }
    fn u8(&mut self) -> Option<u8> {
        Some(self.take(1)?[0])
    }
    fn u32(&mut self) -> Option<u32> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?))
    }
    fn f64(&mut self) -> Option<f64> {
        Some(f64::from_le_bytes(self.take(8)?.try_into().ok()?))
    }
}

/// Decodes a blob; None when it is not one in the layer's format with a valid checksum.
/// (Whether the FMU accepts it is a further question: the GUID, the counts, the phase and
/// the parameters are the FMU's to judge.)
pub fn parse(bytes: &[u8]) -> Option<Blob> {
    if bytes.len() < MAGIC.len() + CHECKSUM_LEN {
        return None;
    }
    let (body, checksum) = bytes.split_at(bytes.len() - CHECKSUM_LEN);
    if Sha256::digest(body).as_slice() != checksum {
        return None;
    }
    let mut r = Reader { bytes: body, at: 0 };
    if r.take(MAGIC.len())? != MAGIC {
        return None;
    }
    let guid_len = r.u32()? as usize;
    let guid = r.take(guid_len)?.to_vec();
    let phase = r.u8()?;
    let time = r.f64()?;
    let start_time = r.f64()?;
    let last_successful_time = r.f64()?;
    let has_stop = r.u8()? != 0;
    let stop = r.f64()?;
    let n = r.u32()? as usize;
    let reals = (0..n).map(|_| r.f64()).collect::<Option<Vec<_>>>()?;
    let n = r.u32()? as usize;
    let integers = (0..n)
        .map(|_| Some(i32::from_le_bytes(r.take(4)?.try_into().ok()?)))
        .collect::<Option<Vec<_>>>()?;
    let n = r.u32()? as usize;
    let booleans = r.take(n)?.iter().map(|&b| b != 0).collect();
    let input_rates = (0..reals.len())
        .map(|_| r.f64())
        .collect::<Option<Vec<_>>>()?;
    let n = r.u32()? as usize;
    let internal = (0..n).map(|_| r.f64()).collect::<Option<Vec<_>>>()?;
    if r.at != body.len() {
        return None;
    }
    Some(Blob {
        guid,
        phase,
        time,
        start_time,
        last_successful_time,
        has_stop,
        stop,
        values: Values {
            reals,
            integers,
            booleans,
            input_rates,
        },
        internal,
    })
}
