//! A scenario CSV (the master's result format, read by `cosim_engine::csv::read`) reduced to
//! the signals the report needs.
//!
//! Only the columns in [`Col`] are kept, and a file sampled finer than 1 ms is thinned to
//! the 1 ms grid, the sampling of the paper's statistics.

use cosim_engine::csv::Table;
use std::path::Path;

/// Sampling of the paper's statistics (docs/model.md §8).
pub const STATS_INTERVAL: f64 = 1e-3;

/// The columns the report reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Col {
    TipX,
    TipY,
    TipVx,
    TipVy,
    SensorFx,
    SensorFy,
    PassiveS,
    InContact,
    RefX,
    RefY,
    RefVy,
    RefFx,
    TaskFx,
    TaskFy,
    Tau1,
    Tau2,
    Onsets,
    LiftOffs,
    FirstOnset,
    LastOnset,
    LastLiftOff,
}

impl Col {
    pub const ALL: [Col; 21] = [
        Col::TipX,
        Col::TipY,
        Col::TipVx,
        Col::TipVy,
        Col::SensorFx,
        Col::SensorFy,
        Col::PassiveS,
        Col::InContact,
        Col::RefX,
        Col::RefY,
        Col::RefVy,
        Col::RefFx,
        Col::TaskFx,
        Col::TaskFy,
        Col::Tau1,
        Col::Tau2,
        Col::Onsets,
        Col::LiftOffs,
        Col::FirstOnset,
        Col::LastOnset,
        Col::LastLiftOff,
    ];

    /// The column's header name, `<component>.<variable>`.
    pub fn name(self) -> &'static str {
        match self {
            Col::TipX => "robot.tip.x",
            Col::TipY => "robot.tip.y",
            Col::TipVx => "robot.tip.vx",
            Col::TipVy => "robot.tip.vy",
            Col::SensorFx => "robot.sensor.fx",
            Col::SensorFy => "robot.sensor.fy",
            Col::PassiveS => "robot.passive.s",
            Col::InContact => "robot.event.inContact",
            Col::RefX => "controller.ref.x",
            Col::RefY => "controller.ref.y",
            Col::RefVy => "controller.ref.vy",
            Col::RefFx => "controller.ref.fx",
            Col::TaskFx => "controller.taskForce.fx",
            Col::TaskFy => "controller.taskForce.fy",
            // The torques where they act (docs/model.md §8): a Jacobi master records the
            // controller's own `tau1/2` a step behind the robot.
            Col::Tau1 => "robot.applied.tau1",
            Col::Tau2 => "robot.applied.tau2",
            Col::Onsets => "robot.event.onsets",
            Col::LiftOffs => "robot.event.liftOffs",
            Col::FirstOnset => "robot.event.firstOnset",
            Col::LastOnset => "robot.event.lastOnset",
            Col::LastLiftOff => "robot.event.lastLiftOff",
        }
    }
}

/// One run's signals, sampled on the statistics grid.
#[derive(Clone, Debug)]
pub struct Run {
    pub time: Vec<f64>,
    columns: Vec<Vec<f64>>,
    /// Spacing of the kept samples (s), from the data.
    pub interval: f64,
}

impl Run {
    pub fn col(&self, c: Col) -> &[f64] {
        &self.columns[c as usize]
    }

    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Reads `path`; every column of [`Col`] must be present.
    pub fn load(path: &Path) -> Result<Run, String> {
        Run::from_table(cosim_engine::csv::read(path)?, &path.display().to_string())
    }

    /// The report's columns of `table`; `what` names the source in error messages.
    pub fn from_table(table: Table, what: &str) -> Result<Run, String> {
        let n = table.time.len();
        if n == 0 {
            return Err(format!("{what}: no data rows"));
        }
        // Thinning to the statistics grid, when the rows are an integer fraction of it.
        let t0 = table.time[0];
        let keep: Vec<usize> = match table.time.get(1).map(|t1| STATS_INTERVAL / (t1 - t0)) {
            Some(ratio) if ratio > 1.5 && (ratio - ratio.round()).abs() < 1e-6 => (0..n)
                .filter(|&i| {
                    let k = (table.time[i] - t0) / STATS_INTERVAL;
                    (k - k.round()).abs() < 1e-6
                })
                .collect(),
            _ => (0..n).collect(),
        };
        let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
        let mut columns = Vec::with_capacity(Col::ALL.len());
        for c in Col::ALL {
            let column = table
                .column(c.name())
                .ok_or_else(|| format!("{what}: no column \"{}\" in the header", c.name()))?;
            columns.push(pick(column));
        }
        let time = pick(&table.time);
        let interval = if time.len() > 1 {
            (time[time.len() - 1] - time[0]) / (time.len() - 1) as f64
        } else {
            0.0
        };
        Ok(Run {
            time,
            columns,
            interval,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(dt: f64, rows: usize) -> Table {
        let mut headers = vec!["robot.q1".to_owned()];
        headers.extend(Col::ALL.iter().map(|c| c.name().to_owned()));
        let time: Vec<f64> = (0..rows).map(|i| i as f64 * dt).collect();
        let columns = headers
            .iter()
            .map(|h| match h.as_str() {
                "robot.tip.x" => (0..rows).map(|i| i as f64).collect(),
                _ => vec![0.0; rows],
            })
            .collect();
        Table {
            headers,
            time,
            columns,
        }
    }

    #[test]
    fn keeps_the_named_columns() {
        let run = Run::from_table(table(1e-3, 3), "t").unwrap();
        assert_eq!(run.time, vec![0.0, 1e-3, 2e-3]);
        assert_eq!(run.col(Col::TipX), &[0.0, 1.0, 2.0]);
        assert!((run.interval - 1e-3).abs() < 1e-15);
    }

    #[test]
    fn thins_fine_output_to_the_millisecond_grid() {
        let run = Run::from_table(table(1e-4, 41), "t").unwrap();
        assert_eq!(run.len(), 5);
        assert_eq!(run.col(Col::TipX), &[0.0, 10.0, 20.0, 30.0, 40.0]);
        // A coarser grid is used as it is.
        assert_eq!(Run::from_table(table(2e-3, 4), "t").unwrap().len(), 4);
    }

    #[test]
    fn clear_errors() {
        let mut t = table(1e-3, 2);
        let j = t.headers.iter().position(|h| h == "robot.tip.y").unwrap();
        t.headers.remove(j);
        t.columns.remove(j);
        let e = Run::from_table(t, "a.csv").unwrap_err();
        assert!(e.contains("a.csv") && e.contains("robot.tip.y"), "{e}");
        let e = Run::from_table(table(1e-3, 0), "d.csv").unwrap_err();
        assert!(e.contains("no data"), "{e}");
        let e = Run::load(Path::new("/nonexistent/x.csv")).unwrap_err();
        assert!(e.contains("/nonexistent/x.csv"), "{e}");
    }
}
