//! A small hand-written SVG line-plot renderer: a grid of panels with axes, ticks,
//! labels and one legend, enough for the paper's figures.

use std::fmt::Write;

/// Width of every figure (px).
pub const WIDTH: f64 = 900.0;
const ROW_HEIGHT: f64 = 230.0;
const TITLE_HEIGHT: f64 = 30.0;
const LEGEND_HEIGHT: f64 = 24.0;
const MARGIN_LEFT: f64 = 58.0;
const MARGIN_RIGHT: f64 = 10.0;
const MARGIN_TOP: f64 = 20.0;
const MARGIN_BOTTOM: f64 = 36.0;
/// Buckets of the min/max decimation: a line keeps at most two points per bucket for a
/// time series and four for a path, far more than the panel's ~230 px of width.
pub const BUCKETS: usize = 1000;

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

pub struct Panel {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub lines: Vec<Line>,
    /// Shown in the middle of an empty panel (e.g. a scenario that was not run).
    pub note: Option<String>,
}

pub struct Figure {
    pub title: String,
    pub columns: usize,
    /// Row-major.
    pub panels: Vec<Panel>,
    pub legend: Vec<(String, Style)>,
}

/// Keeps, in each of `buckets` runs of consecutive samples, the samples where `y` is
/// smallest and largest (in their original order), so that spikes stay visible; the
/// first and last samples are always kept.
pub fn decimate(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    decimate_by(x, y, buckets, false)
}

/// As [`decimate`], extremes of both coordinates (for x–y paths).
pub fn decimate_path(x: &[f64], y: &[f64], buckets: usize) -> (Vec<f64>, Vec<f64>) {
    decimate_by(x, y, buckets, true)
}

fn decimate_by(x: &[f64], y: &[f64], buckets: usize, both: bool) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    let per_bucket = if both { 4 } else { 2 };
    if n <= per_bucket * buckets.max(1) {
        return (x[..n].to_vec(), y[..n].to_vec());
    }
    let mut keep = Vec::with_capacity(per_bucket * buckets + 2);
    keep.push(0);
    for b in 0..buckets {
        let lo = b * n / buckets;
        let hi = ((b + 1) * n / buckets).max(lo + 1);
        let mut picks = vec![argmin(&y[lo..hi]), argmax(&y[lo..hi])];
        if both {
            picks.push(argmin(&x[lo..hi]));
            picks.push(argmax(&x[lo..hi]));
        }
        picks.sort_unstable();
        picks.dedup();
        keep.extend(picks.into_iter().map(|i| lo + i));
    }
    keep.push(n - 1);
    keep.dedup();
    (
        keep.iter().map(|&i| x[i]).collect(),
        keep.iter().map(|&i| y[i]).collect(),
    )
}

/// Index of the smallest value; a NaN wins so that a gap is never decimated away.
fn argmin(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x.is_nan() {
            return i;
        }
        if x < v[best] {
            best = i;
        }
    }
    best
}

fn argmax(v: &[f64]) -> usize {
    let mut best = 0;
    for (i, &x) in v.iter().enumerate() {
        if x.is_nan() {
            return i;
        }
        if x > v[best] {
            best = i;
        }
    }
    best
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

/// "Nice" tick positions covering [lo, hi]: steps of 1, 2, 2.5 or 5 × 10ᵏ, about five.
pub fn ticks(lo: f64, hi: f64) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 1.0);
    }
    let raw = span / 5.0;
    let magnitude = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * magnitude)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * magnitude);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    let ticks = (first..=last).map(|k| k as f64 * step).collect();
    (ticks, step)
}

/// A tick label with just enough decimals for `step`.
pub fn tick_label(value: f64, step: f64) -> String {
    let mut decimals = (-step.log10().floor()).max(0.0) as usize;
    if ((step / 10f64.powi(-(decimals as i32))) - 2.5).abs() < 1e-9 {
        decimals += 1;
    }
    let value = if value.abs() < step * 1e-6 {
        0.0
    } else {
        value
    };
    let s = format!("{value:.decimals$}");
    s.replace('-', "−")
}

/// The data range of a panel with 4 % padding; a flat signal gets a unit-sized window.
fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if lo > hi {
        return None;
    }
    let span = hi - lo;
    let scale = lo.abs().max(hi.abs());
    if span <= 1e-12 * scale.max(1e-300) || span == 0.0 {
        let half = if scale > 0.0 { 0.05 * scale } else { 1.0 };
        return Some((lo - half, hi + half));
    }
    Some((lo - 0.04 * span, hi + 0.04 * span))
}

/// Renders the figure as a complete SVG document.
pub fn render(figure: &Figure) -> String {
    let columns = figure.columns.max(1);
    let rows = figure.panels.len().div_ceil(columns).max(1);
    let top = TITLE_HEIGHT + LEGEND_HEIGHT;
    let height = top + rows as f64 * ROW_HEIGHT;
    let cell_width = WIDTH / columns as f64;
    let mut out = String::new();
    let _ = writeln!(out, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="Helvetica, Arial, sans-serif" font-size="11">"#
    );
    let _ = writeln!(
        out,
        r#"<rect x="0" y="0" width="{WIDTH}" height="{height}" fill="white"/>"#
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="19" text-anchor="middle" font-size="14" font-weight="bold">{}</text>"#,
        WIDTH / 2.0,
        escape(&figure.title)
    );
    legend(&mut out, &figure.legend, TITLE_HEIGHT + 14.0);
    for (i, panel) in figure.panels.iter().enumerate() {
        let x0 = (i % columns) as f64 * cell_width;
        let y0 = top + (i / columns) as f64 * ROW_HEIGHT;
        draw_panel(&mut out, panel, x0, y0, cell_width, ROW_HEIGHT);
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

fn legend(out: &mut String, entries: &[(String, Style)], y: f64) {
    // Roughly 6 px per character at 11 px: centre the whole strip.
    let widths: Vec<f64> = entries
        .iter()
        .map(|(label, _)| 34.0 + 6.0 * label.chars().count() as f64 + 18.0)
        .collect();
    let total: f64 = widths.iter().sum();
    let mut x = ((WIDTH - total) / 2.0).max(4.0);
    let _ = writeln!(out, r#"<g class="legend">"#);
    for ((label, style), w) in entries.iter().zip(widths) {
        let _ = writeln!(
            out,
            r#"<line x1="{x:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{}" stroke-width="2"{}/>"#,
            y - 4.0,
            x + 28.0,
            y - 4.0,
            style.color,
            dash(*style)
        );
        let _ = writeln!(
            out,
            r#"<text x="{:.1}" y="{y:.1}">{}</text>"#,
            x + 34.0,
            escape(label)
        );
        x += w;
    }
    let _ = writeln!(out, "</g>");
}

fn draw_panel(out: &mut String, panel: &Panel, x0: f64, y0: f64, w: f64, h: f64) {
    let left = x0 + MARGIN_LEFT;
    let right = x0 + w - MARGIN_RIGHT;
    let top = y0 + MARGIN_TOP;
    let bottom = y0 + h - MARGIN_BOTTOM;
    let _ = writeln!(out, "<g>");
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" font-weight="bold">{}</text>"#,
        (left + right) / 2.0,
        y0 + 13.0,
        escape(&panel.title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{left:.1}" y="{top:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#444" stroke-width="1"/>"##,
        right - left,
        bottom - top
    );
    let xr = range(panel.lines.iter().flat_map(|l| l.x.iter().copied()));
    let yr = range(panel.lines.iter().flat_map(|l| l.y.iter().copied()));
    let (Some((xlo, xhi)), Some((ylo, yhi))) = (xr, yr) else {
        let note = panel.note.as_deref().unwrap_or("no data");
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{:.1}" text-anchor="middle" fill="#888">{}</text>"##,
            (left + right) / 2.0,
            (top + bottom) / 2.0,
            escape(note)
        );
        let _ = writeln!(out, "</g>");
        return;
    };
    let sx = |v: f64| left + (v - xlo) / (xhi - xlo) * (right - left);
    let sy = |v: f64| bottom - (v - ylo) / (yhi - ylo) * (bottom - top);
    // Ticks and grid.
    let (xt, xstep) = ticks(xlo, xhi);
    for t in xt {
        let px = sx(t);
        let _ = writeln!(
            out,
            r##"<line x1="{px:.1}" y1="{top:.1}" x2="{px:.1}" y2="{bottom:.1}" stroke="#e4e4e4"/><line x1="{px:.1}" y1="{bottom:.1}" x2="{px:.1}" y2="{:.1}" stroke="#444"/><text x="{px:.1}" y="{:.1}" text-anchor="middle">{}</text>"##,
            bottom + 4.0,
            bottom + 15.0,
            tick_label(t, xstep)
        );
    }
    let (yt, ystep) = ticks(ylo, yhi);
    for t in yt {
        let py = sy(t);
        let _ = writeln!(
            out,
            r##"<line x1="{left:.1}" y1="{py:.1}" x2="{right:.1}" y2="{py:.1}" stroke="#e4e4e4"/><line x1="{:.1}" y1="{py:.1}" x2="{left:.1}" y2="{py:.1}" stroke="#444"/><text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"##,
            left - 4.0,
            left - 6.0,
            py + 3.5,
            tick_label(t, ystep)
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
        (left + right) / 2.0,
        bottom + 30.0,
        escape(&panel.x_label)
    );
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle" transform="rotate(-90 {:.1} {:.1})">{}</text>"#,
        x0 + 12.0,
        (top + bottom) / 2.0,
        x0 + 12.0,
        (top + bottom) / 2.0,
        escape(&panel.y_label)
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
            if x.is_finite() && y.is_finite() {
                let _ = write!(points, "{:.1},{:.1} ", sx(x), sy(y));
            } else {
                flush(&mut points);
            }
        }
        flush(&mut points);
    }
    let _ = writeln!(out, "</g>");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_spikes_and_ends() {
        let n = 100_000;
        let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
        let mut y = vec![0.0; n];
        y[31_415] = 100.0;
        y[77_777] = -50.0;
        let (dx, dy) = decimate(&x, &y, 500);
        assert!(dx.len() <= 2 * 500 + 2, "{}", dx.len());
        assert!(dy.contains(&100.0) && dy.contains(&-50.0));
        assert_eq!(dx[0], 0.0);
        assert_eq!(*dx.last().unwrap(), (n - 1) as f64);
        assert!(dx.windows(2).all(|w| w[0] < w[1]), "order kept");
        // Short series pass through.
        let (sx, _) = decimate(&x[..10], &y[..10], 500);
        assert_eq!(sx.len(), 10);
        let (px, py) = decimate_path(&x, &y, 100);
        assert!(px.len() <= 4 * 100 + 2);
        assert!(py.contains(&100.0));
    }

    #[test]
    fn nice_ticks() {
        let (t, step) = ticks(0.0, 2.0);
        assert_eq!(step, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        let (t, step) = ticks(-396.5, 206.2);
        assert_eq!(step, 200.0);
        assert_eq!(t, vec![-200.0, 0.0, 200.0]);
        assert_eq!(tick_label(0.25, 0.25), "0.25");
        assert_eq!(tick_label(-1e-17, 0.1), "0.0");
        assert_eq!(tick_label(-200.0, 200.0), "−200");
        assert_eq!(ticks(1.0, 1.0).0, vec![1.0]);
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
