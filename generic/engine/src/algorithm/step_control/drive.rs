//! The step-control driver over any [`Coupled`] system: step doubling, the PI
//! controller, rollbacks after a rejection or a discard, steps cut to end on the output
//! grid, event location. A trait, so that the driver's logic is tested on closed-form
//! fakes without FMUs.

use super::controller::{Controller, ORDER, SAFETY, error_norm};
use super::settings::StepControl;
use crate::MasterError;
use crate::observer::Flow;
use crate::system::Termination;

/// What a system offers the step driver: one round of `fmi2DoStep`, the signals
/// settled after it, and a snapshot of every FMU to come back to. A trait so that the
/// driver's logic is tested on closed-form fakes, without FMUs.
pub(crate) trait Coupled {
    /// Keeps the state of every FMU at `t` (after settling) for [`Coupled::restore`].
    fn save(&mut self, t: f64) -> Result<(), MasterError>;
    /// Sets every FMU back to the state kept by the last [`Coupled::save`].
    fn restore(&mut self, t: f64) -> Result<(), MasterError>;
    /// Steps every FMU from `t` by `h` with the inputs as they are.
    fn step(&mut self, t: f64, h: f64) -> Result<Stepped, MasterError>;
    /// Settles the signals at `t` and returns the connected Real values.
    fn settle(&mut self, t: f64) -> Result<&[f64], MasterError>;
    /// The watched output at `t` (settled).
    fn event_value(&mut self, t: f64) -> Result<f64, MasterError>;
    /// Hands the output row of grid point `t` (settled) to the run's observers, which
    /// may end the run there.
    fn output(&mut self, t: f64) -> Result<Flow, MasterError>;
    /// Hands the row at a terminate request (the FMUs as they stand) to the observers.
    fn terminated(&mut self, end: &Termination) -> Result<(), MasterError>;
    /// The name of connected value `i`, for messages.
    fn signal_name(&self, i: usize) -> String;
}

/// How a round of `fmi2DoStep` ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Stepped {
    Done,
    /// An FMU answered `fmi2Discard`: which one and what it said.
    Discarded(String),
    /// An FMU asked to end the run (`fmi2Terminated`).
    Terminated(Termination),
}

/// The output grid: rows at `start + k·interval` up to `stop`, and the end at `stop`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid {
    pub start: f64,
    pub stop: f64,
    pub interval: f64,
}

impl Grid {
    /// Index of the last row (the last grid point not after `stop`).
    fn last(&self) -> u64 {
        ((self.stop - self.start) / self.interval * (1.0 + 1e-12)).floor() as u64
    }

    fn point(&self, k: u64) -> f64 {
        self.start + k as f64 * self.interval
    }
}

/// What the driver did.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Counts {
    /// Accepted steps (each of two half steps).
    pub accepted: u64,
    pub rejected: u64,
    pub discarded: u64,
    pub rollbacks: u64,
    /// Trial steps taken to locate events.
    pub locating: u64,
    pub events: Vec<f64>,
    /// The output instant at which an observer ended the run, if one did.
    pub stopped_at: Option<f64>,
    /// The terminate request that ended the run, if one did (its row written).
    pub terminated: Option<Termination>,
}

/// Whether a signal changed sign between two step ends (reaching zero counts).
fn crossed(before: f64, after: f64) -> bool {
    (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0)
}

/// One attempted step, doubled.
enum Attempt {
    /// A step was discarded or a terminate request came (never [`Stepped::Done`]).
    Ended(Stepped),
    /// The error norm and the signal it is set by (the halves' state is kept).
    Done { err: f64, worst: usize },
}

/// Steps from `t` by `h` and by two halves (the state of the halves kept), `big` taking
/// the signals after the single step.
fn attempt(
    sys: &mut impl Coupled,
    t: f64,
    h: f64,
    tolerance: f64,
    big: &mut Vec<f64>,
    counts: &mut Counts,
) -> Result<Attempt, MasterError> {
    let end = t + h;
    let single = sys.step(t, h)?;
    if single != Stepped::Done {
        return Ok(Attempt::Ended(single));
    }
    big.clear();
    big.extend_from_slice(sys.settle(end)?);
    sys.restore(t)?;
    counts.rollbacks += 1;
    let halved = halves(sys, t, h)?;
    if halved != Stepped::Done {
        return Ok(Attempt::Ended(halved));
    }
    let small = sys.settle(end)?;
    let (err, worst) = error_norm(big, small, tolerance);
    Ok(Attempt::Done { err, worst })
}

/// Two steps of h/2 from `t`, settled in between (not at the end); how they ended.
fn halves(sys: &mut impl Coupled, t: f64, h: f64) -> Result<Stepped, MasterError> {
    let half = 0.5 * h;
    let first = sys.step(t, half)?;
    if first != Stepped::Done {
        return Ok(first);
    }
    sys.settle(t + half)?;
    sys.step(t + half, h - half)
}

/// Where the watched output's zero lies in the step from `t` of `h` (its value `before`
/// at t, of the other sign at t + h): the shortest step found that still reaches the
/// other side, at most `tolerance` longer than one that does not. Illinois regula falsi
/// on rolled-back trial steps (each two half steps, as an accepted step is made of).
fn locate(
    sys: &mut impl Coupled,
    t: f64,
    h: f64,
    before: f64,
    after: f64,
    tolerance: f64,
    counts: &mut Counts,
) -> Result<Result<f64, Stepped>, MasterError> {
    let (mut a, mut ga) = (0.0, before);
    let (mut b, mut gb) = (h, after);
    let mut side = 0;
    while b - a > tolerance {
        let w = b - a;
        let mut c = b - gb * w / (gb - ga);
        // Keep the trial inside, and off the ends by a share of the tolerance so that
        // the bracket shrinks by a useful amount each time.
        let margin = (0.25 * tolerance).min(0.25 * w);
        if !c.is_finite() {
            c = a + 0.5 * w;
        }
        c = c.clamp(a + margin, b - margin);
        sys.restore(t)?;
        counts.rollbacks += 1;
        counts.locating += 1;
        let trial = halves(sys, t, c)?;
        if trial != Stepped::Done {
            return Ok(Err(trial));
        }
        sys.settle(t + c)?;
        let gc = sys.event_value(t + c)?;
        if crossed(before, gc) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    Ok(Ok(b))
}

/// Runs `sys` from `grid.start` to `grid.stop` under `control`, writing a row at every
/// grid point, from a first step of `first_step`, until the stop time or an output
/// instant at which [`Coupled::output`] says stop.
/// The signals must be settled at the start (the system initialized).
pub(crate) fn drive(
    sys: &mut impl Coupled,
    control: &StepControl,
    grid: Grid,
    first_step: f64,
) -> Result<Counts, MasterError> {
    let tolerance = control.tolerance;
    // The run's length bounds the step too, but never below the minimum step.
    let max_step = control
        .max_step
        .min(grid.stop - grid.start)
        .max(control.min_step);
    let event_tolerance = control.event.as_ref().map(|e| e.tolerance);
    let mut counts = Counts::default();
    let mut controller = Controller::new();
    let mut big = Vec::new();
    let mut t = grid.start;
    sys.settle(t)?;
    if sys.output(t)? == Flow::Stop {
        counts.stopped_at = Some(t);
        return Ok(counts);
    }
    let mut g = match event_tolerance {
        Some(_) => sys.event_value(t)?,
        None => 0.0,
    };
    let (last, mut next_row) = (grid.last(), 1);
    let mut proposal = first_step.clamp(control.min_step, max_step);
    // Whether the next attempt is the step onto a located event (not located again).
    let mut landing: Option<f64> = None;
    while t < grid.stop {
        let target = if next_row <= last {
            grid.point(next_row).min(grid.stop)
        } else {
            grid.stop
        };
        let remaining = target - t;
        let (h, end) = match landing {
            Some(h) => (h, t + h),
            None => {
                // Whole steps onto the target: no sliver of a step before it.
                let n = (remaining / proposal * (1.0 - 1e-9)).ceil().max(1.0);
                if n <= 1.0 {
                    (remaining, target)
                } else {
                    (remaining / n, t + remaining / n)
                }
            }
        };
        let cut = landing.is_none() && h < proposal * (1.0 - 1e-9);
        sys.save(t)?;
        let outcome = attempt(sys, t, h, tolerance, &mut big, &mut counts)?;
        let (err, worst) = match outcome {
            Attempt::Ended(Stepped::Terminated(end)) => return terminated(sys, end, counts),
            Attempt::Ended(Stepped::Discarded(why)) => {
                counts.discarded += 1;
                sys.restore(t)?;
                counts.rollbacks += 1;
                landing = None;
                proposal = 0.5 * h;
                if proposal < control.min_step {
                    return Err(MasterError(format!(
                        "step control: {why}, and the step from t = {t} cannot be halved \
                         below the minimum step {} s (--min-step)",
                        control.min_step
                    )));
                }
                continue;
            }
            Attempt::Ended(Stepped::Done) => unreachable!("an ended attempt did not end"),
            Attempt::Done { err, worst } => (err, worst),
        };
        let g_end = match event_tolerance {
            Some(_) => sys.event_value(end)?,
            None => 0.0,
        };
        if let Some(event_tolerance) = event_tolerance
            && landing.is_none()
            && crossed(g, g_end)
            && h > event_tolerance
        {
            match locate(sys, t, h, g, g_end, event_tolerance, &mut counts)? {
                Ok(at) => landing = Some(at),
                Err(Stepped::Terminated(end)) => return terminated(sys, end, counts),
                Err(_) => {
                    // A trial was discarded: retry the step shorter, as after a discard.
                    counts.discarded += 1;
                    proposal = 0.5 * h;
                }
            }
            sys.restore(t)?;
            counts.rollbacks += 1;
            continue;
        }
        let was_landing = landing.take().is_some();
        if err <= 1.0 {
            counts.accepted += 1;
            let next = controller.accepted(h, err);
            proposal = if cut || was_landing {
                // A step cut short for the grid or an event says little about how long
                // the next may be: keep the proposal unless this error asks for less.
                let optimal = h * SAFETY * err.max(1e-10).powf(-1.0 / ORDER);
                next.max(proposal.min(optimal))
            } else {
                next
            }
            .clamp(control.min_step, max_step);
            if was_landing || (event_tolerance.is_some() && crossed(g, g_end)) {
                counts.events.push(end);
            }
            g = g_end;
            // A step onto the target ends on it exactly (it was computed as target − t).
            if (target - end).abs() <= 1e-9 * h {
                t = target;
                if next_row <= last && sys.output(t)? == Flow::Stop {
                    counts.stopped_at = Some(t);
                    return Ok(counts);
                }
                next_row += 1;
            } else {
                t = end;
            }
            continue;
        }
        if h <= control.min_step * (1.0 + 1e-9) {
            return Err(MasterError(format!(
                "step control: the step from t = {t} of the minimum step {h} s (--min-step) \
                 still misses the tolerance {tolerance}: {} differs by {:.3e} times the \
                 tolerance between one step and two half steps",
                sys.signal_name(worst),
                err
            )));
        }
        counts.rejected += 1;
        sys.restore(t)?;
        counts.rollbacks += 1;
        proposal = controller.rejected(h, err).max(control.min_step);
    }
    Ok(counts)
}

/// The run ends at a terminate request: the row at the FMU's last successful time (the
/// FMUs cannot be set back after it), and the request kept for the summary.
fn terminated(
    sys: &mut impl Coupled,
    end: Termination,
    mut counts: Counts,
) -> Result<Counts, MasterError> {
    sys.terminated(&end)?;
    counts.terminated = Some(end);
    Ok(counts)
}
