//! The observer that writes a run's rows to a CSV file as they come.

use super::interface::{Flow, Observer};
use crate::MasterError;
use crate::csv::CsvWriter;
use std::path::{Path, PathBuf};

/// Writes every row to `path` (its header once the run starts); a failed run keeps the
/// rows written before the failure, and its message says where they are.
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
        self.writer = Some(
            CsvWriter::create(&self.path, columns)
                .map_err(|e| MasterError(format!("{}: {e}", self.path.display())))?,
        );
        Ok(())
    }

    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError> {
        if let Some(w) = self.writer.as_mut() {
            w.row(time, row)
                .map_err(|e| MasterError(format!("{}: {e}", self.path.display())))?;
            self.rows += 1;
        }
        Ok(Flow::Continue)
    }

    fn finish(&mut self) -> Result<(), MasterError> {
        match self.writer.take() {
            Some(mut w) => w
                .flush()
                .map_err(|e| MasterError(format!("{}: {e}", self.path.display()))),
            None => Ok(()),
        }
    }

    fn after_failure(&self) -> Option<String> {
        Some(format!(
            "(the {} rows computed before the failure are in {})",
            self.rows,
            self.path.display()
        ))
    }
}
