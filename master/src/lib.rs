//! The co-simulation master: FMUs loaded through the fmi-rs importer (so every run
//! crosses the real C boundary), signals settled in the order their `ModelStructure`
//! dependencies imply, results written as CSV, the paper's scenarios and the converged
//! references run (the report made from them is contact-report's).

pub mod check;
pub mod commands;
pub mod csv;
pub mod fmu;
pub mod loops;
pub mod monolithic;
pub mod order;
pub mod paper;
pub mod progress;
pub mod reference;
pub mod robustness;
pub mod run;
pub mod ssp;
pub mod step_control;
pub mod sweep;
pub mod system;

/// A failure the master reports to its user, with everything needed to act on it.
#[derive(Debug, Clone, PartialEq)]
pub struct MasterError(pub String);

impl std::fmt::Display for MasterError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for MasterError {}

impl From<std::io::Error> for MasterError {
    fn from(e: std::io::Error) -> Self {
        MasterError(e.to_string())
    }
}
