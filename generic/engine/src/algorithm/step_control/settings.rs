//! How the communication step is controlled: the tolerance, the bounds of the step, the
//! output whose zeros a step lands on.

use crate::MasterError;

/// The smallest step by default (s): far below the steps of mechanical systems with
/// stiff contacts (microseconds), and far above the resolution of times of a few seconds
/// (about 1e-16 s).
pub const DEFAULT_MIN_STEP: f64 = 1e-10;

/// How closely a step end follows a zero of the watched output by default (s): a tenth
/// of a microsecond, far closer than two masters' onsets usually agree.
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
                "--event '{text}': expected COMPONENT.OUTPUT, e.g. mass.x"
            ))),
        }
    }
}
