//! What `cosim robustness` runs: the environments, their scenarios (one per tool), and the
//! sweeps (each factor alone over each scenario; the Latin hypercube over all of them).

use super::factors::{FactorDef, NOISE_SEED};
use super::translate::{Bases, levels, lhs_range};
use contact_system::{Family, SCENARIOS, Scenario};
use cosim_engine::MasterError;
use cosim_engine::observer::StopAfter;
use cosim_engine::sweep::{Base, DesignKind, Repeats, Sweep};
use std::path::PathBuf;

/// One environment: the scenarios of a family, one per tool, and how long they run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    pub key: &'static str,
    pub title: &'static str,
    pub family: Family,
    /// The stop time of the full study (None: the scenarios' own).
    pub stop: Option<f64>,
    /// Each run lasts from its first contact for the baseline's contact time (bounded by
    /// a longest stop), so that its metrics after first contact cover the same window
    /// whatever its approach speed; false: every run lasts to the stop time.
    pub contact_window: bool,
}

/// The wall standing still and the wall with the disturbance (docs/model.md §7).
pub const ENVIRONMENTS: [Environment; 2] = [
    Environment {
        key: "fixed",
        title: "fixed wall",
        family: Family::Fixed,
        stop: None,
        contact_window: true,
    },
    Environment {
        key: "variable",
        title: "disturbed wall",
        family: Family::Variable,
        stop: None,
        contact_window: false,
    },
];

/// `--quick`: the fixed wall only, this long (first contact at about 1.35 s).
pub const QUICK_STOP: f64 = 1.6;
/// The longest stop's margin over the slowest approach the K̂ range allows: the baseline's
/// approach time × K̂_max/K_env (the free-space speed bound k_NP f_D / (k_NV K̂_env) falls
/// as 1/K̂_env, docs/model.md §4), lengthened by a quarter for the approaches that model and
/// friction errors slow further.
pub const APPROACH_MARGIN: f64 = 1.25;
/// `--quick`: the Latin hypercube's points.
pub const QUICK_POINTS: usize = 4;
/// The Latin hypercube's points by default.
pub const DEFAULT_POINTS: usize = 1000;
/// The Latin hypercube's seed.
pub const LHS_SEED: u64 = 16;
/// The Latin hypercube runs on these environments (each point for the three tools).
pub const LHS_FAMILIES: [Family; 1] = [Family::Fixed];

/// The three scenarios of `family`, rigid, spring, spring-damper.
pub fn scenarios(family: Family) -> Result<[&'static Scenario; 3], MasterError> {
    let mut found: Vec<&'static Scenario> =
        SCENARIOS.iter().filter(|s| s.family == family).collect();
    found.sort_by_key(|s| s.tool_kind());
    found.try_into().map_err(|v: Vec<_>| {
        MasterError(format!(
            "the {family:?} family has {} scenarios, not one per tool",
            v.len()
        ))
    })
}

/// How big the study is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Size {
    pub quick: bool,
    pub points: usize,
}

impl Size {
    /// The environments run.
    pub fn environments(self) -> Vec<Environment> {
        if self.quick {
            ENVIRONMENTS[..1].to_vec()
        } else {
            ENVIRONMENTS.to_vec()
        }
    }

    /// The stop time of `scenario` in `environment`.
    pub fn stop(self, environment: &Environment, scenario: &Scenario) -> f64 {
        if self.quick {
            QUICK_STOP
        } else {
            environment.stop.unwrap_or(scenario.stop_time)
        }
    }
}

/// One sweep of the study and the table it writes.
#[derive(Clone, Debug)]
pub struct Planned {
    pub sweep: Sweep,
    pub table: PathBuf,
    /// Indices into the study's environments and factors; `tool` 0 rigid, 1 spring,
    /// 2 spring-damper.
    pub environment: usize,
    pub tool: usize,
    /// One factor (one at a time) or every factor of the study (the Latin hypercube).
    pub factors: Vec<usize>,
}

/// The contact window of an environment's runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Window {
    /// How long a run lasts after its first contact (s): the rigid baseline's contact
    /// time, its stop less its first contact.
    pub duration: f64,
    /// The rigid baseline's first contact (s).
    pub baseline_contact: f64,
    /// The longest a run lasts (s).
    pub longest: f64,
    /// The largest K̂_env/K_env of the study, which sets `longest`.
    pub kenv_max: f64,
}

impl Window {
    /// The window of an environment whose rigid baseline first touched the wall at
    /// `baseline_contact` in a run to `stop`: with `kenv_max` (the largest K̂_env/K_env
    /// the study sets) the longest stop is the slowest approach with its margin plus the
    /// window; `--quick` keeps its short stop.
    pub fn of(size: Size, stop: f64, baseline_contact: f64, kenv_max: f64) -> Window {
        let duration = stop - baseline_contact;
        let longest = if size.quick {
            QUICK_STOP
        } else {
            // Whole milliseconds: the stop is a multiple of the step.
            (1e3 * (APPROACH_MARGIN * kenv_max.max(1.0) * baseline_contact + duration)).ceil() / 1e3
        };
        Window {
            duration,
            baseline_contact,
            longest,
            kenv_max,
        }
    }
}

fn sweep(name: &str, scenario: &Scenario, stop: f64, window: Option<Window>) -> Sweep {
    Sweep {
        file: PathBuf::from(format!("cosim robustness, sweep {name}")),
        base: Base::Scenario(scenario.name.to_owned()),
        stop: Some(window.map_or(stop, |w| w.longest)),
        step: None,
        design: DesignKind::Grid,
        points: 0,
        seed: 1,
        factors: Vec::new(),
        repeats: None,
        metrics: crate::metrics::paper_metrics(),
        step_control: None,
        stop_after: window.map(|w| StopAfter {
            signal: crate::metrics::PENETRATION.to_owned(),
            above: 0.0,
            duration: w.duration,
        }),
    }
}

fn repeats(seeds: &[i64]) -> Repeats {
    let (component, variable) = NOISE_SEED.split_once('.').expect("component.variable");
    Repeats {
        component: component.to_owned(),
        variable: variable.to_owned(),
        seeds: seeds.to_vec(),
    }
}

/// Every sweep of the study over `factors`, given each scenario's bases
/// (`bases(environment index, tool)`) and each environment's contact window.
pub fn plan(
    factors: &[&'static FactorDef],
    size: Size,
    out: &std::path::Path,
    bases: impl Fn(usize, usize) -> Bases,
    windows: &[Option<Window>],
) -> Result<Vec<Planned>, MasterError> {
    let mut planned = Vec::new();
    let environments = size.environments();
    for (e, environment) in environments.iter().enumerate() {
        let scenarios = scenarios(environment.family)?;
        for (i, def) in factors.iter().enumerate() {
            for (tool, scenario) in scenarios.iter().enumerate() {
                let name = format!("{}-{}", def.key, scenario.name);
                let mut s = sweep(
                    &name,
                    scenario,
                    size.stop(environment, scenario),
                    windows[e],
                );
                s.factors = vec![bases(e, tool).factor(def, levels(def, size.quick))?];
                s.repeats = def.seeds.map(|(_, seeds)| repeats(seeds));
                planned.push(Planned {
                    sweep: s,
                    table: out.join(format!("{name}.csv")),
                    environment: e,
                    tool,
                    factors: vec![i],
                });
            }
        }
        if LHS_FAMILIES.contains(&environment.family) {
            for (tool, scenario) in scenarios.iter().enumerate() {
                let name = format!("lhs-{}", scenario.name);
                let mut s = sweep(
                    &name,
                    scenario,
                    size.stop(environment, scenario),
                    windows[e],
                );
                s.design = DesignKind::LatinHypercube;
                s.points = size.points;
                s.seed = LHS_SEED;
                s.factors = factors
                    .iter()
                    .map(|def| bases(e, tool).factor(def, lhs_range(def)))
                    .collect::<Result<_, _>>()?;
                // A noise factor's seed: one per point, the same for the three tools.
                if factors.iter().any(|d| d.seeds.is_some()) {
                    s.repeats = Some(repeats(&[1]));
                }
                planned.push(Planned {
                    sweep: s,
                    table: out.join(format!("{name}.csv")),
                    environment: e,
                    tool,
                    factors: (0..factors.len()).collect(),
                });
            }
        }
    }
    Ok(planned)
}
