//! Robot plant of docs/model.md §2.1–2.3: the arm, a tool with an optional passive
//! prismatic degree of freedom along world x, joint friction, actuator limits and the
//! force sensor; its rates, and fixed-step RK4 for a step with every input held (the
//! driven steps integrate the same rates with Dormand–Prince: `coupled`, `dopri5`).
//!
//! Generalized coordinates are (q1, q2, s), s being the compression of the passive
//! element, so the tip is T = W(q) − (s, 0). For the rigid tool s ≡ 0.

use nalgebra::{Matrix2, Vector2};

use crate::arm::{ArmDynamics, ArmParams, JointTrig, ParamError, clip_torque};
use crate::math;

/// Stiffness of the stroke end stops (N/m), stiff enough that the stroke is respected
/// to well under a millimetre at contact forces of tens of newtons.
pub const END_STOP_STIFFNESS: f64 = 1e7;
/// Damping of the stroke end stops (N·s/m), so an impact on a stop loses energy.
pub const END_STOP_DAMPING: f64 = 1e3;

/// The state-dependent outputs of the plant (see [`PlantParams::observe`]).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PlantObservation {
    /// The sines and cosines of q (for [`PlantParams::advance_from`]).
    pub trig: JointTrig,
    pub tip: Vector2<f64>,
    pub tip_velocity: Vector2<f64>,
    pub kinetic_energy: f64,
    pub potential_energy: f64,
}

/// Default initial joint angles (rad) of docs/model.md §2.4: the tip 0.1351 m from the wall.
pub const DEFAULT_INITIAL_Q: Vector2<f64> = Vector2::new(0.109190, 1.570883);

fmi_values::choice_enum! {
    /// How the tool is attached to the wrist (`tool.kind`).
    #[derive(Default)]
    pub enum ToolKind {
        /// Tool fixed to the wrist: tip T = W.
        #[default]
        Rigid = 0 => "rigid",
        /// Passive prismatic joint along x held by a spring K_p (no damper).
        Spring = 1 => "spring",
        /// As `Spring`, with a viscous damper B_p in parallel.
        SpringDamper = 2 => "spring-damper",
    }
}

impl ToolKind {
    /// Whether the tool has the passive degree of freedom s.
    pub fn is_compliant(self) -> bool {
        self != ToolKind::Rigid
    }
}

fmi_values::choice_enum! {
    /// Where the force sensor sits (`sensor.location`, docs/model.md §2.3).
    #[derive(Default)]
    pub enum SensorLocation {
        /// At the tool tip: reads the contact force, f = −F.
        #[default]
        Tip = 0 => "tool tip",
        /// At the wrist flange: reads what the passive element transmits.
        Wrist = 1 => "wrist, between flange and passive module",
    }
}

/// Joint friction τf = b ⊙ q̇ + fc ⊙ tanh(q̇ / v_eps); the tanh keeps the Coulomb term
/// smooth so the fixed-step integrator needs no event handling.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionParams {
    /// Viscous coefficients b (`friction.b1`, `friction.b2`), N·m·s/rad.
    pub viscous: Vector2<f64>,
    /// Coulomb levels fc (`friction.fc1`, `friction.fc2`), N·m.
    pub coulomb: Vector2<f64>,
    /// Velocity scale of the Coulomb smoothing, rad/s.
    pub v_eps: f64,
}

impl Default for FrictionParams {
    fn default() -> Self {
        Self {
            viscous: Vector2::zeros(),
            coulomb: Vector2::zeros(),
            v_eps: 1e-3,
        }
    }
}

impl FrictionParams {
    /// Friction torque opposing the joint rates q̇.
    pub fn torque(&self, qd: Vector2<f64>) -> Vector2<f64> {
        // The tanh is skipped when its level is zero (the default): it is the costliest
        // term of the plant's right-hand side.
        let joint = |b: f64, fc: f64, v: f64| {
            let coulomb = if fc == 0.0 {
                0.0
            } else {
                fc * math::tanh(v / self.v_eps)
            };
            b * v + coulomb
        };
        Vector2::new(
            joint(self.viscous.x, self.coulomb.x, qd.x),
            joint(self.viscous.y, self.coulomb.y, qd.y),
        )
    }
}

/// The tool and its passive element (docs/model.md §2.2).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolParams {
    /// Attachment kind (`tool.kind`).
    pub kind: ToolKind,
    /// Tool mass m_t (`tool.mass`), kg; lumped at the tip.
    pub mass: f64,
    /// Spring stiffness K_p (`tool.k`), N/m.
    pub k: f64,
    /// Damper B_p (`tool.d`), N·s/m; only the spring-damper kind uses it.
    pub d: f64,
    /// Lower stroke limit on s, m (−inf = none).
    pub s_min: f64,
    /// Upper stroke limit on s, m (+inf = none).
    pub s_max: f64,
}

impl Default for ToolParams {
    fn default() -> Self {
        Self {
            kind: ToolKind::Rigid,
            mass: 0.1,
            k: 1e3,
            d: 75.0,
            s_min: f64::NEG_INFINITY,
            s_max: f64::INFINITY,
        }
    }
}

impl ToolParams {
    /// Effective damper B_p: `tool.d` for the spring-damper kind, 0 otherwise, so that
    /// switching `tool.kind` alone turns the damper on and off.
    pub fn damping(&self) -> f64 {
        match self.kind {
            ToolKind::SpringDamper => self.d,
            ToolKind::Rigid | ToolKind::Spring => 0.0,
        }
    }

    /// Force of the stroke end stops, positive when it pushes s down (like the spring).
    /// It acts only beyond a limit and never pulls the tool into the stop: a stop that
    /// pulled would be a glue, not a stop.
    pub fn end_stop_force(&self, s: f64, sd: f64) -> f64 {
        if s > self.s_max {
            (END_STOP_STIFFNESS * (s - self.s_max) + END_STOP_DAMPING * sd).max(0.0)
        } else if s < self.s_min {
            (END_STOP_STIFFNESS * (s - self.s_min) + END_STOP_DAMPING * sd).min(0.0)
        } else {
            0.0
        }
    }

    /// Force the passive element transmits between wrist and tool, K_p s + B_p ṡ plus
    /// the end stops (positive: it pushes the tool toward +x and the wrist toward −x).
    /// Zero for the rigid kind, whose reaction is internal to the arm.
    pub fn element_force(&self, s: f64, sd: f64) -> f64 {
        if self.kind.is_compliant() {
            self.k * s + self.damping() * sd + self.end_stop_force(s, sd)
        } else {
            0.0
        }
    }

    /// Elastic energy stored in the spring and in any compressed end stop.
    pub fn stored_energy(&self, s: f64) -> f64 {
        if !self.kind.is_compliant() {
            return 0.0;
        }
        let overshoot = if s > self.s_max {
            s - self.s_max
        } else if s < self.s_min {
            s - self.s_min
        } else {
            0.0
        };
        0.5 * self.k * s * s + 0.5 * END_STOP_STIFFNESS * overshoot * overshoot
    }
}

/// Everything the robot FMU's physics needs (docs/model.md §2 and §10 names in the docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantParams {
    /// The true arm (`L1`, `m1`, ...).
    pub arm: ArmParams,
    /// The tool and passive element (`tool.*`).
    pub tool: ToolParams,
    /// Joint friction (`friction.*`).
    pub friction: FrictionParams,
    /// Actuator limits |τi| <= τmax,i (`limits.tau1`, `limits.tau2`); 0 = no limit.
    pub torque_limits: Vector2<f64>,
    /// Time constant T of the actuators' first-order torque lag (`actuator.lag`, s; 0 =
    /// none): the applied torque τa is then a state, T τ̇a = sat(τc) − τa.
    pub actuator_lag: f64,
    /// Force sensor location (`sensor.location`).
    pub sensor_location: SensorLocation,
    /// The sensor's constant offset, added to every reading (`sensor.bias.fx`, `.fy`, N).
    pub sensor_bias: Vector2<f64>,
    /// An impact whose contact would last less than this comes to rest on the surface
    /// where the free and the contact dynamics both press the tip on (`contact.restTime`,
    /// s; 0 never, see [`crate::resting`]). Only the driven steps with a normal law
    /// have contact events.
    pub rest_time: f64,
}

/// State of the plant: joint angles and rates, and the passive compression s and its
/// rate (both held at zero for the rigid tool).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PlantState {
    /// Joint angles q (rad).
    pub q: Vector2<f64>,
    /// Joint rates q̇ (rad/s).
    pub qd: Vector2<f64>,
    /// Compression s of the passive element (m).
    pub s: f64,
    /// Compression rate ṡ (m/s).
    pub sd: f64,
    /// The torque the actuators apply, τa (N·m): a state while the actuator lag is set,
    /// unused (and left as it is) otherwise.
    pub tau: Vector2<f64>,
}

impl PlantState {
    /// The arm at rest at `q` with the passive element relaxed, as docs/model.md §2.4 starts.
    pub fn at_rest(q: Vector2<f64>) -> Self {
        Self {
            q,
            ..Self::default()
        }
    }

    /// `self + h · rate`, the RK4 stage point.
    fn displaced(&self, rate: &PlantState, h: f64) -> PlantState {
        PlantState {
            q: self.q + rate.q * h,
            qd: self.qd + rate.qd * h,
            s: self.s + rate.s * h,
            sd: self.sd + rate.sd * h,
            tau: self.tau + rate.tau * h,
        }
    }
}

/// Inputs held over a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantInputs {
    /// Commanded joint torques (`tau1`, `tau2`), before the actuator limits.
    pub tau: Vector2<f64>,
    /// Contact force F that the environment applies on the tool tip (`contact.*`), N.
    pub contact: Vector2<f64>,
    /// Joint disturbance τd (`disturbance.tau1`, `disturbance.tau2`), N·m.
    pub tau_dist: Vector2<f64>,
}

impl PlantParams {
    /// Checks the rules that tie one parameter to another (the arm's, a compliant tool's
    /// mass, the stroke) and names the parameter by its docs/model.md §10 name. The bounds of
    /// each parameter alone (tool.k >= 0, friction.vEps > 0, finiteness, ...) are the FMU
    /// declaration's, which the export layer enforces before this runs: they are not
    /// repeated here.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.arm.validate("")?;
        let tool = &self.tool;
        // A compliant tool's mass carries the passive coordinate s: without it s has no
        // dynamics. A rigid tool may be massless.
        if tool.kind.is_compliant() && tool.mass <= 0.0 {
            return Err(ParamError::new(
                "",
                "tool.mass",
                tool.mass,
                "must be > 0 for a compliant tool (tool.kind 1 or 2)",
            ));
        }
        if tool.s_max.partial_cmp(&tool.s_min) != Some(std::cmp::Ordering::Greater) {
            return Err(ParamError::new(
                "",
                "tool.sMax",
                tool.s_max,
                "must be > tool.sMin",
            ));
        }
        Ok(())
    }

    /// Torque the actuators deliver in steady state: the command clipped where a limit is
    /// set.
    pub fn applied_torque(&self, tau: Vector2<f64>) -> Vector2<f64> {
        clip_torque(tau, self.torque_limits)
    }

    /// Whether the applied torque lags the command (`actuator.lag` > 0) and so is a state.
    pub fn has_actuator_lag(&self) -> bool {
        self.actuator_lag > 0.0
    }

    /// The torque acting on the joints at `state` under the command `tau`: the lag's
    /// state, or the clipped command when there is no lag.
    #[inline]
    pub fn acting_torque(&self, state: &PlantState, tau: Vector2<f64>) -> Vector2<f64> {
        if self.has_actuator_lag() {
            state.tau
        } else {
            self.applied_torque(tau)
        }
    }

    /// τ̇a = (sat(τc) − τa) / T, zero without a lag.
    #[inline]
    pub fn actuator_rate(&self, state: &PlantState, tau: Vector2<f64>) -> Vector2<f64> {
        if self.has_actuator_lag() {
            (self.applied_torque(tau) - state.tau) / self.actuator_lag
        } else {
            Vector2::zeros()
        }
    }

    /// Joint accelerations q̈ and passive acceleration s̈ from the coupled equations of
    /// docs/model.md §2.2 (s̈ = 0 for the rigid tool, whose mass rides at the wrist).
    pub fn accelerations(&self, state: &PlantState, inputs: &PlantInputs) -> (Vector2<f64>, f64) {
        self.accelerations_at(&JointTrig::new(state.q), state, inputs)
    }

    /// [`Self::accelerations`] from the sines and cosines of `state.q` already at hand.
    pub fn accelerations_at(
        &self,
        trig: &JointTrig,
        state: &PlantState,
        inputs: &PlantInputs,
    ) -> (Vector2<f64>, f64) {
        self.accelerations_from(&self.arm.dynamics_at(trig, state.qd), state, inputs)
    }

    /// [`Self::accelerations`] from the arm's terms at `state` already at hand (a caller
    /// that needs the tip's motion to find its inputs computes them once).
    #[inline]
    pub fn accelerations_from(
        &self,
        dyn_: &ArmDynamics,
        state: &PlantState,
        inputs: &PlantInputs,
    ) -> (Vector2<f64>, f64) {
        let j = dyn_.jacobian;
        let jt = j.transpose();
        let mt = self.tool.mass;
        let jy_t = Vector2::new(j[(1, 0)], j[(1, 1)]);
        // Every joint-space term except the inertia and the s̈ coupling.
        let rhs_q = self.acting_torque(state, inputs.tau) + jt * inputs.contact
            - dyn_.coriolis_qd
            - mt * (jt * dyn_.jacobian_dot_qd)
            - dyn_.gravity
            - mt * self.arm.g * jy_t
            - self.friction.torque(state.qd)
            - inputs.tau_dist;
        if !self.tool.kind.is_compliant() {
            let mass_q = dyn_.mass + mt * jt * j;
            return (solve_2x2(&mass_q, &rhs_q), 0.0);
        }
        // The coupled system is [M + mt JᵀJ, −mt jx; −mt jxᵀ, mt] (q̈, s̈) = (rhs_q, rhs_s).
        // Its last row gives s̈ = rhs_s / mt + jxᵀ q̈; putting that into the first leaves the
        // Schur complement M + mt JᵀJ − mt jx jxᵀ = M + mt jy jyᵀ, positive definite like
        // M: one 2×2 solve instead of a 3×3 Cholesky factorization (three square roots
        // and a chain of divisions, the slowest part of a step). NaN or inf comes out only
        // for rejected parameters or a non-finite state, and the robot refuses those steps.
        let jx_t = Vector2::new(j[(0, 0)], j[(0, 1)]);
        let rhs_s = -inputs.contact.x + mt * dyn_.jacobian_dot_qd.x
            - self.tool.element_force(state.s, state.sd);
        let schur = dyn_.mass + mt * (jy_t * jy_t.transpose());
        let qdd = solve_2x2(&schur, &(rhs_q + jx_t * rhs_s));
        (qdd, rhs_s / mt + jx_t.dot(&qdd))
    }

    /// Tool tip position T = W − (s, 0) (T = W for the rigid tool).
    pub fn tip_position(&self, state: &PlantState) -> Vector2<f64> {
        let w = self.arm.wrist(state.q);
        if self.tool.kind.is_compliant() {
            Vector2::new(w.x - state.s, w.y)
        } else {
            w
        }
    }

    /// Tool tip velocity J q̇ − (ṡ, 0) (J q̇ for the rigid tool).
    pub fn tip_velocity(&self, state: &PlantState) -> Vector2<f64> {
        let v = self.arm.wrist_velocity(state.q, state.qd);
        if self.tool.kind.is_compliant() {
            Vector2::new(v.x - state.sd, v.y)
        } else {
            v
        }
    }

    /// Measured interaction force f (the force the robot applies on the environment)
    /// given the contact force F on the tool, at the configured sensor location.
    pub fn sensor_force(&self, state: &PlantState, contact: Vector2<f64>) -> Vector2<f64> {
        let force = match (self.sensor_location, self.tool.kind.is_compliant()) {
            (SensorLocation::Wrist, true) => {
                Vector2::new(self.tool.element_force(state.s, state.sd), -contact.y)
            }
            (SensorLocation::Tip, _) | (SensorLocation::Wrist, false) => -contact,
        };
        force + self.sensor_bias
    }

    /// Tip position and velocity and the plant's kinetic and potential energy at once (one
    /// set of sines and cosines): everything the robot outputs that depends on the state
    /// alone.
    pub fn observe(&self, state: &PlantState) -> PlantObservation {
        let arm = self.arm.observe(state.q, state.qd);
        let (tip, tip_velocity) = if self.tool.kind.is_compliant() {
            (
                Vector2::new(arm.wrist.x - state.s, arm.wrist.y),
                Vector2::new(arm.wrist_velocity.x - state.sd, arm.wrist_velocity.y),
            )
        } else {
            (arm.wrist, arm.wrist_velocity)
        };
        PlantObservation {
            trig: arm.trig,
            tip,
            tip_velocity,
            kinetic_energy: arm.kinetic_energy + 0.5 * self.tool.mass * tip_velocity.norm_squared(),
            potential_energy: arm.potential_energy
                + self.tool.mass * self.arm.g * tip.y
                + self.tool.stored_energy(state.s),
        }
    }

    /// Kinetic energy of the links plus the tool moving with the tip.
    pub fn kinetic_energy(&self, state: &PlantState) -> f64 {
        let v = self.tip_velocity(state);
        self.arm.link_kinetic_energy(state.q, state.qd) + 0.5 * self.tool.mass * v.norm_squared()
    }

    /// Potential energy: link and tool gravity (zero at the base height) plus the energy
    /// stored in the spring and any compressed end stop.
    pub fn potential_energy(&self, state: &PlantState) -> f64 {
        let tip = self.tip_position(state);
        self.arm.link_potential_energy(state.q)
            + self.tool.mass * self.arm.g * tip.y
            + self.tool.stored_energy(state.s)
    }

    /// Time derivative of the state, with the passive rates zeroed for the rigid tool.
    fn state_rate_at(
        &self,
        trig: &JointTrig,
        state: &PlantState,
        inputs: &PlantInputs,
    ) -> PlantState {
        let (qdd, sdd) = self.accelerations_at(trig, state, inputs);
        PlantState {
            q: state.qd,
            qd: qdd,
            s: if self.tool.kind.is_compliant() {
                state.sd
            } else {
                0.0
            },
            sd: sdd,
            tau: self.actuator_rate(state, inputs.tau),
        }
    }

    /// One classic fourth-order Runge–Kutta step of length `h` with the inputs held.
    pub fn rk4_step(&self, state: &mut PlantState, inputs: &PlantInputs, h: f64) {
        self.rk4_step_from(state, inputs, h, &JointTrig::new(state.q));
    }

    /// [`Self::rk4_step`] with the sines and cosines of `state.q` already at hand.
    fn rk4_step_from(
        &self,
        state: &mut PlantState,
        inputs: &PlantInputs,
        h: f64,
        trig: &JointTrig,
    ) {
        // The stages' sines and cosines come from those at the step's start (computed
        // with `sin_cos`, so no rounding accumulates from one step to the next).
        let stage = |rate: &PlantState, dt: f64| {
            let at = state.displaced(rate, dt);
            self.state_rate_at(&trig.moved(state.q, at.q), &at, inputs)
        };
        let k1 = self.state_rate_at(trig, state, inputs);
        let k2 = stage(&k1, 0.5 * h);
        let k3 = stage(&k2, 0.5 * h);
        let k4 = stage(&k3, h);
        let sixth = h / 6.0;
        state.q += (k1.q + 2.0 * (k2.q + k3.q) + k4.q) * sixth;
        state.qd += (k1.qd + 2.0 * (k2.qd + k3.qd) + k4.qd) * sixth;
        if self.tool.kind.is_compliant() {
            state.s += (k1.s + 2.0 * (k2.s + k3.s) + k4.s) * sixth;
            state.sd += (k1.sd + 2.0 * (k2.sd + k3.sd) + k4.sd) * sixth;
        } else {
            state.s = 0.0;
            state.sd = 0.0;
        }
        if self.has_actuator_lag() {
            state.tau += (k1.tau + 2.0 * (k2.tau + k3.tau) + k4.tau) * sixth;
        }
    }

    /// Advances by `h` in n = ceil(h / max_step − 1e-9) equal RK4 substeps (at least
    /// one; the 1e-9 keeps h = k·max_step from rounding up to k + 1) and returns n.
    /// A non-positive or non-finite `max_step` means a single step.
    pub fn advance(
        &self,
        state: &mut PlantState,
        inputs: &PlantInputs,
        h: f64,
        max_step: f64,
    ) -> usize {
        self.advance_from(state, inputs, h, max_step, None)
    }

    /// [`Self::advance`] with the sines and cosines of `state.q` already at hand when
    /// `trig` is given (the robot has them from its outputs at the same state); the
    /// result is bit-identical, one pair of `sin_cos` calls cheaper.
    pub fn advance_from(
        &self,
        state: &mut PlantState,
        inputs: &PlantInputs,
        h: f64,
        max_step: f64,
        trig: Option<JointTrig>,
    ) -> usize {
        debug_assert!(trig.is_none_or(|t| t == JointTrig::new(state.q)));
        let n = substep_count(h, max_step);
        let sub = h / n as f64;
        for i in 0..n {
            match trig {
                Some(t) if i == 0 => self.rk4_step_from(state, inputs, sub, &t),
                _ => self.rk4_step(state, inputs, sub),
            }
        }
        n
    }
}

/// Number of equal substeps that keeps each one <= `max_step`.
pub fn substep_count(h: f64, max_step: f64) -> usize {
    if !(max_step.is_finite() && max_step > 0.0) {
        return 1;
    }
    let n = (h / max_step - 1e-9).ceil();
    // `as` saturates (NaN gives 0), and the floor of one step covers h <= 0.
    (n as usize).max(1)
}

/// Solves a 2x2 system by Cramer's rule, which is exact enough for the well-conditioned
/// mass matrices here and costs a handful of flops.
fn solve_2x2(a: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = a[(0, 0)] * a[(1, 1)] - a[(0, 1)] * a[(1, 0)];
    Vector2::new(
        (a[(1, 1)] * b.x - a[(0, 1)] * b.y) / det,
        (a[(0, 0)] * b.y - a[(1, 0)] * b.x) / det,
    )
}

#[cfg(test)]
mod tests;
