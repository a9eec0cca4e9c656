//! docs/model.md §8's convergence rule, one statistic at a time: two runs of a scenario (a run
//! and its half-step run, a master and the reference) agree on a statistic of Tables
//! V–XII when it differs by at most 1 % of its value or 0.1 % of its signal's range,
//! whichever is larger; an extreme set by a sample taken within 10 µs after a contact
//! onset or lift-off may be left out, provided that event's instant itself agrees.

use super::data::{Col, Run};
use super::metrics::{ForceSource, Quantity, Row, arm_rows};
use super::stats::{STAT_NAMES, Stats};
use cosim_engine::csv::Table;

/// Share of a statistic's value it may change by.
pub const RELATIVE: f64 = 1e-2;
/// Share of its signal's range (max − min over the run) it may change by, if larger.
pub const OF_RANGE: f64 = 1e-3;
/// A sample this soon after an event (s) is on its knife edge.
pub const KNIFE_EDGE: f64 = 10e-6;
/// How well an event's instant must agree under step halving (s).
pub const EVENT_UNDER_HALVING: f64 = 1e-6;
/// How well an event's instant must agree between two masters (s).
pub const EVENT_BETWEEN_MASTERS: f64 = 10e-6;

/// The table rows of a run, each with the force source it is computed from: the
/// positions, velocities, both forces and the torques (18 rows, 72 statistics).
pub fn rows() -> Vec<(Quantity, ForceSource)> {
    vec![
        (Quantity::Position, ForceSource::Measured),
        (Quantity::Velocity, ForceSource::Measured),
        (Quantity::Force, ForceSource::Measured),
        (Quantity::Force, ForceSource::Task),
        (Quantity::Torque, ForceSource::Measured),
    ]
}

/// A row's label in the comparisons ("TANDFE [f]").
pub fn label(row: &Row, q: Quantity, source: ForceSource) -> String {
    if q == Quantity::Force {
        format!("{} [{}]", row.label, source.tag())
    } else {
        row.label.clone()
    }
}

/// An extreme left out: the sample that sets it and the event just before it.
#[derive(Clone, Debug, PartialEq)]
pub struct KnifeEdge {
    /// The time of the sample that sets the extreme (s).
    pub sample: f64,
    /// The event instants before it in the two runs (s), `base` first.
    pub events: (f64, f64),
    /// Whether the event is an onset (else a lift-off).
    pub onset: bool,
}

/// One statistic of two runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    pub label: String,
    /// 0 max, 1 min, 2 mean, 3 std ([`STAT_NAMES`]).
    pub stat: usize,
    pub base: f64,
    pub other: f64,
    /// The largest difference the rule allows.
    pub allowed: f64,
    /// Set when the statistic is a knife-edge extreme left out.
    pub left_out: Option<KnifeEdge>,
}

impl Comparison {
    pub fn difference(&self) -> f64 {
        self.other - self.base
    }

    /// Whether the two agree (or the statistic is left out).
    pub fn agrees(&self) -> bool {
        self.left_out.is_some() || self.difference().abs() <= self.allowed
    }

    /// The difference as a share of what is allowed (1 = the limit).
    pub fn share_of_allowed(&self) -> f64 {
        if self.allowed > 0.0 {
            self.difference().abs() / self.allowed
        } else if self.difference() == 0.0 {
            0.0
        } else {
            f64::INFINITY
        }
    }

    pub fn stat_name(&self) -> &'static str {
        STAT_NAMES[self.stat]
    }
}

/// The event of `run` (onset or lift-off) that the sample `i` is taken within
/// [`KNIFE_EDGE`] after: (its instant, whether it is an onset).
fn knife_edge(run: &Run, i: usize) -> Option<(f64, bool)> {
    let t = run.time[i];
    let near = |count: Col, instant: Col| {
        let at = run.col(instant)[i];
        (run.col(count)[i] > 0.0 && (0.0..KNIFE_EDGE).contains(&(t - at))).then_some(at)
    };
    near(Col::Onsets, Col::LastOnset)
        .map(|at| (at, true))
        .or_else(|| near(Col::LiftOffs, Col::LastLiftOff).map(|at| (at, false)))
}

fn arg(values: &[f64], max: bool) -> usize {
    let mut best = 0;
    for (i, &v) in values.iter().enumerate() {
        if (max && v > values[best]) || (!max && v < values[best]) {
            best = i;
        }
    }
    best
}

/// The knife edge of an extreme: the sample setting it in either run is taken right
/// after an event whose instant the two runs agree on to `event_tolerance`.
fn left_out(
    base: &Run,
    other: &Run,
    values: (&[f64], &[f64]),
    max: bool,
    event_tolerance: f64,
) -> Option<KnifeEdge> {
    for (run, series, is_base) in [(base, values.0, true), (other, values.1, false)] {
        let i = arg(series, max);
        let Some((at, onset)) = knife_edge(run, i) else {
            continue;
        };
        // The same event in the other run: the latest of its kind before the sample.
        let twin = if is_base { other } else { base };
        let Some(j) = twin.time.iter().position(|&t| t >= run.time[i]) else {
            continue;
        };
        let (count, instant) = if onset {
            (Col::Onsets, Col::LastOnset)
        } else {
            (Col::LiftOffs, Col::LastLiftOff)
        };
        let candidates = [j, j + 1]
            .into_iter()
            .filter(|&k| k < twin.len() && twin.col(count)[k] > 0.0)
            .map(|k| twin.col(instant)[k]);
        for other_at in candidates {
            if (other_at - at).abs() <= event_tolerance {
                let events = if is_base {
                    (at, other_at)
                } else {
                    (other_at, at)
                };
                return Some(KnifeEdge {
                    sample: run.time[i],
                    events,
                    onset,
                });
            }
        }
    }
    None
}

/// Every statistic of the arm `tool_kind`'s rows in `base` against `other`, with the
/// knife-edge extremes left out where the events agree to `event_tolerance`.
pub(crate) fn compare_runs(
    base: &Run,
    other: &Run,
    tool_kind: i32,
    event_tolerance: f64,
) -> Vec<Comparison> {
    let arm = usize::try_from(tool_kind).unwrap_or(0);
    let mut out = Vec::new();
    for (q, source) in rows() {
        for row in arm_rows(q, arm) {
            let a = row.signal.values(base, source);
            let b = row.signal.values(other, source);
            let (sa, sb) = (Stats::of(&a), Stats::of(&b));
            let floor = OF_RANGE * sa.range();
            let name = label(&row, q, source);
            for stat in 0..4 {
                let (x, y) = (sa.as_array()[stat], sb.as_array()[stat]);
                let edge = (stat < 2)
                    .then(|| left_out(base, other, (&a, &b), stat == 0, event_tolerance))
                    .flatten();
                out.push(Comparison {
                    label: name.clone(),
                    stat,
                    base: x,
                    other: y,
                    allowed: (RELATIVE * x.abs()).max(floor),
                    left_out: edge,
                });
            }
        }
    }
    out
}

/// [`compare_runs`] of two result tables (a master's CSVs or a reference table).
pub fn compare(
    base: Table,
    other: Table,
    tool_kind: i32,
    event_tolerance: f64,
) -> Result<Vec<Comparison>, String> {
    let base = Run::from_table(base, "the base run")?;
    let other = Run::from_table(other, "the other run")?;
    if base.len() != other.len() {
        return Err(format!(
            "the runs have {} and {} samples",
            base.len(),
            other.len()
        ));
    }
    Ok(compare_runs(&base, &other, tool_kind, event_tolerance))
}

/// The mean and standard deviation of every signal of the arm's rows in `base` against
/// `other` (the comparison of the variable runs, whose extremes are those of single
/// bounces), each with the relative difference |other − base| / |base|.
pub fn moments(
    base: Table,
    other: Table,
    tool_kind: i32,
) -> Result<Vec<(Comparison, f64)>, String> {
    Ok(compare(base, other, tool_kind, 0.0)?
        .into_iter()
        .filter(|c| c.stat >= 2)
        .map(|c| {
            let relative = if c.base != 0.0 {
                c.difference().abs() / c.base.abs()
            } else {
                c.difference().abs()
            };
            (c, relative)
        })
        .collect())
}
