//! `cosim`: run the robot-contact co-simulation (`cosim --help`, `cosim COMMAND --help`).

use clap::{Args, Parser, Subcommand};
use cosim::MasterError;
use cosim::check::{Tolerance, compare};
use cosim::loops::{LoopSettings, Loops};
use cosim::paper::{self, DEFAULT_OUTPUT_INTERVAL, DEFAULT_STEP, Job};
use cosim::report::{ReportInputs, ScenarioResult, write_report};
use cosim::run::{Recording, RunOptions};
use cosim::step_control::{Event, StepControl};
use cosim::system::Assignment;
use fmu_packer::system::{Family, SCENARIOS, Scenario, scenario};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "cosim",
    version,
    about = "Co-simulation master of the robot-contact system: runs the paper's scenarios on \
             the packaged FMUs, writes CSVs, the report and figures, and judges results \
             against the converged answer"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run any SSP 1.0 system of Co-Simulation FMUs (default: the paper's, with
    /// --scenario) and write every output to a CSV
    Run {
        /// The system to run: an SSP, or one FMU on its own (default: robot-contact.ssp in
        /// the FMU directory)
        #[arg(value_name = "SYSTEM.ssp|MODEL.fmu")]
        ssp: Option<PathBuf>,
        /// The system-level parameter set: a .ssv of the archive by name, or a .ssv file
        /// (default: the one the SSD binds)
        #[arg(long, value_name = "NAME|FILE.ssv", conflicts_with = "scenario")]
        parameter_set: Option<String>,
        /// A component's FMU from a file instead of the archive (repeatable)
        #[arg(long = "fmu", value_name = "COMPONENT=FILE.fmu", value_parser = fmu_override)]
        fmus: Vec<(String, PathBuf)>,
        /// What the CSV holds: every output, or the locals too (a container FMU's
        /// connected signals are locals)
        #[arg(long, value_enum, default_value = "outputs")]
        record: Record,
        #[command(flatten)]
        scenario: ScenarioArg,
        #[command(flatten)]
        system: SystemArgs,
        #[command(flatten)]
        timing: Timing,
        /// Stop time in s (default: the scenario's, else 2)
        #[arg(long, value_name = "T", value_parser = positive, allow_hyphen_values = true)]
        stop: Option<f64>,
        #[command(flatten)]
        sets: Sets,
        #[command(flatten)]
        output: Output,
        #[command(flatten)]
        step_control: StepControlArgs,
        #[command(flatten)]
        loops: LoopArgs,
        #[command(flatten)]
        quiet: Quiet,
    },
    /// Every paper run at 1 ms (and at half of it), then the report in the results directory
    Paper {
        #[command(flatten)]
        fmus: FmuDir,
        #[command(flatten)]
        timing: Timing,
        #[command(flatten)]
        results: Results,
        /// Runs in parallel (default: the cores)
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Leave out the halved-step study
        #[arg(long)]
        no_halving: bool,
        #[command(flatten)]
        sets: Sets,
        #[command(flatten)]
        quiet: Quiet,
    },
    /// Run a scenario and compare it with a reference CSV, signal by signal (exit 1 on a drift)
    Check {
        #[command(flatten)]
        scenario: RequiredScenario,
        /// The reference CSV
        #[arg(long, value_name = "FILE.csv")]
        reference: PathBuf,
        /// Relative tolerance
        #[arg(long, value_name = "R", value_parser = positive, allow_hyphen_values = true)]
        rtol: Option<f64>,
        /// Absolute tolerance, as a share of the signal's range
        #[arg(long, value_name = "A", value_parser = positive, allow_hyphen_values = true)]
        atol: Option<f64>,
        #[command(flatten)]
        system: SystemArgs,
        #[command(flatten)]
        timing: Timing,
        #[command(flatten)]
        sets: Sets,
        #[command(flatten)]
        output: Output,
        #[command(flatten)]
        quiet: Quiet,
    },
    /// The converged answer: the loop as one ODE, every contact event located, 1 ms samples
    Reference {
        #[command(flatten)]
        scenario: RequiredScenario,
        /// Stop time in s (default: the scenario's)
        #[arg(long, value_name = "T", value_parser = positive, allow_hyphen_values = true)]
        stop: Option<f64>,
        #[command(flatten)]
        sets: Sets,
        #[command(flatten)]
        output: Output,
    },
    /// A result of any master against the reference by MODEL.md §8's rule (exit 1 if a
    /// statistic differs)
    Converged {
        #[command(flatten)]
        scenario: RequiredScenario,
        /// The result CSV (columns named COMPONENT.VARIABLE)
        #[arg(long, value_name = "FILE.csv")]
        result: PathBuf,
        /// How far apart two onsets may be, in s (default: MODEL.md §8's between masters)
        #[arg(long, value_name = "S", value_parser = positive, allow_hyphen_values = true)]
        event_tolerance: Option<f64>,
        #[command(flatten)]
        sets: Sets,
    },
    /// The report from the CSVs of a `paper` run
    Report {
        #[command(flatten)]
        timing: Timing,
        #[command(flatten)]
        results: Results,
        /// The paper run had no halved-step study
        #[arg(long)]
        no_halving: bool,
    },
    /// The scenarios
    List {
        /// As JSON, for scripts
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Record {
    /// The outputs of every FMU
    Outputs,
    /// The outputs and the locals
    All,
}

#[derive(Args)]
struct ScenarioArg {
    /// A scenario of the paper's system (`cosim list`): its parameter set and stop time
    #[arg(long, value_name = "NAME", value_parser = named_scenario)]
    scenario: Option<&'static Scenario>,
}

#[derive(Args)]
struct RequiredScenario {
    /// A scenario (`cosim list`)
    #[arg(long, value_name = "NAME", value_parser = named_scenario)]
    scenario: &'static Scenario,
}

#[derive(Args)]
struct FmuDir {
    /// The directory with robot-contact.ssp (and the three FMUs), used as it is (default:
    /// the workspace's dist/, packaged again when older than the sources)
    #[arg(long, value_name = "DIR")]
    fmu_dir: Option<PathBuf>,
}

#[derive(Args)]
struct SystemArgs {
    #[command(flatten)]
    fmus: FmuDir,
    /// Leave the interface models of MODEL.md §11 unconnected: every input is held over a
    /// step, as with a master that ignores them
    #[arg(long)]
    held_inputs: bool,
}

#[derive(Args)]
struct Timing {
    /// Communication step in s (default: 1e-3)
    #[arg(long, value_name = "H", value_parser = positive, allow_hyphen_values = true)]
    step: Option<f64>,
    /// Interval of the CSV rows in s (default: 1e-3)
    #[arg(long, value_name = "DT", value_parser = positive, allow_hyphen_values = true)]
    output_interval: Option<f64>,
}

#[derive(Args)]
struct StepControlArgs {
    /// Control the communication step by its local error: each step is taken once and as
    /// two half steps from the same state (every FMU set back with fmi2SetFMUstate), and
    /// it is accepted when every connected signal agrees within TOL + TOL·|value|, else
    /// retried shorter; --step is then the first step. Every FMU must declare
    /// canGetAndSetFMUstate and canHandleVariableCommunicationStepSize
    #[arg(long, value_name = "TOL", value_parser = positive, allow_hyphen_values = true)]
    step_control: Option<f64>,
    /// The shortest controlled step in s (default: 1e-10)
    #[arg(long, value_name = "H", value_parser = positive, allow_hyphen_values = true, requires = "step_control")]
    min_step: Option<f64>,
    /// The longest controlled step in s (default: none but the output interval)
    #[arg(long, value_name = "H", value_parser = positive, allow_hyphen_values = true, requires = "step_control")]
    max_step: Option<f64>,
    /// Shorten the step that crosses a zero of this output so that it ends just after the
    /// zero (e.g. environment.penetration: the contact onsets and lift-offs)
    #[arg(long, value_name = "COMPONENT.OUTPUT", value_parser = event, requires = "step_control")]
    event: Option<Event>,
    /// How long after the zero the step ends at most, in s (default: 1e-7)
    #[arg(long, value_name = "S", value_parser = positive, allow_hyphen_values = true, requires = "event")]
    event_tolerance: Option<f64>,
}

impl StepControlArgs {
    fn control(self) -> Option<StepControl> {
        let mut control = StepControl::new(self.step_control?);
        if let Some(h) = self.min_step {
            control.min_step = h;
        }
        if let Some(h) = self.max_step {
            control.max_step = h;
        }
        control.event = self.event.map(|mut e| {
            if let Some(s) = self.event_tolerance {
                e.tolerance = s;
            }
            e
        });
        Some(control)
    }
}

/// What `--loops` does with an algebraic loop.
#[derive(Clone, Copy, clap::ValueEnum)]
enum LoopPolicy {
    /// Refuse the system, naming the loop's variables
    Refuse,
    /// Iterate the loop's connections to a consistent solution at every communication
    /// point (Newton with the feedthrough Jacobian, fixed-point iteration as fallback)
    Solve,
}

#[derive(Args)]
struct LoopArgs {
    /// What to do with an algebraic loop (outputs that depend directly on each other's
    /// inputs around a cycle of connections) (default: refuse)
    #[arg(long, value_name = "POLICY", value_enum)]
    loops: Option<LoopPolicy>,
    /// A loop is settled when every connection's |output − input| ≤ TOL · (1 + |input|)
    /// (default: 1e-10)
    #[arg(long, value_name = "TOL", value_parser = positive, allow_hyphen_values = true, requires = "loops")]
    loop_tolerance: Option<f64>,
    /// Iterations per loop and communication point before the run stops (default: 50)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..), requires = "loops")]
    loop_iterations: Option<u32>,
}

impl LoopArgs {
    fn loops(self) -> Result<Loops, MasterError> {
        match self.loops.unwrap_or(LoopPolicy::Refuse) {
            LoopPolicy::Refuse
                if self.loop_tolerance.is_some() || self.loop_iterations.is_some() =>
            {
                Err(MasterError(
                    "--loop-tolerance and --loop-iterations need --loops solve".to_owned(),
                ))
            }
            LoopPolicy::Refuse => Ok(Loops::Refuse),
            LoopPolicy::Solve => {
                let mut settings = LoopSettings::default();
                if let Some(t) = self.loop_tolerance {
                    settings.tolerance = t;
                }
                if let Some(n) = self.loop_iterations {
                    settings.max_iterations = n as usize;
                }
                Ok(Loops::Solve(settings))
            }
        }
    }
}

#[derive(Args)]
struct Sets {
    /// A parameter of one FMU, after the scenario's (repeatable)
    #[arg(long = "set", value_name = "COMPONENT.VARIABLE=VALUE", value_parser = assignment)]
    sets: Vec<Assignment>,
}

#[derive(Args)]
struct Results {
    /// Where the CSVs and the report go (default: results/)
    #[arg(long, value_name = "DIR")]
    results: Option<PathBuf>,
}

#[derive(Args)]
struct Output {
    /// The CSV to write (default: a file named after the scenario under --results)
    #[arg(long = "output", visible_alias = "out", value_name = "FILE.csv")]
    out: Option<PathBuf>,
    #[command(flatten)]
    results: Results,
}

#[derive(Args)]
struct Quiet {
    /// No progress bar (one is drawn only when stderr is a terminal)
    #[arg(long)]
    quiet: bool,
}

fn positive(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err("expected a positive number".into()),
    }
}

fn named_scenario(name: &str) -> Result<&'static Scenario, String> {
    scenario(name).ok_or_else(|| {
        let names: Vec<&str> = SCENARIOS.iter().map(|s| s.name).collect();
        format!("unknown scenario (scenarios: {})", names.join(", "))
    })
}

fn assignment(text: &str) -> Result<Assignment, String> {
    Assignment::parse(text).map_err(|e| e.0)
}

fn fmu_override(text: &str) -> Result<(String, PathBuf), String> {
    cosim::ssp::load::parse_fmu_override(text).map_err(|e| e.0)
}

fn event(text: &str) -> Result<Event, String> {
    Event::parse(text).map_err(|e| e.0)
}

/// What the commands read, with every default filled in.
struct Options {
    scenario: Option<&'static Scenario>,
    /// `run`'s system, when not the paper's.
    ssp: Option<PathBuf>,
    parameter_set: Option<String>,
    fmu_overrides: Vec<(String, PathBuf)>,
    recording: Recording,
    fmu_dir: PathBuf,
    /// Whether `fmu_dir` is the user's (`--fmu-dir`), which the master never rebuilds into.
    fmu_dir_given: bool,
    results: PathBuf,
    /// Communication step override; by default [`DEFAULT_STEP`].
    step: Option<f64>,
    stop: Option<f64>,
    output_interval: f64,
    sets: Vec<Assignment>,
    out: Option<PathBuf>,
    event_tolerance: f64,
    tolerance: Tolerance,
    jobs: usize,
    halving: bool,
    quiet: bool,
    interface_models: bool,
    /// `run --step-control`: the step under error control.
    step_control: Option<StepControl>,
    /// `run --loops`: algebraic loops refused or solved.
    loops: Loops,
}

impl Options {
    fn defaults() -> Options {
        let root = fmu_packer::workspace_root();
        Options {
            scenario: None,
            ssp: None,
            parameter_set: None,
            fmu_overrides: Vec::new(),
            recording: Recording::Outputs,
            fmu_dir: root.join("dist"),
            fmu_dir_given: false,
            results: root.join("results"),
            step: None,
            stop: None,
            output_interval: DEFAULT_OUTPUT_INTERVAL,
            sets: Vec::new(),
            out: None,
            event_tolerance: cosim::report::convergence::EVENT_BETWEEN_MASTERS,
            tolerance: Tolerance::default(),
            jobs: paper::default_threads(),
            halving: true,
            quiet: false,
            interface_models: true,
            step_control: None,
            loops: Loops::Refuse,
        }
    }

    fn fmus(mut self, f: FmuDir) -> Self {
        if let Some(dir) = f.fmu_dir {
            self.fmu_dir = dir;
            self.fmu_dir_given = true;
        }
        self
    }

    fn system(mut self, s: SystemArgs) -> Self {
        self.interface_models = !s.held_inputs;
        self.fmus(s.fmus)
    }

    fn timing(mut self, t: Timing) -> Self {
        self.step = t.step;
        if let Some(dt) = t.output_interval {
            self.output_interval = dt;
        }
        self
    }

    fn results(mut self, r: Results) -> Self {
        if let Some(dir) = r.results {
            self.results = dir;
        }
        self
    }

    fn output(mut self, o: Output) -> Self {
        self.out = o.out;
        self.results(o.results)
    }
}

/// The workspace's own `dist/` is packaged again when its FMUs are older than their
/// sources; a directory given with `--fmu-dir` is used as it is.
fn fmus_ready(o: &Options) -> Result<(), MasterError> {
    if o.fmu_dir_given {
        Ok(())
    } else {
        paper::ensure_fmus(&o.fmu_dir)
    }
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
    use cosim::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load};
    let ssp = match &o.ssp {
        Some(path) => path.clone(),
        None => {
            fmus_ready(o)?;
            o.fmu_dir.join(fmu_packer::ssp::SSP_FILE)
        }
    };
    let parameter_set = match (&o.parameter_set, o.scenario) {
        (Some(text), _) => ParameterSetChoice::parse(text),
        (None, Some(s)) => ParameterSetChoice::Named(s.name.to_owned()),
        (None, None) => ParameterSetChoice::Bound,
    };
    let one_fmu = ssp
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    let (mut system, mut assignments, experiment) = if one_fmu {
        if o.parameter_set.is_some() || !o.fmu_overrides.is_empty() || o.scenario.is_some() {
            return Err(MasterError(format!(
                "{}: a single FMU has no parameter sets or components to replace \
                 (--parameter-set, --fmu and --scenario are for SSP systems); use --set",
                ssp.display()
            )));
        }
        let f = cosim::ssp::load::load_fmu(&ssp, o.loops)?;
        (
            f.system,
            Vec::new(),
            (f.start_time, f.stop_time, f.step_size),
        )
    } else {
        let LoadedSsp {
            system,
            assignments,
            ssp: read,
        } = load(
            &ssp,
            &SspOptions {
                parameter_set: parameter_set.clone(),
                fmus: o.fmu_overrides.clone(),
                leave_out: if o.interface_models {
                    Vec::new()
                } else {
                    paper::interface_model_inputs()
                },
                loops: o.loops,
            },
        )?;
        (
            system,
            assignments,
            (read.start_time, read.stop_time, read.step_size),
        )
    };
    assignments.extend(o.sets.iter().cloned());
    system.set_recording(o.recording);
    let start = experiment.0.unwrap_or(0.0);
    let stop = o
        .stop
        .or(o.scenario.map(|s| s.stop_time))
        .or(experiment.1)
        .unwrap_or(2.0);
    let label = match (o.scenario, &parameter_set) {
        (Some(s), _) => s.name.to_owned(),
        (None, ParameterSetChoice::Named(name)) => name.clone(),
        (None, ParameterSetChoice::File(file)) => file
            .file_stem()
            .map_or("run".to_owned(), |s| s.to_string_lossy().into_owned()),
        (None, ParameterSetChoice::Bound) => ssp
            .file_stem()
            .map_or("run".to_owned(), |s| s.to_string_lossy().into_owned()),
    };
    let out = o
        .out
        .clone()
        .unwrap_or_else(|| o.results.join(format!("{label}.csv")));
    let summary = system.run(
        &assignments,
        &RunOptions {
            start_time: start,
            stop_time: stop,
            step: o.step.or(experiment.2).unwrap_or(DEFAULT_STEP),
            output_interval: o.output_interval,
            csv: Some(out.clone()),
            progress: (!o.quiet).then(|| cosim::progress::bar(&label, None)),
            step_control: o.step_control.clone(),
        },
    )?;
    let control = o.step_control.as_ref().map_or(String::new(), |c| {
        format!(
            " ({} rejected, {} discarded; {} rollbacks, {} fmi2DoStep calls{})",
            summary.rejected,
            summary.discarded,
            summary.rollbacks,
            summary.do_steps,
            c.event.as_ref().map_or(String::new(), |e| format!(
                "; {} zero crossings of {}.{}{}",
                summary.events.len(),
                e.component,
                e.output,
                summary
                    .events
                    .first()
                    .map_or(String::new(), |t| format!(", the first at t = {t} s"))
            ))
        )
    });
    eprintln!(
        "{} steps{control}, {} rows in {:.2} s (real-time factor {:.1}) -> {}",
        summary.steps,
        summary.rows,
        summary.wall.as_secs_f64(),
        (stop - start) / summary.wall.as_secs_f64(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn paper_command(o: &Options) -> Result<ExitCode, MasterError> {
    fmus_ready(o)?;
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

fn reference(o: &Options, scenario: &Scenario) -> Result<ExitCode, MasterError> {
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
fn converged(
    o: &Options,
    scenario: &Scenario,
    path: &std::path::Path,
) -> Result<ExitCode, MasterError> {
    use cosim::report::convergence;
    let result = cosim::csv::read(path).map_err(MasterError)?;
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

fn check(o: &Options, reference_path: &std::path::Path) -> Result<ExitCode, MasterError> {
    let scenario = o.scenario.expect("check has a required --scenario");
    let reference = cosim::csv::read(reference_path).map_err(MasterError)?;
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

/// One setting as `{"component", "name", "value"}` with the value in its own JSON type.
fn setting_json(s: &fmu_packer::system::Setting) -> serde_json::Value {
    use fmu_packer::system::Value;
    let value = match s.value {
        Value::Real(x) => serde_json::json!(x),
        Value::Integer(i) => serde_json::json!(i),
        Value::Boolean(b) => serde_json::json!(b),
    };
    serde_json::json!({"component": s.component, "name": s.name, "value": value})
}

fn list(json: bool) {
    if json {
        let scenarios: Vec<serde_json::Value> = SCENARIOS
            .iter()
            .map(|s| {
                serde_json::json!({
                    "name": s.name,
                    "family": format!("{:?}", s.family),
                    "tool_kind": s.tool_kind,
                    "stop_time": s.stop_time,
                    "settings": s.settings.iter().map(setting_json).collect::<Vec<_>>(),
                })
            })
            .collect();
        println!("{}", serde_json::Value::Array(scenarios));
        return;
    }
    for s in SCENARIOS {
        println!(
            "{:<40} tool.kind {}  stop {} s",
            s.name, s.tool_kind, s.stop_time
        );
    }
}

fn main() -> ExitCode {
    let o = Options::defaults();
    let result = match Cli::parse().command {
        Command::List { json } => {
            list(json);
            return ExitCode::SUCCESS;
        }
        Command::Run {
            ssp,
            parameter_set,
            fmus,
            record,
            scenario,
            system,
            timing,
            stop,
            sets,
            output,
            step_control,
            loops,
            quiet,
        } => loops.loops().and_then(|loops| {
            run(&Options {
                scenario: scenario.scenario,
                ssp,
                parameter_set,
                fmu_overrides: fmus,
                recording: match record {
                    Record::Outputs => Recording::Outputs,
                    Record::All => Recording::OutputsAndLocals,
                },
                stop,
                sets: sets.sets,
                quiet: quiet.quiet,
                step_control: step_control.control(),
                loops,
                ..o.system(system).timing(timing).output(output)
            })
        }),
        Command::Paper {
            fmus,
            timing,
            results,
            jobs,
            no_halving,
            sets,
            quiet,
        } => {
            let o = o.fmus(fmus).timing(timing).results(results);
            paper_command(&Options {
                jobs: jobs.map_or(o.jobs, usize::from),
                halving: !no_halving,
                sets: sets.sets,
                quiet: quiet.quiet,
                ..o
            })
        }
        Command::Check {
            scenario,
            reference,
            rtol,
            atol,
            system,
            timing,
            sets,
            output,
            quiet,
        } => {
            let o = o.system(system).timing(timing).output(output);
            let tolerance = Tolerance {
                relative: rtol.unwrap_or(o.tolerance.relative),
                absolute: atol.unwrap_or(o.tolerance.absolute),
            };
            check(
                &Options {
                    scenario: Some(scenario.scenario),
                    sets: sets.sets,
                    quiet: quiet.quiet,
                    tolerance,
                    ..o
                },
                &reference,
            )
        }
        Command::Reference {
            scenario,
            stop,
            sets,
            output,
        } => reference(
            &Options {
                stop,
                sets: sets.sets,
                ..o.output(output)
            },
            scenario.scenario,
        ),
        Command::Converged {
            scenario,
            result,
            event_tolerance,
            sets,
        } => converged(
            &Options {
                sets: sets.sets,
                event_tolerance: event_tolerance.unwrap_or(o.event_tolerance),
                ..o
            },
            scenario.scenario,
            &result,
        ),
        Command::Report {
            timing,
            results,
            no_halving,
        } => {
            let o = o.timing(timing).results(results);
            report(
                &Options {
                    halving: !no_halving,
                    ..o
                },
                f64::NAN,
            )
        }
    };
    match result {
        Ok(code) => code,
        Err(e) => {
            eprintln!("cosim: {e}");
            ExitCode::from(2)
        }
    }
}
