//! A sampled controller: its output computed at the instants `k · period` and held in
//! between, as a digital controller's zero-order hold does.

use super::grid_index;

/// A zero-order hold of period `period` (s; 0: continuous, computed at every call).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZeroOrderHold<T> {
    pub period: f64,
    /// The grid interval of the last sample and the value held since.
    last: Option<(u64, T)>,
}

impl<T: Copy> ZeroOrderHold<T> {
    pub fn new(period: f64) -> Self {
        ZeroOrderHold { period, last: None }
    }

    /// The value at `time`: `compute()` when a sample instant has been reached since the
    /// last sample (or always, when continuous), else the held one.
    pub fn at(&mut self, time: f64, compute: impl FnOnce() -> T) -> T {
        if self.period == 0.0 {
            let value = compute();
            self.last = Some((0, value));
            return value;
        }
        let k = grid_index(time, self.period);
        match self.last {
            Some((held_k, value)) if held_k == k => value,
            _ => {
                let value = compute();
                self.last = Some((k, value));
                value
            }
        }
    }

    /// Whether the value at `time` would be a new sample.
    pub fn is_due(&self, time: f64) -> bool {
        self.period == 0.0
            || self
                .last
                .is_none_or(|(k, _)| k != grid_index(time, self.period))
    }

    /// The sample kept (what an FMU state must keep): its grid interval and value.
    pub fn held(&self) -> Option<(u64, T)> {
        self.last
    }

    /// Restores a kept sample.
    pub fn restore(&mut self, held: Option<(u64, T)>) {
        self.last = held;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_between_samples_and_new_at_each_whatever_the_call_grid() {
        for step in [1e-4, 2.5e-4, 1e-3] {
            let mut hold = ZeroOrderHold::new(2e-3);
            let mut calls = 0;
            let mut t = 0.0;
            while t < 2e-2 - 1e-12 {
                let v = hold.at(t, || {
                    calls += 1;
                    t
                });
                // The value is the input at the first call in the current interval, which
                // is its instant since every call grid here divides the period.
                let instant = (t / 2e-3 + 1e-9).floor() * 2e-3;
                assert!((v - instant).abs() < 1e-12, "step {step} t {t}: held {v}");
                t += step;
            }
            assert_eq!(calls, 10, "step {step}");
        }
    }

    #[test]
    fn continuous_computes_every_time() {
        let mut hold = ZeroOrderHold::new(0.0);
        let mut calls = 0;
        for n in 0..5 {
            hold.at(n as f64 * 1e-3, || {
                calls += 1;
            });
        }
        assert_eq!(calls, 5);
        assert!(hold.is_due(1.0));
    }

    #[test]
    fn restore_of_a_kept_sample_holds_it_again() {
        let mut hold = ZeroOrderHold::new(1e-2);
        hold.at(0.0, || 5.0);
        let kept = hold.held();
        hold.at(0.015, || 7.0);
        hold.restore(kept);
        assert!(!hold.is_due(0.009));
        assert_eq!(hold.at(0.009, || 9.0), 5.0);
        assert!(hold.is_due(0.01));
    }
}
