//! What a front end tells the engine about the sweeps it runs: the systems a sweep file
//! names by `scenario = "NAME"`, and the metrics it names by `metrics = [...]` (a preset).
//! The engine itself knows no scenario and no metric.

use super::metric::Metric;
use crate::ssp::load::ParameterSetChoice;
use std::path::PathBuf;

/// A system a catalogue names: an SSP, the parameter set applied, and the stop time and
/// step a sweep over it takes unless its file gives them (None: the SSP's own).
#[derive(Clone, Debug, PartialEq)]
pub struct NamedSystem {
    pub ssp: PathBuf,
    pub parameter_set: ParameterSetChoice,
    pub stop: Option<f64>,
    pub step: Option<f64>,
}

/// The front end's names.
pub trait Catalogue: Sync {
    /// The system of scenario `name`; an error says which scenarios there are.
    fn scenario(&self, name: &str) -> Result<NamedSystem, String>;

    /// The metrics a sweep file may name in `metrics = [...]`; a sweep file that names
    /// and defines none keeps all of them.
    fn metrics(&self) -> Vec<Metric>;
}

/// A front end without names: every sweep file gives its `ssp` and its `[[metric]]`s.
pub struct NoCatalogue;

impl Catalogue for NoCatalogue {
    fn scenario(&self, name: &str) -> Result<NamedSystem, String> {
        Err(format!(
            "no scenario '{name}': this front end names no scenarios (give 'ssp')"
        ))
    }

    fn metrics(&self) -> Vec<Metric> {
        Vec::new()
    }
}
