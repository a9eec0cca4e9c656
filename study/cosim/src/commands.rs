//! The commands of `cosim`, with every option resolved: what the binary calls once clap
//! has read the command line (the binary is the command line and nothing else).

use crate::paper::{self, DEFAULT_OUTPUT_INTERVAL, DEFAULT_STEP, Job};
use contact_report::{HuntCrossleyRuns, ReportInputs, RestTimeRun, ScenarioResult, write_report};
use contact_system::{Family, SCENARIOS, Scenario};
use cosim_engine::MasterError;
use cosim_engine::algorithm::step_control::StepControl;
use cosim_engine::check::{Tolerance, compare};
use cosim_engine::fmu::Loading;
use cosim_engine::interrupt::Interrupt;
use cosim_engine::loops::Loops;
use cosim_engine::system::{Assignment, Recording};
use std::path::PathBuf;
use std::process::ExitCode;

/// What the commands read, with every default filled in.
pub struct Options {
    pub scenario: Option<&'static Scenario>,
    /// `run`'s system, when not the paper's.
    pub ssp: Option<PathBuf>,
    pub parameter_set: Option<String>,
    pub fmu_overrides: Vec<(String, PathBuf)>,
    pub recording: Recording,
    pub fmu_dir: PathBuf,
    /// Whether `fmu_dir` is the user's (`--fmu-dir`), which the master never rebuilds into.
    pub fmu_dir_given: bool,
    pub results: PathBuf,
    /// Communication step override; by default [`DEFAULT_STEP`].
    pub step: Option<f64>,
    pub stop: Option<f64>,
    /// The interval of the CSV rows; by default [`DEFAULT_OUTPUT_INTERVAL`] for the
    /// paper's runs, the step for any other system.
    pub output_interval: Option<f64>,
    pub sets: Vec<Assignment>,
    pub out: Option<PathBuf>,
    pub event_tolerance: f64,
    pub tolerance: Tolerance,
    pub jobs: usize,
    pub halving: bool,
    pub quiet: bool,
    pub interface_models: bool,
    /// `run --step-control`: the step under error control.
    pub step_control: Option<StepControl>,
    /// `run --loops`: algebraic loops refused or solved.
    pub loops: Loops,
    /// `run --log`, `--python`: how the FMUs are loaded.
    pub loading: Loading,
    /// Set by SIGINT or SIGTERM for the commands that stop cleanly on them (`run`,
    /// `sweep`): the run stops at the end of its step.
    pub interrupt: Interrupt,
}

impl Options {
    /// Every option at its default.
    pub fn defaults() -> Options {
        let root = fmu_packer::workspace_root();
        Options {
            scenario: None,
            ssp: None,
            parameter_set: None,
            fmu_overrides: Vec::new(),
            recording: Recording::Outputs,
            fmu_dir: root.join("dist"),
            fmu_dir_given: false,
            // Under the current folder, as the help says, wherever the build tree is.
            results: PathBuf::from("results"),
            step: None,
            stop: None,
            output_interval: None,
            sets: Vec::new(),
            out: None,
            event_tolerance: contact_report::convergence::EVENT_BETWEEN_MASTERS,
            tolerance: Tolerance::default(),
            jobs: paper::default_threads(),
            halving: true,
            quiet: false,
            interface_models: true,
            step_control: None,
            loops: Loops::default(),
            loading: Loading::default(),
            interrupt: Interrupt::new(),
        }
    }
}

/// A command's failure once `interrupt` was set: the message, and an exit status that
/// names the signal (128 + its number) by a normal exit, so that everything the command
/// held (FMUs, extracted files) was freed and removed on the way out.
fn interrupted(interrupt: &Interrupt, e: MasterError) -> Result<ExitCode, MasterError> {
    match interrupt.exit_status() {
        Some(status) => {
            eprintln!("cosim: {e}");
            Ok(ExitCode::from(status))
        }
        None => Err(e),
    }
}

/// The workspace's own `dist/` is packaged again when its FMUs are older than their
/// sources; a directory given with `--fmu-dir` is used as it is.
fn fmus_ready(o: &Options) -> Result<(), MasterError> {
    if o.fmu_dir_given {
        Ok(())
    } else {
        paper::ensure_fmus(&o.fmu_dir, env!("CARGO_PKG_NAME"))
    }
}

/// Whether `paper` also runs `scenario` at half its step. The published-gains runs never
/// reach the wall (docs/model.md §9 item 7): they are smooth free-space runs at the variable
/// family's step, whose halving the variable runs already show, so they are not repeated.
fn halved(o: &Options, scenario: &Scenario) -> bool {
    o.halving && scenario.family != Family::VariablePublishedGains
}

/// The communication step of every run: `--step` if given, else the default.
fn step_of(o: &Options) -> f64 {
    o.step.unwrap_or(DEFAULT_STEP)
}

/// The rows' interval of the paper's runs: `--output-interval` if given, else the
/// paper's.
fn paper_interval(o: &Options) -> f64 {
    o.output_interval.unwrap_or(DEFAULT_OUTPUT_INTERVAL)
}

/// `run`: any SSP or FMU through the engine, as it is (nothing is built); without one,
/// the paper's system (packaged again first when stale), with a scenario's parameter set
/// and stop time, and the paper's output interval.
pub fn run(o: &Options) -> Result<ExitCode, MasterError> {
    use cosim_engine::command::{self, RunRequest};
    use cosim_engine::ssp::load::ParameterSetChoice;
    let system = match &o.ssp {
        Some(path) => path.clone(),
        None => {
            fmus_ready(o)?;
            o.fmu_dir.join(fmu_packer::ssp::SSP_FILE)
        }
    };
    let one_fmu = system
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    if one_fmu && o.scenario.is_some() {
        return Err(MasterError(format!(
            "{}: a single FMU has no parameter sets (--scenario is for SSP systems); use --set",
            system.display()
        )));
    }
    let parameter_set = match (&o.parameter_set, o.scenario) {
        (Some(text), _) => ParameterSetChoice::parse(text),
        (None, Some(s)) => ParameterSetChoice::Named(s.name.to_owned()),
        (None, None) => ParameterSetChoice::Bound,
    };
    // The paper's defaults for the paper's own system and for its scenarios.
    let papers = o.ssp.is_none() || o.scenario.is_some();
    let label = command::default_label(&system, &parameter_set);
    let request = RunRequest {
        system,
        parameter_set,
        fmus: o.fmu_overrides.clone(),
        leave_out: if o.interface_models {
            Vec::new()
        } else {
            paper::interface_model_inputs()
        },
        loops: o.loops,
        loading: o.loading.clone(),
        recording: o.recording,
        sets: o.sets.clone(),
        step: o.step,
        stop: o.stop.or(o.scenario.map(|s| s.stop_time)),
        output_interval: o
            .output_interval
            .or(papers.then_some(DEFAULT_OUTPUT_INTERVAL)),
        step_control: o.step_control.clone(),
        out: o
            .out
            .clone()
            .unwrap_or_else(|| o.results.join(format!("{label}.csv"))),
        progress: (!o.quiet).then_some(label),
        interrupt: o.interrupt.clone(),
    };
    let (summary, start, _) =
        match command::run(&request, &mut |w| eprintln!("cosim: warning: {w}")) {
            Ok(done) => done,
            Err(e) => return interrupted(&o.interrupt, e),
        };
    eprintln!("{}", command::summary(&request, &summary, start));
    Ok(ExitCode::SUCCESS)
}

pub fn paper(o: &Options) -> Result<ExitCode, MasterError> {
    fmus_ready(o)?;
    let started = std::time::Instant::now();
    let mut jobs: Vec<Job> = SCENARIOS
        .iter()
        .map(|s| Job {
            scenario: s,
            step: step_of(o),
            output_interval: paper_interval(o),
            csv: o.results.join(format!("{}.csv", s.name)),
            overrides: o.sets.clone(),
            progress: !o.quiet,
            interface_models: true,
        })
        .collect();
    if o.halving {
        jobs.extend(SCENARIOS.iter().filter(|s| halved(o, s)).map(|s| {
            Job {
                scenario: s,
                step: step_of(o) / 2.0,
                output_interval: paper_interval(o),
                csv: o
                    .results
                    .join("halved-step")
                    .join(format!("{}.csv", s.name)),
                overrides: o.sets.clone(),
                progress: !o.quiet,
                interface_models: true,
            }
        }));
    }
    // fixed-rigid with a Hunt–Crossley wall, with the models and held (the report's
    // figure of what the models buy on a wall whose law is not linear).
    for (csv, interface_models) in hunt_crossley_csvs(o) {
        let mut overrides = o.sets.clone();
        overrides.push(paper::hunt_crossley());
        jobs.push(Job {
            scenario: contact_report::hunt_crossley_scenario(),
            step: step_of(o),
            output_interval: paper_interval(o),
            csv,
            overrides,
            progress: !o.quiet,
            interface_models,
        });
    }
    // The variable scenarios at shorter `contact.restTime` (the resting contact's study).
    for (scenario, rest_time, csv, _) in rest_time_runs(o).into_iter().filter(|r| r.3) {
        let mut overrides = o.sets.clone();
        overrides.push(paper::rest_time_override(rest_time));
        jobs.push(Job {
            scenario,
            step: step_of(o),
            output_interval: paper_interval(o),
            csv,
            overrides,
            progress: !o.quiet,
            interface_models: true,
        });
    }
    let results = paper::run_jobs(&o.fmu_dir, &jobs, o.jobs);
    let mut failed = false;
    for (job, result) in jobs.iter().zip(&results) {
        match result {
            Ok(s) => eprintln!(
                "{:<40} h = {:<8} {:>8} steps {:>7.2} s wall -> {}",
                job.scenario.name,
                job.step,
                s.steps,
                s.wall.as_secs_f64(),
                job.csv.display()
            ),
            Err(e) => {
                failed = true;
                eprintln!("{e}");
            }
        }
    }
    let wall_seconds = started.elapsed().as_secs_f64();
    eprintln!("all runs: {wall_seconds:.2} s wall");
    if failed {
        return Ok(ExitCode::FAILURE);
    }
    report(o, wall_seconds)
}

/// Where `paper` writes the Hunt–Crossley runs: (CSV, with the interface models).
fn hunt_crossley_csvs(o: &Options) -> [(PathBuf, bool); 2] {
    let dir = o.results.join("hunt-crossley");
    [
        (dir.join("interface-models.csv"), true),
        (dir.join("held-inputs.csv"), false),
    ]
}

/// The resting contact's study (`paper::REST_TIME_DIVISORS`): each variable scenario's
/// runs as (scenario, `contact.restTime`, CSV, whether `paper` runs it for the study), the
/// scenario's own run first.
fn rest_time_runs(o: &Options) -> Vec<(&'static Scenario, f64, PathBuf, bool)> {
    let base = paper::rest_time(&o.sets);
    let dir = o.results.join("rest-time");
    let mut runs = Vec::new();
    for s in SCENARIOS.iter().filter(|s| s.family == Family::Variable) {
        runs.push((s, base, o.results.join(format!("{}.csv", s.name)), false));
        for divisor in paper::REST_TIME_DIVISORS {
            let rest_time = base / divisor;
            let csv = dir.join(format!("{}-{rest_time:e}.csv", s.name));
            runs.push((s, rest_time, csv, true));
        }
    }
    runs
}

/// Writes the report from the CSVs of a `paper` run.
pub fn report(o: &Options, wall_seconds: f64) -> Result<ExitCode, MasterError> {
    let results = SCENARIOS
        .iter()
        .map(|s| ScenarioResult {
            scenario: s,
            step: step_of(o),
            csv: o.results.join(format!("{}.csv", s.name)),
            halved_csv: halved(o, s).then(|| {
                o.results
                    .join("halved-step")
                    .join(format!("{}.csv", s.name))
            }),
        })
        .collect();
    let written = write_report(
        &o.results,
        &ReportInputs {
            output_interval: paper_interval(o),
            results,
            wall_seconds,
            hunt_crossley: {
                let [(models, _), (held, _)] = hunt_crossley_csvs(o);
                (models.exists() && held.exists()).then_some(HuntCrossleyRuns { models, held })
            },
            rest_time: rest_time_runs(o)
                .into_iter()
                .filter(|(_, _, csv, _)| csv.exists())
                .map(|(scenario, rest_time, csv, _)| RestTimeRun {
                    scenario,
                    rest_time,
                    csv,
                })
                .collect(),
            references: &crate::reference::References,
        },
    )
    .map_err(MasterError)?;
    eprintln!(
        "report: {} ({} files written)",
        o.results.join("report.md").display(),
        written.len()
    );
    Ok(ExitCode::SUCCESS)
}

pub fn reference(o: &Options, scenario: &Scenario) -> Result<ExitCode, MasterError> {
    let out = o.out.clone().unwrap_or_else(|| {
        o.results
            .join("reference")
            .join(format!("{}.csv", scenario.name))
    });
    let started = std::time::Instant::now();
    let table = crate::reference::run(scenario, &o.sets, o.stop, &crate::reference::SETTINGS)?;
    crate::reference::write(&table, &out)?;
    eprintln!(
        "{}: reference (tolerance {:e}) in {:.2} s -> {}",
        scenario.name,
        crate::reference::SETTINGS.tolerance,
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// A result file of any master against the reference, statistic by statistic: one
/// tab-separated line each (verdict, row, statistic, reference, result, allowed), then a
/// summary line.
pub fn converged(
    o: &Options,
    scenario: &Scenario,
    path: &std::path::Path,
) -> Result<ExitCode, MasterError> {
    use contact_report::convergence;
    let result = cosim_engine::csv::read(path).map_err(MasterError)?;
    let stop = *result
        .time
        .last()
        .ok_or_else(|| MasterError(format!("{}: no data rows", path.display())))?;
    let reference =
        crate::reference::run(scenario, &o.sets, Some(stop), &crate::reference::SETTINGS)?;
    // A master may have no row at the start time (libcosim, FMPy): compare its samples.
    let reference = crate::reference::at_times(reference, &result.time)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    let (first, reference_rows) = (result.time[0], result.time.len());
    let comparisons =
        convergence::compare(reference, result, scenario.tool_kind(), o.event_tolerance)
            .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    for c in &comparisons {
        let verdict = match (&c.left_out, c.agrees()) {
            (Some(_), _) => "left-out",
            (None, true) => "agrees",
            (None, false) => "differs",
        };
        crate::stdout::line(format_args!(
            "{verdict}\t{}\t{}\t{}\t{}\t{}",
            c.label,
            c.stat_name().to_lowercase(),
            c.base,
            c.other,
            c.allowed
        ))?;
    }
    let agree = comparisons.iter().filter(|c| c.agrees()).count();
    crate::stdout::line(format_args!(
        "{}: {agree} of {} statistics agree with the reference (docs/model.md §8) over the {} \
         samples from t = {first} to {stop} s",
        path.display(),
        comparisons.len(),
        reference_rows
    ))?;
    Ok(if agree == comparisons.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

pub fn check(o: &Options, reference_path: &std::path::Path) -> Result<ExitCode, MasterError> {
    let scenario = o.scenario.expect("check has a required --scenario");
    let reference = cosim_engine::csv::read(reference_path).map_err(MasterError)?;
    fmus_ready(o)?;
    let out = o.out.clone().unwrap_or_else(|| {
        o.results
            .join("check")
            .join(format!("{}.csv", scenario.name))
    });
    paper::run_job(
        &o.fmu_dir,
        &Job {
            scenario,
            step: step_of(o),
            output_interval: paper_interval(o),
            csv: out.clone(),
            overrides: o.sets.clone(),
            progress: !o.quiet,
            interface_models: o.interface_models,
        },
    )?;
    let result = cosim_engine::csv::read(&out).map_err(MasterError)?;
    let drifts = compare(&result, &reference, o.tolerance).map_err(MasterError)?;
    if drifts.is_empty() {
        crate::stdout::line(format_args!(
            "{}: {} signals at {} times within tolerance (rtol {}, atol {} of range) of {}",
            scenario.name,
            reference.headers.len(),
            reference.time.len(),
            o.tolerance.relative,
            o.tolerance.absolute,
            reference_path.display()
        ))?;
        return Ok(ExitCode::SUCCESS);
    }
    crate::stdout::line(format_args!(
        "{}: {} signals drift from {}:",
        scenario.name,
        drifts.len(),
        reference_path.display()
    ))?;
    for d in &drifts {
        crate::stdout::line(format_args!(
            "  {:<32} from t = {} ({} samples outside); worst at t = {}: {} vs reference {} (allowed ±{:.3e})",
            d.signal,
            d.first_time,
            d.samples_outside,
            d.worst_time,
            d.worst_value,
            d.worst_reference,
            d.worst_allowed
        ))?;
    }
    Ok(ExitCode::FAILURE)
}

/// One setting as `{"component", "name", "value"}` with the value in its own JSON type.
fn setting_json(s: &contact_system::Setting) -> serde_json::Value {
    use fmi_values::Value;
    let value = match s.value {
        Value::Real(x) => serde_json::json!(x),
        Value::Integer(i) => serde_json::json!(i),
        Value::Boolean(b) => serde_json::json!(b),
    };
    serde_json::json!({"component": s.component, "name": s.name, "value": value})
}

pub fn list(json: bool) -> Result<(), MasterError> {
    if json {
        let scenarios: Vec<serde_json::Value> = SCENARIOS
            .iter()
            .map(|s| {
                serde_json::json!({
                    "name": s.name,
                    "family": format!("{:?}", s.family),
                    "tool_kind": s.tool_kind(),
                    "stop_time": s.stop_time,
                    "settings": s.settings().iter().map(setting_json).collect::<Vec<_>>(),
                })
            })
            .collect();
        crate::stdout::line(format_args!("{}", serde_json::Value::Array(scenarios)))?;
        return Ok(());
    }
    for s in SCENARIOS {
        crate::stdout::line(format_args!(
            "{:<40} tool.kind {}  stop {} s",
            s.name,
            s.tool_kind(),
            s.stop_time
        ))?;
    }
    Ok(())
}

/// `cosim list --fmus [--json]`: the registry of FMUs (`contact_system::FMUS`), which the
/// packer, the test suites and scripts read too.
pub fn list_fmus(json: bool) -> Result<(), MasterError> {
    if json {
        let fmus: Vec<serde_json::Value> = contact_system::FMUS
            .iter()
            .map(|f| {
                serde_json::json!({
                    "model_identifier": f.model_identifier(),
                    "name": f.name(),
                    "package": f.package,
                    "role": f.role.as_str(),
                })
            })
            .collect();
        crate::stdout::line(format_args!("{}", serde_json::Value::Array(fmus)))?;
        return Ok(());
    }
    for f in contact_system::FMUS {
        crate::stdout::line(format_args!(
            "{:<12} {:<10} {:<24} {}",
            f.model_identifier(),
            f.role.as_str(),
            f.package,
            f.name()
        ))?;
    }
    Ok(())
}

/// The study's names for a sweep over the FMU directory of `o`.
fn catalogue(o: &Options) -> crate::catalogue::Scenarios {
    crate::catalogue::Scenarios {
        fmu_dir: o.fmu_dir.clone(),
        package_when_stale: !o.fmu_dir_given,
    }
}

/// `sweep`: the sweep file's runs (or `runs` of them) into its table; `count` only prints
/// how many runs it has (what a cluster driver shares out).
pub fn sweep(
    o: &Options,
    file: &std::path::Path,
    runs: Option<std::ops::Range<usize>>,
    count: bool,
    restart: bool,
    in_process: bool,
) -> Result<ExitCode, MasterError> {
    use cosim_engine::command;
    use cosim_engine::sweep::{Isolation, SweepOptions, WorkerProgram};
    let names = catalogue(o);
    if count {
        crate::stdout::line(format_args!("{}", command::count_runs(file, &names)?))?;
        return Ok(ExitCode::SUCCESS);
    }
    let stem = file
        .file_stem()
        .map_or("sweep".to_owned(), |s| s.to_string_lossy().into_owned());
    let out = o
        .out
        .clone()
        .unwrap_or_else(|| o.results.join(format!("{stem}.csv")));
    // Each job's runs in a worker process of this program (`cosim sweep-worker`), on the
    // FMUs this process resolved, so that an FMU binary that kills its process costs one
    // row; --in-process keeps them in threads.
    let isolation = if in_process {
        Isolation::Threads
    } else {
        Isolation::Processes(WorkerProgram {
            program: std::env::current_exe()
                .map_err(|e| MasterError(format!("cannot find the cosim program: {e}")))?,
            args: vec![
                "sweep-worker".into(),
                std::path::absolute(file)?.into(),
                "--fmu-dir".into(),
                std::path::absolute(&o.fmu_dir)?.into(),
            ],
        })
    };
    let line = match command::sweep(
        file,
        &names,
        &SweepOptions {
            out,
            jobs: o.jobs,
            runs,
            restart,
            quiet: o.quiet,
        },
        &isolation,
        &o.interrupt,
    ) {
        Ok(line) => line,
        Err(e) => return interrupted(&o.interrupt, e),
    };
    eprintln!("{line}");
    Ok(ExitCode::SUCCESS)
}

/// `sweep-worker`: a worker process of `sweep` (its runs from standard input, their rows
/// to standard output).
pub fn sweep_worker(o: &Options, file: &std::path::Path) -> Result<ExitCode, MasterError> {
    match cosim_engine::command::sweep_worker(file, &catalogue(o), &o.interrupt) {
        Ok(()) => Ok(o
            .interrupt
            .exit_status()
            .map_or(ExitCode::SUCCESS, ExitCode::from)),
        Err(e) => interrupted(&o.interrupt, e),
    }
}

/// `robustness`: the robustness study into `out` (its tables, figures and report.md), or
/// with `write_sweeps` its sweeps as sweep files there. Without `points`, the hypercube
/// has its default points (`--quick`: its few).
pub fn robustness(
    o: &Options,
    out: PathBuf,
    points: Option<usize>,
    quick: bool,
    factors: Option<&str>,
    restart: bool,
    write_sweeps: Option<PathBuf>,
) -> Result<ExitCode, MasterError> {
    use crate::robustness::{
        RobustnessOptions, factors as table, plan, run_robustness, write_sweeps as write,
    };
    fmus_ready(o)?;
    let factors = match factors {
        Some(list) => table::select(list)?,
        None => table::FACTORS.iter().collect(),
    };
    let points = points.unwrap_or(if quick {
        plan::QUICK_POINTS
    } else {
        plan::DEFAULT_POINTS
    });
    let options = RobustnessOptions {
        out,
        jobs: o.jobs,
        points,
        quick,
        factors,
        fmu_dir: o.fmu_dir.clone(),
        restart,
        quiet: o.quiet,
    };
    if let Some(dir) = write_sweeps {
        let files = write(&options, &dir)?;
        eprintln!("{} sweep files -> {}", files.len(), dir.display());
        return Ok(ExitCode::SUCCESS);
    }
    let summary = run_robustness(&options)?;
    eprintln!(
        "{} sweeps, {} runs in {:.1} s -> {}",
        summary.sweeps,
        summary.runs,
        summary.wall.as_secs_f64(),
        summary.report.display()
    );
    Ok(ExitCode::SUCCESS)
}
