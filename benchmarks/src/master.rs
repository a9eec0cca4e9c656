//! The whole-system sections: `master-step` (one three-FMU master step against the same
//! step in process) and `scenarios` (the paper's scenarios end to end).

use crate::harness::{Budget, Row, Stats, row, timed};
use crate::runs::{
    cosim_and_monolithic, cosim_run, cosim_run_ssp, monolithic_run, run_into, run_options,
};
use crate::setup::{held_step, scenario_named};
use crate::{Config, Res};
use contact_system::{SCENARIOS, Scenario};
use cosim_engine::algorithm::RunSummary;
use cosim_engine::system::System;

pub(crate) fn master_step(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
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

pub(crate) fn scenarios(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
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
