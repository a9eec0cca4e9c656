//! The paper's tables and figures from the scenario CSVs.
//!
//! [`write_report`] reads one CSV per scenario (the master's result format, [`Table`]: a
//! header of double-quoted `<component>.<variable>` names after `time`, one row per
//! output interval), computes the statistics of the paper's Tables V–XIII over the 1 ms
//! samples (docs/model.md §8), puts the paper's printed values beside ours, compares each run
//! with the same run at half the communication step and with its converged reference,
//! and draws the paper's Figs. 3–18 as SVG. Everything it writes goes to `report.md` and
//! `figures/*.svg`.
//!
//! Runs are keyed by scenario name. The paper's tables have one column per tool in each
//! environment; which scenario fills a cell is derived from the scenario itself, and two
//! scenarios for one cell are an error, not one silently replacing the other.
//!
//! # Where the runs happen
//!
//! This crate runs no simulation and does not depend on the master (`cosim`): the master's
//! `paper` command runs the scenarios and calls [`write_report`], so the dependency goes
//! one way only. The report takes the runs as data, the CSV files the master wrote. The
//! one thing it needs beyond them, the converged reference of each run it compares
//! (the loop as one ODE, docs/model.md §8), is run by the master too: the report asks a
//! [`ReferenceRunner`] for each reference, giving the scenario and the stop time it read
//! off the run's CSV, and the master answers with `cosim::reference`. The report decides
//! which runs are compared and for how long; the runner only runs.

mod converged;
pub mod convergence;
pub(crate) mod data;
mod discussion;
mod facts;
mod figures;
mod markdown;
pub(crate) mod metrics;
mod paper;
mod rest_time;
pub mod robustness;
pub(crate) mod stats;
mod step_study;
mod svg;
#[cfg(test)]
mod tests;
mod wording;

use contact_system::{Family, Scenario};
use std::path::{Path, PathBuf};

pub use converged::{HuntCrossleyRuns, ReferenceWall, hunt_crossley_scenario};
pub use cosim_engine::csv::Table;
pub use stats::Stats;
/// The figure check: what makes an SVG figure hard to read (overlapping or clipped
/// text, a log axis without two labelled decades), for the tests of every figure the
/// commands write.
pub use svg::check as figure_check;

/// What runs the converged references the report compares runs with (docs/model.md §8).
///
/// The master's in-process ODE answers it; the report cannot run it itself without
/// depending on the master, which depends on the report.
pub trait ReferenceRunner: Sync {
    /// The reference of `scenario` with `wall`, from 0 to `stop`, sampled every 1 ms in
    /// the columns of a master's result file.
    fn run(
        &self,
        scenario: &'static Scenario,
        wall: ReferenceWall,
        stop: f64,
    ) -> Result<Table, String>;

    /// The error tolerance the references are computed to, as the report states it.
    fn tolerance(&self) -> f64;
}

/// One scenario's results.
pub struct ScenarioResult {
    pub scenario: &'static Scenario,
    /// Communication step of the run (s); the halved run used half of it.
    pub step: f64,
    pub csv: PathBuf,
    /// The same run at half the communication step, when available.
    pub halved_csv: Option<PathBuf>,
}

/// A variable scenario's run at one `robot.contact.restTime` (the resting contact's
/// regularization, docs/model.md §7); the study includes the scenario's own run.
pub struct RestTimeRun {
    pub scenario: &'static Scenario,
    /// The run's `robot.contact.restTime` (s).
    pub rest_time: f64,
    pub csv: PathBuf,
}

/// What the report is made from.
pub struct ReportInputs<'a> {
    /// Output interval of the CSVs (s).
    pub output_interval: f64,
    pub results: Vec<ScenarioResult>,
    /// Wall-clock time of all the runs (s).
    pub wall_seconds: f64,
    /// fixed-rigid with a Hunt–Crossley wall, with the interface models and held.
    pub hunt_crossley: Option<HuntCrossleyRuns>,
    /// The variable scenarios at several `contact.restTime` values (none: no study).
    pub rest_time: Vec<RestTimeRun>,
    /// Runs the converged references.
    pub references: &'a dyn ReferenceRunner,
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

/// The column of the paper's tables a scenario's run fills: its tool (0 rigid, 1 spring,
/// 2 spring-damper, as [`metrics::ARM_NAMES`]).
fn arm_of(scenario: &Scenario) -> Result<usize, String> {
    usize::try_from(scenario.tool_kind())
        .ok()
        .filter(|&arm| arm < metrics::ARM_NAMES.len())
        .ok_or_else(|| {
            format!(
                "scenario {}: tool kind {} has no column in the paper's tables",
                scenario.name,
                scenario.tool_kind()
            )
        })
}

/// The row of [`FAMILIES`] a family is.
fn family_index(family: Family) -> usize {
    match family {
        Family::Fixed => 0,
        Family::Variable => 1,
        Family::VariablePublishedGains => 2,
    }
}

/// Which scenario fills each (family, tool) cell of the paper's tables, by name, derived
/// from the scenarios themselves.
#[derive(Debug)]
pub(crate) struct Grid {
    cells: [[Option<&'static str>; 3]; 3],
}

impl Grid {
    /// The grid of `scenarios`; an error for a name given twice or for two scenarios that
    /// fill one cell, which the report would otherwise have to choose between.
    pub fn of<'s>(scenarios: impl IntoIterator<Item = &'s Scenario>) -> Result<Grid, String> {
        let mut names: Vec<&'static str> = Vec::new();
        let mut cells = [[None; 3]; 3];
        for s in scenarios {
            if names.contains(&s.name) {
                return Err(format!("scenario {} is given twice", s.name));
            }
            names.push(s.name);
            let cell = &mut cells[family_index(s.family)][arm_of(s)?];
            if let Some(other) = cell {
                return Err(format!(
                    "scenarios {other} and {} are both the {} run of the {}: the \
                     paper's tables have one column for each tool",
                    s.name,
                    metrics::ARM_NAMES[arm_of(s)?],
                    family_title(s.family),
                ));
            }
            *cell = Some(s.name);
        }
        Ok(Grid { cells })
    }

    /// The names filling `family`'s row, by tool.
    fn row(&self, family: Family) -> [Option<&'static str>; 3] {
        self.cells[family_index(family)]
    }
}

/// The runs of one family, by tool, each found by the name its cell of the [`Grid`] holds.
pub(crate) struct FamilyData<'a> {
    pub family: Family,
    pub runs: [Option<&'a Loaded>; 3],
}

impl FamilyData<'_> {
    fn new<'a>(family: Family, grid: &Grid, loaded: &'a [Loaded]) -> FamilyData<'a> {
        let runs = grid
            .row(family)
            .map(|name| name.and_then(|n| loaded.iter().find(|l| l.scenario.name == n)));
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

/// The loaded runs, keyed by scenario name, with the grid of the paper's tables over them.
pub(crate) struct Runs<'a> {
    pub all: &'a [Loaded],
    grid: Grid,
}

impl<'a> Runs<'a> {
    /// `family`'s runs, by tool.
    pub fn family(&self, family: Family) -> FamilyData<'a> {
        FamilyData::new(family, &self.grid, self.all)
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
    // Before reading anything: two runs for one cell of the tables is the caller's error.
    let grid = Grid::of(inputs.results.iter().map(|r| r.scenario))?;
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
    let runs = Runs { all: &loaded, grid };
    let figure_dir = out_dir.join("figures");
    std::fs::create_dir_all(&figure_dir)
        .map_err(|e| format!("cannot create {}: {e}", figure_dir.display()))?;
    let mut written = Vec::new();
    let mut figure_list = Vec::new();
    for family in FAMILIES {
        let fd = runs.family(family);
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
            regulation: family == Family::Variable,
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
    let references =
        converged::References::compute(&loaded, inputs.hunt_crossley.as_ref(), inputs.references)?;
    if let Some(figure) = converged::hunt_crossley_figure(&references) {
        let path = figure_dir.join("hunt-crossley.svg");
        std::fs::write(&path, svg::render(&figure))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        written.push(path);
    }
    let rest_times = rest_time::load(&inputs.rest_time)?;
    let text = markdown::report(
        inputs,
        &runs,
        &references,
        &rest_times,
        &figure_list,
        out_dir,
    );
    let path = out_dir.join("report.md");
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    written.insert(0, path);
    Ok(written)
}
