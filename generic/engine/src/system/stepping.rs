//! One communication step of every FMU and what its statuses mean (FMI 2.0 §4.2.2–4.2.3):
//! done, discarded (the step may be retried shorter), or a terminate request (the FMU
//! ends the run at its last successful time). The one place every algorithm learns it.

use super::System;
use crate::MasterError;
use crate::call::{failure, failure_detailed};
use crate::fmu::Fmu;
use fmi_rs::fmi2::types::{fmi2Status, fmi2StatusKind};

/// An FMU's request to end the run (`fmi2DoStep` answered `fmi2Discard` with
/// `fmi2GetBooleanStatus(fmi2Terminated)` true): which one, and when it ended.
#[derive(Clone, Debug, PartialEq)]
pub struct Termination {
    /// The component's instance name.
    pub component: String,
    /// Its `fmi2LastSuccessfulTime` (the step's start when it gives none).
    pub time: f64,
}

/// How a step of every FMU ended.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum StepOutcome {
    Done,
    /// The FMU of this index answered `fmi2Discard` with no terminate request; the FMUs
    /// after it were not stepped.
    Discarded(usize),
    /// An FMU asked to end the run; the FMUs after it were not stepped.
    Terminated(Termination),
}

impl System {
    /// Steps every FMU from `time` by `h` with its inputs as they are.
    /// `rollback_possible` tells the FMUs the step may be taken back
    /// (`noSetFMUStatePriorToCurrentPoint` false). An error status but Discard fails the
    /// run; a Discard is a terminate request or a refused step.
    #[inline(always)]
    pub(crate) fn step(
        &self,
        time: f64,
        h: f64,
        rollback_possible: bool,
    ) -> Result<StepOutcome, MasterError> {
        let no_prior = i32::from(!rollback_possible);
        for (i, fmu) in self.fmus.iter().enumerate() {
            match fmu.instance.doStep(time, h, no_prior) {
                fmi2Status::Ok | fmi2Status::Warning => {}
                status => return not_done(i, fmu, time, status),
            }
        }
        Ok(StepOutcome::Done)
    }

    /// Why the FMU of index `fmu` discarded the step from `time` by `h`, for a message.
    #[cold]
    pub(crate) fn discarded(&self, fmu: usize, time: f64, h: f64) -> String {
        let fmu = &self.fmus[fmu];
        format!(
            "{} answered fmi2Discard to the step from t = {time} to {} and asks for no \
             termination (fmi2Terminated false){}",
            fmu.name,
            time + h,
            fmu.messages()
                .last()
                .map(|m| format!(": {m}"))
                .unwrap_or_default()
        )
    }

    /// The failure of a discarded step where no step can be retried (a fixed step): the
    /// FMU, the step's start and end, its messages.
    #[cold]
    pub(crate) fn discard_failure(&self, fmu: usize, time: f64, h: f64) -> MasterError {
        failure_detailed(
            &self.fmus[fmu],
            "fmi2DoStep",
            time,
            fmi2Status::Discard,
            &format!(
                " for the step from t = {time} to {}, with no terminate request \
                 (fmi2Terminated false)",
                time + h
            ),
        )
    }
}

/// What a step that did not end OK means: a terminate request, a discarded step, or a
/// failure.
#[cold]
#[inline(never)]
fn not_done(
    index: usize,
    fmu: &Fmu,
    time: f64,
    status: fmi2Status,
) -> Result<StepOutcome, MasterError> {
    if status != fmi2Status::Discard {
        return Err(failure(fmu, "fmi2DoStep", time, status));
    }
    if terminated(fmu) {
        return Ok(StepOutcome::Terminated(Termination {
            component: fmu.name.clone(),
            time: fmu.last_successful_time().unwrap_or(time),
        }));
    }
    Ok(StepOutcome::Discarded(index))
}

/// Whether the FMU asks to end the run: `fmi2GetBooleanStatus(fmi2Terminated)` (an FMU
/// that cannot answer asks nothing).
fn terminated(fmu: &Fmu) -> bool {
    let mut value = 0;
    fmu.instance
        .getBooleanStatus(&fmi2StatusKind::Terminated, &mut value)
        == fmi2Status::Ok
        && value != 0
}
