//! The rows of the paper's Tables V–XII and the signals behind them (docs/model.md §8).
//!
//! Abbreviations follow the paper's Table XIV: F/S/T = first (rigid), second (spring),
//! third (spring-damper) arm; AN/AT = actual normal/tangential; ND/TD = normal/
//! tangential direction; PT/VT/FT = position/velocity/force trajectory, PE/VE/FE =
//! their errors; FJT/SJT = first/second joint torque; NDD*/TDD* = desired values.

use super::data::{Col, Run};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    Position,
    Velocity,
    Force,
    Torque,
}

impl Quantity {
    pub const ALL: [Quantity; 4] = [
        Quantity::Position,
        Quantity::Velocity,
        Quantity::Force,
        Quantity::Torque,
    ];

    fn letter(self) -> char {
        match self {
            Quantity::Position => 'P',
            Quantity::Velocity => 'V',
            Quantity::Force => 'F',
            Quantity::Torque => 'J',
        }
    }

    /// The table's subject, as a heading says it.
    pub fn plural(self) -> &'static str {
        match self {
            Quantity::Position => "positions",
            Quantity::Velocity => "velocities",
            Quantity::Force => "forces",
            Quantity::Torque => "joint torques",
        }
    }
}

/// Which force the force rows are computed from (docs/model.md §8 reports both).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ForceSource {
    /// The measured interaction force f = `robot.sensor.*` (f = −F at the tool tip).
    Measured,
    /// The controller's task-space force J⁻ᵀτ = `controller.taskForce.*`.
    Task,
}

impl ForceSource {
    pub fn describe(self) -> &'static str {
        match self {
            ForceSource::Measured => "measured contact force f (robot.sensor.fx/fy)",
            ForceSource::Task => "task-space force J⁻ᵀτ (controller.taskForce.fx/fy)",
        }
    }

    pub fn tag(self) -> &'static str {
        match self {
            ForceSource::Measured => "f",
            ForceSource::Task => "J⁻ᵀτ",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// x, the wall normal.
    Normal,
    /// y, along the wall.
    Tangential,
}

impl Axis {
    fn letter(self) -> char {
        match self {
            Axis::Normal => 'N',
            Axis::Tangential => 'T',
        }
    }
}

/// What a table row is the statistics of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    Actual(Quantity, Axis),
    Desired(Quantity, Axis),
    /// Desired − actual, at the tool tip.
    Error(Quantity, Axis),
    /// Joint torque τ1 (0) or τ2 (1), as applied by the robot's actuators.
    Torque(usize),
}

/// One row of a table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub label: String,
    /// The arm (= `tool.kind`: 0 rigid, 1 spring, 2 spring-damper) whose run the row is
    /// computed from; `None` for the common desired rows, taken from any run.
    pub arm: Option<usize>,
    pub signal: Signal,
}

pub const ARM_LETTERS: [char; 3] = ['F', 'S', 'T'];
pub const ARM_NAMES: [&str; 3] = ["rigid", "spring", "spring-damper"];

fn actual(arm: usize, q: Quantity, axis: Axis) -> Row {
    Row {
        label: format!("{}A{}D{}T", ARM_LETTERS[arm], axis.letter(), q.letter()),
        arm: Some(arm),
        signal: Signal::Actual(q, axis),
    }
}

fn error(arm: usize, q: Quantity, axis: Axis) -> Row {
    Row {
        label: format!("{}A{}D{}E", ARM_LETTERS[arm], axis.letter(), q.letter()),
        arm: Some(arm),
        signal: Signal::Error(q, axis),
    }
}

fn desired(q: Quantity, axis: Axis) -> Row {
    Row {
        label: format!("{}DD{}", axis.letter(), q.letter()),
        arm: None,
        signal: Signal::Desired(q, axis),
    }
}

const AXES: [Axis; 2] = [Axis::Normal, Axis::Tangential];

/// The rows of the paper's table for `q`, in the paper's order.
pub fn rows(q: Quantity) -> Vec<Row> {
    let mut rows = Vec::new();
    match q {
        Quantity::Torque => {
            for (arm, letter) in ARM_LETTERS.into_iter().enumerate() {
                for (joint, name) in ["FJT", "SJT"].into_iter().enumerate() {
                    rows.push(Row {
                        label: format!("{letter}A{name}"),
                        arm: Some(arm),
                        signal: Signal::Torque(joint),
                    });
                }
            }
        }
        Quantity::Position | Quantity::Velocity => {
            for arm in 0..3 {
                rows.extend(AXES.map(|a| actual(arm, q, a)));
            }
            rows.extend(AXES.map(|a| desired(q, a)));
            for arm in 0..3 {
                rows.extend(AXES.map(|a| error(arm, q, a)));
            }
        }
        Quantity::Force => {
            for arm in 0..3 {
                rows.extend(AXES.map(|a| actual(arm, q, a)));
            }
            for arm in 0..3 {
                rows.extend(AXES.map(|a| error(arm, q, a)));
            }
            rows.extend(AXES.map(|a| desired(q, a)));
        }
    }
    rows
}

/// The rows of one arm only (every table, both force sources are the caller's).
pub fn arm_rows(q: Quantity, arm: usize) -> Vec<Row> {
    rows(q).into_iter().filter(|r| r.arm == Some(arm)).collect()
}

fn actual_column(q: Quantity, axis: Axis, source: ForceSource) -> Col {
    match (q, axis, source) {
        (Quantity::Position, Axis::Normal, _) => Col::TipX,
        (Quantity::Position, Axis::Tangential, _) => Col::TipY,
        (Quantity::Velocity, Axis::Normal, _) => Col::TipVx,
        (Quantity::Velocity, Axis::Tangential, _) => Col::TipVy,
        (Quantity::Force, Axis::Normal, ForceSource::Measured) => Col::SensorFx,
        (Quantity::Force, Axis::Tangential, ForceSource::Measured) => Col::SensorFy,
        (Quantity::Force, Axis::Normal, ForceSource::Task) => Col::TaskFx,
        (Quantity::Force, Axis::Tangential, ForceSource::Task) => Col::TaskFy,
        (Quantity::Torque, _, _) => unreachable!("torques have no axis"),
    }
}

/// The desired value's column, `None` where it is identically zero (normal velocity,
/// tangential force).
fn desired_column(q: Quantity, axis: Axis) -> Option<Col> {
    match (q, axis) {
        (Quantity::Position, Axis::Normal) => Some(Col::RefX),
        (Quantity::Position, Axis::Tangential) => Some(Col::RefY),
        (Quantity::Velocity, Axis::Normal) => None,
        (Quantity::Velocity, Axis::Tangential) => Some(Col::RefVy),
        (Quantity::Force, Axis::Normal) => Some(Col::RefFx),
        (Quantity::Force, Axis::Tangential) => None,
        (Quantity::Torque, _) => unreachable!("torques have no reference"),
    }
}

impl Signal {
    /// The signal's samples in `run`.
    pub fn values(self, run: &Run, source: ForceSource) -> Vec<f64> {
        let desired = |q, axis| match desired_column(q, axis) {
            Some(c) => run.col(c).to_vec(),
            None => vec![0.0; run.len()],
        };
        match self {
            Signal::Actual(q, axis) => run.col(actual_column(q, axis, source)).to_vec(),
            Signal::Desired(q, axis) => desired(q, axis),
            Signal::Error(q, axis) => desired(q, axis)
                .iter()
                .zip(run.col(actual_column(q, axis, source)))
                .map(|(d, a)| d - a)
                .collect(),
            Signal::Torque(0) => run.col(Col::Tau1).to_vec(),
            Signal::Torque(_) => run.col(Col::Tau2).to_vec(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_follow_the_paper() {
        let labels = |q| rows(q).into_iter().map(|r| r.label).collect::<Vec<_>>();
        assert_eq!(
            labels(Quantity::Position),
            [
                "FANDPT", "FATDPT", "SANDPT", "SATDPT", "TANDPT", "TATDPT", "NDDP", "TDDP",
                "FANDPE", "FATDPE", "SANDPE", "SATDPE", "TANDPE", "TATDPE"
            ]
        );
        assert_eq!(
            labels(Quantity::Force),
            [
                "FANDFT", "FATDFT", "SANDFT", "SATDFT", "TANDFT", "TATDFT", "FANDFE", "FATDFE",
                "SANDFE", "SATDFE", "TANDFE", "TATDFE", "NDDF", "TDDF"
            ]
        );
        assert_eq!(
            labels(Quantity::Torque),
            ["FAFJT", "FASJT", "SAFJT", "SASJT", "TAFJT", "TASJT"]
        );
        assert_eq!(labels(Quantity::Velocity)[7], "TDDV");
    }

    #[test]
    fn every_paper_row_has_a_signal_and_back() {
        for table in super::super::paper::TABLES {
            let ours: Vec<String> = rows(table.quantity).into_iter().map(|r| r.label).collect();
            let theirs: Vec<&str> = table.rows.iter().map(|(l, _)| *l).collect();
            assert_eq!(ours, theirs, "Table {}", table.number);
        }
    }
}
