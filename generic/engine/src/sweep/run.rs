//! Running a sweep: its system resolved (a file's SSP, or a system the front end's
//! catalogue names) and its defaults taken from the SSP, the system loaded once per worker
//! and reset between its runs, the runs spread over the local cores (fixed step or step
//! control), each run ended by its `stop_after` condition if it has one, its metrics
//! computed on its rows kept in memory and its row of the table written as it ends.

use super::catalogue::Catalogue;
use super::check::check_loaded;
use super::design::{self, Run};
use super::model::{Base, Sweep};
use super::table::{Outcome, Row, TableFile};
use crate::MasterError;
use crate::algorithm::RunOptions;
use crate::observer::{InMemory, Observer, StopWatch};
use crate::ssp::Ssp;
use crate::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
use crate::system::Assignment;
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// The table (`sweep.csv`).
    pub out: PathBuf,
    /// Runs at once (one system each).
    pub jobs: usize,
    /// Only these runs (by index): a worker's share of the sweep.
    pub runs: Option<Range<usize>>,
    /// Replace the table instead of resuming it.
    pub restart: bool,
    pub quiet: bool,
}

/// What a sweep did.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepSummary {
    /// Runs of the sweep (or of the share asked for).
    pub runs: usize,
    /// Runs made now (the others were in the table already).
    pub ran: usize,
    pub completed: usize,
    pub diverged: usize,
    pub failed: usize,
    pub wall: Duration,
}

/// Where a sweep's system comes from and how long and at what step it runs, resolved.
struct Resolved {
    ssp: PathBuf,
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
fn resolve(sweep: &Sweep, catalogue: &dyn Catalogue) -> Result<(Resolved, LoadedSsp), MasterError> {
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

/// A worker's loaded system, kept between its runs and reset before each, and the rows of
/// its last run.
struct Worker {
    loaded: Option<LoadedSsp>,
    kept: InMemory,
}

fn one_run(sweep: &Sweep, r: &Resolved, worker: &mut Worker, run: &Run) -> Row {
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
            Ok(loaded) => worker.loaded = Some(loaded),
            Err(e) => return failed(e.0, started),
        }
    }
    let loaded = worker.loaded.as_mut().expect("loaded above");
    let assignments = match assignments(sweep, &loaded.assignments, run) {
        Ok(a) => a,
        Err(e) => return failed(e.0, started),
    };
    let options = RunOptions {
        start_time: r.start,
        stop_time: r.stop,
        step: r.step,
        output_interval: r.step,
        step_control: sweep.step_control.clone(),
    };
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

/// Runs `sweep` (or the share `options.runs`) into `options.out`.
pub fn run_sweep(
    sweep: &Sweep,
    catalogue: &dyn Catalogue,
    options: &SweepOptions,
) -> Result<SweepSummary, MasterError> {
    let started = Instant::now();
    // Loaded once up front: a wrong name or level is refused before any run.
    let (r, first) = resolve(sweep, catalogue)?;
    let sweep = &check_loaded(sweep, &first)?;
    let all = design::runs(sweep);
    let share = match &options.runs {
        Some(range) if range.start >= range.end || range.end > all.len() => {
            return Err(MasterError(format!(
                "--runs {}..{}: the sweep has runs 0..{}",
                range.start,
                range.end,
                all.len()
            )));
        }
        Some(range) => all[range.clone()].to_vec(),
        None => all.clone(),
    };
    let table = TableFile::open(&options.out, sweep, &all, options.restart)?;
    let todo: Vec<Run> = share
        .iter()
        .filter(|run| !table.has(run.index))
        .cloned()
        .collect();
    let table = Mutex::new(table);
    let bar = if options.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        crate::observer::bar(&format!("sweep {}", sweep.file.display()), None)
    };
    bar.set_length(todo.len() as u64);
    let counts = Mutex::new((0, 0, 0));
    // The up-front system is dropped: FMU instances stay on the thread that made them, so
    // each worker thread loads its own once and takes runs from a shared counter.
    drop(first);
    let next = AtomicUsize::new(0);
    let written: Result<(), MasterError> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..options.jobs.clamp(1, todo.len().max(1)))
            .map(|_| {
                scope.spawn(|| -> Result<(), MasterError> {
                    let mut worker = Worker {
                        loaded: None,
                        kept: InMemory::new(),
                    };
                    loop {
                        let Some(run) = todo.get(next.fetch_add(1, Ordering::Relaxed)) else {
                            return Ok(());
                        };
                        let row = one_run(sweep, &r, &mut worker, run);
                        {
                            let mut c = counts.lock().expect("no panic holds it");
                            match row.outcome {
                                Outcome::Completed => c.0 += 1,
                                Outcome::Diverged { .. } => c.1 += 1,
                                Outcome::Failed { .. } => c.2 += 1,
                            }
                        }
                        table.lock().expect("no panic holds it").push(sweep, &row)?;
                        bar.inc(1);
                    }
                })
            })
            .collect();
        workers.into_iter().try_for_each(|w| {
            w.join()
                .unwrap_or_else(|_| Err(MasterError("a sweep worker panicked".into())))
        })
    });
    bar.finish_and_clear();
    let table = table.into_inner().expect("no panic holds it");
    written?;
    table.finish()?;
    let (completed, diverged, failed) = counts.into_inner().expect("no panic holds it");
    Ok(SweepSummary {
        runs: share.len(),
        ran: todo.len(),
        completed,
        diverged,
        failed,
        wall: started.elapsed(),
    })
}
