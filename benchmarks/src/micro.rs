//! The micro benchmarks (`fmi-calls`, `robot-step`, `controller`): single FMI calls and
//! single steps of one packaged FMU through its C ABI.

use crate::harness::{self, Budget, Row, all_ok, per_op, row};
use crate::setup::{check, ready, refs, scenario_named};
use crate::{Config, Res};
use fmi_rs::fmi2::types::fmi2Status;
use std::hint::black_box;

pub(crate) fn fmi_calls(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "fmi-calls";
    let sc = scenario_named("fixed-rigid")?;
    let robot = ready(cfg, "robot", sc)?;
    let controller = ready(cfg, "controller", sc)?;
    let environment = ready(cfg, "environment", sc)?;
    let (r, c, e) = (
        &*robot.instance,
        &*controller.instance,
        &*environment.instance,
    );
    let q1 = refs(&robot, &["q1"])?;
    let out8 = refs(
        &robot,
        &[
            "q1", "q2", "qd1", "qd2", "tip.x", "tip.y", "tip.vx", "tip.vy",
        ],
    )?;
    let tau1 = refs(&robot, &["tau1"])?;
    let in8 = refs(
        &robot,
        &[
            "tau1",
            "tau2",
            "contact.fx",
            "contact.fy",
            "disturbance.tau1",
            "disturbance.tau2",
            "tau1",
            "tau2",
        ],
    )?;
    let ctrl_in = refs(
        &controller,
        &["q1", "q2", "qd1", "qd2", "force.fx", "force.fy"],
    )?;
    // Compute the robot's outputs once, so that the gets below find them up to date and
    // measure the call alone (the layer recomputes outputs only after an input changed).
    let mut v8 = [0.0; 8];
    check(&robot, "fmi2GetReal", r.getReal(&out8, &mut v8))?;
    let fresh = "outputs up to date (no input set in between): the cost of the call through fmi-rs, the C ABI and the export layer's checks";

    // What every call pays on entry: a call that moves values adds the array checks, the
    // flag test and its loops (BENCHMARKS.md, Profiles, counts them per call).
    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v: [f64; 0] = [];
        for _ in 0..n {
            bad |= r.getReal(black_box(&[]), black_box(&mut v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2GetReal");
    });
    rows.push(row(
        S,
        "fmi2GetReal, 0 values (entry and state checks only)",
        "ns/call",
        stats.scaled(1e9),
        None,
        "nvr = 0: fmi-rs's wrapper, the C ABI call, the panic guard and the instance and state checks; nothing moved, so no array check, flag test or loop",
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.0];
        for _ in 0..n {
            bad |= r.getReal(black_box(&q1), black_box(&mut v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2GetReal");
    });
    rows.push(row(
        S,
        "fmi2GetReal, 1 value (robot q1)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        fresh,
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.0; 8];
        for _ in 0..n {
            bad |= r.getReal(black_box(&out8), black_box(&mut v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2GetReal");
    });
    rows.push(row(
        S,
        "fmi2GetReal, 8 values (robot q1 q2 qd1 qd2 tip.x tip.y tip.vx tip.vy)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        fresh,
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.0];
        for i in 0..n {
            v[0] = i as f64 * 1e-12;
            bad |= r.setReal(black_box(&tau1), black_box(&v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2SetReal");
    });
    rows.push(row(
        S,
        "fmi2SetReal, 1 value (robot tau1)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        "",
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.109190, 1.570883, 0.0, 0.0, 0.0, 0.0];
        for i in 0..n {
            v[2] = i as f64 * 1e-12;
            bad |= c.setReal(black_box(&ctrl_in), black_box(&v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2SetReal");
    });
    rows.push(row(
        S,
        "fmi2SetReal, 6 values (controller's 6 Real inputs)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        "",
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.0; 8];
        for i in 0..n {
            v[7] = i as f64 * 1e-12;
            bad |= r.setReal(black_box(&in8), black_box(&v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2SetReal");
    });
    rows.push(row(
        S,
        "fmi2SetReal, 8 values (robot's 6 inputs + tau1, tau2 again)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        "8 value references: the robot's 6 Real inputs, then tau1 and tau2 repeated (no FMU has 8 Real inputs)",
    ));

    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut v = [0.0; 8];
        let mut t = [0.0];
        for i in 0..n {
            t[0] = i as f64 * 1e-12;
            bad |= r.setReal(black_box(&tau1), black_box(&t)) != fmi2Status::Ok;
            bad |= r.getReal(black_box(&out8), black_box(&mut v)) != fmi2Status::Ok;
        }
        all_ok(bad, "fmi2SetReal + fmi2GetReal");
    });
    rows.push(row(
        S,
        "robot fmi2SetReal(tau1) + fmi2GetReal of 8 (outputs recomputed)",
        "ns/call",
        stats.scaled(1e9),
        None,
        "a set makes the outputs stale: the get runs the robot's update_outputs (tip, sensor, applied torque, energies)",
    ));

    let h = 1e-5;
    let mut t = 0.0;
    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        for _ in 0..n {
            bad |= e.doStep(black_box(t), black_box(h), 1) != fmi2Status::Ok;
            t += h;
        }
        all_ok(bad, "fmi2DoStep");
    });
    rows.push(row(
        S,
        "environment fmi2DoStep (h = 1e-5 s)",
        "ns/call",
        stats.scaled(1e9),
        Budget::at_most(50.0),
        "the wall has no state: the export layer's own overhead of a step (checks, value backup)",
    ));
    Ok(())
}

pub(crate) fn robot_step(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "robot-step";
    for (kind, name) in [
        (0, "fixed-rigid"),
        (1, "fixed-spring"),
        (2, "fixed-spring-damper"),
    ] {
        let sc = scenario_named(name)?;
        let robot = ready(cfg, "robot", sc)?;
        let inputs = refs(&robot, &["tau1", "tau2", "contact.fx", "contact.fy"])?;
        // Held inputs: a torque near gravity compensation at the initial pose, no contact.
        check(
            &robot,
            "fmi2SetReal",
            robot.instance.setReal(&inputs, &[2.0, 0.3, 0.0, 0.0]),
        )?;
        let r = &*robot.instance;
        let mut t = 0.0;
        for (h, substeps) in [(1e-5, 1), (1e-4, 10)] {
            let stats = per_op(cfg.reps, cfg.target, |n| {
                let mut bad = false;
                for _ in 0..n {
                    bad |= r.doStep(black_box(t), black_box(h), 1) != fmi2Status::Ok;
                    t += h;
                }
                all_ok(bad, "robot fmi2DoStep");
            });
            rows.push(row(
                S,
                format!("robot fmi2DoStep h = {h:e} s ({substeps} RK4 substep{}), tool.kind = {kind} ({name})", if substeps > 1 { "s" } else { "" }),
                "ns/call",
                stats.scaled(1e9),
                if substeps == 1 { Budget::at_most(500.0) } else { None },
                if substeps == 1 {
                    "inputs set once (tau = (2, 0.3) N.m, no contact); solver.maxStep = 1e-5 s".to_owned()
                } else {
                    format!("{} ns per RK4 substep", harness::num(stats.median * 1e9 / substeps as f64))
                },
            ));
        }
    }
    Ok(())
}

pub(crate) fn controller(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "controller";
    let sc = scenario_named("fixed-rigid")?;
    let controller = ready(cfg, "controller", sc)?;
    let inputs = refs(
        &controller,
        &["q1", "q2", "qd1", "qd2", "force.fx", "force.fy"],
    )?;
    let outputs = refs(&controller, &["tau1", "tau2"])?;
    let c = &*controller.instance;
    let stats = per_op(cfg.reps, cfg.target, |n| {
        let mut bad = false;
        let mut u = [0.109190, 1.570883, 0.0, 0.0, 0.0, 0.0];
        let mut y = [0.0; 2];
        for i in 0..n {
            u[0] = 0.109190 + (i % 1024) as f64 * 1e-9;
            bad |= c.setReal(black_box(&inputs), black_box(&u)) != fmi2Status::Ok;
            bad |= c.getReal(black_box(&outputs), black_box(&mut y)) != fmi2Status::Ok;
        }
        all_ok(bad, "controller set + get");
    });
    rows.push(row(
        S,
        "controller evaluation: fmi2SetReal of 6 inputs + fmi2GetReal tau1, tau2",
        "ns/eval",
        stats.scaled(1e9),
        None,
        "fixed-rigid gains, initial pose; the get computes the outputs (double-S reference, feedback linearization)",
    ));
    Ok(())
}
