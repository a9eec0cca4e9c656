//! The fixed-step algorithm: every FMU steps by the same communication step from start to
//! stop, the signals settled at every communication point, the observers fed at every
//! output instant (a whole number of steps apart).

use super::feed::Feed;
use super::options::{RunOptions, RunSummary, interval, positive};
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
        output_interval,
        ..
    } = *options;
    positive("communication step", step)?;
    interval(start_time, stop_time)?;
    let steps = ((stop_time - start_time) / step).round();
    if (steps * step - (stop_time - start_time)).abs() > 1e-9 * stop_time.abs().max(1.0) {
        return Err(MasterError(format!(
            "stop time {stop_time} is not a whole number of communication steps of {step} s"
        )));
    }
    let every = (output_interval / step).round();
    if !(every >= 1.0 && (every * step - output_interval).abs() <= 1e-9 * output_interval) {
        return Err(MasterError(format!(
            "output interval {output_interval} must be a whole multiple of the communication step {step}"
        )));
    }
    let (steps, every) = (steps as u64, every as u64);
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
