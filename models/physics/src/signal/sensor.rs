//! A digital force sensor: the true force sampled at the instants `k · period`, white noise
//! added, low-pass filtered, delayed, and held between samples.
//!
//! The chain is defined on absolute time: the k-th reading depends on the true force at
//! `k · period` only, never on the communication step. A reading due at the current time is
//! computed from the inputs of that instant but kept only by [`SampledSensor::take`], so a
//! master that sets inputs and reads outputs several times at one communication point (a
//! fixed-point iteration) sees the reading of its last inputs.

use super::lag::FirstOrderLag;
use super::noise::standard_normal;
use super::{GRID_SLACK, grid_index};
use std::collections::VecDeque;

/// The most samples a delay line holds (`sensor.delay` ≤ this × `sensor.period`).
pub const MAX_DELAY_SAMPLES: usize = 100_000;

/// What the chain does, from the robot's `sensor.*` parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorChain {
    /// Time between samples (s, > 0).
    pub period: f64,
    /// Standard deviation of the noise added to each sample of each axis (N, ≥ 0).
    pub noise_std: f64,
    pub seed: u64,
    /// The low-pass filter (time constant 0: none).
    pub filter: FirstOrderLag,
    /// The transport delay in samples: a whole number reads that many samples back, a
    /// fraction interpolates linearly between the two samples around it.
    pub delay_samples: f64,
}

impl SensorChain {
    /// Whether the sensor is sampled at all: an ideal sensor (no noise, filter or delay)
    /// reads the true force continuously.
    pub fn is_sampled(&self) -> bool {
        self.noise_std > 0.0 || self.filter.time_constant > 0.0 || self.delay_samples > 0.0
    }

    /// The delay `delay` (s) in samples of `period`: a whole number to 1e-9 of a sample is
    /// taken as whole, and at most [`MAX_DELAY_SAMPLES`] fit in the line.
    pub fn delay_samples(delay: f64, period: f64) -> Result<f64, String> {
        let samples = delay / period;
        if samples > MAX_DELAY_SAMPLES as f64 {
            return Err(format!(
                "is {samples} samples of sensor.period = {period} s, more than the {MAX_DELAY_SAMPLES} the delay line holds"
            ));
        }
        let whole = samples.round();
        Ok(if (samples - whole).abs() < 1e-9 {
            whole
        } else {
            samples
        })
    }

    /// The most filtered samples the delay reads back, the current one excluded.
    fn reach(&self) -> usize {
        self.delay_samples.ceil() as usize
    }
}

/// The sensor's state: the next sample's index, the last sample's noisy input, and the
/// filtered samples the delay still needs (oldest first).
#[derive(Clone, Debug, PartialEq)]
pub struct SampledSensor {
    chain: SensorChain,
    next: u64,
    last_input: [f64; 2],
    line: VecDeque<[f64; 2]>,
}

impl SampledSensor {
    /// A sensor that takes its first sample at the first instant at or after `time`.
    pub fn new(chain: SensorChain, time: f64) -> Self {
        let mut next = grid_index(time, chain.period);
        if (next as f64) * chain.period < time - GRID_SLACK * chain.period {
            next += 1;
        }
        SampledSensor {
            chain,
            next,
            last_input: [0.0; 2],
            line: VecDeque::with_capacity(chain.delay_samples.ceil() as usize + 1),
        }
    }

    pub fn chain(&self) -> &SensorChain {
        &self.chain
    }

    /// The instant of the next sample to take.
    pub fn next_instant(&self) -> f64 {
        self.next as f64 * self.chain.period
    }

    /// Whether a sample is due at `time` (it is on or past the next instant).
    pub fn is_due(&self, time: f64) -> bool {
        self.next_instant() <= time + GRID_SLACK * self.chain.period
    }

    /// The reading at `time`, `force` being the true force now: the sample due now, not
    /// kept, or the one held since the last instant.
    pub fn reading(&self, time: f64, force: [f64; 2]) -> [f64; 2] {
        if self.is_due(time) {
            self.sample(force).1
        } else {
            self.held()
        }
    }

    /// Takes the due sample of the true force `force`.
    pub fn take(&mut self, force: [f64; 2]) {
        let (input, _) = self.sample(force);
        let filtered = self.filtered(input);
        self.line.push_back(filtered);
        while self.line.len() > self.chain.reach() + 1 {
            self.line.pop_front();
        }
        self.last_input = input;
        self.next += 1;
    }

    /// The reading held since the last sample (zero before the first).
    pub fn held(&self) -> [f64; 2] {
        match self.line.back() {
            None => [0.0; 2],
            Some(&last) => {
                let back = |j: usize| {
                    if j == 0 {
                        last
                    } else {
                        self.line[self.line.len().saturating_sub(1 + j)]
                    }
                };
                self.delayed(back)
            }
        }
    }

    /// The delayed reading, `back(j)` being the filtered sample j samples before the one
    /// read (0: itself; the first sample for any j further back than the run).
    fn delayed(&self, back: impl Fn(usize) -> [f64; 2]) -> [f64; 2] {
        let d = self.chain.delay_samples;
        let near = d.floor();
        let w = d - near;
        let a = back(near as usize);
        if w == 0.0 {
            return a;
        }
        let b = back(near as usize + 1);
        std::array::from_fn(|axis| a[axis] + w * (b[axis] - a[axis]))
    }

    /// The noisy input of the due sample and the reading it gives.
    fn sample(&self, force: [f64; 2]) -> ([f64; 2], [f64; 2]) {
        let k = self.next;
        let input: [f64; 2] = std::array::from_fn(|axis| {
            let noise = if self.chain.noise_std > 0.0 {
                self.chain.noise_std * standard_normal(self.chain.seed, axis as u64, k)
            } else {
                0.0
            };
            force[axis] + noise
        });
        let filtered = self.filtered(input);
        // The line before this sample ends with the previous one; further back than the
        // run, the first sample (the signal is taken as constant before the run).
        let back = |j: usize| {
            if j == 0 {
                filtered
            } else {
                match self.line.len().checked_sub(j) {
                    Some(i) => self.line[i],
                    None => self.line.front().copied().unwrap_or(filtered),
                }
            }
        };
        (input, self.delayed(back))
    }

    /// The filter's output at the due sample: the exact response of the lag to the samples
    /// joined by straight lines (the first sample starts the filter at its own value).
    fn filtered(&self, input: [f64; 2]) -> [f64; 2] {
        match self.line.back() {
            None => input,
            Some(previous) => std::array::from_fn(|axis| {
                self.chain.filter.advance_linear(
                    previous[axis],
                    self.last_input[axis],
                    input[axis],
                    self.chain.period,
                )
            }),
        }
    }

    /// The state as numbers, for an FMU state's serialization: the next index, the last
    /// input, then the delay line; nothing before the first sample (a sensor that has
    /// taken none is the new one of its time).
    pub fn state(&self) -> Vec<f64> {
        if self.line.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::with_capacity(3 + 2 * self.line.len());
        out.push(self.next as f64);
        out.extend(self.last_input);
        for r in &self.line {
            out.extend(r);
        }
        out
    }

    /// Restores what [`state`](Self::state) gave, on the new sensor of the state's time
    /// (which nothing restores while no sample has been taken).
    pub fn restore(&mut self, numbers: &[f64]) -> Result<(), String> {
        let bad = |why: &str| Err(format!("the force sensor's saved state {why}"));
        let Some((&next, rest)) = numbers.split_first() else {
            return Ok(());
        };
        if !(next >= 0.0 && next.fract() == 0.0 && next < 2f64.powi(53)) {
            return bad("has no valid sample index");
        }
        if rest.len() < 4 {
            return bad("lacks its last input or its first sample");
        }
        if rest.len() % 2 != 0 {
            return bad("has an odd number of values");
        }
        let line_len = rest.len() / 2 - 1;
        if line_len > self.chain.reach() + 1 {
            return bad("holds more samples than this sensor's delay line");
        }
        if !rest.iter().all(|x| x.is_finite()) {
            return bad("holds a non-finite value");
        }
        self.next = next as u64;
        self.last_input = [rest[0], rest[1]];
        self.line = rest[2..].chunks_exact(2).map(|c| [c[0], c[1]]).collect();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain(noise_std: f64, tau: f64, delay_samples: f64) -> SensorChain {
        SensorChain {
            period: 1e-4,
            noise_std,
            seed: 7,
            filter: FirstOrderLag { time_constant: tau },
            delay_samples,
        }
    }

    /// The readings of `force(k)` at the samples 0..n, read at each instant before the
    /// sample is taken, as an FMU does.
    fn run(chain: SensorChain, n: usize, force: impl Fn(usize) -> f64) -> Vec<f64> {
        let mut s = SampledSensor::new(chain, 0.0);
        (0..n)
            .map(|k| {
                let t = k as f64 * chain.period;
                let f = [force(k), 0.0];
                let r = s.reading(t, f)[0];
                s.take(f);
                assert_eq!(s.held()[0], r, "what is read is what is kept");
                r
            })
            .collect()
    }

    #[test]
    fn an_ideal_chain_is_not_sampled() {
        assert!(!chain(0.0, 0.0, 0.0).is_sampled());
        assert!(chain(0.1, 0.0, 0.0).is_sampled());
        assert!(chain(0.0, 1e-3, 0.0).is_sampled());
        assert!(chain(0.0, 0.0, 1.0).is_sampled());
    }

    #[test]
    fn the_delay_is_exact_to_a_sample() {
        let r = run(chain(0.0, 0.0, 5.0), 20, |k| k as f64);
        for (k, &x) in r.iter().enumerate() {
            assert_eq!(x, k.saturating_sub(5) as f64, "sample {k}");
        }
    }

    #[test]
    fn the_filter_is_the_exact_lag_of_the_sampled_signal() {
        // A step at sample 10: the input joined by straight lines ramps from sample 9 to
        // 10, and the lag of that ramp reads 1 − (e^(−nx) − e^(−(n+1)x))/x at sample 10 + n.
        let tau = 5e-4;
        let r = run(
            chain(0.0, tau, 0.0),
            40,
            |k| if k >= 10 { 1.0 } else { 0.0 },
        );
        let x: f64 = 1e-4 / tau;
        for (k, &y) in r.iter().enumerate() {
            let expected = if k < 10 {
                0.0
            } else {
                let n = (k - 10) as f64;
                1.0 - (crate::math::exp(-n * x) - crate::math::exp(-(n + 1.0) * x)) / x
            };
            assert!(
                (y - expected).abs() < 1e-12,
                "sample {k}: {y} vs {expected}"
            );
        }
    }

    #[test]
    fn noise_has_its_std_and_repeats_with_its_seed() {
        let n = 20_000;
        let r = run(chain(0.5, 0.0, 0.0), n, |_| 3.0);
        let mean = r.iter().sum::<f64>() / n as f64;
        let var = r.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!((mean - 3.0).abs() < 0.02, "mean {mean}");
        assert!((var.sqrt() - 0.5).abs() < 0.01, "std {}", var.sqrt());
        assert_eq!(
            r,
            run(chain(0.5, 0.0, 0.0), n, |_| 3.0),
            "same seed, same numbers"
        );
        let other = run(
            SensorChain {
                seed: 8,
                ..chain(0.5, 0.0, 0.0)
            },
            n,
            |_| 3.0,
        );
        assert_ne!(r, other);
        // Neighbouring samples are uncorrelated (white).
        let lag1 = r
            .windows(2)
            .map(|w| (w[0] - mean) * (w[1] - mean))
            .sum::<f64>()
            / ((n - 1) as f64 * var);
        assert!(lag1.abs() < 0.03, "lag-1 correlation {lag1}");
    }

    #[test]
    fn a_reading_read_twice_with_new_inputs_keeps_the_last() {
        let mut s = SampledSensor::new(chain(0.0, 0.0, 0.0), 0.0);
        assert_eq!(s.reading(0.0, [1.0, 2.0]), [1.0, 2.0]);
        assert_eq!(s.reading(0.0, [4.0, 5.0]), [4.0, 5.0]);
        s.take([4.0, 5.0]);
        // Between samples the reading is held whatever the force.
        assert_eq!(s.reading(0.5e-4, [9.0, 9.0]), [4.0, 5.0]);
        assert!(s.is_due(1e-4 - 1e-18));
    }

    #[test]
    fn a_late_start_samples_from_the_next_instant() {
        let s = SampledSensor::new(chain(0.0, 0.0, 0.0), 0.25e-4);
        assert_eq!(s.next_instant(), 1e-4);
        let s = SampledSensor::new(chain(0.0, 0.0, 0.0), 3e-4 - 1e-20);
        assert!((s.next_instant() - 3e-4).abs() < 1e-18);
    }

    #[test]
    fn state_round_trips_and_bad_states_are_refused() {
        let c = chain(0.2, 1e-3, 3.0);
        let mut s = SampledSensor::new(c, 0.0);
        for k in 0..10 {
            s.take([k as f64, -(k as f64)]);
        }
        let mut copy = SampledSensor::new(c, 0.0);
        copy.restore(&s.state()).unwrap();
        assert_eq!(copy, s);
        for bad in [
            vec![1.0],
            vec![-1.0, 0.0, 0.0, 0.0, 0.0],
            vec![1.5, 0.0, 0.0],
            vec![1.0, 0.0, 0.0, 0.0],
            vec![1.0, 0.0, 0.0, f64::NAN, 0.0],
            vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [vec![1.0, 0.0, 0.0], vec![0.0; 10]].concat(),
        ] {
            assert!(copy.restore(&bad).is_err(), "{bad:?}");
        }
        assert_eq!(copy, s, "a refused state changes nothing");
        // A sensor that has taken no sample has no state to keep.
        let fresh = SampledSensor::new(c, 0.5e-4);
        assert!(fresh.state().is_empty());
        let mut copy = SampledSensor::new(c, 0.5e-4);
        copy.restore(&[]).unwrap();
        assert_eq!(copy, fresh);
    }

    #[test]
    fn a_fractional_delay_interpolates_between_samples() {
        // On a ramp, the linear interpolation is exact: 2.5 samples back.
        let r = run(chain(0.0, 0.0, 2.5), 20, |k| k as f64);
        for (k, &x) in r.iter().enumerate() {
            // Before the run the signal is its first sample, 0.
            let expected = (k as f64 - 2.5).max(0.0);
            assert!(
                (x - expected).abs() < 1e-12,
                "sample {k}: {x} vs {expected}"
            );
        }
        assert_eq!(SensorChain::delay_samples(5e-3, 1e-4), Ok(50.0));
        assert_eq!(SensorChain::delay_samples(0.0, 1e-4), Ok(0.0));
        let d = SensorChain::delay_samples(1.5e-4, 1e-4).unwrap();
        assert!((d - 1.5).abs() < 1e-12, "{d}");
        assert!(SensorChain::delay_samples(1e3, 1e-4).is_err());
    }
}
