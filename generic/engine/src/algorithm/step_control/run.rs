//! A run under step control: every FMU checked able to roll back and vary its step, the
//! watched output resolved, the system initialized, driven to the stop time (or to the
//! instant an observer stops it), terminated.

use super::coupled::Controlled;
use super::drive::{Grid, drive};
use super::settings::{Event, StepControl};
use crate::MasterError;
use crate::algorithm::feed::Feed;
use crate::algorithm::options::{RunOptions, RunSummary, bounded, interval, positive};
use crate::observer::Observer;
use crate::system::{Assignment, States, System};
use fmi_rs::model_description::fmi2::Causality;
use std::time::Instant;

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
    if var.causality != Causality::Output
        || var.kind != crate::fmu::AnyType::Scalar(crate::fmu::Kind::Real)
    {
        return Err(MasterError(format!(
            "{what}: `{}.{}` is not a Real output (causality {:?}, type {})",
            event.component,
            event.output,
            var.causality,
            var.kind.as_str()
        )));
    }
    Ok((index, var.value_reference))
}

/// Checks the options of a run under `control` that need no system.
pub(crate) fn check_options(
    options: &RunOptions,
    control: &StepControl,
) -> Result<(), MasterError> {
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
    interval(start, stop)?;
    bounded("output rows", options.output_interval, start, stop)
}

/// `System::run` under `control`.
pub(crate) fn run(
    system: &mut System,
    assignments: &[Assignment],
    options: &RunOptions,
    control: &StepControl,
    observers: &mut [&mut dyn Observer],
) -> Result<RunSummary, MasterError> {
    let started = Instant::now();
    let (start, stop) = (options.start_time, options.stop_time);
    check_options(options, control)?;
    capable(system)?;
    let event = match &control.event {
        Some(e) => {
            positive("event tolerance", e.tolerance)?;
            Some(watched(system, e)?)
        }
        None => None,
    };
    system.check_interrupt(start)?;
    system.initialize(assignments, start, stop)?;
    let feed = Feed::start(system, observers, start, stop)?;
    let names = system.connected_names();
    let states = States::new(&system.fmus);
    let mut controlled = Controlled {
        system: &mut *system,
        states,
        event,
        feed,
        do_steps: 0,
        names,
    };
    let result = drive(
        &mut controlled,
        control,
        Grid {
            start,
            stop,
            interval: options.output_interval,
        },
        options.step,
    );
    let counts = controlled.feed.finish(result)?;
    let (rows, do_steps) = (controlled.feed.rows, controlled.do_steps);
    drop(controlled);
    let end = counts
        .terminated
        .as_ref()
        .map(|t| t.time)
        .or(counts.stopped_at)
        .unwrap_or(stop);
    system.terminate(end)?;
    Ok(RunSummary {
        steps: 2 * counts.accepted,
        rows,
        wall: started.elapsed(),
        stop_time: end,
        stopped_early: counts.stopped_at.is_some(),
        terminated: counts.terminated,
        rejected: counts.rejected,
        discarded: counts.discarded,
        rollbacks: counts.rollbacks,
        do_steps,
        events: counts.events,
    })
}
