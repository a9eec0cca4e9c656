//! docs/model.md §2–§4 parameter checks at fmi2ExitInitializationMode and input checks at
//! fmi2DoStep of the robot and controller FMUs: status, and a message naming the
//! parameter (or input), its value and the rule.

use fmu_tests::{Fmu, Instance, assert_refused, fmi2Status};

/// A value to set before initialization.
#[derive(Clone, Copy)]
enum V {
    R(&'static str, f64),
    I(&'static str, i32),
}

fn set(i: &Instance<'_>, v: V) {
    let status = match v {
        V::R(name, x) => i.set_real(name, x),
        V::I(name, x) => i.set_integer(name, x),
    };
    assert_eq!(
        status,
        fmi2Status::Ok,
        "setting a parameter before initialization is legal"
    );
}

/// Sets `values`, then expects fmi2ExitInitializationMode to refuse with `needles`, and
/// the instance to stay in initialization mode, so a corrected value then succeeds.
#[track_caller]
fn refused(fmu: &Fmu, values: &[V], needles: &[&str], fix: V) {
    let i = fmu.instantiate("bad-parameter");
    assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    for &v in values {
        set(&i, v);
    }
    assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
    let _ = i.log.take();
    assert_refused(i.exitInitializationMode(), &i.log, needles);
    set(&i, fix);
    assert_eq!(
        i.exitInitializationMode(),
        fmi2Status::Ok,
        "{:#?}",
        i.log.take()
    );
    assert_eq!(i.doStep(0.0, 1e-5, 1), fmi2Status::Ok);
}

#[test]
fn robot_parameters_are_checked_with_name_value_and_rule() {
    let fmu = Fmu::open("robot");
    let cases: Vec<(Vec<V>, Vec<&str>, V)> = vec![
        (
            vec![V::R("L1", 0.0)],
            vec!["`L1` = 0: must be > 0 (declared bound)"],
            V::R("L1", 0.4),
        ),
        (
            vec![V::R("L2", -0.3)],
            vec!["`L2` = -0.3", "> 0"],
            V::R("L2", 0.3),
        ),
        (
            vec![V::R("m1", 0.0)],
            vec!["`m1` = 0", "> 0"],
            V::R("m1", 1.0),
        ),
        (
            vec![V::R("m2", -1.0)],
            vec!["`m2` = -1", "> 0"],
            V::R("m2", 0.5),
        ),
        (
            vec![V::R("L1", f64::NAN)],
            vec!["`L1` = NaN"],
            V::R("L1", 0.4),
        ),
        (
            vec![V::R("tool.k", -1.0)],
            vec!["`tool.k` = -1: must be >= 0 (declared bound)"],
            V::R("tool.k", 1e3),
        ),
        (
            vec![V::I("tool.kind", 2), V::R("tool.d", -75.0)],
            vec!["`tool.d` = -75", ">= 0"],
            V::R("tool.d", 75.0),
        ),
        (
            vec![V::R("friction.b1", -0.1)],
            vec!["`friction.b1` = -0.1"],
            V::R("friction.b1", 0.0),
        ),
        (
            vec![V::I("tool.kind", 3)],
            vec![
                "`tool.kind` = 3",
                "0 (rigid), 1 (spring) or 2 (spring-damper)",
            ],
            V::I("tool.kind", 2),
        ),
        (
            vec![V::I("tool.kind", -1)],
            vec!["`tool.kind` = -1"],
            V::I("tool.kind", 0),
        ),
        (
            vec![V::I("sensor.location", 2)],
            vec![
                "`sensor.location` = 2",
                "must be 0 (tool tip) or 1 (wrist, between flange and passive module) (declared bound)",
            ],
            V::I("sensor.location", 1),
        ),
        (
            vec![V::I("tool.kind", 1), V::R("tool.mass", 0.0)],
            vec!["`tool.mass` = 0"],
            V::R("tool.mass", 0.1),
        ),
        (
            vec![V::R("solver.maxStep", 0.0)],
            vec!["`solver.maxStep` = 0", "> 0"],
            V::R("solver.maxStep", 1e-5),
        ),
        (
            vec![V::R("limits.tau1", -5.0)],
            vec!["`limits.tau1` = -5"],
            V::R("limits.tau1", 0.0),
        ),
    ];
    for (values, needles, fix) in cases {
        refused(&fmu, &values, &needles, fix);
    }
    // A tool mass of zero is legal for the rigid tool, whose mass rides at the wrist.
    let i = fmu.instantiate("rigid-massless");
    set(&i, V::I("tool.kind", 0));
    set(&i, V::R("tool.mass", 0.0));
    i.init(0.0, None);
}

#[test]
fn controller_parameters_are_checked_with_name_value_and_rule() {
    let fmu = Fmu::open("controller");
    let cases: Vec<(Vec<V>, Vec<&str>, V)> = vec![
        (
            vec![V::R("model.L1", 0.0)],
            vec!["`model.L1` = 0: must be > 0 (declared bound)"],
            V::R("model.L1", 0.4),
        ),
        (
            vec![V::R("model.m2", -0.5)],
            vec!["`model.m2` = -0.5"],
            V::R("model.m2", 0.5),
        ),
        (
            vec![V::R("kEnv", 0.0)],
            vec!["`kEnv` = 0", "> 0"],
            V::R("kEnv", 1e6),
        ),
        (
            vec![V::R("gain.kNP", -1.0)],
            vec!["`gain.kNP` = -1"],
            V::R("gain.kNP", 1e7),
        ),
        (
            vec![V::R("forceRate.tau", 0.0)],
            vec!["`forceRate.tau` = 0"],
            V::R("forceRate.tau", 1e-3),
        ),
        (
            vec![V::R("dls.lambda", 0.0)],
            vec!["`dls.lambda` = 0"],
            V::R("dls.lambda", 1e-2),
        ),
        (
            vec![V::I("forceRate.source", 2)],
            vec![
                "`forceRate.source` = 2",
                "must be 0 (model: kEnv * xdot (Eq. 20 differentiated)) or 1 (measured: filtered derivative of force.fx) (declared bound)",
            ],
            V::I("forceRate.source", 1),
        ),
        (
            vec![V::R("traj.vmax", 0.0)],
            vec!["`traj.vmax` = 0: must be > 0 (declared bound)"],
            V::R("traj.vmax", 0.04),
        ),
        (
            vec![V::R("traj.jmax", -0.005)],
            vec!["`traj.jmax` = -0.005: must be > 0 (declared bound)"],
            V::R("traj.jmax", 0.005),
        ),
        (
            vec![V::R("traj.y1", f64::INFINITY)],
            vec!["`traj.y1` = inf: must be finite (declared bound)"],
            V::R("traj.y1", 0.45),
        ),
    ];
    for (values, needles, fix) in cases {
        refused(&fmu, &values, &needles, fix);
    }
}

/// A NaN or infinite input at fmi2DoStep is refused, naming it, and the state is kept.
#[test]
fn non_finite_inputs_are_refused_at_do_step_and_the_state_is_kept() {
    for (id, input, output) in [
        ("robot", "tau1", "q1"),
        ("robot", "contact.fx", "tip.x"),
        ("controller", "force.fx", "tau1"),
        ("controller", "q2", "tau2"),
    ] {
        let fmu = Fmu::open(id);
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let i = fmu.instantiate("bad-input");
            i.init(0.0, None);
            assert_eq!(i.doStep(0.0, 1e-4, 1), fmi2Status::Ok);
            let before = i.state_bytes();
            let good = i.real(input);
            assert_eq!(
                i.set_real(input, bad),
                fmi2Status::Ok,
                "an input may be set to anything"
            );
            let _ = i.log.take();
            assert_refused(
                i.doStep(1e-4, 1e-4, 1),
                &i.log,
                &[
                    "fmi2DoStep",
                    &format!("`{input}` = {bad}"),
                    "must be finite",
                ],
            );
            // Reading a feedthrough output is refused too: never a NaN.
            let mut value = [0.0];
            let status = i.getReal(&[i.def.vr(output)], &mut value);
            if status == fmi2Status::Ok {
                assert!(value[0].is_finite(), "{id}.{output} = {}", value[0]);
            }
            assert_eq!(i.set_real(input, good), fmi2Status::Ok);
            assert_eq!(
                i.state_bytes(),
                before,
                "{id}: the refused step changed the state"
            );
            assert_eq!(
                i.doStep(1e-4, 1e-4, 1),
                fmi2Status::Ok,
                "{id}: the FMU goes on after the bad input is corrected"
            );
        }
    }
}
