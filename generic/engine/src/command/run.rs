//! `run SYSTEM.ssp` and `run MODEL.fmu`: the system loaded (never built: the file is run
//! as it is), the step, stop and output interval the request leaves open taken from the
//! file (the SSD's DefaultExperiment and fixed-step annotation, the FMU's
//! DefaultExperiment; the output interval is the step), every output recorded to a CSV.

use crate::MasterError;
use crate::algorithm::step_control::StepControl;
use crate::algorithm::{RunOptions, RunSummary};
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

/// The file's experiment: (start, stop, step), each if it gives one.
type Experiment = (Option<f64>, Option<f64>, Option<f64>);

/// Loads the request's system and its parameter bindings.
fn loaded(r: &RunRequest) -> Result<(System, Vec<Assignment>, Experiment), MasterError> {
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
        let f = load_fmu(&r.system, r.loops)?;
        return Ok((
            f.system,
            Vec::new(),
            (f.start_time, f.stop_time, f.step_size),
        ));
    }
    let LoadedSsp {
        system,
        assignments,
        ssp,
    } = load(
        &r.system,
        &SspOptions {
            parameter_set: r.parameter_set.clone(),
            fmus: r.fmus.clone(),
            leave_out: r.leave_out.clone(),
            loops: r.loops,
        },
    )?;
    Ok((
        system,
        assignments,
        (ssp.start_time, ssp.stop_time, ssp.step_size),
    ))
}

/// Runs the request; the summary and the interval it ran.
pub fn run(r: &RunRequest) -> Result<(RunSummary, f64, f64), MasterError> {
    // The output must not be one of the files the run reads.
    let mut inputs: Vec<&Path> = vec![&r.system];
    inputs.extend(r.fmus.iter().map(|(_, f)| f.as_path()));
    if let ParameterSetChoice::File(f) = &r.parameter_set {
        inputs.push(f);
    }
    crate::csv::refuse_input_as_output(&r.out, &inputs)?;
    let (mut system, mut assignments, (start, stop, step)) = loaded(r)?;
    system.set_interrupt(r.interrupt.clone());
    assignments.extend(r.sets.iter().cloned());
    system.set_recording(r.recording);
    let missing = |option: &str, what: &str| {
        MasterError(format!(
            "{} gives no {what}: give {option}",
            r.system.display()
        ))
    };
    let start = start.unwrap_or(0.0);
    let stop = r
        .stop
        .or(stop)
        .ok_or_else(|| missing("--stop", "stop time (DefaultExperiment stopTime)"))?;
    let step = r.step.or(step).ok_or_else(|| {
        missing(
            "--step",
            "communication step (DefaultExperiment stepSize or a fixed-step annotation)",
        )
    })?;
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
    format!(
        "{} steps{control}, {} rows in {:.2} s (real-time factor {:.1}) -> {}",
        s.steps,
        s.rows,
        s.wall.as_secs_f64(),
        (s.stop_time - start) / s.wall.as_secs_f64(),
        r.out.display()
    )
}
