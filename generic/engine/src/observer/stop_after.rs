//! The observer that ends a run a given time after a condition first holds: a signal of
//! the recorded row rising above a threshold (a contact that starts, a level crossed),
//! so that every run of a sweep records the same window after it, however long it takes
//! to get there.

use super::interface::{Flow, Observer};
use crate::MasterError;

/// When a run ends: `duration` after the first output instant at which the recorded
/// signal `signal` (`component.output`) is above `above`. A run in which it never is ends
/// at its stop time.
#[derive(Clone, Debug, PartialEq)]
pub struct StopAfter {
    pub signal: String,
    pub above: f64,
    pub duration: f64,
}

/// A [`StopAfter`] watching one run: where its signal is in the row, and when the
/// condition first held.
#[derive(Clone, Debug)]
pub struct StopWatch {
    pub condition: StopAfter,
    column: usize,
    /// The first output instant with the signal above the threshold (None: not yet).
    pub triggered: Option<f64>,
}

impl StopWatch {
    pub fn new(condition: StopAfter) -> StopWatch {
        StopWatch {
            condition,
            column: 0,
            triggered: None,
        }
    }

    /// Whether `time` is `duration` or more after the trigger. The output instants are
    /// whole multiples of a step, so the sum `trigger + duration` is compared with a
    /// rounding margin: a duration of k steps ends the run k steps after the trigger.
    fn due(&self, triggered: f64, time: f64) -> bool {
        let end = triggered + self.condition.duration;
        time >= end - 1e-9 * end.abs().max(1.0)
    }
}

impl Observer for StopWatch {
    fn start(&mut self, columns: &[String], _start: f64, _stop: f64) -> Result<(), MasterError> {
        let signal = &self.condition.signal;
        self.column = columns.iter().position(|c| c == signal).ok_or_else(|| {
            MasterError(format!(
                "stop_after: signal '{signal}' is not a recorded output of the system"
            ))
        })?;
        self.triggered = None;
        Ok(())
    }

    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError> {
        if self.triggered.is_none() && row[self.column] > self.condition.above {
            self.triggered = Some(time);
        }
        Ok(match self.triggered {
            Some(t) if self.due(t, time) => Flow::Stop,
            _ => Flow::Continue,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn watch(duration: f64) -> StopWatch {
        let mut w = StopWatch::new(StopAfter {
            signal: "wall.depth".into(),
            above: 0.0,
            duration,
        });
        w.start(&["arm.x".into(), "wall.depth".into()], 0.0, 10.0)
            .unwrap();
        w
    }

    /// The flows of `w` over rows every 1 ms with the watched signal `depth(k)`.
    fn flows(w: &mut StopWatch, depth: impl Fn(usize) -> f64, n: usize) -> Option<usize> {
        (0..n).find(|&k| w.observe(k as f64 * 1e-3, &[0.0, depth(k)]).unwrap() == Flow::Stop)
    }

    #[test]
    fn the_run_ends_the_duration_after_the_first_row_above_the_threshold() {
        let mut w = watch(0.648);
        // Above from row 1352 on (and once, not above, it stays triggered).
        let stop = flows(&mut w, |k| if k >= 1352 { 1e-6 } else { -0.1 }, 5000);
        assert_eq!(w.triggered, Some(1.352));
        // 1.352 + 0.648 is 2.0000000000000004, the row at 2.0 ends the run.
        assert_eq!(stop, Some(2000));
        let mut w = watch(0.0);
        assert_eq!(flows(&mut w, |k| (k == 3) as u8 as f64, 10), Some(3));
        // Once triggered it does not wait for the signal again.
        let mut w = watch(0.002);
        assert_eq!(flows(&mut w, |k| (k == 3) as u8 as f64, 10), Some(5));
    }

    #[test]
    fn a_run_that_never_meets_the_condition_runs_on_and_a_new_run_starts_afresh() {
        let mut w = watch(0.1);
        assert_eq!(flows(&mut w, |_| 0.0, 1000), None);
        assert_eq!(w.triggered, None);
        // Triggered at 0, not yet due 0.1 s later.
        assert_eq!(flows(&mut w, |_| 1.0, 1), None);
        assert_eq!(w.triggered, Some(0.0));
        w.start(&["wall.depth".into()], 0.0, 1.0).unwrap();
        assert_eq!(w.triggered, None);
        let e = w.start(&["arm.x".into()], 0.0, 1.0).unwrap_err().0;
        assert!(e.contains("'wall.depth'"), "{e}");
    }
}
