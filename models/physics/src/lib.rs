//! Plain-Rust physics of the robot-contact co-simulation (no FFI).
//!
//! Each module is one part of `docs/model.md`; the FMUs, the master and the
//! benchmarks all call into this crate so the equations exist once.

pub mod arm;
pub mod contact;
pub mod controller;
pub mod coupled;
pub mod dopri5;
pub mod double_s;
pub mod environment;
pub mod math;
pub mod plant;
pub mod resting;
pub mod scalar;
pub mod signal;
pub mod system;
pub mod torque_model;
