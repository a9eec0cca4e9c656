//! The paper's Figs. 3–18 from our runs: for each family, eight figures with the three
//! tool kinds side by side.

use super::data::{Col, Run};
use super::metrics::{ARM_NAMES, Axis, ForceSource, Quantity, Signal};
use super::svg::{self, BUCKETS, Figure, Key, Line, Panel, Style};
use super::wording::capitalize;

const ACTUAL: Style = Style {
    color: "#1f5fbf",
    dashed: false,
};
const SECOND: Style = Style {
    color: "#e07b00",
    dashed: false,
};
const DESIRED: Style = Style {
    color: "#000000",
    dashed: true,
};

/// A signal over the run's time, drawn in `style`.
fn series(values: &[f64], style: Style) -> (Vec<f64>, Style) {
    (values.to_vec(), style)
}

/// One family's runs, indexed by tool kind.
pub struct FamilyRuns<'a> {
    /// File-name prefix, e.g. `fixed`.
    pub slug: &'static str,
    /// Shown in the titles, e.g. `fixed environment`.
    pub title: &'static str,
    /// The paper's first figure number of this family (3 or 11), if it has figures.
    pub first_paper_figure: Option<u32>,
    /// Whether its force figures show the regulation after the contact window (the
    /// variable runs, which regulate for 20 s after it).
    pub regulation: bool,
    pub runs: [Option<&'a Run>; 3],
}

/// The eight figure kinds, in the paper's order.
const KINDS: [(&str, &str); 8] = [
    ("xy-path", "end-effector x–y path"),
    ("position", "position tracking"),
    ("position-error", "position errors"),
    ("velocity", "velocity tracking"),
    ("velocity-error", "velocity errors"),
    ("force", "force tracking"),
    ("force-error", "force errors"),
    ("torque", "joint torques"),
];

/// Every figure of `family`: (file name, title, figure).
pub fn figures(family: &FamilyRuns) -> Vec<(String, String, Figure)> {
    KINDS
        .iter()
        .enumerate()
        .map(|(i, (slug, what))| {
            let paper = match family.first_paper_figure {
                Some(first) => format!(" (cf. the paper's Fig. {})", first + i as u32),
                None => String::new(),
            };
            let title = format!("{}: {what}{paper}", capitalize(family.title));
            let file = format!("{}-{slug}.svg", family.slug);
            let figure = build(slug, title.clone(), family);
            (file, title, figure)
        })
        .collect()
}

/// The part of a run a row of panels shows.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Window {
    Whole,
    /// From [`BEFORE_CONTACT`] before the run's first contact to [`AFTER_CONTACT`] after.
    Contact,
    /// From the end of the contact window to the end of the run, at a range that shows
    /// at least ±[`REGULATION_HALF_RANGE`] around the force the controller regulates to
    /// (the desired force, or zero for an error).
    Regulation {
        desired: bool,
    },
}

/// The contact window around the first contact (s).
const BEFORE_CONTACT: f64 = 0.05;
const AFTER_CONTACT: f64 = 0.3;
/// Half the smallest range of a regulation panel (N): ±1 N shows.
const REGULATION_HALF_RANGE: f64 = 1.5;

/// One row of panels: its heading after the tool's name, its y axis, which of the
/// figure's signal rows it draws, over which window.
struct Row {
    title: String,
    y_label: String,
    signal: usize,
    window: Window,
    /// For a zoomed row: the signals (by index) whose values set its y range; the
    /// others are cut at the frame where they leave it (the whole run shows them).
    range_from: Option<Zoomed>,
}

/// Which signals set a zoomed row's range, and what the heading calls the others.
#[derive(Clone, Copy)]
struct Zoomed {
    signals: &'static [usize],
    others: &'static str,
}

impl Row {
    fn whole(title: &str, y_label: &str, signal: usize) -> Row {
        Row {
            title: title.to_owned(),
            y_label: y_label.to_owned(),
            signal,
            window: Window::Whole,
            range_from: None,
        }
    }
}

/// A figure's rows for a normal and a tangential signal: the normal one also in the
/// contact window and, with `regulation`, after it, where the whole run's range (the
/// initial tangential snap, the impact) would flatten the contact into a line.
fn zoomed_rows(
    family: &FamilyRuns,
    normal: (&str, &str),
    tangential: (&str, &str),
    desired: bool,
    zoomed: Zoomed,
) -> Vec<Row> {
    let mut rows = vec![Row::whole(normal.0, normal.1, 0)];
    let touches = family
        .runs
        .iter()
        .flatten()
        .any(|r| first_contact(r).is_some());
    if touches {
        rows.push(Row {
            title: format!("{} at first contact", normal.0),
            window: Window::Contact,
            range_from: Some(zoomed),
            ..Row::whole("", normal.1, 0)
        });
        if family.regulation {
            rows.push(Row {
                title: format!("{}, regulation", normal.0),
                window: Window::Regulation { desired },
                range_from: Some(zoomed),
                ..Row::whole("", normal.1, 0)
            });
        }
    }
    rows.push(Row::whole(tangential.0, tangential.1, 1));
    rows
}

/// The time of the run's first sample in contact.
fn first_contact(run: &Run) -> Option<f64> {
    let i = run.col(Col::InContact).iter().position(|&c| c > 0.5)?;
    Some(run.time[i])
}

/// The panel of `signals` (each over the run's time) in `window`: the samples in the
/// window decimated on their own, so that a zoomed panel keeps its detail; `None` when
/// the window does not exist in this run (no contact).
fn window_panel(run: &Run, row: &Row, signals: Vec<(Vec<f64>, Style)>) -> Option<(Panel, bool)> {
    let window = row.window;
    let end = *run.time.last()?;
    let (from, to) = match window {
        Window::Whole => (f64::NEG_INFINITY, f64::INFINITY),
        Window::Contact => {
            let t = first_contact(run)?;
            (t - BEFORE_CONTACT, t + AFTER_CONTACT)
        }
        Window::Regulation { .. } => (first_contact(run)? + AFTER_CONTACT, end),
    };
    let keep: Vec<usize> = (0..run.len())
        .filter(|&i| (from..=to).contains(&run.time[i]))
        .collect();
    let t: Vec<f64> = keep.iter().map(|&i| run.time[i]).collect();
    let lines: Vec<Line> = signals
        .into_iter()
        .map(|(values, style)| {
            let v: Vec<f64> = keep.iter().map(|&i| values[i]).collect();
            let (x, y) = svg::decimate(&t, &v, BUCKETS);
            Line { style, x, y }
        })
        .collect();
    let mut panel = Panel {
        lines,
        ..Panel::default()
    };
    if window != Window::Whole {
        panel.x = panel.x.with_range(from.max(run.time[0]), to.min(end));
    }
    // The range: from the signals that set it, never narrower than
    // ±REGULATION_HALF_RANGE around the regulated value in a regulation panel.
    let setting = |i: usize| row.range_from.is_none_or(|z| z.signals.contains(&i));
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    if let Window::Regulation { desired } = window {
        let centre = if desired {
            *run.col(Col::RefFx).last()?
        } else {
            0.0
        };
        range = (
            centre - REGULATION_HALF_RANGE,
            centre + REGULATION_HALF_RANGE,
        );
    }
    for (i, line) in panel.lines.iter().enumerate() {
        if setting(i) {
            for &v in line.y.iter().filter(|v| v.is_finite()) {
                range = (range.0.min(v), range.1.max(v));
            }
        }
    }
    let mut clipped = false;
    if row.range_from.is_some() && range.0 < range.1 {
        let pad = 0.04 * (range.1 - range.0);
        let (lo, hi) = (range.0 - pad, range.1 + pad);
        panel.y = panel.y.with_range(lo, hi);
        clipped = panel
            .lines
            .iter()
            .enumerate()
            .any(|(i, l)| !setting(i) && l.y.iter().any(|&v| v < lo || v > hi));
    }
    Some((panel, clipped))
}

/// Builds a figure of `rows`, three panels each (one per tool); `signals(run, signal)`
/// gives the time series of a row's signal.
fn grid(
    title: String,
    legend: Vec<(String, Key)>,
    family: &FamilyRuns,
    rows: &[Row],
    x_label: &str,
    signals: impl Fn(&Run, usize) -> Vec<(Vec<f64>, Style)>,
) -> Figure {
    let mut panels = Vec::new();
    for row in rows {
        for (arm, run) in family.runs.iter().enumerate() {
            let letter = (b'a' + arm as u8) as char;
            let title = if row.title.is_empty() {
                format!("({letter}) {}", ARM_NAMES[arm])
            } else {
                format!("({letter}) {}: {}", ARM_NAMES[arm], row.title)
            };
            let (panel, title, note) =
                match run.map(|r| window_panel(r, row, signals(r, row.signal))) {
                    // A zoomed panel that cuts a signal says so in its heading.
                    Some(Some((panel, true))) => {
                        // No-break spaces keep "(… cut)" whole when the heading wraps.
                        let others = row.range_from.map_or("", |z| z.others);
                        let others = others.replace(' ', "\u{a0}");
                        (panel, format!("{title} ({others}\u{a0}cut)"), None)
                    }
                    Some(Some((panel, false))) => (panel, title, None),
                    Some(None) => (Panel::default(), title, Some("no contact in this run")),
                    None => (Panel::default(), title, Some("scenario not run")),
                };
            panels.push(Panel {
                title,
                x: svg::Axis {
                    label: x_label.to_owned(),
                    ..panel.x
                },
                y: svg::Axis {
                    label: row.y_label.clone(),
                    ..panel.y
                },
                note: note.map(str::to_owned),
                ..panel
            });
        }
    }
    Figure::new(title, 3, panels, legend)
}

/// The x–y path figure: one panel per tool, the paths decimated as paths.
fn path_figure(title: String, legend: Vec<(String, Key)>, family: &FamilyRuns) -> Figure {
    let panels = family
        .runs
        .iter()
        .enumerate()
        .map(|(arm, run)| {
            let path = |run: &Run, x: Col, y: Col, style| {
                let (x, y) = svg::decimate_path(run.col(x), run.col(y), BUCKETS);
                Line { style, x, y }
            };
            Panel {
                title: format!("({}) {}", (b'a' + arm as u8) as char, ARM_NAMES[arm]),
                x: svg::Axis::linear("x (m)"),
                y: svg::Axis::linear("y (m)"),
                lines: run
                    .map(|r| {
                        vec![
                            path(r, Col::RefX, Col::RefY, DESIRED),
                            path(r, Col::TipX, Col::TipY, ACTUAL),
                        ]
                    })
                    .unwrap_or_default(),
                note: Some("scenario not run".to_owned()),
                ..Panel::default()
            }
        })
        .collect();
    Figure::new(title, 3, panels, legend)
}

fn build(kind: &str, title: String, family: &FamilyRuns) -> Figure {
    let t = "t (s)";
    let axes = [Axis::Normal, Axis::Tangential];
    let legend = svg::line_keys;
    let tracking = |q: Quantity, unit: &str, title: String, family: &FamilyRuns| {
        let rows = [
            Row::whole("normal x", &format!("x ({unit})"), 0),
            Row::whole("tangential y", &format!("y ({unit})"), 1),
        ];
        grid(
            title,
            legend(&[("actual (tool tip)", ACTUAL), ("desired", DESIRED)]),
            family,
            &rows,
            t,
            |run, row| {
                let axis = axes[row];
                vec![
                    series(
                        &Signal::Desired(q, axis).values(run, ForceSource::Measured),
                        DESIRED,
                    ),
                    series(
                        &Signal::Actual(q, axis).values(run, ForceSource::Measured),
                        ACTUAL,
                    ),
                ]
            },
        )
    };
    let errors = |q: Quantity, unit: &str, title: String, family: &FamilyRuns| {
        let rows = [
            Row::whole("normal x", &format!("e_x ({unit})"), 0),
            Row::whole("tangential y", &format!("e_y ({unit})"), 1),
        ];
        grid(
            title,
            legend(&[("error = desired − actual (tool tip)", ACTUAL)]),
            family,
            &rows,
            t,
            |run, row| {
                vec![series(
                    &Signal::Error(q, axes[row]).values(run, ForceSource::Measured),
                    ACTUAL,
                )]
            },
        )
    };
    match kind {
        "xy-path" => path_figure(
            title,
            legend(&[("actual (tool tip)", ACTUAL), ("desired", DESIRED)]),
            family,
        ),
        "position" => tracking(Quantity::Position, "m", title, family),
        "position-error" => errors(Quantity::Position, "m", title, family),
        "velocity" => tracking(Quantity::Velocity, "m/s", title, family),
        "velocity-error" => errors(Quantity::Velocity, "m/s", title, family),
        "force" => grid(
            title,
            legend(&[
                ("measured contact force f", ACTUAL),
                ("task-space force J⁻ᵀτ", SECOND),
                ("desired", DESIRED),
            ]),
            family,
            // The measured force and the desired one set the zoomed ranges; the
            // task-space force's swings at the impact are cut there.
            &zoomed_rows(
                family,
                ("normal x", "f_x (N)"),
                ("tangential y", "f_y (N)"),
                true,
                Zoomed {
                    signals: &[1, 2],
                    others: "J⁻ᵀτ",
                },
            ),
            t,
            |run, row| {
                let axis = axes[row];
                let q = Quantity::Force;
                vec![
                    series(
                        &Signal::Actual(q, axis).values(run, ForceSource::Task),
                        SECOND,
                    ),
                    series(
                        &Signal::Actual(q, axis).values(run, ForceSource::Measured),
                        ACTUAL,
                    ),
                    series(
                        &Signal::Desired(q, axis).values(run, ForceSource::Measured),
                        DESIRED,
                    ),
                ]
            },
        ),
        "force-error" => grid(
            title,
            legend(&[
                ("f_D − f (measured)", ACTUAL),
                ("f_D − J⁻ᵀτ (task-space)", SECOND),
            ]),
            family,
            &zoomed_rows(
                family,
                ("normal x", "e_fx (N)"),
                ("tangential y", "e_fy (N)"),
                false,
                Zoomed {
                    signals: &[1],
                    others: "f_D − J⁻ᵀτ",
                },
            ),
            t,
            |run, row| {
                let s = Signal::Error(Quantity::Force, axes[row]);
                vec![
                    series(&s.values(run, ForceSource::Task), SECOND),
                    series(&s.values(run, ForceSource::Measured), ACTUAL),
                ]
            },
        ),
        "torque" => grid(
            title,
            legend(&[("τ1 (joint 1)", ACTUAL), ("τ2 (joint 2)", SECOND)]),
            family,
            &[Row::whole("", "τ (N·m)", 0)],
            t,
            |run, _| {
                vec![
                    series(run.col(Col::Tau1), ACTUAL),
                    series(run.col(Col::Tau2), SECOND),
                ]
            },
        ),
        other => unreachable!("unknown figure kind {other}"),
    }
}

#[cfg(test)]
mod tests;
