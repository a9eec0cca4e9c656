//! Two-link planar arm: kinematics and rigid-body dynamics of docs/model.md §2.1.
//!
//! The same [`ArmParams`] serves the plant (the "true" arm) and the controller (its
//! model of the arm), so that model mismatch is a matter of passing different numbers.
//! Gravity acts along −y and the base sits at the origin (docs/model.md §1).

use std::fmt;

use nalgebra::{Matrix2, Vector2};

use crate::math;
use crate::scalar::Scalar;

/// A physical parameter outside its admissible range, named as in docs/model.md §10 so the
/// FMU can hand the message to the user verbatim.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's public name, e.g. `tool.k` or `model.L1`.
    pub parameter: String,
    /// The rejected value.
    pub value: f64,
    /// The rule the value breaks, e.g. "must be <= L1".
    pub rule: String,
}

impl ParamError {
    /// Builds the error for `prefix` + `name`, so callers can namespace a shared check.
    pub fn new(prefix: &str, name: &str, value: f64, rule: impl Into<String>) -> Self {
        Self {
            parameter: format!("{prefix}{name}"),
            value,
            rule: rule.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "parameter `{}` = {}: {}",
            self.parameter, self.value, self.rule
        )
    }
}

impl std::error::Error for ParamError {}

/// Clips each joint torque to `[-limit, limit]` where its limit is > 0; a limit of 0
/// means the actuator is unlimited (docs/model.md §2.1). A clipped torque is the constant
/// limit, so its derivatives are zero.
pub fn clip_torque<T: Scalar>(tau: Vector2<T>, limits: Vector2<f64>) -> Vector2<T> {
    let clip = |t: T, l: f64| {
        if l > 0.0 && t.value() > l {
            T::constant(l)
        } else if l > 0.0 && t.value() < -l {
            T::constant(-l)
        } else {
            t
        }
    };
    Vector2::new(clip(tau.x, limits.x), clip(tau.y, limits.y))
}

/// Sines and cosines of the joint angles, computed once per evaluation (and kept by the
/// robot between its outputs and the first stage of its next step, at the same q).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTrig<T = f64> {
    s1: T,
    c1: T,
    s2: T,
    c2: T,
    s12: T,
    c12: T,
}

/// Those of q = 0, so that a default value is still consistent.
impl Default for JointTrig {
    fn default() -> Self {
        JointTrig::new(Vector2::zeros())
    }
}

impl<T: Scalar> JointTrig<T> {
    /// sin/cos of q1 + q2 by the addition theorem: two `sin_cos` calls instead of three
    /// (they dominate the cost of an evaluation), exact to rounding.
    pub fn new(q: Vector2<T>) -> Self {
        let (s1, c1) = q.x.sin_and_cos();
        let (s2, c2) = q.y.sin_and_cos();
        Self::of_joints(s1, c1, s2, c2)
    }

    fn of_joints(s1: T, c1: T, s2: T, c2: T) -> Self {
        Self {
            s1,
            c1,
            s2,
            c2,
            s12: s1 * c2 + c1 * s2,
            c12: c1 * c2 - s1 * s2,
        }
    }
}

impl JointTrig {
    /// Those of `to`, given that these are those of `from`. An RK4 stage moves the
    /// joints by h q̇ / 2 or h q̇, microradians at the paper's steps: rotating these by
    /// the small angle (its sine and cosine as short Taylor series) is exact to rounding
    /// and costs a few flops instead of two `sin_cos` calls. A larger move is computed
    /// afresh.
    #[inline]
    pub fn moved(&self, from: Vector2<f64>, to: Vector2<f64>) -> Self {
        // Exact when `to` and `from` are within a factor of two (Sterbenz), else off by at
        // most half an ulp of `to`: far below the rounding of the sines themselves.
        let d = to - from;
        if d.x.abs() > SMALL_ANGLE || d.y.abs() > SMALL_ANGLE {
            return Self::new(to);
        }
        let (sd1, cm1) = small_sin_cos_m1(d.x);
        let (sd2, cm2) = small_sin_cos_m1(d.y);
        Self::of_joints(
            self.s1 + (self.s1 * cm1 + self.c1 * sd1),
            self.c1 + (self.c1 * cm1 - self.s1 * sd1),
            self.s2 + (self.s2 * cm2 + self.c2 * sd2),
            self.c2 + (self.c2 * cm2 - self.s2 * sd2),
        )
    }
}

/// Below this angle (rad) the series of [`small_sin_cos_m1`] are exact to rounding: the
/// first omitted terms, x⁷/5040 and x⁶/720, are under 1e-21 of 1.
pub(crate) const SMALL_ANGLE: f64 = 1e-3;

/// (sin x, cos x − 1) for |x| ≤ [`SMALL_ANGLE`]; cos x − 1 rather than cos x keeps the
/// tiny correction's digits when it is added to a cosine.
#[inline]
fn small_sin_cos_m1(x: f64) -> (f64, f64) {
    let x2 = x * x;
    let sin = x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0)));
    let cos_m1 = -0.5 * x2 * (1.0 - x2 * (1.0 / 12.0));
    (sin, cos_m1)
}

/// What the robot outputs of the arm at one state: wrist motion and link energies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmObservation {
    /// The sines and cosines of q it was computed from.
    pub trig: JointTrig,
    pub wrist: Vector2<f64>,
    pub wrist_velocity: Vector2<f64>,
    pub kinetic_energy: f64,
    pub potential_energy: f64,
}

/// The arm's kinematic and dynamic terms at one state (q, q̇), as used by the plant's
/// equations of motion and by the controller's feedback linearization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmDynamics<T: Scalar = f64> {
    /// Wrist point W(q).
    pub wrist: Vector2<T>,
    /// Wrist velocity J q̇.
    pub wrist_velocity: Vector2<T>,
    /// Jacobian J(q).
    pub jacobian: Matrix2<T>,
    /// Velocity-product acceleration J̇ q̇ of the wrist.
    pub jacobian_dot_qd: Vector2<T>,
    /// Mass matrix M(q).
    pub mass: Matrix2<T>,
    /// Coriolis and centrifugal torque C(q, q̇) q̇.
    pub coriolis_qd: Vector2<T>,
    /// Gravity torque G(q).
    pub gravity: Vector2<T>,
}

/// Geometry and mass properties of the two links (docs/model.md §2.1 names in the docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    /// Length of link 1, `L1` (m).
    pub l1: f64,
    /// Length of link 2, `L2` (m).
    pub l2: f64,
    /// Mass of link 1, `m1` (kg).
    pub m1: f64,
    /// Mass of link 2, `m2` (kg).
    pub m2: f64,
    /// Distance from joint 1 to the centre of mass of link 1, `lc1` (m).
    pub lc1: f64,
    /// Distance from joint 2 to the centre of mass of link 2, `lc2` (m).
    pub lc2: f64,
    /// Inertia of link 1 about its centre of mass, `I1` (kg·m²).
    pub i1: f64,
    /// Inertia of link 2 about its centre of mass, `I2` (kg·m²).
    pub i2: f64,
    /// Gravitational acceleration along −y, `g` (m/s²).
    pub g: f64,
}

impl Default for ArmParams {
    /// The paper's Table I arm, modelled as uniform slender rods (docs/model.md §9 item 2).
    fn default() -> Self {
        Self::uniform_rods(0.4, 0.3, 1.0, 0.5, 9.81)
    }
}

impl ArmParams {
    /// Arm made of uniform slender rods (lc = L/2, I = m L²/12), the paper's implicit
    /// assumption since it only gives lengths and masses.
    pub fn uniform_rods(l1: f64, l2: f64, m1: f64, m2: f64, g: f64) -> Self {
        Self {
            l1,
            l2,
            m1,
            m2,
            lc1: 0.5 * l1,
            lc2: 0.5 * l2,
            i1: m1 * l1 * l1 / 12.0,
            i2: m2 * l2 * l2 / 12.0,
            g,
        }
    }

    /// Checks the rules that tie one parameter to another, naming the parameter
    /// `prefix` + its docs/model.md §10 name (`lc2`, `I1`, ...), so the plant passes "" and the
    /// controller passes "model.". The bounds of each parameter alone (L1 > 0, I1 >= 0,
    /// g finite, ...) are the FMU declaration's, which the export layer enforces before
    /// these run: they are not repeated here.
    pub fn validate(&self, prefix: &str) -> Result<(), ParamError> {
        for (name, lc, link, l) in [
            ("lc1", self.lc1, "L1", self.l1),
            ("lc2", self.lc2, "L2", self.l2),
        ] {
            if lc > l {
                return Err(ParamError::new(
                    prefix,
                    name,
                    lc,
                    format!(
                        "must be <= {prefix}{link} = {l} (the centre of mass lies on the link)"
                    ),
                ));
            }
        }
        // A link with its mass on the joint axis and no inertia of its own adds nothing
        // to the mass matrix and leaves it singular.
        for (name, inertia, lc) in [("I1", self.i1, self.lc1), ("I2", self.i2, self.lc2)] {
            if lc == 0.0 && inertia == 0.0 {
                return Err(ParamError::new(
                    prefix,
                    name,
                    inertia,
                    format!(
                        "must be > 0 when the centre of mass lies on the joint axis ({prefix}lc{} = 0)",
                        &name[1..]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Wrist point W(q), the end of link 2, where the tool is mounted.
    pub fn wrist(&self, q: Vector2<f64>) -> Vector2<f64> {
        self.wrist_at(&JointTrig::new(q))
    }

    /// Wrist velocity J(q) q̇.
    pub fn wrist_velocity(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Vector2<f64> {
        self.jacobian(q) * qd
    }

    /// Jacobian J = ∂W/∂q; its rows J_x, J_y map joint rates to the wall-normal and
    /// tangential wrist velocities.
    pub fn jacobian(&self, q: Vector2<f64>) -> Matrix2<f64> {
        self.jacobian_at(&JointTrig::new(q))
    }

    /// Time derivative J̇ along the motion q̇, needed for the task acceleration
    /// J q̈ + J̇ q̇.
    pub fn jacobian_dot(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Matrix2<f64> {
        self.jacobian_dot_at(&JointTrig::new(q), qd)
    }

    /// Joint-space mass matrix M(q) of the two links (Spong §7.4.2).
    pub fn mass_matrix(&self, q: Vector2<f64>) -> Matrix2<f64> {
        self.mass_matrix_at(&JointTrig::new(q))
    }

    /// Coriolis/centrifugal matrix C(q, q̇) in the Christoffel form, so that Ṁ − 2C is
    /// skew-symmetric (the property passivity arguments rely on).
    pub fn coriolis(&self, q: Vector2<f64>, qd: Vector2<f64>) -> Matrix2<f64> {
        self.coriolis_at(&JointTrig::new(q), qd)
    }

    /// Gravity torque G(q) = ∂V/∂q of the links alone (the tool is added by the caller).
    pub fn gravity(&self, q: Vector2<f64>) -> Vector2<f64> {
        self.gravity_at(&JointTrig::new(q))
    }

    /// Every configuration-dependent term at once, sharing one set of sines and
    /// cosines: the plant and the controller evaluate all of them at every call.
    pub fn dynamics<T: Scalar>(&self, q: Vector2<T>, qd: Vector2<T>) -> ArmDynamics<T> {
        self.dynamics_at(&JointTrig::new(q), qd)
    }

    /// [`Self::dynamics`] from the sines and cosines of q already at hand (inlined, so
    /// that a caller not using every term does not compute it).
    #[inline]
    pub fn dynamics_at<T: Scalar>(&self, t: &JointTrig<T>, qd: Vector2<T>) -> ArmDynamics<T> {
        let t = *t;
        let jacobian = self.jacobian_at(&t);
        ArmDynamics {
            wrist: self.wrist_at(&t),
            wrist_velocity: jacobian * qd,
            jacobian,
            jacobian_dot_qd: self.jacobian_dot_at(&t, qd) * qd,
            mass: self.mass_matrix_at(&t),
            coriolis_qd: self.coriolis_at(&t, qd) * qd,
            gravity: self.gravity_at(&t),
        }
    }

    // The terms below are generic over the number type (see `Scalar`). Each product of a
    // parameter and a state-dependent value is written value × parameter, with the
    // parameters' own products grouped as in the f64 formulas of docs/model.md §2.1, so an f64
    // evaluation rounds exactly as the formulas read.

    fn wrist_at<T: Scalar>(&self, t: &JointTrig<T>) -> Vector2<T> {
        Vector2::new(
            t.c1 * self.l1 + t.c12 * self.l2,
            t.s1 * self.l1 + t.s12 * self.l2,
        )
    }

    fn jacobian_at<T: Scalar>(&self, t: &JointTrig<T>) -> Matrix2<T> {
        Matrix2::new(
            t.s1 * -self.l1 - t.s12 * self.l2,
            t.s12 * -self.l2,
            t.c1 * self.l1 + t.c12 * self.l2,
            t.c12 * self.l2,
        )
    }

    fn jacobian_dot_at<T: Scalar>(&self, t: &JointTrig<T>, qd: Vector2<T>) -> Matrix2<T> {
        let w1 = qd.x;
        let w12 = qd.x + qd.y;
        Matrix2::new(
            t.c1 * -self.l1 * w1 - t.c12 * self.l2 * w12,
            t.c12 * -self.l2 * w12,
            t.s1 * -self.l1 * w1 - t.s12 * self.l2 * w12,
            t.s12 * -self.l2 * w12,
        )
    }

    fn mass_matrix_at<T: Scalar>(&self, t: &JointTrig<T>) -> Matrix2<T> {
        let d11 = (t.c2 * (2.0 * self.l1 * self.lc2) + (self.l1 * self.l1 + self.lc2 * self.lc2))
            * self.m2
            + self.m1 * self.lc1 * self.lc1
            + self.i1
            + self.i2;
        let d12 = (t.c2 * (self.l1 * self.lc2) + self.lc2 * self.lc2) * self.m2 + self.i2;
        let d22 = T::constant(self.m2 * self.lc2 * self.lc2 + self.i2);
        Matrix2::new(d11, d12, d12, d22)
    }

    fn coriolis_at<T: Scalar>(&self, t: &JointTrig<T>, qd: Vector2<T>) -> Matrix2<T> {
        let h = t.s2 * (-self.m2 * self.l1 * self.lc2);
        Matrix2::new(h * qd.y, h * (qd.x + qd.y), -h * qd.x, T::zero())
    }

    fn gravity_at<T: Scalar>(&self, t: &JointTrig<T>) -> Vector2<T> {
        let g2 = t.c12 * (self.m2 * self.lc2 * self.g);
        Vector2::new(
            t.c1 * ((self.m1 * self.lc1 + self.m2 * self.l1) * self.g) + g2,
            g2,
        )
    }

    /// Wrist position and velocity and the links' kinetic and potential energy at once,
    /// from one set of sines and cosines (what the robot reports at every output).
    pub fn observe(&self, q: Vector2<f64>, qd: Vector2<f64>) -> ArmObservation {
        let t = JointTrig::new(q);
        ArmObservation {
            trig: t,
            wrist: self.wrist_at(&t),
            wrist_velocity: self.jacobian_at(&t) * qd,
            kinetic_energy: 0.5 * qd.dot(&(self.mass_matrix_at(&t) * qd)),
            potential_energy: self.g
                * (self.m1 * self.lc1 * t.s1 + self.m2 * (self.l1 * t.s1 + self.lc2 * t.s12)),
        }
    }

    /// Kinetic energy ½ q̇ᵀ M q̇ of the two links.
    pub fn link_kinetic_energy(&self, q: Vector2<f64>, qd: Vector2<f64>) -> f64 {
        0.5 * qd.dot(&(self.mass_matrix(q) * qd))
    }

    /// Gravitational potential energy of the two links, zero at the base height, so
    /// that G = ∂V/∂q.
    pub fn link_potential_energy(&self, q: Vector2<f64>) -> f64 {
        let s1 = math::sin(q.x);
        let s12 = math::sin(q.x + q.y);
        self.g * (self.m1 * self.lc1 * s1 + self.m2 * (self.l1 * s1 + self.lc2 * s12))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const Q: Vector2<f64> = Vector2::new(0.1, 1.5);
    const QD: Vector2<f64> = Vector2::new(0.3, -0.2);

    fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
        assert!(
            (actual - expected).abs() <= tol,
            "{what}: {actual:.15} != {expected:.15} (tol {tol:e})"
        );
    }

    fn assert_mat_close(actual: Matrix2<f64>, expected: [[f64; 2]; 2], tol: f64, what: &str) {
        for (r, row) in expected.iter().enumerate() {
            for (c, &e) in row.iter().enumerate() {
                assert_close(actual[(r, c)], e, tol, &format!("{what}[{r},{c}]"));
            }
        }
    }

    #[test]
    fn default_is_table_one_as_uniform_rods() {
        let a = ArmParams::default();
        assert_eq!((a.l1, a.l2, a.m1, a.m2, a.g), (0.4, 0.3, 1.0, 0.5, 9.81));
        assert_eq!((a.lc1, a.lc2), (0.2, 0.15));
        assert_close(a.i1, 1.0 * 0.16 / 12.0, 1e-15, "I1");
        assert_close(a.i2, 0.5 * 0.09 / 12.0, 1e-15, "I2");
        assert!(a.validate("").is_ok());
    }

    #[test]
    fn mass_matrix_matches_test_vector() {
        let m = ArmParams::default().mass_matrix(Q);
        assert_mat_close(
            m,
            [[0.152577565433, 0.017122116050], [0.017122116050, 0.015]],
            1e-10,
            "M",
        );
    }

    #[test]
    fn coriolis_matches_test_vector() {
        let cqd = ArmParams::default().coriolis(Q, QD) * QD;
        assert_close(cqd.x, 0.002393987968, 1e-10, "Cq̇[0]");
        assert_close(cqd.y, 0.002693236464, 1e-10, "Cq̇[1]");
    }

    #[test]
    fn gravity_matches_test_vector() {
        let g = ArmParams::default().gravity(Q);
        assert_close(g.x, 3.882912796018, 1e-10, "G[0]");
        assert_close(g.y, -0.021483548533, 1e-10, "G[1]");
    }

    #[test]
    fn jacobian_matches_test_vector() {
        let j = ArmParams::default().jacobian(Q);
        assert_mat_close(
            j,
            [
                [-0.339805447571, -0.299872080912],
                [0.389241809421, -0.008759856690],
            ],
            1e-10,
            "J",
        );
    }

    #[test]
    fn jacobian_dot_matches_test_vector() {
        let jd = ArmParams::default().jacobian_dot(Q, QD);
        assert_mat_close(
            jd,
            [
                [-0.118524514164, 0.000875985669],
                [-0.041967218089, -0.029987208091],
            ],
            1e-10,
            "J̇",
        );
    }

    #[test]
    fn wrist_matches_test_vector() {
        let w = ArmParams::default().wrist(Q);
        assert_close(w.x, 0.38924, 1e-5, "W.x");
        assert_close(w.y, 0.33981, 1e-5, "W.y");
    }

    /// A few asymmetric states, so that no term vanishes by accident.
    fn sample_states() -> [(Vector2<f64>, Vector2<f64>); 4] {
        [
            (Q, QD),
            (Vector2::new(-0.7, 2.3), Vector2::new(1.1, 0.4)),
            (Vector2::new(2.0, -1.2), Vector2::new(-0.5, 2.5)),
            (Vector2::new(0.3, 0.0), Vector2::new(0.9, -1.7)),
        ]
    }

    /// An arm that is not made of uniform rods, so that lc and I enter independently.
    fn lumpy_arm() -> ArmParams {
        ArmParams {
            l1: 0.45,
            l2: 0.35,
            m1: 1.3,
            m2: 0.7,
            lc1: 0.3,
            lc2: 0.1,
            i1: 0.02,
            i2: 0.004,
            g: 9.81,
        }
    }

    #[test]
    fn jacobian_is_derivative_of_wrist() {
        let arm = lumpy_arm();
        let eps = 1e-6;
        for (q, _) in sample_states() {
            let j = arm.jacobian(q);
            for k in 0..2 {
                let mut dq = Vector2::zeros();
                dq[k] = eps;
                let fd = (arm.wrist(q + dq) - arm.wrist(q - dq)) / (2.0 * eps);
                for r in 0..2 {
                    assert_close(j[(r, k)], fd[r], 1e-9, "J vs ∂W/∂q");
                }
            }
        }
    }

    #[test]
    fn jacobian_dot_is_time_derivative_of_jacobian() {
        let arm = lumpy_arm();
        let eps = 1e-6;
        for (q, qd) in sample_states() {
            let fd = (arm.jacobian(q + qd * eps) - arm.jacobian(q - qd * eps)) / (2.0 * eps);
            let jd = arm.jacobian_dot(q, qd);
            assert!((jd - fd).abs().max() < 1e-8, "J̇ {jd} vs {fd}");
        }
    }

    /// Kinetic energy from the links' centre-of-mass velocities and angular rates,
    /// independent of the closed-form mass matrix.
    fn kinetic_energy_from_bodies(arm: &ArmParams, q: Vector2<f64>, qd: Vector2<f64>) -> f64 {
        let com = |q: Vector2<f64>| {
            let (s1, c1) = math::sin_cos(q.x);
            let (s12, c12) = math::sin_cos(q.x + q.y);
            let c1p = Vector2::new(arm.lc1 * c1, arm.lc1 * s1);
            let c2p = Vector2::new(arm.l1 * c1 + arm.lc2 * c12, arm.l1 * s1 + arm.lc2 * s12);
            (c1p, c2p)
        };
        // The positions are trigonometric, so a central difference of moderate step is
        // accurate to far below the test tolerance.
        let eps = 1e-6;
        let (a1, a2) = com(q + qd * eps);
        let (b1, b2) = com(q - qd * eps);
        let v1 = (a1 - b1) / (2.0 * eps);
        let v2 = (a2 - b2) / (2.0 * eps);
        0.5 * arm.m1 * v1.norm_squared()
            + 0.5 * arm.m2 * v2.norm_squared()
            + 0.5 * arm.i1 * qd.x * qd.x
            + 0.5 * arm.i2 * (qd.x + qd.y).powi(2)
    }

    #[test]
    fn mass_matrix_is_hessian_of_kinetic_energy() {
        let arm = lumpy_arm();
        for (q, qd) in sample_states() {
            let m = arm.mass_matrix(q);
            // The energy is quadratic in q̇: a unit-step second difference is exact.
            let ke = |v: Vector2<f64>| kinetic_energy_from_bodies(&arm, q, v);
            for i in 0..2 {
                for j in 0..2 {
                    let ei = Vector2::ith(i, 1.0);
                    let ej = Vector2::ith(j, 1.0);
                    let h = (ke(qd + ei + ej) - ke(qd + ei - ej) - ke(qd - ei + ej)
                        + ke(qd - ei - ej))
                        / 4.0;
                    assert_close(m[(i, j)], h, 1e-8, "M vs Hessian of T");
                }
            }
            assert_close(
                arm.link_kinetic_energy(q, qd),
                ke(qd),
                1e-9,
                "½ q̇ᵀMq̇ vs body energy",
            );
        }
    }

    #[test]
    fn mdot_minus_two_c_is_skew_symmetric() {
        let arm = lumpy_arm();
        let eps = 1e-6;
        for (q, qd) in sample_states() {
            let mdot =
                (arm.mass_matrix(q + qd * eps) - arm.mass_matrix(q - qd * eps)) / (2.0 * eps);
            let n = mdot - 2.0 * arm.coriolis(q, qd);
            assert!((n + n.transpose()).abs().max() < 1e-8, "Ṁ − 2C = {n}");
        }
    }

    #[test]
    fn coriolis_matches_lagrangian() {
        // Lagrange: C q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q.
        let arm = lumpy_arm();
        let eps = 1e-6;
        for (q, qd) in sample_states() {
            let mdot =
                (arm.mass_matrix(q + qd * eps) - arm.mass_matrix(q - qd * eps)) / (2.0 * eps);
            let mut grad = Vector2::zeros();
            for k in 0..2 {
                let dq = Vector2::ith(k, eps);
                grad[k] = (arm.link_kinetic_energy(q + dq, qd)
                    - arm.link_kinetic_energy(q - dq, qd))
                    / (2.0 * eps);
            }
            let expected = mdot * qd - grad;
            let cqd = arm.coriolis(q, qd) * qd;
            assert!((cqd - expected).abs().max() < 1e-8, "{cqd} vs {expected}");
        }
    }

    #[test]
    fn gravity_is_gradient_of_potential_energy() {
        let arm = lumpy_arm();
        let eps = 1e-6;
        for (q, _) in sample_states() {
            let g = arm.gravity(q);
            for k in 0..2 {
                let dq = Vector2::ith(k, eps);
                let fd = (arm.link_potential_energy(q + dq) - arm.link_potential_energy(q - dq))
                    / (2.0 * eps);
                assert_close(g[k], fd, 1e-8, "G vs ∂V/∂q");
            }
        }
    }

    #[test]
    fn potential_energy_is_zero_with_links_horizontal() {
        assert_eq!(
            ArmParams::default().link_potential_energy(Vector2::zeros()),
            0.0
        );
        // Pointing straight up: m1 g lc1 + m2 g (L1 + lc2).
        let up = ArmParams::default()
            .link_potential_energy(Vector2::new(std::f64::consts::FRAC_PI_2, 0.0));
        assert_close(up, 9.81 * (1.0 * 0.2 + 0.5 * (0.4 + 0.15)), 1e-12, "V up");
    }

    #[test]
    fn dynamics_bundle_matches_individual_terms() {
        let arm = lumpy_arm();
        for (q, qd) in sample_states() {
            let d = arm.dynamics(q, qd);
            assert_eq!(d.wrist, arm.wrist(q));
            assert_eq!(d.jacobian, arm.jacobian(q));
            assert_eq!(d.wrist_velocity, arm.wrist_velocity(q, qd));
            assert_eq!(d.jacobian_dot_qd, arm.jacobian_dot(q, qd) * qd);
            assert_eq!(d.mass, arm.mass_matrix(q));
            assert_eq!(d.coriolis_qd, arm.coriolis(q, qd) * qd);
            assert_eq!(d.gravity, arm.gravity(q));
        }
    }

    #[test]
    fn clip_torque_only_where_limited() {
        let tau = Vector2::new(5.0, -7.0);
        assert_eq!(clip_torque(tau, Vector2::zeros()), tau);
        assert_eq!(
            clip_torque(tau, Vector2::new(2.0, 0.0)),
            Vector2::new(2.0, -7.0)
        );
        assert_eq!(
            clip_torque(tau, Vector2::new(0.0, 3.0)),
            Vector2::new(5.0, -3.0)
        );
        assert_eq!(
            clip_torque(tau, Vector2::new(f64::INFINITY, 10.0)),
            tau,
            "an infinite limit is no limit"
        );
    }

    #[test]
    fn validate_names_each_bad_parameter() {
        let ok = ArmParams::default();
        type Spoil = fn(&mut ArmParams);
        let cases: [(&str, Spoil); 5] = [
            ("lc1", |a| a.lc1 = 0.5),
            ("lc2", |a| a.lc2 = 0.3 + 1e-12),
            ("lc1", |a| a.l1 = 0.1),
            ("I1", |a| {
                a.lc1 = 0.0;
                a.i1 = 0.0;
            }),
            ("I2", |a| {
                a.lc2 = 0.0;
                a.i2 = 0.0;
            }),
        ];
        for (name, spoil) in cases {
            let mut bad = ok;
            spoil(&mut bad);
            for prefix in ["", "model."] {
                let err = bad.validate(prefix).expect_err(name);
                assert_eq!(err.parameter, format!("{prefix}{name}"));
                let msg = err.to_string();
                assert!(
                    msg.starts_with(&format!("parameter `{prefix}{name}` = ")),
                    "{msg}"
                );
            }
        }
        // Boundaries that are allowed.
        let mut edge = ok;
        edge.lc1 = edge.l1;
        edge.lc2 = 0.0;
        edge.i1 = 0.0;
        edge.g = 0.0;
        assert!(edge.validate("").is_ok());
        // What a declaration states is not checked here: the layer refuses it first.
        let declared: [Spoil; 4] = [
            |a| a.m1 = f64::NAN,
            |a| a.i2 = -1.0,
            |a| a.lc2 = -0.01,
            |a| a.g = f64::INFINITY,
        ];
        for spoil in declared {
            let mut declared_only = ok;
            spoil(&mut declared_only);
            assert!(declared_only.validate("").is_ok());
        }
    }

    #[test]
    fn param_error_display() {
        let e = ParamError::new("model.", "lc1", 1.0, "must be <= L1");
        assert_eq!(e.to_string(), "parameter `model.lc1` = 1: must be <= L1");
    }

    fn trig_values(t: &JointTrig) -> [f64; 6] {
        [t.s1, t.c1, t.s2, t.c2, t.s12, t.c12]
    }

    proptest::proptest! {
        /// Moving the sines and cosines by a small angle agrees with `sin_cos` of the
        /// moved angles to rounding (a few 1e-16), over whole turns and every small move.
        #[test]
        fn moving_the_trig_by_a_small_angle_equals_computing_it(
            q1 in -7.0f64..7.0,
            q2 in -7.0f64..7.0,
            d1 in -1e-3f64..1e-3,
            d2 in -1e-3f64..1e-3,
        ) {
            let from = Vector2::new(q1, q2);
            let to = from + Vector2::new(d1, d2);
            let moved = JointTrig::new(from).moved(from, to);
            let direct = JointTrig::new(to);
            for (m, d) in trig_values(&moved).iter().zip(trig_values(&direct)) {
                proptest::prop_assert!((m - d).abs() <= 5e-16, "{m:e} vs {d:e}");
            }
        }
    }

    #[test]
    fn a_large_move_is_computed_afresh() {
        let from = Vector2::new(0.3, -1.2);
        let to = from + Vector2::new(0.5, 2e-3);
        assert_eq!(JointTrig::new(from).moved(from, to), JointTrig::new(to));
    }
}
