//! One measured run of the whole system, co-simulated (from the registry's tables or from
//! the SSP) or monolithic, and the pairing of the two that the ratios come from.

use crate::harness::{Stats, timed};
use crate::{Config, Res};
use contact_physics::system::Monolithic;
use contact_system::Scenario;
use cosim_engine::algorithm::{RunOptions, RunSummary};
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use std::hint::black_box;
use std::path::PathBuf;

/// A run from 0 to `stop` at step `h`, rows at the paper's output interval.
pub(crate) fn run_options(stop: f64, h: f64) -> RunOptions {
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
pub(crate) fn run_into(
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
pub(crate) fn cosim_run(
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
pub(crate) fn cosim_run_ssp(
    cfg: &Config,
    sc: &Scenario,
    stop: f64,
    h: f64,
) -> Res<(f64, RunSummary)> {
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
        },
    )
    .map_err(|e| e.0)?;
    let (wall, summary) = timed(|| system.run(&assignments, &run_options(stop, h), &mut []));
    Ok((wall, summary.map_err(|e| e.0)?))
}

/// One monolithic run over the same steps: seconds of the stepping loop, with the
/// interface models (`Monolithic::step_with_models`) if `models`, else sample and hold.
pub(crate) fn monolithic_run(sc: &Scenario, steps: u64, h: f64, models: bool) -> Res<f64> {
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
pub(crate) fn cosim_and_monolithic(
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
