//! `cosim robustness`: the sweeps that test the paper's claim that the passive compliant
//! DOF makes the interaction more robust. Each imperfection of [`factors::FACTORS`] alone
//! over a wide range, for the three tools in the fixed and the disturbed wall, then all of
//! them together in a Latin hypercube on the fixed wall; the tables in `cosim sweep`'s
//! format, and the report (`contact_report::robustness`) made from them.

pub mod factors;
pub mod plan;
pub mod run;
pub mod translate;

pub use run::{RobustnessOptions, RobustnessSummary, run_robustness, write_sweeps};
