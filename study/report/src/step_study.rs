//! The report's communication-step study: each run against the same run at half the
//! step, statistic by statistic, by docs/model.md §8's rule.

use super::convergence::{self, Comparison, KnifeEdge};
use super::data::{Col, Run};
use super::stats::{STAT_NAMES, fmt_value};
use super::wording::capitalize;
use super::{FAMILIES, Loaded, family_title};
use contact_system::Family;
use std::fmt::Write;

/// "h = 1e-3 s for the fixed environment runs; …" from the runs' steps.
pub(super) fn steps_text(loaded: &[Loaded]) -> String {
    let mut parts: Vec<String> = Vec::new();
    for family in FAMILIES {
        let runs: Vec<&Loaded> = loaded
            .iter()
            .filter(|l| l.scenario.family == family)
            .collect();
        let Some(first) = runs.first() else {
            continue;
        };
        let text = if runs.iter().all(|l| l.step == first.step) {
            format!("h = {:e} s", first.step)
        } else {
            // Group the runs by step, in the order the steps first appear.
            let mut groups: Vec<(f64, Vec<&str>)> = Vec::new();
            for l in &runs {
                match groups.iter_mut().find(|(h, _)| *h == l.step) {
                    Some((_, names)) => names.push(l.scenario.name),
                    None => groups.push((l.step, vec![l.scenario.name])),
                }
            }
            let list: Vec<String> = groups
                .iter()
                .map(|(h, names)| format!("{h:e} s ({})", names.join(", ")))
                .collect();
            format!("h = {}", list.join(", "))
        };
        parts.push(format!("{text} for the {} runs", family_title(family)));
    }
    parts.join("; ")
}

/// The statistic of `comparisons` closest to its limit (left-out ones aside), as
/// "TANDFE [f] max: 10.1 against 10.2 (40 % of the allowed difference)".
pub(super) fn closest_to_limit(comparisons: &[Comparison]) -> String {
    comparisons
        .iter()
        .filter(|c| c.left_out.is_none())
        .max_by(|a, b| a.share_of_allowed().total_cmp(&b.share_of_allowed()))
        .map(|w| {
            format!(
                "{} {}: {} against {} ({:.0} % of the allowed difference)",
                w.label,
                w.stat_name().to_lowercase(),
                fmt_value(w.other),
                fmt_value(w.base),
                100.0 * w.share_of_allowed()
            )
        })
        .unwrap_or_else(|| "—".to_owned())
}

/// The statistics left out as knife edges, each with its sample and event instants;
/// `names` are what the two runs are called ("h", "h/2").
pub(super) fn left_out_list(comparisons: &[Comparison], names: (&str, &str)) -> String {
    // One entry per knife edge, the statistics it sets listed together.
    let mut edges: Vec<(&KnifeEdge, Vec<String>)> = Vec::new();
    for c in comparisons {
        let Some(e) = c.left_out.as_ref() else {
            continue;
        };
        let name = format!("{} {}", c.label, c.stat_name().to_lowercase());
        match edges.iter_mut().find(|(k, _)| *k == e) {
            Some((_, names)) => names.push(name),
            None => edges.push((e, vec![name])),
        }
    }
    if edges.is_empty() {
        return "none".to_owned();
    }
    edges
        .iter()
        .map(|(e, stats)| {
            format!(
                "{}, set by the sample at {} s, {:.2} µs after the {} at {:.8} s at {} and \
                 {:.8} s at {}",
                stats.join(", "),
                e.sample,
                1e6 * (e.sample - e.events.0.max(e.events.1)),
                if e.onset { "onset" } else { "lift-off" },
                e.events.0,
                names.0,
                e.events.1,
                names.1
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The first located contact onset of a run, if it touches the wall.
pub(super) fn first_onset(run: &Run) -> Option<f64> {
    let last = run.len().checked_sub(1)?;
    (run.col(Col::Onsets)[last] > 0.0).then(|| run.col(Col::FirstOnset)[last])
}

/// The contact events a run located: (onsets, lift-offs).
pub(super) fn event_counts(run: &Run) -> (f64, f64) {
    let last = run.len().saturating_sub(1);
    (run.col(Col::Onsets)[last], run.col(Col::LiftOffs)[last])
}

/// The largest relative change of a mean or standard deviation (statistics at zero in
/// both runs aside), as "0.019 % (FAFJT std)".
pub(super) fn largest_moment_change(comparisons: &[Comparison]) -> String {
    let relative = |c: &Comparison| c.difference().abs() / c.base.abs();
    comparisons
        .iter()
        .filter(|c| c.stat >= 2 && c.base != 0.0)
        .max_by(|a, b| relative(a).total_cmp(&relative(b)))
        .map(|c| {
            format!(
                "{:.3} % ({} {})",
                100.0 * relative(c),
                c.label,
                c.stat_name().to_lowercase()
            )
        })
        .unwrap_or_else(|| "—".to_owned())
}

fn family_note(o: &mut String, family: Family, runs: &[(&Loaded, &Run, Vec<Comparison>)]) {
    let onsets = |half: bool| {
        runs.iter()
            .map(|(l, h, _)| {
                let (on, off) = event_counts(if half { h } else { &l.run });
                format!("{on:.0}/{off:.0}")
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    match family {
        Family::Fixed => {
            let shifts: Vec<String> = runs
                .iter()
                .filter_map(|(l, half, _)| {
                    let (a, b) = (first_onset(&l.run)?, first_onset(half)?);
                    Some(format!(
                        "{} {:.7} s ({:+.3} µs at h/2)",
                        l.scenario.name,
                        a,
                        1e6 * (b - a)
                    ))
                })
                .collect();
            let _ = writeln!(
                o,
                "The tip reaches the wall once and stays: the robot locates the onset inside \
                 its own steps ({}), so the impact no longer begins where a communication \
                 point happens to fall. What still depends on h is that the controller's \
                 torque model is taken at the communication point before the onset and the \
                 wall's law at the point before each step: affine models taken once a \
                 step.\n",
                shifts.join("; ")
            );
        }
        Family::Variable => {
            let _ = writeln!(
                o,
                "Here the gated disturbance (B = 50 N, more than f_D = 10 N) pushes the tip \
                 out of the wall whenever it penetrates, and the tip bounces (onsets/lift-offs \
                 at h: {}; at h/2: {}). The bounces of each approach shrink without a \
                 lower bound and die out exponentially in time; the robot ends them once a \
                 bounce would last less than `contact.restTime`, and the tip then rests at \
                 δ = 0, the wall carrying just the force the controller presses with, until \
                 that force would pull (Filippov's sliding solution, the converged answer: \
                 see the resting contact beside Tables IX–XII, where that regularization is \
                 shown converged). \
                 Every onset and lift-off is located inside the robot's steps, so these runs \
                 meet the rule as the fixed ones do.\n",
                onsets(false),
                onsets(true)
            );
        }
        Family::VariablePublishedGains => {}
    }
}

/// The table of one run: each statistic's change as a share of what the rule allows.
fn detail_table(o: &mut String, comparisons: &[Comparison]) {
    let _ = writeln!(
        o,
        "| Variable | Max | Min | Mean | Std |\n|---|---:|---:|---:|---:|"
    );
    let worst = comparisons
        .iter()
        .filter(|c| c.left_out.is_none())
        .max_by(|a, b| a.share_of_allowed().total_cmp(&b.share_of_allowed()));
    for row in comparisons.chunks(STAT_NAMES.len()) {
        let _ = write!(o, "| {} |", row[0].label);
        for c in row {
            let text = if c.left_out.is_some() {
                "left out".to_owned()
            } else {
                format!("{:.1} %", 100.0 * c.share_of_allowed())
            };
            if worst.is_some_and(|w| std::ptr::eq(w, c)) {
                let _ = write!(o, " **{text}** |");
            } else {
                let _ = write!(o, " {text} |");
            }
        }
        o.push('\n');
    }
    o.push('\n');
}

/// Writes the section.
pub(super) fn section(o: &mut String, loaded: &[Loaded]) {
    let _ = writeln!(
        o,
        "## Communication step\n\n\
         {}, each with the interface models of docs/model.md §11 connected. Each scenario that \
         was also run at h/2 is compared here by docs/model.md §8's rule: a statistic agrees \
         when halving the step changes it by at most {rel} % of its value or {range} % of \
         its signal's range (max − min over the run), whichever is larger; an extreme set \
         by a sample taken within {edge} µs after a contact onset or lift-off is left out \
         when the two runs place that event within {event} µs of each other, and is named \
         with the event instants. Each run's table gives every statistic's change as a \
         share of the difference the rule allows (100 % is the limit); the largest is in \
         bold.\n",
        steps_text(loaded),
        rel = 100.0 * convergence::RELATIVE,
        range = 100.0 * convergence::OF_RANGE,
        edge = 1e6 * convergence::KNIFE_EDGE,
        event = 1e6 * convergence::EVENT_UNDER_HALVING,
    );
    let mut summary = Vec::new();
    for family in FAMILIES {
        let runs: Vec<(&Loaded, &Run, Vec<Comparison>)> = loaded
            .iter()
            .filter(|l| l.scenario.family == family)
            .filter_map(|l| {
                let (_, half) = l.halved.as_ref()?;
                (half.len() == l.run.len()).then(|| {
                    let c = convergence::compare_runs(
                        &l.run,
                        half,
                        l.scenario.tool_kind(),
                        convergence::EVENT_UNDER_HALVING,
                    );
                    (l, half, c)
                })
            })
            .collect();
        if runs.is_empty() {
            continue;
        }
        let _ = writeln!(o, "### {}\n", capitalize(family_title(family)));
        family_note(o, family, &runs);
        for (l, _, comparisons) in &runs {
            let agree = comparisons.iter().filter(|c| c.agrees()).count();
            let _ = writeln!(
                o,
                "**{}**: {agree} of {} statistics agree; closest to its limit: {}; left \
                 out: {}; the largest change of a mean or standard deviation: {}.\n",
                l.scenario.name,
                comparisons.len(),
                closest_to_limit(comparisons),
                left_out_list(comparisons, ("h", "h/2")),
                largest_moment_change(comparisons),
            );
            detail_table(o, comparisons);
            summary.push((l.scenario.name, agree, comparisons.len()));
        }
    }
    for l in loaded.iter().filter(|l| l.halved.is_none()) {
        let _ = writeln!(o, "**{}**: no half-step run.\n", l.scenario.name);
    }
    for l in loaded {
        if let Some((_, half)) = &l.halved
            && half.len() != l.run.len()
        {
            let _ = writeln!(
                o,
                "(The half-step CSV of {} has {} samples, the run {}: not compared.)\n",
                l.scenario.name,
                half.len(),
                l.run.len()
            );
        }
    }
    if !summary.is_empty() {
        let _ = writeln!(
            o,
            "Summary:\n\n| scenario | statistics that agree under halving |\n|---|---:|"
        );
        for (name, agree, all) in summary {
            let _ = writeln!(o, "| {name} | {agree} of {all} |");
        }
        o.push('\n');
    }
}
