//! What the master does with an algebraic loop, and how closely and how long it iterates
//! one.

/// What the master does with an algebraic loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Loops {
    /// Refuse the system at load, naming the loop's variables.
    Refuse,
    /// Solve every loop at every communication point (the default, as OMSimulator does:
    /// many exporters declare no `dependencies`, which FMI 2.0 reads as "depends on every
    /// input", so two FMUs connected both ways form a loop on paper; each loop solved is
    /// a warning of the loaded system).
    Solve(LoopSettings),
}

impl Default for Loops {
    fn default() -> Self {
        Loops::Solve(LoopSettings::default())
    }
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
