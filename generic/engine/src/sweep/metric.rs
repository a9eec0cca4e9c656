//! The numbers a sweep keeps of each run, as its sweep file names them: a statistic of one
//! recorded signal, over the whole run or from the first sample at which another signal
//! rises above a threshold.

use crate::csv::Table;

/// What is computed of a signal's samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Statistic {
    Max,
    Min,
    Mean,
    /// The sample standard deviation (n − 1); NaN with fewer than two samples.
    Std,
    /// The time from the first sample until the signal stays within ±`band` to the end;
    /// NaN if it never does.
    SettleTime {
        band: f64,
    },
}

impl Statistic {
    /// The names a sweep file gives the statistics (`statistic = "std"`).
    pub const NAMES: [&'static str; 5] = ["max", "min", "mean", "std", "settle-time"];

    /// Its name in a sweep file.
    pub fn name(self) -> &'static str {
        match self {
            Statistic::Max => "max",
            Statistic::Min => "min",
            Statistic::Mean => "mean",
            Statistic::Std => "std",
            Statistic::SettleTime { .. } => "settle-time",
        }
    }

    /// The band of a settling time, the only statistic that has one.
    pub fn band(self) -> Option<f64> {
        match self {
            Statistic::SettleTime { band } => Some(band),
            _ => None,
        }
    }
}

/// Where a metric's samples start: at the first sample with `signal` > `above`.
#[derive(Clone, Debug, PartialEq)]
pub struct After {
    pub signal: String,
    pub above: f64,
}

/// One metric: its column in the sweep's table, the signal it reads, what it computes,
/// from when.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub name: String,
    /// `component.output`, a recorded column.
    pub signal: String,
    pub statistic: Statistic,
    /// None: from the first sample of the run.
    pub after: Option<After>,
}

impl Metric {
    /// The recorded signals it reads.
    pub fn signals(&self) -> impl Iterator<Item = &str> {
        std::iter::once(self.signal.as_str()).chain(self.after.as_ref().map(|a| a.signal.as_str()))
    }

    /// Its value on a run's table (which has [`Metric::signals`]). A NaN among the
    /// samples makes it NaN (a failed run must not look like a good one), and so does a
    /// start that never comes.
    pub fn of(&self, run: &Table) -> f64 {
        let column = |name: &str| run.column(name).unwrap_or(&[]);
        let first = match &self.after {
            None => 0,
            Some(after) => match column(&after.signal).iter().position(|&x| x > after.above) {
                Some(i) => i,
                None => return f64::NAN,
            },
        };
        let samples = column(&self.signal).get(first..).unwrap_or(&[]);
        if samples.is_empty() || samples.iter().any(|x| x.is_nan()) {
            return f64::NAN;
        }
        let n = samples.len();
        match self.statistic {
            Statistic::Max => samples.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Statistic::Min => samples.iter().copied().fold(f64::INFINITY, f64::min),
            Statistic::Mean => samples.iter().sum::<f64>() / n as f64,
            Statistic::Std if n < 2 => f64::NAN,
            Statistic::Std => {
                let mean = samples.iter().sum::<f64>() / n as f64;
                let ss: f64 = samples.iter().map(|v| (v - mean) * (v - mean)).sum();
                (ss / (n - 1) as f64).sqrt()
            }
            Statistic::SettleTime { band } => match samples.iter().rposition(|e| e.abs() > band) {
                None => 0.0,
                Some(last) if last + 1 == n => f64::NAN,
                Some(last) => run.time[first + last + 1] - run.time[first],
            },
        }
    }
}

#[cfg(test)]
mod tests;
