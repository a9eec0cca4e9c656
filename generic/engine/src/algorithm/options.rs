//! What a run is asked to do (its interval, step and output grid, and whether its step is
//! controlled) and what it reports having done.

use super::step_control::StepControl;
use crate::MasterError;
use crate::system::{System, Termination};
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

/// The communication points of a fixed-step run: `steps` steps of `step` from `start`,
/// the last one `last` long (equal to `step` when the interval is a whole number of
/// steps, shorter when it is not and every FMU can vary its step), and an output instant
/// every `every` steps (and at the stop).
pub(crate) struct Points {
    pub(crate) start: f64,
    pub(crate) step: f64,
    pub(crate) steps: u64,
    pub(crate) last: f64,
    pub(crate) every: u64,
}

impl Points {
    /// The time of point `k` and the step from it (the last point's step is unused).
    pub(crate) fn at(&self, k: u64) -> (f64, f64) {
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

    /// Whether the last step is shorter than the others.
    pub(crate) fn short_last(&self) -> bool {
        self.last != self.step
    }
}

impl RunOptions {
    /// The points of a fixed-step run of these options on `system`, or why it cannot run
    /// (a step or interval that is not a finite positive number, more than [`MAX_STEPS`]
    /// steps, an output interval that is not a multiple of the step, a stop that is not a
    /// whole number of steps when an FMU of `system` cannot take a shorter last step: the
    /// refusal names it and its flag). The one check of the grid: the fixed-step
    /// algorithm's, and a sweep's before its first run.
    pub(crate) fn fixed_grid(&self, system: &System) -> Result<Points, MasterError> {
        let RunOptions {
            start_time: start,
            stop_time: stop,
            step,
            output_interval,
            ..
        } = *self;
        positive("communication step", step)?;
        interval(start, stop)?;
        bounded("communication steps", step, start, stop)?;
        let every = (output_interval / step).round();
        if !(every >= 1.0 && (every * step - output_interval).abs() <= 1e-9 * output_interval) {
            return Err(MasterError(format!(
                "output interval {output_interval} must be a whole multiple of the communication step {step}"
            )));
        }
        let every = every as u64;
        let span = stop - start;
        let whole = (span / step).round();
        if (whole * step - span).abs() <= 1e-9 * stop.abs().max(1.0) {
            return Ok(Points {
                start,
                step,
                steps: whole as u64,
                last: step,
                every,
            });
        }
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
        let full = (span / step).floor();
        Ok(Points {
            start,
            step,
            steps: full as u64 + 1,
            last: stop - (start + full * step),
            every,
        })
    }

    /// Checks what the options and `system`'s FMUs decide (the algorithm checks them
    /// again when it runs): what a sweep checks before its first run.
    pub fn check(&self, system: &System) -> Result<(), MasterError> {
        match &self.step_control {
            None => self.fixed_grid(system).map(drop),
            Some(control) => super::step_control::check_options(self, control),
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

/// The most communication steps (or, under step control, output rows) a run may take: a
/// billion steps of even the cheapest system are hours of the master's time, so a run
/// past it is a mistyped step (`1e-300`) or stop, refused before the FMUs start.
pub const MAX_STEPS: f64 = 1e9;

/// Refuses a run of more than [`MAX_STEPS`] `what` of `h` from `start` to `stop`.
pub(crate) fn bounded(what: &str, h: f64, start: f64, stop: f64) -> Result<(), MasterError> {
    let n = (stop - start) / h;
    if n > MAX_STEPS {
        return Err(MasterError(format!(
            "{n:.3e} {what} of {h:e} s from t = {start} to {stop}: more than the {MAX_STEPS:e} a \
             run may take (refused before the FMUs start; give a larger step or an earlier stop)"
        )));
    }
    Ok(())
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
