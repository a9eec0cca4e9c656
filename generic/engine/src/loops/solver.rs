//! The solver of one algebraic loop on the [`Loop`] trait: Newton's method with the
//! feedthrough Jacobian and a backtracking line search, fixed-point iteration where Newton
//! cannot go on. A trait, so that it is tested on closed-form loops without FMUs.

use super::settings::LoopSettings;
use crate::MasterError;

/// A loop as the solver sees it: n torn connections.
pub trait Loop {
    /// The number of torn connections.
    fn connections(&self) -> usize;
    /// Writes `u` into the destination inputs and reads the source outputs into `y`.
    fn evaluate(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), MasterError>;
    /// ∂y/∂u at the last evaluated u, row-major n×n, from the FMUs' own derivatives;
    /// false when they provide none (the solver then differences).
    fn jacobian(&mut self, _jacobian: &mut [f64]) -> Result<bool, MasterError> {
        Ok(false)
    }
    /// "source -> destination" of connection `i`, for messages.
    fn name(&self, i: usize) -> String;
}

/// Which iteration settled a loop.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Newton,
    FixedPoint,
}

/// How a loop was settled.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    pub iterations: usize,
    pub evaluations: usize,
    /// The largest |y_i − u_i| / (tolerance · (1 + |u_i|)) at the end (≤ 1).
    pub residual: f64,
    pub method: Method,
}

/// The largest residual in units of the tolerance.
fn scaled(u: &[f64], y: &[f64], tolerance: f64) -> f64 {
    u.iter()
        .zip(y)
        .map(|(&u, &y)| {
            let r = (y - u).abs() / (tolerance * (1.0 + u.abs()));
            if r.is_nan() { f64::INFINITY } else { r }
        })
        .fold(0.0, f64::max)
}

/// The merit a Newton step must decrease: Σ ((y_i − u_i) / (1 + |w_i|))², w fixed for
/// the iteration (so that the scale cannot hide an increase).
fn merit(u: &[f64], y: &[f64], w: &[f64]) -> f64 {
    let m: f64 = u
        .iter()
        .zip(y)
        .zip(w)
        .map(|((&u, &y), &w)| ((y - u) / (1.0 + w.abs())).powi(2))
        .sum();
    if m.is_nan() { f64::INFINITY } else { m }
}

/// Solves `a · x = b` in place (n×n, row-major; `b` becomes x) by Gaussian elimination
/// with partial pivoting; false when `a` is singular to working precision.
fn solve_linear(a: &mut [f64], b: &mut [f64]) -> bool {
    let n = b.len();
    let size = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    if !(size.is_finite() && size > 0.0) {
        return false;
    }
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .expect("a row");
        if a[pivot * n + col].abs() <= 1e-13 * size {
            return false;
        }
        if pivot != col {
            for k in 0..n {
                a.swap(col * n + k, pivot * n + k);
            }
            b.swap(col, pivot);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            if f != 0.0 {
                for k in col..n {
                    a[row * n + k] -= f * a[col * n + k];
                }
                b[row] -= f * b[col];
            }
        }
    }
    for col in (0..n).rev() {
        let mut x = b[col];
        for k in col + 1..n {
            x -= a[col * n + k] * b[k];
        }
        b[col] = x / a[col * n + col];
    }
    b.iter().all(|x| x.is_finite())
}

/// Halvings of a Newton step before the line search gives up on Newton.
const LINE_SEARCH: usize = 8;

/// Settles `l` from the guess `u` (the solution on return, written into the loop's
/// inputs, the outputs read at it); the error names every connection of the loop with
/// its input, output and residual.
pub fn solve(
    l: &mut impl Loop,
    u: &mut [f64],
    settings: &LoopSettings,
    time: f64,
) -> Result<Solved, MasterError> {
    let n = l.connections();
    let tolerance = settings.tolerance;
    let mut y = vec![0.0; n];
    l.evaluate(u, &mut y)?;
    let mut evaluations = 1;
    let mut method = Method::Newton;
    let (mut jacobian, mut step) = (vec![0.0; n * n], vec![0.0; n]);
    let (mut trial, mut y_trial, mut y_shifted) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut iterations = 0;
    loop {
        let residual = scaled(u, &y, tolerance);
        if residual <= 1.0 {
            return Ok(Solved {
                iterations,
                evaluations,
                residual,
                method,
            });
        }
        if iterations == settings.max_iterations {
            return Err(not_converged(l, u, &y, settings, time, iterations, method));
        }
        iterations += 1;
        if method == Method::Newton {
            // ∂y/∂u, then (∂y/∂u − I) · step = u − y.
            if !l.jacobian(&mut jacobian)? {
                for j in 0..n {
                    let delta = f64::EPSILON.sqrt() * u[j].abs().max(1.0);
                    trial.copy_from_slice(u);
                    trial[j] += delta;
                    l.evaluate(&trial, &mut y_shifted)?;
                    evaluations += 1;
                    for i in 0..n {
                        jacobian[i * n + j] = (y_shifted[i] - y[i]) / delta;
                    }
                }
            }
            for i in 0..n {
                jacobian[i * n + i] -= 1.0;
                step[i] = u[i] - y[i];
            }
            let before = merit(u, &y, u);
            let mut accepted = false;
            if solve_linear(&mut jacobian, &mut step) {
                let mut lambda = 1.0;
                for _ in 0..=LINE_SEARCH {
                    for i in 0..n {
                        trial[i] = u[i] + lambda * step[i];
                    }
                    l.evaluate(&trial, &mut y_trial)?;
                    evaluations += 1;
                    if merit(&trial, &y_trial, u) < before {
                        accepted = true;
                        break;
                    }
                    lambda *= 0.5;
                }
            }
            if accepted {
                u.copy_from_slice(&trial);
                y.copy_from_slice(&y_trial);
                continue;
            }
            // Newton cannot go on from here: fixed-point iteration from the last point
            // evaluated at u (evaluated again, the trials having moved the inputs).
            method = Method::FixedPoint;
            l.evaluate(u, &mut y)?;
            evaluations += 1;
        }
        u.copy_from_slice(&y);
        l.evaluate(u, &mut y)?;
        evaluations += 1;
    }
}

#[cold]
fn not_converged(
    l: &impl Loop,
    u: &[f64],
    y: &[f64],
    settings: &LoopSettings,
    time: f64,
    iterations: usize,
    method: Method,
) -> MasterError {
    let variables: Vec<String> = (0..l.connections())
        .map(|i| {
            format!(
                "{}: input {}, output {}, residual {:.3e}",
                l.name(i),
                u[i],
                y[i],
                y[i] - u[i]
            )
        })
        .collect();
    MasterError(format!(
        "algebraic loop at t = {time} did not converge in {iterations} iterations ({}; \
         tolerance {} · (1 + |input|)): {}",
        match method {
            Method::Newton => "Newton",
            Method::FixedPoint => "Newton, then fixed-point iteration",
        },
        settings.tolerance,
        variables.join("; ")
    ))
}

#[cfg(test)]
mod tests;
