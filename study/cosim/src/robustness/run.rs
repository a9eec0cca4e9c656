//! Running the study: the baselines (each scenario without imperfections, which also give
//! the static torque needs), every planned sweep checked against the FMUs before any of
//! them runs, then run one after the other on the local cores; the tables read back into
//! the report's data.

use super::factors::{APPLIED_TAU1, APPLIED_TAU2, FACTORS, FactorDef, LevelsDef, Rule};
use super::plan::{Planned, Size, Window, plan, scenarios};
use super::translate::Bases;
use crate::catalogue::Scenarios;
use crate::metrics::{PAPER_METRICS, PaperMetric, paper_metrics};
use contact_report::robustness as report;
use contact_system::Scenario;
use cosim_engine::MasterError;
use cosim_engine::algorithm::RunOptions;
use cosim_engine::observer::InMemory;
use cosim_engine::ssp::load::{ParameterSetChoice, SspOptions, load};
use cosim_engine::sweep::{
    Base, DesignKind, Scale, SweepOptions, check_sweep, design, run_sweep, to_toml,
};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to run the study.
#[derive(Clone, Debug)]
pub struct RobustnessOptions {
    /// The directory of the tables, `report.md` and `figures/`.
    pub out: PathBuf,
    pub jobs: usize,
    /// The Latin hypercube's points.
    pub points: usize,
    pub quick: bool,
    /// The factors run (by default all of [`FACTORS`]).
    pub factors: Vec<&'static FactorDef>,
    /// The packaged FMUs and the paper's SSP.
    pub fmu_dir: PathBuf,
    /// Replace the tables in `out` instead of resuming them.
    pub restart: bool,
    pub quiet: bool,
}

/// What the study did.
#[derive(Clone, Debug, PartialEq)]
pub struct RobustnessSummary {
    pub sweeps: usize,
    pub runs: usize,
    pub wall: Duration,
    pub report: PathBuf,
}

/// The command line that runs `o` again.
pub fn command(o: &RobustnessOptions) -> String {
    format!("cosim robustness --out {}{}", o.out.display(), sizes(o))
}

/// The options that choose the study's sweeps.
fn sizes(o: &RobustnessOptions) -> String {
    let mut c = String::new();
    if o.quick {
        c.push_str(" --quick");
    }
    c.push_str(&format!(" --points {}", o.points));
    if o.factors.len() != FACTORS.len() {
        let keys: Vec<&str> = o.factors.iter().map(|f| f.key).collect();
        c.push_str(&format!(" --factors {}", keys.join(",")));
    }
    c
}

/// The scenarios of the study's FMU directory, which it uses as they are (packaged, if
/// need be, before the study starts).
fn scenarios_of(o: &RobustnessOptions) -> Scenarios {
    Scenarios {
        fmu_dir: o.fmu_dir.clone(),
        package_when_stale: false,
    }
}

/// One scenario's baseline run.
struct Baseline {
    bases: Bases,
    metrics: Vec<f64>,
    /// The first recorded instant with the tip in the wall.
    first_contact: Option<f64>,
}

fn baseline(fmu_dir: &Path, scenario: &Scenario, stop: f64) -> Result<Baseline, MasterError> {
    let loaded = load(
        &fmu_dir.join(fmu_packer::ssp::SSP_FILE),
        &SspOptions {
            parameter_set: ParameterSetChoice::Named(scenario.name.to_owned()),
            ..SspOptions::default()
        },
    )?;
    let mut bases = Bases::of_loaded(scenario.name, &loaded);
    let mut system = loaded.system;
    let mut kept = InMemory::new();
    system
        .run(
            &loaded.assignments,
            &RunOptions::fixed(stop, crate::paper::DEFAULT_STEP),
            &mut [&mut kept],
        )
        .map_err(|e| {
            MasterError(format!(
                "the baseline run of {} (no imperfection) failed: {e}",
                scenario.name
            ))
        })?;
    bases.add_needs(&kept.table, &[APPLIED_TAU1, APPLIED_TAU2])?;
    let first_contact = kept
        .table
        .column(crate::metrics::PENETRATION)
        .and_then(|p| p.iter().position(|&d| d > 0.0))
        .map(|i| kept.table.time[i]);
    Ok(Baseline {
        first_contact,
        bases,
        metrics: paper_metrics().iter().map(|m| m.of(&kept.table)).collect(),
    })
}

/// The key of the wall-stiffness estimate's factor, whose largest level sets the longest
/// stop.
const KENV: &str = "kenv";

/// How the longest stop of a contact window was chosen, in words.
fn longest_stop(size: Size, kenv_max: f64) -> String {
    if size.quick {
        format!("--quick's stop, {} s", super::plan::QUICK_STOP)
    } else {
        format!(
            "the free-space approach speed is bounded by k_NP f_D / (k_NV K̂_env), docs/model.md \
             §4, so the slowest approach of the study, at K̂_env = ×{kenv_max} K_env, takes \
             about ×{kenv_max} the baseline's; the longest stop is that ×{} margin for the \
             approaches model and friction errors slow further, plus the window",
            super::plan::APPROACH_MARGIN
        )
    }
}

/// A factor's parameters in words, for the report.
fn sets(def: &FactorDef) -> Vec<String> {
    def.targets
        .iter()
        .map(|t| {
            let p = t.parameter;
            match t.rule {
                Rule::Level => format!("`{p}` = level"),
                Rule::RelativeTo(b) => format!("`{p}` = `{b}` × (1 + level)"),
                Rule::Times(b) => format!("`{p}` = level × `{b}`"),
                Rule::Plus(b) => format!("`{p}` = `{b}` + level"),
                Rule::TimesStaticNeed(o) => format!(
                    "`{p}` = level × the static need (median of |`{o}`| after first contact \
                     in the baseline run, which has no limit)"
                ),
            }
        })
        .collect()
}

/// Reads a sweep's table back as the report's runs.
/// Also gives the sum of the runs' wall times.
fn read_table(
    planned: &Planned,
    metrics: &[PaperMetric],
) -> Result<(Vec<report::Run>, f64), MasterError> {
    let path = &planned.table;
    let io = |e: csv::Error| MasterError(format!("{}: {e}", path.display()));
    let mut reader = csv::Reader::from_path(path).map_err(io)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(io)?
        .iter()
        .map(String::from)
        .collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| MasterError(format!("{}: no column {name}", path.display())))
    };
    let point = column("point")?;
    let levels: Vec<usize> = planned
        .sweep
        .factors
        .iter()
        .map(|f| column(&f.name))
        .collect::<Result<_, _>>()?;
    let metric_columns: Vec<usize> = metrics
        .iter()
        .map(|m| column(m.name))
        .collect::<Result<_, _>>()?;
    let (status, at) = (column("status")?, column("diverged_at")?);
    // A contact window's table has the instant of each run's first contact.
    let triggered = planned
        .sweep
        .stop_after
        .as_ref()
        .map(|_| column(cosim_engine::sweep::TRIGGERED_AT))
        .transpose()?;
    let wall = column("wall_seconds")?;
    let mut seconds = 0.0;
    let mut runs = Vec::new();
    for record in reader.records() {
        let record = record.map_err(io)?;
        let number = |j: usize| record[j].parse::<f64>().unwrap_or(f64::NAN);
        seconds += number(wall);
        runs.push(report::Run {
            point: record[point].parse().unwrap_or(0),
            levels: levels.iter().map(|&j| number(j)).collect(),
            metrics: metric_columns.iter().map(|&j| number(j)).collect(),
            status: match &record[status] {
                "completed" => report::Status::Completed,
                "diverged" => report::Status::Diverged(number(at)),
                _ => report::Status::Failed,
            },
            first_contact: triggered.map(number).filter(|t| t.is_finite()),
        });
    }
    Ok((runs, seconds))
}

/// The study's baselines and its sweeps, planned over their bases and checked against
/// the FMUs.
struct Prepared {
    size: Size,
    /// Each baseline's environment index, tool, scenario and stop time.
    jobs: Vec<(usize, usize, &'static Scenario, f64)>,
    baselines: Vec<Baseline>,
    /// Each environment's contact window, if its runs have one.
    windows: Vec<Option<Window>>,
    planned: Vec<Planned>,
    /// The runs of all the sweeps.
    total: usize,
}

fn prepare(o: &RobustnessOptions) -> Result<Prepared, MasterError> {
    if o.factors.is_empty() {
        return Err(MasterError("--factors: no factor given".into()));
    }
    let size = Size {
        quick: o.quick,
        points: o.points,
    };
    // The baselines, in parallel.
    let mut jobs: Vec<(usize, usize, &'static Scenario, f64)> = Vec::new();
    for (e, environment) in size.environments().iter().enumerate() {
        for (tool, scenario) in scenarios(environment.family)?.into_iter().enumerate() {
            jobs.push((e, tool, scenario, size.stop(environment, scenario)));
        }
    }
    if !o.quiet {
        eprintln!("robustness: {} baseline runs", jobs.len());
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(o.jobs.max(1))
        .build()
        .map_err(|e| MasterError(format!("cannot start {} worker threads: {e}", o.jobs)))?;
    let baselines: Vec<Result<Baseline, MasterError>> = pool.install(|| {
        use rayon::prelude::*;
        jobs.par_iter()
            .map(|&(_, _, scenario, stop)| baseline(&o.fmu_dir, scenario, stop))
            .collect()
    });
    let baselines: Vec<Baseline> = baselines.into_iter().collect::<Result<_, _>>()?;
    let find = |e: usize, tool: usize| {
        let i = jobs
            .iter()
            .position(|j| j.0 == e && j.1 == tool)
            .expect("a baseline per scenario");
        baselines[i].bases.clone()
    };
    // The largest K̂_env/K_env the study sets: its slowest approach.
    let kenv_max = o
        .factors
        .iter()
        .filter(|f| f.key == KENV)
        .map(|f| {
            let one_factor = match f.levels {
                LevelsDef::List(l) => l.iter().copied().fold(0.0, f64::max),
                LevelsDef::Range { high, .. } => high,
            };
            f.lhs.1.max(one_factor)
        })
        .fold(1.0, f64::max);
    let windows = size
        .environments()
        .iter()
        .enumerate()
        .map(|(e, environment)| {
            if !environment.contact_window {
                return Ok(None);
            }
            let (i, &(_, _, scenario, stop)) = jobs
                .iter()
                .enumerate()
                .find(|(_, j)| j.0 == e && j.1 == 0)
                .expect("a rigid baseline per environment");
            let contact = baselines[i].first_contact.ok_or_else(|| {
                MasterError(format!(
                    "the baseline run of {} never touches the wall: no contact window",
                    scenario.name
                ))
            })?;
            Ok(Some(Window::of(size, stop, contact, kenv_max)))
        })
        .collect::<Result<Vec<_>, MasterError>>()?;
    let planned = plan(&o.factors, size, &o.out, find, &windows)?;
    // Every sweep checked before any runs: a factor the FMUs do not declare is refused now.
    for p in &planned {
        check_sweep(&p.sweep, &scenarios_of(o)).map_err(|e| {
            MasterError(format!(
                "{e} (run without the factor with --factors; the factors are {})",
                FACTORS.iter().map(|f| f.key).collect::<Vec<_>>().join(",")
            ))
        })?;
    }
    let total: usize = planned.iter().map(|p| design::runs(&p.sweep).len()).sum();
    Ok(Prepared {
        size,
        jobs,
        baselines,
        windows,
        planned,
        total,
    })
}

/// Writes each sweep the study would run as a sweep file in `dir`
/// (`<factor>-<scenario>.toml`, `lhs-<scenario>.toml`: the stem of its table), its bases
/// resolved to numbers (the scenario's values, the baseline's static torque need), so that
/// `cosim sweep FILE` writes the table the study writes. Runs the baselines only.
pub fn write_sweeps(o: &RobustnessOptions, dir: &Path) -> Result<Vec<PathBuf>, MasterError> {
    let prepared = prepare(o)?;
    std::fs::create_dir_all(dir).map_err(|e| MasterError(format!("{}: {e}", dir.display())))?;
    let mut written = Vec::new();
    for p in &prepared.planned {
        let stem = p
            .table
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let Base::Scenario(scenario) = &p.sweep.base else {
            return Err(MasterError(format!(
                "internal: sweep {stem} is not over one of the paper's scenarios"
            )));
        };
        let comment = format!(
            "Sweep {stem} of the robustness study, written by\n  \
             cosim robustness{} --write-sweeps {}\n\
             Its bases are {scenario}'s values (a torque limit's: the static need in its \
             baseline run), as numbers.\n\
             `cosim sweep {stem}.toml` (or `python -m cosim_dask {stem}.toml`) writes the \
             study's table {stem}.csv.",
            sizes(o),
            dir.display()
        );
        let file = dir.join(format!("{stem}.toml"));
        std::fs::write(&file, to_toml(&p.sweep, &comment)?)
            .map_err(|e| MasterError(format!("{}: {e}", file.display())))?;
        written.push(file);
    }
    Ok(written)
}

/// Runs the study into `o.out` and writes its report.
pub fn run_robustness(o: &RobustnessOptions) -> Result<RobustnessSummary, MasterError> {
    let started = Instant::now();
    let Prepared {
        size,
        jobs,
        baselines,
        windows,
        planned,
        total,
    } = prepare(o)?;
    let environments = size.environments();
    std::fs::create_dir_all(&o.out)
        .map_err(|e| MasterError(format!("{}: {e}", o.out.display())))?;
    if !o.quiet {
        eprintln!("robustness: {} sweeps, {total} runs", planned.len());
    }
    for p in &planned {
        let s = run_sweep(
            &p.sweep,
            &scenarios_of(o),
            &SweepOptions {
                out: p.table.clone(),
                jobs: o.jobs,
                runs: None,
                restart: o.restart,
                quiet: o.quiet,
            },
        )?;
        if !o.quiet {
            eprintln!(
                "  {}: {} runs ({} completed, {} diverged, {} failed now)",
                p.table.display(),
                s.runs,
                s.completed,
                s.diverged,
                s.failed
            );
        }
    }
    // The report's data.
    let metrics = &PAPER_METRICS;
    let mut sweeps = Vec::new();
    let mut hypercube = Vec::new();
    let mut run_seconds = 0.0;
    for p in &planned {
        let (runs, seconds) = read_table(p, metrics)?;
        run_seconds += seconds;
        let sweep = report::Sweep {
            environment: p.environment,
            tool: p.tool,
            factors: p.factors.clone(),
            table: p
                .table
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default(),
            runs,
        };
        if p.sweep.design == DesignKind::LatinHypercube {
            hypercube.push(sweep);
        } else {
            sweeps.push(sweep);
        }
    }
    let study = report::Study {
        factors: o
            .factors
            .iter()
            .map(|f| report::Factor {
                key: f.key.to_owned(),
                title: f.title.to_owned(),
                axis: f.axis.to_owned(),
                display: f.display,
                log: f.lhs.2 == Scale::Log,
                by_construction: f.by_construction.map(str::to_owned),
                sets: sets(f),
                neutral: f.neutral,
            })
            .collect(),
        metrics: metrics
            .iter()
            .map(|m| report::Metric {
                name: m.name.to_owned(),
                label: m.label.to_owned(),
                unit: m.unit.to_owned(),
            })
            .collect(),
        environments: environments
            .iter()
            .zip(&windows)
            .map(|(e, window)| {
                let s = scenarios(e.family)?;
                Ok(report::Environment {
                    key: e.key.to_owned(),
                    title: e.title.to_owned(),
                    scenarios: s.map(|s| s.name.to_owned()),
                    stop: window.map_or(size.stop(e, s[0]), |w| w.longest),
                    scenario_stop: size.stop(e, s[0]),
                    window: window.map(|w| report::Window {
                        duration: w.duration,
                        baseline_contact: w.baseline_contact,
                        longest: longest_stop(size, w.kenv_max),
                    }),
                })
            })
            .collect::<Result<_, MasterError>>()?,
        baselines: jobs
            .iter()
            .zip(&baselines)
            .map(|(&(e, tool, _, _), b)| report::Baseline {
                environment: e,
                tool,
                metrics: b.metrics.clone(),
                status: report::Status::Completed,
                needs: b.bases.needs.iter().map(|(k, v)| (k.clone(), *v)).collect(),
            })
            .collect(),
        sweeps,
        hypercube,
        step: crate::paper::DEFAULT_STEP,
        points: o.points,
        seed: super::plan::LHS_SEED,
        noise_seeds: o
            .factors
            .iter()
            .find_map(|f| f.seeds.map(|(_, s)| s.to_vec()))
            .unwrap_or_default(),
        command: command(o),
        quick: o.quick,
        run_seconds,
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    report::write(&o.out, &study).map_err(|e| MasterError(format!("{}: {e}", o.out.display())))?;
    Ok(RobustnessSummary {
        sweeps: planned.len(),
        runs: total,
        wall: started.elapsed(),
        report: o.out.join("report.md"),
    })
}
