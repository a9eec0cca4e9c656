//! `run SYSTEM.ssp` and `run MODEL.fmu`: the system loaded (never built: the file is run
//! as it is), the step, stop and output interval the request leaves open taken from the
//! file (the SSD's DefaultExperiment and fixed-step annotation, the FMU's
//! DefaultExperiment; the output interval is the step), every output recorded to a CSV.

use crate::MasterError;
use crate::algorithm::step_control::StepControl;
use crate::algorithm::{RunOptions, RunSummary};
use crate::fmu::Loading;
use crate::interrupt::Interrupt;
use crate::loops::Loops;
use crate::observer::{CsvFile, Observer, Progress, bar};
use crate::ssp::load::{LoadedSsp, ParameterSetChoice, SspOptions, load, load_fmu};
use crate::system::{Assignment, Recording, System};
use std::path::{Path, PathBuf};

/// One run of a system file, with what the caller decided.
#[derive(Clone, Debug)]
pub struct RunRequest {
    /// An `.ssp`, or one `.fmu` run on its own.
    pub system: PathBuf,
    pub parameter_set: ParameterSetChoice,
    /// Components whose FMU is taken from a file instead of the archive.
    pub fmus: Vec<(String, PathBuf)>,
    /// Connections left out, as (component, input) of their destination: those inputs
    /// keep their own values (e.g. held over each step).
    pub leave_out: Vec<(String, String)>,
    pub loops: Loops,
    /// How the FMUs are loaded (their logging, the Python runtime).
    pub loading: Loading,
    pub recording: Recording,
    /// Set after the file's parameter bindings.
    pub sets: Vec<Assignment>,
    /// None: the file's.
    pub step: Option<f64>,
    pub stop: Option<f64>,
    /// None: the step.
    pub output_interval: Option<f64>,
    pub step_control: Option<StepControl>,
    /// The CSV written.
    pub out: PathBuf,
    /// The label of a progress bar; None draws none.
    pub progress: Option<String>,
    /// Stops the run at the end of a step once set (SIGINT, SIGTERM).
    pub interrupt: Interrupt,
}

/// A label for a run of `system` with `parameter_set`: the set's name, else the file's
/// stem (a default output file's name).
pub fn default_label(system: &Path, parameter_set: &ParameterSetChoice) -> String {
    let stem = |p: &Path| {
        p.file_stem()
            .map_or("run".to_owned(), |s| s.to_string_lossy().into_owned())
    };
    match parameter_set {
        ParameterSetChoice::Named(name) => name.clone(),
        ParameterSetChoice::File(file) => stem(file),
        ParameterSetChoice::Bound => stem(system),
    }
}

/// The file's experiment, each part if it gives one.
#[derive(Clone, Copy, Debug, Default)]
struct Experiment {
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
    /// The relative tolerance handed to `fmi2SetupExperiment` (an FMU's
    /// DefaultExperiment; an SSD gives none).
    tolerance: Option<f64>,
}

/// The step of a run whose file gives none: a round step that divides the run into 500
/// to 1000 steps, the rule of FMPy's default output interval (`fmpy.util.auto_interval`),
/// so that both masters take the same one.
pub fn default_step(span: f64) -> f64 {
    let mut h = 10f64.powf(span.log10().round() - 3.0);
    let samples = span / h;
    if samples >= 2500.0 {
        h *= 5.0;
    } else if samples >= 2000.0 {
        h *= 4.0;
    } else if samples >= 1000.0 {
        h *= 2.0;
    } else if samples <= 200.0 {
        h /= 5.0;
    } else if samples <= 250.0 {
        h /= 4.0;
    } else if samples <= 500.0 {
        h /= 2.0;
    }
    h
}

/// The request's system loaded: the system, its parameter bindings, the file's
/// experiment, the warnings of loading it.
type Loaded = (System, Vec<Assignment>, Experiment, Vec<String>);

/// Loads the request's system and its parameter bindings.
fn loaded(r: &RunRequest) -> Result<Loaded, MasterError> {
    let one_fmu = r
        .system
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("fmu"));
    if one_fmu {
        if r.parameter_set != ParameterSetChoice::Bound || !r.fmus.is_empty() {
            return Err(MasterError(format!(
                "{}: a single FMU has no parameter sets or components to replace \
                 (--parameter-set and --fmu are for SSP systems); use --set",
                r.system.display()
            )));
        }
        let f = load_fmu(&r.system, r.loops, &r.loading)?;
        return Ok((
            f.system,
            Vec::new(),
            Experiment {
                start: f.start_time,
                stop: f.stop_time,
                step: f.step_size,
                tolerance: f.tolerance,
            },
            Vec::new(),
        ));
    }
    let LoadedSsp {
        system,
        assignments,
        ssp,
        warnings,
    } = load(
        &r.system,
        &SspOptions {
            parameter_set: r.parameter_set.clone(),
            fmus: r.fmus.clone(),
            leave_out: r.leave_out.clone(),
            loops: r.loops,
            loading: r.loading.clone(),
        },
    )?;
    Ok((
        system,
        assignments,
        Experiment {
            start: ssp.start_time,
            stop: ssp.stop_time,
            step: ssp.step_size,
            tolerance: None,
        },
        warnings,
    ))
}

/// Runs the request; the summary and the interval it ran. What the user should know
/// before the run (a default the file did not give, a loop solved, a parameter given
/// twice) goes to `warn` first.
pub fn run(
    r: &RunRequest,
    warn: &mut dyn FnMut(&str),
) -> Result<(RunSummary, f64, f64), MasterError> {
    // The output must not be one of the files the run reads.
    let mut inputs: Vec<&Path> = vec![&r.system];
    inputs.extend(r.fmus.iter().map(|(_, f)| f.as_path()));
    if let ParameterSetChoice::File(f) = &r.parameter_set {
        inputs.push(f);
    }
    crate::csv::refuse_input_as_output(&r.out, &inputs)?;
    let (mut system, mut assignments, experiment, warnings) = loaded(r)?;
    system.set_interrupt(r.interrupt.clone());
    for w in system.warnings().iter().chain(&warnings) {
        warn(w);
    }
    assignments.extend(r.sets.iter().cloned());
    system.set_recording(r.recording);
    system.set_tolerance(experiment.tolerance);
    let start = experiment.start.unwrap_or(0.0);
    let stop = r.stop.or(experiment.stop).ok_or_else(|| {
        MasterError(format!(
            "{} gives no stop time (DefaultExperiment stopTime): give --stop",
            r.system.display()
        ))
    })?;
    let step = match r.step.or(experiment.step) {
        Some(step) => step,
        None => {
            let step = default_step(stop - start);
            warn(&format!(
                "{} gives no communication step (DefaultExperiment stepSize or a fixed-step \
                 annotation): stepping by {step} s, FMPy's default for a run of {} s \
                 (--step sets another)",
                r.system.display(),
                stop - start
            ));
            step
        }
    };
    let options = RunOptions {
        start_time: start,
        stop_time: stop,
        step,
        output_interval: r.output_interval.unwrap_or(step),
        step_control: r.step_control.clone(),
    };
    let mut csv = CsvFile::new(&r.out);
    let mut progress = r
        .progress
        .as_deref()
        .map(|label| Progress::new(bar(label, None)));
    let mut observers: Vec<&mut dyn Observer> = vec![&mut csv];
    if let Some(p) = progress.as_mut() {
        observers.push(p);
    }
    let summary = system.run(&assignments, &options, &mut observers)?;
    Ok((summary, start, stop))
}

/// The line a front end prints after a run: steps, rows, wall time, real-time factor,
/// the file, and under step control what it rejected, discarded and located.
pub fn summary(r: &RunRequest, s: &RunSummary, start: f64) -> String {
    let control = r.step_control.as_ref().map_or(String::new(), |c| {
        format!(
            " ({} rejected, {} discarded; {} rollbacks, {} fmi2DoStep calls{})",
            s.rejected,
            s.discarded,
            s.rollbacks,
            s.do_steps,
            c.event.as_ref().map_or(String::new(), |e| format!(
                "; {} zero crossings of {}.{}{}",
                s.events.len(),
                e.component,
                e.output,
                s.events
                    .first()
                    .map_or(String::new(), |t| format!(", the first at t = {t} s"))
            ))
        )
    });
    let ended = s.terminated.as_ref().map_or(String::new(), |t| {
        format!(
            ", ended at t = {} by {}'s terminate request (fmi2Terminated)",
            t.time, t.component
        )
    });
    format!(
        "{} steps{control}{ended}, {} rows in {:.2} s (real-time factor {:.1}) -> {}",
        s.steps,
        s.rows,
        s.wall.as_secs_f64(),
        (s.stop_time - start) / s.wall.as_secs_f64(),
        r.out.display()
    )
}
