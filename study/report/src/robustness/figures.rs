//! The study's figures: for each factor and environment, each metric and the diverged
//! fraction against the factor, one line per tool (a metric whose values span orders of
//! magnitude on a log axis); for pairs of factors of the Latin hypercube, a stability
//! map per compliant tool, each point coloured by that tool's force-error std relative
//! to rigid's at the same point ([`versus`]), so that the map shows where the passive
//! DOF helps.

use super::summary::{levels, paired};
use super::{FIGURE_METRICS, Run, Status, Study, TOOLS};
use crate::svg::{
    Axis, ColourBar, Diverging, Figure, Key, Line, Marker, Panel, Point, Shape, Style,
};
use crate::wording::capitalize;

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

/// The metric a stability map colours its points by.
pub const MAP_METRIC: &str = "force_error_std";

/// A metric panel whose positive values span more than this ratio gets a log axis.
pub const LOG_SPAN: f64 = 100.0;

/// Height of a stability map's row of panels (px): nearly square plots.
const MAP_ROW_HEIGHT: f64 = 330.0;

/// The y axis of a metric panel: log if its values are positive and span more than
/// [`LOG_SPAN`].
fn metric_axis(label: String, lines: &[Line]) -> Axis {
    let values = || {
        lines
            .iter()
            .flat_map(|l| l.y.iter().copied())
            .filter(|y| y.is_finite())
    };
    let lo = values().fold(f64::INFINITY, f64::min);
    let hi = values().fold(f64::NEG_INFINITY, f64::max);
    if lo > 0.0 && hi / lo > LOG_SPAN {
        Axis::log(label)
    } else {
        Axis::linear(label)
    }
}

/// A level on a factor's axis, in the unit of [`axis_of`].
pub fn axis(study: &Study, factor: usize, level: f64) -> f64 {
    study.factors[factor].display.axis_value(level)
}

/// A factor's axis: log for a factor whose levels are spaced in the logarithm.
pub fn axis_of(study: &Study, factor: usize) -> Axis {
    let f = &study.factors[factor];
    if f.log {
        Axis::log(f.axis.clone())
    } else {
        Axis::linear(f.axis.clone())
    }
}

fn legend() -> Vec<(String, Key)> {
    TOOLS
        .iter()
        .zip(TOOL_STYLES)
        .map(|(t, s)| (t.to_string(), Key::Line(s)))
        .collect()
}

/// Every figure: (file name, title, figure).
pub fn all(study: &Study) -> Vec<(String, String, Figure)> {
    let mut out = factor_figures(study);
    out.extend(maps(study));
    out
}

/// Each metric and the diverged fraction against each factor run one at a time.
fn factor_figures(study: &Study) -> Vec<(String, String, Figure)> {
    let mut out = Vec::new();
    for (f, factor) in study.factors.iter().enumerate() {
        for (e, environment) in study.environments.iter().enumerate() {
            let sweeps = study.one_factor_sweeps(f, e);
            if sweeps.is_empty() {
                continue;
            }
            let lines_of = |value: &dyn Fn(&super::summary::Level) -> f64| -> Vec<Line> {
                sweeps
                    .iter()
                    .map(|s| {
                        let l = levels(s, study.metrics.len());
                        Line {
                            style: TOOL_STYLES[s.tool],
                            x: l.iter().map(|l| axis(study, f, l.level)).collect(),
                            y: l.iter().map(value).collect(),
                        }
                    })
                    .collect()
            };
            let mut panels = Vec::new();
            for name in FIGURE_METRICS {
                let Some(m) = study.metrics.iter().position(|m| m.name == name) else {
                    continue;
                };
                let metric = &study.metrics[m];
                let lines = lines_of(&|l| l.medians[m]);
                // The long name heads the panel; the axis says what the numbers are.
                panels.push(Panel {
                    title: capitalize(&metric.label),
                    x: axis_of(study, f),
                    y: metric_axis(format!("median over its runs ({})", metric.unit), &lines),
                    lines,
                    note: Some("no completed run".into()),
                    ..Panel::default()
                });
            }
            panels.push(Panel {
                title: "Runs that diverged".into(),
                x: axis_of(study, f),
                y: Axis::linear("fraction of the level's runs").with_range(-0.04, 1.04),
                lines: lines_of(&|l| l.diverged_fraction()),
                ..Panel::default()
            });
            let title = format!("{}, {}", factor.title, environment.title);
            out.push((
                format!("{}-{}.svg", factor.key, environment.key),
                title.clone(),
                Figure::new(title, 2, panels, legend()),
            ));
        }
    }
    out
}

/// How a compliant tool did at a hypercube point against rigid at the same point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Versus {
    /// Both completed with a value of the metric: the tool's over rigid's.
    Ratio(f64),
    /// The tool diverged where rigid completed.
    ToolDiverged,
    /// Rigid diverged where the tool completed.
    RigidDiverged,
    BothDiverged,
    /// Both completed, but one has no value of the metric: its tip never reached the
    /// wall (the metric is taken after first contact).
    NoContact,
    /// A run that could not start.
    Failed,
}

/// `tool` against `rigid` at one point, by metric `m`.
pub fn versus(rigid: &Run, tool: &Run, m: usize) -> Versus {
    let diverged = |r: &Run| matches!(r.status, Status::Diverged(_));
    if rigid.status == Status::Failed || tool.status == Status::Failed {
        return Versus::Failed;
    }
    match (diverged(rigid), diverged(tool)) {
        (true, true) => Versus::BothDiverged,
        (false, true) => Versus::ToolDiverged,
        (true, false) => Versus::RigidDiverged,
        (false, false) => {
            let (a, b) = (rigid.metrics[m], tool.metrics[m]);
            if a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0 {
                Versus::Ratio(b / a)
            } else {
                Versus::NoContact
            }
        }
    }
}

/// The marker of each kind of point but a ratio, and its legend text.
fn marker_of(v: Versus) -> (Marker, &'static str) {
    let m = |shape, color: &str| Marker {
        shape,
        color: color.to_owned(),
    };
    match v {
        Versus::Ratio(_) => (
            m(Shape::Dot, "#f7f7f7"),
            "both completed: coloured by the ratio",
        ),
        Versus::ToolDiverged => (
            m(Shape::Cross, "#8b0000"),
            "this tool diverged, rigid did not",
        ),
        Versus::RigidDiverged => (
            m(Shape::Plus, "#08306b"),
            "rigid diverged, this tool did not",
        ),
        Versus::BothDiverged => (m(Shape::Cross, "#999999"), "both diverged"),
        Versus::NoContact => (m(Shape::Diamond, "#555555"), "a tip never reached the wall"),
        Versus::Failed => (m(Shape::Square, "#000000"), "a run failed to start"),
    }
}

/// The kinds of point the legend lists, in its order.
const LEGEND_KINDS: [Versus; 5] = [
    Versus::ToolDiverged,
    Versus::RigidDiverged,
    Versus::BothDiverged,
    Versus::NoContact,
    Versus::Failed,
];

/// The ticks of the colour bar for `scale`: its ends, 1, and a round factor between.
fn bar_ticks(scale: Diverging) -> Vec<(f64, String)> {
    let l = scale.limit;
    let mid = [
        (5.0, 2.0),
        (10.0, 3.0),
        (20.0, 5.0),
        (50.0, 10.0),
        (100.0, 10.0),
    ]
    .into_iter()
    .find(|(limit, _)| l <= *limit)
    .map(|(_, mid)| mid)
    .filter(|_| l > 2.0);
    // The ends hold every ratio beyond them too.
    let mut ticks = vec![(1.0 / l, "≤"), (1.0, ""), (l, "≥")];
    if let Some(mid) = mid {
        ticks.splice(1..1, [(1.0 / mid, "")]);
        ticks.insert(3, (mid, ""));
    }
    ticks
        .into_iter()
        .map(|(r, beyond)| (r, format!("{beyond}×{}", super::summary::num(r))))
        .collect()
}

/// The stability maps: per pair of [`MAP_PAIRS`] and environment, one panel per
/// compliant tool over the hypercube's points.
fn maps(study: &Study) -> Vec<(String, String, Figure)> {
    let mut out = Vec::new();
    let Some(m) = study.metrics.iter().position(|x| x.name == MAP_METRIC) else {
        return out;
    };
    for (a, b) in MAP_PAIRS {
        let find = |key| study.factors.iter().position(|f| f.key == key);
        let (Some(fa), Some(fb)) = (find(a), find(b)) else {
            continue;
        };
        for (e, environment) in study.environments.iter().enumerate() {
            let sweeps = study.hypercube_sweeps(e);
            let Some(rigid) = sweeps.iter().find(|s| s.tool == 0) else {
                continue;
            };
            let (Some(ia), Some(ib)) = (
                rigid.factors.iter().position(|&x| x == fa),
                rigid.factors.iter().position(|&x| x == fb),
            ) else {
                continue;
            };
            let compliant: Vec<_> = sweeps.iter().filter(|s| s.tool != 0).collect();
            let pairs: Vec<Vec<(&Run, &Run)>> =
                compliant.iter().map(|s| paired(rigid, s)).collect();
            let scale =
                Diverging::covering(pairs.iter().flatten().filter_map(|(r, t)| {
                    match versus(r, t, m) {
                        Versus::Ratio(x) => Some(x),
                        _ => None,
                    }
                }));
            let panels = compliant
                .iter()
                .zip(&pairs)
                .map(|(s, pairs)| map_panel(study, s.tool, pairs, m, scale, (fa, ia), (fb, ib)))
                .collect();
            let title = format!(
                "Stability map, {} × {}, {} (Latin hypercube over all factors)",
                study.factors[fa].title, study.factors[fb].title, environment.title
            );
            // The legend explains the marks the panels have.
            let present = |kind: &Versus| {
                pairs
                    .iter()
                    .flatten()
                    .any(|(r, t)| versus(r, t, m) == *kind)
            };
            let legend = LEGEND_KINDS
                .iter()
                .filter(|v| present(v))
                .map(|&v| {
                    let (marker, label) = marker_of(v);
                    (label.to_owned(), Key::Marker(marker))
                })
                .collect();
            let metric = &study.metrics[m];
            let mut figure = Figure::new(title.clone(), 2, panels, legend);
            figure.row_height = MAP_ROW_HEIGHT;
            figure.colour_bar = Some(ColourBar {
                title: format!(
                    "{} of the compliant tool ÷ rigid's at the same point",
                    metric.label
                ),
                scale,
                ticks: bar_ticks(scale),
                low: "lower: the passive DOF helps".into(),
                high: "higher: it hurts".into(),
            });
            out.push((
                format!("map-{a}-{b}-{}.svg", environment.key),
                title,
                figure,
            ));
        }
    }
    out
}

/// One compliant tool's map: every point where it and rigid ran.
fn map_panel(
    study: &Study,
    tool: usize,
    pairs: &[(&Run, &Run)],
    m: usize,
    scale: Diverging,
    (fa, ia): (usize, usize),
    (fb, ib): (usize, usize),
) -> Panel {
    let mut points = Vec::with_capacity(pairs.len());
    let (mut lower, mut higher, mut ratios) = (0, 0, 0);
    let count = |v: Versus| LEGEND_KINDS.iter().position(|&k| k == v);
    let mut others = [0usize; LEGEND_KINDS.len()];
    for (rigid, run) in pairs {
        let v = versus(rigid, run, m);
        let marker = match v {
            Versus::Ratio(r) => {
                ratios += 1;
                if r < 1.0 - super::summary::SAME_BAND {
                    lower += 1;
                } else if r > 1.0 + super::summary::SAME_BAND {
                    higher += 1;
                }
                Marker {
                    shape: Shape::Dot,
                    color: scale.colour(r),
                }
            }
            other => {
                if let Some(k) = count(other) {
                    others[k] += 1;
                }
                marker_of(other).0
            }
        };
        points.push(Point {
            x: axis(study, fa, run.levels[ia]),
            y: axis(study, fb, run.levels[ib]),
            marker,
        });
    }
    // Ratios first, the rarer marks on top of them.
    points.sort_by_key(|p| p.marker.shape != Shape::Dot);
    let band = super::summary::SAME_BAND * 100.0;
    let mut title = format!(
        "{} vs rigid: lower by over {band:.0} % at {lower}, higher at {higher} of {ratios} points",
        capitalize(TOOLS[tool])
    );
    let diverged = others[0] + others[2];
    if diverged + others[1] > 0 {
        title.push_str(&format!(
            "; diverged at {diverged}, rigid at {}",
            others[1] + others[2]
        ));
    }
    if others[3] > 0 {
        title.push_str(&format!("; {} without contact", others[3]));
    }
    Panel {
        title,
        x: axis_of(study, fa),
        y: axis_of(study, fb),
        points,
        note: Some("no point".into()),
        ..Panel::default()
    }
}
