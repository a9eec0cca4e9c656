//! Property tests of the double-S profile: for random feasible requests the limits
//! hold, the end state is reached, the profile is continuous and its position is the
//! integral of its velocity; for random requests shorter than the velocity change
//! needs, planning fails naming v0 or v1.

use contact_physics::double_s::{DoubleS, DoubleSLimits};
use proptest::prelude::*;

/// A request in the book's σ-transformed frame (displacement ≥ 0), plus its sign.
#[derive(Clone, Copy, Debug)]
struct Request {
    limits: DoubleSLimits,
    sigma: f64,
    y0: f64,
    /// Displacement in the transformed frame.
    h: f64,
    /// Velocities in the transformed frame.
    v0: f64,
    v1: f64,
    t_start: f64,
    /// Whether h is at least the book's eq. (3.17) minimum.
    feasible: bool,
}

/// Book eq. (3.17): distance covered by the time-optimal change of velocity v0 → v1,
/// written independently of the crate's planner.
fn minimum_displacement(v0: f64, v1: f64, l: &DoubleSLimits) -> f64 {
    let dv = (v1 - v0).abs();
    let tj = (dv / l.jmax).sqrt().min(l.amax / l.jmax);
    if tj == l.amax / l.jmax {
        0.5 * (v0 + v1) * (tj + dv / l.amax)
    } else {
        tj * (v0 + v1)
    }
}

fn log_uniform(lo_exp: f64, hi_exp: f64) -> impl Strategy<Value = f64> {
    (lo_exp..hi_exp).prop_map(|e| contact_physics::math::powf(10.0, e))
}

/// Velocity as a fraction of vmax: zero half of the time, so that the common
/// rest-to-rest case is well covered.
fn velocity_fraction() -> impl Strategy<Value = f64> {
    prop_oneof![Just(0.0), -1.0f64..=1.0]
}

fn request() -> impl Strategy<Value = Request> {
    (
        (
            log_uniform(-3.0, 1.0),
            log_uniform(-3.0, 1.0),
            log_uniform(-3.0, 2.0),
        ),
        prop_oneof![Just(1.0), Just(-1.0)],
        (velocity_fraction(), velocity_fraction()),
        (-1.0f64..1.0, log_uniform(-4.0, 1.0), 0.05f64..0.95, 0u8..10),
        -5.0f64..5.0,
    )
        .prop_map(
            |((vmax, amax, jmax), sigma, (f0, f1), (y0, extra, short, mode), t_start)| {
                let limits = DoubleSLimits { vmax, amax, jmax };
                let (v0, v1) = (f0 * vmax, f1 * vmax);
                // Distance needed to reach vmax from rest: the natural length scale.
                let scale = vmax * vmax / amax + vmax * amax / jmax;
                let d_min = minimum_displacement(v0, v1, &limits);
                let (h, feasible) = if mode == 0 && d_min > 0.0 {
                    (short * d_min, false)
                } else if mode == 1 {
                    // Exactly the minimum: one transition and no cruise, or y1 = y0.
                    (d_min.max(0.0), true)
                } else {
                    (d_min.max(0.0) + extra * scale, true)
                };
                Request {
                    limits,
                    sigma,
                    y0: y0 * scale,
                    h,
                    v0,
                    v1,
                    t_start,
                    feasible,
                }
            },
        )
}

proptest! {
    // proptest's default of 256 cases; PROPTEST_CASES=… runs more.
    #[test]
    fn feasible_profiles_are_exact_continuous_and_within_limits(r in request()) {
        let Request { limits: l, sigma, y0, h, v0, v1, t_start, feasible } = r;
        let (y1, v0, v1) = (y0 + sigma * h, sigma * v0, sigma * v1);
        let planned = DoubleS::plan(y0, y1, v0, v1, l, t_start);
        if !feasible {
            let e = planned.expect_err("shorter than the velocity change needs");
            prop_assert!(e.parameter == "traj.v0" || e.parameter == "traj.v1", "{e}");
            return Ok(());
        }
        let p = planned.map_err(|e| TestCaseError::fail(e.to_string()))?;
        let duration = p.duration();
        prop_assert!(duration.is_finite() && duration >= 0.0);
        // Relative tolerances, plus the rounding of absolute time at large t.
        let t_round = 1e-14 * (t_start.abs() + duration);
        let pos_tol = 1e-9 * (y0.abs() + y1.abs() + l.vmax * duration) + l.vmax * t_round;
        let vel_tol = 1e-9 * l.vmax + l.amax * t_round;
        let acc_tol = 1e-9 * l.amax + l.jmax * t_round;

        let start = p.eval(t_start);
        prop_assert!((start.position - y0).abs() <= pos_tol);
        prop_assert!((start.velocity - v0).abs() <= vel_tol);
        let end = p.eval(p.t_end());
        prop_assert!((end.position - y1).abs() <= pos_tol, "end {} != {y1}", end.position);
        prop_assert!((end.velocity - v1).abs() <= vel_tol, "end {} != {v1}", end.velocity);
        prop_assert!(end.acceleration.abs() <= acc_tol);

        let within_limits = |t: f64| -> Result<(), TestCaseError> {
            let s = p.eval(t);
            prop_assert!(s.velocity.abs() <= l.vmax * (1.0 + 1e-9), "v({t}) = {}", s.velocity);
            prop_assert!(s.acceleration.abs() <= l.amax * (1.0 + 1e-9), "a({t}) = {}", s.acceleration);
            prop_assert!(s.jerk.abs() <= l.jmax, "j({t}) = {}", s.jerk);
            Ok(())
        };

        // Continuity of y, ẏ and ÿ across every segment boundary, the profile's
        // start and end included.
        let seg = p.segment_times();
        let eps = 1e-9 * duration.max(1e-3);
        let boundaries = [
            0.0,
            seg.tj1,
            seg.ta - seg.tj1,
            seg.ta,
            seg.ta + seg.tv,
            seg.ta + seg.tv + seg.tj2,
            duration - seg.tj2,
            duration,
        ];
        for b in boundaries {
            let t = t_start + b;
            let (t_before, t_after) = (t - eps, t + eps);
            let gap = t_after - t_before;
            let (before, after) = (p.eval(t_before), p.eval(t_after));
            within_limits(t_before)?;
            within_limits(t_after)?;
            prop_assert!(
                (after.position - before.position).abs() <= gap * l.vmax + pos_tol,
                "y jumps by {} at t_start + {b}", after.position - before.position
            );
            prop_assert!(
                (after.velocity - before.velocity).abs() <= gap * l.amax + vel_tol,
                "v jumps by {} at t_start + {b}", after.velocity - before.velocity
            );
            prop_assert!(
                (after.acceleration - before.acceleration).abs() <= gap * l.jmax * (1.0 + 1e-9) + acc_tol,
                "a jumps by {} at t_start + {b}", after.acceleration - before.acceleration
            );
        }

        // Position is the integral of velocity, and velocity of acceleration
        // (trapezoid rule, with its own error bound), before, during and after.
        let span = duration.max(1e-3);
        let n = 4000;
        let t0 = t_start - 0.1 * span;
        let dt = 1.2 * span / n as f64;
        let first = p.eval(t0);
        let (mut prev, mut y_int, mut v_int) = (first, first.position, first.velocity);
        let y_bound = 1.2 * span * dt * dt * l.jmax / 12.0 + 2.0 * pos_tol;
        let v_bound = 2.0 * dt * dt * l.jmax + 1e-9 * l.vmax;
        for i in 1..=n {
            let t = t0 + i as f64 * dt;
            let s = p.eval(t);
            within_limits(t)?;
            y_int += 0.5 * dt * (prev.velocity + s.velocity);
            v_int += 0.5 * dt * (prev.acceleration + s.acceleration);
            prop_assert!((s.position - y_int).abs() <= y_bound, "∫v drifts by {} at {t}", s.position - y_int);
            prop_assert!((s.velocity - v_int).abs() <= v_bound, "∫a drifts by {} at {t}", s.velocity - v_int);
            prev = s;
        }
    }
}
