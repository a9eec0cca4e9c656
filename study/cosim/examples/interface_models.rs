//! One scenario in-process (no FMI), three ways, with the statistics that the report's
//! tables take and what each run cost:
//!
//! ```text
//! cargo run --release -p cosim --example interface_models -- SCENARIO [H] [METHOD...]
//! ```
//! METHOD: `held` (sample and hold at H, as a master without the interface models),
//! `models` (the interface models of docs/model.md §11 at H, as the FMUs with them connected),
//! `located:TOL:DWELL` (one ODE, every contact event located, error tolerance TOL,
//! dwell DWELL; docs/model.md §8's reference). Default: held models located:1e-12:1e-6.

use contact_physics::dopri5::Settings;
use contact_physics::system::{Monolithic, Signals};
use contact_system::scenario;
use std::time::Instant;

/// One signal of the loop's state, by its accessor.
type Signal = fn(&Signals) -> f64;

fn stats(v: &[f64]) -> (f64, f64, f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    (max, min, mean, var.sqrt())
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args
        .first()
        .expect("usage: interface_models SCENARIO [H] [METHOD...]");
    let s = scenario(name).unwrap_or_else(|| panic!("unknown scenario {name}"));
    let h: f64 = args.get(1).map_or(1e-3, |x| x.parse().expect("a step"));
    let methods: Vec<String> = if args.len() > 2 {
        args[2..].to_vec()
    } else {
        ["held", "models", "located:1e-12:1e-6"]
            .map(String::from)
            .to_vec()
    };
    let assignments = cosim::paper::scenario_assignments(s);
    for method in methods {
        let mut sys: Monolithic = cosim::monolithic::system(&assignments).unwrap();
        let per_sample = ((1e-3 / h).round() as usize).max(1);
        let steps = (s.stop_time / h).round() as usize;
        let mut rows: Vec<Signals> = Vec::new();
        let started = Instant::now();
        let parts: Vec<&str> = method.split(':').collect();
        let located = parts[0] == "located";
        let settings = Settings {
            tolerance: parts.get(1).map_or(1e-12, |x| x.parse().unwrap()),
            max_step: f64::INFINITY,
            min_dwell: parts.get(2).map_or(1e-6, |x| x.parse().unwrap()),
            max_steps: contact_physics::dopri5::MAX_STEPS,
        };
        let step = if located { 1e-3 } else { h };
        let n = if located {
            (s.stop_time / 1e-3).round() as usize
        } else {
            steps
        };
        for k in 0..=n {
            if located || k % per_sample == 0 {
                rows.push(sys.signals());
            }
            if k == n {
                break;
            }
            match parts[0] {
                "held" => {
                    sys.step_sample_and_hold(step);
                }
                "models" => {
                    sys.step_with_models(step).unwrap();
                }
                "located" => sys.step_located(step, &settings).unwrap(),
                other => panic!("unknown method {other}"),
            }
        }
        let wall = started.elapsed().as_secs_f64();
        let col = |f: &dyn Fn(&Signals) -> f64| rows.iter().map(f).collect::<Vec<f64>>();
        println!(
            "== {name} {method} (h = {h}): {wall:.3} s, {:?}, onsets {} first {:?}",
            sys.counters, sys.events.onsets, sys.events.first_onset
        );
        let signals: [(&str, Signal); 8] = [
            ("tip.x", |s| s.tip.x),
            ("tip.y", |s| s.tip.y),
            ("tip.vx", |s| s.tip_velocity.x),
            ("tip.vy", |s| s.tip_velocity.y),
            ("sensor.fx", |s| s.sensor.x),
            ("sensor.fy", |s| s.sensor.y),
            ("tau1", |s| s.control.tau.x),
            ("tau2", |s| s.control.tau.y),
        ];
        for (label, f) in &signals {
            let (max, min, mean, std) = stats(&col(f));
            println!(
                "  {label:<10} max {max:>14.7e} min {min:>14.7e} mean {mean:>14.7e} std {std:>14.7e}"
            );
        }
    }
}
