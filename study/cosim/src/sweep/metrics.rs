//! The numbers a sweep keeps of each run, from its recorded signals.
//!
//! "After first contact" starts at the first recorded instant with the tip in the wall
//! (environment.penetration > 0); a run that never touches it has NaN for those.

use contact_report::Stats;
use cosim_engine::csv::Table;

/// Band around the desired force within which the force counts as settled (N).
pub const SETTLED_BAND: f64 = 1.0;

/// One metric of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Std of the normal force error f_D − f_x after first contact (N).
    ForceErrorStd,
    /// Largest normal contact force of the run (N): the impact peak.
    PeakImpactForce,
    /// Largest penetration of the tip into the wall (m).
    MaxPenetration,
    /// Time from first contact until the force stays within ±1 N of f_D to the end (s);
    /// NaN if it never does.
    SettleTime,
    /// Std of the tangential position error after first contact (m).
    PositionErrorStd,
    /// Std of the tangential velocity error after first contact (m/s).
    VelocityErrorStd,
}

const PENETRATION: &str = "environment.penetration";
const FORCE_NORMAL: &str = "environment.force.normal";
const FORCE_ERROR: &str = "controller.error.fx";
const POSITION_ERROR: &str = "controller.error.y";
const VELOCITY_ERROR: &str = "controller.error.vy";

impl Metric {
    pub const ALL: [Metric; 6] = [
        Metric::ForceErrorStd,
        Metric::PeakImpactForce,
        Metric::MaxPenetration,
        Metric::SettleTime,
        Metric::PositionErrorStd,
        Metric::VelocityErrorStd,
    ];

    /// The metric's name in sweep files and in the table's header.
    pub fn name(self) -> &'static str {
        match self {
            Metric::ForceErrorStd => "force_error_std",
            Metric::PeakImpactForce => "peak_impact_force",
            Metric::MaxPenetration => "max_penetration",
            Metric::SettleTime => "settle_time",
            Metric::PositionErrorStd => "position_error_std",
            Metric::VelocityErrorStd => "velocity_error_std",
        }
    }

    /// What it is, in words (for reports).
    pub fn label(self) -> &'static str {
        match self {
            Metric::ForceErrorStd => "normal force-error std after first contact",
            Metric::PeakImpactForce => "peak impact force",
            Metric::MaxPenetration => "largest penetration",
            Metric::SettleTime => "time to settle within ±1 N of f_D",
            Metric::PositionErrorStd => "tangential position-error std after first contact",
            Metric::VelocityErrorStd => "tangential velocity-error std after first contact",
        }
    }

    /// Its unit.
    pub fn unit(self) -> &'static str {
        match self {
            Metric::ForceErrorStd | Metric::PeakImpactForce => "N",
            Metric::MaxPenetration | Metric::PositionErrorStd => "m",
            Metric::SettleTime => "s",
            Metric::VelocityErrorStd => "m/s",
        }
    }

    pub fn from_name(name: &str) -> Option<Metric> {
        Metric::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The recorded signals it reads.
    pub fn columns(self) -> &'static [&'static str] {
        match self {
            Metric::ForceErrorStd | Metric::SettleTime => &[PENETRATION, FORCE_ERROR],
            Metric::PeakImpactForce => &[FORCE_NORMAL],
            Metric::MaxPenetration => &[PENETRATION],
            Metric::PositionErrorStd => &[PENETRATION, POSITION_ERROR],
            Metric::VelocityErrorStd => &[PENETRATION, VELOCITY_ERROR],
        }
    }

    /// Its value on a run's table (which has [`Metric::columns`]).
    pub fn of(self, run: &Table) -> f64 {
        let column = |name| run.column(name).unwrap_or(&[]);
        let contact = column(PENETRATION).iter().position(|&d| d > 0.0);
        let after = |name| contact.map_or(f64::NAN, |i| Stats::of(&column(name)[i..]).std);
        match self {
            Metric::ForceErrorStd => after(FORCE_ERROR),
            Metric::PositionErrorStd => after(POSITION_ERROR),
            Metric::VelocityErrorStd => after(VELOCITY_ERROR),
            Metric::PeakImpactForce => Stats::of(column(FORCE_NORMAL)).max,
            Metric::MaxPenetration => Stats::of(column(PENETRATION)).max,
            Metric::SettleTime => {
                let Some(first) = contact else {
                    return f64::NAN;
                };
                let error = &column(FORCE_ERROR)[first..];
                // A NaN anywhere is a failed run, as for the statistics.
                if error.iter().any(|e| e.is_nan()) {
                    return f64::NAN;
                }
                match error.iter().rposition(|e| e.abs() > SETTLED_BAND) {
                    None => 0.0,
                    Some(last) if last + 1 == error.len() => f64::NAN,
                    Some(last) => run.time[first + last + 1] - run.time[first],
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(penetration: &[f64], error: &[f64]) -> Table {
        let n = penetration.len();
        Table {
            headers: vec![
                PENETRATION.into(),
                FORCE_ERROR.into(),
                FORCE_NORMAL.into(),
                POSITION_ERROR.into(),
                VELOCITY_ERROR.into(),
            ],
            time: (0..n).map(|i| i as f64 * 0.1).collect(),
            columns: vec![
                penetration.to_vec(),
                error.to_vec(),
                penetration.iter().map(|d| d.max(0.0) * 1e6).collect(),
                vec![0.0; n],
                vec![0.0; n],
            ],
        }
    }

    #[test]
    fn statistics_start_at_first_contact_and_settling_ends_in_the_band() {
        let t = table(
            &[-1e-3, -1e-4, 1e-4, 2e-4, 1.5e-4, 1e-4, 1e-4],
            &[50.0, 50.0, -20.0, 4.0, 0.5, -0.5, 0.2],
        );
        assert_eq!(
            Metric::ForceErrorStd.of(&t),
            Stats::of(&[-20.0, 4.0, 0.5, -0.5, 0.2]).std
        );
        // Out of the band last at index 3 (t = 0.3); settled from t = 0.4, contact at 0.2.
        assert!((Metric::SettleTime.of(&t) - 0.2).abs() < 1e-12);
        assert_eq!(Metric::MaxPenetration.of(&t), 2e-4);
        assert_eq!(Metric::PeakImpactForce.of(&t), 200.0);
        assert_eq!(Metric::PositionErrorStd.of(&t), 0.0);
    }

    #[test]
    fn no_contact_or_no_settling_is_nan() {
        let free = table(&[-1e-3; 4], &[50.0; 4]);
        assert!(Metric::ForceErrorStd.of(&free).is_nan());
        assert!(Metric::SettleTime.of(&free).is_nan());
        let ringing = table(&[1e-4; 4], &[0.0, 3.0, -3.0, 3.0]);
        assert!(Metric::SettleTime.of(&ringing).is_nan());
        let nan = table(&[1e-4; 3], &[0.0, f64::NAN, 0.0]);
        assert!(Metric::SettleTime.of(&nan).is_nan());
    }

    #[test]
    fn names_read_back() {
        for m in Metric::ALL {
            assert_eq!(Metric::from_name(m.name()), Some(m));
        }
        assert_eq!(Metric::from_name("speed"), None);
    }
}
