//! Which coupling makes a fixed scenario's sampled force peak depend on the step.
//!
//! `cargo run --release -p cosim --example step_sensitivity -- SCENARIO H [STOP]`
//!
//! Runs the scenario's closed loop in-process (no FMI) at step H four ways and prints the
//! maximum of `sensor.fx` sampled every 1 ms (f_D minus it is the report's "[f] min" of
//! the normal force error) and the true peak over all steps:
//! - `hold`: every coupling signal held over the step, exactly what a master does with
//!   the FMUs (the scheme of `Monolithic::step_sample_and_hold`);
//! - `torque-held`: the controller's torque held, the wall force evaluated in every RK4
//!   stage;
//! - `force-held`: the wall force held, the controller evaluated in every RK4 stage;
//! - `one-ode`: nothing held, the whole loop as one ODE.
//!
//! Run it at H and H/2: what changes most between the two tells which held signal the
//! step-size dependence comes from. The filter of `forceRate.source` = 1 is not modelled
//! here (the paper's scenarios use source 0).

use contact_physics::plant::{PlantInputs, PlantState};
use contact_physics::system::SystemParams;
use nalgebra::Vector2;

#[derive(Clone, Copy, PartialEq, Debug)]
enum Coupling {
    Hold,
    TorqueHeld,
    ForceHeld,
    OneOde,
}

/// Wall force on the tool, measured force and controller torque at one instant (the
/// force-rate filter is not modelled: source 0 does not use it).
fn loop_signals(p: &SystemParams, t: f64, state: &PlantState) -> [Vector2<f64>; 3] {
    let s = p.signals_at(t, state, 0.0);
    [s.contact.force, s.sensor, s.control.tau]
}

fn displaced(s: &PlantState, rate: &PlantState, h: f64) -> PlantState {
    PlantState {
        q: s.q + rate.q * h,
        qd: s.qd + rate.qd * h,
        s: s.s + rate.s * h,
        sd: s.sd + rate.sd * h,
        tau: s.tau + rate.tau * h,
    }
}

/// One RK4 step of the plant with the chosen signals held at their values at `t`.
fn step(p: &SystemParams, coupling: Coupling, t: f64, state: &mut PlantState, h: f64) {
    let [force0, _, tau0] = loop_signals(p, t, state);
    let compliant = p.plant.tool.kind.is_compliant();
    let rate = |time: f64, s: &PlantState| {
        let [force, _, tau] = loop_signals(p, time, s);
        let (tau, contact) = match coupling {
            Coupling::Hold => (tau0, force0),
            Coupling::TorqueHeld => (tau0, force),
            Coupling::ForceHeld => (tau, force0),
            Coupling::OneOde => (tau, force),
        };
        let inputs = PlantInputs {
            tau,
            contact,
            tau_dist: Vector2::zeros(),
        };
        let (qdd, sdd) = p.plant.accelerations(s, &inputs);
        PlantState {
            q: s.qd,
            qd: qdd,
            s: if compliant { s.sd } else { 0.0 },
            sd: if compliant { sdd } else { 0.0 },
            // The scenarios studied here have no actuator lag.
            tau: Vector2::zeros(),
        }
    };
    let k1 = rate(t, state);
    let k2 = rate(t + h / 2.0, &displaced(state, &k1, h / 2.0));
    let k3 = rate(t + h / 2.0, &displaced(state, &k2, h / 2.0));
    let k4 = rate(t + h, &displaced(state, &k3, h));
    let sixth = h / 6.0;
    state.q += (k1.q + 2.0 * (k2.q + k3.q) + k4.q) * sixth;
    state.qd += (k1.qd + 2.0 * (k2.qd + k3.qd) + k4.qd) * sixth;
    state.s += (k1.s + 2.0 * (k2.s + k3.s) + k4.s) * sixth;
    state.sd += (k1.sd + 2.0 * (k2.sd + k3.sd) + k4.sd) * sixth;
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: step_sensitivity SCENARIO H [STOP]";
    let name = args.get(1).ok_or(usage)?;
    let scenario = contact_system::scenario(name).ok_or_else(|| format!("no scenario '{name}'"))?;
    let h: f64 = args
        .get(2)
        .ok_or(usage)?
        .parse()
        .map_err(|e| format!("H: {e}"))?;
    let stop: f64 = match args.get(3) {
        Some(s) => s.parse().map_err(|e| format!("STOP: {e}"))?,
        None => scenario.stop_time,
    };
    let steps = (stop / h).round() as usize;
    let every = (1e-3 / h).round() as usize;
    if every == 0 || ((every as f64) * h - 1e-3).abs() > 1e-12 {
        return Err(format!("H = {h} must divide 1 ms"));
    }
    for coupling in [
        Coupling::Hold,
        Coupling::TorqueHeld,
        Coupling::ForceHeld,
        Coupling::OneOde,
    ] {
        let system = cosim::monolithic::system(&cosim::paper::scenario_assignments(scenario))
            .map_err(|e| e.0)?;
        let p = system.params;
        let mut state = system.state;
        let (mut sampled_max, mut peak, mut peak_time) = (f64::MIN, f64::MIN, 0.0);
        for k in 0..=steps {
            let t = k as f64 * h;
            let fx = loop_signals(&p, t, &state)[1].x;
            if fx > peak {
                (peak, peak_time) = (fx, t);
            }
            if k % every == 0 {
                sampled_max = sampled_max.max(fx);
            }
            if k < steps {
                step(&p, coupling, t, &mut state, h);
            }
        }
        println!(
            "{name} h = {h:e} {coupling:?}: sampled max fx {sampled_max:.6} N, true peak {peak:.6} N at {peak_time:.6} s"
        );
    }
    Ok(())
}
