//! Signal imperfections of a real rig (issue 16): a noisy force sensor, a filter, a
//! transport delay, a sampled controller, a lagging actuator.
//!
//! Each is defined on absolute time, never on the communication step, so a run does not
//! change with the step a master picks, and each keeps its state in plain values that an
//! FMU can save, restore and serialize.

pub mod hold;
pub mod lag;
pub mod noise;
pub mod sensor;

/// How far below a grid instant a time may fall and still count as on it: masters compute
/// communication points as `n · h` or by accumulation, so a point meant to land on a grid
/// instant can miss it by a few ulps.
pub(crate) const GRID_SLACK: f64 = 1e-9;

/// Index of the grid interval `[k·period, (k+1)·period)` holding `time`, with
/// [`GRID_SLACK`] (relative to the period) so a time a rounding error short of an instant
/// counts as on it.
pub(crate) fn grid_index(time: f64, period: f64) -> u64 {
    let k = (time / period + GRID_SLACK).floor();
    if k <= 0.0 { 0 } else { k as u64 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_index_takes_a_point_a_rounding_short_of_an_instant_as_on_it() {
        let period = 1e-3;
        // 0.003 accumulated from ten steps of 3e-4 lands below 3e-3.
        let t: f64 = (0..10).map(|_| 3e-4).sum();
        assert!(t < 3e-3);
        assert_eq!(grid_index(t, period), 3);
        assert_eq!(grid_index(2.9e-3, period), 2);
        assert_eq!(grid_index(0.0, period), 0);
        assert_eq!(grid_index(-1.0, period), 0);
    }
}
