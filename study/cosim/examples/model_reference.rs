//! The outputs the physics crate gives for an input table, computed without FMI, in the
//! way an FMI 2.0 Co-Simulation importer such as FMPy samples an FMU: inputs of row k are
//! held over [t_k, t_k+1), and the outputs recorded at t_k+1 are those after the step,
//! with the inputs of row k still set.
//!
//! ```text
//! cargo run --release -p cosim --example model_reference -- robot|controller INPUT.csv OUTPUT.csv [VARIABLE=VALUE]...
//! ```
//! The tests in tests/python compare FMPy's `simulate_fmu` of each FMU with this.

use contact_physics::controller::{ControllerInputs, ForceRateFilter};
use contact_physics::plant::{PlantInputs, PlantState};
use cosim_engine::csv::{CsvWriter, read};
use fmi_export::{Model, Values};
use fmi_values::Value;
use nalgebra::Vector2;
use std::path::Path;

fn values<M: Model>(settings: &[String]) -> Values {
    let variables = M::variables();
    let mut values = Values::from_starts(&variables);
    for s in settings {
        let (name, value) = s.split_once('=').expect("VARIABLE=VALUE");
        let v = variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        let slot = v.value_reference as usize;
        match Value::parse(value, v.var_type).unwrap_or_else(|e| panic!("{name}: {e}")) {
            Value::Real(x) => values.reals[slot] = x,
            Value::Integer(x) => values.integers[slot] = x,
            Value::Boolean(x) => values.booleans[slot] = x,
        }
    }
    values
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [model, input, output, settings @ ..] = args.as_slice() else {
        panic!("usage: model_reference robot|controller INPUT.csv OUTPUT.csv [VARIABLE=VALUE]...");
    };
    let table = read(Path::new(input)).unwrap();
    let col = |name: &str| {
        table
            .column(name)
            .unwrap_or_else(|| panic!("input table lacks {name}"))
    };
    let n = table.time.len();
    match model.as_str() {
        "robot" => {
            let v = values::<fmu_robot::Robot>(settings);
            let robot = fmu_robot::Robot::configure(&v).unwrap();
            let p = *robot.params();
            let mut state: PlantState = fmu_robot::Robot::initial_state(&v);
            let names = [
                "q1",
                "q2",
                "qd1",
                "qd2",
                "tip.x",
                "tip.y",
                "tip.vx",
                "tip.vy",
                "sensor.fx",
                "sensor.fy",
                "passive.s",
                "passive.sd",
                "applied.tau1",
                "applied.tau2",
            ];
            let mut w = CsvWriter::create(Path::new(output), &names.map(String::from)).unwrap();
            let (tau1, tau2, fx, fy) = (
                col("tau1"),
                col("tau2"),
                col("contact.fx"),
                col("contact.fy"),
            );
            let outputs = |s: &PlantState, u: &PlantInputs| -> Vec<f64> {
                let tip = p.tip_position(s);
                let tv = p.tip_velocity(s);
                let f = p.sensor_force(s, u.contact);
                let a = p.applied_torque(u.tau);
                vec![
                    s.q.x, s.q.y, s.qd.x, s.qd.y, tip.x, tip.y, tv.x, tv.y, f.x, f.y, s.s, s.sd,
                    a.x, a.y,
                ]
            };
            for k in 0..n {
                let u = PlantInputs {
                    tau: Vector2::new(tau1[k], tau2[k]),
                    contact: Vector2::new(fx[k], fy[k]),
                    tau_dist: Vector2::zeros(),
                };
                if k == 0 {
                    w.row(table.time[0], &outputs(&state, &u)).unwrap();
                }
                if k + 1 < n {
                    p.advance(
                        &mut state,
                        &u,
                        table.time[k + 1] - table.time[k],
                        robot.max_substep(),
                    );
                    w.row(table.time[k + 1], &outputs(&state, &u)).unwrap();
                }
            }
            w.finish().unwrap();
        }
        "controller" => {
            let v = values::<fmu_controller::Controller>(settings);
            let c = fmu_controller::Controller::configure(&v).unwrap();
            let (p, reference) = (*c.params(), *c.reference());
            let names = [
                "tau1",
                "tau2",
                "ref.y",
                "ref.vy",
                "error.x",
                "error.y",
                "error.fx",
                "command.ax",
                "command.ay",
                "taskForce.fx",
                "taskForce.fy",
            ];
            let mut w = CsvWriter::create(Path::new(output), &names.map(String::from)).unwrap();
            let (q1, q2, qd1, qd2, fx, fy) = (
                col("q1"),
                col("q2"),
                col("qd1"),
                col("qd2"),
                col("force.fx"),
                col("force.fy"),
            );
            let mut filter = ForceRateFilter::new(fx[0]);
            let outputs = |t: f64, k: usize, filter: &ForceRateFilter| -> Vec<f64> {
                let r = reference.eval(t);
                let o = p.control(&ControllerInputs {
                    q: Vector2::new(q1[k], q2[k]),
                    qd: Vector2::new(qd1[k], qd2[k]),
                    force: Vector2::new(fx[k], fy[k]),
                    ref_y: r.position,
                    ref_vy: r.velocity,
                    ref_ay: r.acceleration,
                    measured_force_rate: filter.rate(fx[k], p.force_rate_tau),
                });
                vec![
                    o.tau.x,
                    o.tau.y,
                    r.position,
                    r.velocity,
                    o.error_x,
                    o.error_y,
                    o.error_fx,
                    o.command.x,
                    o.command.y,
                    o.task_force.x,
                    o.task_force.y,
                ]
            };
            w.row(table.time[0], &outputs(table.time[0], 0, &filter))
                .unwrap();
            for (k, &fx_k) in fx.iter().enumerate() {
                if k + 1 < n {
                    filter.advance(fx_k, p.force_rate_tau, table.time[k + 1] - table.time[k]);
                    w.row(table.time[k + 1], &outputs(table.time[k + 1], k, &filter))
                        .unwrap();
                }
            }
            w.finish().unwrap();
        }
        other => panic!("unknown model {other}"),
    }
}
