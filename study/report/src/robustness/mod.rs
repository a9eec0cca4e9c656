//! The robustness study's report (`cosim robustness`): from the sweeps' runs, given as
//! data by the master, the figures (each metric against each factor, one line per tool;
//! stability maps over two factors of the Latin hypercube) and `report.md` with a
//! paragraph per factor generated from the numbers. Like the paper's report, it runs
//! nothing.

mod claim;
mod figures;
mod summary;
mod text;

use std::path::Path;

/// The tools, in the order of every `[_; 3]` of the study.
pub const TOOLS: [&str; 3] = ["rigid", "spring", "spring-damper"];

/// How a factor's level is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Display {
    /// A relative error, shown in % (0.2 → +20 %).
    Percent,
    /// A ratio, shown as ×0.1.
    Ratio,
    /// Metres, shown in mm.
    Millimetre,
    /// Seconds, shown in ms.
    Millisecond,
    /// Newtons.
    Newton,
}

impl Display {
    /// `level` as the report writes it.
    pub fn show(self, level: f64) -> String {
        let trim = |s: String| {
            if s.contains('.') {
                s.trim_end_matches('0').trim_end_matches('.').to_owned()
            } else {
                s
            }
        };
        match self {
            Display::Percent => match (level * 100.0).round() as i64 {
                0 => "0 %".to_owned(),
                p => format!("{p:+} %"),
            },
            Display::Ratio => format!("×{}", trim(format!("{level:.3}"))),
            Display::Millimetre => format!("{} mm", trim(format!("{:.2}", level * 1e3))),
            Display::Millisecond => format!("{} ms", trim(format!("{:.2}", level * 1e3))),
            Display::Newton => format!("{} N", trim(format!("{level:.2}"))),
        }
    }

    /// The value on a figure's axis (ms for ms, mm for mm, % for %).
    pub fn axis_value(self, level: f64) -> f64 {
        match self {
            Display::Percent => level * 100.0,
            Display::Millimetre | Display::Millisecond => level * 1e3,
            Display::Ratio | Display::Newton => level,
        }
    }
}

/// A factor of the study.
#[derive(Clone, Debug, PartialEq)]
pub struct Factor {
    pub key: String,
    pub title: String,
    /// What the level is (an axis label).
    pub axis: String,
    pub display: Display,
    /// Levels spaced in the logarithm (a figure then puts the level on a log axis).
    pub log: bool,
    /// What each level sets, in words (`controller.kEnv = level × environment.wall.k`).
    pub sets: Vec<String>,
    /// The level without the imperfection (the baseline run's).
    pub neutral: f64,
    /// Why the factor changes no run by construction (the model's own statement), if it
    /// does not: the report states it as the factor's finding and checks the runs.
    pub by_construction: Option<String>,
}

/// A metric of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Its column in the tables (`force_error_std`).
    pub name: String,
    pub label: String,
    pub unit: String,
}

/// An environment: a family of scenarios, one per tool.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    pub key: String,
    pub title: String,
    pub scenarios: [String; 3],
    /// The stop time of its runs (with a contact window, the longest a run lasts), and the
    /// scenarios' own.
    pub stop: f64,
    pub scenario_stop: f64,
    /// Each run lasts from its first contact for a window, up to `stop`; None: every run
    /// lasts to `stop`.
    pub window: Option<Window>,
}

/// The contact window of an environment's runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    /// How long a run lasts after its first contact (s): the baseline's contact time.
    pub duration: f64,
    /// The rigid baseline's first contact (s), which with its stop time gives `duration`.
    pub baseline_contact: f64,
    /// Why the longest stop is what it is, in words.
    pub longest: String,
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Status {
    Completed,
    /// An FMU failed during the steps, at this time.
    Diverged(f64),
    /// The run could not start.
    Failed,
}

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    pub point: usize,
    /// One level per factor of its sweep.
    pub levels: Vec<f64>,
    /// One value per metric of the study (NaN if the run did not complete or the metric
    /// is undefined, e.g. no contact).
    pub metrics: Vec<f64>,
    pub status: Status,
    /// With a contact window, the instant the tip first touched the wall (None: it never
    /// did before the run ended); without one, None.
    pub first_contact: Option<f64>,
}

/// The runs of one sweep: one tool in one environment.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    pub environment: usize,
    pub tool: usize,
    /// Indices into [`Study::factors`]: one for a one-factor sweep, all for the hypercube.
    pub factors: Vec<usize>,
    /// Its table's file name.
    pub table: String,
    pub runs: Vec<Run>,
}

/// A scenario run without imperfections.
#[derive(Clone, Debug, PartialEq)]
pub struct Baseline {
    pub environment: usize,
    pub tool: usize,
    pub metrics: Vec<f64>,
    pub status: Status,
    /// The static torque needs found from it (output, N·m).
    pub needs: Vec<(String, f64)>,
}

/// Everything the report is made from.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    pub factors: Vec<Factor>,
    pub metrics: Vec<Metric>,
    pub environments: Vec<Environment>,
    pub baselines: Vec<Baseline>,
    /// One factor at a time.
    pub sweeps: Vec<Sweep>,
    /// The Latin hypercube over all factors, per tool.
    pub hypercube: Vec<Sweep>,
    /// The communication step (s).
    pub step: f64,
    /// The hypercube's points and seed.
    pub points: usize,
    pub seed: u64,
    /// The noise factor's seeds, if it was run.
    pub noise_seeds: Vec<i64>,
    /// The command that reproduces the study.
    pub command: String,
    pub quick: bool,
    /// The sweep runs' own wall times, summed (s): what the tables say, whichever start
    /// of the command ran them.
    pub run_seconds: f64,
    /// Wall time of the command that writes the report (s).
    pub wall_seconds: f64,
}

impl Study {
    /// The one-factor sweeps of factor `f` in environment `e` (one per tool).
    pub fn one_factor_sweeps(&self, f: usize, e: usize) -> Vec<&Sweep> {
        self.sweeps
            .iter()
            .filter(|s| s.factors == [f] && s.environment == e)
            .collect()
    }

    /// The Latin-hypercube sweeps in environment `e` (one per tool).
    pub fn hypercube_sweeps(&self, e: usize) -> Vec<&Sweep> {
        self.hypercube
            .iter()
            .filter(|s| s.environment == e)
            .collect()
    }
}

/// The metrics every factor's figure shows (by [`Metric::name`]), then the diverged
/// fraction.
pub const FIGURE_METRICS: [&str; 3] =
    ["force_error_std", "peak_impact_force", "position_error_std"];

/// Writes `report.md` and `figures/*.svg` into `out`; returns the files written.
pub fn write(out: &Path, study: &Study) -> std::io::Result<Vec<std::path::PathBuf>> {
    let figures_dir = out.join("figures");
    std::fs::create_dir_all(&figures_dir)?;
    let mut written = Vec::new();
    let mut figure_files = Vec::new();
    for (name, title, figure) in figures::all(study) {
        let path = figures_dir.join(&name);
        std::fs::write(&path, super::svg::render(&figure))?;
        figure_files.push((name, title));
        written.push(path);
    }
    let report = out.join("report.md");
    std::fs::write(&report, text::report(study, &figure_files))?;
    written.push(report);
    Ok(written)
}

#[cfg(test)]
mod tests;
