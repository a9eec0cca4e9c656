//! Dormand–Prince 5(4) with error control and dense output, for a right-hand side with
//! modes (docs/model.md §11.3): the mode is held over each step, so every step integrates a
//! smooth system, and where the mode at the end of a step differs from the one it was
//! taken in, the first sign change of a guard function is located on the step's dense
//! output and the integration restarts there in the new mode. Contact onsets and
//! lift-offs are resolved to a few ulps of the time, whatever the step.
//!
//! The coefficients, the error estimate and the fourth-order continuous extension are
//! those of Hairer, Nørsett and Wanner, *Solving Ordinary Differential Equations I*,
//! §II.5 and §II.6 (their DOPRI5). It is written here rather than taken from a crate
//! because it must hold a mode over a step, locate guard crossings on the dense output
//! and run without allocating inside an FMU's step.

use nalgebra::SVector;

use crate::math;

/// A right-hand side ẋ = f(t, x, mode) with modes; a mode ends where one of its two
/// guard functions changes sign.
pub trait Switched<const N: usize> {
    type Mode: Copy + PartialEq + std::fmt::Debug;

    /// The mode at (t, x) when none is remembered.
    fn initial(&self, t: f64, x: &SVector<f64, N>) -> Self::Mode;

    /// The guard functions of `mode` at (t, x): where one changes sign, [`Self::next`]
    /// may give another mode.
    fn guards(&self, t: f64, x: &SVector<f64, N>, mode: Self::Mode) -> [f64; 2];

    /// The mode at (t, x) of a system that was in `mode`.
    fn next(&self, t: f64, x: &SVector<f64, N>, mode: Self::Mode) -> Self::Mode;

    /// ẋ at (t, x) with `mode` held.
    fn rate(&self, t: f64, x: &SVector<f64, N>, mode: Self::Mode) -> SVector<f64, N>;

    /// How many components the error norm is the root mean square over: all N, or fewer
    /// when some are not states of this configuration (a zero rate, so a zero error), whose
    /// presence must not loosen the tolerance of the others.
    fn error_components(&self) -> usize {
        N
    }
}

/// A located change of mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switch<M> {
    /// Its time (s), the first instant of the new mode found on the dense output.
    pub time: f64,
    pub from: M,
    pub to: M,
}

/// The error control and the regularization of chattering.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Local error bound per step: each component's error estimate is held below
    /// tolerance · (1 + |x|) (a relative bound, and an absolute one near zero).
    pub tolerance: f64,
    /// Longest step (s); infinite for none.
    pub max_step: f64,
    /// After a switch the new mode is held at least this long (s); a crossing within it
    /// switches when it ends. Where the vector fields of two modes both point at their
    /// boundary (a sliding mode: the contact-gated disturbance against the force loop),
    /// the located switches would come ever closer (Zeno); the dwell makes them chatter
    /// on this time scale instead. 0 locates every switch as it comes.
    pub min_dwell: f64,
    /// The most internal steps one call may take ([`MAX_STEPS`] for a bound that only
    /// stops a runaway; a model fails a diverging step sooner with a smaller one).
    pub max_steps: u64,
}

/// What one integration hands to the next, so that consecutive calls continue one step
/// sequence and one mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Memory<M> {
    /// The error control's proposal for the next step (s); not positive: none yet (the
    /// first trial step is then the whole interval).
    pub step: f64,
    /// The mode being held; None: the mode of the guards.
    pub mode: Option<M>,
    /// Until when the held mode is kept whatever the guards say (s).
    pub hold_until: f64,
    /// The error estimate of the last accepted step (for the step control).
    pub error: f64,
}

impl<M> Default for Memory<M> {
    fn default() -> Self {
        Memory {
            step: 0.0,
            mode: None,
            hold_until: f64::NEG_INFINITY,
            error: PREVIOUS_ERROR_FLOOR,
        }
    }
}

/// What the integration cost.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Counters {
    /// Accepted steps, the ones cut short at a switch included.
    pub steps: u64,
    /// Steps taken again smaller because their error estimate was too large.
    pub rejected: u64,
    /// Located switches.
    pub switches: u64,
}

/// Why an integration stopped short.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Failure {
    /// The error control asked for a step too small to advance the time (stiffness the
    /// explicit method cannot follow, or a non-finite right-hand side).
    StepTooSmall { time: f64, step: f64 },
    /// More steps than [`Settings::max_steps`] in one call.
    TooManySteps { time: f64, steps: u64 },
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::StepTooSmall { time, step } => write!(
                f,
                "the error control needed a step of {step:e} s at t = {time}, too small to advance (a non-finite or too stiff right-hand side)"
            ),
            Failure::TooManySteps { time, steps } => {
                write!(f, "more than {steps} internal steps before t = {time}")
            }
        }
    }
}

/// Internal steps one call may take unless its settings say fewer.
pub const MAX_STEPS: u64 = 50_000_000;

const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// The step-size controller's bounds on one change of the step and its safety factor.
const SHRINK_MAX: f64 = 0.2;
const GROW_MAX: f64 = 10.0;
const SAFETY: f64 = 0.9;
/// The proportional-integral step control of Hairer and Wanner's DOPRI5 (§IV.2): the
/// step follows err^−(1/5 − 0.75 β) · err_previous^β, which keeps it from oscillating
/// where stability rather than accuracy bounds it (a stiff contact).
const PI_BETA: f64 = 0.04;
/// The least previous error the PI control divides by.
const PREVIOUS_ERROR_FLOOR: f64 = 1e-4;

/// The continuous extension of one accepted step.
struct Dense<const N: usize> {
    t: f64,
    h: f64,
    r: [SVector<f64, N>; 5],
}

impl<const N: usize> Dense<N> {
    fn at(&self, theta: f64) -> SVector<f64, N> {
        let [r1, r2, r3, r4, r5] = &self.r;
        let t1 = 1.0 - theta;
        r1 + (r2 + (r3 + (r4 + r5 * t1) * theta) * t1) * theta
    }
}

/// Integrates `system` from (t0, x) to t1, holding the mode over each step and locating
/// the switches between modes, each reported to `on_switch`. `memory` carries the step
/// proposal, the held mode and its dwell from one call to the next.
#[allow(clippy::too_many_arguments)]
pub fn integrate<S: Switched<N>, const N: usize>(
    system: &S,
    t0: f64,
    x: &mut SVector<f64, N>,
    t1: f64,
    settings: &Settings,
    memory: &mut Memory<S::Mode>,
    counters: &mut Counters,
    mut on_switch: impl FnMut(Switch<S::Mode>),
) -> Result<(), Failure> {
    let span = t1 - t0;
    if span.is_nan() || span <= 0.0 {
        return Ok(());
    }
    let max_step = if settings.max_step > 0.0 {
        settings.max_step
    } else {
        f64::INFINITY
    };
    let dwell = settings.min_dwell.max(0.0);
    let mut h = if memory.step.is_finite() && memory.step > 0.0 {
        memory.step
    } else {
        span
    }
    .min(max_step);
    let mut t = t0;
    let mut mode = memory.mode.unwrap_or_else(|| system.initial(t, x));
    let mut hold_until = memory.hold_until;
    let mut previous_error = memory.error.max(PREVIOUS_ERROR_FLOOR);
    let mut k1 = system.rate(t, x, mode);
    let mut taken = 0u64;
    // The end is reached when what is left is below the time's own resolution.
    let done = |t: f64| t1 - t <= 4.0 * f64::EPSILON * t1.abs().max(1.0);
    let result = loop {
        if done(t) {
            break Ok(());
        }
        taken += 1;
        if taken > settings.max_steps {
            break Err(Failure::TooManySteps {
                time: t,
                steps: settings.max_steps,
            });
        }
        // A switch a dwell held back takes place as soon as the dwell is over.
        if t >= hold_until {
            let now = system.next(t, x, mode);
            if now != mode {
                counters.switches += 1;
                on_switch(Switch {
                    time: t,
                    from: mode,
                    to: now,
                });
                mode = now;
                hold_until = t + dwell;
                k1 = system.rate(t, x, mode);
            }
        }
        let last = h >= t1 - t;
        let hs = if last { t1 - t } else { h };
        if hs.is_nan() || hs <= 4.0 * f64::EPSILON * t.abs().max(1.0) {
            break Err(Failure::StepTooSmall { time: t, step: hs });
        }
        let x0 = *x;
        let k2 = system.rate(t + C2 * hs, &(x0 + k1 * (A21 * hs)), mode);
        let k3 = system.rate(t + C3 * hs, &(x0 + (k1 * A31 + k2 * A32) * hs), mode);
        let k4 = system.rate(
            t + C4 * hs,
            &(x0 + (k1 * A41 + k2 * A42 + k3 * A43) * hs),
            mode,
        );
        let k5 = system.rate(
            t + C5 * hs,
            &(x0 + (k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54) * hs),
            mode,
        );
        let t_end = if last { t1 } else { t + hs };
        let k6 = system.rate(
            t_end,
            &(x0 + (k1 * A61 + k2 * A62 + k3 * A63 + k4 * A64 + k5 * A65) * hs),
            mode,
        );
        let x1 = x0 + (k1 * A71 + k3 * A73 + k4 * A74 + k5 * A75 + k6 * A76) * hs;
        let k7 = system.rate(t_end, &x1, mode);
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * hs;
        let mut sum = 0.0;
        for i in 0..N {
            let scale = settings.tolerance * (1.0 + x0[i].abs().max(x1[i].abs()));
            sum += (e[i] / scale).powi(2);
        }
        let err = (sum / system.error_components().clamp(1, N) as f64).sqrt();
        if err.is_nan() || err > 1.0 {
            // Rejected (a NaN estimate too: a smaller step may stay in range).
            counters.rejected += 1;
            let factor = if err.is_finite() {
                (SAFETY * math::powf(err, -0.2)).max(SHRINK_MAX)
            } else {
                SHRINK_MAX
            };
            h = hs * factor;
            continue;
        }
        counters.steps += 1;
        let grow = (SAFETY
            * math::powf(err.max(1e-12), -(0.2 - 0.75 * PI_BETA))
            * math::powf(previous_error, PI_BETA))
        .clamp(SHRINK_MAX, GROW_MAX);
        previous_error = err.max(PREVIOUS_ERROR_FLOOR);
        // A step clipped to land on t1 does not shrink the proposal.
        h = (hs.max(if last { h } else { hs }) * grow).min(max_step);
        if system.next(t_end, &x1, mode) == mode {
            *x = x1;
            t = t_end;
            k1 = k7;
            continue;
        }
        // The mode changed within the step: restart at the first sign change of a guard,
        // or where the dwell ends if that is later.
        let dense = Dense {
            t,
            h: hs,
            r: [
                x0,
                x1 - x0,
                k1 * hs - (x1 - x0),
                (x1 - x0) - k7 * hs - (k1 * hs - (x1 - x0)),
                (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * hs,
            ],
        };
        let g0 = system.guards(t, &x0, mode);
        let g1 = system.guards(t_end, &x1, mode);
        let mut theta: f64 = 1.0;
        if system.next(t, &x0, mode) != mode {
            // Already across at the start: a dwell held the mode.
            theta = 0.0;
        } else {
            for i in 0..2 {
                if (g0[i] > 0.0) != (g1[i] > 0.0) {
                    theta = theta.min(first_crossing(system, &dense, mode, i, g0[i], g1[i], theta));
                }
            }
        }
        let crossing = t + theta * hs;
        let (t_switch, theta) = if crossing >= hold_until {
            (crossing, theta)
        } else {
            (hold_until, (hold_until - t) / hs)
        };
        if t_switch >= t_end {
            *x = x1;
            t = t_end;
            k1 = k7;
            continue;
        }
        *x = dense.at(theta);
        t = t_switch;
        let new_mode = system.next(t, x, mode);
        if new_mode != mode {
            counters.switches += 1;
            on_switch(Switch {
                time: t,
                from: mode,
                to: new_mode,
            });
            mode = new_mode;
            hold_until = t + dwell;
        }
        k1 = system.rate(t, x, mode);
    };
    memory.step = h;
    memory.mode = Some(mode);
    memory.hold_until = hold_until;
    memory.error = previous_error;
    result
}

/// The first θ in (0, `upto`] at which guard `i` has the sign it has at θ = 1, by the
/// Illinois variant of regula falsi on the dense output: the bracket's end past the
/// crossing, within a few ulps of the time.
fn first_crossing<S: Switched<N>, const N: usize>(
    system: &S,
    dense: &Dense<N>,
    mode: S::Mode,
    i: usize,
    g_start: f64,
    g_end: f64,
    upto: f64,
) -> f64 {
    let guard = |theta: f64| system.guards(dense.t + theta * dense.h, &dense.at(theta), mode)[i];
    let start_side = g_start > 0.0;
    let (mut a, mut fa) = (0.0, g_start);
    let (mut b, mut fb) = if upto < 1.0 {
        let f = guard(upto);
        if (f > 0.0) == start_side {
            // Not crossed by `upto`: an earlier crossing is elsewhere.
            return upto;
        }
        (upto, f)
    } else {
        (1.0, g_end)
    };
    let resolution = 4.0 * f64::EPSILON * (dense.t.abs() + dense.h).max(1.0) / dense.h;
    let mut kept = 0i8;
    for _ in 0..100 {
        if b - a <= resolution {
            break;
        }
        let secant = if (fb - fa).is_finite() && fb != fa {
            (a * fb - b * fa) / (fb - fa)
        } else {
            f64::NAN
        };
        let c = if secant > a && secant < b {
            secant
        } else {
            0.5 * (a + b)
        };
        let fc = guard(c);
        if (fc > 0.0) == start_side {
            a = c;
            fa = fc;
            if kept == -1 {
                fb *= 0.5;
            }
            kept = -1;
        } else {
            b = c;
            fb = fc;
            if kept == 1 {
                fa *= 0.5;
            }
            kept = 1;
        }
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// ẋ = λ x, one mode.
    struct Decay(f64);

    impl Switched<1> for Decay {
        type Mode = ();
        fn initial(&self, _: f64, _: &SVector<f64, 1>) {}
        fn guards(&self, _: f64, _: &SVector<f64, 1>, _: ()) -> [f64; 2] {
            [1.0, 1.0]
        }
        fn next(&self, _: f64, _: &SVector<f64, 1>, _: ()) {}
        fn rate(&self, _: f64, x: &SVector<f64, 1>, _: ()) -> SVector<f64, 1> {
            x * self.0
        }
    }

    fn settings(tolerance: f64) -> Settings {
        Settings {
            tolerance,
            max_step: f64::INFINITY,
            min_dwell: 0.0,
            max_steps: MAX_STEPS,
        }
    }

    fn run<S: Switched<N>, const N: usize>(
        s: &S,
        x: &mut SVector<f64, N>,
        t1: f64,
        tolerance: f64,
    ) -> (Counters, Vec<Switch<S::Mode>>) {
        let mut counters = Counters::default();
        let mut switches = Vec::new();
        integrate(
            s,
            0.0,
            x,
            t1,
            &settings(tolerance),
            &mut Memory::default(),
            &mut counters,
            |sw| switches.push(sw),
        )
        .unwrap();
        (counters, switches)
    }

    #[test]
    fn the_error_follows_the_tolerance_at_fifth_order() {
        let mut errors = Vec::new();
        for tol in [1e-6, 1e-8, 1e-10] {
            let mut x = SVector::<f64, 1>::new(1.0);
            let (c, _) = run(&Decay(-3.0), &mut x, 2.0, tol);
            let err = (x[0] - math::exp(-6.0)).abs();
            errors.push((tol, err, c.steps));
            assert!(err < 10.0 * tol, "tol {tol}: error {err}");
        }
        // Each hundredfold tightening costs about 100^(1/5) = 2.5 times the steps.
        let ratio = errors[2].2 as f64 / errors[1].2 as f64;
        assert!((1.8..3.5).contains(&ratio), "{errors:?}");
    }

    #[test]
    fn a_crossing_inside_a_long_step_is_found_on_the_dense_output() {
        // ẋ = (x2, −x1): x = (sin t, cos t), with a guard sin t − ½ that changes nothing
        // but the mode: its crossing at π/6 lies inside a step of about 0.1 s.
        struct Rotation;
        impl Switched<2> for Rotation {
            type Mode = bool;
            fn initial(&self, _: f64, x: &SVector<f64, 2>) -> bool {
                x[0] > 0.5
            }
            fn guards(&self, _: f64, x: &SVector<f64, 2>, _: bool) -> [f64; 2] {
                [x[0] - 0.5, 1.0]
            }
            fn next(&self, t: f64, x: &SVector<f64, 2>, _: bool) -> bool {
                self.initial(t, x)
            }
            fn rate(&self, _: f64, x: &SVector<f64, 2>, _: bool) -> SVector<f64, 2> {
                Vector2::new(x[1], -x[0])
            }
        }
        let mut x = Vector2::new(0.0, 1.0);
        let (c, switches) = run(&Rotation, &mut x, 1.0, 1e-7);
        assert!(c.steps < 25, "{c:?}");
        assert_eq!(switches.len(), 1);
        let located = switches[0].time;
        assert!(
            (located - std::f64::consts::FRAC_PI_6).abs() < 1e-7,
            "{located}"
        );
        assert!(
            (x - Vector2::new(math::sin(1.0), math::cos(1.0)))
                .abs()
                .max()
                < 1e-6,
            "{x}"
        );
    }

    /// A ball dropped from 1 m onto a floor, elastic in contact: free fall, then a stiff
    /// spring while x < 0, as two modes. The first contact is at √(2/g).
    struct Ball;

    #[derive(Clone, Copy, Debug, PartialEq)]
    enum Phase {
        Air,
        Floor,
    }

    impl Switched<2> for Ball {
        type Mode = Phase;
        fn initial(&self, _: f64, x: &SVector<f64, 2>) -> Phase {
            if -x[0] > 0.0 {
                Phase::Floor
            } else {
                Phase::Air
            }
        }
        fn guards(&self, _: f64, x: &SVector<f64, 2>, _: Phase) -> [f64; 2] {
            [-x[0], 1.0]
        }
        fn next(&self, t: f64, x: &SVector<f64, 2>, _: Phase) -> Phase {
            self.initial(t, x)
        }
        fn rate(&self, _: f64, x: &SVector<f64, 2>, mode: Phase) -> SVector<f64, 2> {
            let spring = if mode == Phase::Floor {
                -1e6 * x[0]
            } else {
                0.0
            };
            Vector2::new(x[1], -9.81 + spring)
        }
    }

    #[test]
    fn switches_are_located_to_the_time_resolution() {
        let mut x = Vector2::new(1.0, 0.0);
        let (c, switches) = run(&Ball, &mut x, 0.5, 1e-9);
        let impact = (2.0f64 / 9.81).sqrt();
        assert_eq!(switches.len(), 2, "{switches:?}");
        assert_eq!(
            (switches[0].from, switches[0].to),
            (Phase::Air, Phase::Floor)
        );
        assert!(
            (switches[0].time - impact).abs() < 1e-12,
            "{}",
            switches[0].time - impact
        );
        // On the floor the ball oscillates at ω = 1000 rad/s about x = −g/ω², with the
        // amplitude A of its impact speed: it stays (π + 2 asin(g / (ω² A))) / ω.
        let contact = switches[1].time - switches[0].time;
        let (omega, v) = (1e3, (2.0f64 * 9.81).sqrt());
        let offset = 9.81 / (omega * omega);
        let amplitude = (offset * offset + (v / omega).powi(2)).sqrt();
        let expected = (std::f64::consts::PI + 2.0 * math::asin(offset / amplitude)) / omega;
        assert!((contact - expected).abs() < 1e-9, "{contact} vs {expected}");
        assert_eq!(c.switches, 2);
        // Energy is kept: the ball leaves at the speed it hit with.
        let leave = switches[1].time;
        assert!((x[1] - (v - 9.81 * (0.5 - leave))).abs() < 1e-6, "{x}");
    }

    #[test]
    fn consecutive_calls_continue_one_step_sequence() {
        let settings = settings(1e-9);
        let mut whole = Vector2::new(1.0, 0.0);
        let mut c = Counters::default();
        let mut parts = whole;
        let mut memory = Memory::default();
        integrate(
            &Ball,
            0.0,
            &mut whole,
            0.5,
            &settings,
            &mut Memory::default(),
            &mut c,
            |_| {},
        )
        .unwrap();
        for k in 0..500 {
            let t = k as f64 * 1e-3;
            integrate(
                &Ball,
                t,
                &mut parts,
                t + 1e-3,
                &settings,
                &mut memory,
                &mut c,
                |_| {},
            )
            .unwrap();
        }
        // The same physics whatever the communication grid, to the tolerance.
        assert!((whole - parts).abs().max() < 1e-6, "{whole} vs {parts}");
        assert!(
            memory.step > 1e-3,
            "the proposal outgrows the grid: {}",
            memory.step
        );
        assert_eq!(memory.mode, Some(Phase::Air));
    }

    /// A sliding mode: ẍ = −4 above the boundary x = 0 and +1 below it, damped, so that
    /// both sides push at it, as the tip at the wall with the gated disturbance.
    struct Sliding;

    impl Switched<2> for Sliding {
        type Mode = bool;
        fn initial(&self, _: f64, x: &SVector<f64, 2>) -> bool {
            x[0] > 0.0
        }
        fn guards(&self, _: f64, x: &SVector<f64, 2>, _: bool) -> [f64; 2] {
            [x[0], 1.0]
        }
        fn next(&self, t: f64, x: &SVector<f64, 2>, _: bool) -> bool {
            self.initial(t, x)
        }
        fn rate(&self, _: f64, x: &SVector<f64, 2>, inside: bool) -> SVector<f64, 2> {
            Vector2::new(x[1], if inside { -4.0 } else { 1.0 } - 10.0 * x[1])
        }
    }

    #[test]
    fn a_dwell_turns_a_zeno_sliding_mode_into_chatter_with_the_filippov_duty() {
        // From below the boundary the solution bounces at it ever faster and would switch
        // infinitely often by t ≈ 0.4 s; with a dwell of 1e-4 s it chatters instead, inside
        // for the Filippov share α = 1 / (1 + 4) = 0.2 of the time, at the boundary.
        let settings = Settings {
            min_dwell: 1e-4,
            max_steps: MAX_STEPS,
            ..settings(1e-10)
        };
        let mut x = Vector2::new(-1e-4, 0.0);
        let (mut inside, mut last, mut mode) = (0.0, 0.0, false);
        let mut c = Counters::default();
        integrate(
            &Sliding,
            0.0,
            &mut x,
            1.0,
            &settings,
            &mut Memory::default(),
            &mut c,
            |s| {
                if mode {
                    inside += s.time - last;
                }
                last = s.time;
                mode = s.to;
            },
        )
        .unwrap();
        let share = inside / last;
        assert!((share - 0.2).abs() < 0.01, "{share} ({c:?})");
        // The chatter: about four dwells outside at +1, one inside at −4: |x| ~ (4τ)²/2.
        assert!(x[0].abs() < 1e-6 && x[1].abs() < 1e-3, "{x}");
        assert!(c.switches > 100 && c.switches < 100_000, "{c:?}");
    }

    #[test]
    fn a_right_hand_side_that_blows_up_is_a_failure_not_a_hang() {
        struct Blowup;
        impl Switched<1> for Blowup {
            type Mode = ();
            fn initial(&self, _: f64, _: &SVector<f64, 1>) {}
            fn guards(&self, _: f64, _: &SVector<f64, 1>, _: ()) -> [f64; 2] {
                [1.0, 1.0]
            }
            fn next(&self, _: f64, _: &SVector<f64, 1>, _: ()) {}
            fn rate(&self, t: f64, x: &SVector<f64, 1>, _: ()) -> SVector<f64, 1> {
                if t > 0.5 { x * f64::NAN } else { x * 0.0 }
            }
        }
        let mut x = SVector::<f64, 1>::new(1.0);
        let e = integrate(
            &Blowup,
            0.0,
            &mut x,
            1.0,
            &settings(1e-8),
            &mut Memory::default(),
            &mut Counters::default(),
            |_| {},
        )
        .unwrap_err();
        assert!(
            matches!(e, Failure::StepTooSmall { time, .. } if (0.49..=0.5).contains(&time)),
            "{e:?}"
        );
        assert!(e.to_string().contains("too small"));
    }
}
