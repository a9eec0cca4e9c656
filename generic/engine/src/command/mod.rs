//! The generic part of a front end's `run` and `sweep` commands: a system loaded from an
//! SSP or one FMU, its defaults (step, stop, output interval) taken from the file, the run
//! with its observers, the summary line; a sweep file read, counted or run. A front end
//! (the study's `cosim`) maps its command line onto these and adds its own defaults.

mod run;
mod sweep;

pub use run::{RunRequest, default_label, run, summary};
pub use sweep::{count_runs, sweep, sweep_worker};
