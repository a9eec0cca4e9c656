//! The paper's Figs. 3–18 from our runs: for each family, eight figures with the three
//! tool kinds side by side.

use super::data::{Col, Run};
use super::markdown::capitalize;
use super::metrics::{ARM_NAMES, Axis, ForceSource, Quantity, Signal};
use super::svg::{self, BUCKETS, Figure, Key, Line, Panel, Style};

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

/// One family's runs, indexed by tool kind.
pub struct FamilyRuns<'a> {
    /// File-name prefix, e.g. `fixed`.
    pub slug: &'static str,
    /// Shown in the titles, e.g. `fixed environment`.
    pub title: &'static str,
    /// The paper's first figure number of this family (3 or 11), if it has figures.
    pub first_paper_figure: Option<u32>,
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

fn series(time: &[f64], values: &[f64], style: Style) -> Line {
    let (x, y) = svg::decimate(time, values, BUCKETS);
    Line { style, x, y }
}

/// Builds a figure with `rows` rows of three panels; `fill(run, row)` gives the lines
/// of one panel and the row's axis label.
fn grid(
    title: String,
    legend: Vec<(String, Key)>,
    family: &FamilyRuns,
    rows: &[(&str, &str)],
    x_label: &str,
    fill: impl Fn(&Run, usize) -> Vec<Line>,
) -> Figure {
    let mut panels = Vec::new();
    for (row, (row_title, y_label)) in rows.iter().enumerate() {
        for (arm, run) in family.runs.iter().enumerate() {
            let letter = (b'a' + arm as u8) as char;
            let title = if row_title.is_empty() {
                format!("({letter}) {}", ARM_NAMES[arm])
            } else {
                format!("({letter}) {}: {row_title}", ARM_NAMES[arm])
            };
            panels.push(Panel {
                title,
                x: svg::Axis::linear(x_label),
                y: svg::Axis::linear(*y_label),
                lines: run.map(|r| fill(r, row)).unwrap_or_default(),
                note: Some("scenario not run".to_owned()),
                ..Panel::default()
            });
        }
    }
    Figure::new(title, 3, panels, legend)
}

fn build(kind: &str, title: String, family: &FamilyRuns) -> Figure {
    let t = "t (s)";
    let axes = [Axis::Normal, Axis::Tangential];
    let legend = svg::line_keys;
    let tracking = |q: Quantity, unit: &str, title: String, family: &FamilyRuns| {
        let rows = [
            ("normal x", format!("x ({unit})")),
            ("tangential y", format!("y ({unit})")),
        ];
        let rows: Vec<(&str, &str)> = rows.iter().map(|(a, b)| (*a, b.as_str())).collect();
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
                        &run.time,
                        &Signal::Desired(q, axis).values(run, ForceSource::Measured),
                        DESIRED,
                    ),
                    series(
                        &run.time,
                        &Signal::Actual(q, axis).values(run, ForceSource::Measured),
                        ACTUAL,
                    ),
                ]
            },
        )
    };
    let errors = |q: Quantity, unit: &str, title: String, family: &FamilyRuns| {
        let rows = [
            ("normal x", format!("e_x ({unit})")),
            ("tangential y", format!("e_y ({unit})")),
        ];
        let rows: Vec<(&str, &str)> = rows.iter().map(|(a, b)| (*a, b.as_str())).collect();
        grid(
            title,
            legend(&[("error = desired − actual (tool tip)", ACTUAL)]),
            family,
            &rows,
            t,
            |run, row| {
                vec![series(
                    &run.time,
                    &Signal::Error(q, axes[row]).values(run, ForceSource::Measured),
                    ACTUAL,
                )]
            },
        )
    };
    match kind {
        "xy-path" => grid(
            title,
            legend(&[("actual (tool tip)", ACTUAL), ("desired", DESIRED)]),
            family,
            &[("", "y (m)")],
            "x (m)",
            |run, _| {
                let path = |x: Col, y: Col, style| {
                    let (x, y) = svg::decimate_path(run.col(x), run.col(y), BUCKETS);
                    Line { style, x, y }
                };
                vec![
                    path(Col::RefX, Col::RefY, DESIRED),
                    path(Col::TipX, Col::TipY, ACTUAL),
                ]
            },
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
            &[("normal x", "f_x (N)"), ("tangential y", "f_y (N)")],
            t,
            |run, row| {
                let axis = axes[row];
                let q = Quantity::Force;
                vec![
                    series(
                        &run.time,
                        &Signal::Actual(q, axis).values(run, ForceSource::Task),
                        SECOND,
                    ),
                    series(
                        &run.time,
                        &Signal::Actual(q, axis).values(run, ForceSource::Measured),
                        ACTUAL,
                    ),
                    series(
                        &run.time,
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
            &[("normal x", "e_fx (N)"), ("tangential y", "e_fy (N)")],
            t,
            |run, row| {
                let s = Signal::Error(Quantity::Force, axes[row]);
                vec![
                    series(&run.time, &s.values(run, ForceSource::Task), SECOND),
                    series(&run.time, &s.values(run, ForceSource::Measured), ACTUAL),
                ]
            },
        ),
        "torque" => grid(
            title,
            legend(&[("τ1 (joint 1)", ACTUAL), ("τ2 (joint 2)", SECOND)]),
            family,
            &[("", "τ (N·m)")],
            t,
            |run, _| {
                vec![
                    series(&run.time, run.col(Col::Tau1), ACTUAL),
                    series(&run.time, run.col(Col::Tau2), SECOND),
                ]
            },
        ),
        other => unreachable!("unknown figure kind {other}"),
    }
}
