//! The observer that keeps a run's rows in memory: what a sweep computes its metrics on,
//! without a file per run.

use super::interface::{Flow, Observer};
use crate::MasterError;
use crate::csv::Table;

/// The rows of the last run, as columns (emptied when a run starts).
#[derive(Clone, Debug, PartialEq)]
pub struct InMemory {
    pub table: Table,
}

impl InMemory {
    pub fn new() -> InMemory {
        InMemory {
            table: Table {
                headers: Vec::new(),
                time: Vec::new(),
                columns: Vec::new(),
            },
        }
    }
}

impl Default for InMemory {
    fn default() -> Self {
        InMemory::new()
    }
}

impl Observer for InMemory {
    fn start(&mut self, columns: &[String], _start: f64, _stop: f64) -> Result<(), MasterError> {
        let table = &mut self.table;
        table.headers = columns.to_vec();
        table.time.clear();
        table.columns.iter_mut().for_each(Vec::clear);
        table.columns.resize_with(columns.len(), Vec::new);
        Ok(())
    }

    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError> {
        self.table.time.push(time);
        for (column, &value) in self.table.columns.iter_mut().zip(row) {
            column.push(value);
        }
        Ok(Flow::Continue)
    }
}
