//! The paper's metrics of a run, as sweep metrics (`cosim_engine::sweep::Metric`): the
//! preset a sweep file names with `metrics = [...]` (and keeps whole when it names none),
//! and the robustness study's columns, each with its label and unit for the report.
//!
//! "After first contact" starts at the first recorded instant with the tip in the wall
//! (environment.penetration > 0); a run that never touches it has NaN for those.

use cosim_engine::sweep::{After, Metric, Statistic};

/// Band around the desired force within which the force counts as settled (N).
pub const SETTLED_BAND: f64 = 1.0;

/// Where "after first contact" starts (and a fixed-wall run's contact window).
pub const PENETRATION: &str = "environment.penetration";

/// One metric of the paper: its name, what it computes, and its words.
pub struct PaperMetric {
    pub name: &'static str,
    pub signal: &'static str,
    pub statistic: Statistic,
    /// From first contact on (else over the whole run).
    pub after_contact: bool,
    /// What it is, in words (for reports).
    pub label: &'static str,
    pub unit: &'static str,
}

/// The six metrics, in the tables' order.
pub const PAPER_METRICS: [PaperMetric; 6] = [
    PaperMetric {
        name: "force_error_std",
        signal: "controller.error.fx",
        statistic: Statistic::Std,
        after_contact: true,
        label: "normal force-error std after first contact",
        unit: "N",
    },
    PaperMetric {
        name: "peak_impact_force",
        signal: "environment.force.normal",
        statistic: Statistic::Max,
        after_contact: false,
        label: "peak impact force",
        unit: "N",
    },
    PaperMetric {
        name: "max_penetration",
        signal: PENETRATION,
        statistic: Statistic::Max,
        after_contact: false,
        label: "largest penetration",
        unit: "m",
    },
    PaperMetric {
        name: "settle_time",
        signal: "controller.error.fx",
        statistic: Statistic::SettleTime { band: SETTLED_BAND },
        after_contact: true,
        label: "time to settle within ±1 N of f_D",
        unit: "s",
    },
    PaperMetric {
        name: "position_error_std",
        signal: "controller.error.y",
        statistic: Statistic::Std,
        after_contact: true,
        label: "tangential position-error std after first contact",
        unit: "m",
    },
    PaperMetric {
        name: "velocity_error_std",
        signal: "controller.error.vy",
        statistic: Statistic::Std,
        after_contact: true,
        label: "tangential velocity-error std after first contact",
        unit: "m/s",
    },
];

impl PaperMetric {
    /// As the engine computes it.
    pub fn metric(&self) -> Metric {
        Metric {
            name: self.name.to_owned(),
            signal: self.signal.to_owned(),
            statistic: self.statistic,
            after: self.after_contact.then(|| After {
                signal: PENETRATION.to_owned(),
                above: 0.0,
            }),
        }
    }
}

/// The six as the engine computes them.
pub fn paper_metrics() -> Vec<Metric> {
    PAPER_METRICS.iter().map(PaperMetric::metric).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cosim_engine::csv::Table;

    #[test]
    fn the_preset_reads_the_paper_signals_from_first_contact() {
        let n = 5;
        let table = Table {
            headers: vec![
                PENETRATION.into(),
                "controller.error.fx".into(),
                "environment.force.normal".into(),
            ],
            time: (0..n).map(|i| i as f64 * 0.1).collect(),
            columns: vec![
                vec![-1e-3, 1e-4, 2e-4, 1e-4, 1e-4],
                vec![50.0, -20.0, 4.0, 0.5, 0.2],
                vec![0.0, 100.0, 200.0, 100.0, 100.0],
            ],
        };
        let m = paper_metrics();
        let std = |x: &[f64]| {
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
        };
        assert_eq!(m[0].of(&table), std(&[-20.0, 4.0, 0.5, 0.2]));
        assert_eq!(m[1].of(&table), 200.0);
        assert_eq!(m[2].of(&table), 2e-4);
        // Out of the band last at t = 0.2; settled from t = 0.3, contact at 0.1.
        assert!((m[3].of(&table) - 0.2).abs() < 1e-12);
        let names: Vec<&str> = m.iter().map(|m| m.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "force_error_std",
                "peak_impact_force",
                "max_penetration",
                "settle_time",
                "position_error_std",
                "velocity_error_std"
            ]
        );
    }
}
