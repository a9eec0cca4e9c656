//! `sweep SWEEP.toml`: the file read with the front end's names, its runs counted (what a
//! cluster driver shares out) or run into its table; the worker process a sweep's runs
//! may be made in.

use crate::MasterError;
use crate::interrupt::Interrupt;
use crate::sweep::{Catalogue, Isolation, Sweep, SweepOptions, design, run_sweep_until};
use std::path::Path;

/// The number of runs of the sweep file `file`.
/// Computed from the factors, not listed: a design of 1e12 runs is counted at once.
pub fn count_runs(file: &Path, catalogue: &dyn Catalogue) -> Result<usize, MasterError> {
    let sweep = Sweep::read(file, catalogue)?;
    design::Design::new(&sweep)
        .map(|d| d.len())
        .map_err(|e| MasterError(format!("{}: {e}", file.display())))
}

/// Runs the sweep file `file` (or the share `options.runs` of it) into `options.out`,
/// its runs made as `isolation` says, until `interrupt` is set; the line a front end
/// prints after it.
pub fn sweep(
    file: &Path,
    catalogue: &dyn Catalogue,
    options: &SweepOptions,
    isolation: &Isolation,
    interrupt: &Interrupt,
) -> Result<String, MasterError> {
    let sweep = Sweep::read(file, catalogue)?;
    let summary = run_sweep_until(&sweep, catalogue, options, isolation, interrupt)?;
    let wall = summary.wall.as_secs_f64();
    Ok(format!(
        "{} runs ({} now: {} completed, {} diverged, {} failed) in {wall:.2} s ({:.1} runs/s) -> {}",
        summary.runs,
        summary.ran,
        summary.completed,
        summary.diverged,
        summary.failed,
        summary.ran as f64 / wall,
        options.out.display()
    ))
}

/// A worker process of a sweep of `file` ([`Isolation::Processes`]): runs the run
/// indices read from standard input and writes their rows on standard output.
pub fn sweep_worker(
    file: &Path,
    catalogue: &dyn Catalogue,
    interrupt: &Interrupt,
) -> Result<(), MasterError> {
    let sweep = Sweep::read(file, catalogue)?;
    let (resolved, checked) = crate::sweep::prepare(&sweep, catalogue)?;
    crate::sweep::serve(&checked, &resolved, interrupt)
}
