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

use crate::MasterError;
use crate::fmu::Fmu;
use crate::run::check;

/// What the master does with an algebraic loop.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Loops {
    /// Refuse the system at load, naming the loop's variables (the default: a loop is
    /// usually a modelling mistake, and solving it costs evaluations at every point).
    #[default]
    Refuse,
    /// Solve every loop at every communication point.
    Solve(LoopSettings),
}

/// How closely and how long a loop is iterated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopSettings {
    /// A loop is settled when every |y_i − u_i| ≤ tolerance · (1 + |u_i|).
    pub tolerance: f64,
    /// Iterations (Newton steps or fixed-point updates) before the run stops.
    pub max_iterations: usize,
}

/// Far below the accuracy of any signal, far above the rounding of one evaluation.
pub const DEFAULT_TOLERANCE: f64 = 1e-10;
pub const DEFAULT_MAX_ITERATIONS: usize = 50;

impl Default for LoopSettings {
    fn default() -> Self {
        LoopSettings {
            tolerance: DEFAULT_TOLERANCE,
            max_iterations: DEFAULT_MAX_ITERATIONS,
        }
    }
}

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

/// One torn connection of a loop of the system (Real to Real).
#[derive(Clone, Debug)]
pub(crate) struct Torn {
    pub from: usize,
    pub from_ref: u32,
    pub to: usize,
    pub to_ref: u32,
    /// "source.output -> destination.input".
    pub name: String,
}

/// A loop of a loaded system: its torn connections and the last solution (the next
/// point's start).
pub(crate) struct LoopPlan {
    torn: Vec<Torn>,
    settings: LoopSettings,
    u: Vec<f64>,
    started: bool,
    /// Whether every FMU whose output is torn provides directional derivatives.
    directional: bool,
}

impl LoopPlan {
    pub(crate) fn new(torn: Vec<Torn>, settings: LoopSettings, fmus: &[Fmu]) -> LoopPlan {
        let directional = torn.iter().all(|t| {
            fmus[t.from]
                .model_description
                .coSimulation
                .as_ref()
                .is_some_and(|cs| cs.providesDirectionalDerivative)
        });
        LoopPlan {
            u: vec![0.0; torn.len()],
            torn,
            settings,
            started: false,
            directional,
        }
    }

    pub(crate) fn names(&self) -> impl Iterator<Item = &str> {
        self.torn.iter().map(|t| t.name.as_str())
    }

    /// Settles the loop at `time`, leaving the solution in its inputs and its outputs in
    /// `values` (the loop's slice of the connected values).
    pub(crate) fn settle(
        &mut self,
        fmus: &[Fmu],
        time: f64,
        values: &mut [f64],
    ) -> Result<Solved, MasterError> {
        if !self.started {
            // The first guess: the inputs' own start values.
            for (t, u) in self.torn.iter().zip(self.u.iter_mut()) {
                let fmu = &fmus[t.to];
                let mut x = [0.0];
                check(
                    fmu,
                    "fmi2GetReal",
                    time,
                    fmu.instance.getReal(&[t.to_ref], &mut x),
                )?;
                *u = if x[0].is_finite() { x[0] } else { 0.0 };
            }
            self.started = true;
        }
        let mut l = FmuLoop {
            fmus,
            torn: &self.torn,
            time,
            directional: self.directional,
            unknowns: Vec::new(),
            derivatives: Vec::new(),
        };
        let solved = solve(&mut l, &mut self.u, &self.settings, time)?;
        // The outputs at the solution (the last evaluation was at it).
        for (t, v) in self.torn.iter().zip(values.iter_mut()) {
            let fmu = &fmus[t.from];
            let mut x = [0.0];
            check(
                fmu,
                "fmi2GetReal",
                time,
                fmu.instance.getReal(&[t.from_ref], &mut x),
            )?;
            *v = x[0];
        }
        Ok(solved)
    }
}

/// A loop of loaded FMUs.
struct FmuLoop<'a> {
    fmus: &'a [Fmu],
    torn: &'a [Torn],
    time: f64,
    directional: bool,
    unknowns: Vec<u32>,
    derivatives: Vec<f64>,
}

impl Loop for FmuLoop<'_> {
    fn connections(&self) -> usize {
        self.torn.len()
    }

    fn evaluate(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), MasterError> {
        for (t, &x) in self.torn.iter().zip(u) {
            let fmu = &self.fmus[t.to];
            check(
                fmu,
                "fmi2SetReal",
                self.time,
                fmu.instance.setReal(&[t.to_ref], &[x]),
            )?;
        }
        for (t, y) in self.torn.iter().zip(y.iter_mut()) {
            let fmu = &self.fmus[t.from];
            let mut x = [0.0];
            check(
                fmu,
                "fmi2GetReal",
                self.time,
                fmu.instance.getReal(&[t.from_ref], &mut x),
            )?;
            *y = x[0];
        }
        Ok(())
    }

    /// Column j from the FMU that input u_j enters: ∂(its torn outputs)/∂u_j; outputs of
    /// other FMUs do not depend on u_j directly.
    fn jacobian(&mut self, jacobian: &mut [f64]) -> Result<bool, MasterError> {
        if !self.directional {
            return Ok(false);
        }
        let n = self.torn.len();
        jacobian.fill(0.0);
        for (j, input) in self.torn.iter().enumerate() {
            let fmu = &self.fmus[input.to];
            self.unknowns.clear();
            self.unknowns.extend(
                self.torn
                    .iter()
                    .filter(|t| t.from == input.to)
                    .map(|t| t.from_ref),
            );
            if self.unknowns.is_empty() {
                continue;
            }
            self.derivatives.resize(self.unknowns.len(), 0.0);
            check(
                fmu,
                "fmi2GetDirectionalDerivative",
                self.time,
                fmu.instance.getDirectionalDerivative(
                    &self.unknowns,
                    &[input.to_ref],
                    &[1.0],
                    &mut self.derivatives,
                ),
            )?;
            let mut d = self.derivatives.iter();
            for (i, t) in self.torn.iter().enumerate() {
                if t.from == input.to {
                    jacobian[i * n + j] = *d.next().expect("one derivative per unknown");
                }
            }
        }
        Ok(true)
    }

    fn name(&self, i: usize) -> String {
        self.torn[i].name.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Connections given as closures of all u: y_i = f_i(u), with an optional exact
    /// Jacobian; counts evaluations.
    /// y = f(u), or a Jacobian at u.
    type Map = fn(&[f64], &mut [f64]);

    struct Closed {
        f: Map,
        jacobian: Option<Map>,
        n: usize,
        last: Vec<f64>,
        evaluations: usize,
    }

    impl Closed {
        fn new(n: usize, f: Map) -> Closed {
            Closed {
                f,
                jacobian: None,
                n,
                last: vec![0.0; n],
                evaluations: 0,
            }
        }
    }

    impl Loop for Closed {
        fn connections(&self) -> usize {
            self.n
        }

        fn evaluate(&mut self, u: &[f64], y: &mut [f64]) -> Result<(), MasterError> {
            self.evaluations += 1;
            self.last.copy_from_slice(u);
            (self.f)(u, y);
            Ok(())
        }

        fn jacobian(&mut self, jacobian: &mut [f64]) -> Result<bool, MasterError> {
            match self.jacobian {
                Some(j) => {
                    j(&self.last, jacobian);
                    Ok(true)
                }
                None => Ok(false),
            }
        }

        fn name(&self, i: usize) -> String {
            ["a.y -> b.u", "b.y -> a.u"][i].to_owned()
        }
    }

    /// y_a = a·u_a + b, y_b = c·u_b + d, a.y -> b.u and b.y -> a.u: the torn values are
    /// v0 = y_a (into b.u) and v1 = y_b (into a.u), so y(v) = (a·v1 + b, c·v0 + d).
    fn linear_pair(u: &[f64], y: &mut [f64]) {
        let (a, b, c, d) = (3.0, 1.0, -2.0, 0.5);
        y[0] = a * u[1] + b;
        y[1] = c * u[0] + d;
    }

    /// The solution of the linear pair: v0 = (a·d + b) / (1 − a·c), v1 = c·v0 + d.
    fn linear_solution() -> [f64; 2] {
        let (a, b, c, d) = (3.0, 1.0, -2.0, 0.5);
        let v0 = (a * d + b) / (1.0 - a * c);
        [v0, c * v0 + d]
    }

    fn close(u: &[f64], expected: &[f64], tolerance: f64) {
        for (x, e) in u.iter().zip(expected) {
            assert!(
                (x - e).abs() <= tolerance * (1.0 + e.abs()),
                "{u:?} vs {expected:?}"
            );
        }
    }

    #[test]
    fn newton_settles_a_linear_pair_whose_fixed_point_iteration_diverges() {
        // Loop gain a·c = −6: u ← y(u) diverges; Newton on differences needs two steps.
        let mut l = Closed::new(2, linear_pair);
        let mut u = [0.0, 0.0];
        let solved = solve(&mut l, &mut u, &LoopSettings::default(), 0.0).unwrap();
        close(&u, &linear_solution(), 1e-10);
        assert_eq!(solved.method, Method::Newton);
        assert!(solved.iterations <= 2, "{solved:?}");
        assert_eq!(solved.evaluations, l.evaluations);
        assert_eq!(l.last, u, "the inputs hold the solution");
    }

    #[test]
    fn an_exact_jacobian_settles_a_linear_loop_in_one_newton_step() {
        let mut l = Closed::new(2, linear_pair);
        l.jacobian = Some(|_, j| j.copy_from_slice(&[0.0, 3.0, -2.0, 0.0]));
        let mut u = [10.0, -10.0];
        let solved = solve(&mut l, &mut u, &LoopSettings::default(), 0.0).unwrap();
        close(&u, &linear_solution(), 1e-10);
        assert_eq!(
            (solved.iterations, solved.evaluations),
            (1, 2),
            "{solved:?}"
        );
    }

    #[test]
    fn a_nonlinear_loop_is_settled() {
        // y0 = cos(u1), y1 = u0³/2 + sin(u0)/4: Newton from far away, with line search.
        let f = |u: &[f64], y: &mut [f64]| {
            y[0] = u[1].cos();
            y[1] = 0.5 * u[0].powi(3) + 0.25 * u[0].sin();
        };
        let mut l = Closed::new(2, f);
        let mut u = [3.0, -2.0];
        let solved = solve(&mut l, &mut u, &LoopSettings::default(), 0.0).unwrap();
        let mut y = [0.0; 2];
        f(&u, &mut y);
        close(&y, &u, 1e-10);
        assert!(solved.iterations < 20, "{solved:?}");
        // From the solution, nothing to do.
        let again = solve(&mut l, &mut u, &LoopSettings::default(), 0.0).unwrap();
        assert_eq!((again.iterations, again.evaluations), (0, 1));
    }

    #[test]
    fn fixed_point_iteration_takes_over_where_newton_cannot_go_on() {
        // A contraction (gain 0.5) whose claimed Jacobian makes ∂y/∂u − I singular.
        let mut l = Closed::new(2, |u, y| {
            y[0] = 0.5 * u[1] + 1.0;
            y[1] = 0.5 * u[0];
        });
        l.jacobian = Some(|_, j| j.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]));
        let mut u = [0.0, 0.0];
        let solved = solve(&mut l, &mut u, &LoopSettings::default(), 0.0).unwrap();
        assert_eq!(solved.method, Method::FixedPoint);
        close(&u, &[4.0 / 3.0, 2.0 / 3.0], 1e-9);
    }

    #[test]
    fn a_loop_without_a_solution_is_reported_with_its_variables_and_residuals() {
        // v0 = v1² + 1, v1 = v0: v = v² + 1 has no real solution.
        let mut l = Closed::new(2, |u, y| {
            y[0] = u[1] * u[1] + 1.0;
            y[1] = u[0];
        });
        let mut u = [0.0, 0.0];
        let settings = LoopSettings {
            max_iterations: 30,
            ..LoopSettings::default()
        };
        let e = solve(&mut l, &mut u, &settings, 1.25).unwrap_err().0;
        for needle in [
            "algebraic loop at t = 1.25 did not converge in 30 iterations",
            "a.y -> b.u: input ",
            "b.y -> a.u: input ",
            ", residual ",
            "tolerance 0.0000000001",
        ] {
            assert!(e.contains(needle), "missing {needle:?} in {e}");
        }
    }

    #[test]
    fn a_non_finite_output_is_not_taken_for_a_solution() {
        let mut l = Closed::new(1, |_, y| y[0] = f64::NAN);
        let mut u = [0.0];
        let e = solve(
            &mut l,
            &mut u,
            &LoopSettings {
                max_iterations: 3,
                ..LoopSettings::default()
            },
            0.0,
        )
        .unwrap_err()
        .0;
        assert!(e.contains("did not converge in 3 iterations"), "{e}");
        assert!(e.contains("output NaN"), "{e}");
    }

    #[test]
    fn gaussian_elimination_pivots_and_detects_singular_matrices() {
        let mut a = [0.0, 2.0, 1.0, 1.0];
        let mut b = [4.0, 3.0];
        assert!(solve_linear(&mut a, &mut b));
        close(&b, &[1.0, 2.0], 1e-14);
        let mut a = [1.0, 2.0, 2.0, 4.0];
        assert!(!solve_linear(&mut a, &mut [1.0, 1.0]));
        assert!(!solve_linear(&mut [0.0], &mut [1.0]));
    }
}
