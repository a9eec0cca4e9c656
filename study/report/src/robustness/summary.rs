//! The numbers the figures and the text are made from: per level of a one-factor sweep,
//! the median of each metric over its completed runs and the share of runs that diverged;
//! paired comparisons of two tools.

use super::{Environment, Run, Status, Study, Sweep};

/// One level of a one-factor sweep (its runs over the noise seeds, if any).
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    pub level: f64,
    pub runs: usize,
    pub diverged: usize,
    pub failed: usize,
    /// Per metric: the median over the completed runs with a finite value (NaN if none).
    pub medians: Vec<f64>,
}

impl Level {
    /// The fraction of its runs that diverged.
    pub fn diverged_fraction(&self) -> f64 {
        self.diverged as f64 / self.runs.max(1) as f64
    }
}

/// The median of the finite values (NaN if none).
pub fn median(values: impl Iterator<Item = f64>) -> f64 {
    let mut v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The levels of a one-factor sweep, ascending.
pub fn levels(sweep: &Sweep, metrics: usize) -> Vec<Level> {
    let mut values: Vec<f64> = sweep.runs.iter().map(|r| r.levels[0]).collect();
    values.sort_by(f64::total_cmp);
    values.dedup();
    values
        .into_iter()
        .map(|level| {
            let runs: Vec<&Run> = sweep.runs.iter().filter(|r| r.levels[0] == level).collect();
            let completed = || runs.iter().filter(|r| r.status == Status::Completed);
            Level {
                level,
                runs: runs.len(),
                diverged: runs
                    .iter()
                    .filter(|r| matches!(r.status, Status::Diverged(_)))
                    .count(),
                failed: runs.iter().filter(|r| r.status == Status::Failed).count(),
                medians: (0..metrics)
                    .map(|m| median(completed().map(|r| r.metrics[m])))
                    .collect(),
            }
        })
        .collect()
}

/// Two tools' runs of the same points (the hypercube's), by point and seed order.
pub fn paired<'a>(a: &'a Sweep, b: &'a Sweep) -> Vec<(&'a Run, &'a Run)> {
    a.runs
        .iter()
        .filter_map(|r| {
            b.runs
                .iter()
                .find(|s| s.point == r.point && s.levels == r.levels)
                .map(|s| (r, s))
        })
        .collect()
}

/// Whether a completed run never touched the wall: with a contact window, it has no first
/// contact; without one, its peak impact force (metric `peak`) is not above 0.
pub fn never_reached(environment: &Environment, peak: usize, run: &Run) -> bool {
    run.status == Status::Completed
        && match environment.window {
            Some(_) => run.first_contact.is_none(),
            None => run.metrics.get(peak).is_some_and(|&p| p <= 0.0),
        }
}

/// Whether a run touched the wall: it has a first contact (with a contact window), or a
/// peak impact force above 0.
pub fn reached(environment: &Environment, peak: usize, run: &Run) -> bool {
    match environment.window {
        Some(_) => run.first_contact.is_some(),
        None => run.metrics.get(peak).is_some_and(|&p| p > 0.0),
    }
}

/// The points of a hypercube at which every tool's run (`sweeps`, one per tool) touched
/// the wall.
pub fn reaching_all(environment: &Environment, peak: usize, sweeps: &[&Sweep]) -> Vec<usize> {
    let touched = |s: &Sweep| -> Vec<usize> {
        s.runs
            .iter()
            .filter(|r| reached(environment, peak, r))
            .map(|r| r.point)
            .collect()
    };
    let Some((first, others)) = sweeps.split_first() else {
        return Vec::new();
    };
    let others: Vec<Vec<usize>> = others.iter().map(|s| touched(s)).collect();
    touched(first)
        .into_iter()
        .filter(|p| others.iter().all(|o| o.contains(p)))
        .collect()
}

/// A compliant tool's metric within ±10 % of the rigid tool's counts as "no difference";
/// below that band the passive DOF helps, above it it hurts.
pub const SAME_BAND: f64 = 0.10;

/// A number to three significant digits, trailing zeros dropped.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return "NaN".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor();
    if !(-3.0..6.0).contains(&magnitude) {
        return format!("{x:.2e}");
    }
    let decimals = (2.0 - magnitude).max(0.0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        s
    }
}

/// Whether every level of every tool has every metric's median within [`SAME_BAND`] of
/// the tool's baseline (both NaN counts as the same: no contact either way) and no run
/// diverged or failed.
pub(super) fn no_effect(
    study: &Study,
    environment: usize,
    per_tool: &[(usize, Vec<Level>)],
) -> bool {
    within(study, environment, per_tool, SAME_BAND)
}

/// Whether every level of every tool has every metric's median within `band` (relative)
/// of the tool's baseline, and no run diverged or failed; a band of 0 asks for identical
/// medians.
pub(super) fn within(
    study: &Study,
    environment: usize,
    per_tool: &[(usize, Vec<Level>)],
    band: f64,
) -> bool {
    per_tool.iter().all(|(tool, levels)| {
        let Some(base) = study
            .baselines
            .iter()
            .find(|b| b.environment == environment && b.tool == *tool)
        else {
            return false;
        };
        levels.iter().all(|l| {
            l.diverged == 0
                && l.failed == 0
                && l.medians.iter().zip(&base.metrics).all(|(&m, &b)| {
                    (m.is_nan() && b.is_nan())
                        || (m == b)
                        || (b != 0.0 && ((m / b) - 1.0).abs() <= band)
                })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(point: usize, level: f64, m: f64, status: Status) -> Run {
        Run {
            point,
            levels: vec![level],
            metrics: vec![m],
            status,
            first_contact: None,
        }
    }

    #[test]
    fn levels_take_medians_of_completed_runs_and_count_divergences() {
        let s = Sweep {
            environment: 0,
            tool: 0,
            factors: vec![0],
            table: "t.csv".into(),
            runs: vec![
                run(1, 2.0, 5.0, Status::Completed),
                run(0, 1.0, 1.0, Status::Completed),
                run(0, 1.0, 3.0, Status::Completed),
                run(0, 1.0, f64::NAN, Status::Diverged(0.5)),
                run(1, 2.0, 7.0, Status::Failed),
            ],
        };
        let l = levels(&s, 1);
        assert_eq!(l.len(), 2);
        assert_eq!((l[0].level, l[0].runs, l[0].diverged), (1.0, 3, 1));
        assert_eq!(l[0].medians, vec![2.0]);
        assert_eq!((l[1].failed, l[1].medians[0]), (1, 5.0));
        assert!((l[0].diverged_fraction() - 1.0 / 3.0).abs() < 1e-15);
        assert!(median([f64::NAN].into_iter()).is_nan());
    }
}
