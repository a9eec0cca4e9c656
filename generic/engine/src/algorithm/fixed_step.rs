//! The fixed-step algorithm: every FMU steps by the same communication step from start to
//! stop, the signals settled at every communication point, the observers fed at every
//! output instant (a whole number of steps apart).

use super::feed::Feed;
use super::options::{RunOptions, RunSummary};
use crate::MasterError;
use crate::observer::{Flow, Observer};
use crate::system::{Assignment, System};
use std::time::Instant;

/// Runs `system` from `options.start_time` to `options.stop_time` at the step
/// `options.step`. On failure the error carries the time, the FMU's status and its log
/// messages, and the observers' notes.
pub(crate) fn run(
    system: &mut System,
    assignments: &[Assignment],
    options: &RunOptions,
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, MasterError> {
    let started = Instant::now();
    let RunOptions {
        start_time,
        stop_time,
        step,
        ..
    } = *options;
    let (steps, every) = options.fixed_grid()?;
    system.check_interrupt(start_time)?;
    system.initialize(assignments, start_time, stop_time)?;
    let mut feed = Feed::start(system, observers, start_time, stop_time)?;
    let mut taken = 0;
    let result = (|| -> Result<Option<f64>, MasterError> {
        for k in 0..=steps {
            let time = start_time + k as f64 * step;
            system.settle(time)?;
            if k % every == 0 && feed.output(system, time)? == Flow::Stop {
                return Ok(Some(time));
            }
            if k == steps {
                break;
            }
            system.check_interrupt(time)?;
            system.step(time, step)?;
            taken += 1;
        }
        Ok(None)
    })();
    let stopped_at = feed.finish(result)?;
    let end = stopped_at.unwrap_or(stop_time);
    system.terminate(end)?;
    Ok(RunSummary {
        steps: taken,
        rows: feed.rows,
        wall: started.elapsed(),
        stop_time: end,
        stopped_early: stopped_at.is_some(),
        rejected: 0,
        discarded: 0,
        rollbacks: 0,
        do_steps: taken * system.fmus.len() as u64,
        events: Vec::new(),
    })
}
