//! The controller's torque as an affine local model (docs/model.md §11.2): what the robot
//! evaluates inside its substeps instead of holding the torque of the last communication
//! point.
//!
//! The sensitivities come from the control law itself, evaluated in dual numbers
//! (forward-mode automatic differentiation, [`crate::scalar`]): exact to rounding, no
//! finite-difference increment to guess. The model is written about the controller's own
//! input point in absolute time, τ ≈ c0 + Σ_j ∂τ/∂y_j · y_j + ∂τ/∂t · t, so a master that
//! lags the connection by a step moves only where it was taken.

use nalgebra::{SMatrix, Vector2};

use crate::controller::{ControllerInputs, ControllerOutput, ControllerParams, ForceRateFilter};
use crate::double_s::Sample;
use crate::scalar::{Scalar, Sensitivity};

/// The variables of the model, in the order of its sensitivity columns: the robot's own
/// outputs q1, q2, qd1, qd2, fx, fy (f = its `sensor.*`).
pub const MODEL_INPUTS: [&str; 6] = ["q1", "q2", "qd1", "qd2", "fx", "fy"];

/// τ(y, t) ≈ c0 + D y + dt · t, for the two joint torques.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TorqueModel {
    /// The model's value at y = 0, t = 0 (N·m); where a torque is clipped, the limit.
    pub c0: Vector2<f64>,
    /// ∂τ_i/∂y_j, row i = joint, column j as in [`MODEL_INPUTS`] (0 where clipped).
    pub dy: SMatrix<f64, 2, 6>,
    /// ∂τ_i/∂t (N·m/s), through the tangential reference and the force-rate filter.
    pub dt: Vector2<f64>,
}

impl TorqueModel {
    /// The modelled torque at the robot's state (q, q̇), its measured force f and time t.
    #[inline]
    pub fn torque(
        &self,
        q: Vector2<f64>,
        qd: Vector2<f64>,
        f: Vector2<f64>,
        t: f64,
    ) -> Vector2<f64> {
        let y = nalgebra::Vector6::new(q.x, q.y, qd.x, qd.y, f.x, f.y);
        self.c0 + self.dy * y + self.dt * t
    }

    /// Whether every coefficient is a finite number.
    pub fn is_finite(&self) -> bool {
        self.c0
            .iter()
            .chain(self.dy.iter())
            .chain(self.dt.iter())
            .all(|x| x.is_finite())
    }
}

/// What the controller knows at one instant, in plain numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControllerPoint {
    pub time: f64,
    pub q: Vector2<f64>,
    pub qd: Vector2<f64>,
    pub force: Vector2<f64>,
    /// The tangential reference at `time`, with its jerk.
    pub reference: Sample,
    /// The memory of the measured-force-rate filter.
    pub filter: ForceRateFilter,
}

impl ControllerParams {
    /// The controller's inputs at `point`, in the number type `T`, from values already in
    /// `T` (so that the dual evaluation sees exactly the f64 one's numbers).
    fn inputs_at<T: Scalar>(
        &self,
        q: Vector2<T>,
        qd: Vector2<T>,
        force: Vector2<T>,
        reference: [T; 3],
        filter_state: T,
    ) -> ControllerInputs<T> {
        ControllerInputs {
            q,
            qd,
            force,
            ref_y: reference[0],
            ref_vy: reference[1],
            ref_ay: reference[2],
            measured_force_rate: (force.x - filter_state) / self.force_rate_tau,
        }
    }

    /// The outputs of the control law at `point` (what [`Self::control`] gives).
    pub fn control_at(&self, point: &ControllerPoint) -> ControllerOutput {
        let r = point.reference;
        self.control(&self.inputs_at(
            point.q,
            point.qd,
            point.force,
            [r.position, r.velocity, r.acceleration],
            point.filter.state,
        ))
    }

    /// The outputs at `point` and the affine model of the torques about it. The seven
    /// derivative directions are q1, q2, qd1, qd2, fx, fy and t; time enters through the
    /// tangential reference (ẏ_D, ÿ_D and the jerk are the derivatives of y_D, ẏ_D and
    /// ÿ_D) and through the force-rate filter's memory, whose rate at `point` is
    /// (fx − memory) / τ.
    pub fn torque_model(&self, point: &ControllerPoint) -> (ControllerOutput, TorqueModel) {
        let var = |x: f64, i: usize| Sensitivity::from_re(x).derivative(i);
        // A value moving with time at `rate`.
        let timed = |x: f64, rate: f64| {
            let mut d = Sensitivity::from_re(x);
            d.eps = num_dual::Derivative::some(nalgebra::SVector::<f64, 7>::ith(6, rate));
            d
        };
        let r = point.reference;
        let memory = point.filter.state;
        let memory_rate = (point.force.x - memory) / self.force_rate_tau;
        let inputs = self.inputs_at(
            Vector2::new(var(point.q.x, 0), var(point.q.y, 1)),
            Vector2::new(var(point.qd.x, 2), var(point.qd.y, 3)),
            Vector2::new(var(point.force.x, 4), var(point.force.y, 5)),
            [
                timed(r.position, r.velocity),
                timed(r.velocity, r.acceleration),
                timed(r.acceleration, r.jerk),
            ],
            timed(memory, memory_rate),
        );
        let out = self.control(&inputs);
        let y = [
            point.q.x,
            point.q.y,
            point.qd.x,
            point.qd.y,
            point.force.x,
            point.force.y,
        ];
        let mut model = TorqueModel::default();
        for (i, tau) in [out.tau.x, out.tau.y].iter().enumerate() {
            let d = tau.eps.unwrap_generic(nalgebra::Const::<7>, nalgebra::U1);
            let mut c0 = tau.value();
            for j in 0..6 {
                model.dy[(i, j)] = d[j];
                c0 -= d[j] * y[j];
            }
            model.dt[i] = d[6];
            model.c0[i] = c0 - d[6] * point.time;
        }
        (real_part(&out), model)
    }
}

/// The values of a dual evaluation's outputs.
fn real_part(out: &ControllerOutput<Sensitivity>) -> ControllerOutput {
    let v = |x: &Sensitivity| x.value();
    ControllerOutput {
        tau: out.tau.map(|x| x.value()),
        error_x: v(&out.error_x),
        error_y: v(&out.error_y),
        error_vx: v(&out.error_vx),
        error_vy: v(&out.error_vy),
        error_fx: v(&out.error_fx),
        error_fy: v(&out.error_fy),
        command: out.command.map(|x| x.value()),
        task_force: out.task_force.map(|x| x.value()),
        singular: out.singular,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::ForceRateSource;
    use crate::double_s::{DoubleS, DoubleSLimits};
    use proptest::prelude::*;

    fn profile() -> DoubleS {
        DoubleS::plan(0.0, 0.45, 0.0, 0.0, DoubleSLimits::default(), 0.0).unwrap()
    }

    /// The controller's torque at `point` moved by `h` along direction `j` (0–5: the
    /// inputs, 6: time, with the reference and the filter memory moving along).
    fn torque_moved(
        c: &ControllerParams,
        point: &ControllerPoint,
        j: usize,
        h: f64,
    ) -> Vector2<f64> {
        let mut p = *point;
        match j {
            0 => p.q.x += h,
            1 => p.q.y += h,
            2 => p.qd.x += h,
            3 => p.qd.y += h,
            4 => p.force.x += h,
            5 => p.force.y += h,
            _ => {
                p.time += h;
                p.reference = profile().eval(p.time);
                // The controller advances its filter with fx held (exactly).
                p.filter.advance(point.force.x, c.force_rate_tau, h);
            }
        }
        c.control_at(&p).tau
    }

    fn point(
        time: f64,
        q: Vector2<f64>,
        qd: Vector2<f64>,
        force: Vector2<f64>,
        memory: f64,
    ) -> ControllerPoint {
        ControllerPoint {
            time,
            q,
            qd,
            force,
            reference: profile().eval(time),
            filter: ForceRateFilter { state: memory },
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]

        #[test]
        fn sensitivities_match_central_differences_of_the_torque(
            time in 0.3..17.0f64,
            q1 in -1.0..1.0f64,
            q2 in prop_oneof![0.4..2.6f64, -2.6..-0.4f64],
            qd1 in -1.0..1.0f64,
            qd2 in -1.0..1.0f64,
            fx in -5.0..60.0f64,
            fy in -5.0..5.0f64,
            memory in -5.0..60.0f64,
            source in prop::sample::select(vec![ForceRateSource::Model, ForceRateSource::Measured]),
        ) {
            let c = ControllerParams { force_rate_source: source, ..ControllerParams::default() };
            let p = point(time, Vector2::new(q1, q2), Vector2::new(qd1, qd2), Vector2::new(fx, fy), memory);
            let (out, model) = c.torque_model(&p);
            // The dual evaluation's values are the f64 law's, bit for bit.
            prop_assert_eq!(out, c.control_at(&p));
            // At the point itself the model gives the torque (to the rounding of c0).
            let at = model.torque(p.q, p.qd, p.force, p.time);
            prop_assert!((at - out.tau).abs().max() <= 1e-9 * (1.0 + out.tau.abs().max()));
            for j in 0..7 {
                let scale = [p.q.x, p.q.y, p.qd.x, p.qd.y, p.force.x, p.force.y, p.time][j]
                    .abs()
                    .max(1.0);
                // Time moves the filter memory on its 1 ms scale: a smaller increment keeps
                // the central difference's own error (h/τ)²/6 below the tolerance.
                let h = if j == 6 { 1e-7 } else { 1e-5 * scale };
                let fd = (torque_moved(&c, &p, j, h) - torque_moved(&c, &p, j, -h)) / (2.0 * h);
                let ad = if j < 6 { Vector2::new(model.dy[(0, j)], model.dy[(1, j)]) } else { model.dt };
                for i in 0..2 {
                    let row = (0..6).map(|k| model.dy[(i, k)].abs()).fold(model.dt[i].abs(), f64::max);
                    prop_assert!(
                        (ad[i] - fd[i]).abs() <= 1e-6 * row.max(1e-3),
                        "∂τ{}/∂{}: AD {} vs central difference {} (row scale {row})",
                        i + 1, ["q1", "q2", "qd1", "qd2", "fx", "fy", "t"][j], ad[i], fd[i]
                    );
                }
            }
        }
    }

    #[test]
    fn a_clipped_torque_is_the_constant_limit() {
        let free = ControllerParams::default();
        let p = point(
            2.0,
            Vector2::new(0.11, 1.57),
            Vector2::new(0.1, -0.2),
            Vector2::new(12.0, 0.5),
            0.0,
        );
        let tau = free.control_at(&p).tau;
        let limited = ControllerParams {
            torque_limits: Vector2::new(tau.x.abs() / 2.0, 0.0),
            ..free
        };
        let (out, model) = limited.torque_model(&p);
        assert_eq!(out.tau.x, tau.x.signum() * tau.x.abs() / 2.0);
        assert_eq!(model.c0.x, out.tau.x);
        assert!(model.dy.row(0).iter().all(|&d| d == 0.0) && model.dt.x == 0.0);
        assert!(
            model.dy.row(1).iter().any(|&d| d != 0.0),
            "the free joint keeps its model"
        );
    }

    #[test]
    fn the_force_law_enters_with_its_gains() {
        // ∂τ/∂fx = M̂ J⁻¹ (−k_NP / K̂, 0) + Jᵀ e_x with the model-based force rate.
        let c = ControllerParams::default();
        let p = point(
            1.0,
            Vector2::new(0.11, 1.57),
            Vector2::zeros(),
            Vector2::zeros(),
            0.0,
        );
        let (_, model) = c.torque_model(&p);
        let arm = c.model.dynamics(p.q, p.qd);
        let j = arm.jacobian;
        let mass = arm.mass + c.tool_mass * j.transpose() * j;
        let expected = mass * (j.try_inverse().unwrap() * Vector2::new(-1e7 / 1e6, 0.0))
            + j.transpose() * Vector2::new(1.0, 0.0);
        for i in 0..2 {
            assert!(
                (model.dy[(i, 4)] - expected[i]).abs() < 1e-12 * expected.abs().max(),
                "{i}"
            );
        }
    }
}
