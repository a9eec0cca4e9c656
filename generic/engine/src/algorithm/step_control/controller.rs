//! The PI step-size controller of step control and the error norm it is fed: the next
//! step from the error of this step and of the last accepted one.

/// The order of the local error in the step with every input held (a zero-order hold
/// errs by the input's change over the step, integrated over the step: ∝ H²).
pub(crate) const ORDER: f64 = 2.0;
/// The controller's aim below the tolerance, so that the next step is likely accepted.
pub(crate) const SAFETY: f64 = 0.9;
/// Bounds of one change of the step: a step grows by at most 4, shrinks by at most 5.
const GROW_MAX: f64 = 4.0;
pub(crate) const SHRINK_MIN: f64 = 0.2;
/// The PI controller's exponents (Gustafsson 1991; Hairer & Wanner, Solving ODEs II,
/// §IV.2): β = 0.2/k damps the step's oscillation at the edge of stability that an
/// elementary controller shows with a stiff wall.
const BETA: f64 = 0.2 / ORDER;
const ALPHA: f64 = 1.0 / ORDER - 0.75 * BETA;

/// The PI step-size controller: the next step from the error norm of this one and of the
/// last accepted one.
#[derive(Clone, Debug)]
pub(crate) struct Controller {
    previous: f64,
    rejected_last: bool,
}

impl Controller {
    pub(crate) fn new() -> Controller {
        Controller {
            previous: 1e-4,
            rejected_last: false,
        }
    }

    /// The next step after an accepted step of `h` with error norm `err` (≤ 1); no
    /// growth right after a rejection.
    pub(crate) fn accepted(&mut self, h: f64, err: f64) -> f64 {
        let err = err.max(1e-10);
        let grow = if self.rejected_last { 1.0 } else { GROW_MAX };
        let factor = (SAFETY * err.powf(-ALPHA) * self.previous.powf(BETA)).clamp(SHRINK_MIN, grow);
        self.previous = err.max(1e-4);
        self.rejected_last = false;
        h * factor
    }

    /// The retry after a step of `h` was rejected with error norm `err` (> 1, or not a
    /// number when a signal was not finite).
    pub(crate) fn rejected(&mut self, h: f64, err: f64) -> f64 {
        self.rejected_last = true;
        let factor = if err.is_finite() {
            (SAFETY * err.powf(-1.0 / ORDER)).clamp(SHRINK_MIN, SAFETY)
        } else {
            SHRINK_MIN
        };
        h * factor
    }
}

/// The error norm of a step: the largest |big − small| / (tol + tol·|small|) over the
/// signals, and which signal it is; infinite when a value is not finite.
pub(crate) fn error_norm(big: &[f64], small: &[f64], tolerance: f64) -> (f64, usize) {
    let mut worst = (0.0_f64, 0);
    for (i, (&b, &s)) in big.iter().zip(small).enumerate() {
        let e = if b.is_finite() && s.is_finite() {
            (b - s).abs() / (tolerance + tolerance * s.abs().max(b.abs()))
        } else {
            f64::INFINITY
        };
        if e > worst.0 || (e.is_nan() && !worst.0.is_nan()) {
            worst = (e, i);
        }
    }
    worst
}
