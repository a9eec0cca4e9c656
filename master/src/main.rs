//! `cosim`: run the robot-contact co-simulation.
//!
//! ```text
//! cosim run   [--scenario NAME] [--fmu-dir DIR] [--step H] [--stop T] [--output-interval DT]
//!             [--set COMPONENT.VARIABLE=VALUE]... [--out FILE.csv]
//! cosim paper [--fmu-dir DIR] [--results DIR] [--step H] [--jobs N] [--no-halving]
//! cosim check --scenario NAME --reference FILE.csv [--rtol R] [--atol A] [--fmu-dir DIR]
//!             [--step H] [--set ...] [--out FILE.csv]
//! cosim list
//! ```

use cosim::MasterError;
use cosim::check::{Tolerance, compare};
use cosim::paper::{self, DEFAULT_OUTPUT_INTERVAL, DEFAULT_STEP, Job};
use cosim::report::{ReportInputs, ScenarioResult, write_report};
use cosim::run::{RunOptions, System};
use cosim::system::{Assignment, SystemSpec};
use fmu_packer::system::{Family, SCENARIOS, Scenario, scenario};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage:
  cosim run   [--scenario NAME] [--fmu-dir DIR] [--step H] [--stop T] [--output-interval DT]
              [--set COMPONENT.VARIABLE=VALUE]... [--out FILE.csv] [--held-inputs] [--quiet]
  cosim paper [--fmu-dir DIR] [--results DIR] [--step H] [--jobs N] [--no-halving] [--quiet]
  cosim check --scenario NAME --reference FILE.csv [--rtol R] [--atol A] [--fmu-dir DIR]
              [--step H] [--set ...] [--out FILE.csv] [--held-inputs]
  (--held-inputs leaves the interface models of MODEL.md §11 unconnected: every input is
   held over a step, as with a master that ignores them)
  cosim reference --scenario NAME [--set ...] [--stop T] [--out FILE.csv]
              (the converged answer: one ODE, every contact event located, 1 ms samples)
  cosim converged --scenario NAME --result FILE.csv [--set ...] [--event-tolerance S]
              (a result of any master against the reference by MODEL.md §8's rule;
               exit status 1 if a statistic differs)
  cosim report [--results DIR] [--step H] [--no-halving]  (the report from a paper run's CSVs)
  cosim list  (the scenarios)";

/// Command-line options shared by the commands.
struct Options {
    scenario: Option<&'static Scenario>,
    fmu_dir: PathBuf,
    results: PathBuf,
    /// Communication step override; by default each scenario's family step.
    step: Option<f64>,
    stop: Option<f64>,
    output_interval: f64,
    sets: Vec<Assignment>,
    out: Option<PathBuf>,
    reference: Option<PathBuf>,
    result: Option<PathBuf>,
    event_tolerance: f64,
    tolerance: Tolerance,
    jobs: usize,
    halving: bool,
    quiet: bool,
    interface_models: bool,
}

fn number(flag: &str, value: Option<String>) -> Result<f64, MasterError> {
    let text = value.ok_or_else(|| MasterError(format!("{flag} needs a value")))?;
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(MasterError(format!(
            "{flag} '{text}': expected a positive number"
        ))),
    }
}

fn parse(args: impl Iterator<Item = String>) -> Result<Options, MasterError> {
    let root = fmu_packer::workspace_root();
    let mut o = Options {
        scenario: None,
        fmu_dir: root.join("dist"),
        results: root.join("results"),
        step: None,
        stop: None,
        output_interval: DEFAULT_OUTPUT_INTERVAL,
        sets: Vec::new(),
        out: None,
        reference: None,
        result: None,
        event_tolerance: cosim::report::convergence::EVENT_BETWEEN_MASTERS,
        tolerance: Tolerance::default(),
        jobs: paper::default_threads(),
        halving: true,
        quiet: false,
        interface_models: true,
    };
    let mut args = args.peekable();
    while let Some(flag) = args.next() {
        match flag.as_str() {
            "--scenario" => {
                let name = args
                    .next()
                    .ok_or_else(|| MasterError("--scenario needs a name".into()))?;
                o.scenario = Some(scenario(&name).ok_or_else(|| {
                    let names: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
                    MasterError(format!(
                        "unknown scenario '{name}' (scenarios: {})",
                        names.join(", ")
                    ))
                })?);
            }
            "--fmu-dir" => {
                o.fmu_dir = PathBuf::from(
                    args.next()
                        .ok_or_else(|| MasterError("--fmu-dir needs a directory".into()))?,
                )
            }
            "--results" => {
                o.results = PathBuf::from(
                    args.next()
                        .ok_or_else(|| MasterError("--results needs a directory".into()))?,
                )
            }
            "--out" => {
                o.out = Some(PathBuf::from(
                    args.next()
                        .ok_or_else(|| MasterError("--out needs a file".into()))?,
                ))
            }
            "--reference" => {
                o.reference =
                    Some(PathBuf::from(args.next().ok_or_else(|| {
                        MasterError("--reference needs a file".into())
                    })?))
            }
            "--result" => {
                o.result =
                    Some(PathBuf::from(args.next().ok_or_else(|| {
                        MasterError("--result needs a file".into())
                    })?))
            }
            "--event-tolerance" => o.event_tolerance = number("--event-tolerance", args.next())?,
            "--step" => o.step = Some(number("--step", args.next())?),
            "--stop" => o.stop = Some(number("--stop", args.next())?),
            "--output-interval" => o.output_interval = number("--output-interval", args.next())?,
            "--rtol" => o.tolerance.relative = number("--rtol", args.next())?,
            "--atol" => o.tolerance.absolute = number("--atol", args.next())?,
            "--jobs" => o.jobs = number("--jobs", args.next())? as usize,
            "--set" => {
                o.sets.push(Assignment::parse(&args.next().ok_or_else(|| {
                    MasterError("--set needs COMPONENT.VARIABLE=VALUE".into())
                })?)?)
            }
            "--no-halving" => o.halving = false,
            "--quiet" => o.quiet = true,
            "--held-inputs" => o.interface_models = false,
            other => return Err(MasterError(format!("unknown option '{other}'\n{USAGE}"))),
        }
    }
    Ok(o)
}

/// Whether `paper` also runs `scenario` at half its step. The published-gains runs never
/// reach the wall (MODEL.md §9 item 7): they are smooth free-space runs at the variable
/// family's step, whose halving the variable runs already show, so they are not repeated.
fn halved(o: &Options, scenario: &Scenario) -> bool {
    o.halving && scenario.family != Family::VariablePublishedGains
}

/// The communication step of every run: `--step` if given, else the default.
fn step_of(o: &Options) -> f64 {
    o.step.unwrap_or(DEFAULT_STEP)
}

fn run(o: &Options) -> Result<ExitCode, MasterError> {
    paper::ensure_fmus(&o.fmu_dir)?;
    let spec = if o.interface_models {
        SystemSpec::paper(&o.fmu_dir)
    } else {
        SystemSpec::paper_held(&o.fmu_dir)
    };
    let mut system = System::load(&spec)?;
    let mut assignments = o.scenario.map(Assignment::of_scenario).unwrap_or_default();
    assignments.extend(o.sets.iter().cloned());
    let stop = o.stop.or(o.scenario.map(|s| s.stop_time)).unwrap_or(2.0);
    let label = o.scenario.map_or("run", |s| s.name).to_owned();
    let out = o
        .out
        .clone()
        .unwrap_or_else(|| o.results.join(format!("{label}.csv")));
    let summary = system.run(
        &assignments,
        &RunOptions {
            start_time: 0.0,
            stop_time: stop,
            step: step_of(o),
            output_interval: o.output_interval,
            csv: Some(out.clone()),
            progress: (!o.quiet).then_some(label),
        },
    )?;
    eprintln!(
        "{} steps, {} rows in {:.2} s (real-time factor {:.1}) -> {}",
        summary.steps,
        summary.rows,
        summary.wall.as_secs_f64(),
        stop / summary.wall.as_secs_f64(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn paper_command(o: &Options) -> Result<ExitCode, MasterError> {
    paper::ensure_fmus(&o.fmu_dir)?;
    let started = std::time::Instant::now();
    let mut jobs: Vec<Job> = SCENARIOS
        .iter()
        .map(|s| Job {
            scenario: s,
            step: step_of(o),
            output_interval: o.output_interval,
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
                output_interval: o.output_interval,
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
        overrides.push(cosim::report::hunt_crossley());
        jobs.push(Job {
            scenario: cosim::report::hunt_crossley_scenario(),
            step: step_of(o),
            output_interval: o.output_interval,
            csv,
            overrides,
            progress: !o.quiet,
            interface_models,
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

/// Writes the report from the CSVs of a `paper` run.
fn report(o: &Options, wall_seconds: f64) -> Result<ExitCode, MasterError> {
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
            output_interval: o.output_interval,
            results,
            wall_seconds,
            hunt_crossley: {
                let [(models, _), (held, _)] = hunt_crossley_csvs(o);
                (models.exists() && held.exists())
                    .then_some(cosim::report::HuntCrossleyRuns { models, held })
            },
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

fn reference(o: &Options) -> Result<ExitCode, MasterError> {
    let scenario = o
        .scenario
        .ok_or_else(|| MasterError("reference needs --scenario NAME".into()))?;
    let out = o.out.clone().unwrap_or_else(|| {
        o.results
            .join("reference")
            .join(format!("{}.csv", scenario.name))
    });
    let started = std::time::Instant::now();
    let table = cosim::reference::run(scenario, &o.sets, o.stop, &cosim::reference::SETTINGS)?;
    cosim::reference::write(&table, &out)?;
    eprintln!(
        "{}: reference (tolerance {:e}) in {:.2} s -> {}",
        scenario.name,
        cosim::reference::SETTINGS.tolerance,
        started.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// A result file of any master against the reference, statistic by statistic: one
/// tab-separated line each (verdict, row, statistic, reference, result, allowed), then a
/// summary line.
fn converged(o: &Options) -> Result<ExitCode, MasterError> {
    use cosim::report::convergence;
    let scenario = o
        .scenario
        .ok_or_else(|| MasterError("converged needs --scenario NAME".into()))?;
    let path = o
        .result
        .clone()
        .ok_or_else(|| MasterError("converged needs --result FILE.csv".into()))?;
    let result = cosim::csv::read(&path).map_err(MasterError)?;
    let stop = *result
        .time
        .last()
        .ok_or_else(|| MasterError(format!("{}: no data rows", path.display())))?;
    let reference =
        cosim::reference::run(scenario, &o.sets, Some(stop), &cosim::reference::SETTINGS)?;
    // A master may have no row at the start time (libcosim, FMPy): compare its samples.
    let reference = cosim::reference::at_times(reference, &result.time)
        .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    let (first, reference_rows) = (result.time[0], result.time.len());
    let comparisons =
        convergence::compare(reference, result, scenario.tool_kind, o.event_tolerance)
            .map_err(|e| MasterError(format!("{}: {e}", path.display())))?;
    for c in &comparisons {
        let verdict = match (&c.left_out, c.agrees()) {
            (Some(_), _) => "left-out",
            (None, true) => "agrees",
            (None, false) => "differs",
        };
        println!(
            "{verdict}\t{}\t{}\t{}\t{}\t{}",
            c.label,
            c.stat_name().to_lowercase(),
            c.base,
            c.other,
            c.allowed
        );
    }
    let agree = comparisons.iter().filter(|c| c.agrees()).count();
    println!(
        "{}: {agree} of {} statistics agree with the reference (MODEL.md §8) over the {} \
         samples from t = {first} to {stop} s",
        path.display(),
        comparisons.len(),
        reference_rows
    );
    Ok(if agree == comparisons.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn check(o: &Options) -> Result<ExitCode, MasterError> {
    let scenario = o
        .scenario
        .ok_or_else(|| MasterError("check needs --scenario NAME".into()))?;
    let reference_path = o
        .reference
        .clone()
        .ok_or_else(|| MasterError("check needs --reference FILE.csv".into()))?;
    let reference = cosim::csv::read(&reference_path).map_err(MasterError)?;
    paper::ensure_fmus(&o.fmu_dir)?;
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
            output_interval: o.output_interval,
            csv: out.clone(),
            overrides: o.sets.clone(),
            progress: !o.quiet,
            interface_models: o.interface_models,
        },
    )?;
    let result = cosim::csv::read(&out).map_err(MasterError)?;
    let drifts = compare(&result, &reference, o.tolerance).map_err(MasterError)?;
    if drifts.is_empty() {
        println!(
            "{}: {} signals at {} times within tolerance (rtol {}, atol {} of range) of {}",
            scenario.name,
            reference.headers.len(),
            reference.time.len(),
            o.tolerance.relative,
            o.tolerance.absolute,
            reference_path.display()
        );
        return Ok(ExitCode::SUCCESS);
    }
    println!(
        "{}: {} signals drift from {}:",
        scenario.name,
        drifts.len(),
        reference_path.display()
    );
    for d in &drifts {
        println!(
            "  {:<32} from t = {} ({} samples outside); worst at t = {}: {} vs reference {} (allowed ±{:.3e})",
            d.signal,
            d.first_time,
            d.samples_outside,
            d.worst_time,
            d.worst_value,
            d.worst_reference,
            d.worst_allowed
        );
    }
    Ok(ExitCode::FAILURE)
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(command) = args.next() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let result = match command.as_str() {
        "list" => {
            for s in SCENARIOS {
                println!(
                    "{:<40} tool.kind {}  stop {} s",
                    s.name, s.tool_kind, s.stop_time
                );
            }
            return ExitCode::SUCCESS;
        }
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        "run" | "paper" | "check" | "report" | "reference" | "converged" => {
            parse(args).and_then(|o| match command.as_str() {
                "run" => run(&o),
                "converged" => converged(&o),
                "paper" => paper_command(&o),
                "reference" => reference(&o),
                "report" => report(&o, f64::NAN),
                _ => check(&o),
            })
        }
        other => Err(MasterError(format!("unknown command '{other}'\n{USAGE}"))),
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("cosim: {e}");
            ExitCode::from(2)
        }
    }
}
