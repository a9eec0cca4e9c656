//! Error-controlled communication steps (`cosim run --step-control TOL`).
//!
//! The FMUs are black boxes, so the local error of a communication step is estimated by
//! step doubling: from the state at t every FMU takes one step of H, then all of them are
//! set back (`fmi2SetFMUstate`) and take two steps of H/2. The two results differ by
//! about the error of the halves (with every input held over a step, the local error
//! grows like H², so the halves' error is the difference up to a constant factor near
//! one); the difference of every connected Real signal, scaled by `TOL + TOL·|value|`,
//! gives the error norm (the largest scaled difference). A step whose norm is at most 1
//! is accepted and the halves' state kept; a larger one is rolled back and retried with
//! the step a PI controller proposes. A step an FMU answers with `fmi2Discard` is rolled
//! back and retried at half its length. The step never crosses a point of the output
//! grid: it is cut so that whole steps end on it. With `--event COMPONENT.OUTPUT` a
//! step across a zero of that output is shortened, by the Illinois variant of regula
//! falsi on rolled-back steps, until it ends at most the event tolerance after the zero,
//! so that every FMU sees the change (a contact's force) within that tolerance of when it
//! happens.
//!
//! Counting: the result is made of the half steps, so [`RunSummary::steps`] counts two
//! communication steps per accepted step; the `fmi2DoStep` calls (three per FMU per
//! attempt, two per event-locating trial) are counted apart.

use crate::MasterError;
use crate::csv::CsvWriter;
use crate::run::{RunOptions, RunSummary, System, check, failure};
use crate::system::Assignment;
use fmi_rs::fmi2::types::{fmi2FMUstate, fmi2Status};
use fmi_rs::model_description::fmi2::Causality;
use std::time::Instant;

/// The smallest step by default (s): far below any step the robot-contact system needs,
/// and far above the resolution of its times.
pub const DEFAULT_MIN_STEP: f64 = 1e-10;

/// How closely a step end follows a zero of the watched output by default (s): a
/// hundred times closer than MODEL.md §8 asks of an onset between masters.
pub const DEFAULT_EVENT_TOLERANCE: f64 = 1e-7;

/// How the communication step is controlled.
#[derive(Clone, Debug, PartialEq)]
pub struct StepControl {
    /// Relative and absolute tolerance of a step's local error on each connected signal.
    pub tolerance: f64,
    /// No step is shorter (s): an error that still exceeds the tolerance there, or an
    /// FMU that still discards, ends the run with an error.
    pub min_step: f64,
    /// No step is longer (s); the output grid bounds it too.
    pub max_step: f64,
    /// The output whose zeros the step ends are placed on, if any.
    pub event: Option<Event>,
}

impl StepControl {
    /// Control at `tolerance` with the default bounds and no event.
    pub fn new(tolerance: f64) -> StepControl {
        StepControl {
            tolerance,
            min_step: DEFAULT_MIN_STEP,
            max_step: f64::INFINITY,
            event: None,
        }
    }
}

/// A zero crossing to land a step on: `component.output` changes sign.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    pub component: String,
    pub output: String,
    /// A located step ends after the zero by at most this (s).
    pub tolerance: f64,
}

impl Event {
    /// Parses `COMPONENT.OUTPUT` (the output's name may contain dots).
    pub fn parse(text: &str) -> Result<Event, MasterError> {
        match text.split_once('.') {
            Some((component, output)) if !component.is_empty() && !output.is_empty() => Ok(Event {
                component: component.to_owned(),
                output: output.to_owned(),
                tolerance: DEFAULT_EVENT_TOLERANCE,
            }),
            _ => Err(MasterError(format!(
                "--event '{text}': expected COMPONENT.OUTPUT, e.g. environment.penetration"
            ))),
        }
    }
}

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
    /// Writes the output row of grid point `t` (settled).
    fn output(&mut self, t: f64) -> Result<(), MasterError>;
    /// The name of connected value `i`, for messages.
    fn signal_name(&self, i: usize) -> String;
}

/// How a round of `fmi2DoStep` ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Stepped {
    Done,
    /// An FMU answered `fmi2Discard`: which one and what it said.
    Discarded(String),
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
}

/// The order of the local error in the step with every input held (a zero-order hold
/// errs by the input's change over the step, integrated over the step: ∝ H²).
const ORDER: f64 = 2.0;
/// The controller's aim below the tolerance, so that the next step is likely accepted.
const SAFETY: f64 = 0.9;
/// Bounds of one change of the step: a step grows by at most 4, shrinks by at most 5.
const GROW_MAX: f64 = 4.0;
const SHRINK_MIN: f64 = 0.2;
/// The PI controller's exponents (Gustafsson 1991; Hairer & Wanner, Solving ODEs II,
/// §IV.2): β = 0.2/k damps the step's oscillation at the edge of stability that an
/// elementary controller shows with a stiff wall.
const BETA: f64 = 0.2 / ORDER;
const ALPHA: f64 = 1.0 / ORDER - 0.75 * BETA;

/// The PI step-size controller: the next step from the error norm of this one and of the
/// last accepted one.
#[derive(Clone, Debug)]
pub(crate) struct Controller {
    previous: f64,
    rejected_last: bool,
}

impl Controller {
    pub(crate) fn new() -> Controller {
        Controller {
            previous: 1e-4,
            rejected_last: false,
        }
    }

    /// The next step after an accepted step of `h` with error norm `err` (≤ 1); no
    /// growth right after a rejection.
    pub(crate) fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let err = err.max(1e-10);
        let grow = if self.rejected_last { 1.0 } else { GROW_MAX };
        let factor = (SAFETY * err.powf(-ALPHA) * self.previous.powf(BETA)).clamp(SHRINK_MIN, grow);
        self.previous = err.max(1e-4);
        self.rejected_last = false;
        h * factor
    }

    /// The retry after a step of `h` was rejected with error norm `err` (> 1, or not a
    /// number when a signal was not finite).
    pub(crate) fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.rejected_last = true;
        let factor = if err.is_finite() {
            (SAFETY * err.powf(-1.0 / ORDER)).clamp(SHRINK_MIN, SAFETY)
        } else {
            SHRINK_MIN
        };
        h * factor
    }
}

/// The error norm of a step: the largest |big − small| / (tol + tol·|small|) over the
/// signals, and which signal it is; infinite when a value is not finite.
pub(crate) fn error_norm(big: &[f64], small: &[f64], tolerance: f64) -> (f64, usize) {
    let mut worst = (0.0_f64, 0);
    for (i, (&b, &s)) in big.iter().zip(small).enumerate() {
        let e = if b.is_finite() && s.is_finite() {
            (b - s).abs() / (tolerance + tolerance * s.abs().max(b.abs()))
        } else {
            f64::INFINITY
        };
        if e > worst.0 || (e.is_nan() && !worst.0.is_nan()) {
            worst = (e, i);
        }
    }
    worst
}

/// Whether a signal changed sign between two step ends (reaching zero counts).
fn crossed(before: f64, after: f64) -> bool {
    (before < 0.0 && after >= 0.0) || (before > 0.0 && after <= 0.0)
}

/// One attempted step, doubled.
enum Attempt {
    Discarded(String),
    /// The error norm and the signal it is set by (the halves' state is kept).
    Done {
        err: f64,
        worst: usize,
    },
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
    if let Stepped::Discarded(why) = sys.step(t, h)? {
        return Ok(Attempt::Discarded(why));
    }
    big.clear();
    big.extend_from_slice(sys.settle(end)?);
    sys.restore(t)?;
    counts.rollbacks += 1;
    if let Some(why) = halves(sys, t, h)? {
        return Ok(Attempt::Discarded(why));
    }
    let small = sys.settle(end)?;
    let (err, worst) = error_norm(big, small, tolerance);
    Ok(Attempt::Done { err, worst })
}

/// Two steps of h/2 from `t`, settled in between (not at the end); the FMU's answer if
/// one discarded.
fn halves(sys: &mut impl Coupled, t: f64, h: f64) -> Result<Option<String>, MasterError> {
    let half = 0.5 * h;
    if let Stepped::Discarded(why) = sys.step(t, half)? {
        return Ok(Some(why));
    }
    sys.settle(t + half)?;
    if let Stepped::Discarded(why) = sys.step(t + half, h - half)? {
        return Ok(Some(why));
    }
    Ok(None)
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
) -> Result<Result<f64, String>, MasterError> {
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
        if let Some(why) = halves(sys, t, c)? {
            return Ok(Err(why));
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
/// grid point, from a first step of `first_step`; `progress` hears each accepted time.
/// The signals must be settled at the start (the system initialized).
pub(crate) fn drive(
    sys: &mut impl Coupled,
    control: &StepControl,
    grid: Grid,
    first_step: f64,
    progress: &mut dyn FnMut(f64),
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
    sys.output(t)?;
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
            Attempt::Discarded(why) => {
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
                if next_row <= last {
                    sys.output(t)?;
                }
                next_row += 1;
            } else {
                t = end;
            }
            progress(t);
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

/// Refuses step control, naming the FMU, when an FMU cannot be set back to an earlier
/// state or cannot take steps of varying length.
fn capable(system: &System) -> Result<(), MasterError> {
    for fmu in &system.fmus {
        let Some(cs) = fmu.model_description.coSimulation.as_ref() else {
            continue;
        };
        if !cs.canGetAndSetFMUstate {
            return Err(MasterError(format!(
                "step control needs every FMU to get and set its state: {} ({}) declares \
                 canGetAndSetFMUstate=\"false\", so a rejected step cannot be rolled back \
                 (run it at a fixed step: leave out --step-control)",
                fmu.name,
                fmu.path.display()
            )));
        }
        if !cs.canHandleVariableCommunicationStepSize {
            return Err(MasterError(format!(
                "step control needs every FMU to take steps of varying length: {} ({}) \
                 declares canHandleVariableCommunicationStepSize=\"false\" (run it at a \
                 fixed step: leave out --step-control)",
                fmu.name,
                fmu.path.display()
            )));
        }
    }
    Ok(())
}

/// The FMU index and value reference of the watched output, or an error naming it.
fn watched(system: &System, event: &Event) -> Result<(usize, u32), MasterError> {
    let what = format!("--event {}.{}", event.component, event.output);
    let index = system
        .fmus
        .iter()
        .position(|f| f.name == event.component)
        .ok_or_else(|| {
            let names: Vec<&str> = system.fmus.iter().map(|f| f.name.as_str()).collect();
            MasterError(format!(
                "{what}: no component '{}' (components: {})",
                event.component,
                names.join(", ")
            ))
        })?;
    let var = system.fmus[index]
        .variable(&event.output)
        .map_err(|e| MasterError(format!("{what}: {e}")))?;
    if var.causality != Causality::Output || var.kind != Some(crate::fmu::Kind::Real) {
        return Err(MasterError(format!(
            "{what}: `{}.{}` is not a Real output (causality {:?}, type {})",
            event.component,
            event.output,
            var.causality,
            var.kind.map_or("String", |k| k.as_str())
        )));
    }
    Ok((index, var.value_reference))
}

fn positive(what: &str, x: f64) -> Result<(), MasterError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(MasterError(format!("{what} {x}: must be finite and > 0")))
    }
}

/// The loaded system as the driver sees it: its FMUs' snapshots, the CSV, the counts of
/// calls.
struct Adapter<'a> {
    system: &'a mut System,
    states: Vec<fmi2FMUstate>,
    event: Option<(usize, u32)>,
    writer: Option<CsvWriter>,
    row: Vec<f64>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    rows: u64,
    do_steps: u64,
    names: Vec<String>,
}

impl Adapter<'_> {
    /// Frees every snapshot (before the FMUs terminate).
    fn free(&mut self) {
        for (fmu, state) in self.system.fmus.iter().zip(self.states.iter_mut()) {
            if !state.is_null() {
                // A failure to free is not worth failing a finished run for.
                let _ = fmu.instance.freeFMUstate(state);
                *state = std::ptr::null_mut();
            }
        }
    }
}

impl Drop for Adapter<'_> {
    fn drop(&mut self) {
        self.free();
    }
}

impl Coupled for Adapter<'_> {
    fn save(&mut self, t: f64) -> Result<(), MasterError> {
        for (fmu, state) in self.system.fmus.iter().zip(self.states.iter_mut()) {
            // A slot holding this FMU's snapshot is overwritten in place (FMI 2.0 §2.1.8).
            check(fmu, "fmi2GetFMUstate", t, fmu.instance.getFMUstate(state))?;
        }
        Ok(())
    }

    fn restore(&mut self, t: f64) -> Result<(), MasterError> {
        for (fmu, state) in self.system.fmus.iter().zip(&self.states) {
            check(fmu, "fmi2SetFMUstate", t, fmu.instance.setFMUstate(*state))?;
        }
        Ok(())
    }

    fn step(&mut self, t: f64, h: f64) -> Result<Stepped, MasterError> {
        for fmu in &self.system.fmus {
            self.do_steps += 1;
            // noSetFMUStatePriorToCurrentPoint = false: the step may be rolled back.
            match fmu.instance.doStep(t, h, 0) {
                fmi2Status::Ok | fmi2Status::Warning => {}
                fmi2Status::Discard => {
                    let messages = fmu.messages();
                    return Ok(Stepped::Discarded(format!(
                        "{} answered fmi2Discard to the step from t = {t} by {h} s{}",
                        fmu.name,
                        messages
                            .last()
                            .map(|m| format!(" ({m})"))
                            .unwrap_or_default()
                    )));
                }
                status => return Err(failure(fmu, "fmi2DoStep", t, status)),
            }
        }
        Ok(Stepped::Done)
    }

    fn settle(&mut self, t: f64) -> Result<&[f64], MasterError> {
        self.system.settle(t)?;
        Ok(self.system.connected())
    }

    fn event_value(&mut self, t: f64) -> Result<f64, MasterError> {
        let (i, vr) = self.event.expect("an event is watched");
        let fmu = &self.system.fmus[i];
        let mut value = [0.0];
        check(
            fmu,
            "fmi2GetReal",
            t,
            fmu.instance.getReal(&[vr], &mut value),
        )?;
        Ok(value[0])
    }

    fn output(&mut self, t: f64) -> Result<(), MasterError> {
        if let Some(w) = self.writer.as_mut() {
            self.system
                .record(t, &mut self.row, &mut self.reals, &mut self.ints)?;
            w.row(t, &self.row)?;
        }
        self.rows += 1;
        Ok(())
    }

    fn signal_name(&self, i: usize) -> String {
        self.names
            .get(i)
            .cloned()
            .unwrap_or_else(|| format!("signal {i}"))
    }
}

/// `System::run` under step control: checks that every FMU can be rolled back and can
/// vary its step, initializes, drives, terminates.
pub(crate) fn run(
    system: &mut System,
    assignments: &[Assignment],
    options: &RunOptions,
    control: &StepControl,
) -> Result<RunSummary, MasterError> {
    let started = Instant::now();
    let (start, stop) = (options.start_time, options.stop_time);
    positive("--step-control tolerance", control.tolerance)?;
    positive("minimum step", control.min_step)?;
    if control.max_step.is_nan() || control.max_step < control.min_step {
        return Err(MasterError(format!(
            "maximum step {}: must be at least the minimum step {}",
            control.max_step, control.min_step
        )));
    }
    positive("first communication step", options.step)?;
    positive("output interval", options.output_interval)?;
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(MasterError(format!(
            "stop time {stop}: must be finite and > start time {start}"
        )));
    }
    capable(system)?;
    let event = match &control.event {
        Some(e) => {
            positive("event tolerance", e.tolerance)?;
            Some(watched(system, e)?)
        }
        None => None,
    };
    system.initialize(assignments, start, stop)?;
    let writer = system.writer(options)?;
    let names = system.connected_names();
    let width = system.headers.len();
    let mut adapter = Adapter {
        states: vec![std::ptr::null_mut(); system.fmus.len()],
        system: &mut *system,
        event,
        writer,
        row: vec![0.0; width],
        reals: Vec::new(),
        ints: Vec::new(),
        rows: 0,
        do_steps: 0,
        names,
    };
    const PROGRESS: u64 = 1000;
    if let Some(bar) = &options.progress {
        bar.set_length(PROGRESS);
    }
    let mut shown = 0;
    let result = drive(
        &mut adapter,
        control,
        Grid {
            start,
            stop,
            interval: options.output_interval,
        },
        options.step,
        &mut |t| {
            if let Some(bar) = &options.progress {
                let at = ((t - start) / (stop - start) * PROGRESS as f64) as u64;
                if at > shown {
                    shown = at;
                    bar.set_position(at);
                }
            }
        },
    );
    if let Some(bar) = &options.progress {
        bar.finish_and_clear();
    }
    if let Some(w) = adapter.writer.as_mut() {
        w.flush()?;
    }
    let (rows, do_steps) = (adapter.rows, adapter.do_steps);
    adapter.free();
    drop(adapter);
    let counts = result.map_err(|e| match &options.csv {
        Some(path) => MasterError(format!(
            "{e}\n  (the {rows} rows computed before the failure are in {})",
            path.display()
        )),
        None => e,
    })?;
    for fmu in &system.fmus {
        check(fmu, "fmi2Terminate", stop, fmu.instance.terminate())?;
    }
    Ok(RunSummary {
        steps: 2 * counts.accepted,
        rows,
        wall: started.elapsed(),
        stop_time: stop,
        rejected: counts.rejected,
        discarded: counts.discarded,
        rollbacks: counts.rollbacks,
        do_steps,
        events: counts.events,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x'' = −x split in two as a co-simulation: "a" integrates x' = v with v held, "b"
    /// integrates v' = −x with x held, each exactly, so the coupling is the only error
    /// (explicit Euler in effect, a local error ∝ h²). "b" discards steps longer than
    /// `discard_above`; the watched output is `watch(t, x)`.
    struct Oscillator {
        x: f64,
        v: f64,
        held: (f64, f64),
        t: f64,
        saved: Option<(f64, f64, (f64, f64), f64)>,
        signals: [f64; 2],
        discard_above: f64,
        watch: fn(f64, f64) -> f64,
        rows: Vec<f64>,
        /// Every step taken (t, h), discarded ones included.
        steps: Vec<(f64, f64)>,
    }

    impl Oscillator {
        fn new() -> Oscillator {
            Oscillator {
                x: 1.0,
                v: 0.0,
                held: (0.0, 0.0),
                t: 0.0,
                saved: None,
                signals: [0.0; 2],
                discard_above: f64::INFINITY,
                watch: |_, x| x,
                rows: Vec::new(),
                steps: Vec::new(),
            }
        }
    }

    impl Coupled for Oscillator {
        fn save(&mut self, t: f64) -> Result<(), MasterError> {
            assert!(
                (t - self.t).abs() <= 1e-12,
                "saved at {t}, the fake is at {}",
                self.t
            );
            self.saved = Some((self.x, self.v, self.held, self.t));
            Ok(())
        }

        fn restore(&mut self, _t: f64) -> Result<(), MasterError> {
            (self.x, self.v, self.held, self.t) = self.saved.expect("a saved state");
            Ok(())
        }

        fn step(&mut self, t: f64, h: f64) -> Result<Stepped, MasterError> {
            assert!(
                (t - self.t).abs() <= 1e-12,
                "step from {t}, the fake is at {}",
                self.t
            );
            assert!(h > 0.0);
            self.steps.push((t, h));
            if h > self.discard_above {
                return Ok(Stepped::Discarded(format!(
                    "b answered fmi2Discard to the step from t = {t} by {h} s"
                )));
            }
            self.x += self.held.0 * h;
            self.v -= self.held.1 * h;
            self.t = t + h;
            Ok(Stepped::Done)
        }

        fn settle(&mut self, _t: f64) -> Result<&[f64], MasterError> {
            self.held = (self.v, self.x);
            self.signals = [self.x, self.v];
            Ok(&self.signals)
        }

        fn event_value(&mut self, t: f64) -> Result<f64, MasterError> {
            Ok((self.watch)(t, self.x))
        }

        fn output(&mut self, t: f64) -> Result<(), MasterError> {
            assert!(
                (t - self.t).abs() <= 1e-12,
                "row at {t}, the fake is at {}",
                self.t
            );
            self.rows.push(t);
            Ok(())
        }

        fn signal_name(&self, i: usize) -> String {
            ["a.x", "b.v"][i].to_owned()
        }
    }

    fn grid(stop: f64, interval: f64) -> Grid {
        Grid {
            start: 0.0,
            stop,
            interval,
        }
    }

    fn drive_fake(
        fake: &mut Oscillator,
        control: &StepControl,
        grid: Grid,
    ) -> Result<Counts, MasterError> {
        drive(fake, control, grid, 0.05, &mut |_| {})
    }

    #[test]
    fn the_controlled_oscillator_follows_its_exact_solution_closer_at_a_tighter_tolerance() {
        let mut errors = Vec::new();
        for tolerance in [1e-5, 1e-7] {
            let mut fake = Oscillator::new();
            let counts =
                drive_fake(&mut fake, &StepControl::new(tolerance), grid(2.0, 0.1)).expect("runs");
            let error = (fake.x - 2.0_f64.cos())
                .abs()
                .max((fake.v + 2.0_f64.sin()).abs());
            assert!(counts.rejected * 10 < counts.accepted, "{counts:?}");
            errors.push((error, counts.accepted));
        }
        // Explicit Euler under a local tolerance: global error ∝ h ∝ √tol.
        assert!(errors[0].0 < 1e-2, "{errors:?}");
        assert!(errors[1].0 < errors[0].0 / 5.0, "{errors:?}");
        assert!(errors[1].1 > 5 * errors[0].1, "{errors:?}");
    }

    #[test]
    fn rows_land_on_the_grid_and_no_step_crosses_a_grid_point() {
        for (stop, interval) in [(2.0, 0.1), (0.25, 0.1), (1.0, 0.003)] {
            let mut fake = Oscillator::new();
            drive_fake(&mut fake, &StepControl::new(1e-6), grid(stop, interval)).expect("runs");
            let expected: Vec<f64> = (0..)
                .map(|k| k as f64 * interval)
                .take_while(|&t| t <= stop * (1.0 + 1e-12))
                .collect();
            assert_eq!(fake.rows, expected, "stop {stop}, interval {interval}");
            assert_eq!(fake.t, stop, "the run ends at the stop time");
            for &(t, h) in &fake.steps {
                for &g in &expected {
                    assert!(
                        !(t < g && g < t + h - 1e-12),
                        "the step from {t} by {h} crosses the grid point {g}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_discarded_step_is_rolled_back_and_retried_shorter() {
        let mut fake = Oscillator::new();
        fake.discard_above = 4e-3;
        let counts = drive_fake(&mut fake, &StepControl::new(1e-4), grid(1.0, 0.1)).expect("runs");
        assert!(counts.discarded > 0, "{counts:?}");
        assert_eq!(fake.t, 1.0);
        // The first step (0.05) is discarded, the retry of half of it too, and so on.
        assert_eq!(fake.steps[0], (0.0, 0.05));
        assert_eq!(fake.steps[1], (0.0, 0.025));
        assert!((fake.x - 1.0_f64.cos()).abs() < 1e-2, "x = {}", fake.x);
    }

    #[test]
    fn a_discard_at_the_minimum_step_fails_naming_the_fmu() {
        let mut fake = Oscillator::new();
        fake.discard_above = 0.0;
        let control = StepControl {
            min_step: 1e-6,
            ..StepControl::new(1e-4)
        };
        let e = drive_fake(&mut fake, &control, grid(1.0, 0.1))
            .unwrap_err()
            .0;
        assert!(e.contains("b answered fmi2Discard"), "{e}");
        assert!(e.contains("--min-step"), "{e}");
        assert!(e.contains("from t = 0"), "{e}");
    }

    #[test]
    fn a_tolerance_missed_at_the_minimum_step_fails_naming_the_signal() {
        let mut fake = Oscillator::new();
        let control = StepControl {
            min_step: 0.01,
            max_step: 0.01,
            ..StepControl::new(1e-12)
        };
        let e = drive_fake(&mut fake, &control, grid(1.0, 0.1))
            .unwrap_err()
            .0;
        assert!(e.contains("minimum step 0.01"), "{e}");
        assert!(e.contains("a.x") || e.contains("b.v"), "{e}");
    }

    #[test]
    fn a_minimum_step_longer_than_the_run_takes_the_run_in_one_step() {
        let mut fake = Oscillator::new();
        let control = StepControl {
            min_step: 5.0,
            ..StepControl::new(1.0)
        };
        let counts = drive_fake(&mut fake, &control, grid(0.25, 1.0)).expect("runs");
        assert_eq!(counts.accepted, 1);
        assert_eq!(fake.rows, vec![0.0]);
        assert_eq!(fake.t, 0.25);
    }

    fn with_event(tolerance: f64, event_tolerance: f64) -> StepControl {
        StepControl {
            event: Some(Event {
                component: "a".to_owned(),
                output: "x".to_owned(),
                tolerance: event_tolerance,
            }),
            ..StepControl::new(tolerance)
        }
    }

    #[test]
    fn a_step_ends_just_after_each_zero_of_the_watched_output() {
        // A zero known exactly: the output t − 0.3217, through the located steps.
        let mut fake = Oscillator::new();
        fake.watch = |t, _| t - 0.3217;
        let counts = drive_fake(&mut fake, &with_event(1e-5, 1e-7), grid(1.0, 0.1)).unwrap();
        assert_eq!(counts.events.len(), 1, "{counts:?}");
        let late = counts.events[0] - 0.3217;
        assert!(
            (0.0..=1e-7).contains(&late),
            "the step ends {late} s after the zero"
        );
        assert!(counts.locating > 0 && counts.locating < 40, "{counts:?}");
        // The oscillator's own zeros (near π/2 and 3π/2): each step lands on the
        // co-simulated x's sign change, x at most a velocity times 1e-7 past zero.
        let mut fake = Oscillator::new();
        let counts = drive_fake(&mut fake, &with_event(1e-7, 1e-7), grid(5.0, 0.1)).unwrap();
        assert_eq!(counts.events.len(), 2, "{counts:?}");
        for (event, zero) in counts.events.iter().zip([0.5, 1.5]) {
            let zero = zero * std::f64::consts::PI;
            assert!(
                (event - zero).abs() < 1e-3,
                "event at {event}, zero at {zero}"
            );
        }
    }

    #[test]
    fn without_an_event_nothing_is_located() {
        let mut fake = Oscillator::new();
        let counts = drive_fake(&mut fake, &StepControl::new(1e-6), grid(5.0, 0.1)).unwrap();
        assert!(
            counts.events.is_empty() && counts.locating == 0,
            "{counts:?}"
        );
    }

    #[test]
    fn the_controller_grows_at_most_fourfold_and_not_right_after_a_rejection() {
        let mut c = Controller::new();
        assert_eq!(c.accepted(1e-3, 1e-12), 4e-3);
        let retry = c.rejected(1e-3, 4.0);
        assert!((retry - 1e-3 * SAFETY / 2.0).abs() < 1e-15, "{retry}");
        assert_eq!(c.rejected(1e-3, 1e6), 1e-3 * SHRINK_MIN);
        assert_eq!(c.rejected(1e-3, f64::NAN), 1e-3 * SHRINK_MIN);
        assert!(
            c.accepted(1e-3, 1e-12) <= 1e-3,
            "no growth after a rejection"
        );
        assert!(
            c.accepted(1e-3, 1e-12) > 1e-3,
            "growth again after an acceptance"
        );
        // An error just within the tolerance shrinks the next step a little.
        let mut c = Controller::new();
        c.accepted(1e-3, 0.5);
        let next = c.accepted(1e-3, 1.0);
        assert!(next < 1e-3 && next > 0.5e-3, "{next}");
    }

    #[test]
    fn the_error_norm_scales_each_signal_and_names_the_worst() {
        let (e, i) = error_norm(&[1.0, 10.0], &[1.0 + 2e-6, 10.0 + 1e-5], 1e-6);
        assert!((e - 1.0).abs() < 1e-3, "{e}");
        assert_eq!(i, 0);
        assert_eq!(
            error_norm(&[0.0, 1.0], &[0.0, f64::NAN], 1e-6),
            (f64::INFINITY, 1)
        );
        assert_eq!(error_norm(&[], &[], 1e-6), (0.0, 0));
    }

    #[test]
    fn an_event_is_parsed_as_component_and_output() {
        let e = Event::parse("environment.penetration").unwrap();
        assert_eq!(
            (e.component.as_str(), e.output.as_str()),
            ("environment", "penetration")
        );
        let e = Event::parse("robot.event.inContact").unwrap();
        assert_eq!(e.output, "event.inContact");
        for bad in ["penetration", ".x", "robot."] {
            let e = Event::parse(bad).unwrap_err().0;
            assert!(e.contains(bad) && e.contains("COMPONENT.OUTPUT"), "{e}");
        }
    }
}
