//! The fixed-step algorithm: every FMU steps by the same communication step from start to
//! stop, the signals settled at every communication point, the observers fed at every
//! output instant (a whole number of steps apart). A stop time that is not a whole number
//! of steps ends with one shorter step where every FMU can vary its step, as FMPy does.

use super::feed::Feed;
use super::options::{RunOptions, RunSummary};
use crate::MasterError;
use crate::observer::{Flow, Observer};
use crate::system::{Assignment, StepOutcome, System, Termination};
use std::time::Instant;

/// How the stepping loop ended early, if it did.
enum Ended {
    /// At the stop time.
    Stop,
    /// An observer ended it at this output instant.
    Observer(f64),
    /// An FMU asked to end it.
    Terminated(Termination),
}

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
        ..
    } = *options;
    let points = options.fixed_grid(system)?;
    let (steps, every) = (points.steps, points.every);
    system.check_interrupt(start_time)?;
    system.initialize(assignments, start_time, stop_time)?;
    let mut feed = Feed::start(system, observers, start_time, stop_time)?;
    let mut taken = 0;
    let result = (|| -> Result<Ended, MasterError> {
        for k in 0..=steps {
            let (time, h) = points.at(k);
            let time = if k == steps && points.short_last() {
                stop_time
            } else {
                time
            };
            system.settle(time)?;
            // Every output instant, and the stop time whatever the grid.
            let row = k % every == 0 || (k == steps && points.short_last());
            if row && feed.output(system, time)? == Flow::Stop {
                return Ok(Ended::Observer(time));
            }
            if k == steps {
                break;
            }
            system.check_interrupt(time)?;
            match system.step(time, h, false)? {
                StepOutcome::Done => {}
                StepOutcome::Terminated(end) => {
                    feed.terminated(system, &end)?;
                    return Ok(Ended::Terminated(end));
                }
                StepOutcome::Discarded(fmu) => return Err(system.discard_failure(fmu, time, h)),
            }
            taken += 1;
        }
        Ok(Ended::Stop)
    })();
    let ended = feed.finish(result)?;
    let (end, stopped_early, terminated) = match ended {
        Ended::Stop => (stop_time, false, None),
        Ended::Observer(t) => (t, true, None),
        Ended::Terminated(t) => (t.time, false, Some(t)),
    };
    system.terminate(end)?;
    Ok(RunSummary {
        steps: taken,
        rows: feed.rows,
        wall: started.elapsed(),
        stop_time: end,
        stopped_early,
        terminated,
        rejected: 0,
        discarded: 0,
        rollbacks: 0,
        do_steps: taken * system.fmus.len() as u64,
        events: Vec::new(),
    })
}
