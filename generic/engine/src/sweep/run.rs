//! One run of a sweep: its system resolved (a file's SSP, or a system the front end's
//! catalogue names) and its defaults taken from the SSP, the system loaded once per worker
//! and reset between its runs (fixed step or step control), the run ended by its
//! `stop_after` condition if it has one, the run's metrics computed on its rows kept in
//! memory.

use super::catalogue::Catalogue;
use super::check::check_loaded;
use super::design::Run;
use super::model::{Base, Sweep};
use super::table::{Outcome, Row, fields};
use crate::MasterError;
use crate::algorithm::RunOptions;
use crate::interrupt::Interrupt;
use crate::observer::{InMemory, Observer, StopWatch};
use crate::ssp::Ssp;
use crate::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
use crate::system::Assignment;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where a sweep's system comes from and how long and at what step it runs, resolved.
pub(crate) struct Resolved {
    pub(crate) ssp: PathBuf,
    parameter_set: ParameterSetChoice,
    start: f64,
    stop: f64,
    step: f64,
}

fn load_system(ssp: &Path, parameter_set: &ParameterSetChoice) -> Result<LoadedSsp, MasterError> {
    load(
        ssp,
        &SspOptions {
            parameter_set: parameter_set.clone(),
            ..SspOptions::default()
        },
    )
}

/// The sweep's system loaded, and its SSP, parameter set, interval and step: the file's
/// stop and step, else the catalogue's for a named system, else the SSP's
/// (DefaultExperiment, the fixed-step annotation), as `run` takes them.
pub(crate) fn resolve(
    sweep: &Sweep,
    catalogue: &dyn Catalogue,
) -> Result<(Resolved, LoadedSsp), MasterError> {
    let at_fault = |e: String| MasterError(format!("{}: {e}", sweep.file.display()));
    let (ssp, parameter_set, stop, step) = match &sweep.base {
        Base::Scenario(name) => {
            let named = catalogue.scenario(name).map_err(at_fault)?;
            (named.ssp, named.parameter_set, named.stop, named.step)
        }
        Base::Ssp {
            path,
            parameter_set,
        } => (
            path.clone(),
            parameter_set
                .as_deref()
                .map_or(ParameterSetChoice::Bound, ParameterSetChoice::parse),
            None,
            None,
        ),
    };
    let loaded = load_system(&ssp, &parameter_set)?;
    let read: &Ssp = &loaded.ssp;
    let missing = |key: &str, what: &str| {
        at_fault(format!(
            "{} gives no {what}: give '{key}' in the sweep file",
            ssp.display()
        ))
    };
    let stop = sweep
        .stop
        .or(stop)
        .or(read.stop_time)
        .ok_or_else(|| missing("stop", "stop time (DefaultExperiment stopTime)"))?;
    let step = sweep
        .step
        .or(step)
        .or(read.step_size)
        .ok_or_else(|| missing("step", "communication step (a fixed-step annotation)"))?;
    let start = read.start_time.unwrap_or(0.0);
    Ok((
        Resolved {
            ssp,
            parameter_set,
            start,
            stop,
            step,
        },
        loaded,
    ))
}

/// The assignments of one run: the base's, then the run's levels and seed.
fn assignments(
    sweep: &Sweep,
    base: &[Assignment],
    run: &Run,
) -> Result<Vec<Assignment>, MasterError> {
    let mut all = base.to_vec();
    for (factor, &level) in sweep.factors.iter().zip(&run.levels) {
        for target in &factor.targets {
            all.push(Assignment::parse(&format!(
                "{}={}",
                target.name(),
                target.map.value(level)?.text()
            ))?);
        }
    }
    if let (Some(r), Some(seed)) = (&sweep.repeats, run.seed) {
        all.push(Assignment::parse(&format!(
            "{}.{}={seed}",
            r.component, r.variable
        ))?);
    }
    Ok(all)
}

/// The options of every run of the sweep.
pub(crate) fn run_options(sweep: &Sweep, r: &Resolved) -> RunOptions {
    RunOptions {
        start_time: r.start,
        stop_time: r.stop,
        step: r.step,
        output_interval: r.step,
        step_control: sweep.step_control.clone(),
    }
}

/// A worker's loaded system, kept between its runs and reset before each, and the rows of
/// its last run.
#[derive(Default)]
pub(crate) struct Worker {
    loaded: Option<LoadedSsp>,
    kept: InMemory,
}

impl Worker {
    /// The fields of run `run`'s row, or None when `interrupt` stopped it (abandoned:
    /// not a row).
    pub(crate) fn fields(
        &mut self,
        sweep: &Sweep,
        r: &Resolved,
        run: &Run,
        interrupt: &Interrupt,
    ) -> Result<Option<Vec<String>>, MasterError> {
        let row = one_run(sweep, r, self, run, interrupt);
        if interrupt.signal().is_some() {
            return Ok(None);
        }
        fields(sweep, &row).map(Some)
    }
}

pub(crate) fn one_run(
    sweep: &Sweep,
    r: &Resolved,
    worker: &mut Worker,
    run: &Run,
    interrupt: &Interrupt,
) -> Row {
    let started = Instant::now();
    let failed = |reason: String, started: Instant| Row {
        run: run.clone(),
        metrics: vec![f64::NAN; sweep.metrics.len()],
        triggered_at: None,
        outcome: Outcome::Failed { reason },
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    let ready = match worker.loaded.as_mut() {
        Some(loaded) => loaded.system.reset(),
        None => Err(MasterError("not loaded".into())),
    };
    if ready.is_err() {
        worker.loaded = None;
        match load_system(&r.ssp, &r.parameter_set) {
            Ok(mut loaded) => {
                loaded.system.set_interrupt(interrupt.clone());
                worker.loaded = Some(loaded);
            }
            Err(e) => return failed(e.0, started),
        }
    }
    let loaded = worker.loaded.as_mut().expect("loaded above");
    let assignments = match assignments(sweep, &loaded.assignments, run) {
        Ok(a) => a,
        Err(e) => return failed(e.0, started),
    };
    let options = run_options(sweep, r);
    let mut watch = sweep.stop_after.clone().map(StopWatch::new);
    let mut observers: Vec<&mut dyn Observer> = vec![&mut worker.kept];
    if let Some(w) = watch.as_mut() {
        observers.push(w);
    }
    let result = loaded.system.run(&assignments, &options, &mut observers);
    let triggered_at = watch.and_then(|w| w.triggered);
    match result {
        Ok(_) => Row {
            run: run.clone(),
            metrics: sweep
                .metrics
                .iter()
                .map(|m| m.of(&worker.kept.table))
                .collect(),
            triggered_at,
            outcome: Outcome::Completed,
            wall_seconds: started.elapsed().as_secs_f64(),
        },
        Err(e) => {
            // The furthest time every FMU reached: a failure after the start is a
            // divergence, one before it a run that never started.
            let reached = loaded
                .system
                .fmus
                .iter()
                .map(|f| f.last_successful_time())
                .collect::<Option<Vec<f64>>>()
                .and_then(|t| t.into_iter().reduce(f64::min));
            // The FMUs may be in a state only a fresh load clears.
            worker.loaded = None;
            let wall_seconds = started.elapsed().as_secs_f64();
            match reached {
                Some(at) if at > r.start => Row {
                    run: run.clone(),
                    metrics: vec![f64::NAN; sweep.metrics.len()],
                    triggered_at,
                    outcome: Outcome::Diverged { at, reason: e.0 },
                    wall_seconds,
                },
                _ => Row {
                    wall_seconds,
                    ..failed(e.0, started)
                },
            }
        }
    }
}

/// Checks `sweep` against the FMUs it would run: its system loads, every parameter it sets
/// is declared and takes its values, every metric's signal is recorded. Runs nothing.
pub fn check_sweep(sweep: &Sweep, catalogue: &dyn Catalogue) -> Result<(), MasterError> {
    let (_, loaded) = resolve(sweep, catalogue)?;
    check_loaded(sweep, &loaded).map(drop)
}

/// `sweep` ready to run: its system resolved, checked against the FMUs (the checked
/// sweep is returned) and its interval and step checked before the first run, by the
/// fixed-step algorithm's own check on the first system loaded (a stop off the step grid
/// that an FMU cannot end with a shorter step, or a run past the step bound, would fail
/// every run).
pub(crate) fn prepare(
    sweep: &Sweep,
    catalogue: &dyn Catalogue,
) -> Result<(Resolved, Sweep), MasterError> {
    let (r, first) = resolve(sweep, catalogue)?;
    run_options(sweep, &r).check(&first.system).map_err(|e| {
        MasterError(format!(
            "{}: stop {} and step {}: {e}",
            sweep.file.display(),
            r.stop,
            r.step
        ))
    })?;
    let checked = check_loaded(sweep, &first)?;
    Ok((r, checked))
}
