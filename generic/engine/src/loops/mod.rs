//! Algebraic loops solved at each communication point (`cosim run --loops solve`).
//!
//! A loop is a cycle of connections along which every output depends directly on the
//! input before it (`order::stages` finds them). Its connections are torn: the values
//! they carry, u, are the unknowns; writing u into the destination inputs and reading
//! the source outputs gives y(u), and the loop is settled when y(u) = u. Newton's method
//! solves r(u) = y(u) − u = 0 with the feedthrough Jacobian ∂y/∂u from the FMUs'
//! `fmi2GetDirectionalDerivative` where every FMU of the loop provides it
//! (`providesDirectionalDerivative`), else from forward differences, and a backtracking
//! line search; where Newton cannot go on (a singular Jacobian, no decrease along its
//! direction) the iteration falls back to fixed-point iteration u ← y(u). Each point
//! starts from the previous point's solution, so a slowly varying loop settles in one or
//! two iterations. A loop that does not converge within the iteration limit stops the
//! run, naming every variable of the loop with its input, output and residual.
//!
//! The solver works on the [`Loop`] trait, so that it is tested on closed-form loops
//! without FMUs.

mod fmu_loop;
mod settings;
mod solver;

pub(crate) use fmu_loop::{LoopPlan, Torn};
pub use settings::{DEFAULT_MAX_ITERATIONS, DEFAULT_TOLERANCE, LoopSettings, Loops};
pub use solver::{Loop, Method, Solved, solve};
