//! A sweep driven to its end: its design checked and its table opened (locked) before the
//! first run, its runs taken in order from a shared counter by `jobs` workers, each a
//! thread with its own system, or a thread that hands its runs to a worker process (so a
//! binary that kills its process with a signal costs one row, not the sweep), each row
//! written as its run ends, the table sorted at the end; stopped cleanly by an interrupt.

use super::catalogue::Catalogue;
use super::design::Design;
use super::model::Sweep;
use super::process::{WorkerProcess, WorkerProgram};
use super::run::{Resolved, Worker, prepare};
use super::table::TableFile;
use crate::MasterError;
use crate::interrupt::Interrupt;
use std::ops::Range;
use std::path::PathBuf;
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

/// Where a sweep's runs are made.
#[derive(Clone, Debug, Default)]
pub enum Isolation {
    /// In this process, a system per worker thread.
    #[default]
    Threads,
    /// In worker processes, one per job, each started again when it dies.
    Processes(WorkerProgram),
}

/// Runs `sweep` (or the share `options.runs`) into `options.out`.
pub fn run_sweep(
    sweep: &Sweep,
    catalogue: &dyn Catalogue,
    options: &SweepOptions,
) -> Result<SweepSummary, MasterError> {
    run_sweep_until(
        sweep,
        catalogue,
        options,
        &Isolation::Threads,
        &Interrupt::new(),
    )
}

/// One job's way of making a run: its fields, or None when abandoned.
enum Job<'a> {
    Thread(Box<Worker>),
    Process(WorkerProcess<'a>),
}

impl Job<'_> {
    fn fields(
        &mut self,
        sweep: &Sweep,
        r: &Resolved,
        design: &Design,
        index: usize,
        interrupt: &Interrupt,
    ) -> Result<Option<Vec<String>>, MasterError> {
        let run = design.run(index);
        match self {
            Job::Thread(worker) => worker.fields(sweep, r, &run, interrupt),
            Job::Process(process) => process.fields(sweep, &run, interrupt),
        }
    }
}

/// [`run_sweep`] with its runs made as `isolation` says, until `interrupt` is set
/// (SIGINT, SIGTERM): then no new run starts, the running ones stop at the end of their
/// step (or, in a worker process the signal did not reach, finish) and only whole rows
/// are kept, so the same sweep started again runs what is missing; the error says how
/// far the sweep got.
pub fn run_sweep_until(
    sweep: &Sweep,
    catalogue: &dyn Catalogue,
    options: &SweepOptions,
    isolation: &Isolation,
    interrupt: &Interrupt,
) -> Result<SweepSummary, MasterError> {
    let started = Instant::now();
    // Loaded once up front: a wrong name, level, stop or step is refused before any run.
    let (r, checked) = prepare(sweep, catalogue)?;
    let sweep = &checked;
    crate::csv::refuse_input_as_output(&options.out, &[&sweep.file, &r.ssp])?;
    let design =
        Design::new(sweep).map_err(|e| MasterError(format!("{}: {e}", sweep.file.display())))?;
    let share = match &options.runs {
        Some(range) if range.start >= range.end || range.end > design.len() => {
            return Err(MasterError(format!(
                "--runs {}..{}: the sweep has runs 0..{}",
                range.start,
                range.end,
                design.len()
            )));
        }
        Some(range) => range.clone(),
        None => 0..design.len(),
    };
    let table = TableFile::open(&options.out, sweep, &design, options.restart)?;
    let todo = share.len() - table.count_in(share.clone());
    let table = Mutex::new(table);
    let bar = if options.quiet {
        indicatif::ProgressBar::hidden()
    } else {
        crate::observer::bar(&format!("sweep {}", sweep.file.display()), None)
    };
    bar.set_length(todo as u64);
    let counts = Mutex::new((0, 0, 0));
    let next = AtomicUsize::new(share.start);
    let status_at = super::table::header(sweep).len() - 4;
    let written: Result<(), MasterError> = std::thread::scope(|scope| {
        let workers: Vec<_> = (0..options.jobs.clamp(1, todo.max(1)))
            .map(|_| {
                scope.spawn(|| -> Result<(), MasterError> {
                    // FMU instances stay on the thread that made them: each job loads its
                    // own system once and takes runs from the shared counter.
                    let mut job = match isolation {
                        Isolation::Threads => Job::Thread(Box::default()),
                        Isolation::Processes(program) => Job::Process(WorkerProcess::new(program)),
                    };
                    loop {
                        if interrupt.signal().is_some() {
                            return Ok(());
                        }
                        let index = next.fetch_add(1, Ordering::Relaxed);
                        if index >= share.end {
                            return Ok(());
                        }
                        if table.lock().expect("no panic holds it").has(index) {
                            continue;
                        }
                        let Some(fields) = job.fields(sweep, &r, &design, index, interrupt)? else {
                            return Ok(());
                        };
                        {
                            let mut c = counts.lock().expect("no panic holds it");
                            match fields[status_at].as_str() {
                                "completed" => c.0 += 1,
                                "diverged" => c.1 += 1,
                                _ => c.2 += 1,
                            }
                        }
                        table
                            .lock()
                            .expect("no panic holds it")
                            .push_fields(index, fields)?;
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
    let (completed, diverged, failed) = counts.into_inner().expect("no panic holds it");
    let in_share = table.count_in(share.clone());
    table.finish()?;
    if let Some(signal) = interrupt.requested() {
        return Err(MasterError(format!(
            "sweep {} interrupted by {signal}: {in_share} of its {} runs are in {} ({} \
             now); the runs that were running when it came were left out, and the same \
             command runs what is missing",
            sweep.file.display(),
            share.len(),
            options.out.display(),
            completed + diverged + failed,
        )));
    }
    Ok(SweepSummary {
        runs: share.len(),
        ran: completed + diverged + failed,
        completed,
        diverged,
        failed,
        wall: started.elapsed(),
    })
}
