//! The algorithms that run a loaded system, in the manner of libcosim's: the fixed step,
//! and the step-controlled run (step doubling, a PI controller, event location). Each
//! drives the coupling (`crate::system`) and feeds the run's observers
//! (`crate::observer`) at every output instant, so every algorithm records to every
//! observer.

mod feed;
mod fixed_step;
mod options;
pub mod step_control;

pub use options::{MAX_STEPS, RunOptions, RunSummary};

use crate::MasterError;
use crate::observer::Observer;
use crate::system::{Assignment, System};

impl System {
    /// Runs from start to stop with a fixed communication step, or under
    /// `options.step_control` with error-controlled steps, handing every output instant
    /// to each of `observers` (none: the run records nothing). An observer may end the
    /// run at an output instant. On failure the error carries the time, the FMU's status
    /// and its log messages, and each observer's note (where its rows are).
    pub fn run(
        &mut self,
        assignments: &[Assignment],
        options: &RunOptions,
        observers: &mut [&mut dyn Observer],
    ) -> Result<RunSummary, MasterError> {
        match &options.step_control {
            Some(control) => step_control::run(self, assignments, options, control, observers),
            None => fixed_step::run(self, assignments, options, observers),
        }
    }
}
