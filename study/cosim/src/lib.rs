//! The paper's study on the co-simulation engine (`cosim_engine`): its scenarios run on
//! the packaged FMUs (`paper`), the converged references (the loop as one ODE, in
//! process), the names its sweeps use (scenarios, the paper's metrics) and the robustness study, and the command line of `cosim`, which
//! runs any system through the engine and the paper's through this crate. The report
//! made from the runs is contact-report's.

pub mod catalogue;
pub mod commands;
pub mod metrics;
pub mod monolithic;
pub mod paper;
pub mod reference;
pub mod robustness;
pub mod stdout;

pub use cosim_engine::MasterError;
