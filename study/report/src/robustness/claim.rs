//! The report's answer to the paper's claim that the passive compliant DOF makes the
//! interaction more robust: per factor and environment, each compliant tool's verdict
//! against the rigid tool on the force loop (the normal force-error std) and on
//! divergence, then the tally of those verdicts and the hypercube's paired ratios. Every
//! verdict is the comparison of medians with the ±[`SAME_BAND`] band the factor sections
//! use; no sentence says what the numbers do not.

use super::summary::{Level, SAME_BAND, levels, median, no_effect, num, paired, reaching_all};
use super::{Status, Study, TOOLS};
use crate::wording::capitalize;
use std::fmt::Write;

/// The metric the claim is judged on first, and the ones the paper also names.
const FORCE: &str = "force_error_std";
const ALSO: [&str; 2] = ["position_error_std", "velocity_error_std"];

/// How a compliant tool's force-error std compares with the rigid tool's over the levels
/// where both have a value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Verdict {
    lower: usize,
    higher: usize,
    levels: usize,
    lowest: f64,
    highest: f64,
}

impl Verdict {
    fn of(metric: usize, rigid: &[Level], other: &[Level]) -> Verdict {
        let mut v = Verdict {
            lowest: f64::INFINITY,
            highest: f64::NEG_INFINITY,
            ..Verdict::default()
        };
        for (r, o) in rigid.iter().zip(other) {
            let (a, b) = (r.medians[metric], o.medians[metric]);
            if !(a.is_finite() && b.is_finite() && a > 0.0) {
                continue;
            }
            let ratio = b / a;
            v.levels += 1;
            v.lowest = v.lowest.min(ratio);
            v.highest = v.highest.max(ratio);
            if ratio < 1.0 - SAME_BAND {
                v.lower += 1;
            } else if ratio > 1.0 + SAME_BAND {
                v.higher += 1;
            }
        }
        v
    }

    fn word(&self) -> &'static str {
        match (self.lower, self.higher) {
            _ if self.levels == 0 => "no common level",
            (l, _) if l == self.levels => "helps",
            (_, h) if h == self.levels => "hurts",
            (0, 0) => "no difference",
            (_, 0) => "helps or no difference",
            (0, _) => "hurts or no difference",
            _ => "mixed",
        }
    }

    fn cell(&self) -> String {
        if self.levels == 0 {
            return self.word().to_owned();
        }
        let range = if num(self.lowest) == num(self.highest) {
            format!("×{}", num(self.lowest))
        } else {
            format!("×{}–×{}", num(self.lowest), num(self.highest))
        };
        format!(
            "{} ({range}; lower at {}, higher at {} of {})",
            self.word(),
            self.lower,
            self.higher,
            self.levels
        )
    }
}

/// Levels with a diverged run.
fn diverging(levels: &[Level]) -> usize {
    levels.iter().filter(|l| l.diverged > 0).count()
}

/// The largest median of `metric` over the levels where the rigid tool has one too, as a
/// multiple of the tool's own baseline run's (NaN if either is missing): how far the
/// imperfection degrades the tool itself, whatever its baseline against the other tools',
/// over the same levels for every tool.
fn growth(
    study: &Study,
    environment: usize,
    tool: usize,
    metric: usize,
    levels: &[Level],
    rigid: &[Level],
) -> f64 {
    let base = study
        .baselines
        .iter()
        .find(|b| b.environment == environment && b.tool == tool)
        .map_or(f64::NAN, |b| b.metrics[metric]);
    let worst = levels
        .iter()
        .zip(rigid)
        .filter(|(_, r)| r.medians[metric].is_finite())
        .map(|(l, _)| l.medians[metric])
        .filter(|x| x.is_finite())
        .fold(f64::NAN, f64::max);
    if base.is_finite() && base > 0.0 {
        worst / base
    } else {
        f64::NAN
    }
}

fn times(x: f64) -> String {
    if x.is_finite() {
        format!("×{}", num(x))
    } else {
        "–".to_owned()
    }
}

/// One tool in one one-factor sweep.
#[derive(Clone, Copy, Debug)]
struct ToolResult {
    tool: usize,
    /// Against the rigid tool (none for the rigid tool itself).
    verdict: Verdict,
    diverging: usize,
    growth: f64,
}

/// One row of the verdict table: a factor in an environment.
struct Row {
    factor: usize,
    environment: usize,
    no_effect: bool,
    levels: usize,
    rigid: ToolResult,
    compliant: Vec<ToolResult>,
}

impl Row {
    fn name(&self, study: &Study) -> String {
        format!(
            "{} ({})",
            study.factors[self.factor].title, study.environments[self.environment].title
        )
    }
}

fn rows(study: &Study, force: usize) -> Vec<Row> {
    let mut rows = Vec::new();
    for f in 0..study.factors.len() {
        for e in 0..study.environments.len() {
            let mut sweeps = study.one_factor_sweeps(f, e);
            sweeps.sort_by_key(|s| s.tool);
            let per_tool: Vec<(usize, Vec<Level>)> = sweeps
                .iter()
                .map(|s| (s.tool, levels(s, study.metrics.len())))
                .collect();
            let Some((_, rigid)) = per_tool.iter().find(|(t, _)| *t == 0) else {
                continue;
            };
            let result = |tool: usize, l: &[Level]| ToolResult {
                tool,
                verdict: Verdict::of(force, rigid, l),
                diverging: diverging(l),
                growth: growth(study, e, tool, force, l, rigid),
            };
            rows.push(Row {
                factor: f,
                environment: e,
                no_effect: no_effect(study, e, &per_tool),
                levels: rigid.len(),
                rigid: result(0, rigid),
                compliant: per_tool
                    .iter()
                    .filter(|(t, _)| *t != 0)
                    .map(|(t, l)| result(*t, l))
                    .collect(),
            });
        }
    }
    rows
}

fn list(v: Vec<String>) -> String {
    if v.is_empty() {
        "none".to_owned()
    } else {
        v.join(", ")
    }
}

/// The section "The paper's claim against these runs".
pub fn claim_section(out: &mut String, study: &Study) {
    let Some(force) = study.metrics.iter().position(|m| m.name == FORCE) else {
        return;
    };
    let rows = rows(study, force);
    let compliant: Vec<usize> = rows
        .first()
        .map(|r| r.compliant.iter().map(|t| t.tool).collect())
        .unwrap_or_default();
    let _ = writeln!(out, "## The paper's claim against these runs\n");
    let _ = writeln!(
        out,
        "The paper claims that the passive compliant DOF makes the interaction more robust. \
         Read against these runs: under an imperfection a compliant tool should keep the \
         normal force-error std after first contact below the rigid tool's (it \"helps\" \
         where its median is more than {band:.0} % lower at the same level); the \
         imperfection should degrade it less than the rigid tool (its \"growth\", the \
         largest median over the levels against its own baseline run, more than {band:.0} % \
         below the rigid tool's: the baselines differ by themselves, as Table XIII shows); \
         and its runs should diverge at no more levels than the rigid tool's.\n",
        band = SAME_BAND * 100.0
    );
    if !rows.is_empty() {
        let _ = write!(
            out,
            "| factor | environment | levels | rigid: growth, diverging levels |"
        );
        for &t in &compliant {
            let name = TOOLS[t];
            let _ = write!(
                out,
                " {name}: force-error std against rigid | {name}: growth, diverging levels |"
            );
        }
        let _ = writeln!(out);
        let _ = writeln!(
            out,
            "|---|---|---|---|{}",
            "---|---|".repeat(compliant.len())
        );
        for r in &rows {
            let _ = write!(
                out,
                "| {} | {} | {} | {}, {} |",
                study.factors[r.factor].title,
                study.environments[r.environment].title,
                r.levels,
                times(r.rigid.growth),
                r.rigid.diverging
            );
            for c in &r.compliant {
                let cell = if r.no_effect {
                    "the factor changes no run".to_owned()
                } else {
                    c.verdict.cell()
                };
                let _ = write!(out, " {cell} | {}, {} |", times(c.growth), c.diverging);
            }
            let _ = writeln!(out);
        }
        let _ = writeln!(out);
        for &t in &compliant {
            let results: Vec<(&Row, ToolResult)> = rows
                .iter()
                .filter(|r| !r.no_effect)
                .filter_map(|r| r.compliant.iter().find(|c| c.tool == t).map(|&c| (r, c)))
                .collect();
            let named = |word: &str| -> Vec<String> {
                results
                    .iter()
                    .filter(|(_, c)| c.verdict.word() == word)
                    .map(|(r, _)| r.name(study))
                    .collect()
            };
            let degraded = |less: bool| -> Vec<String> {
                results
                    .iter()
                    .filter(|(r, c)| {
                        let (g, rigid) = (c.growth, r.rigid.growth);
                        g.is_finite()
                            && rigid.is_finite()
                            && if less {
                                g < rigid * (1.0 - SAME_BAND)
                            } else {
                                g > rigid * (1.0 + SAME_BAND)
                            }
                    })
                    .map(|(r, c)| {
                        format!(
                            "{}: ×{} against ×{}",
                            r.name(study),
                            num(c.growth),
                            num(r.rigid.growth)
                        )
                    })
                    .collect()
            };
            let fewer = results
                .iter()
                .filter(|(r, c)| c.diverging < r.rigid.diverging)
                .count();
            let more = results
                .iter()
                .filter(|(r, c)| c.diverging > r.rigid.diverging)
                .count();
            let _ = writeln!(
                out,
                "- {}, over the {} one-factor sweeps where the factor changes a run: the \
                 force-error std is lower than rigid's at every level in {}; higher at every \
                 level in {}; mixed in {}. The imperfection degrades it less than rigid in {}; \
                 more in {}. It diverges at fewer levels than rigid in {} of them and at more \
                 in {}.",
                capitalize(TOOLS[t]),
                results.len(),
                list(named("helps")),
                list(named("hurts")),
                list(named("mixed")),
                list(degraded(true)),
                list(degraded(false)),
                fewer,
                more
            );
        }
        let _ = writeln!(out);
    }
    hypercube_verdict(out, study, force);
}

/// The hypercube's paired median ratios of the force error and the paper's other
/// variances, per compliant tool and environment.
fn hypercube_verdict(out: &mut String, study: &Study, force: usize) {
    for (e, environment) in study.environments.iter().enumerate() {
        let sweeps = study.hypercube_sweeps(e);
        let Some(rigid) = sweeps.iter().find(|s| s.tool == 0) else {
            continue;
        };
        let peak = study
            .metrics
            .iter()
            .position(|m| m.name == "peak_impact_force")
            .unwrap_or(usize::MAX);
        let all_reach = reaching_all(environment, peak, &sweeps);
        let mut parts = Vec::new();
        for other in sweeps.iter().filter(|s| s.tool != 0) {
            let pairs = paired(rigid, other);
            let ratio = |m: usize| {
                median(
                    pairs
                        .iter()
                        .filter(|(a, b)| {
                            a.status == Status::Completed
                                && b.status == Status::Completed
                                && all_reach.contains(&a.point)
                        })
                        .map(|(a, b)| b.metrics[m] / a.metrics[m]),
                )
            };
            let mut said = vec![format!("force-error std ×{}", num(ratio(force)))];
            for name in ALSO {
                if let Some(m) = study.metrics.iter().position(|x| x.name == name) {
                    said.push(format!("{} ×{}", study.metrics[m].label, num(ratio(m))));
                }
            }
            let diverged = |s: &super::Sweep| {
                s.runs
                    .iter()
                    .filter(|r| matches!(r.status, Status::Diverged(_)))
                    .count()
            };
            parts.push(format!(
                "{}: {} (median paired ratios to rigid), {} of {} points diverged against rigid's {}",
                TOOLS[other.tool],
                said.join(", "),
                diverged(other),
                other.runs.len(),
                diverged(rigid)
            ));
        }
        if !parts.is_empty() {
            let _ = writeln!(
                out,
                "All factors together, {} (the Latin hypercube below, ratios over the {} of {} \
                 points at which all three tools reached the wall): {}.\n",
                environment.title,
                all_reach.len(),
                rigid.runs.len(),
                parts.join("; ")
            );
        }
    }
}
