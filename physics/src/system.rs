//! The whole closed loop (robot, controller, environment) in one process, without FMI.
//!
//! `step_sample_and_hold` does exactly what a co-simulation master does at a fixed
//! communication step (settle robot outputs → environment → sensor → controller, then
//! advance with inputs held), so it is both the benchmark of the FMI boundary's price and a
//! bit-for-bit reference for the FMUs. `step_continuous` couples all three as one ODE (the
//! controller and the wall evaluated inside every RK4 stage), the reference for the
//! coupling error of the co-simulation.

use crate::controller::{
    ControllerInputs, ControllerOutput, ControllerParams, ForceRateFilter, ForceRateSource,
};
use crate::double_s::{DoubleS, Sample};
use crate::environment::{ContactOutput, EnvironmentParams};
use crate::plant::{PlantInputs, PlantParams, PlantState};
use nalgebra::Vector2;

/// Everything the closed loop needs.
#[derive(Clone, Copy, Debug)]
pub struct SystemParams {
    pub plant: PlantParams,
    pub controller: ControllerParams,
    pub reference: DoubleS,
    pub environment: EnvironmentParams,
    /// Longest RK4 substep of the plant (the robot FMU's `solver.maxStep`).
    pub max_substep: f64,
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

/// The loop's state: the plant, the force-rate filter memory, the time.
#[derive(Clone, Copy, Debug)]
pub struct Monolithic {
    pub params: SystemParams,
    pub state: PlantState,
    pub filter: ForceRateFilter,
    pub time: f64,
}

impl Monolithic {
    /// Starts at `state` at t = 0 with the filter at rest on the initial force.
    pub fn new(params: SystemParams, state: PlantState) -> Self {
        let mut system = Monolithic {
            params,
            state,
            filter: ForceRateFilter::new(0.0),
            time: 0.0,
        };
        let fx = system.signals().sensor.x;
        system.filter = ForceRateFilter::new(fx);
        system
    }

    /// The signals at the current state and time, settled in the order of MODEL.md §6.
    pub fn signals(&self) -> Signals {
        evaluate(&self.params, self.time, &self.state, self.filter.state)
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

    /// One RK4 step of length `h` of the loop as a single ODE (no sample and hold).
    pub fn step_continuous(&mut self, h: f64) {
        let p = &self.params;
        let x0 = Flat::of(&self.state, self.filter.state);
        let rate = |t: f64, x: &Flat| -> Flat {
            let state = x.state();
            let s = evaluate(p, t, &state, x.1);
            let inputs = PlantInputs {
                tau: s.control.tau,
                contact: s.contact.force,
                tau_dist: Vector2::zeros(),
            };
            let (qdd, sdd) = p.plant.accelerations(&state, &inputs);
            let filter_rate = match p.controller.force_rate_source {
                ForceRateSource::Measured => (s.sensor.x - x.1) / p.controller.force_rate_tau,
                ForceRateSource::Model => 0.0,
            };
            Flat(
                [
                    state.qd.x,
                    state.qd.y,
                    if p.plant.tool.kind.is_compliant() {
                        state.sd
                    } else {
                        0.0
                    },
                    qdd.x,
                    qdd.y,
                    if p.plant.tool.kind.is_compliant() {
                        sdd
                    } else {
                        0.0
                    },
                ],
                filter_rate,
            )
        };
        let t = self.time;
        let k1 = rate(t, &x0);
        let k2 = rate(t + 0.5 * h, &x0.plus(&k1, 0.5 * h));
        let k3 = rate(t + 0.5 * h, &x0.plus(&k2, 0.5 * h));
        let k4 = rate(t + h, &x0.plus(&k3, h));
        let mut x = x0;
        for i in 0..6 {
            x.0[i] += h / 6.0 * (k1.0[i] + 2.0 * (k2.0[i] + k3.0[i]) + k4.0[i]);
        }
        x.1 += h / 6.0 * (k1.1 + 2.0 * (k2.1 + k3.1) + k4.1);
        self.state = x.state();
        self.filter.state = x.1;
        self.time += h;
    }
}

/// The loop's state as numbers: (q1, q2, s, qd1, qd2, sd) and the filter memory.
#[derive(Clone, Copy)]
struct Flat([f64; 6], f64);

impl Flat {
    fn of(state: &PlantState, filter: f64) -> Self {
        Flat(
            [
                state.q.x, state.q.y, state.s, state.qd.x, state.qd.y, state.sd,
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
        }
    }

    fn plus(&self, rate: &Flat, h: f64) -> Flat {
        let mut out = *self;
        for i in 0..6 {
            out.0[i] += h * rate.0[i];
        }
        out.1 += h * rate.1;
        out
    }
}

impl SystemParams {
    /// Every signal of the loop at `time`, `state` and force-rate filter memory, settled in
    /// the order of MODEL.md §6 (what the FMUs output at a communication point).
    pub fn signals_at(&self, time: f64, state: &PlantState, filter_state: f64) -> Signals {
        evaluate(self, time, state, filter_state)
    }
}

fn evaluate(p: &SystemParams, time: f64, state: &PlantState, filter_state: f64) -> Signals {
    let tip = p.plant.tip_position(state);
    let tip_velocity = p.plant.tip_velocity(state);
    let contact = p.environment.contact(time, tip, tip_velocity);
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
