//! A system to co-simulate as it is named: which FMUs, how they are connected.

use std::path::PathBuf;

/// The FMUs and connections of a system, by name.
#[derive(Clone, Debug, PartialEq)]
pub struct SystemSpec {
    /// (instance name, FMU file).
    pub components: Vec<(String, PathBuf)>,
    pub connections: Vec<Connection>,
}

pub use ssp_format::{Affine, Connection};
