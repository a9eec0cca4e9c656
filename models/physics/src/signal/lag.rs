//! A first-order lag `τ y' = u − y`: the force sensor's low-pass filter and the
//! actuators' torque lag.
//!
//! Advanced by its exact solution over an interval on which the input is held or varies
//! linearly, so the answer does not depend on how the interval is cut.

use crate::math;

/// A first-order lag of time constant `τ` (s, ≥ 0; 0: no lag, the output is the input).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FirstOrderLag {
    pub time_constant: f64,
}

impl FirstOrderLag {
    /// The output after `h` seconds from `y`, the input going linearly from `u0` to `u1`.
    pub fn advance_linear(&self, y: f64, u0: f64, u1: f64, h: f64) -> f64 {
        if self.time_constant == 0.0 {
            return u1;
        }
        if h <= 0.0 {
            return y;
        }
        let x = h / self.time_constant;
        // u1 + (y − u0) e^(−x) − (u1 − u0) (1 − e^(−x))/x, written as increments of y so
        // a long time constant's tiny change is not lost: rise = 1 − e^(−x) from expm1.
        let rise = -math::exp_m1(-x);
        y + (u0 - y) * rise + (u1 - u0) * (1.0 - rise / x)
    }

    /// The output after `h` seconds from `y` with the input held at `u`.
    pub fn advance_held(&self, y: f64, u: f64, h: f64) -> f64 {
        self.advance_linear(y, u, u, h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_one_minus_exp_whatever_the_step() {
        let lag = FirstOrderLag {
            time_constant: 2e-3,
        };
        for h in [1e-5, 1e-4, 7e-4, 1e-3] {
            let mut y = 0.0;
            let mut t = 0.0;
            while t < 1e-2 - 1e-12 {
                y = lag.advance_held(y, 1.0, h);
                t += h;
                let exact = 1.0 - math::exp(-t / 2e-3);
                assert!(
                    (y - exact).abs() < 1e-13,
                    "h {h} t {t}: {y} against {exact}"
                );
            }
        }
    }

    #[test]
    fn a_ramp_is_followed_exactly() {
        // τ y' = u − y with u = t: y = t − τ (1 − e^(−t/τ)) from y(0) = 0.
        let tau = 5e-3;
        let lag = FirstOrderLag { time_constant: tau };
        let (mut y, h) = (0.0, 3e-4);
        for n in 0..100 {
            let t0 = n as f64 * h;
            y = lag.advance_linear(y, t0, t0 + h, h);
            let t = t0 + h;
            let exact = t - tau * (1.0 - math::exp(-t / tau));
            assert!((y - exact).abs() < 1e-15, "t {t}: {y} against {exact}");
        }
    }

    #[test]
    fn no_lag_passes_the_input_and_a_zero_step_keeps_the_output() {
        assert_eq!(
            FirstOrderLag { time_constant: 0.0 }.advance_linear(3.0, 1.0, 2.0, 1e-3),
            2.0
        );
        assert_eq!(
            FirstOrderLag {
                time_constant: 1e-3
            }
            .advance_held(3.0, 1.0, 0.0),
            3.0
        );
    }

    #[test]
    fn a_long_time_constant_barely_moves_and_stays_accurate() {
        let lag = FirstOrderLag { time_constant: 1e6 };
        let y = lag.advance_held(0.0, 1.0, 1e-6);
        assert!((y - 1e-12).abs() < 1e-24, "{y}");
    }
}
