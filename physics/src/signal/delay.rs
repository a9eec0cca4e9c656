//! A transport delay: the signal as it was `delay` seconds ago.
//!
//! The FMU records the signal at every internal substep; the delayed value is read by
//! linear interpolation between the two records around `t − delay`, so it is exact at
//! the recorded instants and within one substep's interpolation error between them.

use std::collections::VecDeque;

/// How close (s) a wanted instant must be to a recorded one to take its value as is:
/// masters accumulate communication points, which lands them a few ulps off.
const SAME_INSTANT: f64 = 1e-12;

/// A delay line of `N` channels.
#[derive(Clone, Debug, PartialEq)]
pub struct TransportDelay<const N: usize> {
    delay: f64,
    /// (time, values), times increasing; the first one is at or before the oldest instant
    /// a later read can ask for.
    records: VecDeque<(f64, [f64; N])>,
}

impl<const N: usize> TransportDelay<N> {
    /// A delay of `delay` seconds (≥ 0) with room for `capacity` records, so that a run
    /// whose substep fits does not allocate.
    pub fn new(delay: f64, capacity: usize) -> Self {
        TransportDelay {
            delay,
            records: VecDeque::with_capacity(capacity),
        }
    }

    pub fn delay(&self) -> f64 {
        self.delay
    }

    /// Records the signal at `time` (not before the last record; the same instant again
    /// replaces it) and forgets what no later read can need.
    pub fn record(&mut self, time: f64, values: [f64; N]) {
        if let Some(last) = self.records.back_mut()
            && time <= last.0 + SAME_INSTANT
        {
            *last = (last.0.max(time), values);
            return;
        }
        self.records.push_back((time, values));
        let oldest_needed = time - self.delay;
        while self.records.len() > 1 && self.records[1].0 <= oldest_needed + SAME_INSTANT {
            self.records.pop_front();
        }
    }

    /// The signal at `time − delay`: the first record before the first instant (the
    /// signal is taken as constant before the run), interpolated between records.
    pub fn read(&self, time: f64) -> [f64; N] {
        let wanted = time - self.delay;
        let Some(first) = self.records.front() else {
            return [0.0; N];
        };
        if wanted <= first.0 + SAME_INSTANT {
            return first.1;
        }
        let after = self
            .records
            .partition_point(|r| r.0 < wanted - SAME_INSTANT);
        let Some(&(t1, v1)) = self.records.get(after) else {
            return self.records.back().map_or([0.0; N], |r| r.1);
        };
        if (t1 - wanted).abs() <= SAME_INSTANT {
            return v1;
        }
        let (t0, v0) = self.records[after - 1];
        let w = (wanted - t0) / (t1 - t0);
        std::array::from_fn(|i| v0[i] + w * (v1[i] - v0[i]))
    }

    /// The records, oldest first (what an FMU state must keep).
    pub fn records(&self) -> impl ExactSizeIterator<Item = &(f64, [f64; N])> {
        self.records.iter()
    }

    /// Replaces the records (restoring an FMU state); they must be in time order.
    pub fn restore(&mut self, records: impl IntoIterator<Item = (f64, [f64; N])>) {
        self.records.clear();
        self.records.extend(records);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signal(t: f64) -> [f64; 2] {
        [(37.0 * t).sin(), t * t]
    }

    #[test]
    fn exact_at_recorded_instants_whatever_the_read_grid() {
        let substep = 1e-4;
        let mut line = TransportDelay::<2>::new(2.5e-3, 64);
        for n in 0..=1000 {
            let t = n as f64 * substep;
            line.record(t, signal(t));
            if t >= 2.5e-3 {
                let m = n - 25;
                assert_eq!(line.read(t), signal(m as f64 * substep), "at t = {t}");
            } else {
                assert_eq!(line.read(t), signal(0.0));
            }
        }
        assert!(
            line.records().len() <= 27,
            "{} records kept",
            line.records().len()
        );
    }

    #[test]
    fn between_records_it_interpolates_within_a_substep() {
        let substep = 1e-4;
        let mut line = TransportDelay::<2>::new(1.23e-3, 64);
        for n in 0..=200 {
            let t = n as f64 * substep;
            line.record(t, signal(t));
            if t > 2e-3 {
                let got = line.read(t);
                let want = signal(t - 1.23e-3);
                // Linear interpolation error: h²/8 · max|f''| = 1e-8/8 · 37² ≈ 1.7e-6.
                assert!(
                    (got[0] - want[0]).abs() < 2e-6,
                    "t {t}: {got:?} against {want:?}"
                );
                assert!((got[1] - want[1]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn zero_delay_reads_the_last_record_and_the_same_instant_replaces() {
        let mut line = TransportDelay::<1>::new(0.0, 4);
        line.record(0.0, [1.0]);
        line.record(1e-3, [2.0]);
        assert_eq!(line.read(1e-3), [2.0]);
        line.record(1e-3, [3.0]);
        assert_eq!(line.read(1e-3), [3.0]);
        assert_eq!(line.records().len(), 1);
    }

    #[test]
    fn restore_gives_back_the_same_line() {
        let mut line = TransportDelay::<2>::new(1e-3, 16);
        for n in 0..30 {
            line.record(n as f64 * 1e-4, signal(n as f64 * 1e-4));
        }
        let saved: Vec<_> = line.records().copied().collect();
        let mut other = TransportDelay::<2>::new(1e-3, 16);
        other.restore(saved);
        assert_eq!(other, line);
        assert_eq!(other.read(3e-3), line.read(3e-3));
    }
}
