//! The figure check on hand-made SVGs whose answer is known, one of them the layout the
//! robustness figures had before: two rows of panels whose long rotated y titles run
//! into each other.

use super::*;

fn svg(body: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="900" height="560" font-family="Helvetica" font-size="11">
{body}
</svg>"#
    )
}

/// Two stacked panels 230 px apart, each y title longer than its panel, centred on it
/// and turned upright at the same x: the bottom of the upper title runs into the top of
/// the lower one.
fn overlapping_axis_titles() -> String {
    svg(
        r#"<g><text x="12" y="150" text-anchor="middle" transform="rotate(-90 12 150)">log10 of normal force-error std after first contact (N)</text></g>
<g><text x="12" y="380" text-anchor="middle" transform="rotate(-90 12 380)">log10 of tangential position-error std after first contact (m)</text></g>"#,
    )
}

#[test]
fn overlapping_axis_titles_fail() {
    let p = problems(&overlapping_axis_titles());
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(
        p[0].contains("\"log10 of normal force-error std after first contact (N)\" at")
            && p[0].contains("overlaps \"log10 of tangential"),
        "{p:?}"
    );
}

#[test]
fn the_same_titles_apart_pass() {
    let ok = svg(
        r#"<text x="12" y="140" text-anchor="middle" transform="rotate(-90 12 140)">normal force-error std (N)</text>
<text x="12" y="370" text-anchor="middle" transform="rotate(-90 12 370)">tangential position-error std (m)</text>"#,
    );
    assert_eq!(problems(&ok), Vec::<String>::new());
}

#[test]
fn rotated_boxes_stand_upright() {
    let t = text_boxes(&overlapping_axis_titles()).unwrap();
    assert_eq!((t.canvas, t.problems.len()), ((900.0, 560.0), 0));
    let b = &t.boxes[0];
    // Reading upwards: the ink's height is now its width, left of the anchor.
    assert!((b.x0 - (12.0 - 0.8 * 11.0)).abs() < 1e-9, "{b:?}");
    assert!((b.x1 - (12.0 + 0.24 * 11.0)).abs() < 1e-9, "{b:?}");
    let long = text::width(&b.text, 11.0, false);
    assert!((b.y1 - b.y0 - long).abs() < 1e-9 && (b.y0 + b.y1 - 300.0).abs() < 1e-9);
}

#[test]
fn a_text_off_the_canvas_fails() {
    let p = problems(&svg(r#"<text x="895" y="20">wide label</text>"#));
    assert_eq!(p.len(), 1, "{p:?}");
    assert!(p[0].contains("leaves the 900 × 560 canvas"), "{p:?}");
    let p = problems(&svg(r#"<text x="100" y="5" font-size="14">top</text>"#));
    assert!(p[0].contains("leaves"), "{p:?}");
}

#[test]
fn anchors_sizes_and_weights_are_inherited() {
    // Side by side at 11 px they clear; the group's 22 px bold makes them collide.
    let apart =
        r#"<text x="100" y="50" text-anchor="end">left</text><text x="104" y="50">right</text>"#;
    assert_eq!(problems(&svg(apart)), Vec::<String>::new());
    let big = format!(r#"<g font-size="22" font-weight="bold" text-anchor="middle">{apart}</g>"#);
    let p = problems(&svg(&big));
    assert_eq!(p.len(), 1, "{p:?}");
    // Entities count as the characters they stand for.
    let t = text_boxes(&svg(r#"<text x="0" y="20">a &amp; b</text>"#)).unwrap();
    assert_eq!(t.boxes[0].text, "a & b");
}

#[test]
fn a_log_axis_needs_two_labelled_decades() {
    let axis = |labels: &str| {
        svg(&format!(
            r#"<g class="axis log-axis" data-axis="y">{labels}</g>"#
        ))
    };
    let one = axis(r#"<text x="50" y="100" class="decade">1</text><text x="50" y="140">2</text>"#);
    let p = problems(&one);
    assert_eq!(p, ["a log y axis labels 1 decade(s), fewer than two"]);
    let two = axis(
        r#"<text x="50" y="100" class="decade">1</text><text x="50" y="140" class="decade">10</text>"#,
    );
    assert_eq!(problems(&two), Vec::<String>::new());
}

#[test]
fn what_it_cannot_read_is_a_problem() {
    assert!(problems("<svg><text>").len() == 1);
    let skewed = svg(r#"<text x="10" y="20" transform="skewX(30)">a</text>"#);
    assert!(problems(&skewed)[0].contains("not a rotate or translate"));
}
