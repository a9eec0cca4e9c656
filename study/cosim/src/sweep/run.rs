//! Running a sweep: the system loaded once per worker and reset between its runs, the
//! runs spread over the local cores, each run's row written as it ends.

use super::design::{self, Run};
use super::spec::{Base, Factor, Level, Levels, Sweep};
use super::table::{Outcome, Row, TableFile};
use super::values;
use cosim_engine::MasterError;
use cosim_engine::csv::Table;
use cosim_engine::run::{RunOptions, System};
use cosim_engine::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
use cosim_engine::system::Assignment;
use fmi_rs::model_description::fmi2::{Causality, ScalarVariable, VariableType};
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
    /// The directory of the paper's SSP, for a sweep over one of its scenarios.
    pub fmu_dir: PathBuf,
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

/// Where a sweep's system comes from, resolved.
struct Resolved {
    ssp: PathBuf,
    parameter_set: ParameterSetChoice,
    stop: f64,
    step: f64,
}

fn resolve(sweep: &Sweep, fmu_dir: &Path) -> Result<Resolved, MasterError> {
    let step = sweep.step.unwrap_or(crate::paper::DEFAULT_STEP);
    match &sweep.base {
        Base::Scenario(name) => {
            let scenario = contact_system::scenario(name).ok_or_else(|| {
                MasterError(format!(
                    "{}: no scenario '{name}' (the scenarios are {})",
                    sweep.file.display(),
                    contact_system::SCENARIOS
                        .iter()
                        .map(|s| s.name)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?;
            Ok(Resolved {
                ssp: fmu_dir.join(fmu_packer::ssp::SSP_FILE),
                parameter_set: ParameterSetChoice::Named(scenario.name.to_owned()),
                stop: sweep.stop.unwrap_or(scenario.stop_time),
                step,
            })
        }
        Base::Ssp {
            path,
            parameter_set,
        } => {
            let stop = match sweep.stop {
                Some(stop) => stop,
                None => cosim_engine::ssp::Ssp::read(path)?
                    .stop_time
                    .ok_or_else(|| {
                        MasterError(format!(
                            "{}: {} has no DefaultExperiment stopTime: give 'stop'",
                            sweep.file.display(),
                            path.display()
                        ))
                    })?,
            };
            Ok(Resolved {
                ssp: path.clone(),
                parameter_set: parameter_set
                    .as_deref()
                    .map_or(ParameterSetChoice::Bound, ParameterSetChoice::parse),
                stop,
                step,
            })
        }
    }
}

fn load_system(r: &Resolved) -> Result<LoadedSsp, MasterError> {
    load(
        &r.ssp,
        &SspOptions {
            parameter_set: r.parameter_set.clone(),
            ..SspOptions::default()
        },
    )
}

/// The declaration of a parameter the sweep sets: the component and the variable exist,
/// and it is a parameter. `what` names the factor (or the repeats) in a refusal.
fn declared<'a>(
    sweep: &Sweep,
    system: &'a System,
    what: &str,
    component: &str,
    variable: &str,
) -> Result<&'a ScalarVariable, MasterError> {
    let bad = |message: String| {
        MasterError(format!(
            "{}: {what} '{component}.{variable}': {message}",
            sweep.file.display()
        ))
    };
    let fmu = system
        .fmus
        .iter()
        .find(|f| f.name == component)
        .ok_or_else(|| {
            let names: Vec<&str> = system.fmus.iter().map(|f| f.name.as_str()).collect();
            bad(format!(
                "the system has no component '{component}' (components: {})",
                names.join(", ")
            ))
        })?;
    let v = fmu
        .model_description
        .modelVariables
        .iter()
        .find(|v| v.name == variable)
        .ok_or_else(|| bad(format!("the {component} FMU has no variable '{variable}'")))?;
    if v.causality != Causality::Parameter {
        return Err(bad(format!(
            "it is a variable of causality {:?}; a sweep sets parameters",
            v.causality
        )));
    }
    Ok(v)
}

/// Checks the values a sweep gives a declared parameter, each `(level, value)`: every value
/// has its type and lies within its declared bounds.
fn check_values(
    sweep: &Sweep,
    what: &str,
    name: &str,
    v: &ScalarVariable,
    values: &[(Level, Level)],
    range: bool,
) -> Result<(), MasterError> {
    let bad = |message: String| {
        MasterError(format!(
            "{}: {what} '{name}': {message}",
            sweep.file.display()
        ))
    };
    // A mapped value is named with the level it comes from.
    let shown = |l: Level| match l {
        Level::Number(x) => x.to_string(),
        Level::Boolean(b) => b.to_string(),
    };
    let value = |level: Level, value: Level| {
        if level == value {
            format!("level {}", shown(level))
        } else {
            format!("value {} (of level {})", shown(value), shown(level))
        }
    };
    let bound = |b: &Option<String>| b.as_deref().and_then(|s| s.trim().parse::<f64>().ok());
    let (integer, min, max) = match &v.variableType {
        VariableType::Real { min, max, .. } => (false, bound(min), bound(max)),
        VariableType::Integer { min, max, .. } => (true, bound(min), bound(max)),
        VariableType::Boolean { .. } => {
            return match values.iter().find(|(_, x)| !matches!(x, Level::Boolean(_))) {
                Some(&(l, x)) => Err(bad(format!(
                    "{} is not a boolean (it is a Boolean parameter)",
                    value(l, x)
                ))),
                None => Ok(()),
            };
        }
        other => return Err(bad(format!("a {} parameter cannot be swept", other.name()))),
    };
    if integer && range {
        return Err(bad(
            "an Integer parameter takes 'levels', not a 'range'".into()
        ));
    }
    for &(level, x) in values {
        let Level::Number(n) = x else {
            return Err(bad(format!(
                "{} is a boolean; it is a number parameter",
                value(level, x)
            )));
        };
        if integer && n.fract() != 0.0 {
            return Err(bad(format!(
                "{} is not an integer (it is an Integer parameter)",
                value(level, x)
            )));
        }
        if let Some(min) = min
            && n < min
        {
            return Err(bad(format!(
                "{} is below its declared min {min}",
                value(level, x)
            )));
        }
        if let Some(max) = max
            && n > max
        {
            return Err(bad(format!(
                "{} is above its declared max {max}",
                value(level, x)
            )));
        }
    }
    Ok(())
}

/// How a refusal names a factor's parameter: the factor's own name for a factor of one
/// parameter set to the level, else the factor and its `set`.
fn what(factor: &Factor) -> String {
    if factor.is_plain() {
        "factor".to_owned()
    } else {
        format!("factor '{}': set", factor.name)
    }
}

/// Checks that every parameter `factor` sets is declared, and that a factor of several
/// parameters is not also named as one of the system's parameters.
fn check_declared(sweep: &Sweep, system: &System, factor: &Factor) -> Result<(), MasterError> {
    for target in &factor.targets {
        declared(
            sweep,
            system,
            &what(factor),
            &target.component,
            &target.variable,
        )?;
    }
    if !factor.is_plain()
        && let Some((c, v)) = factor.name.split_once('.')
        && system.fmus.iter().any(|f| {
            f.name == c
                && f.model_description
                    .modelVariables
                    .iter()
                    .any(|x| x.name == v)
        })
    {
        return Err(MasterError(format!(
            "{}: factor '{}': 'name' is a variable of the system and the factor has 'set': \
             with 'set', 'name' is the column of the level only; give the factor another \
             name, and the parameter a [[factor.set]]",
            sweep.file.display(),
            factor.name
        )));
    }
    Ok(())
}

/// Checks every value `factor` gives its parameters (its bases put in).
fn check_factor(sweep: &Sweep, system: &System, factor: &Factor) -> Result<(), MasterError> {
    let (levels, range) = match &factor.levels {
        Levels::List(levels) => (levels.clone(), false),
        Levels::Range { low, high, .. } => (vec![Level::Number(*low), Level::Number(*high)], true),
    };
    for target in &factor.targets {
        let what = what(factor);
        let v = declared(sweep, system, &what, &target.component, &target.variable)?;
        let values = levels
            .iter()
            .map(|&l| Ok((l, target.map.value(l)?)))
            .collect::<Result<Vec<(Level, Level)>, MasterError>>()?;
        check_values(sweep, &what, &target.name(), v, &values, range)?;
    }
    Ok(())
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

/// A worker's loaded system: kept between its runs, reset before each.
struct Worker {
    loaded: Option<LoadedSsp>,
    kept: Table,
}

fn one_run(sweep: &Sweep, r: &Resolved, worker: &mut Worker, run: &Run) -> Row {
    let started = Instant::now();
    let failed = |reason: String, started: Instant| Row {
        run: run.clone(),
        metrics: vec![f64::NAN; sweep.metrics.len()],
        outcome: Outcome::Failed { reason },
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    let ready = match worker.loaded.as_mut() {
        Some(loaded) => loaded.system.reset(),
        None => Err(MasterError("not loaded".into())),
    };
    if ready.is_err() {
        worker.loaded = None;
        match load_system(r) {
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
        start_time: 0.0,
        stop_time: r.stop,
        step: r.step,
        output_interval: r.step,
        csv: None,
        progress: None,
        step_control: None,
    };
    match loaded
        .system
        .run_kept(&assignments, &options, &mut worker.kept)
    {
        Ok(_) => Row {
            run: run.clone(),
            metrics: sweep.metrics.iter().map(|m| m.of(&worker.kept)).collect(),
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
                Some(at) if at > 0.0 => Row {
                    run: run.clone(),
                    metrics: vec![f64::NAN; sweep.metrics.len()],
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

/// Checks `sweep` against the FMUs it would run (`fmu_dir` for a scenario's): its system
/// loads, every parameter it sets is declared and takes its values, every metric's
/// outputs exist. Runs nothing.
pub fn check_sweep(sweep: &Sweep, fmu_dir: &Path) -> Result<(), MasterError> {
    let r = resolve(sweep, fmu_dir)?;
    check_loaded(sweep, &load_system(&r)?).map(drop)
}

/// Checks `sweep` against its loaded system and gives it back with its maps' bases put in
/// ([`Sweep::with_bases`]): the sweep that runs.
fn check_loaded(sweep: &Sweep, first: &LoadedSsp) -> Result<Sweep, MasterError> {
    for factor in &sweep.factors {
        check_declared(sweep, &first.system, factor)?;
    }
    let sweep = sweep.with_bases(&values::of_loaded(first))?;
    for factor in &sweep.factors {
        check_factor(&sweep, &first.system, factor)?;
    }
    if let Some(rep) = &sweep.repeats {
        let seeds: Vec<(Level, Level)> = rep
            .seeds
            .iter()
            .map(|&s| (Level::Number(s as f64), Level::Number(s as f64)))
            .collect();
        let what = "repeats.parameter";
        let v = declared(&sweep, &first.system, what, &rep.component, &rep.variable)?;
        let name = format!("{}.{}", rep.component, rep.variable);
        check_values(&sweep, what, &name, v, &seeds, false)?;
    }
    for metric in &sweep.metrics {
        for column in metric.columns() {
            if !first.system.headers.iter().any(|h| h == column) {
                return Err(MasterError(format!(
                    "{}: metric '{}' needs the output {column}, which the system does not have",
                    sweep.file.display(),
                    metric.name()
                )));
            }
        }
    }
    Ok(sweep)
}

/// Runs `sweep` (or the share `options.runs`) into `options.out`.
pub fn run_sweep(sweep: &Sweep, options: &SweepOptions) -> Result<SweepSummary, MasterError> {
    let started = Instant::now();
    let r = resolve(sweep, &options.fmu_dir)?;
    // Loaded once up front: a wrong name or level is refused before any run.
    let first = load_system(&r)?;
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
        cosim_engine::progress::bar(&format!("sweep {}", sweep.file.display()), None)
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
                        kept: Table {
                            headers: Vec::new(),
                            time: Vec::new(),
                            columns: Vec::new(),
                        },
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
