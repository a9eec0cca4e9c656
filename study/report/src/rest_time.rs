//! The variable runs' resting contact (docs/model.md §7): each variable scenario run again
//! with the robot's `contact.restTime` ten and a hundred times shorter, the report showing
//! the measured force's spread and the located onsets per value and checking every
//! statistic by docs/model.md §8's rule between the two shortest.

use super::convergence::{self, Comparison};
use super::data::{Col, Run};
use super::metrics::{ForceSource, Quantity, Row, arm_rows};
use super::paper;
use super::stats::Stats;
use super::step_study;
use super::{RestTimeRun, arm_of};
use contact_system::{Family, Scenario};
use std::fmt::Write;

/// One run of the study, loaded.
pub(crate) struct Loaded {
    pub scenario: &'static Scenario,
    pub rest_time: f64,
    pub run: Run,
}

/// Loads the runs, the scenarios in the order given, each one's from the longest
/// `restTime` to the shortest.
pub(crate) fn load(runs: &[RestTimeRun]) -> Result<Vec<Loaded>, String> {
    let mut loaded = runs
        .iter()
        .map(|r| {
            Ok(Loaded {
                scenario: r.scenario,
                rest_time: r.rest_time,
                run: Run::load(&r.csv)?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let first = |name: &str| runs.iter().position(|r| r.scenario.name == name);
    loaded.sort_by(|a, b| {
        first(a.scenario.name)
            .cmp(&first(b.scenario.name))
            .then(b.rest_time.total_cmp(&a.rest_time))
    });
    Ok(loaded)
}

/// The scenario's tool's row of the normal force ("FANDFT").
fn normal_force_row(scenario: &Scenario) -> Option<Row> {
    let arm = arm_of(scenario).ok()?;
    arm_rows(Quantity::Force, arm)
        .into_iter()
        .find(|r| r.label.ends_with("ANDFT"))
}

/// The measured normal force's standard deviation over the run (N).
fn fx_std(run: &Run) -> f64 {
    Stats::of(run.col(Col::SensorFx)).std
}

/// The onsets the robot located over the run.
fn onsets(run: &Run) -> f64 {
    run.col(Col::Onsets).last().copied().unwrap_or(0.0)
}

/// Every statistic of the shortest `restTime` run against the next shortest.
fn shortest_two(runs: &[&Loaded]) -> Option<(f64, f64, Vec<Comparison>)> {
    let [.., longer, shortest] = runs else {
        return None;
    };
    let comparisons = convergence::compare_runs(
        &shortest.run,
        &longer.run,
        shortest.scenario.tool_kind(),
        convergence::EVENT_UNDER_HALVING,
    );
    Some((longer.rest_time, shortest.rest_time, comparisons))
}

/// Writes the subsection beside the variable tables.
pub(crate) fn section(o: &mut String, loaded: &[Loaded]) {
    let _ = writeln!(
        o,
        "### The resting contact, the converged answer\n\n\
         The gated disturbance (B = 50 N, more than f_D = 10 N) throws the tip out of the \
         wall at each contact, and the controller pushes it back. Located exactly, this is \
         a sequence of bounces whose durations shrink without a lower bound (docs/model.md §7 \
         measures on variable-rigid tenfold more bounces for each tenfold shorter one, \
         each decade taking about 6 ms), so the bounces die out exponentially in time \
         rather than accumulating at a Zeno instant. Their limit is Filippov's sliding \
         solution: the \
         tip rests at δ = 0, the wall carries the controller's push, and the gated \
         disturbance does not act. That resting contact is the converged answer of these \
         runs (docs/model.md §7). The robot starts it once a bounce would last less than its \
         `contact.restTime`; that regularization is valid where the statistics are \
         converged in it, which these runs check: each variable scenario again with \
         `robot.contact.restTime` ten and a hundred times shorter.\n"
    );
    let scenarios: Vec<&'static Scenario> = {
        let mut s: Vec<&'static Scenario> = loaded.iter().map(|l| l.scenario).collect();
        s.dedup_by_key(|s| s.name);
        s
    };
    if scenarios.is_empty() {
        let _ = writeln!(o, "No `contact.restTime` run was made.\n");
        return;
    }
    let _ = writeln!(
        o,
        "| scenario | `contact.restTime` (s) | fx std over the run (N) | located onsets |\n\
         |---|---:|---:|---:|"
    );
    for l in loaded {
        let _ = writeln!(
            o,
            "| {} | {:e} | {:.3} | {:.0} |",
            l.scenario.name,
            l.rest_time,
            fx_std(&l.run),
            onsets(&l.run)
        );
    }
    o.push('\n');
    let mut verdicts = Vec::new();
    let mut outcomes = Vec::new();
    for s in &scenarios {
        let runs: Vec<&Loaded> = loaded
            .iter()
            .filter(|l| l.scenario.name == s.name)
            .collect();
        let Some((longer, shortest, comparisons)) = shortest_two(&runs) else {
            continue;
        };
        let agree = comparisons.iter().filter(|c| c.agrees()).count();
        let largest = step_study::closest_to_limit(&comparisons);
        let moved = comparisons.len() - agree;
        let std_of = |r: &Loaded| fx_std(&r.run);
        let (before, after) = (std_of(runs[runs.len() - 2]), std_of(runs[runs.len() - 1]));
        outcomes.push(if moved == 0 {
            format!("on {} every statistic is converged in it", s.name)
        } else {
            format!(
                "on {} {moved} statistics still move by more than §8 allows (fx std \
                 {before:.3} → {after:.3} N), so its tables give the values of the \
                 regularization at the scenario's `contact.restTime`, not yet the converged \
                 answer",
                s.name
            )
        });
        verdicts.push(format!(
            "{}: {agree} of {} statistics agree between {longer:e} s and {shortest:e} s \
             (the largest change: {largest})",
            s.name,
            comparisons.len()
        ));
    }
    let _ = writeln!(
        o,
        "By docs/model.md §8's rule (a statistic agrees when it differs by at most {rel} % of \
         its value or {range} % of its signal's range), between the two shortest values: \
         {}. So {}.\n",
        verdicts.join("; "),
        outcomes.join("; "),
        rel = 100.0 * convergence::RELATIVE,
        range = 100.0 * convergence::OF_RANGE,
    );
    let paper_std: Vec<String> = scenarios
        .iter()
        .filter_map(|s| {
            let row = normal_force_row(s)?;
            let printed = paper::table(Family::Variable, Quantity::Force)?.row(&row.label)?[3];
            let ours = &loaded.iter().find(|l| l.scenario.name == s.name)?.run;
            let std = |source| Stats::of(&row.signal.values(ours, source)).std;
            Some(format!(
                "{} std {printed:.4} N in the paper, {:.3} N (f) and {:.3} N (J⁻ᵀτ) here",
                row.label,
                std(ForceSource::Measured),
                std(ForceSource::Task)
            ))
        })
        .collect();
    let _ = writeln!(
        o,
        "The paper's larger force spreads in Tables IX–XII ({}) are read as an artefact of \
         a method that keeps the tip chattering rather than of the model: held inputs, a \
         fixed solver step or a dwell time bounce the tip in and out of the wall at the \
         scale of that step, and its 1 ms samples catch the chatter (docs/model.md §7 measures \
         fx std about 19.6 N, 21.6 million onsets in 22.5 s, with a 0.1 µs dwell). Here the \
         bounces are located and end in the resting contact, so the force figures below \
         (variable-force.svg, variable-force-error.svg) show a few bounces after each \
         approach and then the force the controller presses with.\n",
        paper_std.join("; ")
    );
}
