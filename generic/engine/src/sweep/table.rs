//! The sweep's table: one row per run, written as each run ends (so an interrupted sweep
//! keeps what it had) and sorted by run when the sweep ends; a sweep started again on its
//! table runs only what is missing, and a second sweep on a table being written is
//! refused by its lock.

use super::design::{Design, Run};
use super::model::{Level, Sweep};
use crate::MasterError;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom};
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

/// Whether `fields` (a row read back, of `header`'s length) is a whole row: every field
/// that is always written holds what it must (a number, a status), so a row cut or
/// emptied by an interruption or a hand edit is run again, not kept.
fn whole(header: &[String], fields: &csv::StringRecord) -> bool {
    let n = header.len();
    let number = |f: &str| !f.is_empty() && f.parse::<f64>().is_ok();
    let (status, diverged_at, wall) = (&fields[n - 4], &fields[n - 3], &fields[n - 1]);
    let outcome = match status {
        "completed" | "failed" => diverged_at.is_empty(),
        "diverged" => number(diverged_at),
        _ => false,
    };
    outcome
        && number(wall)
        && fields[0].parse::<usize>().is_ok()
        && fields[1].parse::<usize>().is_ok()
        // The run's identity (levels) is compared with the design's; the metrics are
        // numbers, NaN included.
        && (2..n - 4).all(|j| !fields[j].is_empty())
}

/// The table being written: the rows already there (from an earlier, interrupted start)
/// by run index, and the file the new ones are appended to, locked for as long as this
/// sweep writes it, so that a second sweep on the same table is refused instead of
/// interleaving its rows.
pub struct TableFile {
    path: PathBuf,
    header: Vec<String>,
    /// Every row's fields by run index, the old ones and the new.
    rows: BTreeMap<usize, Vec<String>>,
    /// The table, locked; rows are appended through it.
    out: csv::Writer<File>,
}

impl TableFile {
    /// Opens `path` for `sweep`: a new table, or (unless `restart`) the rows an earlier
    /// start of the same sweep left, whose runs are then not run again. A table of another
    /// sweep (another header) is refused, never overwritten; one that another sweep is
    /// writing (it holds the lock) is refused.
    pub fn open(
        path: &Path,
        sweep: &Sweep,
        design: &Design,
        restart: bool,
    ) -> Result<TableFile, MasterError> {
        let at = |e: &dyn std::fmt::Display| MasterError(format!("{}: {e}", path.display()));
        if path == Path::new(crate::csv::STDOUT) {
            return Err(at(
                &"a sweep's table must be a file (it is resumed and sorted in place)",
            ));
        }
        if let Some(parent) = path.parent()
            && !parent.as_os_str().is_empty()
        {
            std::fs::create_dir_all(parent).map_err(|e| at(&e))?;
        }
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| at(&e))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(at(
                    &"another sweep is writing this table (it holds its lock): \
                     wait for it to end, or give another --out",
                ));
            }
            Err(TryLockError::Error(e)) => return Err(at(&format!("cannot lock it: {e}"))),
        }
        let header = header(sweep);
        let mut rows = BTreeMap::new();
        let mut text = String::new();
        if !restart {
            file.read_to_string(&mut text).map_err(|e| at(&e))?;
        }
        // What an interrupted start left after its last whole line is cut off.
        let keep = text.rfind('\n').map_or(0, |i| i + 1);
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .from_reader(&text.as_bytes()[..keep]);
        if keep > 0 {
            let found: Vec<String> = reader
                .headers()
                .map_err(|e| at(&e))?
                .iter()
                .map(String::from)
                .collect();
            if found != header {
                return Err(at(&format!(
                    "this table is not of {} (its columns are {}; the sweep's are {}): \
                     give another --out, or --restart to replace it",
                    sweep.file.display(),
                    found.join(","),
                    header.join(",")
                )));
            }
        }
        for record in reader.records() {
            // A row that is not whole is run again.
            let Ok(record) = record else { continue };
            if record.len() != header.len() || !whole(&header, &record) {
                continue;
            }
            let Some(run) = record[0]
                .parse::<usize>()
                .ok()
                .filter(|&i| i < design.len())
                .map(|i| design.run(i))
            else {
                return Err(at(&format!(
                    "run '{}' is not a run of {} (runs 0..{}): give another --out, \
                     or --restart to replace it",
                    &record[0],
                    sweep.file.display(),
                    design.len()
                )));
            };
            // Same columns is not same sweep: the run's point, seed and levels must be
            // the ones the sweep file gives it now.
            let identity = identity(sweep, &run)?;
            let n = identity.len();
            if record
                .iter()
                .take(n)
                .ne(identity.iter().take(n).map(String::as_str))
            {
                return Err(at(&format!(
                    "this table is not of {} as it is now: its run {} has \
                     ({}) where the sweep has ({}): give another --out, or --restart to \
                     replace it",
                    sweep.file.display(),
                    run.index,
                    record.iter().take(n).collect::<Vec<_>>().join(","),
                    identity[..n].join(",")
                )));
            }
            rows.insert(run.index, record.iter().map(String::from).collect());
        }
        file.set_len(keep as u64).map_err(|e| at(&e))?;
        file.seek(SeekFrom::End(0)).map_err(|e| at(&e))?;
        let mut out = csv::WriterBuilder::new()
            .has_headers(false)
            .from_writer(file);
        if keep == 0 {
            out.write_record(&header).map_err(|e| at(&e))?;
            out.flush().map_err(|e| at(&e))?;
        }
        Ok(TableFile {
            path: path.to_owned(),
            header,
            rows,
            out,
        })
    }

    /// Whether run `index` is already in the table.
    pub fn has(&self, index: usize) -> bool {
        self.rows.contains_key(&index)
    }

    /// How many runs of `range` are in the table.
    pub fn count_in(&self, range: std::ops::Range<usize>) -> usize {
        self.rows.range(range).count()
    }

    /// Appends the fields of run `index`'s row and flushes them to the disk.
    pub fn push_fields(&mut self, index: usize, fields: Vec<String>) -> Result<(), MasterError> {
        let at = |e: &dyn std::fmt::Display| MasterError(format!("{}: {e}", self.path.display()));
        self.out.write_record(&fields).map_err(|e| at(&e))?;
        self.out.flush().map_err(|e| at(&e))?;
        self.rows.insert(index, fields);
        Ok(())
    }

    /// Rewrites the table sorted by run: to a temporary file beside it, renamed over it,
    /// so an interruption or a write error leaves the unsorted table, not half of one,
    /// and nothing beside it.
    pub fn finish(mut self) -> Result<usize, MasterError> {
        let at = |e: &dyn std::fmt::Display| MasterError(format!("{}: {e}", self.path.display()));
        self.out.flush().map_err(|e| at(&e))?;
        let mut sorted = crate::csv::Staged::create(&self.path)?;
        {
            let mut out = csv::Writer::from_writer(&mut sorted);
            out.write_record(&self.header).map_err(|e| at(&e))?;
            for fields in self.rows.values() {
                out.write_record(fields).map_err(|e| at(&e))?;
            }
            out.flush().map_err(|e| at(&e))?;
        }
        sorted.commit()?;
        Ok(self.rows.len())
    }
}

#[cfg(test)]
mod tests;
