//! The arm's nine parameters (docs/model.md §10), which the robot declares for its plant (`L1`,
//! ...) and the controller for its model of the plant (`model.L1`, ...): one reader of them.

use contact_physics::arm::ArmParams;
use fmi_export::{Real, Values, VarType};

/// The parameters' names after the FMU's prefix, in the order of [`Variables::handles`]
/// (the names `ArmParams::validate` reports with the same prefix).
pub const NAMES: [&str; 9] = ["L1", "L2", "m1", "m2", "lc1", "lc2", "I1", "I2", "g"];

/// Where one FMU's values hold the arm's parameters.
#[derive(Clone, Copy, Debug)]
pub struct Variables {
    pub l1: Real,
    pub l2: Real,
    pub m1: Real,
    pub m2: Real,
    pub lc1: Real,
    pub lc2: Real,
    pub i1: Real,
    pub i2: Real,
    pub g: Real,
}

impl Variables {
    /// The arm the values describe.
    pub fn read(&self, v: &Values) -> ArmParams {
        ArmParams {
            l1: v[self.l1],
            l2: v[self.l2],
            m1: v[self.m1],
            m2: v[self.m2],
            lc1: v[self.lc1],
            lc2: v[self.lc2],
            i1: v[self.i1],
            i2: v[self.i2],
            g: v[self.g],
        }
    }

    /// (type, value reference) of each parameter, in the order of [`NAMES`].
    pub fn handles(&self) -> [(VarType, u32); 9] {
        [
            self.l1, self.l2, self.m1, self.m2, self.lc1, self.lc2, self.i1, self.i2, self.g,
        ]
        .map(|h| (VarType::Real, h.0))
    }
}
