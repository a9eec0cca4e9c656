//! What the robot-contact FMUs share, written once for the three of them and the study:
//!
//! - [`normal_law`] and [`torque_model`]: the interface models of docs/model.md §11, each the
//!   names of its ports (outputs of the FMU that publishes it, inputs of the robot under the
//!   same name, connected by the study) and its reader and writer over an FMU's values;
//! - [`arm`]: the one reader of the arm's nine parameters, which the robot declares for its
//!   plant and the controller for its model of the plant.
//!
//! The FMUs' declarations, the robot's dependency lists and the study's connections take
//! the port names from here; each FMU's tests check its handles against them.
#![forbid(unsafe_code)]

pub mod arm;
mod names;
pub mod normal_law;
pub mod torque_model;

pub use names::{concat, declared_names};

/// The stop time every FMU's DefaultExperiment declares (s): the fixed scenarios' 2 s.
pub const DEFAULT_STOP_TIME: f64 = 2.0;

/// The communication step every FMU's DefaultExperiment declares (s), the study's step:
/// the interface models make 1 ms enough (docs/model.md §11).
pub const DEFAULT_STEP_SIZE: f64 = 1e-3;
