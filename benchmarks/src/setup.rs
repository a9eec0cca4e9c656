//! What every section starts from: a scenario by name and the step held inputs need, and a
//! packaged FMU from dist/ loaded through fmi-rs, set up and initialized.

use crate::{Config, Res};
use contact_system::{Scenario, scenario};
use cosim_engine::fmu::Fmu;
use cosim_engine::system::{Assignment, apply};
use fmi_rs::fmi2::types::fmi2Status;
use std::path::{Path, PathBuf};

pub(crate) fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

pub(crate) fn scenario_named(name: &str) -> Res<&'static Scenario> {
    scenario(name).ok_or_else(|| format!("no scenario '{name}'"))
}

/// The communication step at which a master that holds every input over a step (the
/// interface models unconnected) resolves `sc`: 1e-6 s for the fixed family's stiff impact,
/// 1e-5 s for the others. The per-step benchmarks measure the FMI path there, where one
/// robot step is one RK4 substep, against the monolithic loop doing the same.
pub(crate) fn held_step(sc: &Scenario) -> f64 {
    if sc.family == contact_system::Family::Fixed {
        1e-6
    } else {
        1e-5
    }
}

pub(crate) fn check(fmu: &Fmu, function: &str, status: fmi2Status) -> Res<()> {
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
pub(crate) fn ready(cfg: &Config, model: &str, scenario: &Scenario) -> Res<Fmu> {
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

pub(crate) fn refs(fmu: &Fmu, names: &[&str]) -> Res<Vec<u32>> {
    names
        .iter()
        .map(|n| fmu.variable(n).map(|v| v.value_reference).map_err(|e| e.0))
        .collect()
}
