//! The loop solver on closed-form loops: Newton with and without a Jacobian, the
//! fallback to fixed-point iteration, a loop that does not converge.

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
