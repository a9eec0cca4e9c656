//! A sweep as the engine runs it: the system it varies, its factors and their levels, the
//! parameters each level sets, the design, the repeats, the metrics kept of each run.

use super::metric::Metric;
use crate::MasterError;
use crate::algorithm::step_control::StepControl;
use crate::observer::StopAfter;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

/// How the points of a sweep are chosen.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum DesignKind {
    /// Every combination of the factors' levels.
    #[default]
    Grid,
    /// `points` points, each factor's range cut in `points` strata, one point per stratum.
    LatinHypercube,
}

/// How a range is spaced.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum Scale {
    #[default]
    Linear,
    /// Evenly in the logarithm (a ratio such as K̂_env/K_env from 0.1 to 10).
    Log,
}

/// The system a sweep varies.
#[derive(Clone, Debug, PartialEq)]
pub enum Base {
    /// A system the front end's catalogue names (`crate::sweep::Catalogue`): an SSP, a
    /// parameter set, a stop time and a step.
    Scenario(String),
    /// An SSP and, optionally, one of its parameter sets (a name or an `.ssv` file).
    Ssp {
        path: PathBuf,
        parameter_set: Option<String>,
    },
}

/// One level of a factor: a number (Real or Integer parameters) or a Boolean.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Level {
    Number(f64),
    Boolean(bool),
}

impl Level {
    /// The value as `--set` takes it: numbers in their shortest form that reads back
    /// bit-identical.
    pub fn text(self) -> String {
        match self {
            Level::Number(x) => ryu::Buffer::new().format(x).to_owned(),
            Level::Boolean(b) => b.to_string(),
        }
    }
}

/// What a factor takes.
#[derive(Clone, Debug, PartialEq)]
pub enum Levels {
    /// These levels, in this order.
    List(Vec<Level>),
    /// A continuous range; a grid takes `count` evenly spaced levels of it.
    Range {
        low: f64,
        high: f64,
        count: Option<usize>,
        scale: Scale,
    },
}

/// The kinds of [`Map`], by the names a sweep file gives them (`map = "relative"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MapKind {
    Level,
    Times,
    RelativeTo,
    Plus,
}

impl MapKind {
    pub const ALL: [MapKind; 4] = [
        MapKind::Level,
        MapKind::Times,
        MapKind::RelativeTo,
        MapKind::Plus,
    ];

    /// Its name in a sweep file.
    pub fn name(self) -> &'static str {
        match self {
            MapKind::Level => "level",
            MapKind::Times => "times",
            MapKind::RelativeTo => "relative",
            MapKind::Plus => "plus",
        }
    }

    pub fn from_name(name: &str) -> Option<MapKind> {
        MapKind::ALL.into_iter().find(|k| k.name() == name)
    }

    /// The map of this kind over `base` (which [`MapKind::Level`] does not use).
    pub fn with_base(self, base: f64) -> Map {
        match self {
            MapKind::Level => Map::Level,
            MapKind::Times => Map::Times(base),
            MapKind::RelativeTo => Map::RelativeTo(base),
            MapKind::Plus => Map::Plus(base),
        }
    }
}

/// How a parameter's value follows its factor's level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Map {
    /// The value is the level.
    Level,
    /// `base × level` (a ratio, e.g. K̂_env / K_env).
    Times(f64),
    /// `base × (1 + level)` (a relative error, e.g. +0.2 for +20 %).
    RelativeTo(f64),
    /// `base + level` (an absolute error, e.g. of a position).
    Plus(f64),
    /// A sweep file's map written without `base`: the base is the parameter's own value in
    /// the sweep's system, which [`Sweep::with_bases`] puts in once the system is loaded.
    OwnValue(MapKind),
}

impl Map {
    pub fn kind(self) -> MapKind {
        match self {
            Map::Level => MapKind::Level,
            Map::Times(_) => MapKind::Times,
            Map::RelativeTo(_) => MapKind::RelativeTo,
            Map::Plus(_) => MapKind::Plus,
            Map::OwnValue(kind) => kind,
        }
    }

    /// The base, once known (none for [`Map::Level`] and [`Map::OwnValue`]).
    pub fn base(self) -> Option<f64> {
        match self {
            Map::Times(b) | Map::RelativeTo(b) | Map::Plus(b) => Some(b),
            Map::Level | Map::OwnValue(_) => None,
        }
    }

    /// The parameter's value at `level`; an error on a [`Map::OwnValue`], whose base only
    /// [`Sweep::with_bases`] knows (a sweep is run only after it).
    pub fn value(self, level: Level) -> Result<Level, MasterError> {
        Ok(match (self, level) {
            (Map::Level, l) | (_, l @ Level::Boolean(_)) => l,
            (Map::Times(base), Level::Number(x)) => Level::Number(base * x),
            (Map::RelativeTo(base), Level::Number(x)) => Level::Number(base * (1.0 + x)),
            (Map::Plus(base), Level::Number(x)) => Level::Number(base + x),
            (Map::OwnValue(kind), Level::Number(_)) => {
                return Err(MasterError(format!(
                    "internal: a `{kind:?}` map's base (the parameter's own value) is used before the system was loaded to give it"
                )));
            }
        })
    }
}

/// A parameter a factor sets.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    pub component: String,
    pub variable: String,
    pub map: Map,
}

impl Target {
    pub fn name(&self) -> String {
        format!("{}.{}", self.component, self.variable)
    }
}

/// One factor: the levels it takes and the parameters each level sets: one parameter
/// `component.variable` set to the level, or several, each its own function of the level
/// (a sweep file's `[[factor.set]]`: a model error that scales several masses together).
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    /// The table's column of the level: the parameter's name for a factor of one
    /// parameter set to the level.
    pub name: String,
    pub levels: Levels,
    pub targets: Vec<Target>,
}

impl Factor {
    /// A factor that sets the one parameter `component.variable` to its level.
    pub fn parameter(component: &str, variable: &str, levels: Levels) -> Factor {
        Factor {
            name: format!("{component}.{variable}"),
            levels,
            targets: vec![Target {
                component: component.to_owned(),
                variable: variable.to_owned(),
                map: Map::Level,
            }],
        }
    }

    pub fn name(&self) -> String {
        self.name.clone()
    }

    /// Whether the level is the one parameter's value (then the table has one column for
    /// the factor; otherwise a column for the level and one per parameter set).
    pub fn is_plain(&self) -> bool {
        matches!(&self.targets[..], [t] if t.map == Map::Level && t.name() == self.name)
    }

    /// The table's columns of the factor.
    pub fn columns(&self) -> Vec<String> {
        let mut c = vec![self.name.clone()];
        if !self.is_plain() {
            c.extend(self.targets.iter().map(Target::name));
        }
        c
    }
}

/// Repeats of every point over the seeds of a noise generator.
#[derive(Clone, Debug, PartialEq)]
pub struct Repeats {
    pub component: String,
    pub variable: String,
    pub seeds: Vec<i64>,
}

/// A checked sweep: what a sweep file says, every name split and every value read.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The file it was read from (messages name it; relative paths in it are from its
    /// directory).
    pub file: PathBuf,
    pub base: Base,
    /// The stop time of every run; with `stop_after`, the longest a run lasts.
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub design: DesignKind,
    /// Latin hypercube: the number of points and the seed of their placement.
    pub points: usize,
    pub seed: u64,
    pub factors: Vec<Factor>,
    pub repeats: Option<Repeats>,
    pub metrics: Vec<Metric>,
    /// Error-controlled communication steps for every run (`step` the first one); None
    /// steps by `step` throughout.
    pub step_control: Option<StepControl>,
    /// Each run ends this long after its condition first holds (the table then has its
    /// instant, `triggered_at`); None: every run lasts to `stop`.
    pub stop_after: Option<StopAfter>,
}
