//! The interface models of docs/model.md §11 through the packaged FMUs: at the default 1 ms
//! communication step the co-simulation gives the converged answer (the in-process loop
//! as one ODE with every contact event located, `cosim::reference`), and with the models
//! left unconnected the robot holds its inputs exactly as before them.

mod common;

use common::{fmu_dir, run, set};
use contact_report::convergence::{self, Comparison};
use contact_system::{COMMUNICATION_STEP, Family, SCENARIOS, Scenario, scenario};
use cosim_engine::csv::Table;
use cosim_engine::system::Assignment;

fn cosim_run(s: &Scenario, extra: &[Assignment], models: bool, step: f64, stop: f64) -> Table {
    let mut assignments = cosim::paper::scenario_assignments(s);
    assignments.extend(extra.iter().cloned());
    let spec = if models {
        cosim::paper::system(&fmu_dir())
    } else {
        cosim::paper::held_system(&fmu_dir())
    };
    run(&spec, &assignments, stop, step, 1e-3)
}

fn reference(s: &Scenario, extra: &[Assignment]) -> Table {
    cosim::reference::run(s, extra, None, &cosim::reference::SETTINGS).unwrap()
}

fn report(name: &str, comparisons: &[Comparison]) -> Vec<String> {
    let mut failing = Vec::new();
    for c in comparisons {
        if !c.agrees() {
            failing.push(format!(
                "{name} {} {}: {} vs reference {} (allowed ±{:.3e})",
                c.label,
                c.stat_name(),
                c.other,
                c.base,
                c.allowed
            ));
        }
    }
    let worst = comparisons
        .iter()
        .filter(|c| c.left_out.is_none())
        .max_by(|a, b| a.share_of_allowed().total_cmp(&b.share_of_allowed()));
    if let Some(w) = worst {
        eprintln!(
            "{name}: {} statistics, worst {} {} at {:.2} of the tolerance ({} vs {}); left out: {:?}",
            comparisons.len(),
            w.label,
            w.stat_name(),
            w.share_of_allowed(),
            w.other,
            w.base,
            comparisons
                .iter()
                .filter_map(|c| c.left_out.as_ref().map(|e| (
                    c.label.clone(),
                    c.stat_name(),
                    e.clone()
                )))
                .collect::<Vec<_>>()
        );
    }
    failing
}

#[test]
fn the_fixed_scenarios_at_1_ms_give_the_converged_answer() {
    let mut failing = Vec::new();
    for s in SCENARIOS.iter().filter(|s| s.family == Family::Fixed) {
        let ours = cosim_run(s, &[], true, COMMUNICATION_STEP, s.stop_time);
        let comparisons = convergence::compare(
            reference(s, &[]),
            ours,
            s.tool_kind(),
            convergence::EVENT_BETWEEN_MASTERS,
        )
        .unwrap();
        assert_eq!(comparisons.len(), 72);
        failing.extend(report(s.name, &comparisons));
    }
    assert!(failing.is_empty(), "{failing:#?}");
}

/// The actuators' torque lag is a state of the plant inside its error-controlled steps, so
/// at 1 ms the co-simulation still gives the converged answer of the loop with the lag.
#[test]
fn with_an_actuator_lag_the_fixed_scenarios_at_1_ms_give_the_converged_answer() {
    let lag = [Assignment::parse("robot.actuator.lag=2e-3").unwrap()];
    let mut failing = Vec::new();
    for s in SCENARIOS.iter().filter(|s| s.family == Family::Fixed) {
        let ours = cosim_run(s, &lag, true, COMMUNICATION_STEP, s.stop_time);
        let unlagged = cosim_run(s, &[], true, COMMUNICATION_STEP, s.stop_time);
        let column = "robot.applied.tau1";
        let (a, b) = (
            ours.column(column).unwrap(),
            unlagged.column(column).unwrap(),
        );
        let moved = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            moved > 1e-3,
            "{}: the lag changed applied.tau1 by only {moved}",
            s.name
        );
        let comparisons = convergence::compare(
            reference(s, &lag),
            ours,
            s.tool_kind(),
            convergence::EVENT_BETWEEN_MASTERS,
        )
        .unwrap();
        failing.extend(report(&format!("{} with the lag", s.name), &comparisons));
    }
    assert!(failing.is_empty(), "{failing:#?}");
}

#[test]
fn the_variable_scenarios_at_1_ms_give_the_converged_means_and_spreads() {
    let mut failing = Vec::new();
    for s in SCENARIOS.iter().filter(|s| s.family == Family::Variable) {
        let ours = cosim_run(s, &[], true, COMMUNICATION_STEP, s.stop_time);
        let moments = convergence::moments(reference(s, &[]), ours, s.tool_kind()).unwrap();
        let worst = moments
            .iter()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .expect("statistics");
        eprintln!(
            "{}: worst {} {} differs by {:.3} % ({} vs {})",
            s.name,
            worst.0.label,
            worst.0.stat_name(),
            100.0 * worst.1,
            worst.0.other,
            worst.0.base
        );
        for (c, relative) in &moments {
            // 2 % of the value, or 0.1 % of the range for a statistic near zero.
            if *relative > 0.02 && c.difference().abs() > c.allowed {
                failing.push(format!(
                    "{} {} {}: {} vs reference {} ({:.2} %)",
                    s.name,
                    c.label,
                    c.stat_name(),
                    c.other,
                    c.base,
                    100.0 * relative
                ));
            }
        }
    }
    assert!(failing.is_empty(), "{failing:#?}");
}

/// The largest |Δ fx| between two runs, sample by sample.
fn max_fx_difference(a: &Table, b: &Table) -> f64 {
    let (x, y) = (
        a.column("robot.sensor.fx").unwrap(),
        b.column("robot.sensor.fx").unwrap(),
    );
    x.iter()
        .zip(y)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
}

#[test]
fn hunt_crossley_with_the_models_is_ten_times_closer_than_held_inputs() {
    let s = scenario("fixed-rigid").unwrap();
    let hc = [set("environment.wall.model=3")];
    let truth = reference(s, &hc);
    let models = cosim_run(s, &hc, true, COMMUNICATION_STEP, s.stop_time);
    let held = cosim_run(s, &hc, false, COMMUNICATION_STEP, s.stop_time);
    let (with, without) = (
        max_fx_difference(&models, &truth),
        max_fx_difference(&held, &truth),
    );
    eprintln!(
        "Hunt-Crossley at 1 ms: max |Δ fx| {with:.4e} N with the models, {without:.4e} N held"
    );
    assert!(
        10.0 * with <= without,
        "max |Δ fx| {with} N with the models, {without} N with held inputs"
    );
}

/// Where the held-input runs of the FMUs as they were before the interface models are
/// kept (`cosim run --scenario NAME --step 1e-5 --stop 2 --output-interval 0.01` of
/// commit 65ff600): the robot's fixed RK4 substeps, which it still takes with every input
/// held.
fn held_reference(name: &str) -> std::path::PathBuf {
    fmu_packer::workspace_root()
        .join("tests/reference/held-inputs")
        .join(format!("{name}.csv"))
}

#[test]
fn with_the_models_unconnected_the_robot_holds_its_inputs_bit_for_bit() {
    // Every scenario through the first impact, every output these FMUs had before: the
    // same bits.
    for s in SCENARIOS {
        let before = cosim_engine::csv::read(&held_reference(s.name)).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("held.csv");
        let mut system =
            cosim_engine::system::System::load(&cosim::paper::held_system(&fmu_dir())).unwrap();
        system
            .run(
                &cosim::paper::scenario_assignments(s),
                &cosim_engine::algorithm::RunOptions {
                    start_time: 0.0,
                    stop_time: 2.0,
                    step: 1e-5,
                    output_interval: 1e-2,
                    step_control: None,
                },
                &mut [&mut cosim_engine::observer::CsvFile::new(&csv)],
            )
            .unwrap();
        let now = cosim_engine::csv::read(&csv).unwrap();
        assert_eq!(now.time, before.time);
        for (j, name) in before.headers.iter().enumerate() {
            let column = now
                .column(name)
                .unwrap_or_else(|| panic!("{}: no column {name} any more", s.name));
            for (i, (&a, &b)) in before.columns[j].iter().zip(column).enumerate() {
                assert!(
                    a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0),
                    "{} {name} at t = {}: {b} now, {a} before",
                    s.name,
                    now.time[i]
                );
            }
        }
    }
}

/// The reference is converged: a hundred times looser, and with the robot's dwell after a
/// switch, it agrees with itself on every statistic to within a tenth of what docs/model.md §8
/// allows between two runs, for a fixed and a variable scenario.
#[test]
fn the_reference_is_converged() {
    let looser = contact_physics::dopri5::Settings {
        tolerance: 100.0 * cosim::reference::SETTINGS.tolerance,
        min_dwell: 1e-7,
        max_steps: contact_physics::dopri5::MAX_STEPS,
        ..cosim::reference::SETTINGS
    };
    for name in ["fixed-spring-damper", "variable-spring"] {
        let s = scenario(name).unwrap();
        let tight = reference(s, &[]);
        let loose = cosim::reference::run(s, &[], None, &looser).unwrap();
        let comparisons = convergence::compare(
            tight,
            loose,
            s.tool_kind(),
            convergence::EVENT_UNDER_HALVING,
        )
        .unwrap();
        let worst = comparisons
            .iter()
            .max_by(|a, b| a.share_of_allowed().total_cmp(&b.share_of_allowed()))
            .unwrap();
        eprintln!(
            "{name}: worst {} {} at {:.2e} of the allowed difference",
            worst.label,
            worst.stat_name(),
            worst.share_of_allowed()
        );
        assert!(
            comparisons.iter().all(|c| c.share_of_allowed() <= 0.1),
            "{name}: {worst:?}"
        );
    }
}
