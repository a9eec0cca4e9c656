//! The status test of every FMI call a run makes, and the message of one that fails.

use crate::MasterError;
use crate::fmu::{Fmu, ok};
use fmi_rs::fmi2::types::fmi2Status;

/// The hot path of every FMI call of a run: nothing but the status test.
#[inline(always)]
pub(crate) fn check(
    fmu: &Fmu,
    function: &str,
    time: f64,
    status: fmi2Status,
) -> Result<(), MasterError> {
    if ok(status) {
        Ok(())
    } else {
        Err(failure(fmu, function, time, status))
    }
}

/// What the run reports when an FMU call fails: time, FMU, status and its messages.
#[cold]
#[inline(never)]
pub(crate) fn failure(fmu: &Fmu, function: &str, time: f64, status: fmi2Status) -> MasterError {
    failure_detailed(fmu, function, time, status, "")
}

/// [`failure`] with `detail` after the status (e.g. the step a discard refused).
#[cold]
#[inline(never)]
pub(crate) fn failure_detailed(
    fmu: &Fmu,
    function: &str,
    time: f64,
    status: fmi2Status,
    detail: &str,
) -> MasterError {
    let messages = fmu.messages();
    MasterError(format!(
        "{} failed at t = {time}: {function} returned {status:?}{detail}{}\n{}",
        fmu.name,
        fmu.last_successful_time()
            .map(|t| format!(" (last successful time {t})"))
            .unwrap_or_default(),
        if messages.is_empty() {
            "  (the FMU logged nothing)".to_owned()
        } else {
            messages
                .iter()
                .rev()
                .take(10)
                .rev()
                .map(|m| format!("  {m}"))
                .collect::<Vec<_>>()
                .join("\n")
        }
    ))
}
