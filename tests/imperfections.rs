//! The imperfections of a real rig (issue 16), through the packaged FMUs: the robot's force
//! sensor (bias, seeded noise, low-pass filter, transport delay, all on the sensor's own
//! sample grid) and the controller's sampling, each against its definition; their states
//! through save, restore and serialization; their bad values refused; and the actuators'
//! first-order torque lag.

use fmu_tests::{Fmu, Instance, assert_refused, fmi2FMUstate, fmi2Status};

/// A robot instance with `params` set before initialization, started at 0.
fn robot<'a>(fmu: &'a Fmu, params: &[(&str, f64)], integers: &[(&str, i32)]) -> Instance<'a> {
    let i = fmu.instantiate("imperfect robot");
    assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    for &(name, x) in params {
        assert_eq!(i.set_real(name, x), fmi2Status::Ok, "{name}");
    }
    for &(name, x) in integers {
        assert_eq!(i.set_integer(name, x), fmi2Status::Ok, "{name}");
    }
    assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
    assert_eq!(
        i.exitInitializationMode(),
        fmi2Status::Ok,
        "{:#?}",
        i.log.take()
    );
    i
}

/// Drives the robot's contact force with `force(t)` (the tip sensor reads −contact) at the
/// communication points `n · step` up to `stop`, and returns (t, sensor.fx) read at each.
fn readings(i: &Instance<'_>, step: f64, stop: f64, force: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    let n = (stop / step).round() as usize;
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = k as f64 * step;
        assert_eq!(i.set_real("contact.fx", -force(t)), fmi2Status::Ok);
        out.push((t, i.real("sensor.fx")));
        assert_eq!(i.doStep(t, step, 1), fmi2Status::Ok, "{:#?}", i.log.peek());
    }
    out
}

/// The readings at the instants that are multiples of `every`.
fn at_multiples(r: &[(f64, f64)], every: f64) -> Vec<(i64, f64)> {
    r.iter()
        .filter_map(|&(t, x)| {
            let k = (t / every).round();
            ((t - k * every).abs() < 1e-12).then_some((k as i64, x))
        })
        .collect()
}

/// Saves the state of `a`, continues it with `continued`, and checks that the same
/// continuation follows the state restored in memory and, deserialized, in a new robot of
/// each of `params_of_others` (a state carries its parameters and internal state); returns
/// the continuation.
fn assert_state_round_trips(
    fmu: &Fmu,
    a: &Instance<'_>,
    continued: impl Fn(&Instance<'_>) -> Vec<f64>,
    params_of_others: &[&[(&str, f64)]],
) -> Vec<f64> {
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(a.getFMUstate(&mut state), fmi2Status::Ok);
    let blob = a.serialize(state);
    let first = continued(a);
    assert_eq!(a.setFMUstate(state), fmi2Status::Ok);
    assert_eq!(continued(a), first, "restored in memory");
    assert_eq!(a.freeFMUstate(&mut state), fmi2Status::Ok);
    for params in params_of_others {
        let b = robot(fmu, params, &[]);
        let mut restored: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(b.deSerializeFMUstate(&blob, &mut restored), fmi2Status::Ok);
        assert_eq!(b.setFMUstate(restored), fmi2Status::Ok);
        assert_eq!(
            continued(&b),
            first,
            "restored from its serialization into a robot with {params:?}"
        );
        assert_eq!(b.freeFMUstate(&mut restored), fmi2Status::Ok);
    }
    first
}

#[test]
fn bias_is_added_to_the_ideal_sensor() {
    let fmu = Fmu::open("robot");
    let i = robot(
        &fmu,
        &[("sensor.bias.fx", 1.5), ("sensor.bias.fy", -0.25)],
        &[],
    );
    assert_eq!(i.set_real("contact.fx", -20.0), fmi2Status::Ok);
    assert_eq!(i.set_real("contact.fy", 3.0), fmi2Status::Ok);
    assert_eq!(i.real("sensor.fx"), 21.5);
    assert_eq!(i.real("sensor.fy"), -3.25);
}

/// A delay of whole samples is exact; a fraction of one interpolates linearly between the
/// samples around it, which on a ramp is exact too.
#[test]
fn the_delay_is_exact_to_a_sample_and_interpolates_a_fraction() {
    let fmu = Fmu::open("robot");
    let ramp = |t: f64| 1000.0 * t;
    for delay in [5e-4, 2.5e-4] {
        let i = robot(&fmu, &[("sensor.delay", delay)], &[]);
        for (t, x) in readings(&i, 1e-4, 3e-3, ramp) {
            let expected = ramp((t - delay).max(0.0));
            assert!(
                (x - expected).abs() < 1e-9,
                "delay {delay}, t = {t}: {x} vs {expected}"
            );
        }
    }
}

#[test]
fn the_filter_has_the_lags_step_response() {
    let fmu = Fmu::open("robot");
    let tau = 5e-4;
    let i = robot(&fmu, &[("sensor.filter.tau", tau)], &[]);
    let step_at = 1e-3;
    let r = readings(
        &i,
        1e-4,
        4e-3,
        |t| if t >= step_at - 1e-12 { 1.0 } else { 0.0 },
    );
    let x: f64 = 1e-4 / tau;
    for (t, y) in r {
        // The samples joined by straight lines ramp up over the period before the step,
        // and the lag of that ramp reads 1 − (e^(−nx) − e^(−(n+1)x))/x n periods after it.
        let n = ((t - step_at) / 1e-4).round();
        let expected = if n < 0.0 {
            0.0
        } else {
            1.0 - ((-n * x).exp() - (-(n + 1.0) * x).exp()) / x
        };
        assert!((y - expected).abs() < 1e-12, "t = {t}: {y} vs {expected}");
    }
}

#[test]
fn noise_has_its_std_repeats_with_its_seed_and_ignores_the_step() {
    let fmu = Fmu::open("robot");
    let params = [("sensor.noise.std", 0.5)];
    let fine = readings(&robot(&fmu, &params, &[]), 1e-4, 0.3, |_| 2.0);
    let values: Vec<f64> = fine.iter().map(|r| r.1).collect();
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let std = (values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    assert!((mean - 2.0).abs() < 0.03, "mean {mean}");
    assert!((std - 0.5).abs() < 0.02, "std {std}");
    // Same seed, same numbers; another seed, others.
    assert_eq!(
        fine,
        readings(&robot(&fmu, &params, &[]), 1e-4, 0.3, |_| 2.0)
    );
    let other = readings(
        &robot(&fmu, &params, &[("sensor.noise.seed", 2)]),
        1e-4,
        0.3,
        |_| 2.0,
    );
    assert_ne!(fine, other);
    // A master stepping 1 ms reads, at its points, the very samples of the 0.1 ms run.
    let coarse = readings(&robot(&fmu, &params, &[]), 1e-3, 0.3, |_| 2.0);
    assert_eq!(at_multiples(&coarse, 1e-3), at_multiples(&fine, 1e-3));
}

#[test]
fn a_sampled_sensor_does_not_depend_on_the_communication_step() {
    let fmu = Fmu::open("robot");
    let params = [
        ("sensor.noise.std", 0.2),
        ("sensor.filter.tau", 3e-4),
        ("sensor.delay", 2e-4),
    ];
    let force = |t: f64| 10.0 * (300.0 * t).sin();
    let fine = readings(&robot(&fmu, &params, &[]), 2.5e-5, 0.02, force);
    let sample = readings(&robot(&fmu, &params, &[]), 1e-4, 0.02, force);
    assert_eq!(at_multiples(&fine, 1e-4), at_multiples(&sample, 1e-4));
}

#[test]
fn the_sensor_state_survives_save_restore_and_serialization() {
    let fmu = Fmu::open("robot");
    let params = [
        ("sensor.noise.std", 0.3),
        ("sensor.filter.tau", 2e-4),
        ("sensor.delay", 1e-3),
    ];
    let force = |t: f64| 5.0 + 50.0 * t;
    let a = robot(&fmu, &params, &[]);
    readings(&a, 1e-4, 5e-3, force);
    let continued = |i: &Instance<'_>| -> Vec<f64> {
        (0..40)
            .map(|k| {
                let t = 5e-3 + k as f64 * 1e-4;
                assert_eq!(i.set_real("contact.fx", -force(t)), fmi2Status::Ok);
                let x = i.real("sensor.fx");
                assert_eq!(i.doStep(t, 1e-4, 1), fmi2Status::Ok);
                x
            })
            .collect()
    };
    // Into another instance, from bytes: the delay line and the filter come back, also into
    // an instance with an ideal sensor.
    let first = assert_state_round_trips(&fmu, &a, continued, &[&params, &[]]);
    assert_eq!(first.len(), 40);
}

#[test]
fn bad_sensor_values_are_refused_at_exit_initialization() {
    let fmu = Fmu::open("robot");
    let cases: &[(&str, f64, &[&str])] = &[
        (
            "sensor.delay",
            20.0,
            &[
                "`sensor.delay` = 20",
                "more than the 100000 the delay line holds",
            ],
        ),
        ("sensor.delay", -1e-3, &["`sensor.delay` = -0.001", ">= 0"]),
        (
            "sensor.noise.std",
            -0.1,
            &["`sensor.noise.std` = -0.1", ">= 0"],
        ),
        (
            "sensor.filter.tau",
            f64::NAN,
            &["`sensor.filter.tau` = NaN"],
        ),
        ("sensor.period", 0.0, &["`sensor.period` = 0", "> 0"]),
    ];
    for &(name, value, needles) in cases {
        let i = fmu.instantiate("bad sensor");
        assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        assert_eq!(i.set_real(name, value), fmi2Status::Ok);
        assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
        let _ = i.log.take();
        assert_refused(i.exitInitializationMode(), &i.log, needles);
    }
    let i = fmu.instantiate("bad seed");
    assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    assert_eq!(i.set_integer("sensor.noise.seed", -1), fmi2Status::Ok);
    assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
    assert_refused(
        i.exitInitializationMode(),
        &i.log,
        &["`sensor.noise.seed` = -1", ">= 0"],
    );
}

/// A controller with `sample.period` = `period`, started at 0.
fn controller(fmu: &Fmu, period: f64) -> Instance<'_> {
    let i = fmu.instantiate("sampled controller");
    assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    assert_eq!(i.set_real("sample.period", period), fmi2Status::Ok);
    assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
    assert_eq!(
        i.exitInitializationMode(),
        fmi2Status::Ok,
        "{:#?}",
        i.log.take()
    );
    i
}

/// Joint inputs that move a little with time.
fn set_joints(i: &Instance<'_>, t: f64) {
    for (name, x) in [
        ("q1", 0.109190 + 0.2 * t),
        ("q2", 1.570883 - 0.1 * t),
        ("qd1", 0.2),
        ("qd2", -0.1),
        ("force.fx", 10.0 * t),
    ] {
        assert_eq!(i.set_real(name, x), fmi2Status::Ok);
    }
}

#[test]
fn a_sampled_controller_holds_its_torque_between_samples() {
    let fmu = Fmu::open("controller");
    let period = 2e-3;
    let sampled = controller(&fmu, period);
    let continuous = controller(&fmu, 0.0);
    assert!(
        !sampled.boolean("torqueModel.valid"),
        "a held torque has no sensitivities"
    );
    assert!(continuous.boolean("torqueModel.valid"));
    let step = 5e-4;
    let mut held = (f64::NAN, f64::NAN);
    for k in 0..40 {
        let t = k as f64 * step;
        set_joints(&sampled, t);
        set_joints(&continuous, t);
        let tau = (sampled.real("tau1"), sampled.real("tau2"));
        if k % 4 == 0 {
            // A sample instant: the law at this instant's inputs.
            held = (continuous.real("tau1"), continuous.real("tau2"));
            assert_eq!(tau, held, "t = {t}");
        } else {
            assert_eq!(tau, held, "t = {t}: held since the last sample");
            assert_ne!(
                tau.0,
                continuous.real("tau1"),
                "t = {t}: the law has moved on"
            );
        }
        assert_eq!(sampled.doStep(t, step, 1), fmi2Status::Ok);
        assert_eq!(continuous.doStep(t, step, 1), fmi2Status::Ok);
    }
}

#[test]
fn a_coarse_step_takes_the_samples_inside_it_and_the_state_round_trips() {
    let fmu = Fmu::open("controller");
    // A 5 ms step over a 2 ms clock takes the samples at 0, 2 and 4 ms from the inputs
    // of its start; the torque read after it is the 4 ms one's.
    let coarse = controller(&fmu, 2e-3);
    let fine = controller(&fmu, 2e-3);
    set_joints(&coarse, 0.0);
    assert_eq!(coarse.doStep(0.0, 5e-3, 1), fmi2Status::Ok);
    set_joints(&fine, 0.0);
    for k in 0..5 {
        assert_eq!(fine.doStep(k as f64 * 1e-3, 1e-3, 1), fmi2Status::Ok);
    }
    // At 5 ms the inputs are the start's in both, and neither is at a sample instant.
    assert_eq!(coarse.real("tau1"), fine.real("tau1"));
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(coarse.getFMUstate(&mut state), fmi2Status::Ok);
    let blob = coarse.serialize(state);
    let next = |i: &Instance<'_>| {
        let mut out = Vec::new();
        for k in 0..8 {
            let t = 5e-3 + k as f64 * 1e-3;
            set_joints(i, t);
            out.push(i.real("tau1"));
            assert_eq!(i.doStep(t, 1e-3, 1), fmi2Status::Ok);
        }
        out
    };
    let first = next(&coarse);
    let other = controller(&fmu, 2e-3);
    let mut restored: fmi2FMUstate = std::ptr::null_mut();
    assert_eq!(
        other.deSerializeFMUstate(&blob, &mut restored),
        fmi2Status::Ok
    );
    assert_eq!(other.setFMUstate(restored), fmi2Status::Ok);
    assert_eq!(next(&other), first);
    assert_eq!(coarse.freeFMUstate(&mut state), fmi2Status::Ok);
    assert_eq!(other.freeFMUstate(&mut restored), fmi2Status::Ok);
}

#[test]
fn a_negative_sample_period_is_refused() {
    let fmu = Fmu::open("controller");
    let i = fmu.instantiate("bad period");
    assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
    assert_eq!(i.set_real("sample.period", -1e-3), fmi2Status::Ok);
    assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
    assert_refused(
        i.exitInitializationMode(),
        &i.log,
        &["`sample.period` = -0.001", ">= 0"],
    );
}

/// The closed form of the actuator lag: from `from` towards `to` over `elapsed` s.
fn lagged(from: f64, to: f64, elapsed: f64, time_constant: f64) -> f64 {
    to + (from - to) * (-elapsed / time_constant).exp()
}

#[test]
fn the_actuator_lag_starts_settled_and_has_its_step_response() {
    let fmu = Fmu::open("robot");
    let lag = 5e-3;
    // Once with the commanded torques held (RK4 substeps), once from a torque model that
    // commands the same constants (error-controlled steps).
    for model in [false, true] {
        let i = robot(&fmu, &[("actuator.lag", lag), ("limits.tau1", 3.0)], &[]);
        let command = |tau1: f64, tau2: f64| {
            if model {
                assert_eq!(i.set_boolean("torqueModel.valid", true), fmi2Status::Ok);
                assert_eq!(i.set_real("tau1.c0", tau1), fmi2Status::Ok);
                assert_eq!(i.set_real("tau2.c0", tau2), fmi2Status::Ok);
            } else {
                assert_eq!(i.set_real("tau1", tau1), fmi2Status::Ok);
                assert_eq!(i.set_real("tau2", tau2), fmi2Status::Ok);
            }
        };
        let tolerance = if model { 1e-8 } else { 1e-11 };
        command(2.0, 1.0);
        assert_eq!(i.real("applied.tau1"), 2.0, "settled before the first step");
        assert_eq!(
            i.doStep(0.0, 1e-3, 1),
            fmi2Status::Ok,
            "{:#?}",
            i.log.peek()
        );
        assert_eq!(i.real("applied.tau1"), 2.0, "settled on the first command");
        assert_eq!(i.real("applied.tau2"), 1.0);
        // A step of the command, the first joint's beyond its limit.
        command(10.0, -1.0);
        assert_eq!(
            i.real("applied.tau1"),
            2.0,
            "the lag's state, not the command"
        );
        assert!(i.boolean("applied.saturated"));
        for k in 1..=20 {
            // After the step from t, the command has acted for t.
            let t = k as f64 * 1e-3;
            assert_eq!(i.doStep(t, 1e-3, 1), fmi2Status::Ok, "{:#?}", i.log.peek());
            let (a1, a2) = (i.real("applied.tau1"), i.real("applied.tau2"));
            let (e1, e2) = (lagged(2.0, 3.0, t, lag), lagged(1.0, -1.0, t, lag));
            assert!(
                (a1 - e1).abs() < tolerance && (a2 - e2).abs() < tolerance,
                "model {model}, t = {t}: ({a1}, {a2}) against ({e1}, {e2})"
            );
        }
    }
}

#[test]
fn the_actuator_state_survives_save_restore_and_serialization() {
    let fmu = Fmu::open("robot");
    let params = [("actuator.lag", 2e-3)];
    let a = robot(&fmu, &params, &[]);
    assert_eq!(a.set_real("tau1", 1.0), fmi2Status::Ok);
    assert_eq!(a.doStep(0.0, 1e-3, 1), fmi2Status::Ok);
    assert_eq!(a.set_real("tau1", 4.0), fmi2Status::Ok);
    assert_eq!(a.doStep(1e-3, 1e-3, 1), fmi2Status::Ok);
    let continued = |i: &Instance<'_>| -> Vec<f64> {
        (2..8)
            .map(|k| {
                assert_eq!(i.set_real("tau1", 4.0), fmi2Status::Ok);
                assert_eq!(i.doStep(k as f64 * 1e-3, 1e-3, 1), fmi2Status::Ok);
                i.real("applied.tau1")
            })
            .collect()
    };
    // Into an instance without a lag too: the state carries it.
    let first = assert_state_round_trips(&fmu, &a, continued, &[&params, &[]]);
    assert!(
        first.windows(2).all(|w| w[0] < w[1] && w[1] < 4.0),
        "{first:?}"
    );
}

/// Real parameters set before initialization.
type Settings = &'static [(&'static str, f64)];

#[test]
fn bad_actuator_lags_are_refused_at_exit_initialization() {
    let fmu = Fmu::open("robot");
    let cases: &[(Settings, &[&str])] = &[
        (
            &[("actuator.lag", -1e-3)],
            &["`actuator.lag` = -0.001", ">= 0"],
        ),
        (
            &[("actuator.lag", f64::INFINITY)],
            &["`actuator.lag` = inf"],
        ),
        (
            &[("actuator.lag", 1e-6)],
            &[
                "`actuator.lag` = 0.000001 s",
                ">= solver.maxStep = 0.00001 s",
            ],
        ),
        (
            &[("actuator.lag", 1e-4), ("solver.maxStep", 1e-3)],
            &["`actuator.lag` = 0.0001 s", ">= solver.maxStep = 0.001 s"],
        ),
    ];
    for &(params, needles) in cases {
        let i = fmu.instantiate("bad lag");
        assert_eq!(i.setupExperiment(None, 0.0, None), fmi2Status::Ok);
        for &(name, value) in params {
            assert_eq!(i.set_real(name, value), fmi2Status::Ok);
        }
        assert_eq!(i.enterInitializationMode(), fmi2Status::Ok);
        let _ = i.log.take();
        assert_refused(i.exitInitializationMode(), &i.log, needles);
    }
}
