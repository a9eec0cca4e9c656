//! A co-simulation engine for FMI 2.0 Co-Simulation FMUs: FMUs loaded through the fmi-rs
//! importer (so every run crosses the real C boundary), systems read from SSP 1.0
//! packages, signals settled in the order their `ModelStructure` dependencies imply
//! (algebraic loops refused or solved), fixed or error-controlled communication steps,
//! observers that record a run (CSV, memory, progress), sweeps of many runs over a design
//! of parameter values. It knows nothing of any particular model.
//!
//! From the bottom up: [`fmu`] (one FMU loaded), [`order`] and [`loops`] (the settling
//! order and the loop solver), [`interrupt`] (a stop asked for by a signal), [`system`] (the coupling of a loaded system), [`observer`]
//! and [`algorithm`] (who records a run and what runs it), [`ssp`] (a system read from an
//! SSP), [`sweep`] and [`command`] (many runs, and the generic part of a front end's
//! `run` and `sweep` commands).

pub mod algorithm;
mod call;
pub mod check;
pub mod command;
pub mod csv;
pub mod fmu;
pub mod interrupt;
pub mod loops;
pub mod observer;
pub mod order;
pub mod python;
pub mod ssp;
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
