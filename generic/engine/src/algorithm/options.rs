//! What a run is asked to do (its interval, step and output grid, and whether its step is
//! controlled) and what it reports having done.

use super::step_control::StepControl;
use crate::MasterError;
use crate::system::Termination;
use std::time::Duration;

/// How to run: the experiment and the algorithm.
#[derive(Clone, Debug)]
pub struct RunOptions {
    pub start_time: f64,
    pub stop_time: f64,
    /// The communication step; under step control, the first one.
    pub step: f64,
    /// The time between two output instants (the observers' rows).
    pub output_interval: f64,
    /// Error-controlled communication steps (`crate::algorithm::step_control`); None
    /// steps by `step` throughout.
    pub step_control: Option<StepControl>,
}

impl RunOptions {
    /// A run at the fixed step `step` from 0 to `stop_time`, a row at every step.
    pub fn fixed(stop_time: f64, step: f64) -> RunOptions {
        RunOptions {
            start_time: 0.0,
            stop_time,
            step,
            output_interval: step,
            step_control: None,
        }
    }
}

/// What a run did.
#[derive(Clone, Debug)]
pub struct RunSummary {
    /// Communication steps of the result (under step control: two half steps per
    /// accepted step, see `crate::algorithm::step_control`).
    pub steps: u64,
    /// Output instants, the rows every observer was handed.
    pub rows: u64,
    pub wall: Duration,
    /// When the run ended: the stop time, or the output instant an observer ended it at.
    pub stop_time: f64,
    /// Whether an observer ended the run before its stop time ([`crate::observer::Flow::Stop`]).
    pub stopped_early: bool,
    /// The FMU that ended the run with a terminate request, and when (then
    /// [`RunSummary::stop_time`] is that time, and the last row is there).
    pub terminated: Option<Termination>,
    /// Steps step control rejected for their error estimate (0 at a fixed step).
    pub rejected: u64,
    /// Steps retried smaller because an FMU answered `fmi2Discard` (0 at a fixed step).
    pub discarded: u64,
    /// Times every FMU was set back to its state at the start of a step.
    pub rollbacks: u64,
    /// `fmi2DoStep` calls, summed over the FMUs.
    pub do_steps: u64,
    /// Step ends placed on a zero crossing of the watched output (`--event`), in order.
    pub events: Vec<f64>,
}

/// Refuses a quantity that is not a finite positive number, naming it.
pub(crate) fn positive(what: &str, x: f64) -> Result<(), MasterError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(MasterError(format!("{what} {x}: must be finite and > 0")))
    }
}

/// Refuses an interval that does not run forward.
pub(crate) fn interval(start: f64, stop: f64) -> Result<(), MasterError> {
    if start.is_finite() && stop.is_finite() && stop > start {
        Ok(())
    } else {
        Err(MasterError(format!(
            "stop time {stop}: must be finite and > start time {start}"
        )))
    }
}
