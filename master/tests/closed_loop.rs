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

/// The largest |co-simulation − continuous reference| of sensor.fx and of tau1 over the
/// run (with the largest |reference| of each), at the scenario's default communication
/// step, the reference integrated at a tenth of it.
fn coupling_errors(name: &str) -> [(f64, f64); 2] {
    let s = scenario(name).unwrap();
    let step = fmu_packer::system::COMMUNICATION_STEP;
    let assignments = Assignment::of_scenario(s);
    let cosim = run(
        &SystemSpec::paper(&fmu_dir()),
        &assignments,
        s.stop_time,
        step,
        1e-3,
    );
    let mut reference = cosim::monolithic::system(&assignments).unwrap();
    let fine = step / 10.0;
    let per_sample = (1e-3 / fine).round() as usize;
    let fx = cosim.column("robot.sensor.fx").unwrap();
    let tau1 = cosim.column("controller.tau1").unwrap();
    let mut out = [(0.0f64, 0.0f64); 2];
    for i in 0..fx.len() {
        let signals = reference.signals();
        for (slot, (ours, expected)) in out
            .iter_mut()
            .zip([(fx[i], signals.sensor.x), (tau1[i], signals.control.tau.x)])
        {
            slot.0 = slot.0.max((ours - expected).abs());
            slot.1 = slot.1.max(expected.abs());
        }
        if i + 1 < fx.len() {
            for _ in 0..per_sample {
                reference.step_continuous(fine);
            }
        }
    }
    out
}

#[test]
fn coupling_error_of_the_fixed_scenarios_is_bounded() {
    // The co-simulation holds every coupling signal over a step (5e-7 s for fixed-rigid,
    // 1e-6 s for fixed-spring-damper); the reference integrates the three parts as one
    // ODE at a tenth of it.
    // The error concentrates in the contact transient: the force loop (k_NP = 1e7,
    // k_NV = 1e3) is a lightly damped 3.2 krad/s oscillator, the wall force changes by
    // K_env v h within a step, and sample and hold delays every signal by half a step.
    // Measured: fixed-rigid 0.027 N and 0.040 N.m, fixed-spring-damper 0.119 N and
    // 0.141 N.m (of peaks of about 11 N and 132 N.m); the bounds leave about 40 %.
    for (name, fx_bound, tau_bound) in BOUNDS {
        let [(fx_err, fx_scale), (tau_err, tau_scale)] = coupling_errors(name);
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

/// (scenario, bound on |Δ sensor.fx| in N, bound on |Δ tau1| in N.m) at the default step.
const BOUNDS: [(&str, f64, f64); 2] = [
    ("fixed-rigid", 0.04, 0.06),
    ("fixed-spring-damper", 0.17, 0.2),
];
