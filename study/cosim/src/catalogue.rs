//! The study's names for the engine's sweeps: `scenario = "NAME"` is the paper's SSP with
//! the scenario's parameter set, stop time and step, and `metrics = [...]` names the
//! paper's metrics (`crate::metrics`).

use crate::paper::{self, DEFAULT_STEP};
use contact_system::SCENARIOS;
use cosim_engine::ssp::load::ParameterSetChoice;
use cosim_engine::sweep::{Catalogue, Metric, NamedSystem};
use fmu_packer::ssp::SSP_FILE;
use std::path::PathBuf;

/// The paper's scenarios in the FMU directory `fmu_dir`.
pub struct Scenarios {
    pub fmu_dir: PathBuf,
    /// Whether `fmu_dir` is the workspace's own, packaged again when stale before a
    /// scenario runs (a directory the user gives is used as it is).
    pub package_when_stale: bool,
}

impl Catalogue for Scenarios {
    fn scenario(&self, name: &str) -> Result<NamedSystem, String> {
        let scenario = contact_system::scenario(name).ok_or_else(|| {
            format!(
                "no scenario '{name}' (the scenarios are {})",
                SCENARIOS
                    .iter()
                    .map(|s| s.name)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?;
        if self.package_when_stale {
            paper::ensure_fmus(&self.fmu_dir, env!("CARGO_PKG_NAME")).map_err(|e| e.0)?;
        }
        Ok(NamedSystem {
            ssp: self.fmu_dir.join(SSP_FILE),
            parameter_set: ParameterSetChoice::Named(scenario.name.to_owned()),
            stop: Some(scenario.stop_time),
            step: Some(DEFAULT_STEP),
        })
    }

    fn metrics(&self) -> Vec<Metric> {
        crate::metrics::paper_metrics()
    }
}
