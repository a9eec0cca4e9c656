//! `report.md`: what was run and how to run it again, the baselines, a paragraph per
//! factor and environment, and the hypercube's summary. Every sentence about the effect
//! of the passive DOF compares medians with the thresholds below; nothing is said that
//! the numbers do not show.

use super::summary::{
    Level, SAME_BAND, levels, median, never_reached, no_effect, num, paired, reaching_all, within,
};
use super::{FIGURE_METRICS, Run, Status, Study, Sweep, TOOLS};
use crate::wording::capitalize;
use std::fmt::Write;

/// Levels listed one by one up to this many; more are given as their range and count.
const LIST_LEVELS: usize = 4;

fn show(study: &Study, factor: usize, level: f64) -> String {
    study.factors[factor].display.show(level)
}

/// `levels` as text: a list, or "A … B (n levels)".
fn level_list(study: &Study, factor: usize, levels: &[f64]) -> String {
    match levels {
        [] => "none".into(),
        l if l.len() <= LIST_LEVELS => l
            .iter()
            .map(|&x| show(study, factor, x))
            .collect::<Vec<_>>()
            .join(", "),
        l => format!(
            "{} levels between {} and {}",
            l.len(),
            show(study, factor, l[0]),
            show(study, factor, l[l.len() - 1])
        ),
    }
}

fn status_count(runs: &[Run], pick: impl Fn(Status) -> bool) -> usize {
    runs.iter().filter(|r| pick(r.status)).count()
}

/// The divergence sentence of one sweep.
fn divergence(study: &Study, factor: usize, sweep: &Sweep, l: &[Level]) -> String {
    let peak = study
        .metrics
        .iter()
        .position(|m| m.name == "peak_impact_force")
        .unwrap_or(usize::MAX);
    let diverged: Vec<f64> = l
        .iter()
        .filter(|x| x.diverged > 0)
        .map(|x| x.level)
        .collect();
    let failed: Vec<f64> = l.iter().filter(|x| x.failed > 0).map(|x| x.level).collect();
    let n = sweep.runs.len();
    let d = status_count(&sweep.runs, |s| matches!(s, Status::Diverged(_)));
    let mut s = if d == 0 {
        format!("{}: none of {n} runs diverged", TOOLS[sweep.tool])
    } else {
        format!(
            "{}: {d} of {n} runs diverged, at {}",
            TOOLS[sweep.tool],
            level_list(study, factor, &diverged)
        )
    };
    let environment = &study.environments[sweep.environment];
    let untouched: Vec<f64> = sweep
        .runs
        .iter()
        .filter(|r| never_reached(environment, peak, r))
        .map(|r| r.levels[0])
        .collect();
    if !untouched.is_empty() {
        let mut at = untouched.clone();
        at.sort_by(f64::total_cmp);
        at.dedup();
        let _ = match environment.window {
            Some(_) => write!(
                s,
                "; {} never reached the wall by the longest stop ({} s), at {}",
                untouched.len(),
                num(environment.stop),
                level_list(study, factor, &at)
            ),
            None => write!(
                s,
                "; {} completed without touching the wall",
                untouched.len()
            ),
        };
    }
    if !failed.is_empty() {
        let _ = write!(
            s,
            " ({} failed to start, at {})",
            status_count(&sweep.runs, |s| s == Status::Failed),
            level_list(study, factor, &failed)
        );
    }
    s
}

/// How a compliant tool's metric compares with the rigid tool's, level by level.
fn comparison(
    study: &Study,
    factor: usize,
    metric: usize,
    rigid: &[Level],
    other: &[Level],
    tool: usize,
) -> String {
    let mut ratios = Vec::new();
    let (mut helps, mut hurts) = (Vec::new(), Vec::new());
    for (r, o) in rigid.iter().zip(other) {
        let (a, b) = (r.medians[metric], o.medians[metric]);
        if !(a.is_finite() && b.is_finite() && a > 0.0) {
            continue;
        }
        let ratio = b / a;
        ratios.push(ratio);
        if ratio < 1.0 - SAME_BAND {
            helps.push(r.level);
        } else if ratio > 1.0 + SAME_BAND {
            hurts.push(r.level);
        }
    }
    let name = TOOLS[tool];
    if ratios.is_empty() {
        return format!("{name}: no level where both it and the rigid tool have a value");
    }
    let lo = ratios.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = ratios.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let n = ratios.len();
    let verdict = if helps.len() == n {
        "the passive DOF helps at every level".to_owned()
    } else if hurts.len() == n {
        "the passive DOF hurts at every level".to_owned()
    } else if helps.is_empty() && hurts.is_empty() {
        "it does not matter at any level".to_owned()
    } else {
        let mut parts = Vec::new();
        if !helps.is_empty() {
            parts.push(format!("helps at {}", level_list(study, factor, &helps)));
        }
        if !hurts.is_empty() {
            parts.push(format!("hurts at {}", level_list(study, factor, &hurts)));
        }
        let same = n - helps.len() - hurts.len();
        if same > 0 {
            parts.push(format!(
                "within ±{:.0} % at the other {same}",
                SAME_BAND * 100.0
            ));
        }
        format!("the passive DOF {}", parts.join(", "))
    };
    let range = if num(lo) == num(hi) {
        format!("×{}", num(lo))
    } else {
        format!("×{}–×{}", num(lo), num(hi))
    };
    let levels = if n == 1 { "level" } else { "levels" };
    format!("{name} {range} of rigid over the {n} {levels} where both have a value: {verdict}")
}

/// How far each tool's median moves over the factor's range, against its baseline.
fn sensitivity(
    study: &Study,
    factor: usize,
    metric: usize,
    environment: usize,
    per_tool: &[(usize, Vec<Level>)],
) -> String {
    let parts: Vec<String> = per_tool
        .iter()
        .map(|(tool, l)| {
            let base = study
                .baselines
                .iter()
                .find(|b| b.environment == environment && b.tool == *tool)
                .map_or(f64::NAN, |b| b.metrics[metric]);
            let worst = l
                .iter()
                .filter(|x| x.medians[metric].is_finite())
                .max_by(|a, b| a.medians[metric].total_cmp(&b.medians[metric]));
            match worst {
                Some(w) if base.is_finite() && base > 0.0 => format!(
                    "{} ×{} at {}",
                    TOOLS[*tool],
                    num(w.medians[metric] / base),
                    show(study, factor, w.level)
                ),
                Some(w) => format!(
                    "{} {} at {} (no baseline value)",
                    TOOLS[*tool],
                    num(w.medians[metric]),
                    show(study, factor, w.level)
                ),
                None => format!("{} no completed run", TOOLS[*tool]),
            }
        })
        .collect();
    format!(
        "largest median against the tool's baseline: {}",
        parts.join("; ")
    )
}

fn factor_section(out: &mut String, study: &Study, f: usize, figures: &[(String, String)]) {
    let factor = &study.factors[f];
    let _ = writeln!(out, "### {}\n", factor.title);
    let _ = writeln!(out, "Each level sets {}.\n", factor.sets.join("; "));
    for (e, environment) in study.environments.iter().enumerate() {
        let mut sweeps = study.one_factor_sweeps(f, e);
        if sweeps.is_empty() {
            continue;
        }
        sweeps.sort_by_key(|s| s.tool);
        let per_tool: Vec<(usize, Vec<Level>)> = sweeps
            .iter()
            .map(|s| (s.tool, levels(s, study.metrics.len())))
            .collect();
        let all_levels: Vec<f64> = per_tool[0].1.iter().map(|l| l.level).collect();
        let _ = writeln!(
            out,
            "**{}** ({} levels from {} to {}; {} runs per tool).",
            capitalize(&environment.title),
            all_levels.len(),
            show(study, f, all_levels[0]),
            show(study, f, *all_levels.last().expect("a level")),
            sweeps[0].runs.len()
        );
        let d: Vec<String> = sweeps
            .iter()
            .zip(&per_tool)
            .map(|(s, (_, l))| divergence(study, f, s, l))
            .collect();
        let _ = writeln!(out, "Divergence: {}.", d.join("; "));
        if let Some(reason) = &factor.by_construction {
            let shown = if within(study, e, &per_tool, 0.0) {
                "the runs show it: every level of every tool gives its baseline's medians, \
                 identical to the last digit, and no run diverges"
            } else {
                "yet the runs differ from the baselines (see below), which the model does \
                 not explain"
            };
            let _ = writeln!(
                out,
                "Finding: this factor changes no run by construction ({reason}); {shown}."
            );
        } else if no_effect(study, e, &per_tool) {
            let _ = writeln!(
                out,
                "No level moves any tool's median of any metric by more than {:.0} % from its \
                 baseline run, and no run diverges: over this range the factor does not \
                 matter.",
                SAME_BAND * 100.0
            );
        }
        let rigid = per_tool.iter().find(|(t, _)| *t == 0);
        for name in FIGURE_METRICS {
            let Some(m) = study.metrics.iter().position(|x| x.name == name) else {
                continue;
            };
            let metric = &study.metrics[m];
            let mut sentence = format!("{} ({})", capitalize(&metric.label), metric.unit);
            if let Some((_, rigid)) = rigid {
                let c: Vec<String> = per_tool
                    .iter()
                    .filter(|(t, _)| *t != 0)
                    .map(|(t, l)| comparison(study, f, m, rigid, l, *t))
                    .collect();
                let _ = write!(sentence, ": {}", c.join("; "));
            }
            let _ = writeln!(
                out,
                "{sentence}; {}.",
                sensitivity(study, f, m, e, &per_tool)
            );
        }
        let _ = writeln!(out);
        let file = format!("{}-{}.svg", factor.key, environment.key);
        if let Some((name, title)) = figures.iter().find(|(n, _)| *n == file) {
            let _ = writeln!(
                out,
                "![{title}](figures/{name})\n\n*Medians per level, one line per tool (rigid \
                 black, spring blue dashed, spring-damper orange): below the black line the \
                 passive DOF lowers the metric; log axes where a metric spans over {}×; last, \
                 the share of runs that diverged.*\n",
                num(super::figures::LOG_SPAN)
            );
        }
    }
}

fn hypercube_section(out: &mut String, study: &Study, figures: &[(String, String)]) {
    for (e, environment) in study.environments.iter().enumerate() {
        let mut sweeps = study.hypercube_sweeps(e);
        if sweeps.is_empty() {
            continue;
        }
        sweeps.sort_by_key(|s| s.tool);
        let factors = &sweeps[0].factors;
        let _ = writeln!(
            out,
            "**{}**: {} points over {} (seed {}), each run for the three tools.\n",
            capitalize(&environment.title),
            sweeps[0].runs.len(),
            factors
                .iter()
                .map(|&f| study.factors[f].title.clone())
                .collect::<Vec<_>>()
                .join(", "),
            study.seed
        );
        // Divergence by third of each factor's range (in its own scale).
        let _ = writeln!(
            out,
            "Runs that completed without touching the wall; runs that diverged, in all and \
             by third of each factor's range (low / middle / high):\n"
        );
        let peak = study
            .metrics
            .iter()
            .position(|m| m.name == "peak_impact_force")
            .unwrap_or(usize::MAX);
        let _ = write!(out, "| tool | completed without contact | diverged |");
        for &f in factors {
            let _ = write!(out, " {} |", study.factors[f].title);
        }
        let _ = writeln!(out);
        let _ = writeln!(out, "|---|---|---|{}", "---|".repeat(factors.len()));
        for s in &sweeps {
            let d = status_count(&s.runs, |x| matches!(x, Status::Diverged(_)));
            let untouched = s
                .runs
                .iter()
                .filter(|r| never_reached(environment, peak, r))
                .count();
            let _ = write!(
                out,
                "| {} | {untouched} | {d} of {} ({:.0} %) |",
                TOOLS[s.tool],
                s.runs.len(),
                100.0 * d as f64 / s.runs.len().max(1) as f64
            );
            for (i, &f) in factors.iter().enumerate() {
                let values: Vec<f64> = s
                    .runs
                    .iter()
                    .map(|r| scaled(study, f, r.levels[i]))
                    .collect();
                let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                let third = |v: f64| {
                    (((v - lo) / (hi - lo).max(f64::MIN_POSITIVE)) * 3.0).min(2.0) as usize
                };
                let mut n = [0usize; 3];
                let mut div = [0usize; 3];
                for (r, &v) in s.runs.iter().zip(&values) {
                    n[third(v)] += 1;
                    if matches!(r.status, Status::Diverged(_)) {
                        div[third(v)] += 1;
                    }
                }
                let pct: Vec<String> = (0..3)
                    .map(|k| format!("{:.0} %", 100.0 * div[k] as f64 / n[k].max(1) as f64))
                    .collect();
                let _ = write!(out, " {} |", pct.join(" / "));
            }
            let _ = writeln!(out);
        }
        let _ = writeln!(out);
        // The paired ratios are over the points every tool's run reached the wall at, so
        // that each compares the same contact.
        let all_reach = reaching_all(environment, peak, &sweeps);
        let points = sweeps[0].runs.len();
        let _ = writeln!(
            out,
            "Points at which the tip reached the wall for all {} tools: {} of {points} \
             ({:.1} %); the paired ratios below are over those.\n",
            sweeps.len(),
            all_reach.len(),
            100.0 * all_reach.len() as f64 / points.max(1) as f64
        );
        let rigid = sweeps.iter().find(|s| s.tool == 0);
        if let Some(rigid) = rigid {
            for other in sweeps.iter().filter(|s| s.tool != 0) {
                let pairs = paired(rigid, other);
                let rescued = pairs
                    .iter()
                    .filter(|(a, b)| {
                        matches!(a.status, Status::Diverged(_)) && b.status == Status::Completed
                    })
                    .count();
                let lost = pairs
                    .iter()
                    .filter(|(a, b)| {
                        a.status == Status::Completed && matches!(b.status, Status::Diverged(_))
                    })
                    .count();
                let mut parts = vec![format!(
                    "{} completes {rescued} of the points where rigid diverges and diverges at {lost} where rigid completes",
                    TOOLS[other.tool]
                )];
                for name in FIGURE_METRICS {
                    let Some(m) = study.metrics.iter().position(|x| x.name == name) else {
                        continue;
                    };
                    let ratios: Vec<f64> = pairs
                        .iter()
                        .filter(|(a, b)| {
                            a.status == Status::Completed
                                && b.status == Status::Completed
                                && all_reach.contains(&a.point)
                        })
                        .map(|(a, b)| b.metrics[m] / a.metrics[m])
                        .filter(|x| x.is_finite())
                        .collect();
                    if ratios.is_empty() {
                        continue;
                    }
                    let lower = ratios.iter().filter(|&&x| x < 1.0 - SAME_BAND).count();
                    let higher = ratios.iter().filter(|&&x| x > 1.0 + SAME_BAND).count();
                    parts.push(format!(
                        "{}: median paired ratio to rigid ×{} over {} points, lower by more than {:.0} % at {lower}, higher at {higher}",
                        study.metrics[m].label,
                        num(median(ratios.iter().copied())),
                        ratios.len(),
                        SAME_BAND * 100.0
                    ));
                }
                let _ = writeln!(out, "- {}.", parts.join("; "));
            }
            let _ = writeln!(out);
        }
        for (name, title) in figures.iter().filter(|(n, _)| {
            n.starts_with("map-") && n.ends_with(&format!("-{}.svg", environment.key))
        }) {
            let _ = writeln!(
                out,
                "![{title}](figures/{name})\n\n*Every hypercube point, one panel per compliant \
                 tool: a dot blue where that tool's {} is below rigid's at the same point, red \
                 where it is above (the colour bar gives the ratio); crosses and pluses where \
                 one of them diverged, diamonds where a tip never reached the wall. The \
                 headings count the points lower or higher by more than {:.0} %.*\n",
                study
                    .metrics
                    .iter()
                    .find(|m| m.name == super::figures::MAP_METRIC)
                    .map_or("force-error std", |m| m.label.as_str()),
                SAME_BAND * 100.0
            );
        }
    }
}

/// A level in the factor's own scale (log10 for a log factor), for cutting its range.
fn scaled(study: &Study, f: usize, level: f64) -> f64 {
    if study.factors[f].log {
        level.log10()
    } else {
        level
    }
}

/// The whole report.
pub fn report(study: &Study, figures: &[(String, String)]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "# Robustness of the passive compliant DOF\n\n\
         Generated by `cosim robustness`{}. Whether the passive compliant DOF (spring, \
         spring-damper) makes the contact more robust than the rigid tool, against \
         imperfections the paper's matched model leaves out: each factor alone over a wide \
         range, then all of them together in a Latin hypercube.\n",
        if study.quick {
            " --quick (a small version for the test suite: few levels, short runs; its \
             numbers are not the study's)"
        } else {
            ""
        }
    );
    let _ = writeln!(out, "## What was run\n");
    for environment in &study.environments {
        let shortened = if environment.stop < environment.scenario_stop {
            format!(
                ", shortened from the scenarios' {} s",
                num(environment.scenario_stop)
            )
        } else {
            String::new()
        };
        let _ = match &environment.window {
            Some(w) => writeln!(
                out,
                "- {}: scenarios {}, each run lasting from its first contact for {} s (the \
                 rigid baseline's contact time: its {} s less its first contact at {} s), \
                 the metrics after first contact over that same window whatever the approach \
                 speed; at most {} s per run ({}).",
                capitalize(&environment.title),
                environment.scenarios.join(", "),
                num(w.duration),
                num(environment.scenario_stop),
                num(w.baseline_contact),
                num(environment.stop),
                w.longest
            ),
            None => writeln!(
                out,
                "- {}: scenarios {}, {} s per run{shortened}.",
                capitalize(&environment.title),
                environment.scenarios.join(", "),
                num(environment.stop)
            ),
        };
    }
    let _ = writeln!(
        out,
        "- Communication step {} s, the interface models connected (the paper's system).",
        num(study.step)
    );
    let _ = writeln!(
        out,
        "- One factor at a time, the others at their baseline (the scenario unchanged); \
         metrics per level are medians over its completed runs{}.",
        if study.noise_seeds.is_empty() {
            String::new()
        } else {
            format!(
                " (the noise levels repeated over seeds {})",
                study
                    .noise_seeds
                    .iter()
                    .map(i64::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        }
    );
    if !study.hypercube.is_empty() {
        let _ = writeln!(
            out,
            "- Latin hypercube: {} points, seed {}, every point run for the three tools (the \
             same relative levels: paired).",
            study.points, study.seed
        );
    }
    let total: usize = study
        .sweeps
        .iter()
        .chain(&study.hypercube)
        .map(|s| s.runs.len())
        .sum();
    let _ = writeln!(
        out,
        "- {total} sweep runs and {} baseline runs; the sweep runs took {} s together (each \
         run's own wall time, from the tables), the command that wrote this report {} s.",
        study.baselines.len(),
        num(study.run_seconds),
        num(study.wall_seconds)
    );
    let _ = writeln!(
        out,
        "- Metrics (docs/model.md §8 signals, after first contact where stated): {}. A run \
         counts as diverged when an FMU fails during its steps.",
        study
            .metrics
            .iter()
            .map(|m| format!("`{}` {} ({})", m.name, m.label, m.unit))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let _ = writeln!(
        out,
        "- In the text a compliant tool's median within ±{:.0} % of the rigid tool's is \
         \"no difference\"; lower is \"helps\", higher \"hurts\".",
        SAME_BAND * 100.0
    );
    let _ = writeln!(
        out,
        "- The tables (one per sweep, `cosim sweep`'s format) are beside this file. \
         Reproduce with `{}` (a table already there is resumed; `--restart` runs it again from scratch).\n",
        study.command
    );
    let _ = writeln!(out, "## Baselines\n");
    let shown: Vec<usize> = FIGURE_METRICS
        .iter()
        .filter_map(|n| study.metrics.iter().position(|m| m.name == *n))
        .collect();
    let _ = write!(out, "| environment | tool | status |");
    for &m in &shown {
        let _ = write!(
            out,
            " {} ({}) |",
            study.metrics[m].label, study.metrics[m].unit
        );
    }
    let _ = writeln!(out, " static torque need (N·m) |");
    let _ = writeln!(out, "|---|---|---|{}---|", "---|".repeat(shown.len()));
    for b in &study.baselines {
        let status = match b.status {
            Status::Completed => "completed".to_owned(),
            Status::Diverged(at) => format!("diverged at {} s", num(at)),
            Status::Failed => "failed".to_owned(),
        };
        let _ = write!(
            out,
            "| {} | {} | {status} |",
            study.environments[b.environment].title, TOOLS[b.tool]
        );
        for &m in &shown {
            let _ = write!(out, " {} |", num(b.metrics[m]));
        }
        let needs: Vec<String> = b
            .needs
            .iter()
            .map(|(o, v)| format!("{o} {}", num(*v)))
            .collect();
        let _ = writeln!(out, " {} |", needs.join(", "));
    }
    let _ = writeln!(out);
    super::claim::claim_section(&mut out, study);
    let _ = writeln!(out, "## One factor at a time\n");
    let _ = writeln!(
        out,
        "Per metric: each compliant tool's median as a multiple of the rigid tool's at the \
         same level, and where that is outside ±{:.0} %; then, per tool, its largest median \
         over the range against its own baseline run.\n",
        SAME_BAND * 100.0
    );
    for f in 0..study.factors.len() {
        if study.sweeps.iter().any(|s| s.factors == [f]) {
            factor_section(&mut out, study, f, figures);
        }
    }
    if !study.hypercube.is_empty() {
        let _ = writeln!(out, "## All factors together (Latin hypercube)\n");
        hypercube_section(&mut out, study, figures);
    }
    out
}
