//! Seven-segment jerk-limited ("double S") position profile, docs/model.md §5.
//!
//! Follows Biagiotti & Melchiorri, *Trajectory Planning for Automatic Machines and
//! Robots*, §3.4: an acceleration phase (jerk +j, 0, −j), a cruise at the reached
//! velocity `vlim`, and a deceleration phase (jerk −j, 0, +j), evaluated with the
//! book's piecewise-cubic formulas; the deceleration phase is written from the end,
//! so the end state is exact by construction. Displacements in −y use the book's σ
//! transform (§3.4.2) with symmetric limits.
//!
//! Where vmax is not reached, the book shrinks `amax` by a factor γ until its closed
//! form applies, which leaves a slower profile whose peak acceleration depends on γ.
//! This module instead solves for `vlim` directly: the distance covered by the two
//! velocity transitions is strictly increasing in `vlim` on [max(0, v0, v1), vmax],
//! so bisection finds it to the last bit, each phase is the time-optimal jerk-limited
//! change of velocity, and every limit holds. Where the book falls back to a single
//! deceleration phase (its Ta < 0 branch, v0 large), this rises above `v0` first and
//! then brakes at full deceleration, which is feasible and faster.

use std::fmt;

/// Why a profile cannot be planned, named after the controller FMU's parameter so
/// that the FMU can report it to the user verbatim.
#[derive(Debug, Clone, PartialEq)]
pub struct TrajectoryError {
    /// The controller FMU's parameter that breaks the rule, e.g. `traj.vmax`.
    pub parameter: &'static str,
    /// The offending value as the user gave it.
    pub value: f64,
    /// What the value must satisfy.
    pub rule: String,
}

impl fmt::Display for TrajectoryError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.parameter, self.value, self.rule)
    }
}

impl std::error::Error for TrajectoryError {}

/// Symmetric kinematic limits of the profile (the book's vmin = −vmax etc.).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleSLimits {
    /// Largest speed |ẏ| (m/s).
    pub vmax: f64,
    /// Largest acceleration |ÿ| (m/s²).
    pub amax: f64,
    /// Largest jerk |y⃛| (m/s³).
    pub jmax: f64,
}

impl Default for DoubleSLimits {
    /// docs/model.md §5 defaults, so a default controller plans the paper's profile.
    fn default() -> Self {
        Self {
            vmax: 0.04,
            amax: 0.01,
            jmax: 0.005,
        }
    }
}

impl DoubleSLimits {
    /// Checks that every limit is finite and positive, because a zero or infinite
    /// limit makes the segment durations 0/0 or ∞.
    pub fn validate(&self) -> Result<(), TrajectoryError> {
        for (parameter, value) in [
            ("traj.vmax", self.vmax),
            ("traj.amax", self.amax),
            ("traj.jmax", self.jmax),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(TrajectoryError {
                    parameter,
                    value,
                    rule: "must be finite and > 0".to_owned(),
                });
            }
        }
        Ok(())
    }
}

/// Position and its first three time derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Sample {
    /// y (m).
    pub position: f64,
    /// ẏ (m/s).
    pub velocity: f64,
    /// ÿ (m/s²).
    pub acceleration: f64,
    /// y⃛ (m/s³).
    pub jerk: f64,
}

/// Segment durations and reached extremes of a planned profile (the book's notation).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SegmentTimes {
    /// Jerk ramp of the acceleration phase (s).
    pub tj1: f64,
    /// Whole acceleration phase, both ramps included (s).
    pub ta: f64,
    /// Cruise at `vlim` (s).
    pub tv: f64,
    /// Jerk ramp of the deceleration phase (s).
    pub tj2: f64,
    /// Whole deceleration phase, both ramps included (s).
    pub td: f64,
    /// Cruise velocity actually reached, signed in y (m/s).
    pub vlim: f64,
    /// Acceleration reached in the acceleration phase, signed in y (m/s²).
    pub alim_a: f64,
    /// Acceleration reached in the deceleration phase, signed in y (m/s²): opposite
    /// to `vlim` in sign, as the book's `alim_d`.
    pub alim_d: f64,
}

/// A planned double-S profile: plain numbers only, so it is `Copy` and evaluating it
/// never allocates.
///
/// All fields but `t_start` and `sigma` live in the σ-transformed frame, where the
/// displacement is ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DoubleS {
    t_start: f64,
    sigma: f64,
    q0: f64,
    q1: f64,
    v0: f64,
    v1: f64,
    jmax: f64,
    tj1: f64,
    ta: f64,
    tv: f64,
    tj2: f64,
    td: f64,
    vlim: f64,
    alim_a: f64,
    /// ≤ 0, as the book's `alim_d`.
    alim_d: f64,
    duration: f64,
}

/// One time-optimal jerk-limited change of velocity (the acceleration or the
/// deceleration phase), by its magnitude.
#[derive(Clone, Copy, Debug)]
struct Transition {
    tj: f64,
    duration: f64,
    alim: f64,
}

impl Transition {
    /// As in the book's §3.4.1: amax is reached only if the jerk ramps alone would
    /// overshoot it.
    fn new(dv: f64, amax: f64, jmax: f64) -> Self {
        if dv * jmax < amax * amax {
            let tj = (dv / jmax).sqrt();
            Self {
                tj,
                duration: 2.0 * tj,
                alim: jmax * tj,
            }
        } else {
            let tj = amax / jmax;
            Self {
                tj,
                duration: tj + dv / amax,
                alim: amax,
            }
        }
    }
}

/// Both transitions for a cruise velocity `vlim` and the distance they cover; the
/// profile's phases are symmetric in time, so each covers its mean velocity times
/// its duration.
fn transitions(
    vlim: f64,
    v0: f64,
    v1: f64,
    limits: &DoubleSLimits,
) -> (Transition, Transition, f64) {
    let acc = Transition::new(vlim - v0, limits.amax, limits.jmax);
    let dec = Transition::new(vlim - v1, limits.amax, limits.jmax);
    let distance = 0.5 * (v0 + vlim) * acc.duration + 0.5 * (vlim + v1) * dec.duration;
    (acc, dec, distance)
}

impl DoubleS {
    /// Plans the profile from (y0, v0) at `t_start` to (y1, v1), or says which
    /// parameter makes it impossible; the request is never silently clamped.
    ///
    /// |v0| and |v1| must not exceed `vmax`, and |y1 − y0| must be at least the
    /// distance needed to change the velocity from v0 to v1 (book eq. 3.17).
    /// For y1 = y0 the direction giving the shorter feasible profile is used, so
    /// y1 = y0 with v0 = v1 is a zero-length profile.
    pub fn plan(
        y0: f64,
        y1: f64,
        v0: f64,
        v1: f64,
        limits: DoubleSLimits,
        t_start: f64,
    ) -> Result<Self, TrajectoryError> {
        limits.validate()?;
        let finite = |parameter: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(TrajectoryError {
                    parameter,
                    value,
                    rule: "must be finite".to_owned(),
                })
            }
        };
        finite("traj.y0", y0)?;
        finite("traj.y1", y1)?;
        finite("traj.tStart", t_start)?;
        for (parameter, value) in [("traj.v0", v0), ("traj.v1", v1)] {
            if value.is_nan() || value.abs() > limits.vmax {
                return Err(TrajectoryError {
                    parameter,
                    value,
                    rule: format!("must be finite with |value| <= traj.vmax = {}", limits.vmax),
                });
            }
        }
        let displacement = y1 - y0;
        if !displacement.is_finite() {
            return Err(TrajectoryError {
                parameter: "traj.y1",
                value: y1,
                rule: format!("y1 − y0 must be finite (y0 = {y0})"),
            });
        }
        let profile = if displacement > 0.0 {
            Self::plan_directed(1.0, y0, y1, v0, v1, &limits, t_start)?
        } else if displacement < 0.0 {
            Self::plan_directed(-1.0, y0, y1, v0, v1, &limits, t_start)?
        } else {
            let forward = Self::plan_directed(1.0, y0, y1, v0, v1, &limits, t_start);
            let backward = Self::plan_directed(-1.0, y0, y1, v0, v1, &limits, t_start);
            match (forward, backward) {
                (Ok(f), Ok(b)) if b.duration < f.duration => b,
                (Ok(f), _) => f,
                (Err(_), Ok(b)) => b,
                (Err(e), Err(_)) => return Err(e),
            }
        };
        if !(t_start + profile.duration).is_finite() {
            return Err(TrajectoryError {
                parameter: "traj.y1",
                value: y1,
                rule: format!(
                    "the profile's duration {} s overflows: the displacement is too long for the limits",
                    profile.duration
                ),
            });
        }
        Ok(profile)
    }

    /// Plans in the frame scaled by `sigma` = ±1, where the displacement is ≥ 0.
    fn plan_directed(
        sigma: f64,
        y0: f64,
        y1: f64,
        v0_user: f64,
        v1_user: f64,
        limits: &DoubleSLimits,
        t_start: f64,
    ) -> Result<Self, TrajectoryError> {
        let (q0, q1, v0, v1) = (sigma * y0, sigma * y1, sigma * v0_user, sigma * v1_user);
        let h = q1 - q0;
        // A positive displacement needs a positive velocity somewhere, and vlim is
        // the largest velocity of the profile; on [lowest, vmax] the transitions'
        // distance is strictly increasing in vlim.
        let lowest = v0.max(v1).max(0.0);
        let (acc_lo, dec_lo, dist_lo) = transitions(lowest, v0, v1, limits);
        let rounding = 1e-12 * (h + limits.vmax * (acc_lo.duration + dec_lo.duration));
        if dist_lo > h + rounding {
            let (parameter, value) = if v0 >= v1 {
                ("traj.v0", v0_user)
            } else {
                ("traj.v1", v1_user)
            };
            return Err(TrajectoryError {
                parameter,
                value,
                rule: format!(
                    "|y1 − y0| = {} m is shorter than the {} m needed to change the velocity \
                     from v0 = {} m/s to v1 = {} m/s within traj.amax and traj.jmax",
                    h.abs(),
                    dist_lo,
                    v0_user,
                    v1_user
                ),
            });
        }
        let (acc_hi, dec_hi, dist_hi) = transitions(limits.vmax, v0, v1, limits);
        let (vlim, acc, dec, tv) = if dist_hi <= h {
            // The book's case 1: vmax is reached and the rest is cruise.
            (limits.vmax, acc_hi, dec_hi, (h - dist_hi) / limits.vmax)
        } else if dist_lo >= h {
            (lowest, acc_lo, dec_lo, 0.0)
        } else {
            // Tv = 0: find the vlim whose transitions cover h exactly.
            let (mut lo, mut hi) = (lowest, limits.vmax);
            let (mut err_lo, mut err_hi) = (h - dist_lo, dist_hi - h);
            for _ in 0..200 {
                let mid = lo + 0.5 * (hi - lo);
                if mid <= lo || mid >= hi {
                    break;
                }
                let dist = transitions(mid, v0, v1, limits).2;
                if dist < h {
                    lo = mid;
                    err_lo = h - dist;
                } else {
                    hi = mid;
                    err_hi = dist - h;
                }
            }
            let vlim = if err_lo <= err_hi { lo } else { hi };
            let (acc, dec, _) = transitions(vlim, v0, v1, limits);
            (vlim, acc, dec, 0.0)
        };
        Ok(Self {
            t_start,
            sigma,
            q0,
            q1,
            v0,
            v1,
            jmax: limits.jmax,
            tj1: acc.tj,
            ta: acc.duration,
            tv,
            tj2: dec.tj,
            td: dec.duration,
            vlim,
            alim_a: acc.alim,
            alim_d: -dec.alim,
            duration: acc.duration + tv + dec.duration,
        })
    }

    /// Samples the profile at absolute time `t`.
    ///
    /// Outside [t_start, t_start + duration] the reference moves at constant velocity
    /// (v0 before, v1 after), so position stays the integral of velocity everywhere;
    /// with v0 = 0 (resp. v1 = 0) this holds y0 (resp. y1).
    pub fn eval(&self, t: f64) -> Sample {
        let tau = t - self.t_start;
        let j = self.jmax;
        let (q, v, a, jerk) = if tau < 0.0 {
            let q = if self.v0 == 0.0 {
                self.q0
            } else {
                self.q0 + self.v0 * tau
            };
            (q, self.v0, 0.0, 0.0)
        } else if tau < self.ta {
            if tau < self.tj1 {
                let t2 = tau * tau;
                (
                    self.q0 + self.v0 * tau + j * t2 * tau / 6.0,
                    self.v0 + 0.5 * j * t2,
                    j * tau,
                    j,
                )
            } else if tau < self.ta - self.tj1 {
                let a = self.alim_a;
                (
                    self.q0
                        + self.v0 * tau
                        + a / 6.0 * (3.0 * tau * tau - 3.0 * self.tj1 * tau + self.tj1 * self.tj1),
                    self.v0 + a * (tau - 0.5 * self.tj1),
                    a,
                    0.0,
                )
            } else {
                let r = self.ta - tau;
                (
                    self.q0 + 0.5 * (self.vlim + self.v0) * self.ta - self.vlim * r
                        + j * r * r * r / 6.0,
                    self.vlim - 0.5 * j * r * r,
                    j * r,
                    -j,
                )
            }
        } else if tau < self.ta + self.tv {
            (
                self.q0 + 0.5 * (self.vlim + self.v0) * self.ta + self.vlim * (tau - self.ta),
                self.vlim,
                0.0,
                0.0,
            )
        } else if tau < self.duration {
            let s = tau - (self.duration - self.td);
            let base = self.q1 - 0.5 * (self.vlim + self.v1) * self.td + self.vlim * s;
            if s < self.tj2 {
                (
                    base - j * s * s * s / 6.0,
                    self.vlim - 0.5 * j * s * s,
                    -j * s,
                    -j,
                )
            } else if s < self.td - self.tj2 {
                let a = self.alim_d;
                (
                    base + a / 6.0 * (3.0 * s * s - 3.0 * self.tj2 * s + self.tj2 * self.tj2),
                    self.vlim + a * (s - 0.5 * self.tj2),
                    a,
                    0.0,
                )
            } else {
                let r = self.duration - tau;
                (
                    self.q1 - self.v1 * r - j * r * r * r / 6.0,
                    self.v1 + 0.5 * j * r * r,
                    -j * r,
                    j,
                )
            }
        } else {
            let q = if self.v1 == 0.0 {
                self.q1
            } else {
                self.q1 + self.v1 * (tau - self.duration)
            };
            (q, self.v1, 0.0, 0.0)
        };
        let s = self.sigma;
        Sample {
            position: s * q,
            velocity: s * v,
            acceleration: s * a,
            jerk: s * jerk,
        }
    }

    /// Total duration Ta + Tv + Td (s); zero for a zero-length profile.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Absolute time at which the profile leaves (y0, v0) (s).
    pub fn t_start(&self) -> f64 {
        self.t_start
    }

    /// Absolute time at which the profile reaches (y1, v1) (s).
    pub fn t_end(&self) -> f64 {
        self.t_start + self.duration
    }

    /// Segment durations and reached extremes, signed in the user's y direction.
    pub fn segment_times(&self) -> SegmentTimes {
        SegmentTimes {
            tj1: self.tj1,
            ta: self.ta,
            tv: self.tv,
            tj2: self.tj2,
            td: self.td,
            vlim: self.sigma * self.vlim,
            alim_a: self.sigma * self.alim_a,
            alim_d: self.sigma * self.alim_d,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DEFAULTS: DoubleSLimits = DoubleSLimits {
        vmax: 0.04,
        amax: 0.01,
        jmax: 0.005,
    };

    fn close(actual: f64, expected: f64, tol: f64) -> bool {
        (actual - expected).abs() <= tol
    }

    #[track_caller]
    fn assert_close(actual: f64, expected: f64, tol: f64, what: &str) {
        assert!(
            close(actual, expected, tol),
            "{what}: {actual} != {expected} (tol {tol})"
        );
    }

    /// docs/model.md §5 reference values as printed (12 decimals): (t, y, ẏ, ÿ).
    const TABLE: [(f64, f64, f64, f64); 6] = [
        (1.0, 0.000833333333, 0.0025, 0.005),
        (4.0, 0.046666666667, 0.03, 0.01),
        (5.5, 0.100104166667, 0.039375, 0.0025),
        (8.0, 0.2, 0.04, 0.0),
        (12.0, 0.3596484375, 0.03859375, -0.00375),
        (17.0, 0.449986979167, 0.00015625, -0.00125),
    ];

    #[test]
    fn model_table_defaults() {
        let p = DoubleS::plan(0.0, 0.45, 0.0, 0.0, DEFAULTS, 0.0).unwrap();
        let s = p.segment_times();
        assert_close(s.tj1, 2.0, 1e-12, "Tj1");
        assert_close(s.tj2, 2.0, 1e-12, "Tj2");
        assert_close(s.ta, 6.0, 1e-12, "Ta");
        assert_close(s.td, 6.0, 1e-12, "Td");
        assert_close(s.tv, 5.25, 1e-12, "Tv");
        assert_close(p.duration(), 17.25, 1e-12, "T");
        assert_eq!((s.vlim, s.alim_a, s.alim_d), (0.04, 0.01, -0.01));
        for (t, y, v, a) in TABLE {
            let e = p.eval(t);
            assert_close(e.position, y, 1e-12, &format!("y({t})"));
            assert_close(e.velocity, v, 1e-12, &format!("v({t})"));
            assert_close(e.acceleration, a, 1e-12, &format!("a({t})"));
        }
        // Segments are half-open: at t_start the first jerk ramp has begun.
        assert_eq!(
            p.eval(0.0),
            Sample {
                jerk: 0.005,
                ..Sample::default()
            }
        );
        assert_eq!(p.eval(-3.0), Sample::default());
        let end = p.eval(17.25);
        assert_eq!(
            (end.position, end.velocity, end.acceleration),
            (0.45, 0.0, 0.0)
        );
        assert_eq!(p.eval(100.0).position, 0.45);
    }

    #[test]
    fn t_start_shifts_the_profile() {
        let p = DoubleS::plan(0.0, 0.45, 0.0, 0.0, DEFAULTS, 2.5).unwrap();
        assert_eq!(p.t_start(), 2.5);
        assert_close(p.t_end(), 19.75, 1e-12, "t_end");
        for (t, y, v, a) in TABLE {
            let e = p.eval(t + 2.5);
            assert_close(e.position, y, 1e-12, "y");
            assert_close(e.velocity, v, 1e-12, "v");
            assert_close(e.acceleration, a, 1e-12, "a");
        }
        assert_eq!(p.eval(2.0).position, 0.0);
    }

    #[test]
    fn negative_displacement_mirrors_the_table() {
        let p = DoubleS::plan(0.45, 0.0, 0.0, 0.0, DEFAULTS, 0.0).unwrap();
        let s = p.segment_times();
        assert_close(p.duration(), 17.25, 1e-12, "T");
        assert_eq!((s.vlim, s.alim_a, s.alim_d), (-0.04, -0.01, 0.01));
        for (t, y, v, a) in TABLE {
            let e = p.eval(t);
            assert_close(e.position, 0.45 - y, 1e-12, "y");
            assert_close(e.velocity, -v, 1e-12, "v");
            assert_close(e.acceleration, -a, 1e-12, "a");
        }
        assert!(p.eval(1.0).jerk < 0.0);
        assert_eq!(p.eval(20.0).position, 0.0);
    }

    /// The book's case 2 closed form (Tv = 0, amax reached on both sides), to
    /// compare the bisection against.
    fn book_case_2(h: f64, v0: f64, v1: f64, l: DoubleSLimits) -> (f64, f64, f64) {
        let (a, j) = (l.amax, l.jmax);
        let tj = a / j;
        let delta = a.powi(4) / (j * j)
            + 2.0 * (v0 * v0 + v1 * v1)
            + a * (4.0 * h - 2.0 * a / j * (v0 + v1));
        let ta = (a * a / j - 2.0 * v0 + delta.sqrt()) / (2.0 * a);
        let td = (a * a / j - 2.0 * v1 + delta.sqrt()) / (2.0 * a);
        (tj, ta, td)
    }

    #[test]
    fn vmax_not_reached_matches_the_books_closed_form() {
        let p = DoubleS::plan(0.0, 0.1, 0.0, 0.0, DEFAULTS, 0.0).unwrap();
        let s = p.segment_times();
        let (tj, ta, td) = book_case_2(0.1, 0.0, 0.0, DEFAULTS);
        assert!(ta > 2.0 * tj, "the example must reach amax");
        assert_close(s.tj1, tj, 1e-12, "Tj1");
        assert_close(s.ta, ta, 1e-12, "Ta");
        assert_close(s.td, td, 1e-12, "Td");
        assert_eq!(s.tv, 0.0);
        assert_eq!(s.alim_a, 0.01);
        assert!(s.vlim < 0.04);
        assert_close(s.vlim, 0.01 * (ta - tj), 1e-14, "vlim");
        let end = p.eval(p.t_end());
        assert_eq!((end.position, end.velocity), (0.1, 0.0));
        let mid = p.eval(0.5 * p.duration());
        assert_close(mid.position, 0.05, 1e-14, "symmetric midpoint");
        assert_close(mid.velocity, s.vlim, 1e-14, "midpoint velocity");
    }

    #[test]
    fn book_examples_with_nonzero_v0() {
        let limits = DoubleSLimits {
            vmax: 5.0,
            amax: 10.0,
            jmax: 30.0,
        };
        // Example 3.9: vmax reached.
        let p = DoubleS::plan(0.0, 10.0, 1.0, 0.0, limits, 0.0).unwrap();
        let s = p.segment_times();
        assert_close(s.ta, 0.7333, 1e-4, "Ta");
        assert_close(s.tv, 1.1433, 1e-4, "Tv");
        assert_close(s.td, 0.8333, 1e-4, "Td");
        assert_close(s.tj1, 1.0 / 3.0, 1e-15, "Tj1");
        assert_close(s.tj2, 1.0 / 3.0, 1e-15, "Tj2");
        assert_close(s.tv, 2.0 - 0.5 * s.ta * 1.2 - 0.5 * s.td, 1e-14, "book Tv");
        // Example 3.10: vmax not reached, amax reached.
        let limits = DoubleSLimits {
            vmax: 10.0,
            ..limits
        };
        let p = DoubleS::plan(0.0, 10.0, 1.0, 0.0, limits, 0.0).unwrap();
        let s = p.segment_times();
        let (tj, ta, td) = book_case_2(10.0, 1.0, 0.0, limits);
        assert_close(s.ta, ta, 1e-12, "Ta");
        assert_close(s.td, td, 1e-12, "Td");
        assert_close(s.tj1, tj, 1e-15, "Tj1");
        assert_close(s.ta, 1.0747, 1e-4, "Ta printed");
        assert_close(s.td, 1.1747, 1e-4, "Td printed");
        assert_close(s.vlim, 8.4136, 1e-4, "vlim printed");
        assert_eq!(s.tv, 0.0);
        let start = p.eval(0.0);
        assert_eq!((start.position, start.velocity), (0.0, 1.0));
        let end = p.eval(p.t_end());
        assert_eq!((end.position, end.velocity), (10.0, 0.0));
    }

    #[test]
    fn large_v0_rises_before_braking_instead_of_the_books_single_phase() {
        // The book's single-phase example (v0 = 7.5) yields Td = 2.6667 s with a
        // gentle deceleration; rising to vlim first and braking at amax is faster.
        let limits = DoubleSLimits {
            vmax: 10.0,
            amax: 10.0,
            jmax: 30.0,
        };
        let p = DoubleS::plan(0.0, 10.0, 7.5, 0.0, limits, 0.0).unwrap();
        let s = p.segment_times();
        assert!(p.duration() < 2.0, "{}", p.duration());
        assert!(s.vlim > 7.5 && s.vlim < 10.0);
        assert_eq!(s.alim_d, -10.0);
        assert!(s.alim_a < 10.0);
        let end = p.eval(p.t_end());
        assert_eq!((end.position, end.velocity), (10.0, 0.0));
        let before = p.eval(p.t_end() - 1e-12);
        assert_close(before.position, 10.0, 1e-11, "continuous at the end");
    }

    #[test]
    fn amax_not_reached_but_vmax_reached() {
        let limits = DoubleSLimits {
            vmax: 0.01,
            ..DEFAULTS
        };
        let p = DoubleS::plan(0.0, 0.45, 0.0, 0.0, limits, 0.0).unwrap();
        let s = p.segment_times();
        let tj = 2f64.sqrt();
        assert_close(s.tj1, tj, 1e-15, "Tj1");
        assert_close(s.ta, 2.0 * tj, 1e-15, "Ta");
        assert_close(s.td, 2.0 * tj, 1e-15, "Td");
        assert_close(s.tv, 45.0 - 2.0 * tj, 1e-12, "Tv");
        assert_eq!(s.vlim, 0.01);
        assert_close(s.alim_a, 0.005 * tj, 1e-15, "alim_a");
        assert!(s.alim_a < 0.01);
        let peak = p.eval(tj);
        assert_close(peak.acceleration, s.alim_a, 1e-15, "peak acceleration");
        assert_close(peak.velocity, 0.005, 1e-15, "velocity at the peak");
    }

    #[test]
    fn neither_vmax_nor_amax_reached() {
        let h = 0.001;
        let p = DoubleS::plan(0.0, h, 0.0, 0.0, DEFAULTS, 0.0).unwrap();
        let s = p.segment_times();
        // Four jerk ramps of Tj: h = 2 jmax Tj³.
        let tj = crate::math::cbrt(h / (2.0 * DEFAULTS.jmax));
        assert_close(s.tj1, tj, 1e-12, "Tj1");
        assert_close(s.tj2, tj, 1e-12, "Tj2");
        assert_close(s.ta, 2.0 * tj, 1e-12, "Ta");
        assert_close(s.td, 2.0 * tj, 1e-12, "Td");
        assert_eq!(s.tv, 0.0);
        assert_close(s.vlim, DEFAULTS.jmax * tj * tj, 1e-15, "vlim");
        assert_close(s.alim_a, DEFAULTS.jmax * tj, 1e-15, "alim_a");
        assert!(s.vlim < DEFAULTS.vmax && s.alim_a < DEFAULTS.amax);
        assert_close(p.duration(), 4.0 * tj, 1e-12, "T");
        assert_close(p.eval(2.0 * tj).position, 0.5 * h, 1e-16, "midpoint");
    }

    #[test]
    fn nonzero_v0_and_v1() {
        let p = DoubleS::plan(0.1, 0.5, 0.01, 0.02, DEFAULTS, 1.0).unwrap();
        let start = p.eval(1.0);
        assert_eq!(
            (start.position, start.velocity, start.acceleration),
            (0.1, 0.01, 0.0)
        );
        let end = p.eval(p.t_end());
        assert_eq!((end.position, end.velocity), (0.5, 0.02));
        let before = p.eval(p.t_end() - 1e-9);
        assert_close(before.position, 0.5, 1e-10, "continuous at the end");
        // Constant-velocity extrapolation on both sides.
        assert_close(p.eval(0.0).position, 0.09, 1e-15, "before start");
        assert_eq!(p.eval(0.0).velocity, 0.01);
        assert_close(p.eval(p.t_end() + 2.0).position, 0.54, 1e-15, "after end");
        let s = p.segment_times();
        assert_close(s.ta, 2.0 + 0.03 / 0.01, 1e-12, "Ta");
        assert_close(s.td, 2.0 + 0.02 / 0.01, 1e-12, "Td");
    }

    #[test]
    fn velocity_against_the_displacement_reverses() {
        // Moving away from y1 at the start: the profile brakes, reverses, arrives.
        let p = DoubleS::plan(0.0, 0.05, -0.02, 0.0, DEFAULTS, 0.0).unwrap();
        let min = (0..=1000)
            .map(|i| p.eval(p.duration() * i as f64 / 1000.0).position)
            .fold(f64::INFINITY, f64::min);
        assert!(min < -0.01);
        assert_eq!(p.eval(p.t_end()).position, 0.05);
    }

    #[test]
    fn zero_displacement_is_a_zero_length_profile() {
        let p = DoubleS::plan(0.2, 0.2, 0.0, 0.0, DEFAULTS, 3.0).unwrap();
        assert_eq!(p.duration(), 0.0);
        assert_eq!(p.segment_times(), SegmentTimes::default());
        for t in [-1.0, 3.0, 3.0 + 1e-12, 10.0] {
            let e = p.eval(t);
            assert_eq!(e.position, 0.2);
            assert_eq!((e.velocity, e.acceleration, e.jerk), (0.0, 0.0, 0.0));
        }
        // Same holds while cruising through y0 = y1.
        let p = DoubleS::plan(0.2, 0.2, -0.03, -0.03, DEFAULTS, 0.0).unwrap();
        assert_eq!(p.duration(), 0.0);
        assert_eq!(p.eval(1.0).position, 0.2 - 0.03);
    }

    #[test]
    fn invalid_parameters_name_the_parameter() {
        let err = |r: Result<DoubleS, TrajectoryError>| r.unwrap_err().parameter;
        let l = DEFAULTS;
        assert_eq!(
            err(DoubleS::plan(
                0.0,
                1.0,
                0.0,
                0.0,
                DoubleSLimits { vmax: 0.0, ..l },
                0.0
            )),
            "traj.vmax"
        );
        assert_eq!(
            err(DoubleS::plan(
                0.0,
                1.0,
                0.0,
                0.0,
                DoubleSLimits {
                    vmax: f64::INFINITY,
                    ..l
                },
                0.0
            )),
            "traj.vmax"
        );
        assert_eq!(
            err(DoubleS::plan(
                0.0,
                1.0,
                0.0,
                0.0,
                DoubleSLimits { amax: -1.0, ..l },
                0.0
            )),
            "traj.amax"
        );
        assert_eq!(
            err(DoubleS::plan(
                0.0,
                1.0,
                0.0,
                0.0,
                DoubleSLimits {
                    jmax: f64::NAN,
                    ..l
                },
                0.0
            )),
            "traj.jmax"
        );
        assert_eq!(
            err(DoubleS::plan(f64::NAN, 1.0, 0.0, 0.0, l, 0.0)),
            "traj.y0"
        );
        assert_eq!(
            err(DoubleS::plan(0.0, f64::INFINITY, 0.0, 0.0, l, 0.0)),
            "traj.y1"
        );
        assert_eq!(
            err(DoubleS::plan(0.0, 1.0, 0.0, 0.0, l, f64::NAN)),
            "traj.tStart"
        );
        assert_eq!(err(DoubleS::plan(0.0, 1.0, 0.05, 0.0, l, 0.0)), "traj.v0");
        assert_eq!(err(DoubleS::plan(0.0, 1.0, 0.0, -0.041, l, 0.0)), "traj.v1");
        assert_eq!(
            err(DoubleS::plan(0.0, 1.0, f64::NAN, 0.0, l, 0.0)),
            "traj.v0"
        );
        assert_eq!(
            err(DoubleS::plan(-f64::MAX, f64::MAX, 0.0, 0.0, l, 0.0)),
            "traj.y1"
        );
    }

    #[test]
    fn too_short_for_the_velocity_change_is_an_error() {
        // Braking from vmax takes 0.04 · (2 + 4) / 2 = 0.12 m: 0.1 m is too short.
        let e = DoubleS::plan(0.0, 0.1, 0.04, 0.0, DEFAULTS, 0.0).unwrap_err();
        assert_eq!((e.parameter, e.value), ("traj.v0", 0.04));
        assert!(e.rule.contains("0.12"), "{e}");
        assert!(DoubleS::plan(0.0, 0.1201, 0.04, 0.0, DEFAULTS, 0.0).is_ok());
        // Same in −y, and for accelerating to v1.
        let e = DoubleS::plan(0.0, -0.1, 0.0, -0.04, DEFAULTS, 0.0).unwrap_err();
        assert_eq!((e.parameter, e.value), ("traj.v1", -0.04));
        // Exactly the minimum distance is feasible: one deceleration phase, no cruise.
        let p = DoubleS::plan(0.0, 0.12, 0.04, 0.0, DEFAULTS, 0.0).unwrap();
        let s = p.segment_times();
        assert_eq!((s.ta, s.tv), (0.0, 0.0));
        assert_close(s.td, 6.0, 1e-12, "Td");
        assert_eq!(e.to_string().split(':').next(), Some("traj.v1 = -0.04"));
    }
}
