//! The converged answer of a scenario (docs/model.md §8): the whole loop as one ODE, in
//! process, the controller and the environment's own law evaluated at every stage of
//! error-controlled steps, every contact onset and lift-off located
//! (`Monolithic::step_located`), sampled every millisecond into the columns of a master's
//! result file. The co-simulation at any communication step is compared with it; the
//! report asks for it through [`References`].

use contact_physics::dopri5::Settings;
use contact_physics::system::Signals;
use contact_report::{ReferenceRunner, ReferenceWall};
use contact_system::Scenario;
use cosim_engine::MasterError;
use cosim_engine::csv::{CsvWriter, Table};
use cosim_engine::system::Assignment;
use std::path::Path;

/// The reference's error control: tight enough that a hundred times looser, with a
/// dwell, moves no statistic by a tenth of what docs/model.md §8 allows
/// (`tests/interface_models.rs::the_reference_is_converged`), loose enough to run a
/// variable scenario in half a second.
pub const SETTINGS: Settings = Settings {
    tolerance: 1e-12,
    max_step: f64::INFINITY,
    min_dwell: 0.0,
    max_steps: contact_physics::dopri5::MAX_STEPS,
};

/// Spacing of the reference's samples (s): the statistics' grid.
pub const INTERVAL: f64 = 1e-3;

/// How a column is read off the loop's signals.
pub type Reading = fn(&Signals) -> f64;

/// The columns of a reference table, named as the FMUs' outputs in a master's CSV, each
/// with how it is read off the loop's signals.
pub const COLUMNS: &[(&str, Reading)] = &[
    ("robot.tip.x", |s| s.tip.x),
    ("robot.tip.y", |s| s.tip.y),
    ("robot.tip.vx", |s| s.tip_velocity.x),
    ("robot.tip.vy", |s| s.tip_velocity.y),
    ("robot.sensor.fx", |s| s.sensor.x),
    ("robot.sensor.fy", |s| s.sensor.y),
    ("robot.passive.s", |s| s.state.s),
    ("controller.ref.x", |_| f64::NAN),
    ("controller.ref.y", |s| s.reference.position),
    ("controller.ref.vy", |s| s.reference.velocity),
    ("controller.ref.fx", |_| f64::NAN),
    ("controller.taskForce.fx", |s| s.control.task_force.x),
    ("controller.taskForce.fy", |s| s.control.task_force.y),
    ("controller.tau1", |s| s.control.tau.x),
    ("controller.tau2", |s| s.control.tau.y),
    // Read with the plant's actuator limit and lag in `run`.
    ("robot.applied.tau1", |_| f64::NAN),
    ("robot.applied.tau2", |_| f64::NAN),
];

/// The event columns, as the robot outputs them (`event.*`).
pub const EVENT_COLUMNS: [&str; 6] = [
    "robot.event.inContact",
    "robot.event.onsets",
    "robot.event.liftOffs",
    "robot.event.firstOnset",
    "robot.event.lastOnset",
    "robot.event.lastLiftOff",
];

/// The reference run of `scenario` with `overrides`, to `stop` (its stop time if None),
/// with the error control `settings`.
pub fn run(
    scenario: &Scenario,
    overrides: &[Assignment],
    stop: Option<f64>,
    settings: &Settings,
) -> Result<Table, MasterError> {
    let mut assignments = crate::paper::scenario_assignments(scenario);
    assignments.extend(overrides.iter().cloned());
    let mut system = crate::monolithic::system(&assignments)?;
    let stop = stop.unwrap_or(scenario.stop_time);
    let samples = (stop / INTERVAL).round() as usize;
    let (wall_x, force_ref) = (
        system.params.controller.wall_x,
        system.params.controller.force_ref,
    );
    let mut headers: Vec<String> = COLUMNS.iter().map(|(n, _)| (*n).to_owned()).collect();
    headers.extend(EVENT_COLUMNS.iter().map(|n| (*n).to_owned()));
    let mut columns = vec![Vec::with_capacity(samples + 1); headers.len()];
    let mut time = Vec::with_capacity(samples + 1);
    for k in 0..=samples {
        let s = system.signals();
        let acting = system.params.plant.acting_torque(&s.state, s.control.tau);
        time.push(k as f64 * INTERVAL);
        for (j, (name, get)) in COLUMNS.iter().enumerate() {
            columns[j].push(match *name {
                "controller.ref.x" => wall_x,
                "controller.ref.fx" => force_ref,
                "robot.applied.tau1" => acting.x,
                "robot.applied.tau2" => acting.y,
                _ => get(&s),
            });
        }
        let e = &system.events;
        let n = COLUMNS.len();
        let start = 0.0;
        columns[n].push(f64::from(u8::from(s.contact.in_contact)));
        columns[n + 1].push(e.onsets as f64);
        columns[n + 2].push(e.lift_offs as f64);
        columns[n + 3].push(e.first_onset.unwrap_or(start));
        columns[n + 4].push(e.last_onset.unwrap_or(start));
        columns[n + 5].push(e.last_lift_off.unwrap_or(start));
        if k < samples {
            system.step_located(INTERVAL, settings).map_err(|e| {
                MasterError(format!(
                    "reference of {} at t = {}: {e}",
                    scenario.name, system.time
                ))
            })?;
        }
    }
    Ok(Table {
        headers,
        time,
        columns,
    })
}

/// The rows of `table` at `times` (each a multiple of [`INTERVAL`]): a reference cut to
/// another master's samples, which may begin after the start time.
pub fn at_times(table: Table, times: &[f64]) -> Result<Table, String> {
    let rows: Vec<usize> = times
        .iter()
        .map(|&t| {
            let k = (t / INTERVAL).round();
            let i = k as usize;
            if (t - k * INTERVAL).abs() > 1e-9 || i >= table.time.len() {
                Err(format!(
                    "t = {t} s is not a sample of the reference (every {INTERVAL} s from 0 to {} s)",
                    table.time.last().copied().unwrap_or(0.0)
                ))
            } else {
                Ok(i)
            }
        })
        .collect::<Result<_, _>>()?;
    Ok(Table {
        columns: table
            .columns
            .iter()
            .map(|c| rows.iter().map(|&i| c[i]).collect())
            .collect(),
        time: rows.iter().map(|&i| table.time[i]).collect(),
        headers: table.headers,
    })
}

/// Writes `table` as a master's CSV.
pub fn write(table: &Table, path: &Path) -> Result<(), MasterError> {
    let mut w = CsvWriter::create(path, &table.headers)?;
    let mut row = vec![0.0; table.headers.len()];
    for (i, &t) in table.time.iter().enumerate() {
        for (slot, column) in row.iter_mut().zip(&table.columns) {
            *slot = column[i];
        }
        w.row(t, &row)?;
    }
    w.finish()
}

/// The report's converged references, run in process by [`run`] (the report
/// crate runs nothing itself: it cannot depend on the master).
pub struct References;

impl ReferenceRunner for References {
    fn run(
        &self,
        scenario: &'static Scenario,
        wall: ReferenceWall,
        stop: f64,
    ) -> Result<Table, String> {
        let overrides = match wall {
            ReferenceWall::Scenario => Vec::new(),
            ReferenceWall::HuntCrossley => vec![crate::paper::hunt_crossley()],
        };
        run(scenario, &overrides, Some(stop), &SETTINGS).map_err(|e| e.0)
    }

    fn tolerance(&self) -> f64 {
        SETTINGS.tolerance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: usize) -> Table {
        Table {
            headers: vec!["a".to_owned()],
            time: (0..rows).map(|k| k as f64 * INTERVAL).collect(),
            columns: vec![(0..rows).map(|k| k as f64).collect()],
        }
    }

    #[test]
    fn a_reference_is_cut_to_the_samples_of_another_master() {
        let cut = at_times(table(5), &[1e-3, 2e-3, 4e-3]).unwrap();
        assert_eq!(cut.columns[0], vec![1.0, 2.0, 4.0]);
        assert_eq!(cut.time.len(), 3);
        let e = at_times(table(5), &[1.5e-3]).unwrap_err();
        assert!(e.contains("0.0015") && e.contains("not a sample"), "{e}");
        let e = at_times(table(5), &[9e-3]).unwrap_err();
        assert!(e.contains("0.009"), "{e}");
    }
}
