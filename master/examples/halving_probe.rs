//! Probe: which held coupling makes the sampled impact peaks depend on h.
use contact_physics::controller::ControllerInputs;
use contact_physics::plant::{PlantInputs, PlantState};
use contact_physics::system::{Monolithic, SystemParams};
use cosim::system::Assignment;
use nalgebra::Vector2;

#[derive(Clone, Copy, PartialEq)]
enum Mode { Hold, Cont, CtrlHeld, EnvHeld }

fn forces(p: &SystemParams, t: f64, st: &PlantState) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
    let tip = p.plant.tip_position(st);
    let tv = p.plant.tip_velocity(st);
    let c = p.environment.contact(t, tip, tv);
    let sensor = p.plant.sensor_force(st, c.force);
    let r = p.reference.eval(t);
    let u = p.controller.control(&ControllerInputs { q: st.q, qd: st.qd, force: sensor, ref_y: r.position, ref_vy: r.velocity, ref_ay: r.acceleration, measured_force_rate: 0.0 });
    (c.force, sensor, u.tau)
}

fn disp(s: &PlantState, r: &PlantState, h: f64) -> PlantState {
    PlantState { q: s.q + r.q * h, qd: s.qd + r.qd * h, s: s.s + r.s * h, sd: s.sd + r.sd * h }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let sc = fmu_packer::system::scenario(&a[1]).unwrap();
    let h: f64 = a[2].parse().unwrap();
    let mode = match a[3].as_str() { "hold" => Mode::Hold, "cont" => Mode::Cont, "ctrl" => Mode::CtrlHeld, _ => Mode::EnvHeld };
    let stop: f64 = a.get(4).map(|s| s.parse().unwrap()).unwrap_or(2.0);
    let mut sys: Monolithic = cosim::monolithic::system(&Assignment::of_scenario(sc)).unwrap();
    let p = sys.params;
    let n = (stop / h).round() as usize;
    let every = (1e-3 / h).round() as usize;
    let (mut fmax, mut fmin, mut tmax, mut tmin) = (f64::MIN, f64::MAX, f64::MIN, f64::MAX);
    let mut peak = (0.0, f64::MIN);
    for i in 0..=n {
        let t = i as f64 * h;
        let (_, sensor, tau) = forces(&p, t, &sys.state);
        if sensor.x > peak.1 { peak = (t, sensor.x); }
        if i % every == 0 {
            fmax = fmax.max(sensor.x); fmin = fmin.min(sensor.x);
            tmax = tmax.max(tau.x); tmin = tmin.min(tau.x);
        }
        if i == n { break; }
        match mode {
            Mode::Hold => { sys.step_sample_and_hold(h); }
            Mode::Cont => { sys.step_continuous(h); }
            _ => {
                let (f0, _, tau0) = forces(&p, t, &sys.state);
                let rate = |tt: f64, s: &PlantState| {
                    let (f, _, tau) = forces(&p, tt, s);
                    let inputs = if mode == Mode::CtrlHeld { PlantInputs { tau: tau0, contact: f, tau_dist: Vector2::zeros() } } else { PlantInputs { tau, contact: f0, tau_dist: Vector2::zeros() } };
                    let (qdd, sdd) = p.plant.accelerations(s, &inputs);
                    PlantState { q: s.qd, qd: qdd, s: if p.plant.tool.kind.is_compliant() { s.sd } else { 0.0 }, sd: if p.plant.tool.kind.is_compliant() { sdd } else { 0.0 } }
                };
                let s0 = sys.state;
                let k1 = rate(t, &s0);
                let k2 = rate(t + h / 2.0, &disp(&s0,&k1, h / 2.0));
                let k3 = rate(t + h / 2.0, &disp(&s0,&k2, h / 2.0));
                let k4 = rate(t + h, &disp(&s0,&k3, h));
                let mut s = s0;
                s.q += (k1.q + 2.0 * (k2.q + k3.q) + k4.q) * (h / 6.0);
                s.qd += (k1.qd + 2.0 * (k2.qd + k3.qd) + k4.qd) * (h / 6.0);
                s.s += (k1.s + 2.0 * (k2.s + k3.s) + k4.s) * (h / 6.0);
                s.sd += (k1.sd + 2.0 * (k2.sd + k3.sd) + k4.sd) * (h / 6.0);
                sys.state = s;
                sys.time += h;
            }
        }
    }
    println!("{} h={h:e} {}: sampled fx max {fmax:.6} min {fmin:.6} | tau1 max {tmax:.6} min {tmin:.6} | true peak {:.6} at {:.6}", a[1], a[3], peak.1, peak.0);
}
