//! Runs a fixed-environment scenario monolithically and prints a few statistics
//! (`cargo run --release -p contact-physics --example closed_loop -- KIND STEP STOP [METHOD]`,
//! METHOD one of `held` (the default: sample and hold, as a master without the interface
//! models), `models` (the interface models of docs/model.md §11,
//! as the FMUs with them connected), `located` (one ODE with the contact located, error
//! tolerance 1e-12)).
use contact_physics::controller::ControllerParams;
use contact_physics::double_s::{DoubleS, DoubleSLimits};
use contact_physics::environment::EnvironmentParams;
use contact_physics::plant::{DEFAULT_INITIAL_Q, PlantParams, PlantState, ToolKind, ToolParams};
use contact_physics::system::{Monolithic, SystemParams};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind: i32 = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(0);
    let h: f64 = args.get(2).map(|s| s.parse().unwrap()).unwrap_or(1e-5);
    let stop: f64 = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(2.0);
    let method = args.get(4).map(String::as_str).unwrap_or("held");
    let wall_model: i32 = args.get(5).map(|s| s.parse().unwrap()).unwrap_or(2);
    let plant = PlantParams {
        tool: ToolParams {
            kind: ToolKind::try_from(kind).unwrap(),
            ..ToolParams::default()
        },
        ..PlantParams::default()
    };
    let params = SystemParams {
        plant,
        controller: ControllerParams::default(),
        reference: DoubleS::plan(0.0, 0.45, 0.0, 0.0, DoubleSLimits::default(), 0.0).unwrap(),
        environment: EnvironmentParams {
            model: contact_physics::environment::WallModel::try_from(wall_model).unwrap(),
            ..EnvironmentParams::default()
        },
        max_substep: 1e-5,
        tolerance: 1e-10,
        min_dwell: 1e-5,
    };
    let mut sys = Monolithic::new(params, PlantState::at_rest(DEFAULT_INITIAL_Q));
    let started = std::time::Instant::now();
    let n = (stop / h).round() as usize;
    let every = ((1e-3 / h).round() as usize).max(1);
    let (mut xs, mut fs, mut t1) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=n {
        let s = sys.signals();
        if i % every == 0 {
            xs.push(s.tip.x);
            fs.push(s.sensor.x);
            t1.push(s.control.tau.x);
        }
        if i < n {
            match method {
                "models" => {
                    sys.step_with_models(h).unwrap();
                }
                "located" => sys
                    .step_located(
                        h,
                        &contact_physics::dopri5::Settings {
                            tolerance: 1e-12,
                            max_step: f64::INFINITY,
                            min_dwell: 1e-6,
                            max_steps: contact_physics::dopri5::MAX_STEPS,
                        },
                    )
                    .unwrap(),
                _ => {
                    sys.step_sample_and_hold(h);
                }
            }
        }
    }
    let stat = |v: &[f64]| {
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
        (
            v.iter().cloned().fold(f64::MIN, f64::max),
            v.iter().cloned().fold(f64::MAX, f64::min),
            mean,
            var.sqrt(),
        )
    };
    println!("tip.x {:?}", stat(&xs));
    println!("fx    {:?}", stat(&fs));
    println!("tau1  {:?}", stat(&t1));
    println!("final x {} fx {}", xs.last().unwrap(), fs.last().unwrap());
    println!(
        "{:.3} s; internal steps {:?}; events {:?}",
        started.elapsed().as_secs_f64(),
        sys.counters,
        sys.events
    );
}
