//! The whole closed loop (robot, controller, environment) in one process, without FMI.
//!
//! `step_sample_and_hold` does exactly what a co-simulation master does at a fixed
//! communication step (settle robot outputs → environment → sensor → controller, then
//! advance with inputs held), so it is both the benchmark of the FMI boundary's price and a
//! bit-for-bit reference for the FMUs. `step_located` couples all three as one ODE (the
//! controller and the wall evaluated inside every error-controlled stage, every contact
//! event located), the converged answer the co-simulation is judged against.

use crate::contact::{ContactMode, Guards};
use crate::controller::{
    ControllerInputs, ControllerOutput, ControllerParams, ForceRateFilter, ForceRateSource,
};
use crate::coupled::{ContactEvents, Drive};
use crate::dopri5::{self, Counters, Failure, Memory, Settings};
use crate::double_s::{DoubleS, Sample};
use crate::environment::{ContactOutput, EnvironmentParams};
use crate::plant::{PlantInputs, PlantParams, PlantState};
use crate::resting::{ContactDynamics, ContactPhase, WithResting};
use crate::torque_model::ControllerPoint;
use nalgebra::{SVector, Vector2};

/// Everything the closed loop needs.
#[derive(Clone, Copy, Debug)]
pub struct SystemParams {
    pub plant: PlantParams,
    pub controller: ControllerParams,
    pub reference: DoubleS,
    pub environment: EnvironmentParams,
    /// Longest RK4 substep of the plant with held inputs (the robot FMU's
    /// `solver.maxStep`).
    pub max_substep: f64,
    /// The plant's error tolerance with the interface models (the robot FMU's
    /// `solver.tolerance`).
    pub tolerance: f64,
    /// The least time the contact mode is held after a switch with the interface models
    /// (the robot FMU's `solver.minDwell`).
    pub min_dwell: f64,
}

/// Every signal of the loop at one instant, as the FMUs would output it.
#[derive(Clone, Copy, Debug, Default)]
pub struct Signals {
    pub time: f64,
    pub state: PlantState,
    pub tip: Vector2<f64>,
    pub tip_velocity: Vector2<f64>,
    pub contact: ContactOutput,
    pub sensor: Vector2<f64>,
    pub reference: Sample,
    pub control: ControllerOutput,
}

/// The loop's state: the plant, the force-rate filter memory, the time, and what the
/// error-controlled steps carry from one call to the next.
#[derive(Clone, Copy, Debug)]
pub struct Monolithic {
    pub params: SystemParams,
    pub state: PlantState,
    pub filter: ForceRateFilter,
    pub time: f64,
    /// What the error-controlled steps carry from one call to the next.
    pub memory: Memory<ContactPhase>,
    /// What the error-controlled steps cost so far.
    pub counters: Counters,
    /// The contact onsets and lift-offs they located.
    pub events: ContactEvents,
}

impl Monolithic {
    /// Starts at `state` at t = 0 with the filter at rest on the initial force.
    pub fn new(params: SystemParams, state: PlantState) -> Self {
        let mut system = Monolithic {
            params,
            state,
            filter: ForceRateFilter::new(0.0),
            time: 0.0,
            memory: Memory::default(),
            counters: Counters::default(),
            events: ContactEvents::default(),
        };
        let fx = system.signals().sensor.x;
        system.filter = ForceRateFilter::new(fx);
        // A lagging actuator starts settled on the first command, as the robot FMU's does.
        if params.plant.has_actuator_lag() {
            system.state.tau = params.plant.applied_torque(system.signals().control.tau);
        }
        system
    }

    /// The signals at the current state and time, settled in the order of docs/model.md §6.
    ///
    /// Resting on the wall (see [`crate::resting`]), the contact force, the measured
    /// force and the controller's outputs are the Filippov mix of the free and the
    /// pushing branch (the controller's outputs are affine in the force, so the mix is
    /// exactly what the controller gives for the mixed force).
    pub fn signals(&self) -> Signals {
        let p = &self.params;
        if self.memory.mode != Some(ContactPhase::Resting) {
            return evaluate(p, self.time, &self.state, self.filter.state);
        }
        let system = Loop {
            params: p,
            min_bounce: p.plant.rest_time,
        };
        let x = Flat::of(&self.state, self.filter.state).vector();
        let alpha = crate::resting::share_at(&system, self.time, &x);
        let at = |mode| evaluate_in(p, self.time, &self.state, self.filter.state, Some(mode));
        mixed(&at(ContactMode::Free), &at(ContactMode::Pushing), alpha)
    }

    /// One communication step of length `h` with every coupling signal held, exactly as
    /// the FMUs are stepped by a master. Returns the signals at the start of the step.
    pub fn step_sample_and_hold(&mut self, h: f64) -> Signals {
        let signals = self.signals();
        let inputs = PlantInputs {
            tau: signals.control.tau,
            contact: signals.contact.force,
            tau_dist: Vector2::zeros(),
        };
        self.params
            .plant
            .advance(&mut self.state, &inputs, h, self.params.max_substep);
        self.filter
            .advance(signals.sensor.x, self.params.controller.force_rate_tau, h);
        self.time += h;
        signals
    }

    /// One communication step of length `h` as the FMUs take it with the interface models
    /// of docs/model.md §11 connected: at the communication point the environment's law and
    /// the controller's torque model are taken about the settled signals, and the plant
    /// integrates with both inside its error-controlled steps. Returns the signals at the
    /// start of the step.
    pub fn step_with_models(&mut self, h: f64) -> Result<Signals, Failure> {
        let signals = self.signals();
        let p = self.params;
        let (_, torque) = p.controller.torque_model(&ControllerPoint {
            time: self.time,
            q: self.state.q,
            qd: self.state.qd,
            force: signals.sensor,
            reference: signals.reference,
            filter: self.filter,
        });
        let drive = Drive {
            held: PlantInputs {
                tau: signals.control.tau,
                contact: signals.contact.force,
                tau_dist: Vector2::zeros(),
            },
            start: self.time,
            law: Some(
                p.environment
                    .law(self.time, signals.tip, signals.tip_velocity, h),
            ),
            torque: Some(torque),
            ..Drive::default()
        };
        let events = &mut self.events;
        p.plant.advance_driven(
            &mut self.state,
            self.time,
            h,
            &drive,
            &Settings {
                tolerance: p.tolerance,
                max_step: f64::INFINITY,
                min_dwell: p.min_dwell,
                max_steps: crate::dopri5::MAX_STEPS,
            },
            &mut self.memory,
            &mut self.counters,
            |s| events.record(&s),
        )?;
        self.filter
            .advance(signals.sensor.x, p.controller.force_rate_tau, h);
        self.time += h;
        Ok(signals)
    }

    /// Advances the loop by `h` as one ODE with the contact located (docs/model.md §8's
    /// reference): the controller and the environment's own law are evaluated at every
    /// stage of error-controlled steps (`settings`), the contact mode held over each step
    /// and every onset, lift-off and clip located on the dense output.
    pub fn step_located(&mut self, h: f64, settings: &Settings) -> Result<(), Failure> {
        let system = Loop {
            params: &self.params,
            min_bounce: self.params.plant.rest_time,
        };
        let mut x = Flat::of(&self.state, self.filter.state).vector();
        let events = &mut self.events;
        dopri5::integrate(
            &WithResting(&system),
            self.time,
            &mut x,
            self.time + h,
            settings,
            &mut self.memory,
            &mut self.counters,
            |s| events.record(&s),
        )?;
        let flat = Flat::from_vector(&x);
        self.state = flat.state();
        self.filter.state = flat.1;
        self.time += h;
        Ok(())
    }
}

/// The loop's state as numbers: (q1, q2, s, qd1, qd2, sd, τa1, τa2) and the filter memory.
#[derive(Clone, Copy)]
struct Flat([f64; 8], f64);

/// The number of the loop's states.
const LOOP_STATES: usize = 9;

type LoopVector = SVector<f64, LOOP_STATES>;

impl Flat {
    fn vector(&self) -> LoopVector {
        let s = &self.0;
        LoopVector::from([s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7], self.1])
    }

    fn from_vector(x: &LoopVector) -> Self {
        Flat([x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]], x[8])
    }

    fn of(state: &PlantState, filter: f64) -> Self {
        Flat(
            [
                state.q.x,
                state.q.y,
                state.s,
                state.qd.x,
                state.qd.y,
                state.sd,
                state.tau.x,
                state.tau.y,
            ],
            filter,
        )
    }

    fn state(&self) -> PlantState {
        PlantState {
            q: Vector2::new(self.0[0], self.0[1]),
            s: self.0[2],
            qd: Vector2::new(self.0[3], self.0[4]),
            sd: self.0[5],
            tau: Vector2::new(self.0[6], self.0[7]),
        }
    }
}

/// The whole loop as one system with contact modes: (q1, q2, s, qd1, qd2, sd, τa1, τa2,
/// filter).
struct Loop<'a> {
    params: &'a SystemParams,
    min_bounce: f64,
}

impl ContactDynamics<LOOP_STATES> for Loop<'_> {
    fn law_guards(&self, _t: f64, x: &LoopVector) -> Guards {
        let state = Flat::from_vector(x).state();
        let p = &self.params.plant;
        let tip = p.tip_position(&state);
        let velocity = p.tip_velocity(&state);
        self.params.environment.guards(tip.x, velocity.x)
    }

    fn field(&self, t: f64, x: &LoopVector, mode: ContactMode) -> (LoopVector, f64) {
        let p = self.params;
        let flat = Flat::from_vector(x);
        let state = flat.state();
        let s = evaluate_in(p, t, &state, flat.1, Some(mode));
        let inputs = PlantInputs {
            tau: s.control.tau,
            contact: s.contact.force,
            tau_dist: Vector2::zeros(),
        };
        let (qdd, sdd) = p.plant.accelerations(&state, &inputs);
        let filter_rate = match p.controller.force_rate_source {
            ForceRateSource::Measured => (s.sensor.x - flat.1) / p.controller.force_rate_tau,
            ForceRateSource::Model => 0.0,
        };
        let compliant = p.plant.tool.kind.is_compliant();
        let arm = p.plant.arm.dynamics(state.q, state.qd);
        let wrist_ax = (arm.jacobian * qdd).x + arm.jacobian_dot_qd.x;
        let (sd, sdd) = if compliant {
            (state.sd, sdd)
        } else {
            (0.0, 0.0)
        };
        let lag = p.plant.actuator_rate(&state, inputs.tau);
        (
            LoopVector::from([
                state.qd.x,
                state.qd.y,
                sd,
                qdd.x,
                qdd.y,
                sdd,
                lag.x,
                lag.y,
                filter_rate,
            ]),
            wrist_ax - sdd,
        )
    }

    fn penetration_rate(&self, x: &LoopVector) -> f64 {
        let state = Flat::from_vector(x).state();
        self.params.plant.tip_velocity(&state).x
    }

    fn min_bounce(&self) -> f64 {
        self.min_bounce
    }

    /// The applied torques (components 6 and 7) are states only with a lag; with none the
    /// norm is over the plant's six and the filter, as if they were not there.
    fn error_components(&self) -> usize {
        if self.params.plant.has_actuator_lag() {
            LOOP_STATES
        } else {
            LOOP_STATES - 2
        }
    }
}

impl SystemParams {
    /// Every signal of the loop at `time`, `state` and force-rate filter memory, settled in
    /// the order of docs/model.md §6 (what the FMUs output at a communication point).
    pub fn signals_at(&self, time: f64, state: &PlantState, filter_state: f64) -> Signals {
        evaluate(self, time, state, filter_state)
    }
}

/// `free` + α (`pushing` − `free`) of every force-dependent signal (the others are the
/// same in both).
fn mixed(free: &Signals, pushing: &Signals, alpha: f64) -> Signals {
    let v = |a: Vector2<f64>, b: Vector2<f64>| a + (b - a) * alpha;
    let x = |a: f64, b: f64| a + (b - a) * alpha;
    let (c, d) = (&free.control, &pushing.control);
    Signals {
        contact: ContactOutput {
            force: v(free.contact.force, pushing.contact.force),
            normal: x(free.contact.normal, pushing.contact.normal),
            power: x(free.contact.power, pushing.contact.power),
            in_contact: true,
            penetration: pushing.contact.penetration,
        },
        sensor: v(free.sensor, pushing.sensor),
        control: ControllerOutput {
            tau: v(c.tau, d.tau),
            error_fx: x(c.error_fx, d.error_fx),
            error_fy: x(c.error_fy, d.error_fy),
            command: v(c.command, d.command),
            task_force: v(c.task_force, d.task_force),
            ..*c
        },
        ..*free
    }
}

fn evaluate(p: &SystemParams, time: f64, state: &PlantState, filter_state: f64) -> Signals {
    evaluate_in(p, time, state, filter_state, None)
}

/// [`evaluate`] with the contact in `mode` (an integrator's held branch), or in the mode
/// of its guards.
fn evaluate_in(
    p: &SystemParams,
    time: f64,
    state: &PlantState,
    filter_state: f64,
    mode: Option<ContactMode>,
) -> Signals {
    let tip = p.plant.tip_position(state);
    let tip_velocity = p.plant.tip_velocity(state);
    let contact = p.environment.contact_in(mode, time, tip, tip_velocity);
    let sensor = p.plant.sensor_force(state, contact.force);
    let reference = p.reference.eval(time);
    let filter = ForceRateFilter {
        state: filter_state,
    };
    let control = p.controller.control(&ControllerInputs {
        q: state.q,
        qd: state.qd,
        force: sensor,
        ref_y: reference.position,
        ref_vy: reference.velocity,
        ref_ay: reference.acceleration,
        measured_force_rate: filter.rate(sensor.x, p.controller.force_rate_tau),
    });
    Signals {
        time,
        state: *state,
        tip,
        tip_velocity,
        contact,
        sensor,
        reference,
        control,
    }
}
