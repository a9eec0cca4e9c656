//! The paper's runs: FMUs built and packaged when missing or stale, the nine scenarios in parallel,
//! their CSVs, and the scenarios' settings as assignments (the converged references the report
//! compares them with are [`crate::reference`]'s).

use contact_physics::environment::WallModel;
use contact_system::{COMPONENTS, INTERFACE_MODELS, SIGNALS, Scenario};
use cosim_engine::MasterError;
use cosim_engine::algorithm::{RunOptions, RunSummary};
use cosim_engine::observer::{CsvFile, Observer, Progress, bar};
use cosim_engine::ssp::{
    self,
    load::{LoadedSsp, ParameterSetChoice, SspOptions},
};
use cosim_engine::system::{Assignment, ParamValue, SystemSpec};
use fmi_values::{Choice, Value};
use fmu_packer::ssp::SSP_FILE;
use indicatif::MultiProgress;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::SystemTime;

pub use contact_system::COMMUNICATION_STEP as DEFAULT_STEP;
/// Sampling of the result files and the statistics.
pub use contact_system::SAMPLE_INTERVAL as DEFAULT_OUTPUT_INTERVAL;

fn modified(path: &Path) -> Option<SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// The newest time a file under `dir` was modified.
fn newest_file(dir: &Path, newest: &mut SystemTime) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            newest_file(&path, newest);
        } else if let Some(time) = modified(&path) {
            *newest = (*newest).max(time);
        }
    }
}

/// Whether the packaged FMUs in `fmu_dir` (the registry's paper FMUs and the SSP) are
/// missing or older than what they are made of: the sources of every workspace crate
/// their libraries are built from and of the packer that writes the archives (which cargo
/// says: those packages and their dependencies), and `Cargo.lock`. The time of the running
/// program is not one of them: a test binary built after `dist/` was packaged (with a
/// win64 DLL beside linux64, say) must not make it be packaged again without it.
pub fn fmus_stale(fmu_dir: &Path) -> Result<bool, MasterError> {
    let packages: Vec<&str> = contact_system::paper_fmus()
        .map(|f| f.package)
        .chain([fmu_packer::PACKAGE])
        .collect();
    let metadata = fmu_packer::cargo::Metadata::with_dependencies()
        .map_err(|e| MasterError(format!("asking cargo what the FMUs are built from: {e}")))?;
    let sources = metadata
        .member_sources(&packages)
        .map_err(|e| MasterError(format!("what the FMUs are built from: {e}")))?;
    let mut newest = SystemTime::UNIX_EPOCH;
    for dir in &sources {
        newest_file(dir, &mut newest);
    }
    if let Some(lock) = modified(&metadata.workspace_root.join("Cargo.lock")) {
        newest = newest.max(lock);
    }
    let files = contact_system::paper_fmus()
        .map(|f| format!("{}.fmu", f.model_identifier()))
        .chain([SSP_FILE.to_owned()]);
    Ok(files
        .map(|f| modified(&fmu_dir.join(f)))
        .any(|built| built.is_none_or(|built| built < newest)))
}

/// Builds and packages the paper's FMUs into `fmu_dir` when [`fmus_stale`] says so, the
/// libraries beside `beside`, the cargo package of the running program, so that cargo
/// reuses the rlibs its build left ([`fmu_packer::build_libraries`]).
pub fn ensure_fmus(fmu_dir: &Path, beside: &'static str) -> Result<(), MasterError> {
    if !fmus_stale(fmu_dir)? {
        return Ok(());
    }
    eprintln!("building and packaging the FMUs into {}", fmu_dir.display());
    fmu_packer::package(&fmu_packer::PackOptions {
        out_dir: fmu_dir.to_path_buf(),
        libraries: fmu_packer::Libraries::Build {
            beside: Some(beside),
        },
        extra_binaries: Vec::new(),
    })
    .map(|_| ())
    .map_err(|e| MasterError(format!("packaging the FMUs failed: {e}")))
}

/// The paper's system (docs/model.md §6, with the interface models of §11) from the FMUs in
/// `fmu_dir`.
pub fn system(fmu_dir: &Path) -> SystemSpec {
    connected_system(fmu_dir, true)
}

/// The paper's system with only the connections of docs/model.md §6: the FMUs hold their
/// inputs over each step, as with a master that ignores the interface models.
pub fn held_system(fmu_dir: &Path) -> SystemSpec {
    connected_system(fmu_dir, false)
}

fn connected_system(fmu_dir: &Path, interface_models: bool) -> SystemSpec {
    SystemSpec {
        components: COMPONENTS
            .iter()
            .map(|c| {
                (
                    c.name.to_owned(),
                    fmu_dir.join(format!("{}.fmu", c.model_identifier)),
                )
            })
            .collect(),
        connections: if interface_models {
            contact_system::connections().cloned().collect()
        } else {
            SIGNALS.to_vec()
        },
    }
}

/// The settings of a scenario, as assignments.
pub fn scenario_assignments(scenario: &Scenario) -> Vec<Assignment> {
    scenario
        .settings()
        .iter()
        .map(|s| Assignment {
            component: s.component.to_owned(),
            variable: s.name.to_owned(),
            value: ParamValue::Typed(s.value),
        })
        .collect()
}

/// The inputs the interface models of docs/model.md §11 feed, as (component, input): what
/// `--held-inputs` leaves unconnected, so every input is held over a step.
pub fn interface_model_inputs() -> Vec<(String, String)> {
    INTERFACE_MODELS
        .iter()
        .map(|c| (c.to.0.to_string(), c.to.1.to_string()))
        .collect()
}

/// One scenario run of the paper's system (the SSP in the FMU directory with the
/// scenario's parameter set).
#[derive(Clone, Debug)]
pub struct Job {
    pub scenario: &'static Scenario,
    pub step: f64,
    pub output_interval: f64,
    pub csv: PathBuf,
    pub overrides: Vec<Assignment>,
    pub progress: bool,
    /// Whether the interface models of docs/model.md §11 are connected (else every input is
    /// held over a step).
    pub interface_models: bool,
}

/// Runs one job with its own FMU instances (a progress bar on a terminal if the job asks).
pub fn run_job(fmu_dir: &Path, job: &Job) -> Result<RunSummary, MasterError> {
    run_job_in(fmu_dir, job, None)
}

/// The label of a job's progress bar.
fn label(job: &Job) -> String {
    format!("{} h={}", job.scenario.name, job.step)
}

/// Runs one job, its progress bar (if it asks for one) in `group` or on its own.
fn run_job_in(
    fmu_dir: &Path,
    job: &Job,
    group: Option<&MultiProgress>,
) -> Result<RunSummary, MasterError> {
    let LoadedSsp {
        mut system,
        mut assignments,
        ..
    } = ssp::load::load(
        &fmu_dir.join(SSP_FILE),
        &SspOptions {
            parameter_set: ParameterSetChoice::Named(job.scenario.name.to_owned()),
            fmus: Vec::new(),
            leave_out: if job.interface_models {
                Vec::new()
            } else {
                interface_model_inputs()
            },
            loops: cosim_engine::loops::Loops::Refuse,
            ..SspOptions::default()
        },
    )?;
    assignments.extend(job.overrides.iter().cloned());
    // The paper's results keep the form they were published in: every number a Real.
    let mut csv = CsvFile::all_reals(&job.csv);
    let mut progress = job.progress.then(|| Progress::new(bar(&label(job), group)));
    let mut observers: Vec<&mut dyn Observer> = vec![&mut csv];
    if let Some(p) = progress.as_mut() {
        observers.push(p);
    }
    system
        .run(
            &assignments,
            &RunOptions {
                start_time: 0.0,
                stop_time: job.scenario.stop_time,
                step: job.step,
                output_interval: job.output_interval,
                step_control: None,
            },
            &mut observers,
        )
        .map_err(|e| MasterError(format!("scenario {}: {e}", job.scenario.name)))
}

/// Runs the jobs on `threads` worker threads, longest first (a FIFO pool), one progress
/// bar per running job on a terminal; results in job order.
pub fn run_jobs(
    fmu_dir: &Path,
    jobs: &[Job],
    threads: usize,
) -> Vec<Result<RunSummary, MasterError>> {
    let pool = match rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
    {
        Ok(pool) => pool,
        Err(e) => {
            let e = MasterError(format!("cannot start {threads} worker threads: {e}"));
            return jobs.iter().map(|_| Err(e.clone())).collect();
        }
    };
    let mut order: Vec<usize> = (0..jobs.len()).collect();
    order.sort_by(|&a, &b| {
        let cost = |j: &Job| j.scenario.stop_time / j.step;
        cost(&jobs[b]).total_cmp(&cost(&jobs[a]))
    });
    let group = MultiProgress::new();
    let results: Mutex<Vec<Option<Result<RunSummary, MasterError>>>> =
        Mutex::new((0..jobs.len()).map(|_| None).collect());
    pool.scope_fifo(|scope| {
        for &i in &order {
            let (group, results) = (&group, &results);
            scope.spawn_fifo(move |_| {
                let result = run_job_in(fmu_dir, &jobs[i], Some(group));
                results.lock().expect("results lock")[i] = Some(result);
            });
        }
    });
    results
        .into_inner()
        .expect("results lock")
        .into_iter()
        .map(|r| r.unwrap_or_else(|| Err(MasterError("job did not run".to_owned()))))
        .collect()
}

/// Worker threads to use by default: one per core.
pub fn default_threads() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}

/// The override that makes fixed-rigid's wall a Hunt–Crossley one (the runs of
/// [`contact_report::HuntCrossleyRuns`]).
pub fn hunt_crossley() -> Assignment {
    Assignment {
        component: "environment".to_owned(),
        variable: "wall.model".to_owned(),
        value: ParamValue::Typed(Value::Integer(WallModel::HuntCrossley.value())),
    }
}

/// How much shorter than the scenario's own `robot.contact.restTime` the resting-contact
/// study runs the variable scenarios again (docs/model.md §7: each statistic converged in it).
pub const REST_TIME_DIVISORS: [f64; 2] = [10.0, 100.0];

/// The variable runs' `robot.contact.restTime` (s): the one `overrides` set, else the
/// robot's default.
pub fn rest_time(overrides: &[Assignment]) -> f64 {
    overrides
        .iter()
        .rev()
        .filter(|a| a.component == "robot" && a.variable == "contact.restTime")
        .find_map(|a| match &a.value {
            ParamValue::Typed(Value::Real(x)) => Some(*x),
            ParamValue::Text(t) => t.trim().parse().ok(),
            ParamValue::Typed(_) | ParamValue::String(_) => None,
        })
        .unwrap_or(fmu_robot::DEFAULT_REST_TIME)
}

/// The override that sets the robot's `contact.restTime` to `seconds`.
pub fn rest_time_override(seconds: f64) -> Assignment {
    Assignment {
        component: "robot".to_owned(),
        variable: "contact.restTime".to_owned(),
        value: ParamValue::Typed(Value::Real(seconds)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rest_time_is_the_last_one_set_else_the_robots_default() {
        assert_eq!(rest_time(&[]), fmu_robot::DEFAULT_REST_TIME);
        let text = |component: &str, value: &str| Assignment {
            component: component.to_owned(),
            variable: "contact.restTime".to_owned(),
            value: ParamValue::Text(value.to_owned()),
        };
        assert_eq!(rest_time(&[text("robot", "2e-5")]), 2e-5);
        assert_eq!(
            rest_time(&[text("robot", "2e-5"), rest_time_override(3e-6)]),
            3e-6
        );
        // Another component's variable of that name is not the robot's.
        assert_eq!(
            rest_time(&[text("controller", "2e-5")]),
            fmu_robot::DEFAULT_REST_TIME
        );
    }
}
