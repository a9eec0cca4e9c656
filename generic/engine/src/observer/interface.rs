//! What an observer of a run is told, and what it may answer.

use crate::MasterError;
use crate::system::Columns;

/// What an observer answers at an output instant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flow {
    /// Run on.
    Continue,
    /// End the run at this instant: the FMUs are terminated there and the run counts as
    /// completed, with the instant as its stop time.
    Stop,
}

/// An observer of a run. The algorithm calls [`Observer::start`] once the FMUs are
/// initialized, [`Observer::observe`] at every output instant (the start included) and
/// [`Observer::finish`] when the run ends, completed, stopped or failed.
pub trait Observer {
    /// The run starts at `start` and is to end at `stop`; every row will hold one value
    /// per name of `columns`.
    fn start(&mut self, _columns: &[String], _start: f64, _stop: f64) -> Result<(), MasterError> {
        Ok(())
    }

    /// The run's columns with their types, and its String columns: told right after
    /// [`Observer::start`], for an observer that writes each value in its own type.
    fn columns(&mut self, _columns: &Columns) -> Result<(), MasterError> {
        Ok(())
    }

    /// Whether it reads the String columns; they are read from the FMUs only when an
    /// observer of the run does.
    fn reads_strings(&self) -> bool {
        false
    }

    /// The String columns at an output instant (one text per [`Columns::strings`]),
    /// handed just before [`Observer::observe`] of the same instant.
    fn observe_strings(&mut self, _time: f64, _texts: &[String]) -> Result<(), MasterError> {
        Ok(())
    }

    /// Whether it reads the recorded values; when no observer of a run does, the
    /// algorithm reads none and hands each an empty row.
    fn reads_values(&self) -> bool {
        true
    }

    /// An output instant: its time and the recorded row; [`Flow::Stop`] ends the run.
    fn observe(&mut self, time: f64, row: &[f64]) -> Result<Flow, MasterError>;

    /// The run is over (written data flushed, a bar cleared).
    fn finish(&mut self) -> Result<(), MasterError> {
        Ok(())
    }

    /// A note for the message of a failed run, e.g. where the rows before the failure
    /// are.
    fn after_failure(&self) -> Option<String> {
        None
    }
}
