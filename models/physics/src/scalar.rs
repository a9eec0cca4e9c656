//! The number type the arm model and the control law are evaluated in: `f64`, or a dual
//! number that carries the derivatives of the result along with its value, so that the
//! controller's torque sensitivities (docs/model.md §11.2) come from the same code as the
//! torque itself, exact to rounding (forward-mode automatic differentiation).

use nalgebra::RealField;
use num_dual::DualNum;

use crate::math;

/// A real number type with the arithmetic of `f64`: `f64` itself, or a dual number whose
/// derivative part follows every operation and whose value part is exactly the `f64`
/// result.
pub trait Scalar: DualNum<f64> + RealField + Copy {
    /// The real part: the value a branch or a comparison is taken on, so that a dual
    /// evaluation follows exactly the path of the `f64` one.
    fn value(&self) -> f64 {
        num_dual::DualStruct::<Self, f64>::re(self)
    }

    /// `self / divisor`, with the value part rounded as the `f64` quotient (num-dual's own
    /// division multiplies by the reciprocal, one rounding more).
    fn divide(self, divisor: Self) -> Self;

    /// A constant (no derivative part).
    fn constant(x: f64) -> Self {
        Self::from(x)
    }

    /// (sin x, cos x), their values from [`crate::math`] (the same bits on every
    /// platform).
    fn sin_and_cos(&self) -> (Self, Self);
}

impl Scalar for f64 {
    fn divide(self, divisor: f64) -> f64 {
        self / divisor
    }

    fn sin_and_cos(&self) -> (f64, f64) {
        math::sin_cos(*self)
    }
}

/// The seven variables a torque depends on (docs/model.md §11.2), as a dual number's
/// derivative directions: q1, q2, qd1, qd2, fx, fy and time.
pub type Sensitivity = num_dual::DualSVec64<7>;

impl Scalar for Sensitivity {
    fn divide(self, divisor: Self) -> Self {
        let quotient = self.re / divisor.re;
        // (a / b)' = (a' − (a / b) b') / b.
        Sensitivity::new(quotient, (self.eps - divisor.eps * quotient) / divisor.re)
    }

    // num-dual's own `sin_cos` takes the values from the platform's `f64::sin_cos`; the
    // chain rule is the same: (sin x)' = x' cos x, (cos x)' = −x' sin x.
    fn sin_and_cos(&self) -> (Self, Self) {
        let (s, c) = math::sin_cos(self.re);
        (
            Sensitivity::new(s, self.eps * c),
            Sensitivity::new(c, self.eps * -s),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f64_is_a_scalar_with_its_own_arithmetic() {
        let x = 0.7f64;
        assert_eq!(x.value(), 0.7);
        assert_eq!(x.sin_and_cos(), math::sin_cos(x));
        assert_eq!(f64::constant(2.5), 2.5);
    }

    #[test]
    fn a_dual_carries_the_derivative() {
        let x = Sensitivity::from_re(0.7).derivative(2);
        let (s, c) = x.sin_and_cos();
        assert_eq!(s.value(), math::sin(0.7));
        let ds = s.eps.unwrap_generic(nalgebra::Const::<7>, nalgebra::U1);
        assert_eq!(ds[2], math::cos(0.7));
        assert_eq!(ds[0], 0.0);
        assert_eq!(c.value(), math::cos(0.7));
    }

    #[test]
    fn division_rounds_the_value_as_f64_and_differentiates_the_quotient() {
        let (a, b) = (1.0 / 3.0, 7.0 / 11.0);
        let x = Sensitivity::from_re(a).derivative(0);
        let y = Sensitivity::from_re(b).derivative(1);
        let q = x.divide(y);
        assert_eq!(q.value(), a / b);
        let d = q.eps.unwrap_generic(nalgebra::Const::<7>, nalgebra::U1);
        assert!((d[0] - 1.0 / b).abs() < 1e-15);
        assert!((d[1] + a / (b * b)).abs() < 1e-15);
        assert_eq!(a.divide(b), a / b);
    }
}
