//! The `interface-models` section: what the interface models of docs/model.md §11 buy on
//! fixed-spring-damper, in one run: steps, wall time and the measured force's largest
//! difference from the converged answer (`cosim::reference`, the loop as one ODE with
//! every contact event located) and the error of its standard deviation, for every input
//! held at 1e-6 s and at 1e-3 s, and for the models at 1e-3 s in our master, FMPy's
//! simulate_ssp (as shipped and with its start-up settled) and libcosim's fixed step;
//! libcosim's adaptive ECCO algorithm with every input held, at three tolerances; and
//! our master's error-controlled step (`cosim run --step-control`, `cosim_engine::step_control`)
//! with every input held and the contact events located, at three tolerances, with its
//! rejected steps, rollbacks and fmi2DoStep calls and the error of its contact onset.

use crate::harness::{Row, Stats, row, timed};
use crate::{Config, Res};
use contact_system::{Scenario, scenario};
use cosim_engine::algorithm::RunOptions;
use cosim_engine::algorithm::step_control::{Event, StepControl};
use cosim_engine::observer::CsvFile;
use cosim_engine::system::System;
use std::path::Path;
use std::process::Command;

const S: &str = "interface-models";
const SCENARIO: &str = "fixed-spring-damper";
/// The statistics' grid (docs/model.md §8).
const INTERVAL: f64 = 1e-3;

/// A run's measured force on the 1 ms grid, keyed by the sample index t / 1 ms.
struct Force {
    samples: Vec<(usize, f64)>,
}

impl Force {
    fn read(path: &Path) -> Res<Force> {
        let table = cosim_engine::csv::read(path)?;
        let fx = table
            .column("robot.sensor.fx")
            .ok_or_else(|| format!("{}: no robot.sensor.fx", path.display()))?;
        let samples = table
            .time
            .iter()
            .zip(fx)
            .filter_map(|(&t, &f)| {
                let k = (t / INTERVAL).round();
                ((t - k * INTERVAL).abs() < 1e-9).then_some((k as usize, f))
            })
            .collect();
        Ok(Force { samples })
    }

    /// Against `reference` over this run's samples: the largest |Δ fx|, the largest off
    /// the knife edges (samples with `edge` set), and |std − std_ref|.
    fn errors(&self, reference: &[f64], edge: &[bool]) -> Res<(f64, f64, f64)> {
        let (mut max, mut off_edge) = (0.0_f64, 0.0_f64);
        let mut ours = Vec::with_capacity(self.samples.len());
        let mut theirs = Vec::with_capacity(self.samples.len());
        for &(k, f) in &self.samples {
            let r = *reference
                .get(k)
                .ok_or_else(|| format!("sample {k} beyond the reference"))?;
            max = max.max((f - r).abs());
            if !edge[k] {
                off_edge = off_edge.max((f - r).abs());
            }
            ours.push(f);
            theirs.push(r);
        }
        Ok((max, off_edge, (std(&ours) - std(&theirs)).abs()))
    }
}

/// Sample standard deviation (n − 1), as docs/model.md §8.
fn std(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// One configuration's result.
struct Outcome {
    /// Its steps, as a note ("2000 steps", or a controlled run's counts).
    steps: String,
    wall: f64,
    force: Force,
    /// The first contact onset it located (step control with `--event`).
    onset: Option<f64>,
}

fn ours(cfg: &Config, sc: &Scenario, h: f64, models: bool, dir: &Path) -> Res<Outcome> {
    let spec = if models {
        cosim::paper::system(&cfg.dist)
    } else {
        cosim::paper::held_system(&cfg.dist)
    };
    let csv = dir.join(format!("cosim-{h:e}-{models}.csv"));
    let (wall, summary) = timed(|| -> Res<_> {
        let mut system = System::load(&spec).map_err(|e| e.0)?;
        system
            .run(
                &cosim::paper::scenario_assignments(sc),
                &RunOptions {
                    start_time: 0.0,
                    stop_time: sc.stop_time,
                    step: h,
                    output_interval: INTERVAL,
                    step_control: None,
                },
                &mut [&mut CsvFile::new(&csv)],
            )
            .map_err(|e| e.0)
    });
    Ok(Outcome {
        steps: format!("{} steps", summary?.steps),
        wall,
        force: Force::read(&csv)?,
        onset: None,
    })
}

/// Our master under step control at `tolerance`, every input held, the contact onsets
/// and lift-offs located (`--event environment.penetration`).
fn controlled(cfg: &Config, sc: &Scenario, tolerance: f64, dir: &Path) -> Res<Outcome> {
    let csv = dir.join(format!("cosim-controlled-{tolerance:e}.csv"));
    let (wall, summary) = timed(|| -> Res<_> {
        let mut system = System::load(&cosim::paper::held_system(&cfg.dist)).map_err(|e| e.0)?;
        system
            .run(
                &cosim::paper::scenario_assignments(sc),
                &RunOptions {
                    start_time: 0.0,
                    stop_time: sc.stop_time,
                    step: 1e-3,
                    output_interval: INTERVAL,
                    step_control: Some(StepControl {
                        event: Some(Event::parse("environment.penetration").map_err(|e| e.0)?),
                        ..StepControl::new(tolerance)
                    }),
                },
                &mut [&mut CsvFile::new(&csv)],
            )
            .map_err(|e| e.0)
    });
    let s = summary?;
    Ok(Outcome {
        steps: format!(
            "{} steps ({} rejected), {} rollbacks, {} fmi2DoStep calls over the 3 FMUs, {} events located",
            s.steps,
            s.rejected,
            s.rollbacks,
            s.do_steps,
            s.events.len()
        ),
        wall,
        force: Force::read(&csv)?,
        onset: s.events.first().copied(),
    })
}

fn peer(cfg: &Config, sc: &Scenario, master: &str, h: f64, dir: &Path) -> Res<Outcome> {
    let python = cfg.root.join(".venv/bin/python");
    let csv = dir.join(format!("{master}-{h:e}.csv"));
    let output = Command::new(&python)
        .arg(cfg.root.join("benchmarks/accuracy_peers.py"))
        .arg(master)
        .arg(cfg.dist.join("robot-contact.ssp"))
        .arg(sc.name)
        .arg(h.to_string())
        .arg(sc.stop_time.to_string())
        .arg(&csv)
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !output.status.success() {
        return Err(format!(
            "accuracy_peers.py {master} failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr)
        ));
    }
    let text = String::from_utf8_lossy(&output.stdout);
    let f: Vec<f64> = text
        .split_whitespace()
        .filter_map(|x| x.parse().ok())
        .collect();
    let [steps, wall] = f[..] else {
        return Err(format!("accuracy_peers.py {master} printed '{text}'"));
    };
    Ok(Outcome {
        steps: format!("{} steps", steps as u64),
        wall,
        force: Force::read(&csv)?,
        onset: None,
    })
}

pub fn section(cfg: &Config, rows: &mut Vec<Row>) -> Res<()> {
    let sc = scenario(SCENARIO).ok_or("no scenario")?;
    let dir = tempfile::tempdir().map_err(|e| e.to_string())?;
    let (reference_wall, reference) = timed(|| {
        cosim::reference::run(sc, &[], None, &cosim::reference::SETTINGS).map_err(|e| e.0)
    });
    let reference = reference?;
    let column = |name: &str| {
        reference
            .column(name)
            .map(<[f64]>::to_vec)
            .ok_or_else(|| format!("the reference has no {name}"))
    };
    let fx = column("robot.sensor.fx")?;
    // docs/model.md §8's knife edge: a sample within 10 µs after a contact onset or lift-off,
    // which is in contact or not depending on the event instant to the microsecond.
    let (onsets, last_onset) = (
        column("robot.event.onsets")?,
        column("robot.event.lastOnset")?,
    );
    let (lift_offs, last_lift_off) = (
        column("robot.event.liftOffs")?,
        column("robot.event.lastLiftOff")?,
    );
    let edge: Vec<bool> = (0..fx.len())
        .map(|k| {
            let t = reference.time[k];
            let near = |count: &[f64], at: &[f64]| {
                count[k] > 0.0
                    && (0.0..contact_report::convergence::KNIFE_EDGE).contains(&(t - at[k]))
            };
            near(&onsets, &last_onset) || near(&lift_offs, &last_lift_off)
        })
        .collect();
    eprintln!(
        "  reference (tolerance {:e}): {reference_wall:.2} s, fx std {:.6} N",
        cosim::reference::SETTINGS.tolerance,
        std(&fx)
    );
    let held_fine = if cfg.quick { 1e-5 } else { 1e-6 };
    let python = cfg.root.join(".venv/bin/python").is_file();
    let mut runs: Vec<(String, Res<Outcome>)> = vec![
        (
            format!("cosim, inputs held, h = {held_fine:e} s"),
            ours(cfg, sc, held_fine, false, dir.path()),
        ),
        (
            "cosim, inputs held, h = 1e-3 s".to_owned(),
            ours(cfg, sc, 1e-3, false, dir.path()),
        ),
        (
            "cosim, interface models, h = 1e-3 s".to_owned(),
            ours(cfg, sc, 1e-3, true, dir.path()),
        ),
    ];
    if python {
        for (master, label) in [
            ("fmpy", "FMPy simulate_ssp as shipped, models, h = 1e-3 s"),
            (
                "fmpy-settled",
                "FMPy simulate_ssp, start settled, models, h = 1e-3 s",
            ),
            ("libcosim", "libcosim fixed step, models, h = 1e-3 s"),
        ] {
            runs.push((label.to_owned(), peer(cfg, sc, master, 1e-3, dir.path())));
        }
        // ECCO's tolerance is its accuracy knob; each tenfold costs about 7x the steps.
        let tolerances: &[f64] = if cfg.quick {
            &[1e-6]
        } else {
            &[1e-6, 1e-8, 1e-10]
        };
        for &tolerance in tolerances {
            runs.push((
                format!("libcosim ECCO, inputs held, tolerance {tolerance:e}"),
                peer(cfg, sc, "ecco", tolerance, dir.path()),
            ));
        }
    } else {
        eprintln!("  FMPy and libcosim skipped: no .venv (see tests/python/requirements.txt)");
    }
    if python {
        // The FMPy budget: fixed-rigid, 2 s at 1 ms, the whole call.
        let rigid = scenario("fixed-rigid").ok_or("no scenario")?;
        for master in ["fmpy", "fmpy-settled"] {
            let Outcome { steps, wall, .. } = peer(cfg, rigid, master, 1e-3, dir.path())?;
            rows.push(row(
                S,
                format!("fixed-rigid, {master}, models, h = 1e-3 s, 2 s: wall of simulate_ssp"),
                "s",
                Stats::of(vec![wall], 1),
                crate::harness::Budget::at_most(0.5),
                format!("{steps}; the whole call (read_ssd, unzip, instantiate, steps, result array), 1 run"),
            ));
        }
    }
    // Step control's tolerance is its accuracy knob (ECCO's rows above, with the same
    // inputs held, for comparison).
    let tolerances: &[f64] = if cfg.quick {
        &[1e-5]
    } else {
        &[1e-4, 1e-5, 1e-6]
    };
    for &tolerance in tolerances {
        runs.push((
            format!("cosim --step-control, inputs held, tolerance {tolerance:e}"),
            controlled(cfg, sc, tolerance, dir.path()),
        ));
    }
    let first_onset = column("robot.event.firstOnset")?
        .last()
        .copied()
        .ok_or("an empty reference")?;
    for (label, outcome) in runs {
        let Outcome {
            steps,
            wall,
            force,
            onset,
        } = outcome?;
        let (max, off_edge, std_error) = force.errors(&fx, &edge)?;
        let one = |x: f64| Stats::of(vec![x], 1);
        rows.push(row(
            S,
            format!("{SCENARIO}, {label}: wall"),
            "s",
            one(wall),
            None,
            format!("{steps}, 1 run; loading included"),
        ));
        rows.push(row(
            S,
            format!("{SCENARIO}, {label}: max |Δ fx| against the reference"),
            "N",
            one(max),
            None,
            format!("over the {} samples of 1 ms", force.samples.len()),
        ));
        rows.push(row(
            S,
            format!("{SCENARIO}, {label}: max |Δ fx| off the knife edge"),
            "N",
            one(off_edge),
            None,
            format!(
                "leaving out the {} samples taken within 10 µs after an onset or lift-off of the reference (docs/model.md §8)",
                edge.iter().filter(|&&e| e).count()
            ),
        ));
        rows.push(row(
            S,
            format!("{SCENARIO}, {label}: |fx std − reference's|"),
            "N",
            one(std_error),
            None,
            format!("reference fx std {:.6} N", std(&fx)),
        ));
        if let Some(onset) = onset {
            rows.push(row(
                S,
                format!("{SCENARIO}, {label}: |first onset − reference's|"),
                "µs",
                one(1e6 * (onset - first_onset).abs()),
                None,
                format!("reference onset {first_onset:.9} s, this run's {onset:.9} s"),
            ));
        }
    }
    Ok(())
}
