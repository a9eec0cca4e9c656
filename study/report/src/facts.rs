//! Facts about one run that explain its statistics: when the tip first touches the
//! wall, how much of the run it spends there, how fast it approaches, and so on.

use super::data::{Col, Run};
use super::stats::Stats;
use contact_system::Scenario;
use fmi_values::Value;

/// Tangential tracking counts as settled once |y_D − y| stays below this (m).
pub const SETTLE_TOLERANCE: f64 = 1e-3;

#[derive(Clone, Debug)]
pub struct Facts {
    /// Initial tip position.
    pub start: (f64, f64),
    /// First sample in contact (`environment.inContact`).
    pub first_contact: Option<f64>,
    /// Share of the samples in contact.
    pub contact_fraction: f64,
    /// Number of times contact begins (located by the robot).
    pub onsets: usize,
    /// Largest normal speed before the first contact (or over the whole run).
    pub approach_speed: f64,
    /// Largest penetration x − `wall.x` (m), negative when the wall is never reached.
    pub max_penetration: f64,
    /// Largest normal travel from the start, max x − x(0) (m).
    pub normal_travel: f64,
    /// Tip x and measured fx at the last sample.
    pub end_x: f64,
    pub end_fx: f64,
    /// Time after which |y_D − y| stays below [`SETTLE_TOLERANCE`].
    pub tangential_settle: Option<f64>,
    /// Largest tangential speed of the initial snap to the reference (most negative vy).
    pub snap_speed: f64,
    /// Largest |s| of the passive element (m).
    pub max_compression: f64,
    /// Statistics of the measured fx from the first contact to the end.
    pub fx_after_contact: Option<Stats>,
    /// Mean of the measured fx over the samples in contact.
    pub fx_while_touching: Option<f64>,
}

impl Facts {
    pub fn of(run: &Run) -> Facts {
        let t = &run.time;
        let x = run.col(Col::TipX);
        let y = run.col(Col::TipY);
        let vx = run.col(Col::TipVx);
        let vy = run.col(Col::TipVy);
        let fx = run.col(Col::SensorFx);
        let contact: Vec<bool> = run.col(Col::InContact).iter().map(|&c| c > 0.5).collect();
        let first = contact.iter().position(|&c| c);
        let n = run.len();
        // The robot counts every onset it locates, also those between two samples.
        let onsets = run.col(Col::Onsets).last().map_or(0, |&k| k as usize);
        let before = first.unwrap_or(n);
        let approach_speed = vx[..before.max(1).min(n)]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        let ref_x = run.col(Col::RefX);
        let ref_y = run.col(Col::RefY);
        let max_penetration = x
            .iter()
            .zip(ref_x)
            .map(|(x, w)| x - w)
            .fold(f64::NEG_INFINITY, f64::max);
        let normal_travel = x.iter().copied().fold(f64::NEG_INFINITY, f64::max) - x[0];
        let last_off = ref_y
            .iter()
            .zip(y)
            .rposition(|(r, y)| (r - y).abs() >= SETTLE_TOLERANCE);
        let tangential_settle = match last_off {
            None => Some(t[0]),
            Some(i) if i + 1 < n => Some(t[i + 1]),
            Some(_) => None,
        };
        let touching: Vec<f64> = fx
            .iter()
            .zip(&contact)
            .filter(|(_, c)| **c)
            .map(|(f, _)| *f)
            .collect();
        Facts {
            start: (x[0], y[0]),
            first_contact: first.map(|i| t[i]),
            contact_fraction: touching.len() as f64 / n as f64,
            onsets,
            approach_speed,
            max_penetration,
            normal_travel,
            end_x: x[n - 1],
            end_fx: fx[n - 1],
            tangential_settle,
            snap_speed: vy.iter().copied().fold(f64::INFINITY, f64::min),
            max_compression: run
                .col(Col::PassiveS)
                .iter()
                .fold(0.0, |m: f64, s| m.max(s.abs())),
            fx_after_contact: first.filter(|&i| n - i >= 2).map(|i| Stats::of(&fx[i..])),
            fx_while_touching: (!touching.is_empty())
                .then(|| touching.iter().sum::<f64>() / touching.len() as f64),
        }
    }
}

/// A Real setting of `scenario`, or `default`.
pub fn setting(scenario: &Scenario, component: &str, name: &str, default: f64) -> f64 {
    scenario
        .settings()
        .iter()
        .find(|s| s.component == component && s.name == name)
        .map(|s| match s.value {
            Value::Real(x) => x,
            Value::Integer(i) => i as f64,
            Value::Boolean(b) => f64::from(u8::from(b)),
        })
        .unwrap_or(default)
}

/// The free-space approach speed bound k_NP f_D / (k_NV K̂_env) of the model-based
/// force rate (docs/model.md §4), for `scenario` with desired force `f_d`.
pub fn approach_speed_bound(scenario: &Scenario, f_d: f64) -> f64 {
    let k_np = setting(scenario, "controller", "gain.kNP", 1e7);
    let k_nv = setting(scenario, "controller", "gain.kNV", 1e3);
    let k_env = setting(scenario, "controller", "kEnv", 1e6);
    k_np * f_d / (k_nv * k_env)
}
