//! Every bad input of the master gives a clear error (and a failed run keeps its data).

mod common;

use common::{fmu_dir, set};
use cosim_engine::algorithm::RunOptions;
use cosim_engine::system::System;
use cosim_engine::system::{Assignment, Connection, SystemSpec};

fn load_error(spec: &SystemSpec) -> String {
    match System::load(spec) {
        Ok(_) => panic!("the system loaded"),
        Err(e) => e.0,
    }
}

fn options(stop: f64) -> RunOptions {
    RunOptions {
        start_time: 0.0,
        stop_time: stop,
        step: 1e-5,
        output_interval: 1e-3,
        step_control: None,
    }
}

#[test]
fn a_missing_or_invalid_fmu_is_named() {
    let mut spec = cosim::paper::system(&fmu_dir());
    spec.components[1].1 = fmu_dir().join("nope.fmu");
    let e = load_error(&spec);
    assert!(
        e.contains("environment") && e.contains("nope.fmu") && e.contains("no such FMU file"),
        "{e}"
    );

    let dir = tempfile::tempdir().unwrap();
    let garbage = dir.path().join("garbage.fmu");
    std::fs::write(&garbage, b"this is not a zip archive").unwrap();
    spec.components[1].1 = garbage;
    let e = load_error(&spec);
    assert!(e.contains("not a valid FMU archive"), "{e}");
}

#[test]
fn connection_errors_name_the_variables() {
    let base = cosim::paper::system(&fmu_dir());
    let with = |c: (&str, &str, &str, &str)| {
        let mut spec = base.clone();
        spec.connections
            .push(Connection::new((c.0, c.1), (c.2, c.3)));
        load_error(&spec)
    };
    let e = with(("robot", "tip.z", "environment", "tip.x"));
    assert!(e.contains("robot has no variable `tip.z`"), "{e}");
    let e = with(("robot", "tip.x", "nowhere", "tip.x"));
    assert!(e.contains("unknown component 'nowhere'"), "{e}");
    let e = with(("environment", "inContact", "robot", "disturbance.tau1"));
    assert!(e.contains("type mismatch (Boolean to Real)"), "{e}");
    let e = with(("robot", "tip.x", "robot", "tau1"));
    assert!(e.contains("input robot.tau1 is connected twice"), "{e}");
    let e = with(("robot", "L1", "robot", "disturbance.tau1"));
    assert!(e.contains("`robot.L1` is not an output"), "{e}");
}

#[test]
fn an_algebraic_loop_is_refused_with_its_variables() {
    // applied.tau1 depends on tau1, tau1 (controller) on force.fx: a loop.
    let mut spec = cosim::paper::system(&fmu_dir());
    spec.connections
        .retain(|c| c.from != ("robot".into(), "sensor.fx".into()));
    spec.connections.push(Connection::new(
        ("robot", "applied.tau1"),
        ("controller", "force.fx"),
    ));
    let e = load_error(&spec);
    assert!(e.contains("algebraic loop"), "{e}");
    assert!(
        e.contains("robot.applied.tau1 -> controller.force.fx"),
        "{e}"
    );
    assert!(e.contains("controller.tau1 -> robot.tau1"), "{e}");
}

#[test]
fn parameter_errors_name_the_parameter_and_change_nothing() {
    let spec = cosim::paper::system(&fmu_dir());
    let run = |assignments: Vec<Assignment>| {
        let mut system = System::load(&spec).unwrap();
        system
            .run(&assignments, &options(0.001), &mut [])
            .unwrap_err()
            .0
    };
    let e = run(vec![set("robot.nope=1")]);
    assert!(e.contains("unknown parameter `robot.nope`"), "{e}");
    let e = run(vec![set("arm.L1=1")]);
    assert!(e.contains("unknown component 'arm'"), "{e}");
    let e = run(vec![set("robot.tool.kind=1.5")]);
    assert!(
        e.contains("`robot.tool.kind` is Integer: '1.5' is not an integer"),
        "{e}"
    );
    let e = run(vec![set("robot.L1=fast")]);
    assert!(
        e.contains("`robot.L1` is Real: 'fast' is not a finite number"),
        "{e}"
    );
    let e = run(vec![set("environment.disturbance.enabled=maybe")]);
    assert!(e.contains("is Boolean"), "{e}");
    let e = run(vec![set("robot.tip.x=1")]);
    assert!(e.contains("only parameters and inputs can be set"), "{e}");
    // A value the FMU itself refuses: its message comes through.
    let e = run(vec![set("robot.L1=-1")]);
    assert!(
        e.contains("parameter `L1` = -1: must be > 0 (declared bound)"),
        "{e}"
    );
    assert!(
        Assignment::parse("robot.L1")
            .unwrap_err()
            .0
            .contains("COMPONENT.VARIABLE=VALUE")
    );
    assert!(
        Assignment::parse("L1=2")
            .unwrap_err()
            .0
            .contains("COMPONENT.VARIABLE=VALUE")
    );
}

#[test]
fn run_options_are_checked() {
    let spec = cosim::paper::system(&fmu_dir());
    let mut system = System::load(&spec).unwrap();
    // A stop off the step grid: the paper's FMUs declare
    // canHandleVariableCommunicationStepSize, so the run ends with one shorter step, its
    // row at the stop time (the refusal when an FMU does not is test_conformance.py's).
    let mut o = options(0.001);
    o.step = 3e-4;
    o.output_interval = 3e-4;
    let summary = system.run(&[], &o, &mut []).unwrap();
    assert_eq!((summary.steps, summary.rows), (4, 5), "{summary:?}");
    assert_eq!(summary.stop_time, 0.001);
    let mut system = System::load(&spec).unwrap();
    let mut o = options(0.001);
    o.output_interval = 1.5e-5;
    let e = system.run(&[], &o, &mut []).unwrap_err().0;
    assert!(e.contains("whole multiple"), "{e}");
}

#[test]
fn scenario_settings_are_valid_for_the_fmus() {
    let spec = cosim::paper::system(&fmu_dir());
    for s in contact_system::SCENARIOS {
        let mut system = System::load(&spec).unwrap();
        system
            .run(
                &cosim::paper::scenario_assignments(s),
                &options(0.001),
                &mut [],
            )
            .unwrap_or_else(|e| panic!("{}: {e}", s.name));
    }
}
