//! The controller's torque model as an interface model (docs/model.md §11.2): the ports the
//! controller publishes and the robot reads, and the model's reader and writer.

use contact_physics::torque_model::TorqueModel;
use fmi_export::{Boolean, Real, Values, VarType};

pub const VALID: &str = "torqueModel.valid";
/// Per joint: its torque's c0, then its sensitivities to the columns of
/// `contact_physics::torque_model::MODEL_INPUTS` (q1, q2, qd1, qd2, fx, fy), then to t.
pub const ROWS: [[&str; 8]; 2] = [
    [
        "tau1.c0",
        "dtau1.dq1",
        "dtau1.dq2",
        "dtau1.dqd1",
        "dtau1.dqd2",
        "dtau1.dfx",
        "dtau1.dfy",
        "dtau1.dt",
    ],
    [
        "tau2.c0",
        "dtau2.dq1",
        "dtau2.dq2",
        "dtau2.dqd1",
        "dtau2.dqd2",
        "dtau2.dfx",
        "dtau2.dfy",
        "dtau2.dt",
    ],
];
/// Every port, in the order of [`Variables::handles`], of the FMUs' declarations and of the
/// study's connections.
pub const PORTS: [&str; 17] = crate::concat(&[&[VALID], &ROWS[0], &ROWS[1]]);

/// The [`Variables`] of an FMU that declares the ports with `declare_variables!` under the
/// handle names `TORQUE_MODEL_VALID`, `TAU1_C0`, `DTAU1_DQ1`, ... (the port's name in upper
/// snake case): both FMUs of the model do, and their tests check each handle against
/// [`PORTS`].
#[macro_export]
macro_rules! torque_model_variables {
    () => {
        $crate::torque_model::Variables {
            valid: TORQUE_MODEL_VALID,
            rows: [
                [
                    TAU1_C0, DTAU1_DQ1, DTAU1_DQ2, DTAU1_DQD1, DTAU1_DQD2, DTAU1_DFX, DTAU1_DFY,
                    DTAU1_DT,
                ],
                [
                    TAU2_C0, DTAU2_DQ1, DTAU2_DQ2, DTAU2_DQD1, DTAU2_DQD2, DTAU2_DFX, DTAU2_DFY,
                    DTAU2_DT,
                ],
            ],
        }
    };
}

/// Where one FMU's values hold the model's ports.
#[derive(Clone, Copy, Debug)]
pub struct Variables {
    pub valid: Boolean,
    /// As [`ROWS`].
    pub rows: [[Real; 8]; 2],
}

impl Variables {
    /// The model the values hold, if `torqueModel.valid` says they hold one.
    #[inline]
    pub fn read(&self, v: &Values) -> Option<TorqueModel> {
        v[self.valid].then(|| {
            let mut model = TorqueModel::default();
            for (i, row) in self.rows.iter().enumerate() {
                model.c0[i] = v[row[0]];
                for j in 0..6 {
                    model.dy[(i, j)] = v[row[1 + j]];
                }
                model.dt[i] = v[row[7]];
            }
            model
        })
    }

    /// Writes the model's coefficients; `torqueModel.valid` is the publisher's to set,
    /// since it says whether the torques are modelled at all, not only computed.
    #[inline]
    pub fn write_coefficients(&self, v: &mut Values, model: &TorqueModel) {
        for (i, row) in self.rows.iter().enumerate() {
            v[row[0]] = model.c0[i];
            for j in 0..6 {
                v[row[1 + j]] = model.dy[(i, j)];
            }
            v[row[7]] = model.dt[i];
        }
    }

    /// (type, value reference) of each port, in the order of [`PORTS`].
    pub fn handles(&self) -> [(VarType, u32); 17] {
        let mut out = [(VarType::Boolean, self.valid.0); 17];
        for (i, h) in self.rows.iter().flatten().enumerate() {
            out[1 + i] = (VarType::Real, h.0);
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use contact_physics::torque_model::MODEL_INPUTS;

    /// The names follow the model's columns: `tau<i>.c0`, `dtau<i>.d<y>`, `dtau<i>.dt`.
    #[test]
    fn the_ports_follow_the_models_columns() {
        for (i, row) in ROWS.iter().enumerate() {
            let joint = i + 1;
            assert_eq!(row[0], format!("tau{joint}.c0"));
            for (j, y) in MODEL_INPUTS.iter().enumerate() {
                assert_eq!(row[1 + j], format!("dtau{joint}.d{y}"));
            }
            assert_eq!(row[7], format!("dtau{joint}.dt"));
        }
        assert_eq!(PORTS[0], VALID);
        assert_eq!(PORTS.len(), 1 + 2 * 8);
    }

    /// What one FMU writes, another reads back.
    #[test]
    fn a_written_model_reads_back() {
        let mut model = TorqueModel {
            c0: [1.0, 2.0].into(),
            ..TorqueModel::default()
        };
        model.dy[(1, 4)] = 3.0;
        model.dt[0] = 4.0;
        let rows = [
            std::array::from_fn(|k| Real(k as u32)),
            std::array::from_fn(|k| Real(8 + k as u32)),
        ];
        let handles = Variables {
            valid: Boolean(0),
            rows,
        };
        let mut v = Values {
            reals: vec![0.0; 16],
            integers: Vec::new(),
            booleans: vec![false],
            input_rates: vec![0.0; 16],
        };
        assert_eq!(handles.read(&v), None, "not valid: no model");
        handles.write_coefficients(&mut v, &model);
        v[handles.valid] = true;
        assert_eq!(handles.read(&v), Some(model));
    }
}
