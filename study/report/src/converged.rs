//! The report's section on the converged answer: each fixed and variable run at the communication
//! step against the loop as one ODE with every contact event located
//! (run by the master, [`crate::ReferenceRunner`]), docs/model.md §8's rule statistic by
//! statistic; and a Hunt–Crossley wall at 1 ms with the interface models against held
//! inputs.

use super::Loaded;
use super::convergence;
use super::data::{Col, Run};
use super::stats::fmt_value;
use super::step_study::{
    closest_to_limit, event_counts, first_onset, largest_moment_change, left_out_list,
};
use super::svg::{self, Axis, BUCKETS, Figure, Line, Panel, Style};
use super::wording::capitalize;
use crate::ReferenceRunner;
use contact_system::{Family, Scenario, scenario};
use std::fmt::Write;
use std::path::PathBuf;

/// The wall of a reference run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReferenceWall {
    /// The scenario's own.
    Scenario,
    /// A Hunt–Crossley wall (`environment.wall.model` = 3), the runs of
    /// [`HuntCrossleyRuns`].
    HuntCrossley,
}

/// The scenario the Hunt–Crossley comparison runs.
pub fn hunt_crossley_scenario() -> &'static Scenario {
    scenario("fixed-rigid").expect("a scenario of docs/model.md §7")
}

/// fixed-rigid with a Hunt–Crossley wall at 1 ms: with the interface models and held.
pub struct HuntCrossleyRuns {
    pub models: PathBuf,
    pub held: PathBuf,
}

/// What the section is made of, computed beside the report's other inputs.
pub(crate) struct References {
    /// The reference run of each fixed and variable scenario, by name.
    pub runs: Vec<(&'static str, Run)>,
    /// The Hunt–Crossley runs: (reference, with models, held).
    pub hunt_crossley: Option<(Run, Run, Run)>,
    /// The tolerance the references were computed to.
    pub tolerance: f64,
}

fn reference_run(
    runner: &dyn ReferenceRunner,
    s: &'static Scenario,
    wall: ReferenceWall,
    stop: f64,
) -> Result<Run, String> {
    let table = runner.run(s, wall, stop)?;
    Run::from_table(table, &format!("the reference of {}", s.name))
}

impl References {
    /// The reference runs of the fixed and variable scenarios in `loaded` and of the
    /// Hunt–Crossley wall, one thread each.
    pub fn compute(
        loaded: &[Loaded],
        hunt_crossley: Option<&HuntCrossleyRuns>,
        runner: &dyn ReferenceRunner,
    ) -> Result<References, String> {
        // Each reference runs as long as the run it is compared with.
        let compared: Vec<(&'static Scenario, f64)> = loaded
            .iter()
            .filter(|l| matches!(l.scenario.family, Family::Fixed | Family::Variable))
            .filter_map(|l| Some((l.scenario, *l.run.time.last()?)))
            .collect();
        std::thread::scope(|scope| {
            let handles: Vec<_> = compared
                .iter()
                .map(|&(s, stop)| {
                    scope.spawn(move || {
                        reference_run(runner, s, ReferenceWall::Scenario, stop).map(|r| (s.name, r))
                    })
                })
                .collect();
            let hc = hunt_crossley.map(|runs| {
                scope.spawn(move || -> Result<(Run, Run, Run), String> {
                    let (models, held) = (Run::load(&runs.models)?, Run::load(&runs.held)?);
                    let stop = *models.time.last().ok_or("an empty Hunt–Crossley run")?;
                    let s = hunt_crossley_scenario();
                    Ok((
                        reference_run(runner, s, ReferenceWall::HuntCrossley, stop)?,
                        models,
                        held,
                    ))
                })
            });
            let join = |e| format!("a reference run panicked: {e:?}");
            let runs = handles
                .into_iter()
                .map(|h| h.join().map_err(join)?)
                .collect::<Result<Vec<_>, String>>()?;
            let hunt_crossley = hc.map(|h| h.join().map_err(join)?).transpose()?;
            Ok(References {
                runs,
                hunt_crossley,
                tolerance: runner.tolerance(),
            })
        })
    }
}

/// The largest |Δ fx| between two runs, sample by sample.
fn max_fx_difference(a: &Run, b: &Run) -> f64 {
    a.col(Col::SensorFx)
        .iter()
        .zip(b.col(Col::SensorFx))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// Writes the section.
pub(crate) fn section(o: &mut String, loaded: &[Loaded], refs: &References) {
    let _ = writeln!(
        o,
        "## The converged answer\n\n\
         Every run above is a co-simulation of the three FMUs at h = {h:e} s with the \
         interface models of docs/model.md §11 connected: the environment publishes its normal \
         law and the controller an affine model of its torques, and the robot evaluates \
         both inside its own error-controlled steps and locates every contact onset and \
         lift-off there. The converged answer it is compared with here is the loop as one \
         ODE, in process, with the controller and the wall's own law evaluated at every \
         stage (Dormand–Prince 5(4) at a tolerance of {tol:e}) and every contact event \
         located (`cosim reference --scenario NAME` writes it). A statistic agrees when it \
         differs by at most {rel} % of its value or {range} % of its signal's range; an \
         extreme set by a sample taken within {edge} µs after a contact onset or lift-off \
         is left out when the two runs place that event within {masters} µs of each other \
         (docs/model.md §8).\n",
        h = loaded
            .first()
            .map_or(contact_system::COMMUNICATION_STEP, |l| l.step),
        tol = refs.tolerance,
        rel = 100.0 * convergence::RELATIVE,
        range = 100.0 * convergence::OF_RANGE,
        edge = 1e6 * convergence::KNIFE_EDGE,
        masters = 1e6 * convergence::EVENT_BETWEEN_MASTERS,
    );
    let reference_of = |l: &Loaded| {
        refs.runs
            .iter()
            .find(|(n, _)| *n == l.scenario.name)
            .map(|(_, r)| r)
            .filter(|r| r.len() == l.run.len())
    };
    let _ = writeln!(
        o,
        "| scenario | statistics that agree | closest to its limit | largest change of a mean or std | left out | first onset (reference) | onsets / lift-offs (reference) |\n|---|---:|---|---|---|---|---|"
    );
    for l in loaded {
        let Some(reference) = reference_of(l) else {
            continue;
        };
        let comparisons = convergence::compare_runs(
            reference,
            &l.run,
            l.scenario.tool_kind(),
            convergence::EVENT_BETWEEN_MASTERS,
        );
        let agree = comparisons.iter().filter(|c| c.agrees()).count();
        let onset = match (first_onset(&l.run), first_onset(reference)) {
            (Some(a), Some(b)) => format!("{a:.8} s ({b:.8} s, {:+.3} µs)", 1e6 * (a - b)),
            _ => "—".to_owned(),
        };
        let ((on, off), (ron, roff)) = (event_counts(&l.run), event_counts(reference));
        let _ = writeln!(
            o,
            "| {} | {agree} of {} | {} | {} | {} | {onset} | {on:.0} / {off:.0} ({ron:.0} / {roff:.0}) |",
            l.scenario.name,
            comparisons.len(),
            closest_to_limit(&comparisons),
            largest_moment_change(&comparisons),
            left_out_list(&comparisons, ("the reference", "h")),
        );
    }
    o.push('\n');
    let _ = writeln!(
        o,
        "An extreme left out is set by a sample taken microseconds after the first onset: \
         whether that sample is in contact, and how deep, turns on the onset instant to a \
         fraction of a microsecond, so it is compared through the onset instant instead \
         (docs/model.md §8).\n"
    );
    if let Some((reference, models, held)) = &refs.hunt_crossley {
        let (with, without) = (
            max_fx_difference(models, reference),
            max_fx_difference(held, reference),
        );
        let _ = writeln!(
            o,
            "### A Hunt–Crossley wall at 1 ms\n\n\
             fixed-rigid with `environment.wall.model` = 3 (Fn = K δ^n, n = 1.5, K = 1e6 \
             N/m^n): the environment publishes the tangent of its law at the tip's \
             penetration in contact and the chord to the penetration one step ahead in free \
             space. Sample by sample the measured force is within {} N of the reference \
             with the models and within {} N with every input held ({:.1} times closer); \
             the figure shows the impact.\n\n\
             ![Hunt–Crossley wall at 1 ms](figures/hunt-crossley.svg)\n",
            fmt_value(with),
            fmt_value(without),
            without / with
        );
    }
}

/// The Hunt–Crossley figure: fx around the impact, the three runs.
pub(crate) fn hunt_crossley_figure(refs: &References) -> Option<Figure> {
    let (reference, models, held) = refs.hunt_crossley.as_ref()?;
    let window = |run: &Run, style: Style| {
        let keep: Vec<usize> = (0..run.len())
            .filter(|&i| (1.34..=1.50).contains(&run.time[i]))
            .collect();
        let t: Vec<f64> = keep.iter().map(|&i| run.time[i]).collect();
        let f: Vec<f64> = keep.iter().map(|&i| run.col(Col::SensorFx)[i]).collect();
        let (x, y) = svg::decimate(&t, &f, BUCKETS);
        Line { style, x, y }
    };
    let styles = [
        (
            "reference (one ODE, contact located)",
            Style {
                color: "#000000",
                dashed: true,
            },
        ),
        (
            "1 ms, interface models",
            Style {
                color: "#1f5fbf",
                dashed: false,
            },
        ),
        (
            "1 ms, inputs held",
            Style {
                color: "#e07b00",
                dashed: false,
            },
        ),
    ];
    Some(Figure::new(
        capitalize("fixed-rigid, Hunt–Crossley wall: measured force at the impact"),
        1,
        vec![Panel {
            x: Axis::linear("t (s)"),
            y: Axis::linear("fx (N)"),
            lines: vec![
                window(reference, styles[0].1),
                window(models, styles[1].1),
                window(held, styles[2].1),
            ],
            ..Panel::default()
        }],
        svg::line_keys(&styles),
    ))
}
