//! The sweep file as written: the TOML types that read a sweep file (serde, an unknown
//! key or a wrong type refused with its line) and write one back (`crate::sweep::to_toml`),
//! the same types both ways.

use super::model::{DesignKind, Scale};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// A whole sweep file, its values not yet checked.
#[derive(Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SweepFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scenario: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ssp: Option<PathBuf>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameter_set: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step: Option<f64>,
    #[serde(default)]
    pub design: DesignKind,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub points: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Metrics of the front end's preset, by name.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub step_control: Option<StepControlFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_after: Option<StopAfterFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub repeats: Option<RepeatsFile>,
    /// Metrics defined in the file (`[[metric]]`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub metric: Vec<MetricFile>,
    #[serde(default)]
    pub factor: Vec<FactorFile>,
}

/// `[step_control]`: every run under error-controlled steps.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct StepControlFile {
    pub tolerance: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_step: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_step: Option<f64>,
    /// `COMPONENT.OUTPUT` whose zeros the steps land on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub event: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub event_tolerance: Option<f64>,
}

/// `[stop_after]`: every run ends `duration` after `signal` first rises above `above`
/// (`stop` then bounds it).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct StopAfterFile {
    pub signal: String,
    #[serde(default)]
    pub above: f64,
    pub duration: f64,
}

/// `[repeats]`: every point once per seed of a parameter.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RepeatsFile {
    pub parameter: String,
    pub seeds: Vec<i64>,
}

/// One `[[metric]]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct MetricFile {
    pub name: String,
    pub signal: String,
    /// A [`super::metric::Statistic`]'s name.
    pub statistic: String,
    /// The band of `statistic = "settle-time"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub band: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub after: Option<AfterFile>,
}

/// A metric's `after = { signal = "...", above = 0.0 }`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct AfterFile {
    pub signal: String,
    #[serde(default)]
    pub above: f64,
}

/// One `[[factor]]`.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct FactorFile {
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub levels: Option<Vec<toml::Value>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub count: Option<usize>,
    #[serde(default, skip_serializing_if = "is_linear")]
    pub scale: Scale,
    /// The parameters the factor sets (`[[factor.set]]`); without it, `name` is the one
    /// parameter and its value the level.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub set: Option<Vec<SetFile>>,
}

fn is_linear(scale: &Scale) -> bool {
    *scale == Scale::Linear
}

/// One `[[factor.set]]`: a parameter and how its value follows the level.
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SetFile {
    pub parameter: String,
    /// A [`super::model::MapKind`]'s name; "level" if not given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub map: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub base: Option<f64>,
}
