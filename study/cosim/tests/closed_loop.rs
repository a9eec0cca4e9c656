//! The physics through the FMUs: feedback linearization, static contact, and the coupling
//! error of the co-simulation against the same physics as one ODE with the contact
//! located (`cosim::reference`).

mod common;

use common::{fmu_dir, robot_and_controller, run, set};
use contact_system::{COMMUNICATION_STEP, scenario};

/// Eq. (17): e'' + kTV e' + kTP e = 0 with e(0) = e0, e'(0) = 0.
fn eq17(t: f64, e0: f64, k_tp: f64, k_tv: f64) -> f64 {
    let disc = (k_tv * k_tv / 4.0 - k_tp).sqrt();
    let (s1, s2) = (-k_tv / 2.0 + disc, -k_tv / 2.0 - disc);
    let a = e0 * s2 / (s2 - s1);
    let b = e0 - a;
    a * (s1 * t).exp() + b * (s2 * t).exp()
}

/// Largest |measured − analytic| tangential tip error over the run, at step `h`, with the
/// torque model connected or the torque held over each step.
fn eq17_deviation(h: f64, model: bool) -> (f64, f64) {
    // Rigid tool: the controller's model (arm + tool mass at the wrist) equals the plant.
    let mut spec = robot_and_controller();
    if !model {
        let held = cosim::paper::held_system(&fmu_dir());
        spec.connections.retain(|c| held.connections.contains(c));
    }
    let table = run(&spec, &[set("robot.tool.kind=0")], 0.5, h, 1e-3);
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
    // With the torque held over each step the deviation is the sample and hold's, of
    // first order in the step.
    let (dev, e0) = eq17_deviation(1e-5, false);
    let (dev_half, _) = eq17_deviation(0.5e-5, false);
    eprintln!(
        "e0 = {e0}, deviation {dev:e} at 1e-5 s, {dev_half:e} at 5e-6 s, ratio {}",
        dev / dev_half
    );
    // With the torque model it is far smaller at a hundred times the step.
    let (dev_model, _) = eq17_deviation(COMMUNICATION_STEP, true);
    eprintln!("deviation with the torque model at {COMMUNICATION_STEP} s: {dev_model:e}");
    assert!(
        dev_model < dev / 10.0,
        "torque model at 1 ms: deviation {dev_model} against {dev} held at 1e-5 s"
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
            &cosim::paper::system(&fmu_dir()),
            &assignments,
            3.0,
            COMMUNICATION_STEP,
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

/// The largest |co-simulation − reference| of sensor.fx and of tau1 over the run's 1 ms
/// samples (with the largest |reference| of each), at the default communication step
/// with the interface models, against the loop as one ODE with the contact located.
fn coupling_errors(name: &str) -> [(f64, f64); 2] {
    let s = scenario(name).unwrap();
    let assignments = cosim::paper::scenario_assignments(s);
    let cosim = run(
        &cosim::paper::system(&fmu_dir()),
        &assignments,
        s.stop_time,
        COMMUNICATION_STEP,
        1e-3,
    );
    let reference = cosim::reference::run(s, &[], None, &cosim::reference::SETTINGS).unwrap();
    let mut out = [(0.0f64, 0.0f64); 2];
    for (slot, column) in out.iter_mut().zip(["robot.sensor.fx", "controller.tau1"]) {
        let ours = cosim.column(column).unwrap();
        let theirs = reference.column(column).unwrap();
        for (a, b) in ours.iter().zip(theirs) {
            slot.0 = slot.0.max((a - b).abs());
            slot.1 = slot.1.max(b.abs());
        }
    }
    out
}

#[test]
fn coupling_error_of_the_fixed_scenarios_is_bounded() {
    // At 1 ms with the interface models, against the loop as one ODE with the contact
    // located. Held over 1 ms the same runs are off by about 100 N (docs/model.md §11); what
    // is left is the torque model's linearization over a step and the sample taken 1.35
    // µs after the onset, where the force rises at K_env v = 1e5 N/s.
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
/// Measured: fixed-rigid 0.017 N and 0.034 N.m, fixed-spring 0.21 N and 0.28 N.m (its tip
/// bounces six times), fixed-spring-damper 0.016 N and 0.037 N.m (of peaks of 11.5, 23.7
/// and 10.1 N and 132 N.m); the bounds leave about half again. Held at 1e-6 s, before the
/// models, the rigid and spring-damper runs were off by 0.027 and 0.119 N.
const BOUNDS: [(&str, f64, f64); 3] = [
    ("fixed-rigid", 0.025, 0.05),
    ("fixed-spring", 0.3, 0.4),
    ("fixed-spring-damper", 0.025, 0.055),
];
