//! The fixed-step algorithm: every FMU steps by the same communication step from start to
//! stop, the signals settled at every communication point, the observers fed at every
//! output instant (a whole number of steps apart). A stop time that is not a whole number
//! of steps ends with one shorter step where every FMU can vary its step, as FMPy does.

use super::feed::Feed;
use super::options::{RunOptions, RunSummary, interval, positive};
use crate::MasterError;
use crate::observer::{Flow, Observer};
use crate::system::{Assignment, StepOutcome, System, Termination};
use std::time::Instant;

/// The communication points of a run: `steps` steps of `step` from `start`, then one of
/// `last` (equal to `step` when the interval is a whole number of steps).
struct Points {
    start: f64,
    step: f64,
    steps: u64,
    last: f64,
}

impl Points {
    /// The points from `start` to `stop`; a shorter last step only if every FMU of
    /// `system` can take it, else a refusal naming the FMU and the flag.
    fn new(system: &System, start: f64, stop: f64, step: f64) -> Result<Points, MasterError> {
        let span = stop - start;
        let whole = (span / step).round();
        let slack = 1e-9 * stop.abs().max(1.0);
        if (whole * step - span).abs() <= slack {
            return Ok(Points {
                start,
                step,
                steps: whole as u64,
                last: step,
            });
        }
        let full = (span / step).floor();
        let rigid = system.fmus.iter().find(|f| {
            !f.model_description
                .coSimulation
                .as_ref()
                .is_some_and(|cs| cs.canHandleVariableCommunicationStepSize)
        });
        if let Some(fmu) = rigid {
            return Err(MasterError(format!(
                "stop time {stop} is not a whole number of communication steps of {step} s \
                 from {start}, and {} ({}) declares canHandleVariableCommunicationStepSize=\
                 \"false\", so the last step cannot be shorter: give a --stop or --step that fits",
                fmu.name,
                fmu.path.display()
            )));
        }
        Ok(Points {
            start,
            step,
            steps: full as u64 + 1,
            last: stop - (start + full * step),
        })
    }

    /// The time of point `k` and the step from it (the last point's step is unused).
    fn at(&self, k: u64) -> (f64, f64) {
        let time = self.start + k as f64 * self.step;
        (
            time,
            if k + 1 == self.steps {
                self.last
            } else {
                self.step
            },
        )
    }
}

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
        step,
        output_interval,
        ..
    } = *options;
    positive("communication step", step)?;
    interval(start_time, stop_time)?;
    let points = Points::new(system, start_time, stop_time, step)?;
    let every = (output_interval / step).round();
    if !(every >= 1.0 && (every * step - output_interval).abs() <= 1e-9 * output_interval) {
        return Err(MasterError(format!(
            "output interval {output_interval} must be a whole multiple of the communication step {step}"
        )));
    }
    let (steps, every) = (points.steps, every as u64);
    system.initialize(assignments, start_time, stop_time)?;
    let mut feed = Feed::start(system, observers, start_time, stop_time)?;
    let mut taken = 0;
    let result = (|| -> Result<Ended, MasterError> {
        for k in 0..=steps {
            let (time, h) = points.at(k);
            let time = if k == steps && points.last != step {
                stop_time
            } else {
                time
            };
            system.settle(time)?;
            // Every output instant, and the stop time whatever the grid.
            let row = k % every == 0 || (k == steps && points.last != step);
            if row && feed.output(system, time)? == Flow::Stop {
                return Ok(Ended::Observer(time));
            }
            if k == steps {
                break;
            }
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
