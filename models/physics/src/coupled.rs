//! The plant over one communication step with inputs that are not held (docs/model.md §11.3):
//! the contact force from the environment's published normal law and the torque from the
//! controller's published torque model, both evaluated at every stage of every internal
//! step at the plant's own state, or, where no model is given, an input extrapolated
//! with the derivative a master set (FMI 2.0 `fmi2SetRealInputDerivatives`).
//!
//! It integrates with the error-controlled Dormand–Prince 5(4) of [`crate::dopri5`],
//! holding the contact mode over each step and locating every crossing of δ = 0 and of
//! the wall's clip (c0 + k δ + d δ̇ = 0) on the dense output: the onsets and lift-offs
//! fall where the physics puts them, not where a communication point does. The error
//! control lets the step grow to what the dynamics allow (in free space a hundred times
//! the fixed RK4 substep of the held-input path), which is what makes a 1 ms
//! communication step cheap as well as right.

use nalgebra::{SVector, Vector2};

use std::cell::Cell;

use crate::arm::{ArmDynamics, JointTrig, SMALL_ANGLE};
use crate::contact::{ContactMode, ContactOutput, Guards, NormalLaw};
use crate::dopri5::{self, Counters, Failure, Memory, Settings, Switch};
use crate::plant::{PlantInputs, PlantParams, PlantState};
use crate::resting::{ContactDynamics, ContactPhase, WithResting, share_at};
use crate::torque_model::TorqueModel;

/// What drives the plant over a step besides its own state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Drive {
    /// The inputs set at the step's start (`tau<i>`, `contact.*`, `disturbance.tau<i>`).
    pub held: PlantInputs,
    /// Their time derivatives (0 where none was set): an input is `held + rate (t − start)`.
    pub rates: PlantInputs,
    /// The communication point the rates are taken from (s).
    pub start: f64,
    /// The environment's normal law, replacing `contact.*` when given.
    pub law: Option<NormalLaw>,
    /// The controller's torque model, replacing `tau<i>` when given.
    pub torque: Option<TorqueModel>,
    /// The reading the torque model takes instead of the force at the plant's state, when
    /// the sensor is sampled and holds it over the interval (see `signal::sensor`).
    pub measured: Option<Vector2<f64>>,
}

/// The contact onsets and lift-offs an integration located (the robot's `event.*`
/// outputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactEvents {
    /// Crossings from free space into the wall (δ rising through 0).
    pub onsets: u64,
    /// Crossings out of the wall (δ falling through 0).
    pub lift_offs: u64,
    pub first_onset: Option<f64>,
    pub last_onset: Option<f64>,
    pub last_lift_off: Option<f64>,
}

impl ContactEvents {
    /// Counts `switch` if it is an onset or a lift-off (the wall's clip, a switch between
    /// pushing and letting go inside the wall, and coming to rest are neither).
    pub fn record(&mut self, switch: &Switch<ContactPhase>) {
        let free = |m: ContactPhase| !m.in_contact();
        if free(switch.from) && !free(switch.to) {
            self.onsets += 1;
            self.first_onset.get_or_insert(switch.time);
            self.last_onset = Some(switch.time);
        } else if !free(switch.from) && free(switch.to) {
            self.lift_offs += 1;
            self.last_lift_off = Some(switch.time);
        }
    }
}

/// The plant's inputs and its measured force at one instant of a driven step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DrivenInputs {
    pub inputs: PlantInputs,
    /// The contact the law gives, when there is one.
    pub contact: Option<ContactOutput>,
    /// The measured force f (the robot's `sensor.*`).
    pub sensor: Vector2<f64>,
}

fn is_zero(u: &PlantInputs) -> bool {
    u.tau == Vector2::zeros() && u.contact == Vector2::zeros() && u.tau_dist == Vector2::zeros()
}

impl Drive {
    /// Whether every input is held over the step (no model, no derivative): the plant
    /// then takes the fixed RK4 substeps of [`PlantParams::advance`].
    pub fn is_held(&self) -> bool {
        self.law.is_none() && self.torque.is_none() && is_zero(&self.rates)
    }

    /// The inputs at time `t` for the plant at `state`, whose tip is at `tip` moving at
    /// `tip_velocity`, with the contact in `mode` (or the mode of its guards).
    #[inline]
    pub fn inputs_at(
        &self,
        params: &PlantParams,
        t: f64,
        state: &PlantState,
        tip: Vector2<f64>,
        tip_velocity: Vector2<f64>,
        mode: Option<ContactMode>,
    ) -> DrivenInputs {
        let dt = t - self.start;
        let contact = self
            .law
            .map(|law| law.contact_in(mode, t, tip, tip_velocity));
        let force = match &contact {
            Some(c) => c.force,
            None => self.held.contact + self.rates.contact * dt,
        };
        let sensor = params.sensor_force(state, force);
        let tau = match &self.torque {
            Some(model) => model.torque(state.q, state.qd, self.measured.unwrap_or(sensor), t),
            None => self.held.tau + self.rates.tau * dt,
        };
        DrivenInputs {
            inputs: PlantInputs {
                tau,
                contact: force,
                tau_dist: self.held.tau_dist + self.rates.tau_dist * dt,
            },
            contact,
            sensor,
        }
    }

    /// The contact mode's guards for a tip at `tip_x` moving at `tip_vx`: with no law the
    /// plant has one mode.
    #[inline]
    fn guards(&self, tip_x: f64, tip_vx: f64) -> Guards {
        match &self.law {
            Some(law) => law.guards(tip_x, tip_vx),
            None => Guards {
                penetration: -1.0,
                push: -1.0,
            },
        }
    }
}

/// The plant's states without an actuator lag: (q1, q2, s, qd1, qd2, sd).
const PLANT: usize = 6;
/// With one: (q1, q2, s, qd1, qd2, sd, τa1, τa2). The integration runs on the one it needs,
/// so a run without a lag pays nothing for the two states it does not have.
const LAGGED: usize = 8;

/// The state as `N` numbers (`N` is [`PLANT`] or [`LAGGED`]).
fn flat<const N: usize>(s: &PlantState) -> SVector<f64, N> {
    let all = [s.q.x, s.q.y, s.s, s.qd.x, s.qd.y, s.sd, s.tau.x, s.tau.y];
    SVector::from_fn(|i, _| all[i])
}

/// The state `x` holds; without the lag's states the applied torque stays `tau`.
fn unflat<const N: usize>(x: &SVector<f64, N>, tau: Vector2<f64>) -> PlantState {
    PlantState {
        q: Vector2::new(x[0], x[1]),
        s: x[2],
        qd: Vector2::new(x[3], x[4]),
        sd: x[5],
        tau: if N == LAGGED {
            Vector2::new(x[6], x[7])
        } else {
            tau
        },
    }
}

/// The plant and its drive as a system with contact modes, on `N` states.
struct DrivenPlant<'a, const N: usize> {
    params: &'a PlantParams,
    drive: &'a Drive,
    min_bounce: f64,
    /// The joint angles whose sines and cosines were last computed with `sin_cos`, and
    /// those: an evaluation within [`SMALL_ANGLE`] of them rotates them instead (exact to
    /// rounding, see `JointTrig::moved`), always from this anchor so that no rounding
    /// accumulates. The stages of a step move the joints by microradians; the sines and
    /// cosines were a quarter of a driven step's cost.
    anchor: Cell<Option<(Vector2<f64>, JointTrig)>>,
}

/// The arm's terms at one state and the tip's motion.
struct Motion {
    state: PlantState,
    arm: ArmDynamics,
    tip: Vector2<f64>,
    velocity: Vector2<f64>,
}

impl<const N: usize> DrivenPlant<'_, N> {
    fn new<'a>(params: &'a PlantParams, drive: &'a Drive, min_bounce: f64) -> DrivenPlant<'a, N> {
        debug_assert_eq!(N == LAGGED, params.has_actuator_lag(), "the lag's states");
        DrivenPlant {
            params,
            drive,
            min_bounce,
            anchor: Cell::new(None),
        }
    }

    #[inline]
    fn trig(&self, q: Vector2<f64>) -> JointTrig {
        if let Some((from, trig)) = self.anchor.get() {
            let d = q - from;
            if d.x.abs() <= SMALL_ANGLE && d.y.abs() <= SMALL_ANGLE {
                return trig.moved(from, q);
            }
        }
        let trig = JointTrig::new(q);
        self.anchor.set(Some((q, trig)));
        trig
    }

    #[inline]
    fn motion(&self, x: &SVector<f64, N>) -> Motion {
        let p = self.params;
        let state = unflat(x, Vector2::zeros());
        let arm = p.arm.dynamics_at(&self.trig(state.q), state.qd);
        let (tip, velocity) = if p.tool.kind.is_compliant() {
            (
                Vector2::new(arm.wrist.x - state.s, arm.wrist.y),
                Vector2::new(arm.wrist_velocity.x - state.sd, arm.wrist_velocity.y),
            )
        } else {
            (arm.wrist, arm.wrist_velocity)
        };
        Motion {
            state,
            arm,
            tip,
            velocity,
        }
    }

    /// ẋ and the tip's normal acceleration J_x q̈ + (J̇ q̇)_x − s̈ in `mode` at `m`.
    #[inline]
    fn field_at(&self, t: f64, m: &Motion, mode: ContactMode) -> (SVector<f64, N>, f64) {
        let p = self.params;
        let state = &m.state;
        let u = self
            .drive
            .inputs_at(p, t, state, m.tip, m.velocity, Some(mode));
        let (qdd, sdd) = p.accelerations_from(&m.arm, state, &u.inputs);
        let j = m.arm.jacobian;
        let wrist_ax = j[(0, 0)] * qdd.x + j[(0, 1)] * qdd.y + m.arm.jacobian_dot_qd.x;
        let lag = if N == LAGGED {
            p.actuator_rate(state, u.inputs.tau)
        } else {
            Vector2::zeros()
        };
        let (sd, sdd, tip_ax) = if p.tool.kind.is_compliant() {
            (state.sd, sdd, wrist_ax - sdd)
        } else {
            (0.0, 0.0, wrist_ax)
        };
        let rate = [state.qd.x, state.qd.y, sd, qdd.x, qdd.y, sdd, lag.x, lag.y];
        (SVector::from_fn(|i, _| rate[i]), tip_ax)
    }
}

impl<const N: usize> ContactDynamics<N> for DrivenPlant<'_, N> {
    #[inline]
    fn law_guards(&self, _t: f64, x: &SVector<f64, N>) -> Guards {
        if self.drive.law.is_none() {
            return self.drive.guards(0.0, 0.0);
        }
        let m = self.motion(x);
        self.drive.guards(m.tip.x, m.velocity.x)
    }

    #[inline]
    fn field(&self, t: f64, x: &SVector<f64, N>, mode: ContactMode) -> (SVector<f64, N>, f64) {
        self.field_at(t, &self.motion(x), mode)
    }

    fn free_and_pushing(&self, t: f64, x: &SVector<f64, N>) -> [(SVector<f64, N>, f64); 2] {
        let m = self.motion(x);
        [
            self.field_at(t, &m, ContactMode::Free),
            self.field_at(t, &m, ContactMode::Pushing),
        ]
    }

    fn penetration_rate(&self, x: &SVector<f64, N>) -> f64 {
        self.motion(x).velocity.x
    }

    fn min_bounce(&self) -> f64 {
        if self.drive.law.is_some() {
            self.min_bounce
        } else {
            0.0
        }
    }
}

impl PlantParams {
    /// Advances `state` from `t0` by `h` under `drive` with error control (`settings`),
    /// reporting each located switch of the contact mode to `on_switch`; `memory` carries
    /// the step proposal, the contact mode and its dwell from one call to the next.
    #[allow(clippy::too_many_arguments)]
    pub fn advance_driven(
        &self,
        state: &mut PlantState,
        t0: f64,
        h: f64,
        drive: &Drive,
        settings: &Settings,
        memory: &mut Memory<ContactPhase>,
        counters: &mut Counters,
        on_switch: impl FnMut(Switch<ContactPhase>),
    ) -> Result<(), Failure> {
        if self.has_actuator_lag() {
            self.integrate::<LAGGED>(state, t0, h, drive, settings, memory, counters, on_switch)
        } else {
            self.integrate::<PLANT>(state, t0, h, drive, settings, memory, counters, on_switch)
        }
    }

    /// [`Self::advance_driven`] on `N` states.
    #[allow(clippy::too_many_arguments)]
    fn integrate<const N: usize>(
        &self,
        state: &mut PlantState,
        t0: f64,
        h: f64,
        drive: &Drive,
        settings: &Settings,
        memory: &mut Memory<ContactPhase>,
        counters: &mut Counters,
        on_switch: impl FnMut(Switch<ContactPhase>),
    ) -> Result<(), Failure> {
        let plant = DrivenPlant::<N>::new(self, drive, self.rest_time);
        let mut x = flat::<N>(state);
        dopri5::integrate(
            &WithResting(&plant),
            t0,
            &mut x,
            t0 + h,
            settings,
            memory,
            counters,
            on_switch,
        )?;
        *state = unflat(&x, state.tau);
        Ok(())
    }

    /// The inputs and measured force of the plant at `state` and time `t` under `drive`,
    /// in `phase` (the one the steps hold), or the mode of the law's guards: what the
    /// robot reports at a communication point. Resting, they are the Filippov mix of the
    /// free and the pushing branch.
    pub fn driven_inputs(
        &self,
        t: f64,
        state: &PlantState,
        drive: &Drive,
        phase: Option<ContactPhase>,
    ) -> DrivenInputs {
        let tip = self.tip_position(state);
        let velocity = self.tip_velocity(state);
        match phase {
            Some(ContactPhase::Resting) if drive.law.is_some() => {
                let alpha = if self.has_actuator_lag() {
                    share_at(
                        &DrivenPlant::<LAGGED>::new(self, drive, 0.0),
                        t,
                        &flat(state),
                    )
                } else {
                    share_at(
                        &DrivenPlant::<PLANT>::new(self, drive, 0.0),
                        t,
                        &flat(state),
                    )
                };
                let at = |mode| drive.inputs_at(self, t, state, tip, velocity, Some(mode));
                let (free, pushing) = (at(ContactMode::Free), at(ContactMode::Pushing));
                let mix = |a: Vector2<f64>, b: Vector2<f64>| a + (b - a) * alpha;
                DrivenInputs {
                    inputs: PlantInputs {
                        tau: mix(free.inputs.tau, pushing.inputs.tau),
                        contact: mix(free.inputs.contact, pushing.inputs.contact),
                        tau_dist: free.inputs.tau_dist,
                    },
                    contact: pushing.contact.map(|c| ContactOutput {
                        force: mix(Vector2::zeros(), c.force),
                        normal: alpha * c.normal,
                        power: alpha * c.power,
                        ..c
                    }),
                    sensor: mix(free.sensor, pushing.sensor),
                }
            }
            Some(ContactPhase::Law(mode)) => {
                drive.inputs_at(self, t, state, tip, velocity, Some(mode))
            }
            _ => drive.inputs_at(self, t, state, tip, velocity, None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Friction;
    use crate::plant::{DEFAULT_INITIAL_Q, ToolKind};

    fn settings() -> Settings {
        Settings {
            tolerance: 1e-10,
            max_step: f64::INFINITY,
            min_dwell: 1e-6,
            max_steps: crate::dopri5::MAX_STEPS,
        }
    }

    fn moving() -> PlantState {
        PlantState {
            q: DEFAULT_INITIAL_Q,
            qd: Vector2::new(0.4, -0.3),
            s: 0.002,
            sd: 0.05,
            tau: Vector2::zeros(),
        }
    }

    #[test]
    fn extrapolated_inputs_match_fine_held_steps() {
        // τ(t) = τ0 + τ̇ t over 10 ms, integrated as held inputs on a 1 µs grid (each held
        // at its value at the substep's midpoint) and as a driven step.
        for kind in [ToolKind::Rigid, ToolKind::SpringDamper] {
            let mut p = PlantParams::default();
            p.tool.kind = kind;
            let held = PlantInputs {
                tau: Vector2::new(3.0, -1.0),
                contact: Vector2::new(-2.0, 0.3),
                tau_dist: Vector2::new(0.01, 0.0),
            };
            let rates = PlantInputs {
                tau: Vector2::new(40.0, 25.0),
                contact: Vector2::new(-300.0, 10.0),
                tau_dist: Vector2::zeros(),
            };
            let drive = Drive {
                held,
                rates,
                start: 0.0,
                law: None,
                torque: None,
                measured: None,
            };
            assert!(!drive.is_held());
            let mut driven = moving();
            let (mut step, mut c) = (Memory::default(), Counters::default());
            p.advance_driven(
                &mut driven,
                0.0,
                1e-2,
                &drive,
                &settings(),
                &mut step,
                &mut c,
                |_| {},
            )
            .unwrap();
            let mut fine = moving();
            let n = 10_000;
            let h = 1e-2 / n as f64;
            for i in 0..n {
                let mid = (i as f64 + 0.5) * h;
                let u = PlantInputs {
                    tau: held.tau + rates.tau * mid,
                    contact: held.contact + rates.contact * mid,
                    tau_dist: held.tau_dist,
                };
                p.rk4_step(&mut fine, &u, h);
            }
            let diff = (driven.q - fine.q)
                .abs()
                .max()
                .max((driven.qd - fine.qd).abs().max());
            assert!(diff < 1e-9, "{kind:?}: {diff}");
            assert!(c.steps < 100, "{kind:?}: {c:?}");
        }
    }

    #[test]
    fn a_lagging_actuator_follows_the_torque_model_inside_driven_steps() {
        // A torque model that commands a constant (c0 only): the lag's state follows its
        // closed form to the error control's tolerance, over several communication steps.
        let p = PlantParams {
            actuator_lag: 2e-3,
            ..PlantParams::default()
        };
        let model = TorqueModel {
            c0: Vector2::new(3.0, -0.5),
            ..TorqueModel::default()
        };
        let mut state = moving();
        let (mut memory, mut c) = (Memory::default(), Counters::default());
        for k in 0..10 {
            let t0 = k as f64 * 1e-3;
            let drive = Drive {
                start: t0,
                torque: Some(model),
                ..Drive::default()
            };
            p.advance_driven(
                &mut state,
                t0,
                1e-3,
                &drive,
                &settings(),
                &mut memory,
                &mut c,
                |_| {},
            )
            .unwrap();
            let settled = 1.0 - crate::math::exp(-(t0 + 1e-3) / p.actuator_lag);
            let expected = model.c0 * settled;
            assert!(
                (state.tau - expected).abs().max() < 1e-8,
                "{k}: {:?} against {expected:?}",
                state.tau
            );
        }
    }

    #[test]
    fn a_law_drives_the_contact_and_its_onset_is_located() {
        // The rigid arm pushed toward a wall 1 mm ahead by a constant torque: the law
        // gives the force inside the steps, and the onset is reported at δ = 0.
        let p = PlantParams::default();
        let start = PlantState::at_rest(DEFAULT_INITIAL_Q);
        let tip0 = p.tip_position(&start);
        let law = NormalLaw {
            surface: tip0.x + 1e-3,
            c0: 0.0,
            k: 1e6,
            d: 1e2,
            offset: 0.0,
            offset_rate: 0.0,
            gated: true,
            friction: Friction {
                mu: 0.0,
                v_eps: 1e-3,
            },
        };
        let gravity = p.arm.gravity(start.q)
            + p.tool.mass * p.arm.g * p.arm.jacobian(start.q).row(1).transpose();
        // A push of 20 N along +x at the tip, on top of gravity compensation.
        let tau = gravity + p.arm.jacobian(start.q).transpose() * Vector2::new(20.0, 0.0);
        let drive = Drive {
            held: PlantInputs {
                tau,
                ..PlantInputs::default()
            },
            law: Some(law),
            ..Drive::default()
        };
        let mut state = start;
        let mut switches = Vec::new();
        let (mut step, mut c) = (Memory::default(), Counters::default());
        for k in 0..100 {
            let t = k as f64 * 1e-3;
            p.advance_driven(
                &mut state,
                t,
                1e-3,
                &drive,
                &settings(),
                &mut step,
                &mut c,
                |s| switches.push(s),
            )
            .unwrap();
        }
        let onset = switches.first().expect("the tip reaches the wall");
        assert_eq!(
            (onset.from, onset.to),
            (
                ContactPhase::Law(ContactMode::Free),
                ContactPhase::Law(ContactMode::Pushing)
            )
        );
        // At the onset the tip is on the surface to well under a nanometre.
        let mut at = start;
        let (mut step, mut c2) = (Memory::default(), Counters::default());
        p.advance_driven(
            &mut at,
            0.0,
            onset.time,
            &drive,
            &settings(),
            &mut step,
            &mut c2,
            |_| {},
        )
        .unwrap();
        assert!(
            (p.tip_position(&at).x - law.surface).abs() < 1e-10,
            "{}",
            p.tip_position(&at).x - law.surface
        );
        // Then it rests against the wall with the 20 N it is pushed with.
        let u = p.driven_inputs(0.1, &state, &drive, None);
        assert!((u.sensor.x - 20.0).abs() < 0.5, "{:?}", u.sensor);
        assert_eq!(u.contact.map(|c| c.in_contact), Some(true));
    }

    #[test]
    fn held_drive_is_recognised() {
        assert!(Drive::default().is_held());
    }

    #[test]
    fn onsets_and_lift_offs_are_counted_clip_switches_are_not() {
        let mut e = ContactEvents::default();
        let sw = |time, from, to| Switch {
            time,
            from: ContactPhase::Law(from),
            to: ContactPhase::Law(to),
        };
        e.record(&sw(1.0, ContactMode::Free, ContactMode::Pushing));
        e.record(&sw(1.5, ContactMode::Pushing, ContactMode::Clipped));
        e.record(&sw(1.6, ContactMode::Clipped, ContactMode::Free));
        e.record(&sw(2.0, ContactMode::Free, ContactMode::Pushing));
        e.record(&Switch {
            time: 2.5,
            from: ContactPhase::Law(ContactMode::Pushing),
            to: ContactPhase::Resting,
        });
        assert_eq!((e.onsets, e.lift_offs), (2, 1));
        assert_eq!(
            (e.first_onset, e.last_onset, e.last_lift_off),
            (Some(1.0), Some(2.0), Some(1.6))
        );
    }
}
