//! White noise of a given standard deviation on its own time grid.
//!
//! The k-th sample is a pure function of (seed, channel, k): a counter-based generator
//! (SplitMix64 over the three, then Box–Muller), so the numbers do not depend on the
//! communication step, on how often a master reads the sensor, or on a rolled-back step,
//! and the generator has no state for an FMU to save beyond its parameters.

use super::grid_index;
use crate::math;

/// Band-limited white noise: a new normal sample every `period` seconds, held between.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhiteNoise {
    /// Standard deviation σ (0: no noise).
    pub std: f64,
    /// Time between samples (s, > 0).
    pub period: f64,
    pub seed: u64,
}

impl WhiteNoise {
    /// The noise of `channel` (e.g. 0 for x, 1 for y) at `time`.
    pub fn at(&self, channel: u64, time: f64) -> f64 {
        if self.std == 0.0 {
            return 0.0;
        }
        self.std * standard_normal(self.seed, channel, grid_index(time, self.period))
    }
}

/// SplitMix64's output function: a bijective mix of 64 bits, the generator Java's
/// `SplittableRandom` and `rand`'s seeding use.
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A uniform number in (0, 1) from 53 random bits (never 0, so its logarithm is finite).
fn unit_open(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The 64 random bits of sample `k` of stream (seed, channel).
fn key(seed: u64, channel: u64, k: u64) -> u64 {
    splitmix64(splitmix64(seed ^ splitmix64(channel)) ^ k)
}

/// The k-th uniform number in (0, 1) of a stream (the sweep's Latin-hypercube placement
/// draws from the same generator).
pub fn uniform(seed: u64, channel: u64, k: u64) -> f64 {
    unit_open(splitmix64(key(seed, channel, k)))
}

/// The k-th standard normal number of a stream, by Box–Muller on two uniforms.
pub fn standard_normal(seed: u64, channel: u64, k: u64) -> f64 {
    let key = key(seed, channel, k);
    let u1 = unit_open(splitmix64(key));
    let u2 = unit_open(splitmix64(key ^ 0x5851_f42d_4c95_7f2d));
    (-2.0 * math::ln(u1)).sqrt() * math::cos(std::f64::consts::TAU * u2)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(seed: u64, channel: u64, n: u64) -> Vec<f64> {
        (0..n).map(|k| standard_normal(seed, channel, k)).collect()
    }

    fn mean_and_std(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let mean = x.iter().sum::<f64>() / n;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, var.sqrt())
    }

    #[test]
    fn samples_are_standard_normal() {
        let n = 200_000;
        let x = samples(42, 0, n);
        let (mean, std) = mean_and_std(&x);
        // Standard errors: 1/sqrt(n) = 0.0022 for the mean, 1/sqrt(2n) = 0.0016 for σ.
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((std - 1.0).abs() < 0.01, "std {std}");
        // Tails of a normal: P(|z| > 2) = 4.55 %, P(|z| > 3) = 0.27 %.
        let beyond = |c: f64| x.iter().filter(|v| v.abs() > c).count() as f64 / n as f64;
        assert!((beyond(2.0) - 0.0455).abs() < 0.002, "{}", beyond(2.0));
        assert!((beyond(3.0) - 0.0027).abs() < 0.0005, "{}", beyond(3.0));
    }

    #[test]
    fn successive_samples_and_channels_are_uncorrelated() {
        let n = 100_000;
        let x = samples(7, 0, n + 1);
        let y = samples(7, 1, n);
        let lag1 = (0..n as usize).map(|i| x[i] * x[i + 1]).sum::<f64>() / n as f64;
        let cross = (0..n as usize).map(|i| x[i] * y[i]).sum::<f64>() / n as f64;
        // 1/sqrt(n) = 0.0032: five standard errors.
        assert!(lag1.abs() < 0.016, "lag-1 correlation {lag1}");
        assert!(cross.abs() < 0.016, "channel correlation {cross}");
    }

    #[test]
    fn same_seed_same_numbers_other_seed_other_numbers() {
        assert_eq!(samples(3, 0, 100), samples(3, 0, 100));
        let other = samples(4, 0, 100);
        assert!(samples(3, 0, 100).iter().zip(&other).all(|(a, b)| a != b));
    }

    #[test]
    fn the_value_at_a_time_does_not_depend_on_how_time_is_reached() {
        let noise = WhiteNoise {
            std: 0.5,
            period: 1e-3,
            seed: 11,
        };
        // Read at the points of a 1e-4 s grid and of a 2.5e-4 s grid: equal where they meet.
        for n in 0..400 {
            let fine = noise.at(0, n as f64 * 1e-4);
            let coarse_t = (n / 5) as f64 * 5e-4;
            if (n as f64 * 1e-4 - coarse_t).abs() < 1e-15 {
                assert_eq!(fine, noise.at(0, coarse_t));
            }
        }
        // Held between grid instants, new at each.
        assert_eq!(noise.at(0, 0.0101), noise.at(0, 0.0109));
        assert_ne!(noise.at(0, 0.0109), noise.at(0, 0.011));
        assert_eq!(noise.at(0, 0.0105), 0.5 * standard_normal(11, 0, 10));
    }

    #[test]
    fn zero_std_is_silent() {
        let noise = WhiteNoise {
            std: 0.0,
            period: 1e-3,
            seed: 1,
        };
        assert!((0..100).all(|k| noise.at(0, k as f64 * 3.3e-4) == 0.0));
    }
}
