//! A small hand-written SVG plot renderer: a grid of panels with linear or log axes,
//! lines and markers, a legend and an optional colour bar, enough for the report's
//! figures. Every margin is laid out from the estimated size of the text it holds
//! ([`text`]), titles wrap to their panel, and tick labels thin out until they fit, so
//! that no two labels overlap; [`check`] verifies that on the SVG itself.

mod axis;
pub mod check;
mod colour;
mod decimate;
mod text;

pub use axis::Scale;
use axis::{Span, Tick};
pub use colour::Diverging;
pub use decimate::{BUCKETS, decimate, decimate_path};
use std::fmt::Write;

/// Width of every figure (px).
pub const WIDTH: f64 = 900.0;
/// Height of a row of panels unless a figure sets its own (px).
pub const ROW_HEIGHT: f64 = 230.0;
/// The font size of every label but the figure's title (px), and a line of it.
const FONT: f64 = 11.0;
const LINE: f64 = 13.0;
const TITLE_FONT: f64 = 14.0;
const TICK_LENGTH: f64 = 4.0;

/// Style of one line, shared between a line and its legend entry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Style {
    pub color: &'static str,
    pub dashed: bool,
}

pub struct Line {
    pub style: Style,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
}

/// The shape of a point marker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Filled with the marker's colour, thinly outlined (a value on a colour scale).
    Dot,
    /// An open diamond.
    Diamond,
    Cross,
    Plus,
    Square,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    pub shape: Shape,
    pub color: String,
}

pub struct Point {
    pub x: f64,
    pub y: f64,
    pub marker: Marker,
}

/// One axis of a panel.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Axis {
    /// Its title: what is plotted and the unit.
    pub label: String,
    pub scale: Scale,
    /// The shown range; by default the data's (on the other axis, the data inside this
    /// axis's range).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    pub fn linear(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            ..Axis::default()
        }
    }

    pub fn log(label: impl Into<String>) -> Axis {
        Axis {
            label: label.into(),
            scale: Scale::Log,
            range: None,
        }
    }

    pub fn with_range(self, lo: f64, hi: f64) -> Axis {
        Axis {
            range: Some((lo, hi)),
            ..self
        }
    }
}

#[derive(Default)]
pub struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub lines: Vec<Line>,
    pub points: Vec<Point>,
    /// Shown in the middle of an empty panel (e.g. a scenario that was not run).
    pub note: Option<String>,
}

/// What a legend entry shows beside its label.
#[derive(Clone, Debug, PartialEq)]
pub enum Key {
    Line(Style),
    Marker(Marker),
}

/// A colour bar under the legend: the figure's [`Diverging`] scale, labelled.
pub struct ColourBar {
    pub title: String,
    pub scale: Diverging,
    /// Labelled ratios on the bar.
    pub ticks: Vec<(f64, String)>,
    /// What the blue end and the red end mean.
    pub low: String,
    pub high: String,
}

pub struct Figure {
    pub title: String,
    pub columns: usize,
    /// Height of a row of panels (px), [`ROW_HEIGHT`] for most figures.
    pub row_height: f64,
    /// Row-major.
    pub panels: Vec<Panel>,
    pub legend: Vec<(String, Key)>,
    pub colour_bar: Option<ColourBar>,
}

impl Figure {
    /// A figure with rows of [`ROW_HEIGHT`], no colour bar.
    pub fn new(
        title: String,
        columns: usize,
        panels: Vec<Panel>,
        legend: Vec<(String, Key)>,
    ) -> Figure {
        Figure {
            title,
            columns,
            row_height: ROW_HEIGHT,
            panels,
            legend,
            colour_bar: None,
        }
    }
}

/// Legend entries of lines.
pub fn line_keys(entries: &[(&str, Style)]) -> Vec<(String, Key)> {
    entries
        .iter()
        .map(|(label, style)| ((*label).to_owned(), Key::Line(*style)))
        .collect()
}

/// Escapes text for XML content and attribute values.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}

/// How a text element is set.
#[derive(Clone, Copy)]
struct Font {
    size: f64,
    bold: bool,
}

const PLAIN: Font = Font {
    size: FONT,
    bold: false,
};
const BOLD: Font = Font {
    size: FONT,
    bold: true,
};

#[derive(Clone, Copy)]
enum Anchor {
    Start,
    Middle,
    End,
}

/// Writes one `<text>`; `rotated` turns it a quarter left about its anchor (reading
/// upwards), `class` names its role for the figure check.
#[allow(clippy::too_many_arguments)]
fn text(
    out: &mut String,
    x: f64,
    y: f64,
    anchor: Anchor,
    font: Font,
    rotated: bool,
    class: Option<&str>,
    content: &str,
) {
    let anchor = match anchor {
        Anchor::Start => "",
        Anchor::Middle => r#" text-anchor="middle""#,
        Anchor::End => r#" text-anchor="end""#,
    };
    let weight = if font.bold {
        r#" font-weight="bold""#
    } else {
        ""
    };
    let rotate = if rotated {
        format!(r#" transform="rotate(-90 {x:.1} {y:.1})""#)
    } else {
        String::new()
    };
    let class = class
        .map(|c| format!(r#" class="{c}""#))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        r#"<text x="{x:.1}" y="{y:.1}" font-size="{}"{anchor}{weight}{rotate}{class}>{}</text>"#,
        font.size,
        escape(content)
    );
}

/// Renders the figure as a complete SVG document.
pub fn render(figure: &Figure) -> String {
    let columns = figure.columns.max(1);
    let rows = figure.panels.len().div_ceil(columns).max(1);
    let title_font = Font {
        size: TITLE_FONT,
        bold: true,
    };
    let title = text::wrap(&figure.title, TITLE_FONT, true, WIDTH - 20.0);
    let legend_rows = legend_rows(&figure.legend, WIDTH - 20.0);
    let legend_top = 14.0 + 18.0 * title.len() as f64;
    let bar_top = legend_top + 18.0 * legend_rows.len() as f64;
    let panels_top = bar_top
        + if figure.colour_bar.is_some() {
            50.0
        } else {
            0.0
        }
        + 4.0;
    let height = panels_top + rows as f64 * figure.row_height;
    let cell_width = WIDTH / columns as f64;
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="Helvetica, Arial, sans-serif" font-size="{FONT}">"#
    );
    let _ = writeln!(
        out,
        r#"<rect x="0" y="0" width="{WIDTH}" height="{height}" fill="white"/>"#
    );
    for (i, line) in title.iter().enumerate() {
        let y = 8.0 + 18.0 * i as f64 + TITLE_FONT;
        text(
            &mut out,
            WIDTH / 2.0,
            y,
            Anchor::Middle,
            title_font,
            false,
            None,
            line,
        );
    }
    legend(&mut out, &figure.legend, &legend_rows, legend_top);
    if let Some(bar) = &figure.colour_bar {
        colour_bar(&mut out, bar, bar_top);
    }
    for (i, panel) in figure.panels.iter().enumerate() {
        let cell = Rect {
            x0: (i % columns) as f64 * cell_width,
            y0: panels_top + (i / columns) as f64 * figure.row_height,
            w: cell_width,
            h: figure.row_height,
        };
        draw_panel(&mut out, panel, cell, i);
    }
    out.push_str("</svg>\n");
    out
}

fn dash(style: Style) -> &'static str {
    if style.dashed {
        r#" stroke-dasharray="6,4""#
    } else {
        ""
    }
}

/// Width (px) of a legend key and the gap after its label.
const KEY_WIDTH: f64 = 28.0;
const KEY_GAP: f64 = 6.0;
const ENTRY_GAP: f64 = 18.0;

fn entry_width(label: &str) -> f64 {
    KEY_WIDTH + KEY_GAP + text::width(label, FONT, false)
}

/// The legend's entries (by index) in rows no wider than `max`.
fn legend_rows(entries: &[(String, Key)], max: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = Vec::new();
    let mut used = 0.0;
    for (i, (label, _)) in entries.iter().enumerate() {
        let w = entry_width(label);
        match rows.last_mut() {
            Some(row) if used + ENTRY_GAP + w <= max => {
                row.push(i);
                used += ENTRY_GAP + w;
            }
            _ => {
                rows.push(vec![i]);
                used = w;
            }
        }
    }
    rows
}

fn legend(out: &mut String, entries: &[(String, Key)], rows: &[Vec<usize>], top: f64) {
    let _ = writeln!(out, r#"<g class="legend">"#);
    for (r, row) in rows.iter().enumerate() {
        let total: f64 = row.iter().map(|&i| entry_width(&entries[i].0)).sum::<f64>()
            + ENTRY_GAP * (row.len().saturating_sub(1)) as f64;
        let baseline = top + 18.0 * r as f64 + FONT;
        let mut x = ((WIDTH - total) / 2.0).max(10.0);
        for &i in row {
            let (label, key) = &entries[i];
            let mid = baseline - 4.0;
            match key {
                Key::Line(style) => {
                    let _ = writeln!(
                        out,
                        r#"<line x1="{x:.1}" y1="{mid:.1}" x2="{:.1}" y2="{mid:.1}" stroke="{}" stroke-width="2"{}/>"#,
                        x + KEY_WIDTH,
                        style.color,
                        dash(*style)
                    );
                }
                Key::Marker(marker) => draw_marker(out, x + KEY_WIDTH / 2.0, mid, marker),
            }
            text(
                out,
                x + KEY_WIDTH + KEY_GAP,
                baseline,
                Anchor::Start,
                PLAIN,
                false,
                None,
                label,
            );
            x += entry_width(label) + ENTRY_GAP;
        }
    }
    let _ = writeln!(out, "</g>");
}

/// Width of the colour bar (px) and its number of colour steps.
const BAR_WIDTH: f64 = 300.0;
const BAR_STEPS: usize = 60;

fn colour_bar(out: &mut String, bar: &ColourBar, top: f64) {
    let left = (WIDTH - BAR_WIDTH) / 2.0;
    let bar_top = top + 18.0;
    let _ = writeln!(out, r#"<g class="colour-bar">"#);
    text(
        out,
        WIDTH / 2.0,
        top + FONT,
        Anchor::Middle,
        PLAIN,
        false,
        None,
        &bar.title,
    );
    let step = BAR_WIDTH / BAR_STEPS as f64;
    for i in 0..BAR_STEPS {
        let p = -1.0 + 2.0 * (i as f64 + 0.5) / BAR_STEPS as f64;
        let _ = writeln!(
            out,
            r#"<rect x="{:.2}" y="{bar_top:.1}" width="{:.2}" height="10" fill="{}"/>"#,
            left + i as f64 * step,
            step + 0.3,
            colour::colour_at(p)
        );
    }
    let _ = writeln!(
        out,
        r##"<rect x="{left:.1}" y="{bar_top:.1}" width="{BAR_WIDTH}" height="10" fill="none" stroke="#444" stroke-width="0.6"/>"##
    );
    for (ratio, label) in &bar.ticks {
        let x = left + (bar.scale.position(*ratio) + 1.0) / 2.0 * BAR_WIDTH;
        let _ = writeln!(
            out,
            r##"<line x1="{x:.1}" y1="{:.1}" x2="{x:.1}" y2="{:.1}" stroke="#444"/>"##,
            bar_top + 10.0,
            bar_top + 13.0
        );
        text(
            out,
            x,
            bar_top + 24.0,
            Anchor::Middle,
            PLAIN,
            false,
            None,
            label,
        );
    }
    let mid = bar_top + 9.0;
    text(
        out,
        left - 8.0,
        mid,
        Anchor::End,
        PLAIN,
        false,
        None,
        &bar.low,
    );
    text(
        out,
        left + BAR_WIDTH + 8.0,
        mid,
        Anchor::Start,
        PLAIN,
        false,
        None,
        &bar.high,
    );
    let _ = writeln!(out, "</g>");
}

/// Half the size of a marker (px).
const MARKER: f64 = 3.2;

fn draw_marker(out: &mut String, x: f64, y: f64, marker: &Marker) {
    let (c, r) = (&marker.color, MARKER);
    let _ = match marker.shape {
        Shape::Dot => writeln!(
            out,
            r##"<circle cx="{x:.1}" cy="{y:.1}" r="{r}" fill="{c}" stroke="#555" stroke-width="0.5"/>"##
        ),
        Shape::Diamond => writeln!(
            out,
            r#"<path d="M{x:.1},{:.1}L{:.1},{y:.1}L{x:.1},{:.1}L{:.1},{y:.1}Z" fill="none" stroke="{c}" stroke-width="1.2"/>"#,
            y - r - 0.8,
            x + r + 0.8,
            y + r + 0.8,
            x - r - 0.8
        ),
        Shape::Square => writeln!(
            out,
            r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{c}"/>"#,
            x - r,
            y - r,
            2.0 * r,
            2.0 * r
        ),
        Shape::Cross => writeln!(
            out,
            r#"<path d="M{:.1},{:.1}L{:.1},{:.1}M{:.1},{:.1}L{:.1},{:.1}" stroke="{c}" stroke-width="1.5"/>"#,
            x - r,
            y - r,
            x + r,
            y + r,
            x - r,
            y + r,
            x + r,
            y - r
        ),
        Shape::Plus => writeln!(
            out,
            r#"<path d="M{:.1},{y:.1}L{:.1},{y:.1}M{x:.1},{:.1}L{x:.1},{:.1}" stroke="{c}" stroke-width="1.5"/>"#,
            x - r - 0.6,
            x + r + 0.6,
            y - r - 0.6,
            y + r + 0.6
        ),
    };
}

#[derive(Clone, Copy)]
struct Rect {
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
}

/// The span of an axis: its own range, else that of `values`.
fn span_of(axis: &Axis, values: impl Iterator<Item = f64>) -> Option<Span> {
    match axis.range {
        Some((lo, hi)) => Some(Span {
            lo,
            hi,
            scale: axis.scale,
        }),
        None => Span::of(values, axis.scale),
    }
}

/// The panel's (x, y) spans: y from the data inside the x span when that is given.
fn spans(panel: &Panel) -> Option<(Span, Span)> {
    let xs = panel
        .lines
        .iter()
        .flat_map(|l| l.x.iter().copied())
        .chain(panel.points.iter().map(|p| p.x));
    let x = span_of(&panel.x, xs)?;
    let inside = |px: f64| panel.x.range.is_none() || x.contains(px);
    let ys = panel
        .lines
        .iter()
        .flat_map(|l| l.x.iter().zip(&l.y))
        .chain(panel.points.iter().map(|p| (&p.x, &p.y)))
        .filter(|(px, _)| inside(**px))
        .map(|(_, py)| *py);
    let y = span_of(&panel.y, ys)?;
    Some((x, y))
}

/// Where a panel's plot area sits and what its margins hold.
struct Layout {
    left: f64,
    right: f64,
    top: f64,
    bottom: f64,
    heading: Vec<String>,
    x_title: Vec<String>,
    y_title: Vec<String>,
    x_ticks: Vec<Tick>,
    y_ticks: Vec<Tick>,
}

fn label_height(_: &str) -> f64 {
    FONT * (text::ASCENT + text::DESCENT)
}

fn label_width(label: &str) -> f64 {
    text::width(label, FONT, false)
}

/// Lays out a panel in `cell`: the heading wraps to the cell, the axis titles to their
/// side of the plot, and the left margin makes room for the widest y tick label.
fn layout(panel: &Panel, cell: Rect, spans: Option<(Span, Span)>) -> Layout {
    let heading = if panel.title.is_empty() {
        Vec::new()
    } else {
        text::wrap(&panel.title, FONT, true, cell.w - 16.0)
    };
    let top = cell.y0 + 10.0 + LINE * heading.len() as f64;
    let right = cell.x0 + cell.w - 16.0;
    let mut x_title_lines = 1;
    let mut result = None;
    // Twice: the x title's lines set the bottom, which sets the plot's height, the
    // y ticks, the left margin and so the width the x title wraps to.
    for _ in 0..2 {
        let bottom = cell.y0 + cell.h - (8.0 + TICK_LENGTH + LINE + LINE * x_title_lines as f64);
        let y_title = text::wrap(&panel.y.label, FONT, false, bottom - top);
        let y_ticks = spans
            .map(|(_, y)| axis::ticks(&y, bottom - top, &label_height))
            .unwrap_or_default();
        let widest = y_ticks
            .iter()
            .filter_map(|t| t.label.as_deref())
            .map(label_width)
            .fold(0.0, f64::max);
        let left = cell.x0 + 6.0 + LINE * y_title.len() as f64 + 4.0 + widest + TICK_LENGTH + 4.0;
        let x_title = text::wrap(&panel.x.label, FONT, false, right - left);
        let settled = x_title.len() == x_title_lines;
        x_title_lines = x_title.len();
        let x_ticks = spans
            .map(|(x, _)| axis::ticks(&x, right - left, &label_width))
            .unwrap_or_default();
        result = Some(Layout {
            left,
            right,
            top,
            bottom,
            heading: heading.clone(),
            x_title,
            y_title,
            x_ticks,
            y_ticks,
        });
        if settled {
            break;
        }
    }
    result.expect("laid out at least once")
}

fn draw_panel(out: &mut String, panel: &Panel, cell: Rect, index: usize) {
    let spans = spans(panel);
    let l = layout(panel, cell, spans);
    let _ = writeln!(out, "<g>");
    for (i, line) in l.heading.iter().enumerate() {
        let fits = text::width(line, FONT, true) <= l.right - l.left;
        let centre = if fits {
            (l.left + l.right) / 2.0
        } else {
            cell.x0 + cell.w / 2.0
        };
        let y = cell.y0 + 2.0 + LINE * (i + 1) as f64 - 2.0;
        text(
            out,
            centre,
            y,
            Anchor::Middle,
            BOLD,
            false,
            Some("heading"),
            line,
        );
    }
    let _ = writeln!(
        out,
        r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#444" stroke-width="1"/>"##,
        l.left,
        l.top,
        l.right - l.left,
        l.bottom - l.top
    );
    let Some((xs, ys)) = spans else {
        let note = panel.note.as_deref().unwrap_or("no data");
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#888">{}</text>"##,
            (l.left + l.right) / 2.0,
            (l.top + l.bottom) / 2.0,
            escape(note)
        );
        let _ = writeln!(out, "</g>");
        return;
    };
    let sx = |v: f64| l.left + xs.fraction(v) * (l.right - l.left);
    let sy = |v: f64| l.bottom - ys.fraction(v) * (l.bottom - l.top);
    x_axis(out, &l, &xs, &sx);
    y_axis(out, &l, &ys, &sy);
    // Axis titles: the x title centred under the plot, the y title's lines side by
    // side left of the tick labels, reading upwards.
    for (i, line) in l.x_title.iter().enumerate() {
        let y = l.bottom + TICK_LENGTH + LINE + 2.0 + LINE * (i + 1) as f64 - 2.0;
        text(
            out,
            (l.left + l.right) / 2.0,
            y,
            Anchor::Middle,
            PLAIN,
            false,
            Some("axis-title"),
            line,
        );
    }
    for (i, line) in l.y_title.iter().enumerate() {
        let x = cell.x0 + 6.0 + FONT * text::ASCENT + LINE * i as f64;
        text(
            out,
            x,
            (l.top + l.bottom) / 2.0,
            Anchor::Middle,
            PLAIN,
            true,
            Some("axis-title"),
            line,
        );
    }
    // The data, clipped to the plot area (a zoomed panel cuts its lines at the frame).
    let _ = writeln!(
        out,
        r#"<clipPath id="plot{index}"><rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}"/></clipPath><g clip-path="url(#plot{index})">"#,
        l.left,
        l.top,
        l.right - l.left,
        l.bottom - l.top
    );
    for line in &panel.lines {
        let mut points = String::new();
        let mut flush = |points: &mut String| {
            if !points.is_empty() {
                let _ = writeln!(
                    out,
                    r#"<polyline fill="none" stroke="{}" stroke-width="1.3" stroke-linejoin="round"{} points="{}"/>"#,
                    line.style.color,
                    dash(line.style),
                    points.trim_end()
                );
                points.clear();
            }
        };
        for (&x, &y) in line.x.iter().zip(&line.y) {
            let (px, py) = (sx(x), sy(y));
            if px.is_finite() && py.is_finite() {
                let _ = write!(points, "{px:.1},{py:.1} ");
            } else {
                flush(&mut points);
            }
        }
        flush(&mut points);
    }
    for p in &panel.points {
        let (px, py) = (sx(p.x), sy(p.y));
        if px.is_finite() && py.is_finite() {
            draw_marker(out, px, py, &p.marker);
        }
    }
    let _ = writeln!(out, "</g>\n</g>");
}

/// The group an axis's ticks go in: a log axis is marked so that the figure check can
/// count its labelled decades.
fn axis_group(out: &mut String, span: &Span, which: &str) {
    let class = match span.scale {
        Scale::Linear => "axis",
        Scale::Log => "axis log-axis",
    };
    let _ = writeln!(out, r#"<g class="{class}" data-axis="{which}">"#);
}

/// A labelled tick is longer, its grid line darker, than an unlabelled one.
fn tick_style(tick: &Tick) -> (f64, &'static str) {
    if tick.label.is_some() {
        (TICK_LENGTH, "#e4e4e4")
    } else {
        (0.6 * TICK_LENGTH, "#f1f1f1")
    }
}

fn tick_class(tick: &Tick) -> Option<&'static str> {
    tick.decade.then_some("decade")
}

fn x_axis(out: &mut String, l: &Layout, span: &Span, sx: &dyn Fn(f64) -> f64) {
    axis_group(out, span, "x");
    for t in &l.x_ticks {
        let px = sx(t.value);
        let (length, grid) = tick_style(t);
        let _ = writeln!(
            out,
            r##"<line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="{grid}"/><line x1="{px:.1}" y1="{:.1}" x2="{px:.1}" y2="{:.1}" stroke="#444"/>"##,
            l.top,
            l.bottom,
            l.bottom,
            l.bottom + length
        );
        if let Some(label) = &t.label {
            let y = l.bottom + TICK_LENGTH + FONT * text::ASCENT + 2.0;
            text(
                out,
                px,
                y,
                Anchor::Middle,
                PLAIN,
                false,
                tick_class(t),
                label,
            );
        }
    }
    let _ = writeln!(out, "</g>");
}

fn y_axis(out: &mut String, l: &Layout, span: &Span, sy: &dyn Fn(f64) -> f64) {
    axis_group(out, span, "y");
    for t in &l.y_ticks {
        let py = sy(t.value);
        let (length, grid) = tick_style(t);
        let _ = writeln!(
            out,
            r##"<line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="{grid}"/><line x1="{:.1}" y1="{py:.1}" x2="{:.1}" y2="{py:.1}" stroke="#444"/>"##,
            l.left,
            l.right,
            l.left - length,
            l.left
        );
        if let Some(label) = &t.label {
            // Centred on the tick: the baseline sits below it by half the ink's height.
            let y = py + FONT * (text::ASCENT - text::DESCENT) / 2.0;
            let x = l.left - TICK_LENGTH - 3.0;
            text(out, x, y, Anchor::End, PLAIN, false, tick_class(t), label);
        }
    }
    let _ = writeln!(out, "</g>");
}

#[cfg(test)]
mod tests;
