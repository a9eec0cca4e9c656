//! Hybrid position/force controller with feedback linearization (docs/model.md §4).
//!
//! The controller owns a model of the arm (its own [`ArmParams`] plus a tool mass lumped
//! at the wrist) so that model mismatch against the plant can be studied. It never sees
//! the passive coordinate s. References arrive as plain numbers, so this module does not
//! depend on the trajectory generator.

use nalgebra::{Matrix2, Vector2};

use crate::arm::{ArmParams, ParamError, clip_torque};
use crate::math;
use crate::scalar::Scalar;

fmi_values::choice_enum! {
    /// Where the normal force rate ḟ in the force law comes from (`forceRate.source`).
    #[derive(Default)]
    pub enum ForceRateSource {
        /// ḟ = K̂_env ẋ, Eq. (20) differentiated: bounds the free-space approach speed.
        #[default]
        Model = 0 => "model: kEnv * xdot (Eq. 20 differentiated)",
        /// ḟ from the measured fx through a first-order "dirty derivative" filter.
        Measured = 1 => "measured: filtered derivative of force.fx",
    }
}

/// Gains of the tangential position law (k_TP, k_TV) and normal force law (k_NP, k_NV).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gains {
    /// Tangential position gain k_TP (`gain.kTP`), 1/s².
    pub k_tp: f64,
    /// Tangential velocity gain k_TV (`gain.kTV`), 1/s.
    pub k_tv: f64,
    /// Normal force gain k_NP (`gain.kNP`), 1/s².
    pub k_np: f64,
    /// Normal force-rate gain k_NV (`gain.kNV`), 1/s.
    pub k_nv: f64,
}

impl Gains {
    /// The paper's fixed-environment gains (Table II), used by all default runs.
    pub const FIXED: Gains = Gains {
        k_tp: 1e3,
        k_tv: 1e2,
        k_np: 1e7,
        k_nv: 1e3,
    };

    /// The paper's published variable-environment gains, which never reach the wall in
    /// 22.5 s (docs/model.md §9 item 7).
    pub const PUBLISHED_VARIABLE: Gains = Gains {
        k_tp: 1e3,
        k_tv: 1e2,
        k_np: 1e1,
        k_nv: 1e-2,
    };
}

impl Default for Gains {
    fn default() -> Self {
        Gains::FIXED
    }
}

/// Parameters of the controller FMU that enter the control law (docs/model.md §4, §10).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerParams {
    /// The controller's arm model (`model.L1`, ...).
    pub model: ArmParams,
    /// Tool mass the model lumps at the wrist (`model.toolMass`), kg.
    pub tool_mass: f64,
    /// Feedback gains (`gain.*`).
    pub gains: Gains,
    /// Environment stiffness estimate K̂_env (`kEnv`), N/m.
    pub k_env: f64,
    /// Source of the force rate (`forceRate.source`).
    pub force_rate_source: ForceRateSource,
    /// Time constant of the measured-force-rate filter (`forceRate.tau`), s.
    pub force_rate_tau: f64,
    /// Desired normal force f_D (`ref.fN`), N, in the "robot pushes the wall" sign.
    pub force_ref: f64,
    /// Wall position x_D (`wall.x`), m: reported as the normal position reference.
    pub wall_x: f64,
    /// |det J| below which damped least squares replaces J⁻¹ (`dls.threshold`), m².
    pub dls_threshold: f64,
    /// Damping λ of the damped least squares inverse (`dls.lambda`), m.
    pub dls_lambda: f64,
    /// Torque limits (`limits.tau1`, `limits.tau2`), N·m; 0 = no limit.
    pub torque_limits: Vector2<f64>,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            model: ArmParams::default(),
            tool_mass: 0.1,
            gains: Gains::FIXED,
            k_env: 1e6,
            force_rate_source: ForceRateSource::Model,
            force_rate_tau: 1e-3,
            force_ref: 10.0,
            wall_x: 0.5,
            dls_threshold: 1e-3,
            dls_lambda: 1e-2,
            torque_limits: Vector2::zeros(),
        }
    }
}

/// What the controller reads at one instant: encoders, force sensor and references (in
/// `f64`, or as dual numbers to differentiate the law, see [`Scalar`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControllerInputs<T: Scalar = f64> {
    /// Joint angles q (rad).
    pub q: Vector2<T>,
    /// Joint rates q̇ (rad/s).
    pub qd: Vector2<T>,
    /// Measured interaction force f (N), the force the robot applies on the wall.
    pub force: Vector2<T>,
    /// Tangential position reference y_D (m).
    pub ref_y: T,
    /// Tangential velocity reference ẏ_D (m/s).
    pub ref_vy: T,
    /// Tangential acceleration reference ÿ_D (m/s²).
    pub ref_ay: T,
    /// Filtered rate of the measured fx (N/s); used only with [`ForceRateSource::Measured`].
    pub measured_force_rate: T,
}

/// Torque command plus the diagnostics the controller FMU publishes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControllerOutput<T: Scalar = f64> {
    /// Joint torques τ after the torque limits (N·m).
    pub tau: Vector2<T>,
    /// Normal position error `wall.x` − p_x at the wrist estimate (m).
    pub error_x: T,
    /// Tangential position error y_D − p_y (m).
    pub error_y: T,
    /// Normal velocity error 0 − ṗ_x (m/s).
    pub error_vx: T,
    /// Tangential velocity error ẏ_D − ṗ_y (m/s).
    pub error_vy: T,
    /// Normal force error f_D − fx (N).
    pub error_fx: T,
    /// Tangential force error 0 − fy (N).
    pub error_fy: T,
    /// Task-space acceleration command a = (a_x, a_y) (m/s²).
    pub command: Vector2<T>,
    /// Task-space force J⁻ᵀ τ of the limited torque (N), with the same inverse as τ.
    pub task_force: Vector2<T>,
    /// Whether the Jacobian was near-singular and damped least squares was used.
    pub singular: bool,
}

/// Inverse of the Jacobian for the feedback linearization: exact while |det J| >=
/// `threshold` (and det J ≠ 0), otherwise the damped least squares inverse
/// Jᵀ(J Jᵀ + λ² I)⁻¹, which stays finite at the singularity. Returns the matrix and
/// whether damping was used.
pub fn jacobian_inverse<T: Scalar>(
    j: &Matrix2<T>,
    threshold: f64,
    lambda: f64,
) -> (Matrix2<T>, bool) {
    let det = j[(0, 0)] * j[(1, 1)] - j[(0, 1)] * j[(1, 0)];
    if det.value().abs() >= threshold && det.value() != 0.0 {
        let inv = Matrix2::new(j[(1, 1)], -j[(0, 1)], -j[(1, 0)], j[(0, 0)]).map(|x| x.divide(det));
        return (inv, false);
    }
    // J Jᵀ + λ² I is symmetric positive definite with det >= λ⁴ > 0.
    let a = j * j.transpose() + Matrix2::identity() * T::constant(lambda * lambda);
    let det_a = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    let a_inv = Matrix2::new(a[(1, 1)], -a[(0, 1)], -a[(1, 0)], a[(0, 0)]).map(|x| x.divide(det_a));
    (j.transpose() * a_inv, true)
}

impl ControllerParams {
    /// Checks the rules that tie one parameter to another (those of the arm model) and
    /// names the parameter by its docs/model.md §10 name. The bounds of each parameter alone
    /// (kEnv > 0, gains >= 0, finiteness, ...) are the FMU declaration's, which the export
    /// layer enforces before this runs: they are not repeated here.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.model.validate("model.")
    }

    /// Task-space acceleration command a = (a_x, a_y): Eq. (24) on the normal axis with
    /// a constant force reference (f̈_D = ḟ_D = 0), Eq. (16) on the tangential axis.
    pub fn task_command<T: Scalar>(
        &self,
        inputs: &ControllerInputs<T>,
        wrist: Vector2<T>,
        wrist_velocity: Vector2<T>,
    ) -> Vector2<T> {
        let g = &self.gains;
        let a_y = inputs.ref_ay
            + (inputs.ref_vy - wrist_velocity.y) * g.k_tv
            + (inputs.ref_y - wrist.y) * g.k_tp;
        let force_rate = match self.force_rate_source {
            ForceRateSource::Model => wrist_velocity.x * self.k_env,
            ForceRateSource::Measured => inputs.measured_force_rate,
        };
        let a_x = ((T::zero() - force_rate) * g.k_nv
            + (T::constant(self.force_ref) - inputs.force.x) * g.k_np)
            / self.k_env;
        Vector2::new(a_x, a_y)
    }

    /// Joint torques of the feedback-linearizing hybrid law (Eq. 12),
    /// τ = M̂ J⁻¹ (a − J̇ q̇) + Ĉ q̇ + Ĝ + Jᵀ f, with the model arm carrying the tool mass
    /// at the wrist. The controller has no friction model (τ̂f = 0): friction is one of
    /// the mismatches the study can switch on in the plant.
    pub fn control<T: Scalar>(&self, inputs: &ControllerInputs<T>) -> ControllerOutput<T> {
        // A matrix or vector times a parameter, element by element (the product the f64
        // formula `k * m` makes).
        let scaled = |m: Matrix2<T>, k: f64| m.map(|x| x * k);
        let arm = self.model.dynamics(inputs.q, inputs.qd);
        let j = arm.jacobian;
        let jt = j.transpose();
        let mt = self.tool_mass;
        let jy_t = Vector2::new(j[(1, 0)], j[(1, 1)]);
        let mass = arm.mass + scaled(jt, mt) * j;
        let bias = arm.coriolis_qd
            + (jt * arm.jacobian_dot_qd).map(|x| x * mt)
            + arm.gravity
            + jy_t.map(|x| x * (mt * self.model.g));

        let p = arm.wrist;
        let pd = arm.wrist_velocity;
        let command = self.task_command(inputs, p, pd);
        let (j_inv, singular) = jacobian_inverse(&j, self.dls_threshold, self.dls_lambda);
        let tau_raw = mass * (j_inv * (command - arm.jacobian_dot_qd)) + bias + jt * inputs.force;
        let tau = clip_torque(tau_raw, self.torque_limits);

        ControllerOutput {
            tau,
            error_x: T::constant(self.wall_x) - p.x,
            error_y: inputs.ref_y - p.y,
            error_vx: -pd.x,
            error_vy: inputs.ref_vy - pd.y,
            error_fx: T::constant(self.force_ref) - inputs.force.x,
            error_fy: -inputs.force.y,
            command,
            task_force: j_inv.transpose() * tau,
            singular,
        }
    }
}

/// First-order low-pass of the measured fx whose output rate is a "dirty derivative"
/// of fx (transfer s / (τ s + 1)): a bare finite difference of a chattering contact
/// force would be useless as ḟ.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceRateFilter {
    /// Filtered force (N).
    pub state: f64,
}

impl ForceRateFilter {
    /// Filter at rest on `initial_fx`, so the first rate reads zero.
    pub fn new(initial_fx: f64) -> Self {
        Self { state: initial_fx }
    }

    /// Estimated force rate (fx − state) / τ, N/s.
    pub fn rate(&self, fx: f64, tau: f64) -> f64 {
        (fx - self.state) / tau
    }

    /// Advances the filter by `h` with fx held, exactly (no step-size limit).
    pub fn advance(&mut self, fx: f64, tau: f64, h: f64) {
        self.state = fx + (self.state - fx) * math::exp(-h / tau);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{PlantInputs, PlantParams, PlantState, ToolKind};
    use proptest::prelude::*;

    fn inputs_at(q: Vector2<f64>, qd: Vector2<f64>) -> ControllerInputs {
        ControllerInputs {
            q,
            qd,
            ..ControllerInputs::default()
        }
    }

    #[test]
    fn enum_round_trips_through_i32() {
        assert_eq!(ForceRateSource::try_from(0), Ok(ForceRateSource::Model));
        assert_eq!(ForceRateSource::try_from(1), Ok(ForceRateSource::Measured));
        assert_eq!(ForceRateSource::try_from(2), Err(2));
    }

    #[test]
    fn defaults_follow_the_model() {
        let c = ControllerParams::default();
        assert_eq!(c.gains, Gains::FIXED);
        assert_eq!(
            (c.gains.k_tp, c.gains.k_tv, c.gains.k_np, c.gains.k_nv),
            (1e3, 1e2, 1e7, 1e3)
        );
        let p = Gains::PUBLISHED_VARIABLE;
        assert_eq!((p.k_tp, p.k_tv, p.k_np, p.k_nv), (1e3, 1e2, 1e1, 1e-2));
        assert_eq!((c.k_env, c.tool_mass, c.force_rate_tau), (1e6, 0.1, 1e-3));
        assert_eq!((c.force_ref, c.wall_x), (10.0, 0.5));
        assert_eq!((c.dls_threshold, c.dls_lambda), (1e-3, 1e-2));
        assert_eq!(c.model, ArmParams::default());
        assert!(c.validate().is_ok());
    }

    /// The controller's task acceleration under its own torque, when the plant is its
    /// model: exactly `a` if the linearization is right.
    fn plant_task_acceleration(
        plant: &PlantParams,
        q: Vector2<f64>,
        qd: Vector2<f64>,
        tau: Vector2<f64>,
        contact: Vector2<f64>,
    ) -> Vector2<f64> {
        let state = PlantState {
            q,
            qd,
            ..PlantState::default()
        };
        let inputs = PlantInputs {
            tau,
            contact,
            tau_dist: Vector2::zeros(),
        };
        let (qdd, _) = plant.accelerations(&state, &inputs);
        plant.arm.jacobian(q) * qdd + plant.arm.jacobian_dot(q, qd) * qd
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]

        #[test]
        fn feedback_linearization_is_exact_on_a_matching_plant(
            q1 in -3.0..3.0f64,
            q2 in prop_oneof![0.3..2.8f64, -2.8..-0.3f64],
            qd1 in -2.0..2.0f64,
            qd2 in -2.0..2.0f64,
            ref_y in 0.0..0.5f64,
            ref_vy in -0.05..0.05f64,
            ref_ay in -0.01..0.01f64,
            fx in -5.0..40.0f64,
            fy in -5.0..5.0f64,
            source in prop::sample::select(vec![ForceRateSource::Model, ForceRateSource::Measured]),
        ) {
            let q = Vector2::new(q1, q2);
            let qd = Vector2::new(qd1, qd2);
            let plant = PlantParams::default(); // rigid tool, 0.1 kg, no friction
            let ctrl = ControllerParams {
                force_rate_source: source,
                ..ControllerParams::default()
            };
            prop_assert_eq!(plant.tool.kind, ToolKind::Rigid);
            // Free space (measured force 0), and in contact with the sensor at the tip
            // (f = −F), where the Jᵀ f term must cancel the contact exactly.
            for force in [Vector2::zeros(), Vector2::new(fx, fy)] {
                let out = ctrl.control(&ControllerInputs {
                    q,
                    qd,
                    force,
                    ref_y,
                    ref_vy,
                    ref_ay,
                    measured_force_rate: 123.0,
                });
                prop_assert!(!out.singular);
                let acc = plant_task_acceleration(&plant, q, qd, out.tau, -force);
                let scale = out.command.abs().max().max(1.0);
                prop_assert!(
                    (acc - out.command).abs().max() <= 1e-9 * scale,
                    "task acceleration {} vs command {}", acc, out.command
                );
            }
        }
    }

    #[test]
    fn dls_is_used_at_the_stretched_singularity_and_stays_finite() {
        let ctrl = ControllerParams::default();
        for q in [Vector2::new(0.3, 0.0), Vector2::new(-1.0, 1e-6)] {
            let out = ctrl.control(&ControllerInputs {
                force: Vector2::new(3.0, -1.0),
                ref_y: 0.2,
                ..inputs_at(q, Vector2::new(0.1, -0.2))
            });
            assert!(out.singular, "q2 = {}", q.y);
            let all = [
                out.tau.x,
                out.tau.y,
                out.task_force.x,
                out.task_force.y,
                out.command.x,
                out.command.y,
            ];
            assert!(all.iter().all(|v| v.is_finite()), "{out:?}");
        }
        // Away from it the exact inverse is used.
        let out = ctrl.control(&inputs_at(Vector2::new(0.3, 1.0), Vector2::zeros()));
        assert!(!out.singular);
    }

    #[test]
    fn jacobian_inverse_switches_at_the_threshold() {
        let arm = ArmParams::default();
        let j = arm.jacobian(Vector2::new(0.2, 1.3));
        let (inv, singular) = jacobian_inverse(&j, 1e-3, 1e-2);
        assert!(!singular);
        assert!((inv * j - Matrix2::identity()).abs().max() < 1e-12);

        let j0 = arm.jacobian(Vector2::new(0.2, 0.0));
        assert_eq!(j0.determinant(), 0.0);
        let (dls, singular) = jacobian_inverse(&j0, 1e-3, 1e-2);
        assert!(singular);
        let lambda2 = 1e-4;
        let expected = j0.transpose()
            * (j0 * j0.transpose() + Matrix2::identity() * lambda2)
                .try_inverse()
                .unwrap();
        assert!((dls - expected).abs().max() < 1e-9);
        // Even a zero threshold must not divide by a zero determinant.
        let (dls, singular) = jacobian_inverse(&j0, 0.0, 1e-2);
        assert!(singular && dls.iter().all(|v| v.is_finite()));
        // det J = L1 L2 sin q2: just below the threshold damping takes over.
        let q2 = math::asin(0.9e-3 / (0.4 * 0.3));
        assert!(jacobian_inverse(&arm.jacobian(Vector2::new(0.2, q2)), 1e-3, 1e-2).1);
        let q2 = math::asin(1.1e-3 / (0.4 * 0.3));
        assert!(!jacobian_inverse(&arm.jacobian(Vector2::new(0.2, q2)), 1e-3, 1e-2).1);
    }

    #[test]
    fn errors_are_desired_minus_actual_at_the_wrist() {
        let ctrl = ControllerParams::default();
        let q = Vector2::new(0.109190, 1.570883);
        let qd = Vector2::new(0.2, -0.1);
        let arm = ArmParams::default();
        let p = arm.wrist(q);
        let v = arm.jacobian(q) * qd;
        let out = ctrl.control(&ControllerInputs {
            force: Vector2::new(4.0, 1.5),
            ref_y: 0.35,
            ref_vy: 0.03,
            ref_ay: 0.0,
            ..inputs_at(q, qd)
        });
        assert!((out.error_x - (0.5 - p.x)).abs() < 1e-15);
        assert!(out.error_x > 0.13, "the wrist starts short of the wall");
        assert!((out.error_y - (0.35 - p.y)).abs() < 1e-15);
        assert_eq!(out.error_vx, -v.x);
        assert!((out.error_vy - (0.03 - v.y)).abs() < 1e-15);
        assert_eq!(out.error_fx, 10.0 - 4.0);
        assert_eq!(out.error_fy, -1.5);
    }

    #[test]
    fn force_law_pushes_toward_the_wall_until_the_speed_bound() {
        let ctrl = ControllerParams::default();
        let arm = ArmParams::default();
        let q = Vector2::new(0.109190, 1.570883);
        // At rest in free space: a_x = k_NP f_D / K̂ = 100 m/s² toward the wall.
        let out = ctrl.control(&inputs_at(q, Vector2::zeros()));
        assert!((out.command.x - 100.0).abs() < 1e-9);
        // At the bound k_NP f_D / (k_NV K̂) = 0.1 m/s the command vanishes.
        let qd = arm.jacobian(q).try_inverse().unwrap() * Vector2::new(0.1, 0.0);
        let out = ctrl.control(&inputs_at(q, qd));
        assert!(out.command.x.abs() < 1e-9, "{}", out.command.x);
        // The measured source ignores ẋ and uses the supplied rate.
        let measured = ControllerParams {
            force_rate_source: ForceRateSource::Measured,
            ..ctrl
        };
        let out = measured.control(&ControllerInputs {
            measured_force_rate: 2e4,
            ..inputs_at(q, qd)
        });
        assert!((out.command.x - (1e3 * -2e4 + 1e7 * 10.0) / 1e6).abs() < 1e-9);
        // Tangential law: position and velocity errors feed back with their gains.
        let out = ctrl.control(&ControllerInputs {
            ref_y: arm.wrist(q).y + 1e-3,
            ref_vy: 2e-3,
            ref_ay: 5e-3,
            ..inputs_at(q, Vector2::zeros())
        });
        assert!((out.command.y - (5e-3 + 1e2 * 2e-3 + 1e3 * 1e-3)).abs() < 1e-9);
    }

    #[test]
    fn torque_limits_clip_and_task_force_follows_the_clipped_torque() {
        let q = Vector2::new(0.109190, 1.570883);
        let free = ControllerParams::default();
        let raw = free.control(&inputs_at(q, Vector2::zeros()));
        let limit = Vector2::new(raw.tau.x.abs() / 2.0, 0.0);
        let limited = ControllerParams {
            torque_limits: limit,
            ..free
        };
        let out = limited.control(&inputs_at(q, Vector2::zeros()));
        assert_eq!(out.tau.x, raw.tau.x.signum() * limit.x);
        assert_eq!(out.tau.y, raw.tau.y);
        let j = free.model.jacobian(q);
        let expected = j.transpose().try_inverse().unwrap() * out.tau;
        assert!((out.task_force - expected).abs().max() < 1e-9);
        assert_eq!(out.command, raw.command);
    }

    #[test]
    fn task_force_is_the_torque_mapped_to_the_task_space() {
        let ctrl = ControllerParams::default();
        let q = Vector2::new(0.4, 1.2);
        let out = ctrl.control(&ControllerInputs {
            force: Vector2::new(10.0, 0.0),
            ..inputs_at(q, Vector2::new(0.1, 0.1))
        });
        let j = ctrl.model.jacobian(q);
        assert!((j.transpose() * out.task_force - out.tau).abs().max() < 1e-9);
    }

    #[test]
    fn validate_names_each_bad_parameter() {
        type Spoil = fn(&mut ControllerParams);
        let cases: [(&str, Spoil); 3] = [
            ("model.lc2", |c| c.model.lc2 = 1.0),
            ("model.lc1", |c| c.model.l1 = 0.1),
            ("model.I1", |c| {
                c.model.lc1 = 0.0;
                c.model.i1 = 0.0;
            }),
        ];
        for (name, spoil) in cases {
            let mut c = ControllerParams::default();
            spoil(&mut c);
            let err = c.validate().expect_err(name);
            assert_eq!(err.parameter, name, "{err}");
            assert!(
                err.to_string()
                    .starts_with(&format!("parameter `{name}` = "))
            );
        }
        let massless = ControllerParams {
            tool_mass: 0.0,
            dls_threshold: 0.0,
            ..ControllerParams::default()
        };
        assert!(massless.validate().is_ok());
    }

    #[test]
    fn force_rate_filter_starts_at_rest() {
        let f = ForceRateFilter::new(7.0);
        assert_eq!(f.state, 7.0);
        assert_eq!(f.rate(7.0, 1e-3), 0.0);
        assert_eq!(f.rate(8.0, 1e-3), 1e3);
    }

    #[test]
    fn force_rate_filter_discretization_is_exact() {
        let tau = 1e-3;
        let mut once = ForceRateFilter::new(0.0);
        once.advance(10.0, tau, 2e-3);
        assert!((once.state - 10.0 * (1.0 - math::exp(-2.0))).abs() < 1e-12);
        // Exact for a held input: splitting the step changes nothing.
        let mut split = ForceRateFilter::new(0.0);
        for _ in 0..8 {
            split.advance(10.0, tau, 2.5e-4);
        }
        assert!((split.state - once.state).abs() < 1e-12);
        // A step far longer than τ lands on the input, never overshooting.
        let mut long = ForceRateFilter::new(-3.0);
        long.advance(5.0, tau, 1.0);
        assert_eq!(long.state, 5.0);
    }

    #[test]
    fn force_rate_filter_tracks_a_ramp() {
        let (tau, h, slope) = (1e-3, 1e-6, 250.0);
        let mut filter = ForceRateFilter::new(0.0);
        let mut t = 0.0;
        for _ in 0..20_000 {
            filter.advance(slope * t, tau, h);
            t += h;
        }
        // With fx held over each step the estimate lags by h/2: a relative error of
        // h / (2τ) = 5e-4 on top of the e^(−20) transient.
        let rate = filter.rate(slope * t, tau);
        assert!((rate - slope).abs() < 1e-3 * slope, "{rate}");
    }
}
