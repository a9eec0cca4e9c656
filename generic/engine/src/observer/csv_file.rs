//! The observer that writes a run's rows to a CSV file as they come.

use super::interface::{Flow, Observer};
use crate::MasterError;
use crate::csv::{CsvWriter, Format};
use crate::fmu::Kind;
use crate::system::Columns;
use std::path::{Path, PathBuf};

/// Writes every row for `path` (its header once the run starts) to a temporary file
/// beside it, renamed onto `path` when the run ends: completed, stopped, failed or
/// interrupted, the file holds whole rows of one run; a failed run's message says where
/// the rows before the failure are. Each value is written in its own type (Integers,
/// Booleans and Enumerations as integers, Strings after the numbers, quoted as CSV
/// quotes), unless made with [`CsvFile::all_reals`].
pub struct CsvFile {
    path: PathBuf,
    writer: Option<CsvWriter>,
    rows: u64,
    /// The numeric columns' names, kept from `start` until the types come.
    headers: Vec<String>,
    /// Whether every number is written as a Real.
    reals: bool,
    /// The texts of the String columns at the current output instant.
    texts: Vec<String>,
}

impl CsvFile {
    /// An observer writing to `path`, created (with its folder) when the run starts.
    pub fn new(path: &Path) -> CsvFile {
        CsvFile {
            path: path.to_owned(),
            writer: None,
            rows: 0,
            headers: Vec::new(),
            reals: false,
            texts: Vec::new(),
        }
    }

    /// An observer that writes every number as a Real and no String column: the form of
    /// files that must stay byte for byte as they were (a study's published results).
    pub fn all_reals(path: &Path) -> CsvFile {
        CsvFile {
            reals: true,
            ..CsvFile::new(path)
        }
    }
}

impl Observer for CsvFile {
    fn start(&mut self, columns: &[String], _start: f64, _stop: f64) -> Result<(), MasterError> {
        self.rows = 0;
        self.headers = columns.to_vec();
        self.writer = None;
        Ok(())
    }

    fn columns(&mut self, columns: &Columns) -> Result<(), MasterError> {
        let formats: Vec<Format> = columns
            .numbers
            .iter()
            .map(|c| match c.kind {
                Kind::Real => Format::Real,
                _ if self.reals => Format::Real,
                Kind::Integer | Kind::Boolean => Format::Integer,
            })
            .collect();
        let strings: &[String] = if self.reals { &[] } else { &columns.strings };
        self.texts = vec![String::new(); strings.len()];
        self.writer = Some(CsvWriter::typed(
            &self.path,
            &self.headers,
            &formats,
            strings,
        )?);
        Ok(())
    }

    fn reads_strings(&self) -> bool {
        !self.reals
    }

    fn observe_strings(&mut self, _time: f64, texts: &[String]) -> Result<(), MasterError> {
        self.texts.clone_from_slice(texts);
        Ok(())
    }

    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError> {
        if let Some(w) = self.writer.as_mut() {
            w.row_with_strings(time, row, &self.texts)?;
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
