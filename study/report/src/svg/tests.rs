//! The renderer: layouts that the figure check passes, log axes labelled in the unit.

use super::*;

fn series(x: &[f64], y: &[f64], color: &'static str) -> Line {
    Line {
        style: Style {
            color,
            dashed: false,
        },
        x: x.to_vec(),
        y: y.to_vec(),
    }
}

/// The robustness figure that motivated the check: long metric names as axis titles, a
/// log panel spanning four decades, two rows of two panels.
fn metric_figure() -> Figure {
    let x = [0.0, 1.0, 2.0, 5.0];
    let panel = |title: &str, y_label: &str, y: Axis, values: [f64; 4]| Panel {
        title: title.into(),
        x: Axis::linear(format!("force-sensor delay (ms), {y_label}")),
        y: Axis {
            label: y_label.into(),
            ..y
        },
        lines: vec![series(&x, &values, "#000000")],
        ..Panel::default()
    };
    Figure::new(
        "Force-sensor delay, fixed wall".into(),
        2,
        vec![
            panel(
                "Normal force-error std after first contact",
                "normal force-error std after first contact (N)",
                Axis::log(""),
                [0.13, 1.0, 4.0, 18.0],
            ),
            panel(
                "Peak impact force",
                "peak impact force (N)",
                Axis::linear(""),
                [10.0, 20.0, 40.0, 63.0],
            ),
            panel(
                "Tangential position-error std after first contact",
                "tangential position-error std after first contact (m)",
                Axis::log(""),
                [1.7e-8, 1e-6, 1e-5, 3e-4],
            ),
            panel(
                "Diverged fraction",
                "diverged fraction",
                Axis::linear("").with_range(0.0, 1.0),
                [0.0; 4],
            ),
        ],
        line_keys(&[(
            "rigid",
            Style {
                color: "#000000",
                dashed: false,
            },
        )]),
    )
}

#[test]
fn long_titles_wrap_and_nothing_overlaps() {
    let svg = render(&metric_figure());
    assert_eq!(check::problems(&svg), Vec::<String>::new());
    // The long y title is on two lines, both upright.
    assert!(
        svg.contains(">normal force-error std after first</text>")
            || svg.contains(">normal force-error std after</text>"),
        "{svg}"
    );
}

#[test]
fn log_axes_are_labelled_in_the_unit() {
    let svg = render(&metric_figure());
    assert_eq!(svg.matches(r#"class="axis log-axis""#).count(), 2);
    for label in [
        ">0.1</text>",
        ">1</text>",
        ">10</text>",
        ">10⁻⁸</text>",
        ">10⁻⁴</text>",
    ] {
        assert!(svg.contains(label), "{label} missing");
    }
    assert!(!svg.contains("log10"));
}

#[test]
fn a_zoomed_axis_takes_the_other_range_from_the_data_inside_it() {
    let t: Vec<f64> = (0..=100).map(|i| i as f64 / 10.0).collect();
    // A snap of −300 at t = 0, then 10 ± 0.5.
    let f: Vec<f64> = t
        .iter()
        .map(|&t| {
            if t < 0.5 {
                -300.0
            } else {
                10.0 + 0.5 * t.sin()
            }
        })
        .collect();
    let panel = Panel {
        x: Axis::linear("t (s)").with_range(2.0, 8.0),
        y: Axis::linear("f (N)"),
        lines: vec![series(&t, &f, "#1f5fbf")],
        ..Panel::default()
    };
    let (x, y) = spans(&panel).unwrap();
    assert_eq!((x.lo, x.hi), (2.0, 8.0));
    assert!(y.lo > 9.0 && y.hi < 11.0, "{y:?}");
    // Lines are clipped to the plot area.
    let svg = render(&Figure::new("zoom".into(), 1, vec![panel], Vec::new()));
    assert!(svg.contains(r#"<g clip-path="url(#plot0)">"#));
    assert_eq!(check::problems(&svg), Vec::<String>::new());
}

#[test]
fn markers_legend_and_colour_bar_are_drawn() {
    let scale = Diverging { limit: 4.0 };
    let points = [(0.1, 1.0, 0.5), (1.0, 2.0, 1.0), (10.0, 3.0, 3.0)]
        .map(|(x, y, r)| Point {
            x,
            y,
            marker: Marker {
                shape: Shape::Dot,
                color: scale.colour(r),
            },
        })
        .into_iter()
        .collect();
    let mut figure = Figure::new(
        "map".into(),
        1,
        vec![Panel {
            x: Axis::log("K̂_env / K_env"),
            y: Axis::linear("delay (ms)"),
            points,
            ..Panel::default()
        }],
        vec![(
            "diverged".into(),
            Key::Marker(Marker {
                shape: Shape::Cross,
                color: "#000000".into(),
            }),
        )],
    );
    figure.colour_bar = Some(ColourBar {
        title: "spring ÷ rigid".into(),
        scale,
        ticks: vec![(0.25, "×¼".into()), (1.0, "×1".into()), (4.0, "×4".into())],
        low: "lower: helps".into(),
        high: "higher: hurts".into(),
    });
    let svg = render(&figure);
    assert_eq!(svg.matches("<circle").count(), 3);
    assert!(svg.contains(&format!(r#"fill="{}""#, scale.colour(0.5))));
    assert!(svg.contains(r#"<g class="colour-bar">"#) && svg.contains("<path d="));
    assert_eq!(check::problems(&svg), Vec::<String>::new());
}

#[test]
fn escapes_markup() {
    assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
}
