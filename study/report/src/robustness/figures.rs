//! The study's figures: for each factor and environment, each metric and the diverged
//! fraction against the factor, one line per tool; for pairs of factors of the Latin
//! hypercube, a stability map per tool (a completed run a grey dash, a diverged one a
//! red cross). A metric whose values span orders of magnitude is drawn in log10.

use super::summary::levels;
use super::{FIGURE_METRICS, Status, Study, TOOLS};
use crate::svg::{Figure, Line, Panel, Style};

/// The tools' line styles, in [`TOOLS`] order.
const TOOL_STYLES: [Style; 3] = [
    Style {
        color: "#000000",
        dashed: false,
    },
    Style {
        color: "#1f5fbf",
        dashed: true,
    },
    Style {
        color: "#e07b00",
        dashed: false,
    },
];

const COMPLETED: Style = Style {
    color: "#9a9a9a",
    dashed: false,
};
const DIVERGED: Style = Style {
    color: "#d62728",
    dashed: false,
};
const FAILED: Style = Style {
    color: "#000000",
    dashed: false,
};

/// The pairs of factors (by key) a stability map is drawn over, when the hypercube has
/// both: the stiffness estimate against the imperfections of the force loop's timing,
/// then against the model errors.
pub const MAP_PAIRS: [(&str, &str); 5] = [
    ("kenv", "delay"),
    ("kenv", "period"),
    ("kenv", "lag"),
    ("kenv", "mass"),
    ("kenv", "wall"),
];

/// Half the size of a map's cross, as a fraction of each axis's range.
const CROSS: f64 = 0.008;

/// A metric panel whose positive values span more than this ratio is drawn in log10.
pub const LOG_SPAN: f64 = 100.0;

/// `panel` in log10 of its values if they are positive and span more than [`LOG_SPAN`].
fn log_if_wide(mut panel: Panel) -> Panel {
    let values = || {
        panel
            .lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .filter(|y| y.is_finite())
    };
    let lo = values().fold(f64::INFINITY, f64::min);
    let hi = values().fold(f64::NEG_INFINITY, f64::max);
    if lo > 0.0 && hi / lo > LOG_SPAN {
        for line in &mut panel.lines {
            for y in &mut line.y {
                *y = y.log10();
            }
        }
        panel.y_label = format!("log10 of {}", panel.y_label);
    }
    panel
}

/// A level on a factor's axis.
pub fn axis(study: &Study, factor: usize, level: f64) -> f64 {
    let f = &study.factors[factor];
    if f.log {
        level.log10()
    } else {
        f.display.axis_value(level)
    }
}

/// A factor's axis label.
pub fn axis_label(study: &Study, factor: usize) -> String {
    let f = &study.factors[factor];
    if f.log {
        format!("log10 of {}", f.axis)
    } else {
        f.axis.clone()
    }
}

fn legend() -> Vec<(String, Style)> {
    TOOLS
        .iter()
        .zip(TOOL_STYLES)
        .map(|(t, s)| (t.to_string(), s))
        .collect()
}

/// Every figure: (file name, title, figure).
pub fn all(study: &Study) -> Vec<(String, String, Figure)> {
    let mut out = Vec::new();
    for (f, factor) in study.factors.iter().enumerate() {
        for (e, environment) in study.environments.iter().enumerate() {
            let sweeps = study.one_factor_sweeps(f, e);
            if sweeps.is_empty() {
                continue;
            }
            let mut panels = Vec::new();
            let panel_of = |y_label: String, value: &dyn Fn(&super::summary::Level) -> f64| Panel {
                title: y_label.clone(),
                x_label: axis_label(study, f),
                y_label,
                lines: sweeps
                    .iter()
                    .map(|s| {
                        let l = levels(s, study.metrics.len());
                        Line {
                            style: TOOL_STYLES[s.tool],
                            x: l.iter().map(|l| axis(study, f, l.level)).collect(),
                            y: l.iter().map(value).collect(),
                        }
                    })
                    .collect(),
                note: Some("no completed run".into()),
            };
            for name in FIGURE_METRICS {
                let Some(m) = study.metrics.iter().position(|m| m.name == name) else {
                    continue;
                };
                let metric = &study.metrics[m];
                panels.push(log_if_wide(panel_of(
                    format!("{} ({})", metric.label, metric.unit),
                    &|l| l.medians[m],
                )));
            }
            panels.push(panel_of("diverged fraction".into(), &|l| {
                l.diverged_fraction()
            }));
            let title = format!("{}, {}", factor.title, environment.title);
            out.push((
                format!("{}-{}.svg", factor.key, environment.key),
                title.clone(),
                Figure {
                    title,
                    columns: 2,
                    panels,
                    legend: legend(),
                },
            ));
        }
    }
    for (a, b) in MAP_PAIRS {
        let find = |key| study.factors.iter().position(|f| f.key == key);
        let (Some(fa), Some(fb)) = (find(a), find(b)) else {
            continue;
        };
        for (e, environment) in study.environments.iter().enumerate() {
            let sweeps = study.hypercube_sweeps(e);
            if sweeps.is_empty() {
                continue;
            }
            let (Some(ia), Some(ib)) = (
                sweeps[0].factors.iter().position(|&x| x == fa),
                sweeps[0].factors.iter().position(|&x| x == fb),
            ) else {
                continue;
            };
            let panels = sweeps
                .iter()
                .map(|s| {
                    let xs: Vec<f64> = s
                        .runs
                        .iter()
                        .map(|r| axis(study, fa, r.levels[ia]))
                        .collect();
                    let ys: Vec<f64> = s
                        .runs
                        .iter()
                        .map(|r| axis(study, fb, r.levels[ib]))
                        .collect();
                    let span = |v: &[f64]| {
                        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                        if hi > lo { hi - lo } else { 1.0 }
                    };
                    let (dx, dy) = (CROSS * span(&xs), CROSS * span(&ys));
                    let crosses = |style: Style, keep: &dyn Fn(Status) -> bool| {
                        let mut line = Line {
                            style,
                            x: Vec::new(),
                            y: Vec::new(),
                        };
                        for (r, (&x, &y)) in s.runs.iter().zip(xs.iter().zip(&ys)) {
                            if !keep(r.status) {
                                continue;
                            }
                            line.x.extend([x - dx, x + dx, f64::NAN]);
                            line.y.extend([y, y, f64::NAN]);
                            // A completed run is a dash, the others a cross.
                            if r.status != Status::Completed {
                                line.x.extend([x, x, f64::NAN]);
                                line.y.extend([y - dy, y + dy, f64::NAN]);
                            }
                        }
                        line
                    };
                    let diverged = s
                        .runs
                        .iter()
                        .filter(|r| matches!(r.status, Status::Diverged(_)))
                        .count();
                    Panel {
                        title: format!(
                            "{}: {diverged} of {} diverged",
                            TOOLS[s.tool],
                            s.runs.len()
                        ),
                        x_label: axis_label(study, fa),
                        y_label: axis_label(study, fb),
                        lines: vec![
                            crosses(COMPLETED, &|st| st == Status::Completed),
                            crosses(DIVERGED, &|st| matches!(st, Status::Diverged(_))),
                            crosses(FAILED, &|st| st == Status::Failed),
                        ],
                        note: None,
                    }
                })
                .collect();
            let title = format!(
                "Stability map, {} × {}, {} (Latin hypercube over all factors)",
                study.factors[fa].title, study.factors[fb].title, environment.title
            );
            out.push((
                format!("map-{a}-{b}-{}.svg", environment.key),
                title.clone(),
                Figure {
                    title,
                    columns: 3,
                    panels,
                    legend: vec![
                        ("completed".into(), COMPLETED),
                        ("diverged".into(), DIVERGED),
                        ("failed".into(), FAILED),
                    ],
                },
            ));
        }
    }
    out
}
