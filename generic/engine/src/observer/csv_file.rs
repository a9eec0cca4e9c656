//! The observer that writes a run's rows to a CSV file as they come.

use super::interface::{Flow, Observer};
use crate::MasterError;
use crate::csv::CsvWriter;
use std::path::{Path, PathBuf};

/// Writes every row for `path` (its header once the run starts) to a temporary file
/// beside it, renamed onto `path` when the run ends: completed, stopped, failed or
/// interrupted, the file holds whole rows of one run; a failed run's message says where
/// the rows before the failure are.
pub struct CsvFile {
    path: PathBuf,
    writer: Option<CsvWriter>,
    rows: u64,
}

impl CsvFile {
    /// An observer writing to `path`, created (with its folder) when the run starts.
    pub fn new(path: &Path) -> CsvFile {
        CsvFile {
            path: path.to_owned(),
            writer: None,
            rows: 0,
        }
    }
}

impl Observer for CsvFile {
    fn start(&mut self, columns: &[String], _start: f64, _stop: f64) -> Result<(), MasterError> {
        self.rows = 0;
        self.writer = Some(CsvWriter::create(&self.path, columns)?);
        Ok(())
    }

    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError> {
        if let Some(w) = self.writer.as_mut() {
            w.row(time, row)?;
            self.rows += 1;
        }
        Ok(Flow::Continue)
    }

    fn finish(&mut self) -> Result<(), MasterError> {
        match self.writer.take() {
            Some(w) => w.finish(),
            None => Ok(()),
        }
    }

    fn after_failure(&self) -> Option<String> {
        Some(format!(
            "(the {} rows computed before the failure are in {})",
            self.rows,
            if self.path == Path::new(crate::csv::STDOUT) {
                "standard output".to_owned()
            } else {
                self.path.display().to_string()
            }
        ))
    }
}
