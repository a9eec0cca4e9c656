//! The benchmarks of the robot-contact co-simulation (BENCHMARKS.md):
//!
//! ```text
//! cargo run --release -p benchmarks -- [--quick] [--only SECTION]... [--json FILE] [--list]
//! cargo run --release -p benchmarks -- --probe cosim|monolithic STEPS [--scenario NAME] [--csv]
//! ```
//!
//! Sections: `fmi-calls` (one FMI call through the C ABI on a loaded FMU), `robot-step`,
//! `controller`, `master-step` (a whole three-FMU master step against the same loop
//! in-process), `scenarios` (the nine paper scenarios end to end, and co-simulation /
//! monolithic per scenario), `fmpy` (FMPy's simulate_ssp against our master) and
//! `paper-command` (the README's main command; not with --quick).
//!
//! Every FMU is the packaged one in dist/, loaded through fmi-rs (so every call crosses
//! the real C boundary of the shared library). The table is printed and written as JSON
//! to target/benchmarks.json.

mod harness;
mod interface_models;

use contact_physics::system::Monolithic;
use contact_system::{SCENARIOS, Scenario, scenario};
use cosim_engine::algorithm::{RunOptions, RunSummary};
use cosim_engine::fmu::Fmu;
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use cosim_engine::system::{Assignment, apply};
use fmi_rs::fmi2::types::fmi2Status;
use harness::{Budget, Row, Stats, per_op, timed};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Duration;

type Res<T> = Result<T, String>;

/// The sections, in the order they run.
const SECTIONS: &[(&str, &str)] = &[
    (
        "fmi-calls",
        "fmi2GetReal/fmi2SetReal of 1 and 8 values and the environment's fmi2DoStep through fmi-rs",
    ),
    (
        "robot-step",
        "one robot fmi2DoStep at h = 1e-5 s and 1e-4 s for each tool kind",
    ),
    (
        "controller",
        "one controller evaluation: set its 6 inputs, get tau1 and tau2",
    ),
    (
        "master-step",
        "a whole three-FMU master step (System::run, no CSV) and the monolithic loop at the same step",
    ),
    (
        "scenarios",
        "the paper scenarios end to end (CSV), and co-simulation / monolithic per scenario (no CSV)",
    ),
    (
        "fmpy",
        "FMPy's simulate_ssp on dist/robot-contact.ssp against our master, fixed-rigid at its communication step",
    ),
    (
        "libcosim",
        "libcosim (the Open Simulation Platform's master, libcosimpy) on dist/robot-contact.ssp against our master, fixed-rigid at its communication step, as installed and on one core (taskset -c 0)",
    ),
    (
        "interface-models",
        "fixed-spring-damper against the converged answer: inputs held at 1e-6 s and 1e-3 s, the interface models at 1e-3 s in cosim, FMPy and libcosim, held inputs under libcosim's ECCO and under cosim --step-control",
    ),
    (
        "paper-command",
        "the README's main command `cosim paper` (full and --no-halving), build excluded; not with --quick",
    ),
];

struct Config {
    quick: bool,
    /// Repetitions of the micro benchmarks.
    reps: usize,
    /// Target duration of one repetition of a micro benchmark.
    target: Duration,
    dist: PathBuf,
    root: PathBuf,
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

fn scenario_named(name: &str) -> Res<&'static Scenario> {
    scenario(name).ok_or_else(|| format!("no scenario '{name}'"))
}

/// The communication step at which a master that holds every input over a step (the
/// interface models unconnected) resolves `sc`: 1e-6 s for the fixed family's stiff impact,
/// 1e-5 s for the others. The per-step benchmarks measure the FMI path there, where one
/// robot step is one RK4 substep, against the monolithic loop doing the same.
fn held_step(sc: &Scenario) -> f64 {
    if sc.family == contact_system::Family::Fixed {
        1e-6
    } else {
        1e-5
    }
}

fn check(fmu: &Fmu, function: &str, status: fmi2Status) -> Res<()> {
    if status == fmi2Status::Ok {
        Ok(())
    } else {
        Err(format!(
            "{}: {function} returned {status:?}; the FMU said: {}",
            fmu.name,
            fmu.messages().join(" | ")
        ))
    }
}

/// `model`.fmu from dist/, instantiated, given `scenario`'s settings for it, initialized,
/// ready for fmi2DoStep from t = 0 (no stop time, so it can step as long as a benchmark
/// needs).
fn ready(cfg: &Config, model: &str, scenario: &Scenario) -> Res<Fmu> {
    let fmu = Fmu::load(model, &cfg.dist.join(format!("{model}.fmu"))).map_err(|e| e.0)?;
    check(
        &fmu,
        "fmi2SetupExperiment",
        fmu.instance.setupExperiment(None, 0.0, None),
    )?;
    let mine: Vec<Assignment> = cosim::paper::scenario_assignments(scenario)
        .into_iter()
        .filter(|a| a.component == model)
        .collect();
    apply(std::slice::from_ref(&fmu), &mine).map_err(|e| e.0)?;
    check(
        &fmu,
        "fmi2EnterInitializationMode",
        fmu.instance.enterInitializationMode(),
    )?;
    check(
        &fmu,
        "fmi2ExitInitializationMode",
        fmu.instance.exitInitializationMode(),
    )?;
    Ok(fmu)
}

fn refs(fmu: &Fmu, names: &[&str]) -> Res<Vec<u32>> {
    names
        .iter()
        .map(|n| fmu.variable(n).map(|v| v.value_reference).map_err(|e| e.0))
        .collect()
}

fn row(
    section: &'static str,
    name: impl Into<String>,
    unit: &'static str,
    stats: Stats,
    budget: Option<Budget>,
    note: impl Into<String>,
) -> Row {
    let row = Row {
        section,
        name: name.into(),
        unit,
        stats,
        budget,
        note: note.into(),
    };
    eprintln!(
        "  {:<64} {:>10} {:<8} (min {})",
        row.name,
        harness::num(row.stats.median),
        row.unit,
        harness::num(row.stats.min)
    );
    row
}

/// Asserts inside a timed loop without branching per call: `bad` collects failures.
fn all_ok(bad: bool, what: &str) {
    assert!(
        !bad,
        "{what}: a call in the timed loop did not return fmi2OK"
    );
}

fn fmi_calls(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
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

fn robot_step(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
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

fn controller(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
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

/// A run from 0 to `stop` at step `h`, rows at the paper's output interval.
fn run_options(stop: f64, h: f64) -> RunOptions {
    RunOptions {
        start_time: 0.0,
        stop_time: stop,
        step: h,
        output_interval: cosim::paper::DEFAULT_OUTPUT_INTERVAL,
        step_control: None,
    }
}

/// Runs `system` with `options`, writing the CSV `csv` if one is given (else no observer:
/// the run records nothing).
fn run_into(
    system: &mut System,
    assignments: &[cosim_engine::system::Assignment],
    options: &RunOptions,
    csv: Option<PathBuf>,
) -> Result<RunSummary, cosim_engine::MasterError> {
    match csv {
        Some(path) => system.run(assignments, options, &mut [&mut CsvFile::new(&path)]),
        None => system.run(assignments, options, &mut []),
    }
}

/// One co-simulation run: load excluded, seconds of `System::run` and its summary.
/// One run of the master without CSV: with the interface models connected if `models`,
/// else with every input held (the §6 connections only).
fn cosim_run(
    cfg: &Config,
    sc: &Scenario,
    stop: f64,
    h: f64,
    models: bool,
) -> Res<(f64, RunSummary)> {
    let spec = if models {
        cosim::paper::system(&cfg.dist)
    } else {
        cosim::paper::held_system(&cfg.dist)
    };
    let mut system = System::load(&spec).map_err(|e| e.0)?;
    let assignments = cosim::paper::scenario_assignments(sc);
    let (wall, summary) = timed(|| system.run(&assignments, &run_options(stop, h), &mut []));
    Ok((wall, summary.map_err(|e| e.0)?))
}

/// `cosim_run` with the system loaded as every command loads it: from the SSP, with the
/// scenario's parameter set (held inputs: the interface models' connections left out).
fn cosim_run_ssp(cfg: &Config, sc: &Scenario, stop: f64, h: f64) -> Res<(f64, RunSummary)> {
    use cosim_engine::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
    let LoadedSsp {
        mut system,
        assignments,
        ..
    } = load(
        &cfg.dist.join(fmu_packer::ssp::SSP_FILE),
        &SspOptions {
            parameter_set: ParameterSetChoice::Named(sc.name.to_owned()),
            fmus: Vec::new(),
            leave_out: cosim::paper::interface_model_inputs(),
            loops: cosim_engine::loops::Loops::Refuse,
            ..SspOptions::default()
        },
    )
    .map_err(|e| e.0)?;
    let (wall, summary) = timed(|| system.run(&assignments, &run_options(stop, h), &mut []));
    Ok((wall, summary.map_err(|e| e.0)?))
}

/// One monolithic run over the same steps: seconds of the stepping loop, with the
/// interface models (`Monolithic::step_with_models`) if `models`, else sample and hold.
fn monolithic_run(sc: &Scenario, steps: u64, h: f64, models: bool) -> Res<f64> {
    let mut system: Monolithic =
        cosim::monolithic::system(&cosim::paper::scenario_assignments(sc)).map_err(|e| e.0)?;
    let (wall, result) = timed(|| -> Res<()> {
        for _ in 0..steps {
            if models {
                black_box(
                    system
                        .step_with_models(black_box(h))
                        .map_err(|e| e.to_string())?,
                );
            } else {
                black_box(system.step_sample_and_hold(black_box(h)));
            }
        }
        Ok(())
    });
    result?;
    // The same closing settle a master makes at the stop time.
    black_box(system.signals());
    Ok(wall)
}

/// Co-simulation (no CSV) and monolithic seconds per step over `stop`, `reps` runs of
/// each, alternating, and their ratio: the median of the paired ratios (run i of one
/// against run i of the other, so that a slow phase of the machine hits both alike) and,
/// as "min", the ratio of the two minimums (each side at its least disturbed).
fn cosim_and_monolithic(
    cfg: &Config,
    sc: &Scenario,
    stop: f64,
    h: f64,
    reps: usize,
    models: bool,
) -> Res<(Stats, Stats, Stats)> {
    let steps = (stop / h).round() as u64;
    let (mut co, mut mono) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        let (wall, summary) = cosim_run(cfg, sc, stop, h, models)?;
        assert_eq!(summary.steps, steps);
        co.push(wall / steps as f64);
        mono.push(monolithic_run(sc, steps, h, models)? / steps as f64);
    }
    let paired = co.iter().zip(&mono).map(|(c, m)| c / m).collect();
    let (co, mono) = (Stats::of(co, steps), Stats::of(mono, steps));
    let ratio = Stats {
        min: co.min / mono.min,
        ..Stats::of(paired, steps)
    };
    Ok((co, mono, ratio))
}

fn master_step(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "master-step";
    let steps: u64 = if cfg.quick { 50_000 } else { 200_000 };
    for name in ["fixed-rigid", "variable-rigid"] {
        let sc = scenario_named(name)?;
        let h = held_step(sc);
        // One unmeasured run of each as warm-up.
        cosim_run(cfg, sc, steps as f64 * h, h, false)?;
        monolithic_run(sc, steps, h, false)?;
        let (co, mono, ratio) =
            cosim_and_monolithic(cfg, sc, steps as f64 * h, h, cfg.reps, false)?;
        rows.push(row(
            S,
            format!("master step, three FMUs (System::run, no CSV), {name}, inputs held, h = {h:e} s"),
            "ns/step",
            co.scaled(1e9),
            Budget::at_most(1000.0),
            format!("wall of System::run over {steps} steps from t = 0 (load excluded) / steps: settle (the 14 connections as fmi2GetReal/fmi2SetReal pairs) + 3 fmi2DoStep"),
        ));
        rows.push(row(
            S,
            format!("monolithic step (step_sample_and_hold), {name}, h = {h:e} s"),
            "ns/step",
            mono.scaled(1e9),
            None,
            "cosim::monolithic::system + Monolithic::step_sample_and_hold, same steps, no FMI",
        ));
        rows.push(row(
            S,
            format!("co-simulation / monolithic, {name}, h = {h:e} s"),
            "ratio",
            ratio,
            Budget::at_most(1.3),
            "median: median of the 7 paired ratios (alternating runs); min: ratio of the two minimums",
        ));
        // The same step with the system loaded from the SSP (how `run`, `paper` and
        // `check` load it) against the system built from the registry tables.
        cosim_run_ssp(cfg, sc, steps as f64 * h, h)?;
        let (mut from_ssp, mut registry) = (Vec::new(), Vec::new());
        for _ in 0..cfg.reps {
            let (wall, summary) = cosim_run_ssp(cfg, sc, steps as f64 * h, h)?;
            assert_eq!(summary.steps, steps);
            from_ssp.push(wall / steps as f64);
            registry.push(cosim_run(cfg, sc, steps as f64 * h, h, false)?.0 / steps as f64);
        }
        let paired = from_ssp.iter().zip(&registry).map(|(a, b)| a / b).collect();
        let (from_ssp, registry) = (Stats::of(from_ssp, steps), Stats::of(registry, steps));
        rows.push(row(
            S,
            format!("master step, system loaded from robot-contact.ssp, {name}, inputs held, h = {h:e} s"),
            "ns/step",
            from_ssp.scaled(1e9),
            Budget::at_most(1000.0),
            "cosim_engine::ssp::load with the scenario's parameter set, the interface models' connections left out; then System::run as above",
        ));
        rows.push(row(
            S,
            format!("SSP-loaded / registry-built master step, {name}"),
            "ratio",
            Stats {
                min: from_ssp.min / registry.min,
                ..Stats::of(paired, steps)
            },
            Budget::at_most(1.1),
            "median of the paired ratios (alternating runs); min: ratio of the two minimums",
        ));
    }
    Ok(())
}

fn scenarios(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "scenarios";
    let list: Vec<(&Scenario, f64)> = if cfg.quick {
        vec![
            (scenario_named("fixed-rigid")?, 0.1),
            (scenario_named("variable-rigid")?, 1.0),
        ]
    } else {
        SCENARIOS.iter().map(|s| (s, s.stop_time)).collect()
    };
    let reps = 3;
    let out = tempfile::tempdir().map_err(|e| e.to_string())?;
    for (sc, stop) in list {
        let h = contact_system::COMMUNICATION_STEP;
        let csv = out.path().join(format!("{}.csv", sc.name));
        let (wall, summary) = timed(|| -> Res<RunSummary> {
            let mut system = System::load(&cosim::paper::system(&cfg.dist)).map_err(|e| e.0)?;
            run_into(
                &mut system,
                &cosim::paper::scenario_assignments(sc),
                &run_options(stop, h),
                Some(csv.clone()),
            )
            .map_err(|e| e.0)
        });
        let summary = summary?;
        let bytes = std::fs::metadata(&csv).map(|m| m.len()).unwrap_or(0);
        rows.push(row(
            S,
            format!(
                "{} end to end (load + run, CSV), stop {stop} s, h = {h:e} s",
                sc.name
            ),
            "x realtime",
            Stats::of(vec![stop / wall], 1),
            None,
            format!(
                "{:.2} s wall for {} steps, {} rows ({:.1} MB CSV every {} s)",
                wall,
                summary.steps,
                summary.rows,
                bytes as f64 / 1e6,
                cosim::paper::DEFAULT_OUTPUT_INTERVAL
            ),
        ));
        let (co, mono, ratio) = cosim_and_monolithic(cfg, sc, stop, h, reps, true)?;
        rows.push(row(
            S,
            format!("{} co-simulation step (no CSV)", sc.name),
            "ns/step",
            co.scaled(1e9),
            // The 1 µs budget of a master step is the master-step section's (held inputs at
            // 1e-6 s); a 1 ms step with the models is the physics of a thousand of those.
            None,
            "the interface models connected; no per-step budget at 1 ms (the master-step section has it)",
        ));
        rows.push(row(
            S,
            format!("{} monolithic step (step_with_models)", sc.name),
            "ns/step",
            mono.scaled(1e9),
            None,
            "",
        ));
        rows.push(row(
            S,
            format!("{} co-simulation / monolithic (no CSV on either side)", sc.name),
            "ratio",
            ratio,
            Budget::at_most(1.3),
            format!("same scenario, step h = {h:e} s and {} steps from t = 0; {reps} alternating runs of each; median of the paired ratios, min: ratio of the minimums", summary.steps),
        ));
    }
    Ok(())
}

/// Another master that runs `dist/robot-contact.ssp`, timed by a Python script printing
/// "stop steps wall" per stop time (benchmarks/fmpy_ssp.py, benchmarks/libcosim_ssp.py).
struct Peer {
    section: &'static str,
    /// How the rows name it, in full and in the ratios.
    label: &'static str,
    short: &'static str,
    script: &'static str,
    /// What its whole call does, for the notes ("{}" stands for the steps).
    whole_call: &'static str,
    /// The budget on "peer / our master" (FMPy's, from the benchmark issue), if any.
    budget: Option<Budget>,
    /// Run it under `taskset -c 0`: all its threads on one core.
    one_core: bool,
}

fn fmpy(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    peer(
        cfg,
        rows,
        &Peer {
            section: "fmpy",
            label: "FMPy simulate_ssp",
            short: "FMPy",
            script: "benchmarks/fmpy_ssp.py",
            whole_call: "simulate_ssp (read_ssd, unzip, instantiate, {} steps, result array)",
            budget: Budget::at_least(20.0),
            one_core: false,
        },
    )
}

fn libcosim(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    // As a user runs it, and with its worker thread on the caller's core: on this VM
    // handing each step's three FMU steps to a worker on the other core and waiting for
    // them costs more than the steps.
    for (label, short, one_core) in [
        ("libcosim", "libcosim", false),
        (
            "libcosim on one core (taskset -c 0)",
            "libcosim on one core",
            true,
        ),
    ] {
        peer(
            cfg,
            rows,
            &Peer {
                section: "libcosim",
                label,
                short,
                script: "benchmarks/libcosim_ssp.py",
                whole_call: "from_ssp_file (unzip, load), the parameter set, {} steps",
                budget: None,
                one_core,
            },
        )?;
    }
    Ok(())
}

fn peer(cfg: &Config, rows: &mut Vec<Row>, p: &Peer) -> Res<()> {
    let python = cfg.root.join(".venv/bin/python");
    let script = cfg.root.join(p.script);
    let ssp = cfg.dist.join("robot-contact.ssp");
    if !python.is_file() {
        eprintln!(
            "  skipped: no {} (see tests/python/requirements.txt)",
            python.display()
        );
        return Ok(());
    }
    let name = "fixed-rigid";
    let sc = scenario_named(name)?;
    let h = held_step(sc);
    let (short, long) = if cfg.quick {
        (0.002, 0.01)
    } else {
        (0.005, 0.05)
    };
    let mut command = if p.one_core {
        let mut c = Command::new("taskset");
        c.args(["-c", "0"]).arg(&python);
        c
    } else {
        Command::new(&python)
    };
    let output = command
        .arg(&script)
        .arg(&ssp)
        .arg(name)
        .arg(h.to_string())
        .arg(short.to_string())
        .arg(long.to_string())
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !output.status.success() {
        return Err(format!(
            "{} failed ({}): {}",
            p.script,
            output.status,
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    // Lines "stop steps wall".
    let text = String::from_utf8_lossy(&output.stdout);
    let runs: Vec<(f64, f64, f64)> = text
        .lines()
        .filter_map(|l| {
            let f: Vec<f64> = l
                .split_whitespace()
                .filter_map(|x| x.parse().ok())
                .collect();
            (f.len() == 3).then(|| (f[0], f[1], f[2]))
        })
        .collect();
    let find = |stop: f64| {
        runs.iter()
            .find(|r| (r.0 - stop).abs() < 1e-12)
            .copied()
            .ok_or_else(|| format!("{} printed no run for stop {stop}: {text}", p.script))
    };
    let (fs, fl) = (find(short)?, find(long)?);
    let peer_step = (fl.2 - fs.2) / (fl.1 - fs.1);

    // Our master, same scenario, step and stop times, no CSV (neither peer writes a file:
    // FMPy keeps every step's row in memory, libcosim runs without an observer). Whole
    // call = load + run.
    let ours = |stop: f64| -> Res<(f64, f64, u64)> {
        let (mut whole, mut run) = (Vec::new(), Vec::new());
        let mut steps = 0;
        for _ in 0..3 {
            let (w, r) = timed(|| cosim_run(cfg, sc, stop, h, true));
            let (run_wall, summary) = r?;
            whole.push(w);
            run.push(run_wall);
            steps = summary.steps;
        }
        // The least disturbed of 3 runs: a difference of two walls amplifies noise.
        Ok((Stats::of(whole, 1).min, Stats::of(run, 1).min, steps))
    };
    let (os, ol) = (ours(short)?, ours(long)?);
    let our_step = (ol.1 - os.1) / (ol.2 - os.2) as f64;
    let what = format!(
        "per step = (wall({long} s) - wall({short} s)) / (steps({long} s) - steps({short} s)): setup cancels"
    );
    let (label, short) = (p.label, p.short);
    rows.push(row(
        p.section,
        format!("{label}, {name}, h = {h:e} s, per step"),
        "ns/step",
        Stats::of(vec![peer_step * 1e9], (fl.1 - fs.1) as u64),
        None,
        format!(
            "{what}; {label}: {} and {} steps in {:.2} s and {:.2} s (1 run each)",
            fs.1, fl.1, fs.2, fl.2
        ),
    ));
    rows.push(row(
        p.section,
        format!("our master (System::run, no CSV), {name}, h = {h:e} s, per step"),
        "ns/step",
        Stats::of(vec![our_step * 1e9], ol.2 - os.2),
        None,
        format!("{what}; System::run walls, min of 3 runs each"),
    ));
    rows.push(row(
        p.section,
        format!("{short} / our master, per step, {name}, h = {h:e} s"),
        "ratio",
        Stats::of(vec![peer_step / our_step], 1),
        p.budget.clone(),
        "",
    ));
    rows.push(row(
        p.section,
        format!("{short} / our master, whole call, {name}, stop {long} s"),
        "ratio",
        Stats::of(vec![fl.2 / ol.0], 1),
        p.budget.clone(),
        format!(
            "{} {:.2} s vs System::load + System::run {:.3} s",
            p.whole_call.replace("{}", &fl.1.to_string()),
            fl.2,
            ol.0
        ),
    ));
    Ok(())
}

fn paper_command(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    const S: &str = "paper-command";
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    eprintln!("  building target/release/cosim (not timed)");
    let status = Command::new(cargo)
        .args(["build", "--release", "-q", "-p", "cosim"])
        .current_dir(&cfg.root)
        .status()
        .map_err(|e| e.to_string())?;
    if !status.success() {
        return Err(format!("cargo build -p cosim failed ({status})"));
    }
    let cosim = target_dir(&cfg.root).join("release/cosim");
    for halving in [true, false] {
        let results = tempfile::tempdir().map_err(|e| e.to_string())?;
        let mut command = Command::new(&cosim);
        command
            .args(["paper", "--quiet", "--results"])
            .arg(results.path())
            .arg("--fmu-dir")
            .arg(&cfg.dist);
        if !halving {
            command.arg("--no-halving");
        }
        let cpu_before = children_cpu_seconds();
        let (wall, output) = timed(|| command.output());
        let cpu = children_cpu_seconds() - cpu_before;
        let output = output.map_err(|e| format!("{}: {e}", cosim.display()))?;
        if !output.status.success() {
            return Err(format!(
                "cosim paper failed ({}): {}",
                output.status,
                String::from_utf8_lossy(&output.stderr)
            ));
        }
        let stderr = String::from_utf8_lossy(&output.stderr);
        let runs = stderr
            .lines()
            .find(|l| l.starts_with("all runs:"))
            .unwrap_or("")
            .to_owned();
        // "all runs: 1.85 s wall": the runs alone, without the report.
        let runs_wall: f64 = runs
            .trim_start_matches("all runs:")
            .split_whitespace()
            .next()
            .and_then(|x| x.parse().ok())
            .ok_or_else(|| format!("cosim paper printed no 'all runs: X s wall': {stderr}"))?;
        let flag = if halving { "" } else { " --no-halving" };
        rows.push(row(
            S,
            format!("cosim paper --quiet{flag}: the runs (report excluded)"),
            "s",
            Stats::of(vec![runs_wall], 1),
            if halving { Budget::at_most(3.0) } else { None },
            format!(
                "{} runs at 1 ms on {} threads, as cosim reports them",
                if halving { 17 } else { 11 },
                cosim::paper::default_threads()
            ),
        ));
        rows.push(row(
            S,
            format!(
                "cosim paper --quiet{} (README main command, build excluded)",
                if halving { "" } else { " --no-halving" }
            ),
            "s",
            Stats::of(vec![wall], 1),
            None,
            format!(
                "{} runs on {} threads, CSVs + report (the references included) + figures to a temp dir; load average {} after",
                if halving { 17 } else { 11 },
                cosim::paper::default_threads(),
                load_average()
            ),
        ));
        let threads = cosim::paper::default_threads() as f64;
        rows.push(row(
            S,
            format!(
                "cosim paper --quiet{}: CPU time (user + sys)",
                if halving { "" } else { " --no-halving" }
            ),
            "s",
            Stats::of(vec![cpu], 1),
            None,
            format!(
                "getrusage(RUSAGE_CHILDREN); CPU / {threads} threads = {:.1} s is the wall time on otherwise idle cores (the neighbours' load does not inflate CPU time)",
                cpu / threads
            ),
        ));
    }
    Ok(())
}

/// What `--probe` runs.
#[derive(Clone, Copy, PartialEq)]
enum Probe {
    Cosim,
    Monolithic,
}

/// `--probe cosim|monolithic STEPS [--scenario NAME] [--csv]`: one run of the master
/// (System::load + System::run, CSV optional) or of the monolithic loop, from t = 0 at the
/// scenario's family step, and nothing else: the process to give to valgrind (counting
/// every heap allocation, FMU libraries included) or to perf/callgrind (BENCHMARKS.md).
fn probe(cfg: &Config, what: Probe, steps: u64, name: &str, csv: bool) -> Res<()> {
    let sc = scenario_named(name)?;
    let h = held_step(sc);
    match what {
        Probe::Cosim => {
            let out = tempfile::tempdir().map_err(|e| e.to_string())?;
            let mut system =
                System::load(&cosim::paper::held_system(&cfg.dist)).map_err(|e| e.0)?;
            let summary = run_into(
                &mut system,
                &cosim::paper::scenario_assignments(sc),
                &run_options(steps as f64 * h, h),
                csv.then(|| out.path().join("probe.csv")),
            )
            .map_err(|e| e.0)?;
            println!(
                "cosim {name}: {} steps, {} rows in {:.3} s ({:.0} ns/step)",
                summary.steps,
                summary.rows,
                summary.wall.as_secs_f64(),
                summary.wall.as_secs_f64() * 1e9 / steps as f64
            );
        }
        Probe::Monolithic => {
            let wall = monolithic_run(sc, steps, h, false)?;
            println!(
                "monolithic {name}: {steps} steps in {wall:.3} s ({:.0} ns/step)",
                wall * 1e9 / steps as f64
            );
        }
    }
    Ok(())
}

/// User + system CPU seconds of the waited-for children of this process so far.
fn children_cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the rusage struct it is given.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

fn read_first(path: &str, key: &str) -> String {
    std::fs::read_to_string(path)
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with(key))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_owned())
        })
        .unwrap_or_else(|| "unknown".to_owned())
}

fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|t| t.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_default()
}

fn command_line(program: &str, args: &[&str], dir: &Path) -> String {
    Command::new(program)
        .args(args)
        .current_dir(dir)
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_owned())
        .unwrap_or_else(|| "unknown".to_owned())
}

const USAGE: &str = "usage: benchmarks [--quick] [--only SECTION]... [--json FILE] [--list]
       benchmarks --probe cosim|monolithic STEPS [--scenario NAME] [--csv]";

fn main() -> ExitCode {
    let mut quick = false;
    let mut only: Vec<String> = Vec::new();
    let mut json: Option<PathBuf> = None;
    let mut probe_run: Option<(Probe, u64)> = None;
    let mut probe_scenario = "fixed-rigid".to_owned();
    let mut probe_csv = false;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--only" => match args.next() {
                Some(s) => only.push(s),
                None => {
                    eprintln!("--only needs a section name\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--json" => json = args.next().map(PathBuf::from),
            "--probe" => {
                let what = match args.next().as_deref() {
                    Some("cosim") => Probe::Cosim,
                    Some("monolithic") => Probe::Monolithic,
                    _ => {
                        eprintln!("--probe needs cosim or monolithic\n{USAGE}");
                        return ExitCode::from(2);
                    }
                };
                match args.next().and_then(|s| s.parse().ok()) {
                    Some(steps) => probe_run = Some((what, steps)),
                    None => {
                        eprintln!(
                            "--probe {}: needs a number of steps\n{USAGE}",
                            if what == Probe::Cosim {
                                "cosim"
                            } else {
                                "monolithic"
                            }
                        );
                        return ExitCode::from(2);
                    }
                }
            }
            "--scenario" => match args.next() {
                Some(s) => probe_scenario = s,
                None => {
                    eprintln!("--scenario needs a name\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "--csv" => probe_csv = true,
            "--list" => {
                for (name, what) in SECTIONS {
                    println!("{name:<14} {what}");
                }
                return ExitCode::SUCCESS;
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("unknown option '{other}'\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    for o in &only {
        if !SECTIONS.iter().any(|(name, _)| name.contains(o.as_str())) {
            eprintln!("--only {o}: no such section (see --list)");
            return ExitCode::from(2);
        }
    }
    let root = fmu_packer::workspace_root();
    let cfg = Config {
        quick,
        reps: 7,
        target: Duration::from_millis(if quick { 10 } else { 40 }),
        dist: root.join("dist"),
        root: root.clone(),
    };
    if let Err(e) = cosim::paper::ensure_fmus(&cfg.dist) {
        eprintln!("benchmarks: {e}");
        return ExitCode::FAILURE;
    }
    if let Some((what, steps)) = probe_run {
        return match probe(&cfg, what, steps, &probe_scenario, probe_csv) {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("benchmarks: {e}");
                ExitCode::FAILURE
            }
        };
    }
    let cpu = read_first("/proc/cpuinfo", "model name");
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let load_before = load_average();
    let rustc = command_line("rustc", &["--version"], &root);
    let commit = command_line("git", &["describe", "--always", "--dirty"], &root);
    eprintln!(
        "benchmarks{}: {cpu}, {cores} cores, load average {load_before}; {rustc}; commit {commit}",
        if quick { " --quick" } else { "" }
    );
    type Section = fn(&Config, &mut Vec<Row>) -> Res<()>;
    let sections: [(&str, Section); 9] = [
        ("fmi-calls", fmi_calls),
        ("robot-step", robot_step),
        ("controller", controller),
        ("master-step", master_step),
        ("scenarios", scenarios),
        ("fmpy", fmpy),
        ("libcosim", libcosim),
        ("interface-models", interface_models::section),
        ("paper-command", paper_command),
    ];
    let started = std::time::Instant::now();
    let mut rows = Vec::new();
    let mut failed = Vec::new();
    for (name, section) in sections {
        let selected = if only.is_empty() {
            !(quick && name == "paper-command")
        } else {
            only.iter().any(|o| name.contains(o.as_str()))
        };
        if !selected {
            continue;
        }
        eprintln!("[{name}]");
        if let Err(e) = section(&cfg, &mut rows) {
            eprintln!("  {name} failed: {e}");
            failed.push(format!("{name}: {e}"));
        }
    }
    let total = started.elapsed().as_secs_f64();
    let load_after = load_average();
    println!();
    println!(
        "Machine: {cpu}, {cores} cores (shared); load average {load_before} before, {load_after} after; {rustc}; commit {commit}; {:.0} s total{}",
        total,
        if quick { " (--quick)" } else { "" }
    );
    println!();
    print!("{}", harness::table(&rows));
    println!();
    print!("{}", harness::notes(&rows));
    let missed: Vec<&Row> = rows.iter().filter(|r| r.met() == Some(false)).collect();
    let met = rows.iter().filter(|r| r.met() == Some(true)).count();
    println!();
    println!(
        "budgets: {met} met, {} not met{}",
        missed.len(),
        if missed.is_empty() {
            String::new()
        } else {
            format!(
                ": {}",
                missed
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        }
    );
    let json_path = json.unwrap_or_else(|| target_dir(&root).join("benchmarks.json"));
    let document = format!(
        "{{\n  \"machine\": {{\"cpu\": {}, \"cores\": {cores}, \"load_average_before\": {}, \"load_average_after\": {}, \"shared\": true}},\n  \"rustc\": {},\n  \"commit\": {},\n  \"quick\": {quick},\n  \"only\": [{}],\n  \"total_seconds\": {},\n  \"failed\": [{}],\n  \"rows\": {}\n}}\n",
        harness::json_str(&cpu),
        harness::json_str(&load_before),
        harness::json_str(&load_after),
        harness::json_str(&rustc),
        harness::json_str(&commit),
        only.iter()
            .map(|o| harness::json_str(o))
            .collect::<Vec<_>>()
            .join(", "),
        harness::json_num(total),
        failed
            .iter()
            .map(|f| harness::json_str(f))
            .collect::<Vec<_>>()
            .join(", "),
        harness::rows_json(&rows)
    );
    if let Some(parent) = json_path.parent() {
        let _ = std::fs::create_dir_all(parent);
    }
    match std::fs::write(&json_path, document) {
        Ok(()) => eprintln!("wrote {}", json_path.display()),
        Err(e) => eprintln!("{}: {e}", json_path.display()),
    }
    if failed.is_empty() {
        ExitCode::SUCCESS
    } else {
        for f in &failed {
            eprintln!("failed: {f}");
        }
        ExitCode::FAILURE
    }
}
