//! The report's small pieces of wording and number formatting, shared by its sections.

use super::metrics::{ForceSource, Quantity, rows};
use super::stats::{Stats, fmt_value};
use super::{FamilyData, Loaded};

pub(crate) fn ms(x: f64) -> String {
    format!("{:.3}", 1e3 * x)
}

pub(crate) fn opt_time(t: Option<f64>) -> String {
    t.map(|t| format!("{t:.3}"))
        .unwrap_or_else(|| "never".to_owned())
}

/// Per arm, `f(loaded)` joined as "a / b / c" (rigid / spring / spring-damper).
pub(crate) fn per_arm(fd: &FamilyData, f: impl Fn(&Loaded) -> String) -> String {
    fd.runs
        .iter()
        .map(|l| l.map(&f).unwrap_or_else(|| "—".to_owned()))
        .collect::<Vec<_>>()
        .join(" / ")
}

pub(crate) fn stat(
    fd: &FamilyData,
    label: &str,
    q: Quantity,
    source: ForceSource,
) -> Option<Stats> {
    rows(q)
        .into_iter()
        .find(|r| r.label == label)
        .and_then(|r| fd.stats(&r, source))
}

pub(crate) fn v4(s: Option<Stats>, f: impl Fn(&Stats) -> f64) -> String {
    s.map(|s| fmt_value(f(&s)))
        .unwrap_or_else(|| "—".to_owned())
}

/// `s` with its first letter upper case (a title or a sentence made from a lower-case name).
pub(crate) fn capitalize(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
