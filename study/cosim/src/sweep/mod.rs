//! `cosim sweep SWEEP.toml`: many runs of one system over a design of parameter values,
//! in parallel on the local cores, into one table with a row per run.

pub mod design;
pub mod metrics;
pub mod run;
pub mod spec;
pub mod table;
pub mod values;
pub mod write;

pub use run::{SweepOptions, SweepSummary, check_sweep, run_sweep};
pub use spec::Sweep;
