//! The sweep's table: one row per run, written as each run ends (so an interrupted sweep
//! keeps what it had) and sorted by run when the sweep ends; a sweep started again on its
//! table runs only what is missing.

use super::design::Run;
use super::model::{Level, Sweep};
use crate::MasterError;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// How a run ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    Completed,
    /// An FMU failed during the steps (a state that left its valid range, a solver that
    /// gave up): the last time every FMU reached, and what was reported.
    Diverged {
        at: f64,
        reason: String,
    },
    /// The run could not start (a parameter refused at initialization, a load error).
    Failed {
        reason: String,
    },
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub run: Run,
    pub metrics: Vec<f64>,
    /// With a `stop_after`, the output instant its condition first held (None: never, and
    /// the run lasted to the sweep's stop, or failed before).
    pub triggered_at: Option<f64>,
    pub outcome: Outcome,
    pub wall_seconds: f64,
}

/// The column of the instant a `stop_after` condition first held (NaN: never).
pub const TRIGGERED_AT: &str = "triggered_at";

/// The header of `sweep`'s table.
pub fn header(sweep: &Sweep) -> Vec<String> {
    let mut h = vec!["run".to_owned(), "point".to_owned()];
    if let Some(r) = &sweep.repeats {
        h.push(format!("{}.{}", r.component, r.variable));
    }
    h.extend(sweep.factors.iter().flat_map(|f| f.columns()));
    h.extend(sweep.metrics.iter().map(|m| m.name.clone()));
    if sweep.stop_after.is_some() {
        h.push(TRIGGERED_AT.to_owned());
    }
    h.extend(["status", "diverged_at", "reason", "wall_seconds"].map(String::from));
    h
}

fn number(x: f64) -> String {
    ryu::Buffer::new().format(x).to_owned()
}

/// The fields that say which run a row is, the first of its row: its index, point, seed,
/// levels and the values its factors set.
fn identity(sweep: &Sweep, run: &Run) -> Result<Vec<String>, MasterError> {
    let mut f = vec![run.index.to_string(), run.point.to_string()];
    if let Some(seed) = run.seed {
        f.push(seed.to_string());
    }
    let text = |l: Level| match l {
        Level::Number(x) => number(x),
        Level::Boolean(b) => b.to_string(),
    };
    for (factor, &level) in sweep.factors.iter().zip(&run.levels) {
        f.push(text(level));
        if !factor.is_plain() {
            for t in &factor.targets {
                f.push(text(t.map.value(level)?));
            }
        }
    }
    Ok(f)
}

/// The fields of a row, in the header's order.
pub fn fields(sweep: &Sweep, row: &Row) -> Result<Vec<String>, MasterError> {
    let mut f = identity(sweep, &row.run)?;
    f.extend(row.metrics.iter().map(|&m| number(m)));
    if sweep.stop_after.is_some() {
        f.push(number(row.triggered_at.unwrap_or(f64::NAN)));
    }
    let (status, at, reason) = match &row.outcome {
        Outcome::Completed => ("completed", String::new(), String::new()),
        Outcome::Diverged { at, reason } => ("diverged", number(*at), reason.clone()),
        Outcome::Failed { reason } => ("failed", String::new(), reason.clone()),
    };
    // One line per row: a multi-line FMU log is joined.
    let reason = reason
        .lines()
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" | ");
    f.extend([status.to_owned(), at, reason, number(row.wall_seconds)]);
    Ok(f)
}

/// The table being written: the rows already there (from an earlier, interrupted start)
/// by run index, and the file the new ones are appended to.
pub struct TableFile {
    path: PathBuf,
    header: Vec<String>,
    /// Every row's fields by run index, the old ones and the new.
    rows: BTreeMap<usize, Vec<String>>,
    out: csv::Writer<BufWriter<File>>,
}

impl TableFile {
    /// Opens `path` for `sweep`: a new table, or (unless `restart`) the rows an earlier
    /// start of the same sweep left, whose runs are then not run again. A table of another
    /// sweep (another header) is refused, never overwritten.
    pub fn open(
        path: &Path,
        sweep: &Sweep,
        runs: &[Run],
        restart: bool,
    ) -> Result<TableFile, MasterError> {
        let header = header(sweep);
        let mut rows = BTreeMap::new();
        if path.exists() && !restart {
            let mut reader = csv::ReaderBuilder::new()
                .flexible(true)
                .from_path(path)
                .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
            let found: Vec<String> = reader
                .headers()
                .map_err(|e| MasterError(format!("{}: {e}", path.display())))?
                .iter()
                .map(String::from)
                .collect();
            if found != header {
                return Err(MasterError(format!(
                    "{}: this table is not of {} (its columns are {}; the sweep's are {}): \
                     give another --out, or --restart to replace it",
                    path.display(),
                    sweep.file.display(),
                    found.join(","),
                    header.join(",")
                )));
            }
            for record in reader.records() {
                // A row cut short by the interruption is run again.
                let Ok(record) = record else { continue };
                if record.len() != header.len() {
                    continue;
                }
                let Some(run) = record[0].parse::<usize>().ok().and_then(|i| runs.get(i)) else {
                    return Err(MasterError(format!(
                        "{}: run '{}' is not a run of {} (runs 0..{}): give another --out, \
                         or --restart to replace it",
                        path.display(),
                        &record[0],
                        sweep.file.display(),
                        runs.len()
                    )));
                };
                // Same columns is not same sweep: the run's point, seed and levels must be
                // the ones the sweep file gives it now.
                let identity = identity(sweep, run)?;
                let n = identity.len();
                if record
                    .iter()
                    .take(n)
                    .ne(identity.iter().take(n).map(String::as_str))
                {
                    return Err(MasterError(format!(
                        "{}: this table is not of {} as it is now: its run {} has \
                         ({}) where the sweep has ({}): give another --out, or --restart to \
                         replace it",
                        path.display(),
                        sweep.file.display(),
                        run.index,
                        record.iter().take(n).collect::<Vec<_>>().join(","),
                        identity[..n].join(",")
                    )));
                }
                rows.insert(run.index, record.iter().map(String::from).collect());
            }
        }
        if let Some(parent) = path.parent()
            && !parent.as_os_str().is_empty()
        {
            std::fs::create_dir_all(parent)?;
        }
        // Rewritten with the complete rows only, then appended to.
        let mut table = TableFile {
            path: path.to_owned(),
            header,
            rows,
            out: csv::Writer::from_writer(BufWriter::new(File::create(path)?)),
        };
        table.write_all()?;
        let file = OpenOptions::new().append(true).open(path)?;
        table.out = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(BufWriter::new(file));
        Ok(table)
    }

    fn write_all(&mut self) -> Result<(), MasterError> {
        let io = |e: csv::Error| MasterError(format!("{}: {e}", self.path.display()));
        self.out.write_record(&self.header).map_err(io)?;
        for fields in self.rows.values() {
            self.out.write_record(fields).map_err(io)?;
        }
        self.out.flush()?;
        Ok(())
    }

    /// Whether run `index` is already in the table.
    pub fn has(&self, index: usize) -> bool {
        self.rows.contains_key(&index)
    }

    /// Appends a row and flushes it to the disk.
    pub fn push(&mut self, sweep: &Sweep, row: &Row) -> Result<(), MasterError> {
        let fields = fields(sweep, row)?;
        let path = self.path.display().to_string();
        self.out
            .write_record(&fields)
            .map_err(|e| MasterError(format!("{path}: {e}")))?;
        self.out.flush()?;
        self.rows.insert(row.run.index, fields);
        Ok(())
    }

    /// Rewrites the table sorted by run (to a file beside it, then renamed over it, so an
    /// interruption now leaves the unsorted table, not half of one).
    pub fn finish(mut self) -> Result<usize, MasterError> {
        self.out.flush()?;
        let sorted = self.path.with_extension("csv.sorting");
        {
            let mut out = csv::Writer::from_writer(BufWriter::new(File::create(&sorted)?));
            let io = |e: csv::Error| MasterError(format!("{}: {e}", sorted.display()));
            out.write_record(&self.header).map_err(io)?;
            for fields in self.rows.values() {
                out.write_record(fields).map_err(io)?;
            }
            out.into_inner()
                .map_err(|e| MasterError(e.to_string()))?
                .flush()?;
        }
        std::fs::rename(&sorted, &self.path)?;
        Ok(self.rows.len())
    }
}
