//! A sweep file read and checked: every refusal names the file, the key and, in a factor,
//! the factor and the field.

use super::catalogue::Catalogue;
use super::file::{FactorFile, MetricFile, SetFile, StepControlFile, StopAfterFile, SweepFile};
use super::metric::{After, Metric, Statistic};
use super::model::{
    Base, DesignKind, Factor, Level, Levels, Map, MapKind, Repeats, Scale, Sweep, Target,
};
use super::table::header;
use crate::MasterError;
use crate::algorithm::step_control::{Event, StepControl};
use crate::observer::StopAfter;
use std::collections::BTreeMap;
use std::path::Path;

fn split_name(file: &Path, what: &str, name: &str) -> Result<(String, String), MasterError> {
    match name.split_once('.') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok((c.to_owned(), v.to_owned())),
        _ => Err(MasterError(format!(
            "{}: {what} '{name}': expected COMPONENT.VARIABLE, e.g. mass.m",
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
    /// Reads the sweep file `path`, its names (`scenario`, `metrics`) those of
    /// `catalogue`.
    pub fn read(path: &Path, catalogue: &dyn Catalogue) -> Result<Sweep, MasterError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
        Sweep::parse(path, &text, catalogue)
    }

    /// Checks `text`, read from `file`; every refusal names the file and the key.
    pub fn parse(file: &Path, text: &str, catalogue: &dyn Catalogue) -> Result<Sweep, MasterError> {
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
                    "no system: give 'ssp = \"FILE.ssp\"' or 'scenario = \"NAME\"' (a system the front end names)"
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
        let metrics = metrics(file, &bad, raw.metrics, raw.metric, catalogue)?;
        let step_control = raw
            .step_control
            .map(|c| step_control(&bad, c))
            .transpose()?;
        let stop_after = raw
            .stop_after
            .map(|c| stop_after(file, &bad, c))
            .transpose()?;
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
            step_control,
            stop_after,
        };
        // The table's columns: a factor's name or a parameter it sets that is another
        // column's name would be written twice.
        let header = header(&sweep);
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
    /// over its FMUs' start values, [`crate::sweep::values::of_loaded`]).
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

/// The metrics a file keeps: those of the catalogue it names (`metrics = [...]`), then
/// those it defines (`[[metric]]`); all of the catalogue's if it does neither.
fn metrics(
    file: &Path,
    bad: &impl Fn(String) -> MasterError,
    named: Option<Vec<String>>,
    defined: Vec<MetricFile>,
    catalogue: &dyn Catalogue,
) -> Result<Vec<Metric>, MasterError> {
    let preset = catalogue.metrics();
    let mut metrics =
        match named {
            None if defined.is_empty() => {
                if preset.is_empty() {
                    return Err(bad(
                        "no metric: say what each run keeps with [[metric]] (name, signal, \
                     statistic, and optionally after)"
                            .into(),
                    ));
                }
                preset.clone()
            }
            None => Vec::new(),
            Some(names) => names
                .iter()
                .map(|n| {
                    preset.iter().find(|m| m.name == *n).cloned().ok_or_else(|| {
                    let known: Vec<&str> = preset.iter().map(|m| m.name.as_str()).collect();
                    bad(format!(
                        "unknown metric '{n}'; the metrics named here are {} (define others \
                         with [[metric]])",
                        if known.is_empty() {
                            "none".to_owned()
                        } else {
                            known.join(", ")
                        }
                    ))
                })
                })
                .collect::<Result<Vec<_>, _>>()?,
        };
    for m in defined {
        let name = &m.name;
        let in_metric = |message: String| bad(format!("metric '{name}': {message}"));
        let statistic = match (m.statistic.as_str(), m.band) {
            ("settle-time", Some(band)) if band.is_finite() && band >= 0.0 => {
                Statistic::SettleTime { band }
            }
            ("settle-time", Some(band)) => {
                return Err(in_metric(format!(
                    "band = {band}: must be a finite number >= 0"
                )));
            }
            ("settle-time", None) => {
                return Err(in_metric(
                    "statistic 'settle-time' needs 'band' (how far from 0 the signal settles)"
                        .into(),
                ));
            }
            (s, Some(_)) if Statistic::NAMES.contains(&s) => {
                return Err(in_metric(format!(
                    "'band' goes with statistic 'settle-time', not '{s}'"
                )));
            }
            ("max", None) => Statistic::Max,
            ("min", None) => Statistic::Min,
            ("mean", None) => Statistic::Mean,
            ("std", None) => Statistic::Std,
            (s, _) => {
                return Err(in_metric(format!(
                    "unknown statistic '{s}' (the statistics are {})",
                    Statistic::NAMES.join(", ")
                )));
            }
        };
        split_name(file, &format!("metric '{name}': signal"), &m.signal)?;
        let after = match m.after {
            None => None,
            Some(a) => {
                split_name(file, &format!("metric '{name}': after.signal"), &a.signal)?;
                if !a.above.is_finite() {
                    return Err(in_metric(format!(
                        "after.above = {}: must be a finite number",
                        a.above
                    )));
                }
                Some(After {
                    signal: a.signal,
                    above: a.above,
                })
            }
        };
        metrics.push(Metric {
            name: m.name,
            signal: m.signal,
            statistic,
            after,
        });
    }
    Ok(metrics)
}

/// `[stop_after]` read: a recorded signal, its threshold and a duration.
fn stop_after(
    file: &Path,
    bad: &impl Fn(String) -> MasterError,
    c: StopAfterFile,
) -> Result<StopAfter, MasterError> {
    split_name(file, "stop_after.signal", &c.signal)?;
    if !c.above.is_finite() {
        return Err(bad(format!(
            "stop_after.above = {}: must be a finite number",
            c.above
        )));
    }
    if !(c.duration.is_finite() && c.duration >= 0.0) {
        return Err(bad(format!(
            "stop_after.duration = {}: must be a time >= 0 (s)",
            c.duration
        )));
    }
    Ok(StopAfter {
        signal: c.signal,
        above: c.above,
        duration: c.duration,
    })
}

/// `[step_control]` read: a tolerance and the optional bounds and event.
fn step_control(
    bad: &impl Fn(String) -> MasterError,
    c: StepControlFile,
) -> Result<StepControl, MasterError> {
    let positive = |key: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(bad(format!(
                "step_control.{key} = {v}: must be a number > 0"
            )))
        }
    };
    let mut control = StepControl::new(positive("tolerance", c.tolerance)?);
    if let Some(h) = c.min_step {
        control.min_step = positive("min_step", h)?;
    }
    if let Some(h) = c.max_step {
        control.max_step = positive("max_step", h)?;
    }
    if control.max_step < control.min_step {
        return Err(bad(format!(
            "step_control.max_step = {} is below min_step = {}",
            control.max_step, control.min_step
        )));
    }
    control.event = match (c.event, c.event_tolerance) {
        (None, None) => None,
        (None, Some(_)) => {
            return Err(bad(
                "step_control.event_tolerance goes with step_control.event".into(),
            ));
        }
        (Some(text), tolerance) => {
            let mut event = Event::parse(&text).map_err(|e| {
                bad(format!(
                    "step_control.event {}",
                    e.0.trim_start_matches("--event ")
                ))
            })?;
            if let Some(s) = tolerance {
                event.tolerance = positive("event_tolerance", s)?;
            }
            Some(event)
        }
    };
    Ok(control)
}

#[cfg(test)]
pub(crate) mod tests;
