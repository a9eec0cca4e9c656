//! `sweep SWEEP.toml`: the file read with the front end's names, its runs counted (what a
//! cluster driver shares out) or run into its table.

use crate::MasterError;
use crate::sweep::{Catalogue, Sweep, SweepOptions, design, run_sweep};
use std::path::Path;

/// The number of runs of the sweep file `file`.
pub fn count_runs(file: &Path, catalogue: &dyn Catalogue) -> Result<usize, MasterError> {
    Ok(design::runs(&Sweep::read(file, catalogue)?).len())
}

/// Runs the sweep file `file` (or the share `options.runs` of it) into `options.out`;
/// the line a front end prints after it.
pub fn sweep(
    file: &Path,
    catalogue: &dyn Catalogue,
    options: &SweepOptions,
) -> Result<String, MasterError> {
    let sweep = Sweep::read(file, catalogue)?;
    let summary = run_sweep(&sweep, catalogue, options)?;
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
