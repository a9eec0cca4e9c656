//! The paper's tables and figures from the scenario CSVs.
//!
//! [`write_report`] reads one CSV per scenario (the master's result format: a header of
//! double-quoted `<component>.<variable>` names after `time`, one row per output
//! interval), computes the statistics of the paper's Tables V–XIII over the 1 ms
//! samples (MODEL.md §8), puts the paper's printed values beside ours, compares each run
//! with the same run at half the communication step, and draws the paper's Figs. 3–18
//! as SVG. Everything it writes goes to `report.md` and `figures/*.svg`.

mod converged;
pub mod convergence;
pub(crate) mod data;
mod discussion;
mod facts;
mod figures;
mod markdown;
pub(crate) mod metrics;
mod paper;
pub(crate) mod stats;
mod step_study;
mod svg;
#[cfg(test)]
mod testdata;
#[cfg(test)]
mod tests;

use contact_system::{Family, Scenario};
use std::path::{Path, PathBuf};

pub use converged::{HuntCrossleyRuns, hunt_crossley, hunt_crossley_scenario};
pub use stats::Stats;

/// One scenario's results.
pub struct ScenarioResult {
    pub scenario: &'static Scenario,
    /// Communication step of the run (s); the halved run used half of it.
    pub step: f64,
    pub csv: PathBuf,
    /// The same run at half the communication step, when available.
    pub halved_csv: Option<PathBuf>,
}

/// What the report is made from.
pub struct ReportInputs {
    /// Output interval of the CSVs (s).
    pub output_interval: f64,
    pub results: Vec<ScenarioResult>,
    /// Wall-clock time of all the runs (s).
    pub wall_seconds: f64,
    /// fixed-rigid with a Hunt–Crossley wall, with the interface models and held.
    pub hunt_crossley: Option<HuntCrossleyRuns>,
}

/// A scenario's run, loaded.
pub(crate) struct Loaded {
    pub scenario: &'static Scenario,
    pub step: f64,
    pub csv: PathBuf,
    pub run: data::Run,
    pub facts: facts::Facts,
    pub halved: Option<(PathBuf, data::Run)>,
}

/// The three runs of one family, indexed by tool kind.
pub(crate) struct FamilyData<'a> {
    pub family: Family,
    pub runs: [Option<&'a Loaded>; 3],
}

impl FamilyData<'_> {
    fn new(family: Family, loaded: &[Loaded]) -> FamilyData<'_> {
        let mut runs = [None, None, None];
        for l in loaded.iter().filter(|l| l.scenario.family == family) {
            if let Some(slot) = usize::try_from(l.scenario.tool_kind())
                .ok()
                .and_then(|k| runs.get_mut(k))
            {
                *slot = Some(l);
            }
        }
        FamilyData { family, runs }
    }

    fn any(&self) -> bool {
        self.runs.iter().any(Option::is_some)
    }

    /// The run a row is computed from: its arm's, or for the common desired rows the
    /// first available.
    fn run_for(&self, row: &metrics::Row) -> Option<&Loaded> {
        match row.arm {
            Some(arm) => self.runs[arm],
            None => self.runs.iter().flatten().next().copied(),
        }
    }

    fn stats(&self, row: &metrics::Row, source: metrics::ForceSource) -> Option<Stats> {
        self.run_for(row)
            .map(|l| Stats::of(&row.signal.values(&l.run, source)))
    }
}

pub(crate) const FAMILIES: [Family; 3] = [
    Family::Fixed,
    Family::Variable,
    Family::VariablePublishedGains,
];

pub(crate) fn family_slug(family: Family) -> &'static str {
    match family {
        Family::Fixed => "fixed",
        Family::Variable => "variable",
        Family::VariablePublishedGains => "variable-published-gains",
    }
}

pub(crate) fn family_title(family: Family) -> &'static str {
    match family {
        Family::Fixed => "fixed environment",
        Family::Variable => "variable environment",
        Family::VariablePublishedGains => "variable environment, published variable-case gains",
    }
}

/// Writes `report.md` and `figures/*.svg` into `out_dir` (created if needed) and
/// returns the paths written.
pub fn write_report(out_dir: &Path, inputs: &ReportInputs) -> Result<Vec<PathBuf>, String> {
    // Reading back the CSVs (about 130 MB for the paper's runs) is most of the report's
    // time: one thread per run file, joined in order.
    let loads: Vec<Result<(data::Run, Option<data::Run>), String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = inputs
            .results
            .iter()
            .map(|r| {
                scope.spawn(move || {
                    let run = data::Run::load(&r.csv)?;
                    let halved = r
                        .halved_csv
                        .as_ref()
                        .map(|p| data::Run::load(p))
                        .transpose()?;
                    Ok((run, halved))
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("reading a result file panicked".to_owned()))
            })
            .collect()
    });
    let mut loaded = Vec::with_capacity(inputs.results.len());
    for (r, load) in inputs.results.iter().zip(loads) {
        let (run, halved) = load?;
        loaded.push(Loaded {
            scenario: r.scenario,
            step: r.step,
            csv: r.csv.clone(),
            facts: facts::Facts::of(&run),
            run,
            halved: r.halved_csv.clone().zip(halved),
        });
    }
    let figure_dir = out_dir.join("figures");
    std::fs::create_dir_all(&figure_dir)
        .map_err(|e| format!("cannot create {}: {e}", figure_dir.display()))?;
    let mut written = Vec::new();
    let mut figure_list = Vec::new();
    for family in FAMILIES {
        let fd = FamilyData::new(family, &loaded);
        if !fd.any() {
            continue;
        }
        let runs = figures::FamilyRuns {
            slug: family_slug(family),
            title: family_title(family),
            first_paper_figure: match family {
                Family::Fixed => Some(3),
                Family::Variable => Some(11),
                Family::VariablePublishedGains => None,
            },
            runs: fd.runs.map(|l| l.map(|l| &l.run)),
        };
        let mut list = Vec::new();
        for (file, title, figure) in figures::figures(&runs) {
            let path = figure_dir.join(&file);
            std::fs::write(&path, svg::render(&figure))
                .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
            written.push(path);
            list.push((format!("figures/{file}"), title));
        }
        figure_list.push((family, list));
    }
    let references = converged::References::compute(&loaded, inputs.hunt_crossley.as_ref())?;
    if let Some(figure) = converged::hunt_crossley_figure(&references) {
        let path = figure_dir.join("hunt-crossley.svg");
        std::fs::write(&path, svg::render(&figure))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        written.push(path);
    }
    let text = markdown::report(inputs, &loaded, &references, &figure_list, out_dir);
    let path = out_dir.join("report.md");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    written.insert(0, path);
    Ok(written)
}
