//! A co-simulation engine for FMI 2.0 Co-Simulation FMUs: FMUs loaded through the fmi-rs
//! importer (so every run crosses the real C boundary), systems read from SSP 1.0
//! packages, signals settled in the order their `ModelStructure` dependencies imply
//! (algebraic loops refused or solved), fixed or error-controlled communication steps,
//! results written as CSV. It knows nothing of any particular model.

pub mod check;
pub mod csv;
pub mod fmu;
pub mod loops;
pub mod order;
pub mod progress;
pub mod run;
pub mod ssp;
pub mod step_control;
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
