//! Summary statistics of one sampled signal, as the paper's tables give them.

/// Max, min, mean and sample standard deviation (n − 1) of a signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stats {
    pub max: f64,
    pub min: f64,
    pub mean: f64,
    pub std: f64,
}

/// Names of the four statistics, in table order.
pub const STAT_NAMES: [&str; 4] = ["Max", "Min", "Mean", "Std"];

impl Stats {
    /// The statistics of `values`. A NaN anywhere makes every statistic NaN (a failed
    /// run must not look like a good one); fewer than two samples give a NaN std.
    pub fn of(values: &[f64]) -> Stats {
        let n = values.len();
        if n == 0 || values.iter().any(|v| v.is_nan()) {
            return Stats {
                max: f64::NAN,
                min: f64::NAN,
                mean: f64::NAN,
                std: f64::NAN,
            };
        }
        let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = values.iter().copied().fold(f64::INFINITY, f64::min);
        let mean = values.iter().sum::<f64>() / n as f64;
        let std = if n < 2 {
            f64::NAN
        } else {
            let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
            (ss / (n - 1) as f64).sqrt()
        };
        Stats {
            max,
            min,
            mean,
            std,
        }
    }

    pub fn as_array(&self) -> [f64; 4] {
        [self.max, self.min, self.mean, self.std]
    }

    /// max − min, the scale against which statistics near zero are judged.
    pub fn range(&self) -> f64 {
        self.max - self.min
    }
}

/// Relative change of a statistic from `base` to `other` in %, signed, with the
/// denominator floored at `floor` (a fraction of the signal's range) so that a
/// statistic at the noise floor (a mean error of 1e-9 m, a std of a constant) does not
/// turn a negligible absolute change into a huge relative one.
pub fn relative_change(base: f64, other: f64, floor: f64) -> f64 {
    let delta = other - base;
    if delta == 0.0 {
        return 0.0;
    }
    let denominator = base.abs().max(floor.abs());
    if denominator == 0.0 {
        return f64::INFINITY.copysign(delta);
    }
    100.0 * delta / denominator
}

/// Percentage change from `from` to `to` (Table XIII), `None` when `from` is zero.
pub fn percent_change(from: f64, to: f64) -> Option<f64> {
    if from == 0.0 || !from.is_finite() || !to.is_finite() {
        None
    } else {
        Some(100.0 * (to - from) / from.abs())
    }
}

/// A number as the tables print it: four decimals like the paper, or three
/// significant digits in exponent notation when four decimals would hide it.
pub fn fmt_value(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "−inf" }.to_owned();
    }
    if x == 0.0 {
        return "0.0000".to_owned();
    }
    if x.abs() < 5e-4 {
        return format!("{x:.2e}");
    }
    let s = format!("{x:.4}");
    if s == "-0.0000" {
        "0.0000".to_owned()
    } else {
        s
    }
}

/// A percentage with one decimal and an explicit sign.
pub fn fmt_percent(x: f64) -> String {
    if x.is_nan() {
        return "NaN".to_owned();
    }
    if x.is_infinite() {
        return if x > 0.0 { "+inf %" } else { "−inf %" }.to_owned();
    }
    let s = if x.abs() < 0.01 && x != 0.0 {
        format!("{x:+.1e} %")
    } else {
        format!("{x:+.2} %")
    };
    if s == "-0.00 %" || s == "+0.00 %" {
        "0.00 %".to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_data() {
        let s = Stats::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(s.max, 9.0);
        assert_eq!(s.min, 2.0);
        assert_eq!(s.mean, 5.0);
        // Sum of squares 32, n − 1 = 7.
        assert!((s.std - (32.0f64 / 7.0).sqrt()).abs() < 1e-15);
        assert_eq!(s.range(), 7.0);
    }

    #[test]
    fn negative_and_constant_data() {
        let s = Stats::of(&[-1.0, -3.0]);
        assert_eq!((s.max, s.min, s.mean), (-1.0, -3.0, -2.0));
        assert!((s.std - 2f64.sqrt()).abs() < 1e-15);
        let c = Stats::of(&[0.5; 10]);
        assert_eq!(c.std, 0.0);
        assert_eq!(c.mean, 0.5);
    }

    #[test]
    fn degenerate_data_is_nan() {
        assert!(Stats::of(&[]).mean.is_nan());
        assert!(Stats::of(&[1.0]).std.is_nan());
        assert_eq!(Stats::of(&[1.0]).max, 1.0);
        let s = Stats::of(&[1.0, f64::NAN, 3.0]);
        assert!(s.max.is_nan() && s.min.is_nan() && s.mean.is_nan() && s.std.is_nan());
    }

    #[test]
    fn sample_std_of_a_sine() {
        // Over whole periods the sample std of A sin is A/√2 · √(n/(n−1)).
        let n = 1000;
        let v: Vec<f64> = (0..n)
            .map(|i| 3.0 * (2.0 * std::f64::consts::PI * i as f64 / n as f64).sin())
            .collect();
        let s = Stats::of(&v);
        let expected = 3.0 / 2f64.sqrt() * (n as f64 / (n as f64 - 1.0)).sqrt();
        assert!((s.std - expected).abs() < 1e-12, "{} vs {expected}", s.std);
        assert!(s.mean.abs() < 1e-12);
    }

    #[test]
    fn changes() {
        assert!((relative_change(2.0, 2.02, 0.0) - 1.0).abs() < 1e-12);
        // Near zero the floor decides.
        assert!((relative_change(1e-9, 2e-9, 1e-3) - 1e-4).abs() < 1e-12);
        assert_eq!(relative_change(0.0, 0.0, 0.0), 0.0);
        assert_eq!(relative_change(0.0, 1.0, 0.0), f64::INFINITY);
        assert!((percent_change(0.0301, 0.0277).unwrap() + 7.973).abs() < 1e-3);
        assert_eq!(percent_change(0.0, 1.0), None);
    }

    #[test]
    fn formatting() {
        assert_eq!(fmt_value(0.49131), "0.4913");
        assert_eq!(fmt_value(-396.50771), "-396.5077");
        assert_eq!(fmt_value(0.0), "0.0000");
        assert_eq!(fmt_value(-0.0), "0.0000");
        assert_eq!(fmt_value(2.3456e-6), "2.35e-6");
        assert_eq!(fmt_value(f64::NAN), "NaN");
        assert_eq!(fmt_percent(-36.53), "-36.53 %");
        assert_eq!(fmt_percent(0.0), "0.00 %");
        assert_eq!(fmt_percent(0.001), "+1.0e-3 %");
    }
}
