//! Sweeps: many runs of one system over a design of parameter values (a grid, or a Latin
//! hypercube), repeated over seeds, in parallel on the local cores, into one table with a
//! row per run and the metrics its file names. A sweep file names an SSP, or a system of
//! the front end's [`Catalogue`]; its step and stop default to the SSP's.

mod catalogue;
mod check;
pub mod design;
mod drive;
mod file;
mod metric;
mod model;
mod parse;
mod process;
mod run;
mod table;
pub mod values;
mod write;

pub use catalogue::{Catalogue, NamedSystem, NoCatalogue};
pub use drive::{Isolation, SweepOptions, SweepSummary, run_sweep, run_sweep_until};
pub use metric::{After, Metric, Statistic};
pub use model::{
    Base, DesignKind, Factor, Level, Levels, Map, MapKind, Repeats, Scale, Sweep, Target,
};
pub use process::WorkerProgram;
pub use run::check_sweep;
pub use table::{Outcome, Row, TRIGGERED_AT};
pub use write::to_toml;
pub(crate) use {process::serve, run::prepare};
