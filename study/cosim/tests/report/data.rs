//! Test data: a scenario run in process with the monolithic closed loop (sample and hold
//! at the communication step, what the FMUs do), written as the master's CSV: `time`,
//! then every output of robot, environment and controller in declaration order,
//! Booleans as 0/1.

use contact_physics::system::{Signals, SystemParams};
use contact_system::Scenario;
use cosim_engine::csv::CsvWriter;
use fmi_export::{Causality, Variable};
use std::path::Path;

fn outputs(vars: Vec<Variable>) -> Vec<&'static str> {
    vars.into_iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect()
}

/// The CSV header's columns after `time`, as (component, variable).
pub fn columns() -> Vec<(&'static str, &'static str)> {
    let mut all = Vec::new();
    all.extend(
        outputs(fmu_robot::variables())
            .into_iter()
            .map(|n| ("robot", n)),
    );
    all.extend(
        outputs(fmu_environment::variables())
            .into_iter()
            .map(|n| ("environment", n)),
    );
    all.extend(
        outputs(fmu_controller::variables())
            .into_iter()
            .map(|n| ("controller", n)),
    );
    all
}

/// The contact events seen at the communication points (the robot's `event.*` outputs,
/// located to the step).
#[derive(Default)]
struct Events {
    onsets: u32,
    lift_offs: u32,
    first_onset: f64,
    last_onset: f64,
    last_lift_off: f64,
    in_contact: bool,
}

impl Events {
    fn update(&mut self, t: f64, in_contact: bool) {
        if in_contact && !self.in_contact {
            self.onsets += 1;
            if self.onsets == 1 {
                self.first_onset = t;
            }
            self.last_onset = t;
        } else if !in_contact && self.in_contact {
            self.lift_offs += 1;
            self.last_lift_off = t;
        }
        self.in_contact = in_contact;
    }
}

fn value(p: &SystemParams, s: &Signals, e: &Events, component: &str, name: &str) -> f64 {
    let b = |x: bool| f64::from(u8::from(x));
    let c = &s.control;
    match (component, name) {
        ("robot", "event.inContact") => b(e.in_contact),
        ("robot", "event.onsets") => f64::from(e.onsets),
        ("robot", "event.liftOffs") => f64::from(e.lift_offs),
        ("robot", "event.firstOnset") => e.first_onset,
        ("robot", "event.lastOnset") => e.last_onset,
        ("robot", "event.lastLiftOff") => e.last_lift_off,
        ("robot", "q1") => s.state.q.x,
        ("robot", "q2") => s.state.q.y,
        ("robot", "qd1") => s.state.qd.x,
        ("robot", "qd2") => s.state.qd.y,
        ("robot", "tip.x") => s.tip.x,
        ("robot", "tip.y") => s.tip.y,
        ("robot", "tip.vx") => s.tip_velocity.x,
        ("robot", "tip.vy") => s.tip_velocity.y,
        ("robot", "sensor.fx") => s.sensor.x,
        ("robot", "sensor.fy") => s.sensor.y,
        ("robot", "passive.s") => s.state.s,
        ("robot", "passive.sd") => s.state.sd,
        ("robot", "applied.tau1") => p.plant.applied_torque(c.tau).x,
        ("robot", "applied.tau2") => p.plant.applied_torque(c.tau).y,
        ("robot", "applied.saturated") => b(p.plant.applied_torque(c.tau) != c.tau),
        ("robot", "energy.kinetic") => p.plant.kinetic_energy(&s.state),
        ("robot", "energy.potential") => p.plant.potential_energy(&s.state),
        ("environment", "force.fx") => s.contact.force.x,
        ("environment", "force.fy") => s.contact.force.y,
        ("environment", "force.normal") => s.contact.normal,
        ("environment", "penetration") => s.contact.penetration,
        ("environment", "power") => s.contact.power,
        ("environment", "inContact") => b(s.contact.in_contact),
        ("controller", "tau1") => c.tau.x,
        ("controller", "tau2") => c.tau.y,
        ("controller", "ref.x") => p.controller.wall_x,
        ("controller", "ref.y") => s.reference.position,
        ("controller", "ref.vy") => s.reference.velocity,
        ("controller", "ref.ay") => s.reference.acceleration,
        ("controller", "ref.fx") => p.controller.force_ref,
        ("controller", "error.x") => c.error_x,
        ("controller", "error.y") => c.error_y,
        ("controller", "error.vx") => c.error_vx,
        ("controller", "error.vy") => c.error_vy,
        ("controller", "error.fx") => c.error_fx,
        ("controller", "error.fy") => c.error_fy,
        ("controller", "command.ax") => c.command.x,
        ("controller", "command.ay") => c.command.y,
        ("controller", "taskForce.fx") => c.task_force.x,
        ("controller", "taskForce.fy") => c.task_force.y,
        ("controller", "singular") => b(c.singular),
        // An output added to an FMU later: the report does not read it.
        _ => 0.0,
    }
}

/// Runs `scenario` until `stop` at communication step `h` in process (the closed loop
/// configured by the FMUs' own code), writing a row every `interval` into `path` with the
/// master's CSV writer.
pub fn write_csv(scenario: &Scenario, stop: f64, h: f64, interval: f64, path: &Path) {
    let mut system =
        cosim::monolithic::system(&cosim::paper::scenario_assignments(scenario)).unwrap();
    let p = system.params;
    let columns = columns();
    let headers: Vec<String> = columns.iter().map(|(c, n)| format!("{c}.{n}")).collect();
    let mut csv = CsvWriter::create(path, &headers).unwrap();
    let steps = (stop / h).round() as usize;
    let every = ((interval / h).round() as usize).max(1);
    let mut row = vec![0.0; columns.len()];
    let mut events = Events::default();
    for i in 0..=steps {
        system.time = i as f64 * h;
        let s = system.signals();
        events.update(system.time, s.contact.in_contact);
        if i % every == 0 {
            for (v, (c, n)) in row.iter_mut().zip(&columns) {
                *v = value(&p, &s, &events, c, n);
            }
            csv.row(system.time, &row).unwrap();
        }
        if i < steps {
            system.step_sample_and_hold(h);
        }
    }
    csv.finish().unwrap();
}
