//! The physics through the FMUs: feedback linearization, static contact, and the coupling
//! error of the co-simulation against the same physics as one ODE.

mod common;

use common::{fmu_dir, robot_and_controller, run, set};
use cosim::system::{Assignment, SystemSpec};
use fmu_packer::system::scenario;

/// Eq. (17): e'' + kTV e' + kTP e = 0 with e(0) = e0, e'(0) = 0.
fn eq17(t: f64, e0: f64, k_tp: f64, k_tv: f64) -> f64 {
    let disc = (k_tv * k_tv / 4.0 - k_tp).sqrt();
    let (s1, s2) = (-k_tv / 2.0 + disc, -k_tv / 2.0 - disc);
    let a = e0 * s2 / (s2 - s1);
    let b = e0 - a;
    a * (s1 * t).exp() + b * (s2 * t).exp()
}

/// Largest |measured − analytic| tangential tip error over the run, at step `h`.
fn eq17_deviation(h: f64) -> (f64, f64) {
    // Rigid tool: the controller's model (arm + tool mass at the wrist) equals the plant.
    let table = run(
        &robot_and_controller(),
        &[set("robot.tool.kind=0")],
        0.5,
        h,
        1e-3,
    );
    let (y, y_ref) = (
        table.column("robot.tip.y").unwrap(),
        table.column("controller.ref.y").unwrap(),
    );
    let e0 = y_ref[0] - y[0];
    let worst = table
        .time
        .iter()
        .enumerate()
        .map(|(i, &t)| ((y_ref[i] - y[i]) - eq17(t, e0, 1e3, 1e2)).abs())
        .fold(0.0, f64::max);
    (worst, e0)
}

#[test]
fn tangential_error_follows_eq_17_and_the_deviation_halves_with_the_step() {
    let (dev, e0) = eq17_deviation(1e-5);
    let (dev_half, _) = eq17_deviation(0.5e-5);
    eprintln!(
        "e0 = {e0}, deviation {dev:e} at 1e-5 s, {dev_half:e} at 5e-6 s, ratio {}",
        dev / dev_half
    );
    assert!((e0 + 0.3418).abs() < 1e-4, "initial tangential error {e0}");
    assert!(
        dev < 1e-3 * e0.abs(),
        "deviation {dev} exceeds 1e-3 of |e0| = {}",
        e0.abs()
    );
    let ratio = dev / dev_half;
    assert!(
        (1.8..2.2).contains(&ratio),
        "halving h divides the deviation by {ratio}, not 2"
    );
}

#[test]
fn static_contact_settles_to_the_desired_force_for_each_tool() {
    for kind in 0..3 {
        // The tangential reference held at the initial tip y (a zero-length profile).
        let assignments = vec![
            set(&format!("robot.tool.kind={kind}")),
            set("robot.tool.k=1e3"),
            set("robot.tool.d=75"),
            set("environment.wall.model=2"),
            set("controller.traj.y0=0.3418"),
            set("controller.traj.y1=0.3418"),
        ];
        let table = run(
            &SystemSpec::paper(&fmu_dir()),
            &assignments,
            3.0,
            1e-5,
            1e-3,
        );
        let fx = table.column("robot.sensor.fx").unwrap();
        let last = *fx.last().unwrap();
        eprintln!("tool.kind {kind}: fx at 3 s = {last}");
        assert!(
            (last - 10.0).abs() <= 0.01,
            "tool.kind {kind}: fx = {last} N, not 10 ± 0.01 N"
        );
        let tail = &fx[fx.len() - 200..];
        assert!(
            tail.iter().all(|f| (f - 10.0).abs() <= 0.01),
            "tool.kind {kind}: not settled over the last 0.2 s"
        );
    }
}

/// The largest |co-simulation − continuous reference| of `signal` over the run.
fn coupling_error(name: &str, signal: &str) -> (f64, f64) {
    let s = scenario(name).unwrap();
    let assignments = Assignment::of_scenario(s);
    let cosim = run(
        &SystemSpec::paper(&fmu_dir()),
        &assignments,
        s.stop_time,
        1e-5,
        1e-3,
    );
    let mut reference = cosim::monolithic::system(&assignments).unwrap();
    let fine: f64 = 1e-6;
    let per_sample = (1e-3 / fine).round() as usize;
    let ours = cosim.column(signal).unwrap();
    let mut worst: f64 = 0.0;
    let mut scale: f64 = 0.0;
    for (i, &value) in ours.iter().enumerate() {
        let signals = reference.signals();
        let expected = match signal {
            "robot.sensor.fx" => signals.sensor.x,
            "controller.tau1" => signals.control.tau.x,
            _ => unreachable!(),
        };
        worst = worst.max((value - expected).abs());
        scale = scale.max(expected.abs());
        if i + 1 < ours.len() {
            for _ in 0..per_sample {
                reference.step_continuous(fine);
            }
        }
    }
    (worst, scale)
}

#[test]
fn coupling_error_of_the_fixed_scenarios_is_bounded() {
    // The co-simulation holds every coupling signal over a 1e-5 s step; the reference
    // integrates the three parts as one ODE at 1e-6 s. The bounds are what this sample
    // and hold may cost at the default step (measured, with a margin of about 2).
    for (name, fx_bound, tau_bound) in
        [("fixed-rigid", 1.0, 2.0), ("fixed-spring-damper", 1.0, 2.0)]
    {
        let (fx_err, fx_scale) = coupling_error(name, "robot.sensor.fx");
        let (tau_err, tau_scale) = coupling_error(name, "controller.tau1");
        eprintln!(
            "{name}: |sensor.fx error| <= {fx_err:.4e} N (max |fx| {fx_scale:.3}), |tau1 error| <= {tau_err:.4e} N.m (max |tau1| {tau_scale:.3})"
        );
        assert!(
            fx_err <= fx_bound,
            "{name}: sensor.fx coupling error {fx_err} N > {fx_bound} N"
        );
        assert!(
            tau_err <= tau_bound,
            "{name}: tau1 coupling error {tau_err} N.m > {tau_bound} N.m"
        );
    }
}
