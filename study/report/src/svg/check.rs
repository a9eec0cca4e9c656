//! The figure check: whether a reader can read an SVG figure. Every `<text>` gets a box
//! from its position, anchor, rotation, font size and estimated width ([`super::text`],
//! DejaVu Sans, the widest of the fonts a viewer substitutes); no two boxes may
//! overlap, every box must lie inside the canvas, and every log axis (a group of class
//! `log-axis`) must label at least two decades (texts of class `decade`).
//!
//! It reads any SVG whose texts are plain `<text>` elements positioned by `x`, `y` and
//! at most a `rotate` or `translate` transform, with `font-size`, `font-weight` and
//! `text-anchor` on them or on their ancestors: the report's figures and hand-made ones
//! alike.

use super::text;
use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// Overlaps and overhangs up to this (px) are rounding, not a collision.
const TOLERANCE: f64 = 0.5;

/// The box a text's ink takes on the canvas.
#[derive(Clone, Debug, PartialEq)]
pub struct TextBox {
    pub text: String,
    pub x0: f64,
    pub y0: f64,
    pub x1: f64,
    pub y1: f64,
}

impl TextBox {
    fn overlaps(&self, o: &TextBox) -> bool {
        self.x1.min(o.x1) - self.x0.max(o.x0) > TOLERANCE
            && self.y1.min(o.y1) - self.y0.max(o.y0) > TOLERANCE
    }

    fn describe(&self) -> String {
        format!(
            "\"{}\" at ({:.1}, {:.1})–({:.1}, {:.1})",
            self.text, self.x0, self.y0, self.x1, self.y1
        )
    }
}

/// What an open element sets for the texts inside it.
#[derive(Default)]
struct Frame {
    font_size: Option<f64>,
    bold: Option<bool>,
    anchor: Option<String>,
    /// For a log axis: its name and the decades labelled in it so far.
    log_axis: Option<(String, usize)>,
}

/// A `<text>` being read.
struct OpenText {
    x: f64,
    y: f64,
    size: f64,
    bold: bool,
    anchor: String,
    transform: Option<String>,
    decade: bool,
    content: String,
}

fn attribute(e: &BytesStart, name: &str) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| AsRef::<str>::as_ref(&a.key) == name)
        .and_then(|a| {
            a.normalized_value(XmlVersion::Implicit1_0)
                .ok()
                .map(|v| v.into_owned())
        })
}

fn number(e: &BytesStart, name: &str) -> Option<f64> {
    attribute(e, name).and_then(|v| v.trim().trim_end_matches("px").parse().ok())
}

fn classes(e: &BytesStart) -> Vec<String> {
    attribute(e, "class")
        .map(|c| c.split_whitespace().map(str::to_owned).collect())
        .unwrap_or_default()
}

/// What [`text_boxes`] reads from an SVG.
pub struct Texts {
    /// Width and height of the canvas.
    pub canvas: (f64, f64),
    pub boxes: Vec<TextBox>,
    /// What is wrong beyond the boxes: log axes short of decades, unreadable texts.
    pub problems: Vec<String>,
}

/// The canvas size and the boxes of every text of `svg`, or what could not be read.
pub fn text_boxes(svg: &str) -> Result<Texts, String> {
    let mut reader = Reader::from_str(svg);
    let mut stack: Vec<Frame> = Vec::new();
    let mut canvas = None;
    let mut open: Option<OpenText> = None;
    let mut boxes = Vec::new();
    let mut problems = Vec::new();
    loop {
        let event = reader
            .read_event()
            .map_err(|e| format!("not XML at {}: {e}", reader.buffer_position()))?;
        match event {
            Event::Start(e) => {
                let name = AsRef::<str>::as_ref(&e.name()).to_owned();
                if name == "svg" && canvas.is_none() {
                    let w = number(&e, "width").ok_or("the <svg> has no width")?;
                    let h = number(&e, "height").ok_or("the <svg> has no height")?;
                    canvas = Some((w, h));
                }
                let frame = Frame {
                    font_size: number(&e, "font-size"),
                    bold: attribute(&e, "font-weight").map(|w| w == "bold" || w == "700"),
                    anchor: attribute(&e, "text-anchor"),
                    log_axis: classes(&e)
                        .iter()
                        .any(|c| c == "log-axis")
                        .then(|| (attribute(&e, "data-axis").unwrap_or_else(|| "?".into()), 0)),
                };
                stack.push(frame);
                if name == "text" {
                    let inherited = |f: fn(&Frame) -> Option<&str>| {
                        stack.iter().rev().find_map(|fr| f(fr).map(str::to_owned))
                    };
                    open = Some(OpenText {
                        x: number(&e, "x").unwrap_or(0.0),
                        y: number(&e, "y").unwrap_or(0.0),
                        // SVG's default font size is 16 px.
                        size: stack.iter().rev().find_map(|f| f.font_size).unwrap_or(16.0),
                        bold: stack.iter().rev().find_map(|f| f.bold).unwrap_or(false),
                        anchor: inherited(|f| f.anchor.as_deref())
                            .unwrap_or_else(|| "start".into()),
                        transform: attribute(&e, "transform"),
                        decade: classes(&e).iter().any(|c| c == "decade"),
                        content: String::new(),
                    });
                }
            }
            Event::Text(t) => {
                if let Some(o) = open.as_mut() {
                    let raw = AsRef::<str>::as_ref(&t).to_owned();
                    let unescaped = quick_xml::escape::unescape(&raw)
                        .map(|c| c.into_owned())
                        .unwrap_or(raw);
                    o.content.push_str(&unescaped);
                }
            }
            Event::GeneralRef(r) => {
                if let Some(o) = open.as_mut() {
                    let name = AsRef::<str>::as_ref(&r).to_owned();
                    let entity = format!("&{name};");
                    let resolved = quick_xml::escape::unescape(&entity)
                        .map(|c| c.into_owned())
                        .unwrap_or(entity);
                    o.content.push_str(&resolved);
                }
            }
            Event::End(e) => {
                if AsRef::<str>::as_ref(&e.name()) == "text"
                    && let Some(o) = open.take()
                {
                    if o.decade
                        && let Some((_, n)) =
                            stack.iter_mut().rev().find_map(|f| f.log_axis.as_mut())
                    {
                        *n += 1;
                    }
                    match text_box(&o) {
                        Ok(b) if !b.text.trim().is_empty() => boxes.push(b),
                        Ok(_) => {}
                        Err(e) => problems.push(e),
                    }
                }
                if let Some(frame) = stack.pop()
                    && let Some((axis, decades)) = frame.log_axis
                    && decades < 2
                {
                    problems.push(format!(
                        "a log {axis} axis labels {decades} decade(s), fewer than two"
                    ));
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let canvas = canvas.ok_or("no <svg> element")?;
    Ok(Texts {
        canvas,
        boxes,
        problems,
    })
}

/// The box of a text: its width from the estimate, its height from the font's ink,
/// moved by its anchor and turned by its transform.
fn text_box(o: &OpenText) -> Result<TextBox, String> {
    let w = text::width(&o.content, o.size, o.bold);
    let x0 = match o.anchor.as_str() {
        "middle" => o.x - w / 2.0,
        "end" => o.x - w,
        _ => o.x,
    };
    let (y0, y1) = (o.y - text::ASCENT * o.size, o.y + text::DESCENT * o.size);
    let corners = [(x0, y0), (x0 + w, y0), (x0, y1), (x0 + w, y1)];
    let moved: Vec<(f64, f64)> = match o.transform.as_deref().map(str::trim) {
        None | Some("") => corners.to_vec(),
        Some(t) => {
            let (f, args) = t
                .strip_suffix(')')
                .and_then(|t| t.split_once('('))
                .ok_or_else(|| format!("text \"{}\": unreadable transform {t}", o.content))?;
            let args: Vec<f64> = args
                .split(|c: char| c == ',' || c.is_whitespace())
                .filter(|a| !a.is_empty())
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|_| format!("text \"{}\": unreadable transform {t}", o.content))?;
            match (f.trim(), args.as_slice()) {
                ("rotate", [a, rest @ ..]) if rest.is_empty() || rest.len() == 2 => {
                    let (cx, cy) = if rest.is_empty() {
                        (0.0, 0.0)
                    } else {
                        (rest[0], rest[1])
                    };
                    let (sin, cos) = a.to_radians().sin_cos();
                    corners
                        .iter()
                        .map(|&(x, y)| {
                            let (dx, dy) = (x - cx, y - cy);
                            (cx + dx * cos - dy * sin, cy + dx * sin + dy * cos)
                        })
                        .collect()
                }
                ("translate", [tx, rest @ ..]) if rest.len() <= 1 => {
                    let ty = rest.first().copied().unwrap_or(0.0);
                    corners.iter().map(|&(x, y)| (x + tx, y + ty)).collect()
                }
                _ => {
                    return Err(format!(
                        "text \"{}\": transform {t} is not a rotate or translate",
                        o.content
                    ));
                }
            }
        }
    };
    let xs = moved.iter().map(|p| p.0);
    let ys = moved.iter().map(|p| p.1);
    Ok(TextBox {
        text: o.content.clone(),
        x0: xs.clone().fold(f64::INFINITY, f64::min),
        x1: xs.fold(f64::NEG_INFINITY, f64::max),
        y0: ys.clone().fold(f64::INFINITY, f64::min),
        y1: ys.fold(f64::NEG_INFINITY, f64::max),
    })
}

/// Everything that makes `svg` hard to read: overlapping texts, texts outside the
/// canvas, log axes with fewer than two labelled decades, and what could not be read.
/// Empty for a readable figure.
pub fn problems(svg: &str) -> Vec<String> {
    let Texts {
        canvas: (w, h),
        boxes,
        mut problems,
    } = match text_boxes(svg) {
        Ok(parsed) => parsed,
        Err(e) => return vec![e],
    };
    for b in &boxes {
        if b.x0 < -TOLERANCE || b.y0 < -TOLERANCE || b.x1 > w + TOLERANCE || b.y1 > h + TOLERANCE {
            problems.push(format!("{} leaves the {w} × {h} canvas", b.describe()));
        }
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if a.overlaps(b) {
                problems.push(format!("{} overlaps {}", a.describe(), b.describe()));
            }
        }
    }
    problems
}

#[cfg(test)]
mod tests;
