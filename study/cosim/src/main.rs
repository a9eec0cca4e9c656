//! `cosim`: run the robot-contact co-simulation (`cosim --help`, `cosim COMMAND --help`).

use clap::{Args, Parser, Subcommand};
use contact_system::{SCENARIOS, Scenario, scenario};
use cosim::commands::{self, Options};
use cosim_engine::MasterError;
use cosim_engine::algorithm::step_control::{Event, StepControl};
use cosim_engine::check::Tolerance;
use cosim_engine::fmu::{Loading, LogCategories};
use cosim_engine::interrupt::Interrupt;
use cosim_engine::loops::{LoopSettings, Loops};
use cosim_engine::system::{Assignment, Recording};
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
        /// Stop time in s (default: the scenario's, else the system's DefaultExperiment)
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
        // Boxed: the run's options are the largest variant by far (clippy's
        // large_enum_variant), and this one is read once.
        #[command(flatten)]
        loading: Box<LoadingArgs>,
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
    /// A result of any master against the reference by docs/model.md §8's rule (exit 1 if a
    /// statistic differs)
    Converged {
        #[command(flatten)]
        scenario: RequiredScenario,
        /// The result CSV (columns named COMPONENT.VARIABLE)
        #[arg(long, value_name = "FILE.csv")]
        result: PathBuf,
        /// How far apart two onsets may be, in s (default: docs/model.md §8's between masters)
        #[arg(long, value_name = "S", value_parser = positive, allow_hyphen_values = true)]
        event_tolerance: Option<f64>,
        #[command(flatten)]
        sets: Sets,
    },
    /// Run a sweep file (TOML: a system, factors and their levels, a grid or a Latin
    /// hypercube, repeats over seeds) on the local cores into one table, a row per run;
    /// started again on its table, it runs only what is missing
    Sweep {
        /// The sweep file
        #[arg(value_name = "SWEEP.toml")]
        file: PathBuf,
        /// The table (default: RESULTS/<the sweep file's name>.csv)
        #[arg(long, value_name = "FILE.csv")]
        out: Option<PathBuf>,
        /// Runs at once (default: the cores)
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Only runs A to B-1 (a worker's share of the sweep)
        #[arg(long, value_name = "A..B", value_parser = run_range)]
        runs: Option<std::ops::Range<usize>>,
        /// Print the number of runs of the sweep and exit
        #[arg(long)]
        count: bool,
        /// Replace the table instead of resuming it
        #[arg(long)]
        restart: bool,
        /// Make the runs in threads of this process instead of worker processes (an FMU
        /// binary that crashes then ends the whole sweep)
        #[arg(long)]
        in_process: bool,
        #[command(flatten)]
        fmus: FmuDir,
        #[command(flatten)]
        results: Results,
        #[command(flatten)]
        quiet: Quiet,
    },
    /// A worker process of `cosim sweep`: runs the run indices read from standard input
    /// and writes their rows on standard output
    #[command(hide = true)]
    SweepWorker {
        #[arg(value_name = "SWEEP.toml")]
        file: PathBuf,
        #[command(flatten)]
        fmus: FmuDir,
    },
    /// The robustness study: each imperfection (controller mass error, K̂_env/K_env,
    /// wall-position error, force-sensor noise and delay, sample period, actuator lag,
    /// torque limit)
    /// alone for the three tools on the fixed and the disturbed wall, then all together in
    /// a Latin hypercube; a table per sweep, figures and report.md in --out. Tables already
    /// there are resumed
    Robustness {
        /// The directory of the tables, report.md and figures/
        #[arg(long, value_name = "DIR", default_value = "results/robustness")]
        out: PathBuf,
        /// Runs at once (default: the cores)
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
        jobs: Option<u16>,
        /// Points of the Latin hypercube over all factors, each run for the three tools
        /// (default: 1000; 4 with --quick)
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
        points: Option<u32>,
        /// A small version (the fixed wall, two levels per factor, 1.6 s runs, 4 hypercube
        /// points unless --points is given), for the test suite
        #[arg(long)]
        quick: bool,
        /// Only these factors, comma-separated (default: all): mass, kenv, wall, noise,
        /// delay, period, lag, torque-limit
        #[arg(long, value_name = "A,B,...")]
        factors: Option<String>,
        /// Replace the tables in --out instead of resuming them
        #[arg(long)]
        restart: bool,
        /// Write each sweep of the study as a sweep file in DIR (its bases resolved to
        /// numbers: `cosim sweep` or `python -m cosim_dask` on it writes the study's table)
        /// and exit; runs the baselines only
        #[arg(long, value_name = "DIR", conflicts_with = "restart")]
        write_sweeps: Option<PathBuf>,
        #[command(flatten)]
        fmus: FmuDir,
        #[command(flatten)]
        quiet: Quiet,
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
    /// The scenarios, or with --fmus the project's FMUs
    List {
        /// As JSON, for scripts
        #[arg(long)]
        json: bool,
        /// The FMUs of the registry (the paper's and the test-only ones) instead
        #[arg(long)]
        fmus: bool,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Record {
    /// The outputs of every FMU
    Outputs,
    /// The outputs and the locals
    All,
}

/// How `cosim run` loads the FMUs.
#[derive(Args)]
struct LoadingArgs {
    /// Turn on the FMUs' logging and print their messages of these categories (a
    /// comma-separated list, or all), each with the instance name
    #[arg(long, value_name = "CATEGORIES|all", value_parser = log_categories)]
    log: Option<LogCategories>,
    /// The Python interpreter whose shared library a PythonFMU FMU is given (its
    /// binary leaves the Py* symbols undefined) (default: python3 on the PATH)
    #[arg(long, value_name = "PYTHON", env = "COSIM_PYTHON")]
    python: Option<PathBuf>,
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
    /// Leave the interface models of docs/model.md §11 unconnected: every input is held over a
    /// step, as with a master that ignores them
    #[arg(long)]
    held_inputs: bool,
}

#[derive(Args)]
struct Timing {
    /// Communication step in s (default: the paper's 1e-3; `run` of a given system: its
    /// own, from the SSD's fixed-step annotation or the FMU's DefaultExperiment)
    #[arg(long, value_name = "H", value_parser = positive, allow_hyphen_values = true)]
    step: Option<f64>,
    /// Interval of the CSV rows in s (default: the paper's 1e-3; `run` of a given system:
    /// the step)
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
    /// inputs around a cycle of connections, declared or implied by outputs that declare
    /// no `dependencies`) (default: solve, with a warning naming each loop)
    #[arg(long, value_name = "POLICY", value_enum)]
    loops: Option<LoopPolicy>,
    /// A loop is settled when every connection's |output − input| ≤ TOL · (1 + |input|)
    /// (default: 1e-10)
    #[arg(long, value_name = "TOL", value_parser = positive, allow_hyphen_values = true)]
    loop_tolerance: Option<f64>,
    /// Iterations per loop and communication point before the run stops (default: 50)
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    loop_iterations: Option<u32>,
}

impl LoopArgs {
    fn loops(self) -> Result<Loops, MasterError> {
        match self.loops.unwrap_or(LoopPolicy::Solve) {
            LoopPolicy::Refuse
                if self.loop_tolerance.is_some() || self.loop_iterations.is_some() =>
            {
                Err(MasterError(
                    "--loop-tolerance and --loop-iterations are for solved loops, and \
                     --loops refuse refuses them"
                        .to_owned(),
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
    /// Where the CSVs and the report go (default: results/ under the current folder)
    #[arg(long, value_name = "DIR")]
    results: Option<PathBuf>,
}

#[derive(Args)]
struct Output {
    /// The CSV to write, whole when the run ends (default: a file named after the
    /// scenario under --results; - for standard output)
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
    cosim_engine::ssp::load::parse_fmu_override(text).map_err(|e| e.0)
}

fn log_categories(text: &str) -> Result<LogCategories, String> {
    LogCategories::parse(text).map_err(|e| e.0)
}

fn event(text: &str) -> Result<Event, String> {
    Event::parse(text).map_err(|e| e.0)
}

/// The command line's groups of options applied to the commands' options.
trait FromArgs: Sized {
    fn fmus(self, f: FmuDir) -> Self;
    fn system(self, s: SystemArgs) -> Self;
    fn timing(self, t: Timing) -> Self;
    fn results(self, r: Results) -> Self;
    fn output(self, o: Output) -> Self;
}

impl FromArgs for Options {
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
        if t.output_interval.is_some() {
            self.output_interval = t.output_interval;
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

/// `--runs A..B`: a half-open range of run indices.
fn run_range(text: &str) -> Result<std::ops::Range<usize>, String> {
    let (a, b) = text
        .split_once("..")
        .ok_or_else(|| format!("'{text}': expected A..B, e.g. 0..16"))?;
    let parse = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|e| format!("'{text}': {e}"))
    };
    let (a, b) = (parse(a)?, parse(b)?);
    if a >= b {
        return Err(format!("'{text}': the range is empty (A must be below B)"));
    }
    Ok(a..b)
}

/// SIGINT and SIGTERM from now on stop the command at the end of its step instead of
/// ending the process (for `run` and `sweep`, which then exit by themselves).
fn stop_signals() -> Result<Interrupt, MasterError> {
    Interrupt::on_termination_signals()
        .map_err(|e| MasterError(format!("cannot handle SIGINT and SIGTERM: {e}")))
}

fn main() -> ExitCode {
    let o = Options::defaults();
    let result = match Cli::parse().command {
        Command::List { json, fmus } => if fmus {
            commands::list_fmus(json)
        } else {
            commands::list(json)
        }
        .map(|()| ExitCode::SUCCESS),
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
            loading,
            quiet,
        } => loops.loops().and_then(|loops| {
            commands::run(&Options {
                interrupt: stop_signals()?,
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
                loading: Loading {
                    log: loading.log,
                    python: loading.python,
                },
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
            commands::paper(&Options {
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
            commands::check(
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
        } => commands::reference(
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
        } => commands::converged(
            &Options {
                sets: sets.sets,
                event_tolerance: event_tolerance.unwrap_or(o.event_tolerance),
                ..o
            },
            scenario.scenario,
            &result,
        ),
        Command::Sweep {
            file,
            out,
            jobs,
            runs,
            count,
            restart,
            in_process,
            fmus,
            results,
            quiet,
        } => {
            let o = o.fmus(fmus).results(results);
            stop_signals().and_then(|interrupt| {
                commands::sweep(
                    &Options {
                        interrupt,
                        jobs: jobs.map_or(o.jobs, usize::from),
                        quiet: quiet.quiet,
                        out,
                        ..o
                    },
                    &file,
                    runs,
                    count,
                    restart,
                    in_process,
                )
            })
        }
        Command::SweepWorker { file, fmus } => stop_signals().and_then(|interrupt| {
            commands::sweep_worker(
                &Options {
                    interrupt,
                    ..o.fmus(fmus)
                },
                &file,
            )
        }),
        Command::Robustness {
            out,
            jobs,
            points,
            quick,
            factors,
            restart,
            write_sweeps,
            fmus,
            quiet,
        } => {
            let o = o.fmus(fmus);
            commands::robustness(
                &Options {
                    jobs: jobs.map_or(o.jobs, usize::from),
                    quiet: quiet.quiet,
                    ..o
                },
                out,
                points.map(|p| p as usize),
                quick,
                factors.as_deref(),
                restart,
                write_sweeps,
            )
        }
        Command::Report {
            timing,
            results,
            no_halving,
        } => {
            let o = o.timing(timing).results(results);
            commands::report(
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
