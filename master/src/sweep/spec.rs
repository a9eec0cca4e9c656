//! The sweep file (TOML): which system, which factors at which levels, how the points are
//! chosen, how often each is repeated over noise seeds, which metrics are kept.

use super::metrics::Metric;
use crate::MasterError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The file as written, before its values are checked.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    scenario: Option<String>,
    ssp: Option<PathBuf>,
    parameter_set: Option<String>,
    stop: Option<f64>,
    step: Option<f64>,
    #[serde(default)]
    design: DesignKind,
    points: Option<usize>,
    seed: Option<u64>,
    metrics: Option<Vec<String>>,
    repeats: Option<RepeatsFile>,
    #[serde(default)]
    factor: Vec<FactorFile>,
}

#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "kebab-case")]
pub enum DesignKind {
    /// Every combination of the factors' levels.
    #[default]
    Grid,
    /// `points` points, each factor's range cut in `points` strata, one point per stratum.
    LatinHypercube,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RepeatsFile {
    parameter: String,
    seeds: Vec<i64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct FactorFile {
    name: String,
    levels: Option<Vec<toml::Value>>,
    range: Option<[f64; 2]>,
    count: Option<usize>,
    #[serde(default)]
    scale: Scale,
}

/// How a range is spaced.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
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
    /// A scenario of the paper's SSP (its parameter set of the same name).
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

/// How a parameter's value follows its factor's level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Map {
    /// The value is the level (a sweep file's factor).
    Level,
    /// `base × level` (a ratio, e.g. K̂_env / K_env).
    Times(f64),
    /// `base × (1 + level)` (a relative error, e.g. +0.2 for +20 %).
    RelativeTo(f64),
    /// `base + level` (an absolute error, e.g. of a position).
    Plus(f64),
}

impl Map {
    /// The parameter's value at `level`.
    pub fn value(self, level: Level) -> Level {
        match (self, level) {
            (Map::Level, l) | (_, l @ Level::Boolean(_)) => l,
            (Map::Times(base), Level::Number(x)) => Level::Number(base * x),
            (Map::RelativeTo(base), Level::Number(x)) => Level::Number(base * (1.0 + x)),
            (Map::Plus(base), Level::Number(x)) => Level::Number(base + x),
        }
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

/// One factor: the levels it takes and the parameters each level sets. A sweep file's
/// factor is one parameter `component.variable` set to the level; a factor built in code
/// (`cosim robustness`) may set several, each its own function of the level (a mass
/// error scales every mass and inertia of the controller's model together).
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    /// The table's column of the level: the parameter's name for a sweep file's factor.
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

/// A checked sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The file it was read from (messages name it; relative paths in it are from its
    /// directory).
    pub file: PathBuf,
    pub base: Base,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub design: DesignKind,
    /// Latin hypercube: the number of points and the seed of their placement.
    pub points: usize,
    pub seed: u64,
    pub factors: Vec<Factor>,
    pub repeats: Option<Repeats>,
    pub metrics: Vec<Metric>,
}

fn split_name(file: &Path, what: &str, name: &str) -> Result<(String, String), MasterError> {
    match name.split_once('.') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok((c.to_owned(), v.to_owned())),
        _ => Err(MasterError(format!(
            "{}: {what} '{name}': expected COMPONENT.VARIABLE, e.g. controller.model.m2",
            file.display()
        ))),
    }
}

impl Sweep {
    pub fn read(path: &Path) -> Result<Sweep, MasterError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
        Sweep::parse(path, &text)
    }

    /// Checks `text`, read from `file`; every refusal names the file and the key.
    pub fn parse(file: &Path, text: &str) -> Result<Sweep, MasterError> {
        let bad = |message: String| MasterError(format!("{}: {message}", file.display()));
        let raw: SweepFile = toml::from_str(text).map_err(|e| bad(e.to_string()))?;
        let here = file.parent().unwrap_or(Path::new("."));
        let base = match (raw.scenario, raw.ssp) {
            (Some(name), None) => {
                if raw.parameter_set.is_some() {
                    return Err(bad(
                        "'parameter_set' goes with 'ssp'; a scenario is its own parameter set"
                            .into(),
                    ));
                }
                Base::Scenario(name)
            }
            (None, Some(ssp)) => Base::Ssp {
                path: here.join(ssp),
                parameter_set: raw.parameter_set.map(|p| {
                    if p.ends_with(".ssv") {
                        here.join(p).to_string_lossy().into_owned()
                    } else {
                        p
                    }
                }),
            },
            (Some(_), Some(_)) => {
                return Err(bad("give 'scenario' or 'ssp', not both".into()));
            }
            (None, None) => {
                return Err(bad(
                    "no system: give 'scenario = \"NAME\"' (the paper's SSP) or 'ssp = \"FILE.ssp\"'"
                        .into(),
                ));
            }
        };
        for (key, value) in [("stop", raw.stop), ("step", raw.step)] {
            if let Some(v) = value
                && !(v.is_finite() && v > 0.0)
            {
                return Err(bad(format!("'{key}' = {v}: must be a time > 0")));
            }
        }
        let mut factors = Vec::new();
        for f in raw.factor {
            let (component, variable) = split_name(file, "factor", &f.name)?;
            let name = &f.name;
            if factors.iter().any(|g: &Factor| g.name() == *name) {
                return Err(bad(format!("factor '{name}' is given twice")));
            }
            let levels = match (f.levels, f.range) {
                (Some(levels), None) => {
                    if f.count.is_some() || f.scale != Scale::Linear {
                        return Err(bad(format!(
                            "factor '{name}': 'count' and 'scale' go with 'range', not 'levels'"
                        )));
                    }
                    if levels.is_empty() {
                        return Err(bad(format!("factor '{name}': 'levels' is empty")));
                    }
                    let levels = levels
                        .into_iter()
                        .map(|v| match v {
                            toml::Value::Float(x) if x.is_finite() => Ok(Level::Number(x)),
                            toml::Value::Integer(i) => Ok(Level::Number(i as f64)),
                            toml::Value::Boolean(b) => Ok(Level::Boolean(b)),
                            other => Err(bad(format!(
                                "factor '{name}': level {other:?} is not a finite number or a boolean"
                            ))),
                        })
                        .collect::<Result<Vec<_>, _>>()?;
                    Levels::List(levels)
                }
                (None, Some([low, high])) => {
                    if !(low.is_finite() && high.is_finite() && low < high) {
                        return Err(bad(format!(
                            "factor '{name}': range [{low}, {high}] must be finite with low < high"
                        )));
                    }
                    if f.scale == Scale::Log && low <= 0.0 {
                        return Err(bad(format!(
                            "factor '{name}': a log scale needs a range above 0, not [{low}, {high}]"
                        )));
                    }
                    match (raw.design, f.count) {
                        (DesignKind::Grid, None | Some(0..=1)) => {
                            return Err(bad(format!(
                                "factor '{name}': a grid over a range needs 'count' >= 2 levels"
                            )));
                        }
                        (DesignKind::LatinHypercube, Some(_)) => {
                            return Err(bad(format!(
                                "factor '{name}': 'count' is for grids; a Latin hypercube takes 'points'"
                            )));
                        }
                        _ => {}
                    }
                    Levels::Range {
                        low,
                        high,
                        count: f.count,
                        scale: f.scale,
                    }
                }
                (Some(_), Some(_)) => {
                    return Err(bad(format!(
                        "factor '{name}': give 'levels' or 'range', not both"
                    )));
                }
                (None, None) => {
                    return Err(bad(format!(
                        "factor '{name}': give 'levels = [...]' or 'range = [low, high]'"
                    )));
                }
            };
            factors.push(Factor::parameter(&component, &variable, levels));
        }
        if factors.is_empty() {
            return Err(bad(
                "no [[factor]]: a sweep varies at least one parameter".into()
            ));
        }
        let points = match (raw.design, raw.points) {
            (DesignKind::LatinHypercube, Some(n)) if n >= 1 => n,
            (DesignKind::LatinHypercube, _) => {
                return Err(bad("a Latin hypercube needs 'points' >= 1".into()));
            }
            (DesignKind::Grid, Some(_)) => {
                return Err(bad(
                    "'points' is for a Latin hypercube; a grid has one point per combination of levels"
                        .into(),
                ));
            }
            (DesignKind::Grid, None) => 0,
        };
        if raw.design == DesignKind::Grid && raw.seed.is_some() {
            return Err(bad(
                "'seed' places Latin-hypercube points; a grid has none".into()
            ));
        }
        let repeats = match raw.repeats {
            None => None,
            Some(r) => {
                let (component, variable) = split_name(file, "repeats.parameter", &r.parameter)?;
                if r.seeds.is_empty() {
                    return Err(bad("'repeats.seeds' is empty".into()));
                }
                if factors.iter().any(|f| {
                    f.targets
                        .iter()
                        .any(|t| t.component == component && t.variable == variable)
                }) {
                    return Err(bad(format!(
                        "'{}' is both a factor and the repeats' seed",
                        r.parameter
                    )));
                }
                Some(Repeats {
                    component,
                    variable,
                    seeds: r.seeds,
                })
            }
        };
        let metrics = match raw.metrics {
            None => Metric::ALL.to_vec(),
            Some(names) => names
                .iter()
                .map(|n| {
                    Metric::from_name(n).ok_or_else(|| {
                        bad(format!(
                            "unknown metric '{n}'; the metrics are {}",
                            Metric::ALL
                                .iter()
                                .map(|m| m.name())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ))
                    })
                })
                .collect::<Result<Vec<_>, _>>()?,
        };
        Ok(Sweep {
            file: file.to_owned(),
            base,
            stop: raw.stop,
            step: raw.step,
            design: raw.design,
            points,
            seed: raw.seed.unwrap_or(1),
            factors,
            repeats,
            metrics,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Sweep, MasterError> {
        Sweep::parse(Path::new("dir/sweep.toml"), text)
    }

    fn refused(text: &str, needle: &str) {
        let e = parse(text).expect_err(text).0;
        assert!(e.starts_with("dir/sweep.toml: "), "{e}");
        assert!(e.contains(needle), "'{needle}' not in: {e}");
    }

    #[test]
    fn a_grid_and_a_latin_hypercube_read() {
        let s = parse(
            r#"
            scenario = "fixed-spring-damper"
            stop = 1.5
            [[factor]]
            name = "controller.model.m2"
            levels = [0.5, 1, 1.5]
            [[factor]]
            name = "controller.kEnv"
            range = [1e5, 1e7]
            count = 3
            scale = "log"
            [repeats]
            parameter = "robot.sensor.seed"
            seeds = [1, 2]
            "#,
        )
        .unwrap();
        assert_eq!(s.base, Base::Scenario("fixed-spring-damper".into()));
        assert_eq!(
            s.factors[0].levels,
            Levels::List(vec![
                Level::Number(0.5),
                Level::Number(1.0),
                Level::Number(1.5)
            ])
        );
        assert_eq!(s.factors[1].name(), "controller.kEnv");
        assert_eq!(s.repeats.as_ref().unwrap().seeds, vec![1, 2]);
        assert_eq!(s.metrics, Metric::ALL);
        let l = parse(
            r#"
            ssp = "other.ssp"
            parameter_set = "mine.ssv"
            design = "latin-hypercube"
            points = 100
            seed = 7
            metrics = ["force_error_std"]
            [[factor]]
            name = "environment.wall.k"
            range = [1e5, 1e7]
            "#,
        )
        .unwrap();
        assert_eq!(
            l.base,
            Base::Ssp {
                path: PathBuf::from("dir/other.ssp"),
                parameter_set: Some("dir/mine.ssv".into())
            }
        );
        assert_eq!((l.points, l.seed), (100, 7));
        assert_eq!(l.metrics, vec![Metric::ForceErrorStd]);
    }

    #[test]
    fn mistakes_are_named() {
        let f = "\n[[factor]]\nname = \"controller.kEnv\"\nlevels = [1.0]\n";
        refused(f, "no system");
        refused(&format!("scenario = \"a\"\nssp = \"b.ssp\"{f}"), "not both");
        refused("scenario = \"a\"", "no [[factor]]");
        refused(&format!("scenario = \"a\"\nstep = -1{f}"), "'step' = -1");
        refused(
            &format!("scenario = \"a\"\nmetrics = [\"speed\"]{f}"),
            "unknown metric 'speed'",
        );
        refused(
            &format!("scenario = \"a\"\ncolour = 1{f}"),
            "unknown field `colour`",
        );
        refused(
            &format!("scenario = \"a\"\npoints = 3{f}"),
            "'points' is for a Latin hypercube",
        );
        refused(
            &format!("scenario = \"a\"\ndesign = \"latin-hypercube\"{f}"),
            "needs 'points'",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"kEnv\"\nlevels = [1]",
            "expected COMPONENT.VARIABLE",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = []",
            "'levels' is empty",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [\"x\"]",
            "not a finite number",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [2, 1]\ncount = 2",
            "low < high",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [0, 1]\ncount = 2\nscale = \"log\"",
            "above 0",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nrange = [0, 1]",
            "needs 'count'",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\n",
            "give 'levels",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [1]\n[[factor]]\nname = \"c.k\"\nlevels = [2]",
            "given twice",
        );
        refused(
            "scenario = \"a\"\n[repeats]\nparameter = \"c.k\"\nseeds = [1]\n[[factor]]\nname = \"c.k\"\nlevels = [2]",
            "both a factor and the repeats",
        );
    }
}
