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
//! Counting: the result is made of the half steps, so [`crate::algorithm::RunSummary::steps`] counts two
//! communication steps per accepted step; the `fmi2DoStep` calls (three per FMU per
//! attempt, two per event-locating trial) are counted apart.

mod controller;
mod coupled;
mod drive;
mod run;
mod settings;

pub(crate) use run::{check_options, run};
pub use settings::{DEFAULT_EVENT_TOLERANCE, DEFAULT_MIN_STEP, Event, StepControl};

#[cfg(test)]
mod tests;
