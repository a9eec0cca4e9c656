//! A small timing harness: calibrated batches, warm-up, repeated runs, median and min;
//! the result table and its JSON form.

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Timings of repeated runs, in seconds per operation.
#[derive(Clone, Debug)]
pub struct Stats {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    /// Repetitions measured (after the warm-up).
    pub reps: usize,
    /// Operations in each repetition.
    pub ops: u64,
}

impl Stats {
    /// Statistics of per-operation samples (seconds), each from `ops` operations.
    pub fn of(mut samples: Vec<f64>, ops: u64) -> Stats {
        assert!(!samples.is_empty(), "no samples");
        samples.sort_by(f64::total_cmp);
        let n = samples.len();
        let median = if n % 2 == 1 {
            samples[n / 2]
        } else {
            0.5 * (samples[n / 2 - 1] + samples[n / 2])
        };
        Stats {
            median,
            min: samples[0],
            max: samples[n - 1],
            reps: n,
            ops,
        }
    }

    /// The same statistics scaled (e.g. seconds to nanoseconds).
    pub fn scaled(&self, factor: f64) -> Stats {
        Stats {
            median: self.median * factor,
            min: self.min * factor,
            max: self.max * factor,
            ..*self
        }
    }
}

/// Measures `f(n)`, which performs `n` operations, as seconds per operation.
///
/// Calibration doubles as warm-up: `n` grows fourfold until one batch takes at least a
/// quarter of `target`, then is scaled so that a batch takes about `target`. One more
/// unmeasured batch follows, then `reps` measured ones.
pub fn per_op(reps: usize, target: Duration, mut f: impl FnMut(u64)) -> Stats {
    let mut n: u64 = 1;
    let batch = loop {
        let started = Instant::now();
        f(n);
        let elapsed = started.elapsed();
        if elapsed >= target / 4 || n >= 1 << 36 {
            let scale = target.as_secs_f64() / elapsed.as_secs_f64().max(1e-9);
            break ((n as f64 * scale).ceil() as u64).max(1);
        }
        n *= 4;
    };
    f(batch);
    let samples = (0..reps)
        .map(|_| {
            let started = Instant::now();
            f(batch);
            started.elapsed().as_secs_f64() / batch as f64
        })
        .collect();
    Stats::of(samples, batch)
}

/// Times one closure run; returns its seconds and result.
pub fn timed<T>(f: impl FnOnce() -> T) -> (f64, T) {
    let started = Instant::now();
    let out = black_box(f());
    (started.elapsed().as_secs_f64(), out)
}

/// A budget of the benchmark issue, checked on the median.
#[derive(Clone, Debug)]
pub struct Budget {
    pub limit: f64,
    /// true: the median must be <= limit; false: >= limit.
    pub at_most: bool,
}

impl Budget {
    pub fn at_most(limit: f64) -> Option<Budget> {
        Some(Budget {
            limit,
            at_most: true,
        })
    }

    pub fn at_least(limit: f64) -> Option<Budget> {
        Some(Budget {
            limit,
            at_most: false,
        })
    }

    pub fn met(&self, value: f64) -> bool {
        if self.at_most {
            value <= self.limit
        } else {
            value >= self.limit
        }
    }
}

/// One line of the result table.
#[derive(Clone, Debug)]
pub struct Row {
    pub section: &'static str,
    pub name: String,
    /// Unit of `stats` (e.g. "ns/call", "s", "ratio").
    pub unit: &'static str,
    pub stats: Stats,
    pub budget: Option<Budget>,
    pub note: String,
}

impl Row {
    /// Whether the median meets the budget (the verdict).
    pub fn met(&self) -> Option<bool> {
        self.budget.as_ref().map(|b| b.met(self.stats.median))
    }

    /// Whether the best repetition meets it: a median that misses while the min meets
    /// points at a noisy neighbour rather than at the code.
    pub fn met_by_min(&self) -> Option<bool> {
        self.budget.as_ref().map(|b| {
            if b.at_most {
                b.met(self.stats.min)
            } else {
                b.met(self.stats.max)
            }
        })
    }
}

/// Formats a number with 3-4 significant digits, without an exponent where readable.
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    let a = x.abs();
    if a == 0.0 {
        "0".to_owned()
    } else if a >= 1e6 {
        format!("{x:.3e}")
    } else if a >= 100.0 {
        format!("{x:.0}")
    } else if a >= 10.0 {
        format!("{x:.1}")
    } else if a >= 1.0 {
        format!("{x:.2}")
    } else if a >= 0.01 {
        format!("{x:.3}")
    } else {
        format!("{x:.3e}")
    }
}

fn budget_text(row: &Row) -> String {
    match &row.budget {
        None => String::new(),
        Some(b) => format!("{} {}", if b.at_most { "<=" } else { ">=" }, num(b.limit)),
    }
}

/// The table as printed (and pasted into BENCHMARKS.md).
pub fn table(rows: &[Row]) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "| section | benchmark | median | min | unit | reps x ops | budget | met |"
    );
    let _ = writeln!(out, "|---|---|---:|---:|---|---:|---|---|");
    for r in rows {
        let met = match (r.met(), r.met_by_min()) {
            (None, _) => "",
            (Some(true), _) => "yes",
            (Some(false), Some(true)) => "**NO** (best run: yes)",
            (Some(false), _) => "**NO**",
        };
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} x {} | {} | {} |",
            r.section,
            // A `|` inside a cell (|Δ fx|) would end it.
            r.name.replace('|', "\\|"),
            num(r.stats.median),
            num(r.stats.min),
            r.unit,
            r.stats.reps,
            r.stats.ops,
            budget_text(r),
            met
        );
    }
    out
}

/// Notes of the rows that have one, numbered like nothing else: "name: note".
pub fn notes(rows: &[Row]) -> String {
    let mut out = String::new();
    for r in rows.iter().filter(|r| !r.note.is_empty()) {
        let _ = writeln!(out, "- {}: {}", r.name, r.note);
    }
    out
}

/// A JSON string literal.
pub fn json_str(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A JSON number (null for NaN and infinities, which JSON lacks).
pub fn json_num(x: f64) -> String {
    if x.is_finite() {
        format!("{x:e}")
    } else {
        "null".to_owned()
    }
}

/// The rows as a JSON array.
pub fn rows_json(rows: &[Row]) -> String {
    let mut out = String::from("[\n");
    for (i, r) in rows.iter().enumerate() {
        let budget = match &r.budget {
            None => "null".to_owned(),
            Some(b) => format!(
                "{{\"limit\": {}, \"at_most\": {}}}",
                json_num(b.limit),
                b.at_most
            ),
        };
        let met = match r.met() {
            None => "null".to_owned(),
            Some(m) => m.to_string(),
        };
        let met_by_best = match r.met_by_min() {
            None => "null".to_owned(),
            Some(m) => m.to_string(),
        };
        let _ = write!(
            out,
            "    {{\"section\": {}, \"name\": {}, \"unit\": {}, \"median\": {}, \"min\": {}, \"max\": {}, \"reps\": {}, \"ops_per_rep\": {}, \"budget\": {}, \"met\": {}, \"met_by_best_run\": {}, \"note\": {}}}",
            json_str(r.section),
            json_str(&r.name),
            json_str(r.unit),
            json_num(r.stats.median),
            json_num(r.stats.min),
            json_num(r.stats.max),
            r.stats.reps,
            r.stats.ops,
            budget,
            met,
            met_by_best,
            json_str(&r.note)
        );
        out.push_str(if i + 1 < rows.len() { ",\n" } else { "\n" });
    }
    out.push_str("  ]");
    out
}

pub(crate) fn row(
    section: &'static str,
    name: impl Into<String>,
    unit: &'static str,
    stats: Stats,
    budget: Option<Budget>,
    note: impl Into<String>,
) -> Row {
    let row = Row {
        section,
        name: name.into(),
        unit,
        stats,
        budget,
        note: note.into(),
    };
    eprintln!(
        "  {:<64} {:>10} {:<8} (min {})",
        row.name,
        num(row.stats.median),
        row.unit,
        num(row.stats.min)
    );
    row
}

/// Asserts inside a timed loop without branching per call: `bad` collects failures.
pub(crate) fn all_ok(bad: bool, what: &str) {
    assert!(
        !bad,
        "{what}: a call in the timed loop did not return fmi2OK"
    );
}
