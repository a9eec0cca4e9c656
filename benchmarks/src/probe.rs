//! `--probe`: one run of the master or of the monolithic loop and nothing else, the process
//! to give to valgrind, perf or callgrind.

use crate::runs::{monolithic_run, run_into, run_options};
use crate::setup::{held_step, scenario_named};
use crate::{Config, Res};
use cosim_engine::system::System;

/// What `--probe` runs.
#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Probe {
    Cosim,
    Monolithic,
}

/// `--probe cosim|monolithic STEPS [--scenario NAME] [--csv]`: one run of the master
/// (System::load + System::run, CSV optional) or of the monolithic loop, from t = 0 at the
/// scenario's family step, and nothing else: the process to give to valgrind (counting
/// every heap allocation, FMU libraries included) or to perf/callgrind (BENCHMARKS.md).
pub(crate) fn probe(cfg: &Config, what: Probe, steps: u64, name: &str, csv: bool) -> Res<()> {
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
