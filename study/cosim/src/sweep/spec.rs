//! The sweep file (TOML): which system, which factors at which levels, how the points are
//! chosen, how often each is repeated over noise seeds, which metrics are kept.

use super::metrics::Metric;
use cosim_engine::MasterError;
use serde::Deserialize;
use std::collections::BTreeMap;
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
    /// The parameters the factor sets (`[[factor.set]]`); without it, `name` is the one
    /// parameter and its value the level.
    set: Option<Vec<SetFile>>,
}

/// One `[[factor.set]]`: a parameter and how its value follows the level.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SetFile {
    parameter: String,
    /// A [`MapKind`]'s name; "level" if not given.
    map: Option<String>,
    base: Option<f64>,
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
/// (a sweep file's `[[factor.set]]`; `cosim robustness`'s mass error scales every mass
/// and inertia of the controller's model together).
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

/// The levels a factor of the file takes.
fn factor_levels(
    bad: &impl Fn(String) -> MasterError,
    design: DesignKind,
    f: &FactorFile,
) -> Result<Levels, MasterError> {
    let name = &f.name;
    Ok(match (f.levels.as_ref(), f.range) {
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
                .iter()
                .map(|v| match *v {
                    toml::Value::Float(x) if x.is_finite() => Ok(Level::Number(x)),
                    toml::Value::Integer(i) => Ok(Level::Number(i as f64)),
                    toml::Value::Boolean(b) => Ok(Level::Boolean(b)),
                    ref other => Err(bad(format!(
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
            match (design, f.count) {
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
    })
}

/// The parameters a factor's `[[factor.set]]` sets; each refusal names the factor, the
/// parameter and the field.
fn set_targets(
    file: &Path,
    name: &str,
    set: Vec<SetFile>,
    levels: &Levels,
) -> Result<Vec<Target>, MasterError> {
    let bad =
        |message: String| MasterError(format!("{}: factor '{name}': {message}", file.display()));
    if set.is_empty() {
        return Err(bad(
            "'set' is empty: give a [[factor.set]] per parameter, or no 'set' to set the \
             parameter 'name' to the level"
                .into(),
        ));
    }
    let boolean = match levels {
        Levels::List(l) => l.iter().find(|l| matches!(l, Level::Boolean(_))).copied(),
        Levels::Range { .. } => None,
    };
    let mut targets: Vec<Target> = Vec::new();
    for s in set {
        let p = &s.parameter;
        if p == name {
            return Err(bad(format!(
                "'name' is the parameter '{p}' and the factor has 'set': with 'set', 'name' \
                 is the column of the level only; give the factor another name"
            )));
        }
        let (component, variable) =
            split_name(file, &format!("factor '{name}': set.parameter"), p)?;
        if targets.iter().any(|t| t.name() == *p) {
            return Err(bad(format!("set.parameter '{p}' is given twice")));
        }
        let kind = match s.map.as_deref() {
            None => MapKind::Level,
            Some(m) => MapKind::from_name(m).ok_or_else(|| {
                bad(format!(
                    "set '{p}': unknown map '{m}' (the maps are {})",
                    MapKind::ALL.map(MapKind::name).join(", ")
                ))
            })?,
        };
        let map = match (kind, s.base) {
            (MapKind::Level, Some(b)) => {
                return Err(bad(format!(
                    "set '{p}': base = {b} with map 'level', which sets the level itself; \
                     a base goes with map {}",
                    MapKind::ALL[1..]
                        .iter()
                        .map(|k| k.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                )));
            }
            (MapKind::Level, None) => Map::Level,
            (_, Some(b)) if !b.is_finite() => {
                return Err(bad(format!("set '{p}': base = {b} is not a finite number")));
            }
            (kind, Some(b)) => kind.with_base(b),
            (kind, None) => Map::OwnValue(kind),
        };
        if let (Some(l), true) = (boolean, kind != MapKind::Level) {
            return Err(bad(format!(
                "set '{p}': map '{}' takes numbers, and level {} is a boolean",
                kind.name(),
                l.text()
            )));
        }
        targets.push(Target {
            component,
            variable,
            map,
        });
    }
    Ok(targets)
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
        let mut factors: Vec<Factor> = Vec::new();
        for f in raw.factor {
            let name = &f.name;
            if factors.iter().any(|g| g.name == *name) {
                return Err(bad(format!("factor '{name}' is given twice")));
            }
            let levels = factor_levels(&bad, raw.design, &f)?;
            let targets = match f.set {
                None => {
                    let (component, variable) = split_name(file, "factor", name)?;
                    vec![Target {
                        component,
                        variable,
                        map: Map::Level,
                    }]
                }
                Some(set) => set_targets(file, name, set, &levels)?,
            };
            factors.push(Factor {
                name: name.clone(),
                levels,
                targets,
            });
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
        let sweep = Sweep {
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
        };
        // The table's columns: a factor's name or a parameter it sets that is another
        // column's name would be written twice.
        let header = super::table::header(&sweep);
        for (i, column) in header.iter().enumerate() {
            if header[..i].contains(column) {
                let by: Vec<String> = sweep
                    .factors
                    .iter()
                    .filter(|f| f.columns().contains(column))
                    .map(|f| format!("factor '{}'", f.name))
                    .collect();
                let of = if by.is_empty() {
                    String::new()
                } else {
                    format!(" (of {})", by.join(", "))
                };
                return Err(bad(format!(
                    "the table would have the column '{column}' twice{of}: a parameter is \
                     set once, a metric kept once, and a factor's name is no other column's"
                )));
            }
        }
        Ok(sweep)
    }

    /// The sweep with every [`Map::OwnValue`] given its base: the parameter's value in the
    /// sweep's system, `values` by `component.variable` (the system's parameter bindings
    /// over its FMUs' start values, [`super::values::of_loaded`]).
    pub fn with_bases(&self, values: &BTreeMap<String, f64>) -> Result<Sweep, MasterError> {
        let mut sweep = self.clone();
        for factor in &mut sweep.factors {
            for target in &mut factor.targets {
                if let Map::OwnValue(kind) = target.map {
                    let base = values.get(&target.name()).copied().ok_or_else(|| {
                        MasterError(format!(
                            "{}: factor '{}': set '{}': the system gives it no value (no \
                             parameter binding, no start value) to take as the base of map \
                             '{}': give 'base'",
                            self.file.display(),
                            factor.name,
                            target.name(),
                            kind.name()
                        ))
                    })?;
                    target.map = kind.with_base(base);
                }
            }
        }
        Ok(sweep)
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

    const MASS: &str = r#"
        scenario = "fixed-rigid"
        [[factor]]
        name = "mass.error"
        range = [-0.5, 0.5]
        count = 3
        [[factor.set]]
        parameter = "controller.model.m1"
        map = "relative"
        [[factor.set]]
        parameter = "controller.model.m2"
        map = "relative"
        base = 0.5
        [[factor.set]]
        parameter = "controller.kEnv"
        map = "times"
        base = 1e6
        [[factor.set]]
        parameter = "controller.wall.x"
        map = "plus"
        [[factor.set]]
        parameter = "robot.sensor.delay"
        "#;

    #[test]
    fn a_factor_sets_several_parameters_each_a_map_of_the_level() {
        let s = parse(MASS).unwrap();
        let f = &s.factors[0];
        assert_eq!(f.name, "mass.error");
        let maps: Vec<(String, Map)> = f.targets.iter().map(|t| (t.name(), t.map)).collect();
        assert_eq!(
            maps,
            [
                (
                    "controller.model.m1".into(),
                    Map::OwnValue(MapKind::RelativeTo)
                ),
                ("controller.model.m2".into(), Map::RelativeTo(0.5)),
                ("controller.kEnv".into(), Map::Times(1e6)),
                ("controller.wall.x".into(), Map::OwnValue(MapKind::Plus)),
                ("robot.sensor.delay".into(), Map::Level),
            ]
        );
        // The columns `cosim robustness` writes: the level, then each parameter's value.
        assert_eq!(
            f.columns(),
            [
                "mass.error",
                "controller.model.m1",
                "controller.model.m2",
                "controller.kEnv",
                "controller.wall.x",
                "robot.sensor.delay"
            ]
        );
        // The bases not given are the system's values of the parameters themselves.
        let values: BTreeMap<String, f64> =
            [("controller.model.m1", 1.0), ("controller.wall.x", 0.5)]
                .into_iter()
                .map(|(k, v)| (k.to_owned(), v))
                .collect();
        let b = s.with_bases(&values).unwrap();
        let at = |i: usize, level: f64| {
            b.factors[0].targets[i]
                .map
                .value(Level::Number(level))
                .unwrap()
        };
        assert_eq!(at(0, -0.5), Level::Number(0.5));
        assert_eq!(at(1, 0.5), Level::Number(0.75));
        assert_eq!(at(2, 0.5), Level::Number(5e5));
        assert_eq!(at(3, -0.5), Level::Number(0.0));
        assert_eq!(at(4, 0.25), Level::Number(0.25));
        let e = s
            .with_bases(&BTreeMap::from([("controller.model.m1".to_owned(), 1.0)]))
            .unwrap_err()
            .0;
        assert!(
            e.starts_with("dir/sweep.toml: factor 'mass.error': set 'controller.wall.x'")
                && e.contains("give 'base'"),
            "{e}"
        );
        // The one-parameter form is unchanged: one column, the parameter's own.
        let one = parse("scenario = \"a\"\n[[factor]]\nname = \"c.k\"\nlevels = [1]").unwrap();
        assert!(one.factors[0].is_plain());
        assert_eq!(one.factors[0].columns(), ["c.k"]);
    }

    #[test]
    fn mistakes_in_a_factors_set_name_the_factor_and_the_field() {
        let head = "scenario = \"a\"\n[[factor]]\nname = \"mass.error\"\nlevels = [-0.5, 0.5]\n";
        let set = |body: &str| format!("{head}[[factor.set]]\n{body}");
        refused(
            &set("parameter = \"controller.model.m1\"\nmap = \"relatve\""),
            "factor 'mass.error': set 'controller.model.m1': unknown map 'relatve' \
             (the maps are level, times, relative, plus)",
        );
        refused(
            &set("parameter = \"controller.model.m1\"\nmap = \"level\"\nbase = 2.0"),
            "factor 'mass.error': set 'controller.model.m1': base = 2 with map 'level'",
        );
        refused(
            &set("parameter = \"controller.model.m1\"\nbase = 2.0"),
            "base = 2 with map 'level'",
        );
        refused(
            &set("parameter = \"controller.model.m1\"\nmap = \"times\"\nbase = inf"),
            "set 'controller.model.m1': base = inf is not a finite number",
        );
        refused(
            &set("parameter = \"m1\"\nmap = \"times\""),
            "factor 'mass.error': set.parameter 'm1': expected COMPONENT.VARIABLE",
        );
        refused(
            &set("parameter = \"c.m1\"\nmaps = \"times\""),
            "unknown field `maps`",
        );
        refused(
            &set("parameter = \"c.m1\"\n[[factor.set]]\nparameter = \"c.m1\"\nmap = \"plus\""),
            "factor 'mass.error': set.parameter 'c.m1' is given twice",
        );
        refused(
            &format!("{head}set = []"),
            "factor 'mass.error': 'set' is empty",
        );
        // `name` as a parameter and `set` together: which does the factor set?
        refused(
            &set("parameter = \"mass.error\"\nmap = \"times\"\nbase = 1.0"),
            "factor 'mass.error': 'name' is the parameter 'mass.error' and the factor has 'set'",
        );
        refused(
            "scenario = \"a\"\n[[factor]]\nname = \"c.on\"\nlevels = [true, false]\n\
             [[factor.set]]\nparameter = \"c.gain\"\nmap = \"times\"\nbase = 2.0",
            "factor 'c.on': set 'c.gain': map 'times' takes numbers, and level true is a boolean",
        );
        // A parameter set by two factors, a factor named as another's parameter.
        refused(
            &format!(
                "{}\n[[factor]]\nname = \"controller.model.m1\"\nlevels = [1]",
                set("parameter = \"controller.model.m1\"\nmap = \"relative\"")
            ),
            "the table would have the column 'controller.model.m1' twice (of factor \
             'mass.error', factor 'controller.model.m1')",
        );
        refused(
            &set(
                "parameter = \"c.m1\"\n[[factor]]\nname = \"k\"\nlevels = [1]\n\
                  [[factor.set]]\nparameter = \"c.m1\"\nmap = \"plus\"",
            ),
            "the table would have the column 'c.m1' twice",
        );
        refused(
            &set("parameter = \"c.m1\"").replace("mass.error", "status"),
            "the table would have the column 'status' twice (of factor 'status')",
        );
        refused(
            &(set("parameter = \"robot.sensor.noise.seed\"\nmap = \"plus\"\nbase = 1.0")
                + "\n[repeats]\nparameter = \"robot.sensor.noise.seed\"\nseeds = [1]"),
            "both a factor and the repeats",
        );
    }

    #[test]
    fn a_base_not_yet_known_is_an_error_not_a_panic() {
        let e = Map::OwnValue(MapKind::Times)
            .value(Level::Number(2.0))
            .unwrap_err();
        assert!(e.0.contains("before the system was loaded"), "{}", e.0);
        // A Boolean level passes through any map.
        assert_eq!(
            Map::OwnValue(MapKind::Times)
                .value(Level::Boolean(true))
                .unwrap(),
            Level::Boolean(true)
        );
    }
}
