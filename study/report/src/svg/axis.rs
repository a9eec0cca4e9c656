//! An axis's scale, its range from the data, and its ticks: "nice" steps on a linear
//! axis, decades (and 2, 5 between where they fit) on a log axis, thinned until their
//! labels do not run into each other.

/// How values map onto an axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scale {
    #[default]
    Linear,
    /// Base 10; only positive values are drawn.
    Log,
}

/// The values an axis spans, in its scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
}

impl Span {
    /// Where `v` lies between the ends, 0 at `lo` and 1 at `hi` (NaN where the scale has
    /// no place for it: zero or below on a log axis).
    pub fn fraction(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
            Scale::Log if v > 0.0 => (v / self.lo).log10() / (self.hi / self.lo).log10(),
            Scale::Log => f64::NAN,
        }
    }

    /// Whether `v` is inside the span (ends included, to rounding).
    pub fn contains(&self, v: f64) -> bool {
        let f = self.fraction(v);
        (-1e-9..=1.0 + 1e-9).contains(&f)
    }

    /// The span of `values` drawn on `scale`, with a margin so that nothing sits on the
    /// frame: 4 % of the range on a linear axis (a flat signal gets a window of its own
    /// size), whole decades and 2 % on a log axis, so that it has at least two decades
    /// to label. `None` without a value the scale can draw.
    pub fn of(values: impl Iterator<Item = f64>, scale: Scale) -> Option<Span> {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in values.filter(|v| v.is_finite() && (scale == Scale::Linear || *v > 0.0)) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            return None;
        }
        let (lo, hi) = match scale {
            Scale::Linear => {
                let span = hi - lo;
                let size = lo.abs().max(hi.abs());
                if span <= 1e-12 * size || span == 0.0 {
                    let half = if size > 0.0 { 0.05 * size } else { 1.0 };
                    (lo - half, hi + half)
                } else {
                    (lo - 0.04 * span, hi + 0.04 * span)
                }
            }
            Scale::Log => {
                let mut a = lo.log10().floor();
                let mut b = hi.log10().ceil();
                if b - a < 1.0 {
                    a -= 1.0;
                    b += 1.0;
                }
                let pad = 0.02 * (b - a);
                (10f64.powf(a - pad), 10f64.powf(b + pad))
            }
        };
        Some(Span { lo, hi, scale })
    }
}

/// A tick mark; labelled ones carry their text.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub label: Option<String>,
    /// A power of ten on a log axis (the figure check counts these).
    pub decade: bool,
}

/// Gap (px) kept between two neighbouring tick labels.
const LABEL_GAP: f64 = 6.0;

/// The ticks of `span` over `length` px, the most that fit: `extent(label)` is how much
/// of the axis's length a label takes (its width on an x axis, its height on a y axis).
pub fn ticks(span: &Span, length: f64, extent: &dyn Fn(&str) -> f64) -> Vec<Tick> {
    let candidates = match span.scale {
        Scale::Linear => linear_candidates(span),
        Scale::Log => log_candidates(span),
    };
    let fits = |ticks: &[Tick]| {
        let labelled: Vec<(f64, f64)> = ticks
            .iter()
            .filter_map(|t| {
                let label = t.label.as_deref()?;
                Some((span.fraction(t.value) * length, extent(label)))
            })
            .collect();
        labelled
            .windows(2)
            .all(|w| (w[1].0 - w[0].0).abs() >= 0.5 * (w[0].1 + w[1].1) + LABEL_GAP)
    };
    let last = candidates.len() - 1;
    candidates
        .into_iter()
        .enumerate()
        .find(|(i, c)| *i == last || fits(c))
        .map(|(_, c)| c)
        .unwrap_or_default()
}

/// Linear ticks from about five down to two, every one labelled.
fn linear_candidates(span: &Span) -> Vec<Vec<Tick>> {
    [5.0, 4.0, 3.0, 2.0, 1.0]
        .iter()
        .map(|&target| {
            let (values, step) = nice_ticks(span.lo, span.hi, target);
            values
                .into_iter()
                .map(|value| Tick {
                    value,
                    label: Some(tick_label(value, step)),
                    decade: false,
                })
                .collect()
        })
        .collect()
}

/// Log ticks, most detailed first: decades with 2 and 5 labelled; decades labelled and
/// 2, 5 marked; then every 2nd, 3rd, 5th, 10th decade labelled; the others marked. All
/// labels of an axis are plain numbers or all powers of ten, whichever its range needs.
fn log_candidates(span: &Span) -> Vec<Vec<Tick>> {
    let first = span.lo.log10().floor() as i32;
    let last = span.hi.log10().ceil() as i32;
    let lowest = (span.lo.log10() - 1e-9).ceil() as i32;
    let highest = (span.hi.log10() + 1e-9).floor() as i32;
    let powers = !(PLAIN_DECADES.contains(&lowest) && PLAIN_DECADES.contains(&highest));
    let tick = |m: u32, k: i32, labelled: bool| Tick {
        value: f64::from(m) * 10f64.powi(k),
        label: labelled.then(|| log_label(m, k, powers)),
        decade: m == 1,
    };
    let inside = |t: &Tick| span.contains(t.value);
    let mut out = Vec::new();
    for with_minor_labels in [true, false] {
        out.push(
            (first..=last)
                .flat_map(|k| [1, 2, 5].map(|m| tick(m, k, m == 1 || with_minor_labels)))
                .filter(inside)
                .collect(),
        );
    }
    for every in [2, 3, 5, 10] {
        out.push(
            (first..=last)
                .map(|k| tick(1, k, k.rem_euclid(every) == 0))
                .filter(inside)
                .collect(),
        );
    }
    out
}

/// Decades whose labels are plain numbers, 0.001 to 1000.
const PLAIN_DECADES: std::ops::RangeInclusive<i32> = -3..=3;

/// `m` × 10^`k` as a tick label: a plain number (0.02, 5, 2000) or with a power of ten
/// (10⁻⁶, 2×10⁻⁶, 10⁰).
pub fn log_label(m: u32, k: i32, powers: bool) -> String {
    if !powers {
        let value = f64::from(m) * 10f64.powi(k);
        let decimals = (-k).max(0) as usize;
        return format!("{value:.decimals$}");
    }
    let power = format!("10{}", superscript(k));
    if m == 1 {
        power
    } else {
        format!("{m}×{power}")
    }
}

fn superscript(k: i32) -> String {
    k.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'][d as usize - '0' as usize],
        })
        .collect()
}

/// "Nice" tick positions covering [lo, hi]: steps of 1, 2, 2.5 or 5 × 10ᵏ, about
/// `target` of them.
pub fn nice_ticks(lo: f64, hi: f64, target: f64) -> (Vec<f64>, f64) {
    let span = hi - lo;
    if !(span.is_finite() && span > 0.0) {
        return (vec![lo], 1.0);
    }
    let raw = span / target;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(ticks: &[Tick]) -> Vec<&str> {
        ticks.iter().filter_map(|t| t.label.as_deref()).collect()
    }

    #[test]
    fn nice_linear_ticks() {
        let (t, step) = nice_ticks(0.0, 2.0, 5.0);
        assert_eq!(step, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0]);
        let (t, step) = nice_ticks(-396.5, 206.2, 5.0);
        assert_eq!(step, 200.0);
        assert_eq!(t, vec![-200.0, 0.0, 200.0]);
        assert_eq!(tick_label(0.25, 0.25), "0.25");
        assert_eq!(tick_label(-1e-17, 0.1), "0.0");
        assert_eq!(tick_label(-200.0, 200.0), "−200");
        assert_eq!(nice_ticks(1.0, 1.0, 5.0).0, vec![1.0]);
    }

    #[test]
    fn linear_ticks_thin_out_until_their_labels_fit() {
        let span = Span {
            lo: 0.0,
            hi: 2.0,
            scale: Scale::Linear,
        };
        let wide = ticks(&span, 400.0, &|_| 20.0);
        assert_eq!(labels(&wide), ["0.0", "0.5", "1.0", "1.5", "2.0"]);
        // 5 labels of 40 px do not fit in 120 px: fewer, further apart.
        let narrow = ticks(&span, 120.0, &|_| 40.0);
        assert_eq!(labels(&narrow), ["0", "1", "2"]);
    }

    #[test]
    fn log_spans_cover_whole_decades() {
        let s = Span::of([0.012, 3.0, -1.0, f64::NAN].into_iter(), Scale::Log).unwrap();
        let (a, b) = (s.lo.log10(), s.hi.log10());
        assert!((a + 2.06).abs() < 1e-9 && (b - 1.06).abs() < 1e-9, "{s:?}");
        // One value still gets two decades: the ones around it, or around a decade.
        let one = Span::of([5.0].into_iter(), Scale::Log).unwrap();
        assert!(one.lo < 1.0 && one.lo > 0.9 && one.hi > 10.0, "{one:?}");
        let ten = Span::of([10.0].into_iter(), Scale::Log).unwrap();
        assert!(ten.lo < 1.0 && ten.hi > 100.0, "{ten:?}");
        assert!(Span::of([0.0, -2.0].into_iter(), Scale::Log).is_none());
        assert!(s.fraction(-1.0).is_nan());
    }

    #[test]
    fn log_ticks_label_decades_then_two_and_five_where_they_fit() {
        let span = Span {
            lo: 0.1,
            hi: 10.0,
            scale: Scale::Log,
        };
        let roomy = ticks(&span, 400.0, &|_| 12.0);
        assert_eq!(labels(&roomy), ["0.1", "0.2", "0.5", "1", "2", "5", "10"]);
        let tight = ticks(&span, 60.0, &|_| 12.0);
        assert_eq!(labels(&tight), ["0.1", "1", "10"]);
        assert_eq!(tight.iter().filter(|t| t.decade).count(), 3);
        // Twelve decades in 100 px: every third labelled, the rest marked.
        let wide = Span {
            lo: 1e-9,
            hi: 1e3,
            scale: Scale::Log,
        };
        let t = ticks(&wide, 100.0, &|_| 13.0);
        assert_eq!(labels(&t), ["10⁻⁹", "10⁻⁶", "10⁻³", "10⁰", "10³"]);
        assert_eq!(t.len(), 13);
    }

    #[test]
    fn log_labels_are_numbers_in_the_unit() {
        assert_eq!(log_label(1, -3, false), "0.001");
        assert_eq!(log_label(5, 0, false), "5");
        assert_eq!(log_label(2, 3, false), "2000");
        assert_eq!(log_label(1, -8, true), "10⁻⁸");
        assert_eq!(log_label(5, 4, true), "5×10⁴");
        assert_eq!(log_label(1, 0, true), "10⁰");
        // An axis from 10⁻⁸ to 10⁻³ labels them all as powers.
        let span = Span {
            lo: 1e-8,
            hi: 1e-3,
            scale: Scale::Log,
        };
        let t = ticks(&span, 100.0, &|_| 12.0);
        assert_eq!(labels(&t), ["10⁻⁸", "10⁻⁷", "10⁻⁶", "10⁻⁵", "10⁻⁴", "10⁻³"]);
    }
}
