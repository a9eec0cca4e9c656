//! The settling calls of a communication point compiled once, at load: one get per
//! source, type and round, the writes to a destination deferred until it is read again or
//! stepped, value references and buffer positions fixed.

use super::spec::Affine;
use crate::fmu::Kind;

/// Values read from one FMU with one call and written to each destination.
pub(crate) struct Move {
    pub kind: Kind,
    pub from: usize,
    pub from_refs: Vec<u32>,
    /// (destination, its value references, the range of `from_refs` they take, the
    /// conversion of each value on the way).
    pub targets: Vec<Target>,
}

/// One destination of a [`Move`]: (FMU, value references, range of the read values,
/// conversion of each).
pub(crate) type Target = (usize, Vec<u32>, std::ops::Range<usize>, Vec<Affine>);

/// One call of the settling sequence, with its value references and buffer positions
/// fixed when the system is loaded, so a communication point only makes the calls.
pub(crate) enum Op {
    /// Read `refs` of `fmu` into the shared buffer of `kind` at `at..at + refs.len()`.
    Get {
        fmu: usize,
        kind: Kind,
        refs: Vec<u32>,
        at: usize,
    },
    /// Write `refs` of `fmu` from the buffer positions `from` (a contiguous run in the
    /// usual case, else gathered through `gathered`).
    Set {
        fmu: usize,
        kind: Kind,
        refs: Vec<u32>,
        from: Vec<usize>,
        contiguous: Option<std::ops::Range<usize>>,
        gathered: Vec<f64>,
        gathered_ints: Vec<i32>,
        /// The conversion of each value (empty when every one is the identity, the
        /// usual case, which then moves the values as they are).
        conversions: Vec<Affine>,
    },
    /// Settle algebraic loop `index` (`crate::loops`), its outputs into the Real buffer
    /// at `at..at + len`.
    Loop { index: usize, at: usize, len: usize },
}

/// A step of the settling sequence before it is compiled: the moves of a round, or an
/// algebraic loop (which FMUs it involves, how many connections it tears).
pub(crate) enum Stage {
    Round(Vec<Move>),
    Loop {
        index: usize,
        fmus: Vec<usize>,
        len: usize,
    },
}

/// The rounds as a call sequence: one get per source and type and round; the writes to
/// a destination are deferred until just before it is read again or the step, so each
/// FMU takes all its inputs of a communication point in as few calls as the dependencies
/// allow (the controller's joint values and force in one `fmi2SetReal`).
pub(crate) fn compile(stages: &[Stage], fmu_count: usize) -> (Vec<Op>, usize, usize) {
    let mut ops = Vec::new();
    let (mut real_len, mut int_len) = (0, 0);
    // Pending writes per (destination, type): (value references, buffer positions).
    let kinds = [Kind::Real, Kind::Integer, Kind::Boolean];
    let mut pending: Vec<Pending> = vec![(Vec::new(), Vec::new(), Vec::new()); fmu_count * 3];
    let slot =
        |fmu: usize, kind: Kind| fmu * 3 + kinds.iter().position(|k| *k == kind).expect("a kind");
    let flush = |ops: &mut Vec<Op>, pending: &mut Vec<Pending>, fmu: usize| {
        for kind in kinds {
            let (refs, from, mut conversions) = std::mem::take(&mut pending[slot(fmu, kind)]);
            if refs.is_empty() {
                continue;
            }
            if conversions.iter().all(Affine::is_identity) {
                conversions.clear();
            }
            let contiguous = (conversions.is_empty() && from.windows(2).all(|w| w[1] == w[0] + 1))
                .then(|| from[0]..from[0] + from.len());
            // Scratch for a gathered write, of the kind's own type.
            let scratch = if contiguous.is_some() { 0 } else { refs.len() };
            let (gathered, gathered_ints) = if kind == Kind::Real {
                (vec![0.0; scratch], Vec::new())
            } else {
                (Vec::new(), vec![0; scratch])
            };
            ops.push(Op::Set {
                fmu,
                kind,
                refs,
                from,
                contiguous,
                gathered,
                gathered_ints,
                conversions,
            });
        }
    };
    for stage in stages {
        let round = match stage {
            Stage::Round(round) => round,
            Stage::Loop { index, fmus, len } => {
                // The loop's FMUs take every pending input before it is iterated.
                for &fmu in fmus {
                    flush(&mut ops, &mut pending, fmu);
                }
                ops.push(Op::Loop {
                    index: *index,
                    at: real_len,
                    len: *len,
                });
                real_len += len;
                continue;
            }
        };
        for m in round {
            flush(&mut ops, &mut pending, m.from);
            let len = if m.kind == Kind::Real {
                &mut real_len
            } else {
                &mut int_len
            };
            let at = *len;
            *len += m.from_refs.len();
            ops.push(Op::Get {
                fmu: m.from,
                kind: m.kind,
                refs: m.from_refs.clone(),
                at,
            });
            for (to, refs, range, conversions) in &m.targets {
                let p = &mut pending[slot(*to, m.kind)];
                p.0.extend_from_slice(refs);
                p.1.extend(range.clone().map(|i| at + i));
                p.2.extend_from_slice(conversions);
            }
        }
    }
    for fmu in 0..fmu_count {
        flush(&mut ops, &mut pending, fmu);
    }
    (ops, real_len, int_len)
}

/// The connections of a round between one source and one destination: (from, to, type,
/// (source value reference, destination value reference, conversion) of each).
pub(crate) type Pair = (usize, usize, Kind, Vec<(u32, u32, Affine)>);

/// The writes waiting for one destination and type: value references, buffer positions,
/// conversions.
type Pending = (Vec<u32>, Vec<usize>, Vec<Affine>);

#[cfg(test)]
mod tests;
