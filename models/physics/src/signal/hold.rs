//! The sample clock of a digital controller: its output computed at the instants
//! `k · period` and held in between, as a zero-order hold does.
//!
//! The clock itself keeps nothing: the index of the next sample and the held value live in
//! the FMU's values, so they are saved, restored and serialized with them.

use super::{GRID_SLACK, grid_index};

/// A sample clock of period `period` (s, > 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SampleClock {
    pub period: f64,
}

impl SampleClock {
    /// The instant of sample `k` (an index kept as a Real, exact below 2^53).
    pub fn instant(&self, k: f64) -> f64 {
        k * self.period
    }

    /// How close to an instant a time counts as on it.
    pub fn slack(&self) -> f64 {
        GRID_SLACK * self.period
    }

    /// The index of the first sample at or after `time`.
    pub fn first_index_from(&self, time: f64) -> u64 {
        let k = grid_index(time, self.period);
        if self.instant(k as f64) < time - self.slack() {
            k + 1
        } else {
            k
        }
    }

    /// The index of the last sample before `end` (an instant within the slack of `end`
    /// belongs to the next step), if any is at or after 0.
    pub fn last_index_before(&self, end: f64) -> Option<f64> {
        let k = (end / self.period - GRID_SLACK).ceil() - 1.0;
        (k >= 0.0).then_some(k)
    }

    /// Whether sample `next` is due at `time` (on or past its instant).
    pub fn is_due(&self, next: f64, time: f64) -> bool {
        self.instant(next) <= time + self.slack()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn instants_and_due_samples() {
        let clock = SampleClock { period: 2e-3 };
        assert_eq!(clock.first_index_from(0.0), 0);
        assert_eq!(clock.first_index_from(1e-3), 1);
        assert_eq!(clock.first_index_from(4e-3), 2);
        // A time a rounding short of an instant is on it.
        let t: f64 = (0..10).map(|_| 6e-4).sum();
        assert!(t < 6e-3);
        assert_eq!(clock.first_index_from(t), 3);
        assert!(clock.is_due(3.0, t));
        assert!(!clock.is_due(4.0, t));
        assert_eq!(clock.instant(3.0), 6e-3);
        assert_eq!(clock.last_index_before(5e-3), Some(2.0));
        assert_eq!(
            clock.last_index_before(t),
            Some(2.0),
            "6 ms is the next step's"
        );
        assert_eq!(clock.last_index_before(6.1e-3), Some(3.0));
        assert_eq!(clock.last_index_before(0.0), None);
    }
}
