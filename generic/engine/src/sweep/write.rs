//! A sweep written as a sweep file, by the types that read one ([`super::file`]), so that
//! [`Sweep::parse`] reads it back as the same sweep: numbers in a form that reads back
//! bit-identical, paths that read the same from any directory, every metric defined in
//! full (the file needs no front end's preset).

use super::file::{
    AfterFile, FactorFile, MetricFile, RepeatsFile, SetFile, StepControlFile, StopAfterFile,
    SweepFile,
};
use super::model::{Base, DesignKind, Level, Levels, Sweep};
use crate::MasterError;
use std::path::Path;

/// A path a file in another directory reads the same.
fn absolute(p: &Path) -> std::path::PathBuf {
    std::path::absolute(p).unwrap_or_else(|_| p.to_owned())
}

/// `sweep` as the file types write it.
fn file_of(sweep: &Sweep) -> SweepFile {
    let mut f = SweepFile {
        stop: sweep.stop,
        step: sweep.step,
        design: sweep.design,
        ..SweepFile::default()
    };
    match &sweep.base {
        Base::Scenario(name) => f.scenario = Some(name.clone()),
        Base::Ssp {
            path,
            parameter_set,
        } => {
            f.ssp = Some(absolute(path));
            f.parameter_set = parameter_set.as_ref().map(|p| {
                if p.ends_with(".ssv") {
                    absolute(Path::new(p)).to_string_lossy().into_owned()
                } else {
                    p.clone()
                }
            });
        }
    }
    if sweep.design == DesignKind::LatinHypercube {
        (f.points, f.seed) = (Some(sweep.points), Some(sweep.seed));
    }
    f.step_control = sweep.step_control.as_ref().map(|c| StepControlFile {
        tolerance: c.tolerance,
        min_step: Some(c.min_step),
        max_step: c.max_step.is_finite().then_some(c.max_step),
        event: c
            .event
            .as_ref()
            .map(|e| format!("{}.{}", e.component, e.output)),
        event_tolerance: c.event.as_ref().map(|e| e.tolerance),
    });
    f.stop_after = sweep.stop_after.as_ref().map(|c| StopAfterFile {
        signal: c.signal.clone(),
        above: c.above,
        duration: c.duration,
    });
    f.repeats = sweep.repeats.as_ref().map(|r| RepeatsFile {
        parameter: format!("{}.{}", r.component, r.variable),
        seeds: r.seeds.clone(),
    });
    f.metric = sweep
        .metrics
        .iter()
        .map(|m| MetricFile {
            name: m.name.clone(),
            signal: m.signal.clone(),
            statistic: m.statistic.name().to_owned(),
            band: m.statistic.band(),
            after: m.after.as_ref().map(|a| AfterFile {
                signal: a.signal.clone(),
                above: a.above,
            }),
        })
        .collect();
    f.factor = sweep
        .factors
        .iter()
        .map(|factor| {
            let mut out = FactorFile {
                name: factor.name.clone(),
                levels: None,
                range: None,
                count: None,
                scale: Default::default(),
                set: None,
            };
            match &factor.levels {
                Levels::List(levels) => {
                    out.levels = Some(
                        levels
                            .iter()
                            .map(|l| match *l {
                                Level::Number(x) => toml::Value::Float(x),
                                Level::Boolean(b) => toml::Value::Boolean(b),
                            })
                            .collect(),
                    );
                }
                Levels::Range {
                    low,
                    high,
                    count,
                    scale,
                } => {
                    (out.range, out.count, out.scale) = (Some([*low, *high]), *count, *scale);
                }
            }
            if !factor.is_plain() {
                out.set = Some(
                    factor
                        .targets
                        .iter()
                        .map(|t| SetFile {
                            parameter: t.name(),
                            map: Some(t.map.kind().name().to_owned()),
                            base: t.map.base(),
                        })
                        .collect(),
                );
            }
            out
        })
        .collect();
    f
}

/// `sweep` as a sweep file, `comment` (lines) at its top. A map whose base is the
/// parameter's own value ([`super::model::Map::OwnValue`]) is written without `base`.
pub fn to_toml(sweep: &Sweep, comment: &str) -> Result<String, MasterError> {
    let body = toml::to_string(&file_of(sweep))
        .map_err(|e| MasterError(format!("{}: {e}", sweep.file.display())))?;
    let mut text: String = comment
        .lines()
        .map(|c| format!("{}\n", format!("# {c}").trim_end()))
        .collect();
    text.push_str(&body);
    Ok(text)
}

#[cfg(test)]
mod tests;
